//! The hand holds the bar still by a Jacobian-transpose pinch (twirl-core's
//! eq 20), the contact-force readout agrees with statics, and a run is
//! bit-for-bit repeatable.

mod support;

use support::two_finger_pinch;
use twirl_sim::{BarTracker, HandLayoutKind, Mode, PinchGains, PinchHold, Scene, SimConfig};

/// Runs the pinch for `steps`, returning the scene, the tracker and the
/// bar's (x, y, z, twist) after every step as raw bits.
fn run_hold(
    config: &SimConfig,
    gains: PinchGains,
    steps: usize,
) -> (Scene, BarTracker, Vec<[u32; 4]>) {
    let mut scene = Scene::new(config).unwrap();
    let hold = PinchHold::new(scene.setup(), config.hand.layout, gains);
    let mut tracker = BarTracker::new(&scene.bar_pose());
    let mut trace = Vec::with_capacity(steps);
    for _ in 0..steps {
        let tau = hold.torques(&scene.joint_sensors());
        scene.set_joint_torques(&tau);
        scene.step();
        let p = scene.bar_pose();
        tracker.update(&p);
        trace.push([
            p.position.x.to_bits(),
            p.position.y.to_bits(),
            p.position.z.to_bits(),
            (tracker.rotation() as f32).to_bits(),
        ]);
    }
    (scene, tracker, trace)
}

#[test]
fn three_fingers_hold_the_bar_still_for_a_second_in_both_modes() {
    for (mode, layout) in support::HANDS {
        let config = SimConfig::for_layout(mode, layout);
        let gains = PinchGains::default();
        let (scene, tracker, _) = run_hold(&config, gains, 1000);
        assert!(
            tracker.max_translation() < 1e-4,
            "{mode}: bar moved {} mm",
            tracker.max_translation() * 1e3
        );
        assert!(
            tracker.rotation().abs().to_degrees() < 0.05,
            "{mode}: turned {} rad",
            tracker.rotation()
        );
        assert!(
            tracker.max_tilt().to_degrees() < 0.05,
            "{mode}: tilted {} rad",
            tracker.max_tilt()
        );
        for (f, c) in scene.contacts().iter().enumerate() {
            assert!(c.touching, "{mode} finger {f}");
            let commanded = gains.normal_force[f];
            assert!(
                (c.normal_force - commanded).abs() < 0.02 * commanded,
                "{mode} finger {f}: {} N for {commanded} N",
                c.normal_force
            );
            // A still grasp carries no tangential load to speak of.
            assert!(
                c.force_ratio() < 0.05,
                "{mode} finger {f}: T/N {}",
                c.force_ratio()
            );
            // The 3D hand's line contacts (four contact points along each
            // fingertip cylinder) creep at a few tenths of a mm/s while
            // the bar stays within 0.1 mm (measured 0.24 mm/s).
            let slip_limit = if mode == Mode::Planar { 1e-4 } else { 5e-4 };
            assert!(
                c.slip_velocity.norm() < slip_limit,
                "{mode} finger {f}: slip {}",
                c.slip_velocity.norm()
            );
            assert_eq!(c.link_force, 0.0);
            // The bar is pushed along each face's inward normal.
            assert!((c.normal - scene.setup().normals[f]).norm() < 1e-3);
        }
    }
}

#[test]
fn same_config_and_seed_give_bit_identical_runs() {
    let mut config = SimConfig::for_layout(Mode::ThreeD, HandLayoutKind::Axial);
    config.hand.placement_noise_m = 3e-4;
    config.seed = 42;
    let (_, _, a) = run_hold(&config, PinchGains::default(), 300);
    let (_, _, b) = run_hold(&config, PinchGains::default(), 300);
    assert_eq!(a, b);
    config.seed = 43;
    let (_, _, c) = run_hold(&config, PinchGains::default(), 300);
    assert_ne!(a, c, "a different seed places the fingers differently");
}

#[test]
fn a_two_finger_pinch_reads_back_the_commanded_normal_forces() {
    for (mode, layout) in support::HANDS {
        let (config, gains) = two_finger_pinch(mode, layout);
        let (scene, tracker, _) = run_hold(&config, gains, 500);
        let c = scene.contacts();
        assert!(!c[2].touching, "{mode}: the parked finger stays off");
        // In 3D the line contact's centre sits a few millimetres along the
        // distal link from the servo's assumed point, which changes the
        // force the same torques produce (section 4, eq 22): measured
        // 0.96 N for 1 N. The planar fingertip touches end-on, where the
        // servo assumes (measured 1.01 N).
        let tolerance = if mode == Mode::Planar { 0.02 } else { 0.05 };
        for (f, k) in c.iter().take(2).enumerate() {
            assert!(k.touching);
            assert!(
                (k.normal_force - 1.0).abs() < tolerance,
                "{mode} finger {f}: {} N",
                k.normal_force
            );
        }
        // Newton's third law on the bar: the two forces cancel.
        assert!((c[0].force + c[1].force).norm() < 0.01, "{mode}");
        // Two compliant fingers let the bar settle a little as the
        // contacts load up (measured: 0.4 mm and 1.6 degrees in planar).
        assert!(
            tracker.max_translation() < 1e-3,
            "{mode}: moved {} mm",
            tracker.max_translation() * 1e3
        );
        assert!(
            tracker.rotation().to_degrees().abs() < 3.0,
            "{mode}: turned {} deg",
            tracker.rotation().to_degrees()
        );
    }
}

