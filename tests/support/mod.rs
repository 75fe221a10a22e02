//! Pieces shared by the simulator's integration tests (`mod support;`).

use twirl_sim::{ContactPlacement, HandLayoutKind, Mode, PinchGains, SimConfig};

/// Thumb and finger 2 opposed across the bar's middle on one line; finger
/// 3 parked 10 mm off the bar, held in place by stiffness. The thumb also
/// springs along its normal: a pure-force pinch is neutral along its own
/// axis and would wander; with the spring, equilibrium still demands equal
/// forces, so finger 2's commanded 1 N is what both must read.
pub fn two_finger_pinch(mode: Mode, layout: HandLayoutKind) -> (SimConfig, PinchGains) {
    let mut config = SimConfig::for_layout(mode, layout);
    let on = |face, along_m| ContactPlacement {
        face,
        along_m,
        z_m: 0.0,
    };
    config.hand.contacts = Some([on(0, 0.0), on(3, 0.0), on(3, -0.007)]);
    config.hand.placement_offset_m[2] = [0.0, 0.01, 0.0];
    let gains = PinchGains {
        normal_force: [1.0, 1.0, 0.0],
        normal_stiffness: [100.0, 0.0, 200.0],
        ..PinchGains::default()
    };
    (config, gains)
}
