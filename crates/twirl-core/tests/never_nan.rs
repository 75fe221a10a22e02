//! Every public function of the core, fed numbers from the awkward end
//! (huge, tiny, zero, NaN, infinite) in otherwise valid structures: an
//! error, or a result with no NaN or infinity in it, and never a panic.

use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};
use proptest::prelude::*;
use twirl_core::contact::{ContactLocation, ForceErrorAnalysis, actual_force};
use twirl_core::finger::{
    ElbowBranch, FingerGeometry, PlanarDimensions, PlanarHandLayout, StanfordJplDimensions,
    StanfordJplHandLayout,
};
use twirl_core::proptest_strategies::{finger_geometry, finite_f32 as finite, wild_f32 as wild};
use twirl_core::spherical::{
    SphericalCoords, SphericalFrame, SphericalSetpoint, cartesian_force, spherical_error,
    spherical_to_cartesian, stiffness_force,
};
use twirl_core::statics::{
    Contact, Face, FaceContact, GraspLoad, PolarGrasp, SlipRotationModel, f3_sweep,
    opposition_angle, rotation_sweep, solve_grasp, two_finger_grasp_holds,
};

fn wild2() -> impl Strategy<Value = Vector2<f32>> {
    [wild(), wild()].prop_map(Vector2::from)
}

fn wild3() -> impl Strategy<Value = Vector3<f32>> {
    [wild(), wild(), wild()].prop_map(Vector3::from)
}

