//! The plot channels: `/fingers/joints`, `/fingers/force`, `/tendons`, `/contacts`, `/gait`,
//! `/servo` and `/tactile`, one twirl.* message each.
//!
//! Each message is a Rust struct deriving `foxglove::Encode`: the struct is its schema
//! (see [`super::schema`]), so a field added here is in the next log's schema with nothing
//! else to change. Each message holds one entry a finger, `finger` numbered from 1 as in the
//! paper, so a Foxglove plot path reads like `/contacts.fingers[0].force_angle_deg`.
//! Angles meant to be set beside the paper's figures (force and friction angles, the bar's
//! rotation) are in degrees, the rest SI; every field name carries its unit. A quantity
//! that does not apply (the force angle of a finger in the air) is left out, with the
//! reason beside it ([`OrWhyNot`]).

use foxglove::Encode;
use foxglove::messages::Timestamp;

use super::absent::OrWhyNot;
use super::frame::{FingerFrame, LogFrame};
use super::scene::timestamp;

/// Why a finger in the air has no force or friction angle.
pub const IN_THE_AIR: &str = "in the air";

/// Why a fingertip's sensor reports no contact.
pub const NOT_SENSED: &str = "nothing presses above the sensor's threshold";

/// `/fingers/joints`: joint angles, velocities and torques of each finger.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct FingerJoints {
    /// Simulated time.
    pub timestamp: Timestamp,
    /// One entry a finger.
    pub fingers: Vec<Joints>,
}

/// One finger's joints, base joint first.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Joints {
    /// Finger number, from 1.
    pub finger: u32,
    /// Angles, rad.
    pub angles_rad: Vec<f64>,
    /// Velocities, rad/s.
    pub velocities_rad_s: Vec<f64>,
    /// Torques, N m.
    pub torques_nm: Vec<f64>,
    /// Each joint at a limit (`sim.hand.joint_limits_deg`): -1 lower, 1 upper, 0 free.
    pub at_limit: Vec<i32>,
    /// Whether any of the finger's joints is at a limit.
    pub finger_at_limit: bool,
}

/// `/fingers/force`: the fingertip force each finger's servo commands.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct CommandedForce {
    /// Simulated time.
    pub timestamp: Timestamp,
    /// One entry a finger.
    pub fingers: Vec<FingerForce>,
}

/// One finger's commanded force, spherical about the servo's origin (eq. 16) and in the
/// world.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct FingerForce {
    /// Finger number, from 1.
    pub finger: u32,
    /// Radial component, N.
    pub spherical_r_n: f64,
    /// Theta component, N.
    pub spherical_theta_n: f64,
    /// Phi component, N.
    pub spherical_phi_n: f64,
    /// World x, N.
    pub x_n: f64,
    /// World y, N.
    pub y_n: f64,
    /// World z, N.
    pub z_n: f64,
}

/// `/tendons`: tendon tensions of each finger.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Tendons {
    /// Simulated time.
    pub timestamp: Timestamp,
    /// One entry a finger.
    pub fingers: Vec<FingerTendons>,
}

/// One finger's tendon tensions.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct FingerTendons {
    /// Finger number, from 1.
    pub finger: u32,
    /// Tensions, N (empty if this finger has none).
    pub tensions_n: Vec<f64>,
}

/// `/contacts`: ground-truth contact forces and angles of each finger, with the bar's
/// rotation so that a plot can set the angles against it (Figure 2-3's axes).
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Contacts {
    /// Simulated time.
    pub timestamp: Timestamp,
    /// The bar's rotation about its axis since the start, unwrapped, degrees.
    pub bar_rotation_deg: f64,
    /// One entry a finger.
    pub fingers: Vec<FingerContact>,
}

/// One finger's ground-truth contact.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct FingerContact {
    /// Finger number, from 1.
    pub finger: u32,
    /// Whether the finger touches the bar.
    pub in_contact: bool,
    /// Normal force, N (0 in the air).
    pub normal_force_n: f64,
    /// Tangential force, N (0 in the air).
    pub tangential_force_n: f64,
    /// World x of the force the finger applies to the bar, N (0 in the air): set it beside
    /// the commanded force on `/fingers/force`.
    pub force_x_n: f64,
    /// World y of that force, N.
    pub force_y_n: f64,
    /// World z of that force, N.
    pub force_z_n: f64,
    /// Angle of the force from the inward normal, degrees; left out in the air.
    pub force_angle_deg: Option<f64>,
    /// Friction angle atan(mu), degrees; left out in the air.
    pub friction_angle_deg: Option<f64>,
    /// Why the two angles are left out (empty when they are there).
    pub no_angles_because: String,
    /// Whether the contact slides.
    pub slipping: bool,
}

/// `/tactile`: what each fingertip's tactile sensor reports (the controller's only view of
/// the contacts), beside the ground truth of `/contacts`.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Tactile {
    /// Simulated time.
    pub timestamp: Timestamp,
    /// When the report was sampled, s (reports are held between samples).
    pub sampled_at_s: f64,
    /// One entry a finger.
    pub fingers: Vec<FingerTactile>,
}

