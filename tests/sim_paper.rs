//! The paper's twirl in the simulator: Figure 3-3's operations, the bar
//! turned by the roll about the next higher finger and by the pusher's
//! slip, with the hand started in the gait's pattern (as `twirl sim` does).

use twirl_servo::gait::Phase;
use twirl_sim::{BarShape, GaitSettings, Mode, RegraspRecord, Scene, SimConfig, Summary};

mod support;
use support::{paper_scene, paper_scene_of, paper_simulation, paper_simulation_with};

fn twirl(config: &SimConfig, seconds: f64, regrasps: usize) -> Summary {
    twirl_within(config, seconds, regrasps, 0.0)
}

/// [`twirl`] with fingers pressing on each other above `finger_collision_n`
/// ending the run (the command line's 0.05 N; 0 leaves it off).
fn twirl_within(
    config: &SimConfig,
    seconds: f64,
    regrasps: usize,
    finger_collision_n: f32,
) -> Summary {
    paper_simulation(config, finger_collision_n).run(seconds, regrasps)
}

/// The pusher of regrasp `index` (1 for the first): the roles start at
/// H = 2, P = 1, Q = 0 and pass on (H takes Q's, P H's, Q P's).
fn pusher_of(index: u32) -> usize {
    [2, 0, 1][(index as usize - 1) % 3]
}

/// What every completed paper regrasp shows: about 60 degrees, most of it
/// from the roll; a slip phase with section 2's labels, the pusher being
/// the finger brought around; the Figure 2-3 turn small and forward.
/// `other_limit_deg` bounds the rest (lift, landing): in 3D the landing
/// finger presses a free bar, which turns up to about 7 degrees then.
fn assert_paper_regrasp(r: &RegraspRecord, other_limit_deg: f64) {
    assert!((45.0..75.0).contains(&r.rotation_deg), "{r:?}");
    assert!((40.0..66.0).contains(&r.roll_rotation_deg), "{r:?}");
    let labels = r.labels.expect("every paper regrasp has a slip phase");
    let pusher = pusher_of(r.index);
    assert_eq!(labels.pusher, pusher, "{r:?}");
    // The fixed finger is the pivot the pusher came down behind.
    assert_eq!(labels.fixed, [1, 2, 0][(r.index as usize - 1) % 3], "{r:?}");
    assert!((-4.0..12.0).contains(&r.slip_phase_rotation_deg), "{r:?}");
    // The rest (lift, landing) is a few degrees either way.
    assert!(r.other_rotation_deg.abs() < other_limit_deg, "{r:?}");
}

/// What the paper's slip shows in a regrasp: the pusher is the finger
/// that slid, and the bar's turn from its first contact is at least the
/// issue's 5 degrees and within max(1 degree, 30 %) of eq 13's. Returns
/// the turn and eq 13's, degrees.
fn assert_the_pushers_slip_follows_eq_13(r: &RegraspRecord) -> (f64, f64) {
    assert_eq!(r.slipped_finger, Some(pusher_of(r.index)), "{r:?}");
    let beta = f64::from(*r.predicted_slip_rotation_deg.as_ref().unwrap());
    let turn = r.slip_phase_rotation_deg;
    assert!(turn >= 5.0, "{r:?}");
    assert!((turn - beta).abs() <= f64::max(1.0, 0.3 * beta), "{r:?}");
    (turn, beta)
}

#[test]
fn planar_the_paper_gait_turns_a_revolution_by_roll_and_slip() {
    let config = paper_scene(Mode::Planar);
    let s = twirl(&config, 12.0, 6);
    assert!(s.regrasps.len() >= 4, "{:?}", s.failure);
    for r in &s.regrasps {
        assert_paper_regrasp(r, 6.0);
    }
    let roll: f64 = s.regrasps.iter().map(|r| r.roll_rotation_deg).sum();
    let slip: f64 = s.regrasps.iter().map(|r| r.slip_phase_rotation_deg).sum();
    let total: f64 = s.regrasps.iter().map(|r| r.rotation_deg).sum();
    // What moves the bar: the roll, then the slip (README's measured split).
    assert!(
        roll > 0.8 * total && slip > 0.0,
        "roll {roll} slip {slip} of {total}"
    );
    // The pusher is the finger that slides most in most slips.
    let pusher_slid = s
        .regrasps
        .iter()
        .filter(|r| r.slipped_finger == Some(pusher_of(r.index)))
        .count();
    assert!(2 * pusher_slid >= s.regrasps.len(), "{:?}", s.regrasps);
    // The bar turns in place: the pivot carries it round the centre
    // estimate, well inside the hand's reach (where it would be dropped).
    let reach = Scene::new(&config).unwrap().setup().reach_slack_m();
    assert!(reach > 0.03 && reach < 0.06, "{reach}");
    assert!(s.max_excursion_m < 0.015, "{}", s.max_excursion_m);
}

