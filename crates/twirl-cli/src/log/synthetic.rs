//! A synthetic run with known motion, for tests and demonstrations of the log and the
//! animation without the simulator.
//!
//! A hexagonal bar (4 cm across flats, 10 cm long) turns about world z at a constant rate
//! by a known angle; three fingers touch alternate faces at their centres and turn with it.
//! Finger 1 is in the air for the middle third of the run, finger 2 slips in the second
//! half, and the gait steps through three phases, one regrasp each.

use std::f64::consts::{FRAC_PI_3, PI};

use serde_json::{Value, json};

use super::frame::{
    BarFrame, CommandedForce, ContactFrame, FingerFrame, Fingertip, GaitFrame, JointFrame,
    LinkSegment, LogFrame, PoseFrame, RegraspFrame, SensedContact, ServoFrame, TactileFrame,
};

/// Half the bar's width across flats, m.
pub const APOTHEM_M: f64 = 0.02;
/// The fingertips' radius, m.
pub const TIP_RADIUS_M: f64 = 0.01;
/// Normal force of every contact, N.
pub const NORMAL_FORCE_N: f64 = 1.0;
/// Tangential force of every contact, N.
pub const TANGENTIAL_FORCE_N: f64 = 0.2;
/// Friction coefficient of every contact.
pub const MU: f64 = 0.5;

/// `frames` frames (at least one) over `duration_ns`, the bar turning by `rotation_rad`.
pub fn rotating_bar(rotation_rad: f64, frames: usize, duration_ns: u64) -> Vec<LogFrame> {
    let frames = frames.max(1);
    let last = (frames - 1).max(1) as f64;
    let circumradius = APOTHEM_M / (PI / 6.0).cos();
    let cross_section_m: Vec<[f64; 2]> = (0..6)
        .map(|k| {
            let a = PI / 6.0 + k as f64 * FRAC_PI_3;
            [circumradius * a.cos(), circumradius * a.sin()]
        })
        .collect();
    let rate_rad_s = if duration_ns == 0 {
        0.0
    } else {
        rotation_rad / (duration_ns as f64 * 1e-9)
    };
    (0..frames)
        .map(|i| {
            let s = i as f64 / last;
            let angle = rotation_rad * s;
            let phase = ((3.0 * s) as u32).min(2);
            let fingers = (0..3)
                .map(|k| finger(k, angle, rate_rad_s, s, phase))
                .collect();
            LogFrame {
                time_ns: (duration_ns as f64 * s).round() as u64,
                bar: BarFrame {
                    position_m: [0.0; 3],
                    orientation_xyzw: [0.0, 0.0, (angle / 2.0).sin(), (angle / 2.0).cos()],
                    cross_section_m: cross_section_m.clone(),
                    length_m: 0.1,
                    rotation_rad: angle,
                },
                fingers,
                gait: GaitFrame {
                    phase,
                    phase_name: format!("phase {}", ['a', 'b', 'c'][phase as usize]),
                    regrasps: phase,
                    // A regrasp record on every frame, with eq 13's prediction on every
                    // other one, so both forms of the message are written.
                    last_regrasp: Some(RegraspFrame {
                        index: phase + 1,
                        rotation_rad: 60f64.to_radians(),
                        roll_rad: 55f64.to_radians(),
                        slip_rad: 4f64.to_radians(),
                        other_rad: 1f64.to_radians(),
                        predicted: if i % 2 == 0 {
                            Ok((4.5f64.to_radians(), 0.0038))
                        } else {
                            Err("the pusher would stick".to_owned())
                        },
                        pusher: Some(3),
                        slipped_finger: Some(3),
                        pusher_slide_m: Some(0.003),
                    }),
                },
                servo: ServoFrame {
                    execution_time_s: 20e-6,
                    jitter_s: 1e-6 * (i % 3) as f64,
                    overruns: (i / 50) as u64,
                },
                // An estimate a degree behind and half a millimetre off.
                estimate: Some(PoseFrame {
                    position_m: [5e-4, 0.0, 0.0],
                    orientation_xyzw: {
                        let behind = angle - 1f64.to_radians();
                        [0.0, 0.0, (behind / 2.0).sin(), (behind / 2.0).cos()]
                    },
                }),
                // Fingers 1 and 2 feel the bar at their pads; finger 3 in the bring-around
                // phase feels nothing.
                tactile: Some(TactileFrame {
                    sampled_at_s: (duration_ns as f64 * s * 1e-9 * 100.0).floor() / 100.0,
                    fingers: (0..3)
                        .map(|k| {
                            (k as u32 != phase).then_some(SensedContact {
                                length_m: 0.01,
                                angle_rad: 0.0,
                                point_m: [0.02, 0.0, 0.0],
                            })
                        })
                        .collect(),
                }),
            }
        })
        .collect()
}

