//! Shared by the finger and contact tests: an independent f64 forward
//! kinematics and proptest strategies for finger geometries.
#![allow(dead_code)]

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use twirl_core::finger::{FingerGeometry, Joint, PlanarDimensions, StanfordJplDimensions};

pub type V64 = Vector3<f64>;
pub type M64 = Matrix3<f64>;

pub fn v64(v: &Vector3<f32>) -> V64 {
    v.map(f64::from)
}

fn rot64(axis: &V64, angle: f64) -> M64 {
    let a = axis.normalize();
    let k = a.cross_matrix();
    M64::identity() + k * angle.sin() + k * k * (1.0 - angle.cos())
}

/// World poses of the chain in f64: joint positions, world axes, the tip
/// (nominal contact) and the distal link's rotation (world from link 3).
pub struct Fk64 {
    pub joints: [V64; 3],
    pub axes: [V64; 3],
    pub tip: V64,
    pub distal_rotation: M64,
}

pub fn fk64(g: &FingerGeometry, q: &[f64; 3]) -> Fk64 {
    let mut r = g.base_rotation.matrix().map(f64::from);
    let mut p = v64(&g.base_position);
    let mut joints = [V64::zeros(); 3];
    let mut axes = [V64::zeros(); 3];
    for i in 0..3 {
        joints[i] = p;
        axes[i] = r * v64(&g.joints[i].axis);
        r *= rot64(&v64(&g.joints[i].axis), q[i]);
        p += r * v64(&g.joints[i].link);
    }
    Fk64 {
        joints,
        axes,
        tip: p,
        distal_rotation: r,
    }
}

/// A point of the distal link in f64: `length` along its centre line and
/// `radius` out at `angle` from the pad (link-3 frame built like the
/// library's, but independently from the zero-angle data).
pub fn contact64(g: &FingerGeometry, q: &[f64; 3], length: f64, angle: f64, radius: f64) -> V64 {
    let fk = fk64(g, q);
    let d0 = v64(&g.joints[2].link).normalize();
    let pad0 = v64(&g.joints[2].axis).cross(&d0).normalize();
    let side0 = d0.cross(&pad0);
    let j3 = fk.joints[2];
    j3 + fk.distal_rotation * (d0 * length + (pad0 * angle.cos() + side0 * angle.sin()) * radius)
}

pub fn q64(q: &[f32; 3]) -> [f64; 3] {
    q.map(f64::from)
}

/// Central difference of `f` along joint `i`.
pub fn d_dq(f: impl Fn(&[f64; 3]) -> V64, q: &[f64; 3], i: usize) -> V64 {
    let h = 1e-6;
    let mut a = *q;
    let mut b = *q;
    a[i] += h;
    b[i] -= h;
    (f(&a) - f(&b)) / (2.0 * h)
}

pub fn unit_vector() -> impl Strategy<Value = Vector3<f32>> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
        .prop_filter("not too short", |(x, y, z)| x * x + y * y + z * z > 0.05)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z).normalize())
}

pub fn rotation() -> impl Strategy<Value = Rotation3<f32>> {
    (unit_vector(), -3.1f32..3.1).prop_map(|(axis, angle)| {
        Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle)
    })
}

pub fn position() -> impl Strategy<Value = Vector3<f32>> {
    (-0.2f32..0.2, -0.2f32..0.2, -0.2f32..0.2).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

pub fn link() -> impl Strategy<Value = Vector3<f32>> {
    (-0.07f32..0.07, -0.07f32..0.07, -0.07f32..0.07).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

pub fn joint_angles() -> impl Strategy<Value = [f32; 3]> {
    [-3.1f32..3.1, -3.1f32..3.1, -3.1f32..3.1]
}

/// Any valid finger: random axes, links and base pose.
pub fn any_finger() -> impl Strategy<Value = FingerGeometry> {
    (
        position(),
        rotation(),
        [unit_vector(), unit_vector(), unit_vector()],
        [link(), link(), link()],
        0.0f32..0.02,
        0.0f32..0.01,
    )
        .prop_map(
            |(base_position, base_rotation, axes, links, extra, fingertip_radius)| {
                let joints = [0, 1, 2].map(|i| Joint {
                    axis: axes[i],
                    link: links[i],
                });
                FingerGeometry {
                    base_position,
                    base_rotation,
                    joints,
                    distal_length: links[2].norm() + extra,
                    fingertip_radius,
                }
            },
        )
        .prop_filter("valid", |g| g.validate().is_ok())
}

/// Joints 2 and 3 parallel, joint 1 any other direction, any links: the
/// structure the Stanford/JPL closed form needs, more general than the
/// constructor's.
pub fn general_stanford_finger() -> impl Strategy<Value = FingerGeometry> {
    (any_finger(), unit_vector())
        .prop_map(|(mut g, a2)| {
            g.joints[1].axis = a2;
            g.joints[2].axis = a2;
            g
        })
        .prop_filter("structure", |g| {
            let a = g.joints[1].axis;
            let inplane = |l: &Vector3<f32>| (l - a * a.dot(l)).norm();
            g.joints[0].axis.cross(&a).norm() > 0.2
                && inplane(&g.joints[1].link) > 0.01
                && inplane(&g.joints[2].link) > 0.01
                && g.validate().is_ok()
        })
}

pub fn stanford_dimensions() -> impl Strategy<Value = StanfordJplDimensions> {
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

pub fn stanford_finger() -> impl Strategy<Value = FingerGeometry> {
    (position(), rotation(), stanford_dimensions())
        .prop_map(|(p, r, d)| FingerGeometry::stanford_jpl(p, r, &d).expect("valid dimensions"))
}

pub fn planar_finger() -> impl Strategy<Value = FingerGeometry> {
    (
        position(),
        rotation(),
        [0.02f32..0.08, 0.02f32..0.08, 0.01f32..0.05],
        0.0f32..0.01,
    )
        .prop_map(|(p, r, link_lengths, fingertip_radius)| {
            FingerGeometry::planar(
                p,
                r,
                &PlanarDimensions {
                    link_lengths,
                    fingertip_radius,
                },
            )
            .expect("valid dimensions")
        })
}