/// One fingertip's report.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct FingerTactile {
    /// Finger number, from 1.
    pub finger: u32,
    /// Whether the sensor reports a contact.
    pub sensed: bool,
    /// Along the fingertip cylinder, mm; left out when nothing is sensed.
    pub length_mm: Option<f64>,
    /// Round the cylinder from the pad, degrees; left out when nothing is sensed.
    pub angle_deg: Option<f64>,
    /// World x of the sensed place, m; left out when nothing is sensed.
    pub x_m: Option<f64>,
    /// World y of the sensed place, m.
    pub y_m: Option<f64>,
    /// World z of the sensed place, m.
    pub z_m: Option<f64>,
    /// Why the place is left out (empty when it is there).
    pub not_sensed_because: String,
}

/// `/gait`: the twirling gait's phase, each finger's operation and the regrasps done.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Gait {
    /// Simulated time.
    pub timestamp: Timestamp,
    /// Phase number, from 0.
    pub phase: u32,
    /// Phase name.
    pub phase_name: String,
    /// Regrasps completed.
    pub regrasps: u32,
    /// One entry a finger.
    pub fingers: Vec<FingerOperation>,
}

/// What one finger does.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct FingerOperation {
    /// Finger number, from 1.
    pub finger: u32,
    /// The operation's name.
    pub operation: String,
}

/// `/gait/regrasp`: the last completed regrasp, its row of the run's table, held until
/// the next one completes (so a plot of `slip_deg` steps once a regrasp).
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Regrasp {
    /// Simulated time.
    pub timestamp: Timestamp,
    /// 1 for the first.
    pub index: u32,
    /// The bar's turn over the regrasp, degrees.
    pub rotation_deg: f64,
    /// Of it, while exactly two fingers held (the roll about the next higher finger).
    pub roll_deg: f64,
    /// Of it, in the slip phase (Figure 2-3's slip).
    pub slip_deg: f64,
    /// The rest (lift, landing), degrees.
    pub other_deg: f64,
    /// Eq 13's turn for the slip, degrees; left out when there is none.
    pub predicted_slip_deg: Option<f64>,
    /// Eq 13's slide of the pusher, less its fingertip's roll, mm; left out with it.
    pub predicted_slide_mm: Option<f64>,
    /// Why eq 13 has no prediction (empty when it has one).
    pub no_prediction_because: String,
    /// The slip phase's pusher (section 2's finger 1), from 1; left out without a slip phase.
    pub pusher: Option<u32>,
    /// How far the pusher slid, mm; left out with it.
    pub pusher_slide_mm: Option<f64>,
    /// Why there is no pusher (empty when there is one).
    pub no_pusher_because: String,
    /// The finger that slid most in the slip phase, from 1; left out when none slid.
    pub slipped_finger: Option<u32>,
    /// Why no finger is named (empty when one is).
    pub no_slipped_finger_because: String,
}

/// `/servo`: timing of the servo loop.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct ServoTiming {
    /// Simulated time.
    pub timestamp: Timestamp,
    /// Execution time of the last tick, us.
    pub execution_time_us: f64,
    /// Deviation of the last tick's start from its schedule, us.
    pub jitter_us: f64,
    /// Ticks that overran their period so far.
    pub overruns: u64,
}

/// `/fingers/joints` of `frame`.
pub fn joints_message(frame: &LogFrame) -> FingerJoints {
    FingerJoints {
        timestamp: timestamp(frame.time_ns),
        fingers: numbered(frame, |finger, f| Joints {
            finger,
            angles_rad: f.joints.angles_rad.clone(),
            velocities_rad_s: f.joints.velocities_rad_s.clone(),
            torques_nm: f.joints.torques_nm.clone(),
            at_limit: f.joints.at_limit.clone(),
            finger_at_limit: f.joints.at_limit.iter().any(|&side| side != 0),
        }),
    }
}

/// `/fingers/force` of `frame`.
pub fn force_message(frame: &LogFrame) -> CommandedForce {
    CommandedForce {
        timestamp: timestamp(frame.time_ns),
        fingers: numbered(frame, |finger, f| {
            let [spherical_r_n, spherical_theta_n, spherical_phi_n] = f.commanded.spherical_n;
            let [x_n, y_n, z_n] = f.commanded.cartesian_n;
            FingerForce {
                finger,
                spherical_r_n,
                spherical_theta_n,
                spherical_phi_n,
                x_n,
                y_n,
                z_n,
            }
        }),
    }
}

/// `/tendons` of `frame`, `None` if no finger has tendons.
pub fn tendons_message(frame: &LogFrame) -> Option<Tendons> {
    frame
        .fingers
        .iter()
        .any(|f| f.tendon_tensions_n.is_some())
        .then(|| Tendons {
            timestamp: timestamp(frame.time_ns),
            fingers: numbered(frame, |finger, f| FingerTendons {
                finger,
                tensions_n: f.tendon_tensions_n.clone().unwrap_or_default(),
            }),
        })
}

