//! The simulator's state as a [`LogFrame`]: the one conversion from twirl-sim's types to
//! the log's.
//!
//! Contacts: the force angle is measured from the inward normal, signed in planar mode
//! along t = n rotated +90 degrees about the twirl axis (world z), as the paper's section 2
//! measures it; in 3D the tangential force is its magnitude in the contact plane. A contact
//! counts as slipping while the bar's surface slides past the fingertip faster than
//! [`SLIP_SPEED_M_S`].

use nalgebra::{UnitQuaternion, Vector3};
use twirl_core::finger::LimitSide;
use twirl_servo::gait::{Operation, Phase};
use twirl_sim::{FingerContact, Mode, Scene, Simulation, TwirlController};

use super::timed::{ServoTiming, Timed};
use crate::log::{
    BarFrame, CommandedForce, ContactFrame, FingerFrame, Fingertip, GaitFrame, JointFrame,
    LinkSegment, LogFrame, PoseFrame, RegraspFrame, SensedContact, ServoFrame, TactileFrame,
};

/// Slip speed above which a contact is flagged as slipping, m/s: well above the creep of a
/// sticking contact at the default contact stiffness.
pub const SLIP_SPEED_M_S: f32 = 2e-3;

/// The run being logged.
pub type TwirlSimulation = Simulation<Timed<TwirlController>>;

fn v3(v: &Vector3<f32>) -> [f64; 3] {
    [f64::from(v.x), f64::from(v.y), f64::from(v.z)]
}

/// The gait phase's number and name.
pub fn phase_name(phase: Phase) -> (u32, &'static str) {
    match phase {
        Phase::Lift => (0, "lift"),
        Phase::Travel => (1, "travel"),
        Phase::Land => (2, "land"),
        Phase::Sweep => (3, "sweep"),
        Phase::Roll => (4, "roll"),
        Phase::Slip => (5, "slip"),
    }
}

/// What a finger is doing in the paper's words (Figure 3-3).
pub fn operation_name(operation: Operation) -> &'static str {
    match operation {
        Operation::BringAround => "bring around",
        Operation::ForceTowardNextLower => "force toward next lower",
        Operation::RollAboutNextHigher => "roll about next higher",
    }
}

fn contact_frame(c: &FingerContact, mu: f32, mode: Mode) -> Option<ContactFrame> {
    if !c.touching {
        return None;
    }
    let tangential = match mode {
        Mode::Planar => {
            let t = Vector3::new(-c.normal.y, c.normal.x, 0.0);
            c.force.dot(&t)
        }
        Mode::ThreeD => c.tangential_force,
    };
    Some(ContactFrame {
        point_m: v3(&c.point),
        normal: v3(&c.normal),
        force_n: v3(&c.force),
        normal_force_n: f64::from(c.normal_force),
        tangential_force_n: f64::from(tangential),
        force_angle_rad: f64::from(tangential.atan2(c.normal_force)),
        friction_angle_rad: f64::from(mu.atan()),
        slipping: c.slip_velocity.norm() > SLIP_SPEED_M_S,
    })
}

fn bar_frame(scene: &Scene) -> BarFrame {
    let pose = scene.bar_pose();
    let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
    BarFrame {
        position_m: v3(&pose.position),
        orientation_xyzw: [q.i, q.j, q.k, q.w].map(f64::from),
        cross_section_m: scene
            .section()
            .vertices()
            .iter()
            .map(|v| [f64::from(v[0]), f64::from(v[1])])
            .collect(),
        length_m: f64::from(scene.config().bar.length_m),
        rotation_rad: 0.0,
    }
}