#[test]
fn planar_defaults_twirl_two_revolutions_without_a_failure() {
    // The command line's run: 12 regrasps, fingers never pressing on each
    // other, each regrasp 60 +- 10 degrees with at least 98 % of it from
    // the roll and the slip (measured 99.4-99.9 %).
    let config = paper_scene(Mode::Planar);
    let start = Scene::new(&config).unwrap().bar_pose().position;
    let s = twirl_within(&config, 24.0, 12, 0.05);
    assert_eq!(s.regrasps.len(), 12, "{:?}", s.failure);
    assert!(s.failure.is_none(), "{:?}", s.failure);
    for r in &s.regrasps {
        assert!((50.0..70.0).contains(&r.rotation_deg), "{r:?}");
        let moved = r.roll_rotation_deg + r.slip_phase_rotation_deg;
        assert!(moved >= 0.98 * r.rotation_deg, "{r:?}");
    }
    // The paper's slip in every regrasp: section 2's finger 1 (the pusher)
    // is the finger that slides, and F3theta chosen at the landing with eq
    // 13 (on the grasp the joint sensors show) makes eq 13 apply each time.
    // Measured from the pusher's first contact, the turn is at least the
    // issue's 5 degrees (5.9-6.9) and within its max(1 degree, 30 %) of
    // eq 13's (6.1-6.3, with the fingertips' radius: F1r along the line
    // between the centres, the bar turning about the fixed finger's
    // centre) in every regrasp (30 of 30 over 30 regrasps; with rapier's
    // contact recycling, which the default turns off, 10 of 12 with the
    // earlier design: crates/twirl-sim/README.md, "Contact recycling").
    // The pusher slides 4.2-5.2 mm, 0.81-1.03 of eq 13's 4.9-5.3 mm and
    // within max(0.5 mm, 30 %) of it in every regrasp; 0.87-0.91 of it
    // for the turn it makes (scaled linearly from the predicted turn,
    // exact to 2 % at these few degrees).
    for r in &s.regrasps {
        let (turn, beta) = assert_the_pushers_slip_follows_eq_13(r);
        let predicted = f64::from(r.predicted_slide_m.unwrap());
        let slide = f64::from(r.slide_m[pusher_of(r.index)]);
        assert!(
            (slide - predicted).abs() <= f64::max(5e-4, 0.3 * predicted),
            "{r:?}"
        );
        let eq13 = predicted * turn / beta;
        assert!((slide - eq13).abs() < 0.2 * eq13, "{r:?}");
        // The fixed and the disturbance fingers hardly slide (measured
        // 0.015 mm at most; the paper's "always the finger with its force
        // directed to the fixed finger").
        let labels = r.labels.unwrap();
        for f in [labels.fixed, labels.disturbance] {
            assert!(r.slide_m[f] < 0.0001, "{r:?}");
        }
    }
    // Each revolution, the first from the starting grasp included, leaves
    // the bar's centre under 1 mm from where the last left it (measured
    // 0.38 and 0.11 mm; over 30 regrasps 0.38, 0.11, 0.00, 0.10 and 0.03):
    // each roll aims the centre estimate ahead of the landing and slip's
    // displacement, learnt in each regrasp's own frame, and the pivot,
    // held in the world, puts it there (twirl-servo's gait docs, "Where
    // each regrasp leaves the bar"). Every regrasp ends within 1 mm of the
    // start too (the slip's own swing, about 3 mm, taken back by the next
    // roll's aim); the first, aimed at the start, ends 3 mm off.
    let end_of = |k: usize| nalgebra::Vector3::from(s.regrasps[k].position_m);
    assert!((end_of(5) - start).norm() < 0.001, "{:?}", s.regrasps);
    assert!((end_of(11) - end_of(5)).norm() < 0.001, "{:?}", s.regrasps);
    for k in 1..12 {
        assert!((end_of(k) - start).norm() < 0.001, "{k}: {:?}", s.regrasps);
    }
    assert!(s.max_excursion_m < 0.004, "{}", s.max_excursion_m);
}

