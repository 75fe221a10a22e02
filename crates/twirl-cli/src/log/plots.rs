//! The plot channels: `/fingers/joints`, `/fingers/force`, `/tendons`, `/contacts`, `/gait`
//! and `/servo`, one message type and one schema each.
//!
//! Each message holds one entry a finger, `finger` numbered from 1 as in the paper, so a
//! Foxglove plot path reads like `/contacts.fingers[0].force_angle_deg`. Angles meant to be
//! set beside the paper's figures (force and friction angles) are in degrees, the rest SI;
//! every field name carries its unit. A quantity that does not apply (the force angle of a
//! finger in the air) is null, which plots leave out.

use serde::Serialize;
use serde_json::Value;

use super::foxglove::Time;
use super::frame::LogFrame;
use super::schema::{array, boolean, count, number, object, optional_number, root, string, time};

/// Schema name of `/fingers/joints`.
pub const JOINTS: &str = "twirl.FingerJoints";
/// Schema name of `/fingers/force`.
pub const FORCE: &str = "twirl.CommandedForce";
/// Schema name of `/tendons`.
pub const TENDONS: &str = "twirl.Tendons";
/// Schema name of `/contacts`.
pub const CONTACTS: &str = "twirl.Contacts";
/// Schema name of `/gait`.
pub const GAIT: &str = "twirl.Gait";
/// Schema name of `/servo`.
pub const SERVO: &str = "twirl.ServoTiming";

/// `/fingers/joints`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointsMessage {
    /// Timestamp.
    pub timestamp: Time,
    /// One entry a finger.
    pub fingers: Vec<FingerJoints>,
}

/// One finger's joints, base joint first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FingerJoints {
    /// Finger number, from 1.
    pub finger: usize,
    /// Angles, rad.
    pub angles_rad: Vec<f64>,
    /// Velocities, rad/s.
    pub velocities_rad_s: Vec<f64>,
    /// Torques, N m.
    pub torques_nm: Vec<f64>,
}

/// `/fingers/force`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceMessage {
    /// Timestamp.
    pub timestamp: Time,
    /// One entry a finger.
    pub fingers: Vec<FingerForce>,
}

/// One finger's commanded force.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FingerForce {
    /// Finger number, from 1.
    pub finger: usize,
    /// Radial component about the servo origin, N.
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

/// `/tendons`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TendonsMessage {
    /// Timestamp.
    pub timestamp: Time,
    /// One entry a finger.
    pub fingers: Vec<FingerTendons>,
}

/// One finger's tendon tensions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FingerTendons {
    /// Finger number, from 1.
    pub finger: usize,
    /// Tensions, N (empty if this finger has none).
    pub tensions_n: Vec<f64>,
}

/// `/contacts`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactsMessage {
    /// Timestamp.
    pub timestamp: Time,
    /// One entry a finger.
    pub fingers: Vec<FingerContact>,
}

/// One finger's ground-truth contact.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FingerContact {
    /// Finger number, from 1.
    pub finger: usize,
    /// Whether the finger touches the bar.
    pub in_contact: bool,
    /// Normal force, N (0 in the air).
    pub normal_force_n: f64,
    /// Tangential force, N (0 in the air).
    pub tangential_force_n: f64,
    /// Angle of the force from the inward normal, degrees.
    pub force_angle_deg: Option<f64>,
    /// Friction angle atan(mu), degrees.
    pub friction_angle_deg: Option<f64>,
    /// Whether the contact slides.
    pub slipping: bool,
}

/// `/gait`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaitMessage {
    /// Timestamp.
    pub timestamp: Time,
    /// Phase number, from 0.
    pub phase: u32,
    /// Phase name.
    pub phase_name: String,
    /// Regrasps completed.
    pub regrasps: u32,
    /// What each finger does.
    pub fingers: Vec<FingerOperation>,
}

/// What one finger does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FingerOperation {
    /// Finger number, from 1.
    pub finger: usize,
    /// The operation's name.
    pub operation: String,
}

/// `/servo`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ServoMessage {
    /// Timestamp.
    pub timestamp: Time,
    /// Execution time of the last tick, us.
    pub execution_time_us: f64,
    /// Deviation of the last tick's start from its schedule, us.
    pub jitter_us: f64,
    /// Ticks that overran their period so far.
    pub overruns: u64,
}

/// `/fingers/joints` of `frame`.
pub fn joints_message(frame: &LogFrame) -> JointsMessage {
    JointsMessage {
        timestamp: Time::from_ns(frame.time_ns),
        fingers: numbered(frame, |finger, f| FingerJoints {
            finger,
            angles_rad: f.joints.angles_rad.clone(),
            velocities_rad_s: f.joints.velocities_rad_s.clone(),
            torques_nm: f.joints.torques_nm.clone(),
        }),
    }
}

