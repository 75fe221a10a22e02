//! The paper's claims as simulator tests.
//!
//! Figure 4-4 (section 4): with cylindrical fingertips (r_f > 0) a
//! fingertip's force acts where the bar touches its cylinder, offset from
//! the fingertip's centre by r_f along the face normal, so the forces of a
//! pinch are in general not colinear; "this moment will tend to rotate the
//! object so that the finger forces become more colinear".
//!
//! The test: a two-finger pinch on parallel faces whose fingertips sit
//! offset along the faces, so that the two pushes (along the faces'
//! normal) are offset too. Their couple turns the bar; the fingertips are
//! cylinders, so the bar can roll on them, each contact moving round its
//! fingertip as the bar turns, and the fingers (force-servoed, compliant
//! across the pinch like the paper's spherical servo) give way as it
//! does. The test checks the sign of the turn against the starting couple,
//! that the forces end colinear and the bar at rest, and that the bar
//! turns toward, not past, the rest a rigid pair of fingertips would give
//! (faces normal to the line between the fingertip centres, where the
//! pinch's energy is least). Measured at r_f = 5 mm: a 1.4 mN m couple,
//! the bar turning 1.26 degrees and resting at 0.95 against that line's
//! 3.0, the force lines from 1.44 to 0.05 mm apart: the fingers' give
//! across the pinch closes most of the offset, the roll the rest.
//!
//! twirl-core's section 4 analysis (`contact`, eq 22) is the Stanford/JPL
//! finger's and does not apply to the planar stand-in (its J' is singular,
//! as twirl-core documents). The second test checks the premise Figure
//! 4-4 takes from it: on the Stanford/JPL finger a contact rolled round the
//! fingertip (theta_c) moves the force's point by r_f sin(theta_c) across
//! the force but keeps its direction (Figure 4-3), so the forces' offset
//! is the fingertip geometry's alone.

mod support;

use nalgebra::Vector3;
use twirl_core::contact::{ContactLocation, ForceErrorAnalysis};
use twirl_core::finger::{HandGeometry, StanfordJplHandLayout};
use twirl_sim::{BarTracker, Mode, PinchGains, PinchHold, Scene, SimConfig};

/// Half the offset between the two force lines at the start, m.
const HALF_OFFSET_M: f32 = 1e-3;

/// The thumb on the bottom face and finger 2 on the top face, each
/// `HALF_OFFSET_M` along its face from the midpoint (opposite ways in
/// the world, the faces running opposite ways), finger 3 parked 20 mm off
/// the bar; finger 2 pushes a pure 1 N against the sprung thumb.
fn offset_pinch(fingertip_radius_m: f32) -> (SimConfig, PinchGains) {
    let mut config = SimConfig::for_mode(Mode::Planar);
    config.hand.fingertip_radius_m = fingertip_radius_m;
    support::opposed_pinch(config, [HALF_OFFSET_M; 2], [-0.009, 0.02])
}

/// Distance between the two pinching fingertips' lines of force in the
/// twirling plane (x-y), m. Figure 4-4's couple turns the bar in that
/// plane; friction along the bar (z) makes the 3D lines skew by a couple
/// about the in-plane axes that the planar lock carries, not this one.
fn force_line_offset(scene: &Scene) -> f32 {
    let c = scene.contacts();
    let in_plane = |v: Vector3<f32>| Vector3::new(v.x, v.y, 0.0);
    let direction = in_plane(c[0].force).normalize();
    let between = in_plane(c[1].point - c[0].point);
    (between - direction * between.dot(&direction)).norm()
}

struct Outcome {
    /// The couple's sign at the start, about +z.
    start_moment_nm: f32,
    start_offset_m: f32,
    end_offset_m: f32,
    /// The bar's rotation at the end, rad.
    end_rad: f32,
    /// How far it turned over the last 100 ms, rad.
    last_turn_rad: f32,
    /// Its largest rotation, rad.
    peak_rad: f32,
    /// The angle of the line from the thumb's fingertip centre to finger
    /// 2's, from the thumb's starting normal (+y), rad, at the end.
    centre_line_rad: f32,
    /// Fingertip centres' offset across the pinch at the start, m.
    start_centre_offset_m: f32,
}

