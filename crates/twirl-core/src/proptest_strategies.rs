//! [`proptest`](mod@proptest) strategies for the core's own types, behind the non-default
//! `proptest` feature (as nalgebra's `proptest-support`): for property
//! tests of twirl and of code built on it. Every value a strategy yields is
//! valid for its type's constructor; the sizes are a hand's (centimetres,
//! newtons). [`wild_f32`] and [`finite_f32`] supply the awkward numbers
//! for robustness tests.
//!
//! ```
//! use proptest::prelude::*;
//! use proptest::test_runner::TestRunner;
//! use twirl_core::proptest_strategies::grasp;
//! use twirl_core::statics::solve_grasp;
//!
//! TestRunner::default()
//!     .run(&grasp(), |(contacts, load)| {
//!         let s = solve_grasp(&contacts, &load).unwrap();
//!         let total = s.fingers.iter().map(|f| f.force).sum::<nalgebra::Vector2<f32>>();
//!         prop_assert!(total.norm() < 1e-4 * (1.0 + load.f1r + load.f3.norm()));
//!         Ok(())
//!     })
//!     .unwrap();
//! ```

use core::f32::consts::PI;
use core::ops::Range;

use nalgebra::{Rotation3, Unit, Vector2, Vector3};
use proptest::prelude::*;

use crate::finger::{FingerGeometry, Joint, PlanarDimensions, StanfordJplDimensions};
use crate::spherical::{SphericalFrame, SphericalSetpoint};
use crate::statics::{Contact, GraspLoad};

/// Finite numbers: mostly ordinary, often zero, huge (up to `f32::MAX`) or
/// tiny (down to the smallest subnormal).
pub fn finite_f32() -> BoxedStrategy<f32> {
    prop_oneof![
        3 => -0.1f32..0.1,
        1 => Just(0.0f32),
        1 => Just(f32::MAX),
        1 => Just(-f32::MAX),
        1 => prop_oneof![-3e38f32..-1e18, 1e18f32..3e38],
        1 => prop_oneof![-1e-30f32..-1e-45, 1e-45f32..1e-30],
        1 => proptest::num::f32::NORMAL,
    ]
    .boxed()
}

/// [`finite_f32`], or now and then NaN or an infinity.
pub fn wild_f32() -> BoxedStrategy<f32> {
    prop_oneof![
        8 => finite_f32(),
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
    ]
    .boxed()
}

/// Vectors with every component in `range`.
pub fn vector3(range: Range<f32>) -> impl Strategy<Value = Vector3<f32>> {
    [range.clone(), range.clone(), range].prop_map(Vector3::from)
}

/// Unit vectors, roughly uniform in direction.
pub fn unit_vector3() -> impl Strategy<Value = Vector3<f32>> {
    vector3(-1.0..1.0)
        .prop_filter("not too short", |v| v.norm_squared() > 0.05)
        .prop_map(|v| v.normalize())
}

/// Rotations about any axis by up to 3.1 rad either way.
pub fn rotation3() -> impl Strategy<Value = Rotation3<f32>> {
    (unit_vector3(), -3.1f32..3.1)
        .prop_map(|(axis, angle)| Rotation3::from_axis_angle(&Unit::new_unchecked(axis), angle))
}

/// Planar contacts within 5 cm of the origin, any normal direction, mu in
/// [0, 1.5].
pub fn contact() -> impl Strategy<Value = Contact> {
    (-0.05f32..0.05, -0.05f32..0.05, -3.2f32..3.2, 0.0f32..1.5).prop_filter_map(
        "contact",
        |(x, y, a, mu)| {
            let (s, c) = crate::trig::sin_cos(a);
            Contact::new(Vector2::new(x, y), Vector2::new(c, s), mu).ok()
        },
    )
}

/// Three contacts (fingers 1, 2, 3) with fingers 1 and 2 at least 1 mm
/// apart, and a load: F1r in [0.05, 10) N, F3 within 5 N on each axis.
pub fn grasp() -> impl Strategy<Value = ([Contact; 3], GraspLoad)> {
    (
        [contact(), contact(), contact()],
        0.05f32..10.0,
        [-5.0f32..5.0, -5.0f32..5.0],
    )
        .prop_filter("fingers 1 and 2 apart", |([c1, c2, _], ..)| {
            (c1.position() - c2.position()).norm() > 1e-3
        })
        .prop_map(|(contacts, f1r, f3)| {
            (
                contacts,
                GraspLoad {
                    f1r,
                    f3: Vector2::from(f3),
                },
            )
        })
}

/// Joint angles anywhere in (-3.1, 3.1) rad.
pub fn joint_angles() -> impl Strategy<Value = [f32; 3]> {
    [-3.1f32..3.1, -3.1f32..3.1, -3.1f32..3.1]
}