#[test]
fn friction_readout_carries_the_weight() {
    // Gravity along -x, in the twirling plane: the three pinching fingers'
    // friction must hold the bar's weight, m g along +x.
    for (mode, layout) in support::HANDS {
        let mut config = SimConfig::for_layout(mode, layout);
        config.physics.gravity_m_s2 = [-9.81, 0.0, 0.0];
        let weight = config.bar.mass_kg * 9.81;
        let (scene, tracker, _) = run_hold(&config, support::load_bearing_gains(), 500);
        let c = scene.contacts();
        let total: nalgebra::Vector3<f32> = c.iter().map(|c| c.force).sum();
        assert!(
            (total.x - weight).abs() < 0.02 * weight,
            "{mode}: {total:?} for {weight} N"
        );
        assert!(
            total.y.abs() < 0.01 * weight && total.z.abs() < 0.01 * weight,
            "{mode}: {total:?}"
        );
        for (f, k) in c.iter().enumerate() {
            assert!(
                k.force_ratio() <= config.hand.friction[f] * 1.001,
                "{mode} finger {f}: T/N {}",
                k.force_ratio()
            );
        }
        assert!(
            tracker.max_translation() < 1e-3,
            "{mode}: sagged {} mm",
            tracker.max_translation() * 1e3
        );
    }
}

#[test]
fn an_overload_slips_every_contact_at_the_friction_limit() {
    // 40 m/s^2 along -x asks 2 N of friction from a grasp that can give
    // mu (1 + 0.5 + 0.5) = 1 N: the bar slides through the fingers. Over
    // its first 20 ms (4-6 mm of slide, still on its faces) every
    // sliding contact carries T/N = mu, never more. The fingertips chatter
    // on and off the sliding bar, and a step with an impact reads less:
    // rapier solves friction only in its unbiased sweep, so the part of
    // the normal impulse that corrects penetration carries none (the crate
    // docs' "Planar mode"). Hence two thirds of the sliding steps, not
    // all: measured 11 of 13, 9 of 10 and 10 of 14 planar (contacts made
    // afresh each step, the default), all of them in 3D.
    for (mode, layout) in support::HANDS {
        let mut config = SimConfig::for_layout(mode, layout);
        config.physics.gravity_m_s2 = [-40.0, 0.0, 0.0];
        let gains = support::load_bearing_gains();
        let mut scene = Scene::new(&config).unwrap();
        let hold = PinchHold::new(scene.setup(), config.hand.layout, gains);
        let mut sliding = [0usize; 3];
        let mut at_limit = [0usize; 3];
        for _ in 0..20 {
            scene.set_joint_torques(&hold.torques(&scene.joint_sensors()));
            scene.step();
            for (f, c) in scene.contacts().iter().enumerate() {
                let mu = config.hand.friction[f];
                assert!(c.force_ratio() <= mu * 1.001, "{mode} finger {f}: {c:?}");
                // The bar's surface runs -x past each fingertip, and
                // friction on the bar opposes it.
                if c.normal_force > 0.05 && c.slip_velocity.x < -0.01 {
                    sliding[f] += 1;
                    let friction = c.force - c.normal * c.normal_force;
                    let opposes = friction.dot(&c.slip_velocity) < 0.0;
                    at_limit[f] += usize::from(opposes && (c.force_ratio() - mu).abs() < 0.02);
                }
            }
        }
        for f in 0..3 {
            assert!(
                sliding[f] >= 6 && at_limit[f] * 3 >= sliding[f] * 2,
                "{mode} finger {f}: {} of {} sliding steps at the limit",
                at_limit[f],
                sliding[f]
            );
        }
    }
}

#[test]
fn each_fingertip_contact_is_solved_once_and_carries_the_same_load() {
    // The planar layout's distal link passes through its fingertip's line
    // and touched the bar at the same spot; its contacts there are dropped
    // before the solver (`physics.dedupe_fingertip_contacts`, on in
    // rapier3d). The hold is the same with one solve as with two: the same
    // normal forces read back, the bar as still.
    for mode in [Mode::Planar, Mode::ThreeD] {
        let hold = |dedupe| {
            let mut config = SimConfig::for_layout(mode, HandLayoutKind::Planar);
            config.physics.dedupe_fingertip_contacts = dedupe;
            run_hold(&config, PinchGains::default(), 500)
        };
        let (once, tracker, _) = hold(None);
        let (twice, _, _) = hold(Some(false));
        assert!(tracker.max_translation() < 1e-4, "{mode}");
        for f in 0..3 {
            let (a, b) = (once.finger_contact(f), twice.finger_contact(f));
            assert!(a.touching && b.touching, "{mode} finger {f}");
            // The link's end cap made two points more (measured: 3 points
            // a fingertip once, 5 twice).
            assert!(
                a.points < b.points && a.points > 0,
                "{mode} finger {f}: {} points once, {} twice",
                a.points,
                b.points
            );
            assert!(
                (a.normal_force - b.normal_force).abs() < 1e-3 * b.normal_force,
                "{mode} finger {f}: {} N once, {} N twice",
                a.normal_force,
                b.normal_force
            );
        }
    }
}