/// Without the aim (the rolls aimed at the start, the pivot held only by
/// its direction from the roller: the gait's earlier design of the hold)
/// the landing and the slip move the bar the same way in every regrasp's
/// frame, so the regrasps end at three places 4-6 mm round the start, a
/// half turn repeating them, and the first revolution ends 5.1 mm off
/// (measured; the second 0.16 mm). The pivot's world hold alone leaves
/// 1.7 mm; the learnt aim takes the rest.
#[test]
fn without_the_aim_the_first_revolution_ends_millimetres_off() {
    let config = paper_scene(Mode::Planar);
    let start = Scene::new(&config).unwrap().bar_pose().position;
    let mut gait = GaitSettings::default();
    gait.paper.centre_gain_per_s = 0.0;
    gait.paper.home_learning = 0.0;
    let run = |gait: &GaitSettings| paper_simulation_with(&config, 0.05, gait, 1e-3).run(12.0, 6);
    let held = run(&gait);
    gait.paper.pivot_world_hold = false;
    let earlier = run(&gait);
    for (s, least) in [(&held, 0.0012), (&earlier, 0.004)] {
        assert_eq!(s.regrasps.len(), 6, "{:?}", s.failure);
        let end = nalgebra::Vector3::from(s.regrasps[5].position_m);
        assert!((end - start).norm() > least, "{:?}", s.regrasps);
    }
}

#[test]
fn eq_13_is_predicted_from_the_commanded_load_at_the_landing() {
    // The prediction uses the contacts at the landing and the forces the
    // gait commands for the slip (F1r toward the fixed finger, F3), so it
    // exists whenever the commanded pusher would slip; measured and
    // predicted turns are both a few degrees.
    let config = paper_scene(Mode::Planar);
    let s = twirl(&config, 6.0, 3);
    let predicted: Vec<f32> = s
        .regrasps
        .iter()
        .filter_map(|r| r.predicted_slip_rotation_deg.as_ref().ok().copied())
        .collect();
    assert!(!predicted.is_empty(), "{:?}", s.regrasps);
    for p in predicted {
        assert!((0.0..15.0).contains(&p), "{p}");
    }
    for r in &s.regrasps {
        if let Err(why) = &r.predicted_slip_rotation_deg {
            assert!(!why.is_empty());
        }
    }
}

#[test]
fn three_d_the_paper_gait_twirls_with_the_bar_free() {
    // Free to move and yaw, the bar turns as in the plane: the pusher
    // slides in every regrasp, each slip turns the bar at least 5 degrees
    // and within max(1 degree, 30 %) of eq 13 (measured 5.8-6.3 degrees
    // against 6.0-6.3 over 12 regrasps), and the roll and the slip make at
    // least 98 % of each turn (measured 99.4-99.8 %).
    let config = paper_scene(Mode::ThreeD);
    let s = twirl(&config, 8.0, 4);
    assert_eq!(s.regrasps.len(), 4, "{:?}", s.failure);
    for r in &s.regrasps {
        assert_paper_regrasp(r, 8.0);
        assert_the_pushers_slip_follows_eq_13(r);
        let moved = r.roll_rotation_deg + r.slip_phase_rotation_deg;
        assert!(moved >= 0.98 * r.rotation_deg, "{r:?}");
    }
}

/// The two-finger hold's shake in the roll over the first `regrasps`
/// regrasps with the set points' damping `damping_ns_per_m`: the bar's
/// angular velocity about its axis less its 50 ms running mean, RMS over
/// every step of the roll phases, rad/s.
fn roll_wobble(config: &SimConfig, damping_ns_per_m: f32, regrasps: usize) -> f64 {
    roll_wobble_at(config, damping_ns_per_m, 1e-3, regrasps)
}

