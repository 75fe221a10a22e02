//! Pieces shared by the simulator's integration tests (`mod support;`).
// Each test binary compiles its own copy and uses only some of it.
#![allow(dead_code)]

use twirl_sim::{ContactPlacement, HandLayoutKind, Mode, PinchGains, SimConfig, Summary};

/// The hands the hold and loop tests run: the stand-in with the bar held
/// to the plane, and the Stanford/JPL finger with the bar free.
pub const HANDS: [(Mode, HandLayoutKind); 2] = [
    (Mode::Planar, HandLayoutKind::Planar),
    (Mode::ThreeD, HandLayoutKind::Axial),
];

/// A pinch of the thumb (face 0) against finger 2 (face 3), each `along_m`
/// from its face's midpoint; finger 3 on face 3 at `parked[0]` along,
/// lifted `parked[1]` off the bar and held in place by stiffness. The
/// thumb also springs along its normal: a pure-force pinch is neutral
/// along its own axis and would wander; with the spring, equilibrium still
/// demands equal forces, so finger 2's commanded 1 N is what both read.
pub fn opposed_pinch(
    mut config: SimConfig,
    along_m: [f32; 2],
    parked: [f32; 2],
) -> (SimConfig, PinchGains) {
    let on = |face, along_m| ContactPlacement {
        face,
        along_m,
        z_m: 0.0,
    };
    config.hand.contacts = Some([on(0, along_m[0]), on(3, along_m[1]), on(3, parked[0])]);
    config.hand.placement_offset_m[2] = [0.0, parked[1], 0.0];
    let gains = PinchGains {
        normal_force: [1.0, 1.0, 0.0],
        normal_stiffness: [100.0, 0.0, 200.0],
        ..PinchGains::default()
    };
    (config, gains)
}

/// Thumb and finger 2 opposed across the bar's middle on one line; finger
/// 3 parked 10 mm off the bar.
pub fn two_finger_pinch(mode: Mode, layout: HandLayoutKind) -> (SimConfig, PinchGains) {
    opposed_pinch(
        SimConfig::for_layout(mode, layout),
        [0.0; 2],
        [-0.007, 0.01],
    )
}

/// Pinch gains for carrying a load by friction: the thumb also springs
/// along its normal, so that the pinch pair does not wander across the
/// faces, and every finger is stiff sideways, so that the fingertips do
/// not ride along with the bar while their friction builds up.
pub fn load_bearing_gains() -> PinchGains {
    PinchGains {
        normal_stiffness: [100.0, 0.0, 0.0],
        tangential_stiffness: 800.0,
        ..PinchGains::default()
    }
}

/// Issue 4's planar target: no failure, at least 12 regrasps and 700
/// degrees, each regrasp within 10 degrees of 60, under 1 mm of net
/// translation a revolution.
pub fn assert_planar_target(s: &Summary) {
    assert_eq!(s.failure, None, "{s:?}");
    assert!(s.regrasps.len() >= 12 && s.rotation_deg >= 700.0, "{s:?}");
    for r in &s.regrasps {
        assert!((r.rotation_deg - 60.0).abs() <= 10.0, "{r:?}");
    }
    let per_rev = s.translation_per_revolution_m.unwrap();
    assert!(per_rev < 1e-3, "{} mm per revolution", per_rev * 1e3);
}

/// The scene `twirl sim` builds for the paper gait in `mode`: the
/// pattern's first contacts and distal leans.
pub fn paper_scene(mode: Mode) -> SimConfig {
    paper_scene_of(SimConfig::for_mode(mode))
}

/// [`paper_scene`] from `config`'s bar and hand.
pub fn paper_scene_of(mut config: SimConfig) -> SimConfig {
    let settings = twirl_sim::GaitSettings::default();
    let section = config.validate_fields().unwrap();
    config.hand.contacts = Some(
        twirl_sim::paper_contacts(&section, config.hand.fingertip_radius_m, &settings.paper)
            .unwrap(),
    );
    config.hand.distal_lean_deg = Some(twirl_sim::paper_leans(&settings.paper));
    config
}

/// The default gait's controller on `config`'s scene, in a simulation that
/// ends on the command line's failures (jam, wrong face) and on fingers
/// pressing on each other above `finger_collision_n` (0: never).
pub fn paper_simulation(
    config: &SimConfig,
    finger_collision_n: f32,
) -> twirl_sim::Simulation<twirl_sim::TwirlController> {
    paper_simulation_with(
        config,
        finger_collision_n,
        &twirl_sim::GaitSettings::default(),
        1e-3,
    )
}

/// [`paper_simulation`] with the gait settings `gait`, the controller
/// ticking every `period_s`.
pub fn paper_simulation_with(
    config: &SimConfig,
    finger_collision_n: f32,
    gait: &twirl_sim::GaitSettings,
    period_s: f32,
) -> twirl_sim::Simulation<twirl_sim::TwirlController> {
    let scene = twirl_sim::Scene::new(config).unwrap();
    let controller = twirl_sim::TwirlController::for_gait(&scene, config, gait, period_s).unwrap();
    let limits = twirl_sim::FailureLimits {
        jam_time_s: 3.0,
        wrong_face_deg: twirl_sim::WRONG_FACE_DEG,
        finger_collision_n,
        ..twirl_sim::FailureLimits::default()
    };
    twirl_sim::Simulation::new(config, controller, limits).unwrap()
}
