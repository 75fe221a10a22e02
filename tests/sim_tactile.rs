//! Tactile sensing in a real run of the paper gait: the fingertips' sensor
//! model feeds the controller, which reads nothing else of the contacts.
//! What each use of the reports changes is measured in the README's tactile
//! section; these tests pin what must hold whatever the numbers: a sensor
//! that feels nothing changes nothing, and the default uses leave the twirl
//! as the open-loop run has it, the pose estimate no worse.

use twirl_sim::{
    FailureLimits, GaitSettings, SimConfig, Simulation, TactileConfig, TactileUses, TwirlController,
};

mod support;
use support::paper_scene;

/// Runs the paper gait on `config` with `gait`'s settings for `seconds`.
fn run(config: &SimConfig, gait: &GaitSettings, seconds: f64) -> Simulation<TwirlController> {
    let scene = twirl_sim::Scene::new(config).unwrap();
    let controller = TwirlController::for_gait(&scene, config, gait, 1e-3).unwrap();
    let mut sim = Simulation::new(config, controller, FailureLimits::default()).unwrap();
    while sim.failure().is_none() && sim.scene().time_s() < seconds {
        sim.step();
    }
    sim
}

fn with_tactile(config: &SimConfig, tactile: TactileConfig) -> SimConfig {
    let mut config = config.clone();
    config.hand.tactile = Some(tactile);
    config
}

/// Every use that falls back on the open-loop behaviour without a report
/// on (the servo's contact, the estimate's landings), and a threshold no
/// contact reaches: the run is the open-loop one, bit for bit.
#[test]
fn a_sensor_that_feels_nothing_leaves_the_twirl_bit_for_bit() {
    let open = paper_scene(twirl_sim::Mode::Planar);
    let numb = with_tactile(
        &open,
        TactileConfig {
            threshold_n: 1e6,
            ..TactileConfig::default()
        },
    );
    let gait = GaitSettings {
        tactile: TactileUses {
            servo_contact: true,
            land_on_touch: false,
            estimate_on_touch: false,
        },
        ..GaitSettings::default()
    };
    let a = run(&open, &GaitSettings::default(), 5.8);
    let b = run(&numb, &gait, 5.8);
    assert_eq!(a.regrasps().len(), 3, "{:?}", a.failure());
    assert_eq!(b.tactile_report().unwrap().contacts, [None; 3]);
    assert_eq!(a.regrasps(), b.regrasps());
    assert_eq!(a.scene().bar_pose(), b.scene().bar_pose());
}

/// The default uses (the estimate anchors a landing finger once it is
/// felt; the servo and the gait as without a sensor) twirl exactly as the
/// open-loop run, and the estimate is no worse. With the roll's hold
/// damped, the open-loop landings end with the pusher on its face, so the
/// estimate anchors it at the same moment either way (earlier, with the
/// hold shaking, a landing bounced off and the sensor halved the angle's
/// error).
#[test]
fn the_default_uses_keep_the_twirl_and_the_estimate() {
    let open = paper_scene(twirl_sim::Mode::Planar);
    let felt = with_tactile(&open, TactileConfig::default());
    let gait = GaitSettings::default();
    let a = run(&open, &gait, 5.8);
    let b = run(&felt, &gait, 5.8);
    assert_eq!(a.regrasps(), b.regrasps());
    assert_eq!(a.regrasps().len(), 3, "{:?}", a.failure());
    let error = |sim: &Simulation<TwirlController>| sim.summary().pose_estimate_error.unwrap();
    let (blind, sensed) = (error(&a), error(&b));
    assert!(
        sensed.angle_rad.rms <= 1.01 * blind.angle_rad.rms,
        "{sensed:?} against {blind:?}"
    );
    assert!(
        sensed.across_m.rms <= 1.01 * blind.across_m.rms,
        "{sensed:?} against {blind:?}"
    );
}

/// The open-loop landing ends with the pusher on its face: with the
/// roll's hold damped (`gait.paper.damping_ns_per_m`, 5 N s/m) the
/// landing finger no longer strikes a shaking bar and bounces off, as it
/// did at 2 N s/m in every landing, so waiting for the sensor to feel the
/// bar (`land_on_touch`) waits for nothing.
#[test]
fn open_loop_landings_end_with_the_pusher_on_its_face() {
    use twirl_servo::gait::Phase;
    let config = paper_scene(twirl_sim::Mode::Planar);
    let scene = twirl_sim::Scene::new(&config).unwrap();
    let gait = GaitSettings::default();
    let controller = TwirlController::for_gait(&scene, &config, &gait, 1e-3).unwrap();
    let mut sim = Simulation::new(&config, controller, FailureLimits::default()).unwrap();
    let (mut landings, mut on, mut on_in_slip) = (0, 0, 0);
    let mut phase = Phase::Lift;
    while sim.failure().is_none() && sim.scene().time_s() < 5.8 {
        sim.step();
        let paper = sim.controller().paper_gait().unwrap();
        let h = paper.roles().h;
        let touching = sim.scene().contacts()[h].touching;
        if phase == Phase::Land && paper.phase() == Phase::Slip {
            landings += 1;
            on += usize::from(touching);
        }
        if paper.phase() == Phase::Slip && paper.phase_time_s() > 0.1 && touching {
            on_in_slip += 1;
        }
        phase = paper.phase();
    }
    assert_eq!(landings, 3);
    assert_eq!(on, 3, "pusher on its face at the slip's start");
    assert!(
        on_in_slip > 100,
        "and on it in the slip: {on_in_slip} steps"
    );
}