/// `/fingers/force` of `frame`.
pub fn force_message(frame: &LogFrame) -> ForceMessage {
    ForceMessage {
        timestamp: Time::from_ns(frame.time_ns),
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
pub fn tendons_message(frame: &LogFrame) -> Option<TendonsMessage> {
    frame
        .fingers
        .iter()
        .any(|f| f.tendon_tensions_n.is_some())
        .then(|| TendonsMessage {
            timestamp: Time::from_ns(frame.time_ns),
            fingers: numbered(frame, |finger, f| FingerTendons {
                finger,
                tensions_n: f.tendon_tensions_n.clone().unwrap_or_default(),
            }),
        })
}

/// `/contacts` of `frame`.
pub fn contacts_message(frame: &LogFrame) -> ContactsMessage {
    ContactsMessage {
        timestamp: Time::from_ns(frame.time_ns),
        fingers: numbered(frame, |finger, f| match &f.contact {
            Some(c) => FingerContact {
                finger,
                in_contact: true,
                normal_force_n: c.normal_force_n,
                tangential_force_n: c.tangential_force_n,
                force_angle_deg: Some(c.force_angle_rad.to_degrees()),
                friction_angle_deg: Some(c.friction_angle_rad.to_degrees()),
                slipping: c.slipping,
            },
            None => FingerContact {
                finger,
                in_contact: false,
                normal_force_n: 0.0,
                tangential_force_n: 0.0,
                force_angle_deg: None,
                friction_angle_deg: None,
                slipping: false,
            },
        }),
    }
}

/// `/gait` of `frame`.
pub fn gait_message(frame: &LogFrame) -> GaitMessage {
    GaitMessage {
        timestamp: Time::from_ns(frame.time_ns),
        phase: frame.gait.phase,
        phase_name: frame.gait.phase_name.clone(),
        regrasps: frame.gait.regrasps,
        fingers: numbered(frame, |finger, f| FingerOperation {
            finger,
            operation: f.operation.clone(),
        }),
    }
}

/// `/servo` of `frame`.
pub fn servo_message(frame: &LogFrame) -> ServoMessage {
    ServoMessage {
        timestamp: Time::from_ns(frame.time_ns),
        execution_time_us: frame.servo.execution_time_s * 1e6,
        jitter_us: frame.servo.jitter_s * 1e6,
        overruns: frame.servo.overruns,
    }
}

fn numbered<T>(frame: &LogFrame, f: impl Fn(usize, &super::frame::FingerFrame) -> T) -> Vec<T> {
    frame
        .fingers
        .iter()
        .enumerate()
        .map(|(i, finger)| f(i + 1, finger))
        .collect()
}

/// A channel's schema with a timestamp and one `finger_title` entry a finger: its number
/// and `fields`.
fn finger_channel(
    name: &str,
    description: &str,
    finger_title: &str,
    finger_description: &str,
    fields: &[(&str, Value)],
) -> Value {
    root(
        name,
        description,
        &[
            ("timestamp", time("simulated time")),
            (
                "fingers",
                per_finger(finger_title, finger_description, fields),
            ),
        ],
    )
}

/// One `title` entry a finger: its number and `fields`.
fn per_finger(title: &str, description: &str, fields: &[(&str, Value)]) -> Value {
    let mut all = vec![("finger", count("finger number, from 1"))];
    all.extend(fields.iter().cloned());
    array(object(title, description, &all), "one entry a finger")
}

/// Schema of `/fingers/joints`.
pub fn joints_schema() -> Value {
    finger_channel(
        JOINTS,
        "joint angles, velocities and torques of each finger, base joint first",
        "twirl.FingerJoint",
        "one finger's joints",
        &[
            ("angles_rad", array(number("angle, rad"), "joint angles")),
            (
                "velocities_rad_s",
                array(number("velocity, rad/s"), "joint velocities"),
            ),
            ("torques_nm", array(number("torque, N m"), "joint torques")),
        ],
    )
}

/// Schema of `/fingers/force`.
pub fn force_schema() -> Value {
    finger_channel(
        FORCE,
        "the fingertip force each finger's servo commands, spherical (eq. 16) and Cartesian",
        "twirl.FingerForce",
        "one finger's commanded force",
        &[
            ("spherical_r_n", number("radial component, N")),
            ("spherical_theta_n", number("theta component, N")),
            ("spherical_phi_n", number("phi component, N")),
            ("x_n", number("world x, N")),
            ("y_n", number("world y, N")),
            ("z_n", number("world z, N")),
        ],
    )
}

/// Schema of `/tendons`.
pub fn tendons_schema() -> Value {
    finger_channel(
        TENDONS,
        "tendon tensions of each finger",
        "twirl.FingerTendons",
        "one finger's tendons",
        &[("tensions_n", array(number("tension, N"), "tensions"))],
    )
}

/// Schema of `/contacts`.
pub fn contacts_schema() -> Value {
    finger_channel(
        CONTACTS,
        "ground-truth contact forces and angles of each finger",
        "twirl.FingerContact",
        "one finger's contact",
        &[
            ("in_contact", boolean("touches the bar")),
            ("normal_force_n", number("normal force, N")),
            ("tangential_force_n", number("tangential force, N")),
            (
                "force_angle_deg",
                optional_number("force angle from the inward normal, degrees"),
            ),
            (
                "friction_angle_deg",
                optional_number("friction angle atan(mu), degrees"),
            ),
            ("slipping", boolean("the contact slides")),
        ],
    )
}

/// Schema of `/gait`.
pub fn gait_schema() -> Value {
    root(
        GAIT,
        "the twirling gait's phase, each finger's operation and the regrasps done",
        &[
            ("timestamp", time("simulated time")),
            ("phase", count("phase number, from 0")),
            ("phase_name", string("phase name")),
            ("regrasps", count("regrasps completed")),
            (
                "fingers",
                per_finger(
                    "twirl.FingerOperation",
                    "what one finger does",
                    &[("operation", string("operation name"))],
                ),
            ),
        ],
    )
}

/// Schema of `/servo`.
pub fn servo_schema() -> Value {
    root(
        SERVO,
        "timing of the servo loop",
        &[
            ("timestamp", time("simulated time")),
            (
                "execution_time_us",
                number("execution time of the last tick, us"),
            ),
            (
                "jitter_us",
                number("start of the last tick against its schedule, us"),
            ),
            ("overruns", count("ticks that overran their period so far")),
        ],
    )
}