/// Any valid finger: random unit axes, links of up to 7 cm a component, a
/// base within 20 cm of the origin in any orientation, a fingertip up to
/// 2 cm longer than l_f and 1 cm in radius.
pub fn finger_geometry() -> impl Strategy<Value = FingerGeometry> {
    (
        vector3(-0.2..0.2),
        rotation3(),
        [unit_vector3(), unit_vector3(), unit_vector3()],
        [
            vector3(-0.07..0.07),
            vector3(-0.07..0.07),
            vector3(-0.07..0.07),
        ],
        0.0f32..0.02,
        0.0f32..0.01,
    )
        .prop_map(
            |(
                base_position,
                base_rotation,
                [a1, a2, a3],
                [l1, l2, l3],
                extra,
                fingertip_radius,
            )| {
                FingerGeometry {
                    base_position,
                    base_rotation,
                    joints: [
                        Joint { axis: a1, link: l1 },
                        Joint { axis: a2, link: l2 },
                        Joint { axis: a3, link: l3 },
                    ],
                    distal_length: l3.norm() + extra,
                    fingertip_radius,
                }
            },
        )
        .prop_filter("valid", |g| g.validate().is_ok())
}

/// Joints 2 and 3 parallel, joint 1 well off them, links with a length
/// across the joints: the structure the Stanford/JPL closed-form inverse
/// kinematics needs, more general than [`FingerGeometry::stanford_jpl`]'s.
pub fn stanford_jpl_structured_finger() -> impl Strategy<Value = FingerGeometry> {
    (finger_geometry(), unit_vector3())
        .prop_map(|(mut g, a2)| {
            g.joints[1].axis = a2;
            g.joints[2].axis = a2;
            g
        })
        .prop_filter("structure", |g| {
            let a = g.joints[1].axis;
            let across = |l: &Vector3<f32>| (l - a * a.dot(l)).norm();
            g.joints[0].axis.cross(&a).norm() > 0.2
                && across(&g.joints[1].link) > 0.01
                && across(&g.joints[2].link) > 0.01
                && g.validate().is_ok()
        })
}

/// Stanford/JPL link dimensions of a hand's size: middle link and l_f
/// 2-8 cm, knuckle up to 4 cm, fingertip up to 2 cm past l_f and 1.2 cm in
/// radius.
pub fn stanford_jpl_dimensions() -> impl Strategy<Value = StanfordJplDimensions> {
    (
        0.0f32..0.04,
        0.02f32..0.08,
        0.02f32..0.08,
        0.0f32..0.02,
        0.0f32..0.012,
    )
        .prop_map(
            |(knuckle_offset, middle_length, contact_length, extra, fingertip_radius)| {
                StanfordJplDimensions {
                    knuckle_offset,
                    middle_length,
                    contact_length,
                    distal_length: contact_length + extra,
                    fingertip_radius,
                }
            },
        )
}

/// A [`FingerGeometry::stanford_jpl`] finger of [`stanford_jpl_dimensions`]
/// anywhere within 20 cm of the origin, in any orientation.
pub fn stanford_jpl_finger() -> impl Strategy<Value = FingerGeometry> {
    (vector3(-0.2..0.2), rotation3(), stanford_jpl_dimensions())
        .prop_filter_map("valid dimensions", |(p, r, d)| {
            FingerGeometry::stanford_jpl(p, r, &d).ok()
        })
}

/// A [`FingerGeometry::planar`] finger (links 2-8, 2-8 and 1-5 cm,
/// fingertip up to 1 cm in radius) anywhere within 20 cm of the origin.
pub fn planar_finger() -> impl Strategy<Value = FingerGeometry> {
    (
        vector3(-0.2..0.2),
        rotation3(),
        [0.02f32..0.08, 0.02f32..0.08, 0.01f32..0.05],
        0.0f32..0.01,
    )
        .prop_filter_map(
            "valid dimensions",
            |(p, r, link_lengths, fingertip_radius)| {
                let d = PlanarDimensions {
                    link_lengths,
                    fingertip_radius,
                };
                FingerGeometry::planar(p, r, &d).ok()
            },
        )
}

/// Valid set points of a servo's size: r_o 1-20 cm, any theta_o within
/// 10 rad, phi_o in [0, pi], bias within 5 N, stiffness 1-1000 N/m on each
/// axis, damping up to 10 N s/m.
pub fn spherical_setpoint() -> impl Strategy<Value = SphericalSetpoint> {
    (
        0.01f32..0.2,
        -10.0f32..10.0,
        0.0f32..=PI,
        vector3(-5.0..5.0),
        vector3(1.0..1000.0),
        0.0f32..10.0,
    )
        .prop_map(
            |(r_o, theta_o, phi_o, bias, stiffness, damping)| SphericalSetpoint {
                r_o,
                theta_o,
                phi_o,
                bias,
                stiffness,
                damping,
            },
        )
}

/// Spherical frames with the origin within 20 cm, in any orientation, damping
/// on the fingertip's own velocity.
pub fn spherical_frame() -> impl Strategy<Value = SphericalFrame> {
    (vector3(-0.2..0.2), rotation3())
        .prop_map(|(origin, orientation)| SphericalFrame::at(origin).with_orientation(orientation))
}