fn run(fingertip_radius_m: f32, seconds: f32) -> Outcome {
    let (config, gains) = offset_pinch(fingertip_radius_m);
    let mut scene = Scene::new(&config).unwrap();
    let hold = PinchHold::new(scene.setup(), config.hand.layout, gains);
    let mut tracker = BarTracker::new(&scene.bar_pose());
    let steps = (seconds / config.physics.dt_s).round() as usize;
    let last = steps - 100;
    let (mut start_moment_nm, mut start_offset_m, mut peak_rad) = (0.0, 0.0, 0.0f32);
    let mut before_last = 0.0;
    for step in 0..steps {
        scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
        scene.step();
        tracker.update(&scene.bar_pose());
        let turned = tracker.rotation() as f32;
        peak_rad = if turned.abs() > peak_rad.abs() {
            turned
        } else {
            peak_rad
        };
        if step == 5 {
            // Once the contacts have loaded: the couple about the bar.
            let centre = scene.bar_pose().position;
            start_moment_nm = scene
                .contacts()
                .iter()
                .take(2)
                .map(|c| (c.point - centre).cross(&c.force).z)
                .sum();
            start_offset_m = force_line_offset(&scene);
        }
        if step == last {
            before_last = turned;
        }
    }
    let end_rad = tracker.rotation() as f32;
    let line = scene.tip_position(1) - scene.tip_position(0);
    let centre_line_rad = (-line.x).atan2(line.y);
    let start_line = scene.setup().contacts[1] - scene.setup().contacts[0];
    assert!(
        scene.contacts().iter().take(2).all(|c| c.touching),
        "the pinch holds"
    );
    Outcome {
        start_moment_nm,
        start_offset_m,
        end_offset_m: force_line_offset(&scene),
        end_rad,
        last_turn_rad: end_rad - before_last,
        peak_rad,
        centre_line_rad,
        start_centre_offset_m: start_line.x.abs(),
    }
}

#[test]
fn cylindrical_fingertips_turn_the_bar_toward_colinear_forces() {
    // The default fingertip, 5 mm. At r_f = 8 mm the pinch pair itself drifted
    // 2 mm sideways and the bar turned 1.2 degrees, then back to 0.06,
    // its forces ending 0.23 mm apart: not yet understood, so not claimed.
    let radius = SimConfig::default().hand.fingertip_radius_m;
    let o = run(radius, 1.0);
    eprintln!(
        "r_f {radius}: moment {} N m, force lines {} -> {} mm apart, turned {} deg \
         (peak {}, centre line {}), last 100 ms {} deg, centres {} mm across",
        o.start_moment_nm,
        o.start_offset_m * 1e3,
        o.end_offset_m * 1e3,
        o.end_rad.to_degrees(),
        o.peak_rad.to_degrees(),
        o.centre_line_rad.to_degrees(),
        o.last_turn_rad.to_degrees(),
        o.start_centre_offset_m * 1e3,
    );
    // The couple of the offset forces and the turn it makes: the same
    // sign, the way that closes the offset.
    assert!(o.start_offset_m > HALF_OFFSET_M, "{}", o.start_offset_m);
    assert!(o.start_moment_nm > 0.0, "{}", o.start_moment_nm);
    assert!(o.end_rad > 0.0, "turned {} rad", o.end_rad);
    // The forces end colinear, and the bar at rest.
    assert!(
        o.end_offset_m < 0.1 * o.start_offset_m,
        "force lines {} m apart",
        o.end_offset_m
    );
    assert!(
        o.last_turn_rad.abs() < 0.02f32.to_radians(),
        "still turning: {} deg",
        o.last_turn_rad.to_degrees()
    );
    // Toward, not past, the rest of rigid fingertips: faces normal to
    // the line between the fingertip centres.
    assert!(
        o.end_rad < o.centre_line_rad,
        "rest {} deg, centre line {} deg",
        o.end_rad.to_degrees(),
        o.centre_line_rad.to_degrees()
    );
}

#[test]
fn a_contact_rolled_round_the_stanford_jpl_fingertip_keeps_its_force_direction() {
    let layout = StanfordJplHandLayout::default();
    let thumb = HandGeometry::default().fingers[0];
    let (_, normal) = layout.nominal_contacts()[0];
    let q = layout.nominal_joint_angles()[0];
    let analysis = ForceErrorAnalysis::new(&thumb, &q, &normal).unwrap();
    let on_pad = |angle: f32| {
        analysis
            .actual_force(&ContactLocation::on_fingertip(
                &thumb,
                thumb.contact_length(),
                angle,
            ))
            .unwrap()
    };
    let pad = on_pad(0.0);
    for degrees in [-10.0f32, -5.0, 5.0, 10.0] {
        let rolled = on_pad(degrees.to_radians());
        let turn = rolled.force.angle(&pad.force).to_degrees();
        let along = pad.force.normalize();
        let moved = rolled.point - pad.point;
        let across = (moved - along * moved.dot(&along)).norm();
        eprintln!(
            "theta_c {degrees} deg: force turned {turn} deg, |F| {} N, moved {} mm across",
            rolled.force.norm(),
            across * 1e3
        );
        let expected = thumb.fingertip_radius * degrees.to_radians().sin().abs();
        assert!(
            (across - expected).abs() < 1e-6,
            "{across} m for {expected}"
        );
        assert!((rolled.force.norm() - 1.0).abs() < 1e-3);
        // Measured 1.2 degrees at 10: an eighth of the roll.
        assert!(
            turn < 0.15 * degrees.abs(),
            "{degrees} deg: the force turned {turn} deg"
        );
    }
}