fn finger(k: usize, angle: f64, rate_rad_s: f64, s: f64, phase: u32) -> FingerFrame {
    // Finger k touches face 2k, whose outward normal is at 120k degrees in the bar.
    let face = angle + k as f64 * 2.0 * FRAC_PI_3;
    let (sin, cos) = face.sin_cos();
    let outward = [cos, sin, 0.0];
    let along = |r: f64| [r * cos, r * sin, 0.0];
    let tip = along(APOTHEM_M + TIP_RADIUS_M);
    let base_angle = k as f64 * 2.0 * FRAC_PI_3;
    let base = [0.12 * base_angle.cos(), 0.12 * base_angle.sin(), 0.0];
    let lerp = |t: f64| [0, 1, 2].map(|j| base[j] + t * (tip[j] - base[j]));
    let knots = [base, lerp(0.4), lerp(0.8), tip];
    let links = knots
        .windows(2)
        .map(|w| LinkSegment {
            start_m: w[0],
            end_m: w[1],
            radius_m: 0.005,
        })
        .collect();
    let inward = outward.map(|c| -c);
    let tangent = [-inward[1], inward[0], 0.0];
    let force = [0, 1, 2].map(|j| NORMAL_FORCE_N * inward[j] + TANGENTIAL_FORCE_N * tangent[j]);
    let in_air = k == 0 && (1.0 / 3.0..2.0 / 3.0).contains(&s);
    let contact = (!in_air).then_some(ContactFrame {
        point_m: along(APOTHEM_M),
        normal: inward,
        force_n: force,
        normal_force_n: NORMAL_FORCE_N,
        tangential_force_n: TANGENTIAL_FORCE_N,
        force_angle_rad: TANGENTIAL_FORCE_N.atan2(NORMAL_FORCE_N),
        friction_angle_rad: MU.atan(),
        slipping: k == 1 && s >= 0.5,
    });
    FingerFrame {
        links,
        tip: Fingertip {
            position_m: tip,
            axis: [0.0, 0.0, 1.0],
            radius_m: TIP_RADIUS_M,
            length_m: 0.03,
        },
        joints: JointFrame {
            angles_rad: vec![angle, -angle / 2.0, angle / 4.0],
            velocities_rad_s: vec![rate_rad_s, -rate_rad_s / 2.0, rate_rad_s / 4.0],
            torques_nm: vec![0.01, -0.02, 0.005],
            // Finger 1's base joint rests on its upper limit.
            at_limit: vec![i32::from(k == 0), 0, 0],
        },
        commanded: CommandedForce {
            spherical_n: [NORMAL_FORCE_N, TANGENTIAL_FORCE_N, 0.0],
            cartesian_n: force,
        },
        contact,
        operation: if k as u32 == phase {
            "bring around".to_owned()
        } else {
            "pinch".to_owned()
        },
        tendon_tensions_n: None,
    }
}

/// A run summary for `frames` made by [`rotating_bar`] with `rotation_rad`, with the keys
/// `twirl sim --json` prints.
pub fn summary(rotation_rad: f64, frames: &[LogFrame]) -> Value {
    let regrasps = frames.last().map_or(0, |f| f.gait.regrasps);
    let sim_seconds = frames.last().map_or(0.0, |f| f.time_ns as f64 * 1e-9);
    let rotation_deg = rotation_rad.to_degrees();
    json!({
        "regrasps_completed": regrasps,
        "rotation_deg": rotation_deg,
        "half_revolutions": (rotation_deg.abs() / 180.0).floor(),
        "per_regrasp_deg": vec![60.0; regrasps as usize],
        "predicted_slip_deg": vec![0.0; regrasps as usize],
        "measured_slip_deg": vec![0.0; regrasps as usize],
        "net_slip_mm": 0.0,
        "failure": null,
        "sim_seconds": sim_seconds,
        "wall_seconds": 0.0,
        "steps_per_second": 0.0,
    })
}