/// `/contacts` of `frame`.
pub fn contacts_message(frame: &LogFrame) -> Contacts {
    Contacts {
        timestamp: timestamp(frame.time_ns),
        bar_rotation_deg: frame.bar.rotation_rad.to_degrees(),
        fingers: numbered(frame, |finger, f| {
            let angle = |rad: fn(&super::frame::ContactFrame) -> f64| match &f.contact {
                Some(c) => OrWhyNot::Value(rad(c).to_degrees()),
                None => OrWhyNot::WhyNot(IN_THE_AIR),
            };
            let (force_angle_deg, no_angles_because) = angle(|c| c.force_angle_rad).split();
            let (friction_angle_deg, _) = angle(|c| c.friction_angle_rad).split();
            let [force_x_n, force_y_n, force_z_n] = f.contact.map_or([0.0; 3], |c| c.force_n);
            FingerContact {
                finger,
                in_contact: f.contact.is_some(),
                normal_force_n: f.contact.map_or(0.0, |c| c.normal_force_n),
                tangential_force_n: f.contact.map_or(0.0, |c| c.tangential_force_n),
                force_x_n,
                force_y_n,
                force_z_n,
                force_angle_deg,
                friction_angle_deg,
                no_angles_because,
                slipping: f.contact.is_some_and(|c| c.slipping),
            }
        }),
    }
}

/// `/tactile` of `frame`, `None` if the hand has no tactile sensors.
pub fn tactile_message(frame: &LogFrame) -> Option<Tactile> {
    let tactile = frame.tactile.as_ref()?;
    let fingers = tactile
        .fingers
        .iter()
        .zip(1..)
        .map(|(sensed, finger)| {
            let of = |value: fn(&super::frame::SensedContact) -> f64| match sensed {
                Some(c) => OrWhyNot::Value(value(c)),
                None => OrWhyNot::WhyNot(NOT_SENSED),
            };
            let (length_mm, not_sensed_because) = of(|c| c.length_m * 1e3).split();
            FingerTactile {
                finger,
                sensed: sensed.is_some(),
                length_mm,
                angle_deg: of(|c| c.angle_rad.to_degrees()).split().0,
                x_m: of(|c| c.point_m[0]).split().0,
                y_m: of(|c| c.point_m[1]).split().0,
                z_m: of(|c| c.point_m[2]).split().0,
                not_sensed_because,
            }
        })
        .collect();
    Some(Tactile {
        timestamp: timestamp(frame.time_ns),
        sampled_at_s: tactile.sampled_at_s,
        fingers,
    })
}

/// `/gait` of `frame`.
pub fn gait_message(frame: &LogFrame) -> Gait {
    Gait {
        timestamp: timestamp(frame.time_ns),
        phase: frame.gait.phase,
        phase_name: frame.gait.phase_name.clone(),
        regrasps: frame.gait.regrasps,
        fingers: numbered(frame, |finger, f| FingerOperation {
            finger,
            operation: f.operation.clone(),
        }),
    }
}

/// `/gait/regrasp` of `frame`, once a regrasp has completed.
pub fn regrasp_message(frame: &LogFrame) -> Option<Regrasp> {
    let r = frame.gait.last_regrasp.as_ref()?;
    let (predicted, no_prediction_because) = match &r.predicted {
        Ok((beta, slide)) => (Some((beta.to_degrees(), slide * 1e3)), String::new()),
        Err(why) => (None, why.clone()),
    };
    let (pusher, no_pusher_because) = match r.pusher {
        Some(p) => OrWhyNot::Value(p),
        None => OrWhyNot::WhyNot("no slip phase"),
    }
    .split();
    let (slipped_finger, no_slipped_finger_because) = match r.slipped_finger {
        Some(f) => OrWhyNot::Value(f),
        None => OrWhyNot::WhyNot("no finger slid"),
    }
    .split();
    Some(Regrasp {
        timestamp: timestamp(frame.time_ns),
        index: r.index,
        rotation_deg: r.rotation_rad.to_degrees(),
        roll_deg: r.roll_rad.to_degrees(),
        slip_deg: r.slip_rad.to_degrees(),
        other_deg: r.other_rad.to_degrees(),
        predicted_slip_deg: predicted.map(|(deg, _)| deg),
        predicted_slide_mm: predicted.map(|(_, mm)| mm),
        no_prediction_because,
        pusher,
        pusher_slide_mm: r.pusher_slide_m.map(|m| m * 1e3),
        no_pusher_because,
        slipped_finger,
        no_slipped_finger_because,
    })
}

/// `/servo` of `frame`.
pub fn servo_message(frame: &LogFrame) -> ServoTiming {
    ServoTiming {
        timestamp: timestamp(frame.time_ns),
        execution_time_us: frame.servo.execution_time_s * 1e6,
        jitter_us: frame.servo.jitter_s * 1e6,
        overruns: frame.servo.overruns,
    }
}

fn numbered<T>(frame: &LogFrame, f: impl Fn(u32, &FingerFrame) -> T) -> Vec<T> {
    (1..)
        .zip(&frame.fingers)
        .map(|(number, finger)| f(number, finger))
        .collect()
}