/// The paper's reading of the Land phase (`FixedFinger::P`: H pushes
/// toward P, which holds; Q a pure force about P) against the default
/// (`FixedFinger::Q`, the sweep gait's default), three regrasps each.
///
/// The paper: "the finger that slips is the one whose force is directed to
/// the fixed finger". With P fixed that is H, the pusher. Measured, in
/// planar mode and 3D alike: the bar turns 1.2-1.5 degrees in Land, but no
/// finger slides more than 0.12 mm; Q, the disturbance, moves most. The
/// turn is the line contacts rolling and the servo's compliance, not slip,
/// so this gait does not reproduce the claim under either reading; with Q
/// fixed (the default), Q slides 0.4-0.7 mm and the pusher stays put
/// (tests/sim_twirl.rs). Both readings twirl: the paper's completes 12
/// regrasps too.
#[test]
fn under_the_papers_fixed_finger_no_finger_slips_in_land() {
    use twirl_servo::gait::{FixedFinger, GaitConfig};
    use twirl_sim::{FailureLimits, Simulation, TwirlController};
    let config = SimConfig::for_mode(Mode::Planar);
    let scene = Scene::new(&config).unwrap();
    let gait = GaitConfig {
        fixed_finger: FixedFinger::P,
        ..GaitConfig::default()
    };
    let controller = TwirlController::for_scene(&scene, &config, gait, 1e-3).unwrap();
    let mut sim = Simulation::new(&config, controller, FailureLimits::default()).unwrap();
    let s = sim.run(5.0, 3);
    assert_eq!(s.failure, None, "{s:?}");
    assert_eq!(s.regrasps.len(), 3);
    let mut roles = gait.first_roles;
    for r in &s.regrasps {
        assert!((r.rotation_deg - 60.0).abs() < 10.0, "{r:?}");
        let l = r.labels.expect("a Land phase");
        // The paper's labels: H pushes toward the fixed P.
        assert_eq!((l.pusher, l.fixed), (roles.h, roles.p), "{r:?}");
        roles = roles.next();
        assert!(
            r.slip_phase_rotation_deg > 0.5 && r.slip_phase_rotation_deg < 3.0,
            "{r:?}"
        );
        for f in 0..3 {
            assert!(
                r.slide_m[f] < 2e-4,
                "finger {f} slid {} m: {r:?}",
                r.slide_m[f]
            );
        }
        assert_eq!(r.slipped_finger, None, "{r:?}");
    }
}

/// The paper gait's first grasp at fingertip radius `r_f`, every contact
/// moved `shift_m` along +x in the world (the bar displaced the other way
/// along the fingers, away from the pattern's nominal place).
fn displaced_paper_scene(r_f: f32, shift_m: f32, settings: &twirl_sim::GaitSettings) -> SimConfig {
    let mut config = support::paper_scene(Mode::Planar);
    config.hand.fingertip_radius_m = r_f;
    let section = config.validate_fields().unwrap();
    let mut contacts = twirl_sim::paper_contacts(&section, r_f, &settings.paper).unwrap();
    for c in contacts.iter_mut() {
        // The held faces run along -x (top) and +x (bottom).
        c.along_m += shift_m / section.face(c.face).direction[0];
    }
    config.hand.contacts = Some(contacts);
    config
}

/// The paper gait's earlier design, as `examples/short-slips.toml` gives
/// it: the pusher landing 12.3 mm behind the pivot, 1.5 mm left before the
/// roller, 5 degrees expected (twirl-servo's gait docs, "How far the slip
/// turns the bar"), and the pivot held only by its direction from the
/// roller, the rolls aimed at the start ("Where each regrasp leaves the
/// bar").
fn earlier_design() -> twirl_sim::GaitSettings {
    let mut gait = twirl_sim::GaitSettings::default();
    gait.paper.landing_offset_m = 0.0123;
    gait.paper.slip_clearance_m = 0.0015;
    gait.paper.expected_slip_deg = 5.0;
    gait.paper.pivot_world_hold = false;
    gait.paper.centre_gain_per_s = 0.0;
    gait.paper.home_learning = 0.0;
    gait.paper.roller_end_ahead_m = 0.0024;
    gait
}

