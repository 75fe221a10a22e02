//! Planar mode on rapier2d (`physics.planar_engine = "rapier2d"`): the
//! hold, the friction readout and issue 4's planar twirl target, and what
//! the engine refuses.
//!
//! The other planar tests run on the default, rapier3d: six of them fail
//! their measured bounds on rapier2d (the crate docs' "Planar mode" lists
//! them and the numbers), so this engine is an option, not the default.
//! The reason is the contact, not the plane: the last test shows a
//! one-point fingertip contact sliding almost freely while it loads, in
//! either engine, where the line contact of rapier3d's planar scene holds.

mod support;

use twirl_servo::gait::GaitConfig;
use twirl_sim::{
    BarTracker, ContactPlacement, FailureLimits, HandLayoutKind, Mode, PinchGains, PinchHold,
    PlanarEngine, Scene, SimConfig, Simulation, TwirlController, WRONG_FACE_DEG,
};

fn rapier2d() -> SimConfig {
    let mut config = SimConfig::for_mode(Mode::Planar);
    config.physics.planar_engine = PlanarEngine::Rapier2d;
    config
}

/// Runs the pinch for `steps`: the scene and the bar's tracker.
fn hold(config: &SimConfig, gains: PinchGains, steps: usize) -> (Scene, BarTracker) {
    let mut scene = Scene::new(config).unwrap();
    let hold = PinchHold::new(scene.setup(), config.hand.layout, gains);
    let mut tracker = BarTracker::new(&scene.bar_pose());
    for _ in 0..steps {
        scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
        scene.step();
        tracker.update(&scene.bar_pose());
    }
    (scene, tracker)
}

#[test]
fn three_fingers_hold_the_bar_still_and_read_back_their_forces() {
    let gains = PinchGains::default();
    let (scene, tracker) = hold(&rapier2d(), gains, 1000);
    assert!(
        tracker.max_translation() < 1e-4,
        "{}",
        tracker.max_translation()
    );
    assert!(tracker.rotation().abs().to_degrees() < 0.05);
    for (f, c) in scene.contacts().iter().enumerate() {
        assert!(c.touching, "finger {f}");
        assert_eq!(c.points, 2, "the disc and the shaft's end, one point each");
        let commanded = gains.normal_force[f];
        assert!(
            (c.normal_force - commanded).abs() < 0.02 * commanded,
            "finger {f}: {} N for {commanded}",
            c.normal_force
        );
        // The plane has no z: every force and point lies in it.
        assert_eq!((c.force.z, c.normal.z), (0.0, 0.0));
    }
}

#[test]
fn friction_readout_carries_the_weight_in_the_plane() {
    let mut config = rapier2d();
    config.physics.gravity_m_s2 = [-9.81, 0.0, 0.0];
    let weight = config.bar.mass_kg * 9.81;
    let (scene, tracker) = hold(&config, support::load_bearing_gains(), 500);
    let c = scene.contacts();
    let total: nalgebra::Vector3<f32> = c.iter().map(|c| c.force).sum();
    assert!((total.x - weight).abs() < 0.02 * weight, "{total:?}");
    assert!(total.y.abs() < 0.01 * weight, "{total:?}");
    for (f, k) in c.iter().enumerate() {
        assert!(
            k.force_ratio() <= config.hand.friction[f] * 1.001,
            "finger {f}"
        );
    }
    assert!(tracker.max_translation() < 1e-3);
}

#[test]
fn rapier2d_twirls_the_planar_target() {
    // Issue 4's planar target, as tests/sim_twirl.rs asks of rapier3d.
    // Measured: 12 regrasps, 720.3 degrees, 55-65 each, 0.34 mm a
    // revolution.
    let config = rapier2d();
    let scene = Scene::new(&config).unwrap();
    let controller =
        TwirlController::for_scene(&scene, &config, GaitConfig::default(), 1e-3).unwrap();
    let limits = FailureLimits {
        jam_time_s: 3.0,
        wrong_face_deg: WRONG_FACE_DEG,
        ..FailureLimits::default()
    };
    let mut sim = Simulation::new(&config, controller, limits).unwrap();
    support::assert_planar_target(&sim.run(30.0, 12));
}