/// The frame at the simulation's current step.
pub fn log_frame(sim: &TwirlSimulation) -> LogFrame {
    let scene = sim.scene();
    let controller = sim.controller().inner();
    let status = controller.status();
    let output = controller.last_output();
    let sensors = scene.joint_sensors();
    let torques = scene.joint_torques();
    let contacts = scene.contacts();
    let tensions = sim.tendons().tensions();
    let config = scene.config();
    let at_limit = scene.joints_at_limit();
    let fingers = (0..3)
        .map(|f| {
            let shape = scene.finger_shape(f);
            let links = shape
                .map(|s| {
                    s.links
                        .iter()
                        .map(|l| LinkSegment {
                            start_m: v3(&l.start_m),
                            end_m: v3(&l.end_m),
                            radius_m: f64::from(l.radius_m),
                        })
                        .collect()
                })
                .unwrap_or_default();
            let tip = shape.map_or_else(Fingertip::default, |s| {
                let t = s.fingertip;
                let axis = t.end_m - t.start_m;
                Fingertip {
                    position_m: v3(&((t.start_m + t.end_m) * 0.5)),
                    axis: v3(&axis),
                    radius_m: f64::from(t.radius_m),
                    length_m: f64::from(axis.norm()),
                }
            });
            let commanded = output
                .map(|o| CommandedForce {
                    spherical_n: v3(&o.fingers[f].spherical.spherical),
                    cartesian_n: v3(&o.fingers[f].force),
                })
                .unwrap_or_default();
            FingerFrame {
                links,
                tip,
                joints: JointFrame {
                    angles_rad: sensors.angles[f].iter().map(|&a| f64::from(a)).collect(),
                    velocities_rad_s: sensors.velocities[f]
                        .iter()
                        .map(|&a| f64::from(a))
                        .collect(),
                    torques_nm: torques[f].iter().map(|&a| f64::from(a)).collect(),
                    at_limit: at_limit[f]
                        .iter()
                        .map(|side| match side {
                            LimitSide::Lower => -1,
                            LimitSide::Free => 0,
                            LimitSide::Upper => 1,
                        })
                        .collect(),
                },
                commanded,
                contact: contact_frame(&contacts[f], config.hand.friction[f], config.mode),
                operation: operation_name(status.operations[f]).to_owned(),
                tendon_tensions_n: tensions.map(|t| t[f].iter().map(|&n| f64::from(n)).collect()),
            }
        })
        .collect();
    let (phase, name) = phase_name(status.phase);
    let ServoTiming {
        execution_time_s,
        jitter_s,
        overruns,
        ..
    } = sim.controller().timing();
    LogFrame {
        time_ns: (scene.time_s() * 1e9).round() as u64,
        bar: BarFrame {
            rotation_rad: sim.tracker().rotation(),
            ..bar_frame(scene)
        },
        fingers,
        gait: GaitFrame {
            phase,
            phase_name: format!("regrasp {}: {name}", status.regrasp + 1),
            regrasps: sim.regrasps().len() as u32,
            last_regrasp: sim.regrasps().last().map(regrasp_frame),
        },
        servo: ServoFrame {
            execution_time_s,
            jitter_s,
            overruns,
        },
        estimate: estimate_frame(sim),
        tactile: tactile_frame(sim),
    }
}

/// A completed regrasp's record in the log's terms (fingers numbered from 1).
fn regrasp_frame(r: &twirl_sim::RegraspRecord) -> RegraspFrame {
    let number = |f: usize| f as u32 + 1;
    let pusher = r.labels.map(|l| l.pusher);
    RegraspFrame {
        index: r.index,
        rotation_rad: r.rotation_deg.to_radians(),
        roll_rad: r.roll_rotation_deg.to_radians(),
        slip_rad: r.slip_phase_rotation_deg.to_radians(),
        other_rad: r.other_rotation_deg.to_radians(),
        predicted: match (&r.predicted_slip_rotation_deg, r.predicted_slide_m) {
            (Ok(deg), Some(slide)) => Ok((f64::from(*deg).to_radians(), f64::from(slide))),
            (Ok(_), None) => Err("eq 13 gave no slide".to_owned()),
            (Err(why), _) => Err(why.clone()),
        },
        pusher: pusher.map(number),
        slipped_finger: r.slipped_finger.map(number),
        pusher_slide_m: pusher.and_then(|p| r.slide_m.get(p)).map(|&m| f64::from(m)),
    }
}

/// The tactile sensors' last report, each sensed place also as a world point on the
/// fingertip where it stands now.
fn tactile_frame(sim: &TwirlSimulation) -> Option<TactileFrame> {
    let report = sim.tactile_report()?;
    let frames = sim.scene().fingertip_frames();
    let fingers = report
        .contacts
        .iter()
        .zip(&frames)
        .map(|(sensed, frame)| {
            let (sensed, frame) = (sensed.as_ref()?, frame.as_ref()?);
            Some(SensedContact {
                length_m: f64::from(sensed.length_m),
                angle_rad: f64::from(sensed.angle_rad),
                point_m: v3(&frame.point(sensed)),
            })
        })
        .collect();
    Some(TactileFrame {
        sampled_at_s: report.sampled_at_s,
        fingers,
    })
}

/// The controller's pose estimate in the world: its plane pose placed at the bar's
/// height along the axis (which the estimate does not track).
fn estimate_frame(sim: &TwirlSimulation) -> Option<PoseFrame> {
    use twirl_sim::HandController;
    let estimate = sim.controller().inner().progress().object_estimate?;
    let axial = sim.scene().bar_pose().position.z;
    let pose = twirl_sim::object_pose::twirl_plane().isometry(&estimate.pose, axial);
    let t = pose.translation.vector;
    let q = pose.rotation.coords;
    Some(PoseFrame {
        position_m: [t.x, t.y, t.z].map(f64::from),
        orientation_xyzw: [q.x, q.y, q.z, q.w].map(f64::from),
    })
}