/// Each regrasp's largest difference between two runs' contact places
/// along their faces, m (contacts on different faces count as nothing).
fn pattern_errors(a: &twirl_sim::Summary, b: &twirl_sim::Summary) -> Vec<f32> {
    a.regrasps
        .iter()
        .zip(&b.regrasps)
        .map(|(ra, rb)| {
            ra.contacts_on_faces
                .iter()
                .zip(&rb.contacts_on_faces)
                .filter_map(|(ca, cb)| match (ca, cb) {
                    (Some((fa, xa)), Some((fb, xb))) if fa == fb => Some((xa - xb).abs()),
                    _ => None,
                })
                .fold(0.0, f32::max)
        })
        .collect()
}

/// Section 2: "For negligible radius fingers, a displacement along the
/// finger away from nominal position will cause a larger rotation in the
/// next phase of regrasping, bringing the finger back to nominal
/// position." Under the paper gait it does not. At r_f = 1 mm (the
/// claim's near-negligible radius) the bar displaced 2 mm along the faces
/// at the start stays displaced and the error grows (2.0, 2.0, 2.2, 8.5
/// and 3.3 mm after each regrasp, then the fingers meet, where the
/// undisplaced run completes its 9); the gait runs its earlier design
/// there (`earlier_design`: under the default's, made for 5 mm, the
/// undisplaced run itself collides in its fifth regrasp). At the gait's
/// 5 mm the displaced run settles into another pattern, 4.7-6.9 mm off
/// the undisplaced one's, its contacts at the faces' ends, and every
/// other slip stops under a degree (0.5-0.7, the rest 4.6-5.5), where the
/// undisplaced run slips 5.9-6.9 degrees in all 12. The gait steers the
/// contacts' places along the faces only through the creep it plans from
/// where it believes they are, and along the faces the joint sensors see
/// nothing: it starts from the pattern's nominal place, so the
/// displacement is never measured and never taken back.
#[test]
fn a_displacement_along_the_faces_is_not_taken_back_by_the_paper_gait() {
    let run = |r_f: f32, shift: f32, gait: &twirl_sim::GaitSettings, cap: usize| {
        support::paper_simulation_with(&displaced_paper_scene(r_f, shift, gait), 0.05, gait, 1e-3)
            .run(cap as f64 * 2.0, cap)
    };
    let gait = earlier_design();
    let nominal = run(0.001, 0.0, &gait, 9);
    let displaced = run(0.001, 0.002, &gait, 9);
    assert!(nominal.regrasps.len() >= 6, "{:?}", nominal.failure);
    let errors = pattern_errors(&nominal, &displaced);
    assert!(errors.len() >= 2, "{errors:?}");
    // Displaced by about the 2 mm it started with at the first regrasp's end ...
    assert!((errors[0] - 0.002).abs() < 0.0007, "{errors:?}");
    // ... and more since: not taken back.
    let later = errors[1..].iter().copied().fold(0.0, f32::max);
    assert!(later > 1.4 * errors[0], "{errors:?}");
    assert!(
        displaced.regrasps.len() < nominal.regrasps.len(),
        "{} vs {}",
        displaced.regrasps.len(),
        nominal.regrasps.len()
    );

    let gait = twirl_sim::GaitSettings::default();
    let nominal = run(0.005, 0.0, &gait, 12);
    let displaced = run(0.005, 0.002, &gait, 12);
    assert_eq!(nominal.regrasps.len(), 12, "{:?}", nominal.failure);
    assert!(
        nominal
            .regrasps
            .iter()
            .all(|r| r.slip_phase_rotation_deg > 5.0)
    );
    let errors = pattern_errors(&nominal, &displaced);
    assert!(errors.len() >= 6, "{errors:?}");
    assert!(errors.iter().all(|e| *e > 0.002), "{errors:?}");
    let stalled = displaced
        .regrasps
        .iter()
        .filter(|r| r.slip_phase_rotation_deg < 2.0)
        .count();
    assert!(
        2 * stalled >= displaced.regrasps.len(),
        "{:?}",
        displaced.regrasps
    );
}