#[test]
fn what_the_plane_cannot_hold_is_refused_by_name() {
    let mut config = rapier2d();
    config.physics.gravity_m_s2 = [0.0, 0.0, -9.81];
    let e = Scene::new(&config).err().unwrap();
    assert_eq!(e.field, "physics.gravity_m_s2[2]");
    let mut config = SimConfig::for_layout(Mode::Planar, HandLayoutKind::Axial);
    config.physics.planar_engine = PlanarEngine::Rapier2d;
    assert_eq!(Scene::new(&config).err().unwrap().field, "hand.layout");
    // rapier3d's planar scene takes both.
    config.physics.planar_engine = PlanarEngine::Rapier3d;
    Scene::new(&config).unwrap();
}

/// Finger 2's friction (N) and slip speed along the face (m/s) over the
/// first 3 steps of the two-finger pinch (thumb sprung, finger 2 pushing
/// 1 N, finger 3 parked).
fn loading_friction(edit: impl Fn(&mut SimConfig)) -> Vec<(f32, f32)> {
    let mut config = SimConfig::for_mode(Mode::Planar);
    let on = |face, along_m| ContactPlacement {
        face,
        along_m,
        z_m: 0.0,
    };
    config.hand.contacts = Some([on(0, 0.0), on(3, 0.0), on(3, -0.007)]);
    config.hand.placement_offset_m[2] = [0.0, 0.01, 0.0];
    edit(&mut config);
    let gains = PinchGains {
        normal_force: [1.0, 1.0, 0.0],
        normal_stiffness: [100.0, 0.0, 200.0],
        ..PinchGains::default()
    };
    let mut scene = Scene::new(&config).unwrap();
    let hold = PinchHold::new(scene.setup(), config.hand.layout, gains);
    (0..3)
        .map(|_| {
            scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
            scene.step();
            let c = scene.finger_contact(1);
            (c.tangential_force, c.slip_velocity.x.abs())
        })
        .collect()
}

#[test]
fn a_one_point_contact_slides_while_it_loads_where_the_line_contact_holds() {
    // rapier 0.36 with its stabilization sweep and its contact recycling
    // (rapier's defaults): measured, the line contact (2-5 points) stops
    // finger 2 with 0.13 N of friction at once (a creep of 2.1 mm/s in
    // the first step, 0.7 by the third; 1.7 and 0.4 with the distal
    // link's duplicate of it solved too, `dedupe_fingertip_contacts =
    // false`); one point (rapier2d's disc, or rapier3d's fingertip without
    // its line) lets it slide at 10-16 mm/s with under 0.01 N, against
    // the 0.5 N that mu = 0.5 allows at 1 N. Without the stabilization sweep the point still
    // slides from its second step; it holds only with contacts made afresh
    // each step as well (twirl's default, `contact_recycling = false`,
    // under which the line holds and, with the sweep, the point still
    // slides). If rapier changes this, the planar default is to be
    // re-measured.
    let recycled = |c: &mut SimConfig| c.physics.contact_recycling = true;
    let line = loading_friction(recycled);
    assert!(line[0].0 > 0.1 && line[0].1 < 3e-3, "{line:?}");
    let slides = |c: &[(f32, f32)]| c.iter().all(|&(t, v)| t < 0.01 && v > 5e-3);
    let holds = |c: &[(f32, f32)]| c.iter().all(|&(_, v)| v < 3e-3);
    let disc = loading_friction(|c| {
        recycled(c);
        c.physics.planar_engine = PlanarEngine::Rapier2d;
    });
    assert!(slides(&disc), "{disc:?}");
    let point_3d = loading_friction(|c| {
        recycled(c);
        c.hand.fingertip_line_length_m = 0.0;
    });
    assert!(slides(&point_3d), "{point_3d:?}");
    let unstabilized = |c: &mut SimConfig| {
        c.physics.planar_engine = PlanarEngine::Rapier2d;
        c.physics.stabilization_iterations = 0;
    };
    let recycled_unstabilized = loading_friction(|c| {
        recycled(c);
        unstabilized(c);
    });
    assert!(
        recycled_unstabilized[2].1 > 5e-3,
        "{recycled_unstabilized:?}"
    );
    let fresh = loading_friction(unstabilized);
    assert!(fresh[0].0 > 0.1 && holds(&fresh), "{fresh:?}");
    // The defaults (contacts afresh, the sweep on): the line holds, the
    // disc and the lone point still slide.
    let line = loading_friction(|_| {});
    assert!(line[0].0 > 0.1 && holds(&line), "{line:?}");
    let disc = loading_friction(|c| c.physics.planar_engine = PlanarEngine::Rapier2d);
    assert!(slides(&disc), "{disc:?}");
    let point_3d = loading_friction(|c| c.hand.fingertip_line_length_m = 0.0);
    assert!(slides(&point_3d), "{point_3d:?}");
}
