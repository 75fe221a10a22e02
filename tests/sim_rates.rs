//! The slowest servo rate the paper gait survives is the sampled servo's
//! (twirl-servo's `SampledAxis`): its stiffest hold, the pivot's 800 N/m
//! (`PaperConfig::hold_stiffness_n_per_m`), needs damping above `k T / 2`
//! and below `2 m / T`, m the fingertip's mass in its lightest direction.
//! With the default 2 N s/m that is a period under 2 b / k = 5 ms (200
//! Hz); more damping widens it until `T = 2 sqrt(m / k)`, about 8 ms here,
//! and nothing holds beyond (README, "The paper's rates").

use twirl_servo::force_servo::SampledAxis;
use twirl_sim::{GaitSettings, Mode, Summary};

mod support;
use support::{paper_scene, paper_simulation_with};

/// The pivot's hold stiffness, N/m (the paper gait's default).
const HOLD_N_PER_M: f32 = 800.0;

/// The default twirl with the servo's damping `damping` (N s/m) and the
/// controller ticking at `rate_hz`, up to `regrasps` regrasps or `seconds`.
fn twirl_at(rate_hz: f32, damping: f32, seconds: f64, regrasps: usize) -> Summary {
    let config = paper_scene(Mode::Planar);
    let mut gait = GaitSettings::default();
    gait.paper.damping_ns_per_m = damping;
    paper_simulation_with(&config, 0.05, &gait, 1.0 / rate_hz).run(seconds, regrasps)
}

#[test]
fn below_the_holds_damping_bound_the_bar_is_lost() {
    // 175 Hz: k T / 2 = 2.3 N s/m, past the default 2.
    let axis = SampledAxis {
        stiffness_n_per_m: HOLD_N_PER_M,
        damping_ns_per_m: 2.0,
        mass_kg: 0.014,
    };
    assert!(!axis.is_stable(1.0 / 175.0).unwrap());
    let s = twirl_at(175.0, 2.0, 3.0, 2);
    assert!(s.failure.is_some() && s.regrasps.is_empty(), "{s:?}");
    assert!(s.failure.as_ref().unwrap().time_s < 1.5, "{s:?}");
    // At 250 Hz (4 ms) the default is inside and the regrasp completes.
    assert!(axis.is_stable(1.0 / 250.0).unwrap());
    let s = twirl_at(250.0, 2.0, 2.5, 1);
    assert!(s.failure.is_none() && s.regrasps.len() == 1, "{s:?}");
}

#[test]
fn more_damping_buys_a_slower_servo_until_the_mass_bound() {
    // 175 Hz with 3.5 N s/m: above k T / 2, below 2 m / T for a fingertip
    // of 14 g or more.
    let s = twirl_at(175.0, 3.5, 5.0, 2);
    assert!(s.failure.is_none() && s.regrasps.len() == 2, "{s:?}");
    // 125 Hz (8 ms): no damping from 1.5 to 5 N s/m holds, as the window
    // closes at 2 sqrt(m / k) = 8.4 ms for 14 g.
    for damping in [1.5, 3.0, 5.0] {
        let s = twirl_at(125.0, damping, 2.0, 1);
        assert!(
            s.failure.is_some() && s.regrasps.is_empty(),
            "{damping}: {s:?}"
        );
    }
}