/// [`roll_wobble`] with the servo ticking every `period_s` (on the
/// physics step of `config`).
fn roll_wobble_at(
    config: &SimConfig,
    damping_ns_per_m: f32,
    period_s: f32,
    regrasps: usize,
) -> f64 {
    let mut gait = GaitSettings::default();
    gait.paper.damping_ns_per_m = damping_ns_per_m;
    let mut sim = paper_simulation_with(config, 0.0, &gait, period_s);
    let dt = config.physics.dt_s;
    let (mut mean, mut sum, mut n) = (0.0f64, 0.0f64, 0u32);
    while sim.failure().is_none() && sim.regrasps().len() < regrasps && sim.scene().time_s() < 10.0
    {
        sim.step();
        if sim.controller().paper_gait().unwrap().phase() == Phase::Roll {
            let w = f64::from(sim.scene().bar_pose().angular_velocity.z);
            mean += (w - mean) * f64::from(dt) / 0.05;
            sum += (w - mean).powi(2);
            n += 1;
        }
    }
    assert!(sim.failure().is_none() && n > 0, "{:?}", sim.failure());
    (sum / f64::from(n)).sqrt()
}

#[test]
fn the_rolls_two_finger_hold_does_not_shake() {
    // The roll turns the bar at about 1 rad/s. With the set points damped
    // at 2 N s/m (the gait's former default) the hold shook at about 22 Hz
    // from the second regrasp on, its swing growing through each roll to 4
    // rad/s (1.2 rad/s RMS about the running mean); at 3 it is gone
    // (0.18) and at the default 5 too (0.14 rad/s RMS, the roll's own
    // ramps).
    let config = paper_scene(Mode::Planar);
    let shaken = roll_wobble(&config, 2.0, 3);
    assert!(shaken > 1.0, "{shaken} rad/s");
    assert_eq!(GaitSettings::default().paper.damping_ns_per_m, 5.0);
    for damping in [3.0, 5.0] {
        let steady = roll_wobble(&config, damping, 3);
        assert!(steady < 0.3, "{damping} N s/m: {steady} rad/s");
    }
}

#[test]
fn a_smaller_fingertip_lands_nearer_and_slips_in_every_regrasp() {
    // At r_f 3 mm the pusher lands 12 mm behind the pivot (9 mm plus
    // r_f), and every slip turns the bar 5.7-6.8 degrees (measured over
    // 12 regrasps), within eq 13's tolerance; landing 14 mm behind, as at
    // 5 mm, the pusher stopped slipping in the third regrasp and the run
    // ended in a finger collision in the fifth.
    let mut config = SimConfig::for_mode(Mode::Planar);
    config.hand.fingertip_radius_m = 0.003;
    let s = twirl_within(&paper_scene_of(config), 12.0, 6, 0.05);
    assert_eq!(s.regrasps.len(), 6, "{:?}", s.failure);
    for r in &s.regrasps {
        assert_the_pushers_slip_follows_eq_13(r);
    }
}

#[test]
fn a_roller_kept_within_its_reach_keeps_every_slip() {
    // At r_f 4.5 mm the roller's creep along its face each roll (r_f times
    // its turn against the bar, which its distal link bounds) falls short
    // of a 2.4 mm end ahead of the pivot: the next pusher gets less room,
    // its slip ends short, and regrasp by regrasp the slips fade (measured:
    // under a degree from the sixth regrasp on). The design's end for that
    // radius (PaperConfig::roller_end_ahead_for, 1.1 mm) keeps the roller
    // off its bound, and every slip follows eq 13 (measured 5.8-6.9
    // degrees over 12 regrasps).
    let mut config = SimConfig::for_mode(Mode::Planar);
    config.hand.fingertip_radius_m = 0.0045;
    let config = paper_scene_of(config);
    let s = twirl_within(&config, 24.0, 12, 0.05);
    assert_eq!(s.regrasps.len(), 12, "{:?}", s.failure);
    for r in &s.regrasps {
        assert_the_pushers_slip_follows_eq_13(r);
    }
    let mut gait = GaitSettings::default();
    gait.paper.roller_end_ahead_m = 0.0024;
    let far = paper_simulation_with(&config, 0.05, &gait, 1e-3).run(24.0, 12);
    assert_eq!(far.regrasps.len(), 12, "{:?}", far.failure);
    let faded = far.regrasps[6..]
        .iter()
        .filter(|r| r.slip_phase_rotation_deg < 1.0)
        .count();
    assert!(faded >= 3, "{:?}", far.regrasps);
}

