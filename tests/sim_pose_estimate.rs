//! The bar's pose estimated from the joint sensors alone, beside the paper
//! gait in a real run, scored against ground truth: what is observable
//! (the angle with two fingers on one face, the centre across the held
//! faces) stays close; what is not (the centre along them) is reckoned and
//! drifts, and is reported apart.

use twirl_sim::{
    FailureLimits, GaitSettings, HandController, Mode, Scene, SimConfig, Simulation,
    TwirlController,
};

mod support;
use support::{paper_scene, paper_simulation};

#[test]
fn the_estimate_follows_the_bar_where_the_fingertips_see_it() {
    for mode in [Mode::Planar, Mode::ThreeD] {
        let config = paper_scene(mode);
        let mut sim = paper_simulation(&config, 0.0);
        let mut three_down_worst_deg: f32 = 0.0;
        let mut slip_since: Option<f64> = None;
        while sim.failure().is_none() && sim.regrasps().len() < 3 && sim.scene().time_s() < 6.0 {
            sim.step();
            let progress = sim.controller().progress();
            let Some(estimate) = progress.object_estimate else {
                continue;
            };
            // In the slip all three fingers are down, two on one face: the
            // angle is measured, not reckoned. Counted from 50 ms in: the
            // estimate takes the gait's word that the pusher landed, and a
            // landing that times out leaves it up to a millimetre off its
            // face until it presses on (degrees of error for those ticks).
            if progress.slip_phase.is_none() {
                slip_since = None;
            } else if slip_since.is_none() {
                slip_since = Some(sim.scene().time_s());
            }
            if progress.slip_phase.is_some() && estimate.touching == 3 {
                let truth = twirl_sim::object_pose::planar_truth(
                    &sim.scene().bar_pose(),
                    sim.tracker().rotation() as f32,
                );
                let error = estimate.error_against(&truth);
                if sim.scene().time_s() - slip_since.unwrap_or(f64::MAX) >= 0.05 {
                    three_down_worst_deg =
                        three_down_worst_deg.max(error.angle_rad.to_degrees().abs());
                }
            }
        }
        let s = sim.summary();
        assert!(s.regrasps.len() >= 3, "{mode:?}: {:?}", s.failure);
        let e = s
            .pose_estimate_error
            .expect("the paper gait keeps an estimate");
        assert!(e.samples > 1000, "{mode:?}: {e:?}");
        assert!(
            three_down_worst_deg < 0.5,
            "{mode:?}: {three_down_worst_deg}"
        );
        // Across the faces: measured each tick from the face separation
        // (measured 0.01 mm at worst).
        assert!(e.across_m.worst < 0.1e-3, "{mode:?}: {e:?}");
        // The angle over the whole run, the two-finger roll included (where
        // it is reckoned from the rolling contacts): measured 0.07 degree
        // RMS, 0.10 at worst (0.04 and 0.07 with each fingertip contact
        // solved twice, before `physics.dedupe_fingertip_contacts`). The roll reckons it from both contacts'
        // places, so each regrasp anchors the last slip's pusher afresh
        // from the fixed finger (twirl-sim's `PoseTracking`): carried by
        // the rolling model through its slide, its place was off by the
        // slide, and the roll's angle by 7-13 degrees (9.3 RMS).
        assert!(e.angle_rad.worst.to_degrees() < 0.5, "{mode:?}: {e:?}");
        // Along the faces nothing observes the centre: it is reckoned, and
        // its error is reported, not hidden in the others.
        assert!(
            e.along_m.worst.is_finite() && e.along_m.worst > 0.0,
            "{mode:?}: {e:?}"
        );
    }
}

#[test]
fn the_sweep_gait_keeps_no_estimate() {
    let config = SimConfig::for_mode(Mode::Planar);
    let scene = Scene::new(&config).unwrap();
    let controller = TwirlController::for_gait(
        &scene,
        &config,
        &GaitSettings {
            kind: twirl_sim::GaitKind::Sweep,
            ..GaitSettings::default()
        },
        1e-3,
    )
    .unwrap();
    let mut sim = Simulation::new(&config, controller, FailureLimits::default()).unwrap();
    for _ in 0..200 {
        sim.step();
    }
    assert!(sim.controller().progress().object_estimate.is_none());
    assert!(sim.summary().pose_estimate_error.is_none());
}