fn finite2(v: Vector2<f32>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn finite3(v: &Vector3<f32>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// A contact with a true unit normal (so construction can succeed) at a
/// finite position with finite friction, both possibly extreme.
fn contact() -> impl Strategy<Value = Option<Contact>> {
    ([finite(), finite()], -3.2f32..3.2, finite()).prop_map(|(p, a, mu)| {
        Contact::new(p.into(), Vector2::new(a.cos(), a.sin()), mu.abs()).ok()
    })
}

/// A load that is valid apart from its magnitudes.
fn load() -> impl Strategy<Value = GraspLoad> {
    (finite(), [finite(), finite()]).prop_map(|(f1r, f3)| GraspLoad {
        f1r: f1r.abs(),
        f3: f3.into(),
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn statics(c in [contact(), contact(), contact()], load in load(), f3_end in wild2(), beta in wild()) {
        let Some(contacts) = c.iter().copied().collect::<Option<Vec<_>>>() else {
            return Ok(());
        };
        let contacts: [Contact; 3] = contacts.try_into().unwrap();
        if let Ok(s) = solve_grasp(&contacts, &load) {
            for f in s.fingers {
                prop_assert!(finite2(f.force) && f.normal.is_finite() && f.tangential.is_finite());
                prop_assert!(f.force_angle.is_finite() && f.friction_angle.is_finite());
            }
        }
        if let Ok(p) = PolarGrasp::new(&contacts, &load) {
            let (a, b) = p.finger1_components();
            let (c, d) = p.finger2_components();
            let (e, f) = p.f3_polar();
            let all = [a, b, c, d, e, f, p.f1_theta(), p.finger3_moment(), p.r_o(), p.alpha1(), p.psi(), p.r3(), p.theta3()];
            prop_assert!(all.iter().all(|x| x.is_finite()), "{p:?}");
        }
        prop_assert!(!opposition_angle(&contacts[0], &contacts[1]).is_nan());
        let _ = two_finger_grasp_holds(&contacts[0], &contacts[1]);
        if let Ok(samples) = f3_sweep(&contacts, load.f1r, load.f3, f3_end, 3) {
            for s in samples.flatten() {
                prop_assert!(finite2(s.f3) && s.solution.fingers.iter().all(|f| finite2(f.force)));
            }
        }
        // Faces through the wild contact points, and the slip rotation on them.
        let mut faces = Vec::new();
        for c in &contacts {
            let p = c.position();
            let t = c.tangent();
            if let Ok(face) = Face::new(p + t * 0.01, p - t * 0.01) {
                prop_assert!(face.length().is_finite() && finite2(face.inward_normal()));
                prop_assert!(!face.distance_to(Vector2::zeros()).is_nan());
                if let Ok(fc) = face.contact(p, c.mu(), 1e-3 * (1.0 + p.amax())) {
                    faces.push(fc);
                }
            }
        }
        let grasp = <[FaceContact; 3]>::try_from(faces).ok();
        let models = [0.0, 0.005].map(|r_f| {
            grasp.and_then(|g| SlipRotationModel::rounded(&g, &load, r_f).ok())
        });
        for model in models.into_iter().flatten() {
            let (lo, hi) = model.beta_limits();
            prop_assert!(!lo.is_nan() && !hi.is_nan());
            prop_assert!(model.slip_distance(beta).is_ok_and(f32::is_finite) || model.at(beta).is_err());
            if let Ok(r) = model.at(beta) {
                prop_assert!(finite2(r.finger1_contact) && r.slip_distance.is_finite());
            }
            if let Ok(r) = model.predict() {
                prop_assert!(r.beta.is_finite() && finite2(r.finger1_contact) && r.slip_distance.is_finite() && r.slide.is_finite());
            }
            for r in rotation_sweep(&model, beta, 3).flatten() {
                prop_assert!(finite2(r.finger1_contact));
            }
        }
    }

    #[test]
    fn faces_and_polygons(points in proptest::collection::vec(wild2(), 0..6), point in wild2(), mu in wild(), tol in wild()) {
        let face = match points[..] {
            [a, b, ..] => Face::new(a, b).ok(),
            _ => None,
        };
        if let Some(face) = face {
            prop_assert!(face.length().is_finite() && finite2(face.inward_normal()), "{face:?}");
            prop_assert!(!face.distance_to(point).is_nan());
            if let Ok(c) = face.contact(point, mu, tol) {
                prop_assert!(finite2(c.contact().position()));
            }
        }
        if let Ok(c) = FaceContact::on_polygon(&points, point, mu, tol) {
            prop_assert!(finite2(c.contact().position()) && finite2(c.face().inward_normal()));
        }
    }

    #[test]
    fn spherical_pieces(r in wild3(), theta in wild(), phi in wild(), error in wild3(), f in wild3(), v in wild3(), damping in wild(),
                        fields in [wild(), wild(), wild(), wild(), wild(), wild()], k in wild3()) {
        let sp = SphericalSetpoint { r_o: fields[0], theta_o: fields[1], phi_o: fields[2], bias: Vector3::new(fields[3], fields[4], fields[5]), stiffness: k, damping };
        if let Ok(c) = SphericalCoords::from_displacement(&r, theta) {
            prop_assert!(finite3(&c.displacement()) && finite3(&c.direction()));
            let k_s = spherical_to_cartesian(&c);
            prop_assert!(k_s.iter().all(|x| x.is_finite()));
            if let Ok(e) = spherical_error(&c, &sp) {
                prop_assert!(finite3(&e));
            }
            if let Ok(out) = cartesian_force(&k_s, &f, damping, &v) {
                prop_assert!(finite3(&out));
            }
        }
        if let Ok(c) = SphericalCoords::from_angles(fields[0], theta, phi) {
            prop_assert!(finite3(&c.displacement()));
        }
        if let Ok(out) = stiffness_force(&error, &sp) {
            prop_assert!(finite3(&out));
        }
        let frame = SphericalFrame::at(r).moving_at(v);
        if frame.validate().is_ok() {
            prop_assert!(finite3(&frame.to_frame(&f)) || !finite3(&f));
        }
    }

    #[test]
    fn finger_kinematics_and_inverse(g in finger_geometry(), scale in wild(), q in [wild(), wild(), wild()], target in wild3(), force in wild3(), moment in wild3(), dir in wild3()) {
        // Scale a valid finger's lengths to the wild magnitude.
        let mut g = g;
        for j in &mut g.joints {
            j.link *= scale;
        }
        g.base_position *= scale;
        g.distal_length *= scale.abs();
        g.fingertip_radius *= scale.abs();
        if let Ok(k) = g.kinematics(&q) {
            prop_assert!(finite3(&k.tip) && k.jacobian.iter().all(|x| x.is_finite()));
            prop_assert!(finite3(&k.distal_direction) && finite3(&k.pad_direction));
            if let Ok(tau) = k.joint_torques(&force) {
                prop_assert!(finite3(&tau));
            }
            if let Ok(tau) = k.wrench_torques(&force, &moment) {
                prop_assert!(finite3(&tau));
            }
            let c = ContactLocation { length: target.x, angle: target.y, radius: target.z };
            if let Ok(at) = k.contact(&c) {
                prop_assert!(finite3(&at.point) && finite3(&at.normal));
            }
        }
        for elbow in [ElbowBranch::Flexed, ElbowBranch::Extended] {
            if let Ok(q) = g.inverse_kinematics_stanford_jpl(&target, elbow) {
                prop_assert!(q.iter().all(|x| x.is_finite()), "{q:?} for {g:?}");
            }
            if let Ok(q) = g.inverse_kinematics_planar(&target, &dir, elbow) {
                prop_assert!(q.iter().all(|x| x.is_finite()), "{q:?} for {g:?}");
            }
        }
    }

    #[test]
    fn layouts_and_constructors(v in [wild(), wild(), wild(), wild(), wild(), wild()], p in wild3(), angle in wild()) {
        let jpl = StanfordJplDimensions { knuckle_offset: v[0], middle_length: v[1], contact_length: v[2], distal_length: v[3], fingertip_radius: v[4] };
        let rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), if angle.is_finite() { angle } else { 0.0 });
        for g in [
            FingerGeometry::stanford_jpl(p, rotation, &jpl),
            FingerGeometry::planar(p, rotation, &PlanarDimensions { link_lengths: [v[0], v[1], v[2]], fingertip_radius: v[3] }),
        ]
        .into_iter()
        .flatten()
        {
            if let Ok(k) = g.kinematics(&[0.1, 0.2, 0.3]) {
                prop_assert!(finite3(&k.tip));
            }
        }
        let layout = StanfordJplHandLayout { dimensions: jpl, bar_across_flats: v[5], finger_spacing: v[0], middle_link_tilt: angle, contact_height: p.x };
        if let Ok(hand) = layout.hand() {
            for (f, q) in hand.fingers.iter().zip(layout.nominal_joint_angles()) {
                if let Ok(k) = f.kinematics(&q) {
                    prop_assert!(finite3(&k.tip));
                }
            }
        }
        let planar = PlanarHandLayout { base_radius: v[5], base_angles: [angle, v[0], v[1]], bar_across_flats: v[2], finger_spacing: v[3], ..PlanarHandLayout::default() };
        if let Ok(hand) = planar.hand() {
            prop_assert!(hand.fingers.iter().all(|f| finite3(&f.base_position)));
            prop_assert!(planar.nominal_tip_targets().iter().all(|(t, n)| finite3(t) && finite3(n)));
        }
    }

    #[test]
    fn contact_force_errors(g in finger_geometry(), q in [-3.0f32..3.0, -3.0f32..3.0, -3.0f32..3.0], force in wild3(), c in wild3(), j in [wild(), wild(), wild(), wild(), wild(), wild(), wild(), wild(), wild()], max_condition in wild()) {
        if let Ok(a) = ForceErrorAnalysis::new(&g, &q, &force) {
            prop_assert!(finite3(&a.joint_torques()));
            let contact = ContactLocation { length: c.x, angle: c.y, radius: c.z };
            if let Ok(f) = a.actual_force(&contact) {
                prop_assert!(finite3(&f.force) && finite3(&f.point) && f.condition.is_finite());
            }
            if let Ok(s) = a.stability(c.y, c.z) {
                prop_assert!(s.sensitivity.is_finite());
            }
            if let Ok(Some(l)) = a.singular_point(c.y, c.z) {
                prop_assert!(l.is_finite());
            }
            for s in a.along_fingertip(c.y, 3).chain(a.around_fingertip(c.x, 3)) {
                if let Ok(f) = s.result {
                    prop_assert!(finite3(&f.force));
                }
            }
        }
        let m = Matrix3::from_iterator(j);
        if let Ok(f) = actual_force(&Matrix3::identity(), &m, &force, max_condition) {
            prop_assert!(finite3(&f));
        }
    }
}

/// Cases the properties above found: finite input whose results overflow.
#[test]
fn overflowing_faces_and_polar_grasps_are_errors() {
    use twirl_core::statics::StaticsError;
    let huge = f32::MAX;
    assert_eq!(
        Face::new(Vector2::new(huge, huge), Vector2::new(huge, 0.0)).map(|_| ()),
        Ok(())
    );
    assert_eq!(
        Face::new(Vector2::new(-huge, 0.0), Vector2::new(huge, 0.0)),
        Err(StaticsError::Overflow)
    );
    let face = Face::new(Vector2::new(huge, huge), Vector2::new(huge, 0.0)).unwrap();
    assert_eq!(face.distance_to(Vector2::new(0.0, -huge)), f32::INFINITY);
    assert_eq!(face.distance_to(Vector2::new(f32::NAN, 0.0)), f32::INFINITY);
    let n = Vector2::new(1.0, 0.0);
    let contacts = [
        Contact::new(Vector2::zeros(), n, 0.0).unwrap(),
        Contact::new(Vector2::new(0.0056, huge), n, 1e18).unwrap(),
        Contact::new(Vector2::new(huge, huge), n, 1e18).unwrap(),
    ];
    let load = GraspLoad {
        f1r: 1e-45,
        f3: Vector2::new(0.0, huge),
    };
    assert_eq!(
        PolarGrasp::new(&contacts, &load),
        Err(StaticsError::Overflow)
    );
}