#[test]
fn the_rectangle_twirls_sixty_degrees_a_regrasp() {
    // Sixty degrees a regrasp follows from the role cycle, not the
    // hexagon: one parallel face pair is held for good and is back at its
    // world angle (its two faces swapped) after half a turn, when the three
    // roles are back too, three regrasps later. The 60 x 40 mm rectangle,
    // pinched across its 40 mm, twirls so (measured 57-62 degrees each).
    let mut config = SimConfig::for_mode(Mode::Planar);
    config.bar.shape = BarShape::Rectangle {
        width_m: 0.06,
        height_m: 0.04,
    };
    let s = twirl_within(&paper_scene_of(config), 12.0, 6, 0.05);
    assert_eq!(s.regrasps.len(), 6, "{:?}", s.failure);
    for r in &s.regrasps {
        assert!((r.rotation_deg - 60.0).abs() < 10.0, "{r:?}");
        assert_eq!(r.slipped_finger, Some(pusher_of(r.index)), "{r:?}");
    }
}

/// The largest slide of the fixed and the disturbance fingers over the
/// first `regrasps` slips, m, with the set points damped at
/// `damping_ns_per_m`, the servo ticking every `period_s` on a physics
/// step of `dt_s`.
fn other_fingers_slide(damping_ns_per_m: f32, period_s: f32, dt_s: f32, regrasps: usize) -> f32 {
    let mut config = paper_scene(Mode::Planar);
    config.physics.dt_s = dt_s;
    let mut gait = GaitSettings::default();
    gait.paper.damping_ns_per_m = damping_ns_per_m;
    let s =
        paper_simulation_with(&config, 0.0, &gait, period_s).run(2.0 * regrasps as f64, regrasps);
    assert_eq!(s.regrasps.len(), regrasps, "{:?}", s.failure);
    s.regrasps
        .iter()
        .map(|r| {
            let l = r.labels.unwrap();
            r.slide_m[l.fixed].max(r.slide_m[l.disturbance])
        })
        .fold(0.0, f32::max)
}

#[test]
fn the_shake_is_the_dampings_not_the_servo_rates() {
    // Twice the servo rate on half the physics step does not cure the 2 N
    // s/m shake (measured 0.97 rad/s RMS at 2 kHz, seven times the steady
    // hold's; 1.2 at 1 kHz); at 5 N
    // s/m half the servo rate keeps the hold as steady as at 1 kHz (0.14
    // rad/s). Held in the world, the pivot keeps the fixed and the
    // disturbance fingers from sliding in the slips even under the shake
    // (0.03 mm at 2 N s/m; held only by its direction from the roller,
    // the gait's earlier pivot let them slide up to 0.6 mm).
    let mut fast = paper_scene(Mode::Planar);
    fast.physics.dt_s = 0.5e-3;
    let shaking_fast = roll_wobble_at(&fast, 2.0, 0.5e-3, 3);
    assert!(shaking_fast > 0.6, "2 N s/m at 2 kHz: {shaking_fast} rad/s");
    let steady_slow = roll_wobble_at(&paper_scene(Mode::Planar), 5.0, 2e-3, 3);
    assert!(steady_slow < 0.3, "5 N s/m at 500 Hz: {steady_slow} rad/s");
    let slide = other_fingers_slide(2.0, 1e-3, 1e-3, 3);
    assert!(slide < 0.1e-3, "2 N s/m: the others slid {slide} m");
}

#[test]
fn at_the_papers_pace_the_same_regrasps_take_five_times_longer() {
    // `gait.paper.pace` 8 / 1.5 (what `--preset paper` sets): every phase
    // taken 5.33 times slower, the regrasps as before, each about 8 s as
    // the paper's were.
    let config = paper_scene(Mode::Planar);
    let quick = twirl(&config, 5.0, 2);
    let mut gait = GaitSettings::default();
    gait.paper.pace = 8.0 / 1.5;
    let slow = paper_simulation_with(&config, 0.05, &gait, 1e-3).run(25.0, 2);
    assert!(
        slow.failure.is_none() && slow.regrasps.len() == 2,
        "{slow:?}"
    );
    for (q, s) in quick.regrasps.iter().zip(&slow.regrasps) {
        assert_paper_regrasp(s, 6.0);
        assert_the_pushers_slip_follows_eq_13(s);
        let (tq, ts) = (q.end_s - q.start_s, s.end_s - s.start_s);
        assert!((6.0..9.0).contains(&ts), "{ts} s");
        // The slip ends when the bar stops, which the pace does not slow.
        assert!((4.0..6.0).contains(&(ts / tq)), "{ts} s against {tq} s");
        assert!((s.rotation_deg - q.rotation_deg).abs() < 2.0, "{q:?} {s:?}");
    }
}
