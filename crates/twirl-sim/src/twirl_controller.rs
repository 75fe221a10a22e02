//! twirl-servo's force servo and twirling gait as the simulator's
//! controller: joint sensors in, the gait's spherical set points through the
//! force servo (eqs 14-20), joint torques out.
//!
//! The gait leaves the planar stand-in's third degree of freedom (its
//! redundant wrist) free; this adapter adds a distal-link hold
//! ([`DistalHold`]) that turns the distal link by [`WRIST_FOLLOW`] of the
//! fingertip's polar angle about the gait's centre estimate, from its
//! starting direction: FACTS.md's third spike found holding it radial
//! needed over 230 degrees of wrist travel and clamping it made fingers
//! creep unequally. The Stanford/JPL layout needs no hold (its Jacobian is
//! square).

use nalgebra::{Rotation3, Vector3};
use twirl_servo::force_servo::{DistalHold, ForceServo, HandInput, HandOutput, ServoConfig};
use twirl_servo::gait::{Gait, GaitConfig, GaitStatus, Senses, StaticsLabels};

use crate::config::HandLayoutKind;
use crate::hand_setup::HandSetup;
use crate::line_contact::{LineContactGains, hold_line_contacts};
use crate::sensors::JointSensors;
use crate::simulation::{HandController, Progress, SlipLabels};

/// Fraction of the fingertip's polar angle the planar distal link follows.
pub const WRIST_FOLLOW: f32 = 0.15;

/// Distal hold gains of the planar stand-in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WristGains {
    /// N m/rad.
    pub stiffness_nm_per_rad: f32,
    /// N m s/rad.
    pub damping_nms_per_rad: f32,
}

impl Default for WristGains {
    fn default() -> Self {
        Self {
            stiffness_nm_per_rad: 0.05,
            damping_nms_per_rad: 5e-4,
        }
    }
}

/// The force servo and gait driving the hand.
#[derive(Debug, Clone)]
pub struct TwirlController {
    servo: ForceServo,
    gait: Gait,
    period_s: f32,
    wrist: Option<WristGains>,
    start_distal: [Vector3<f32>; 3],
    start_polar: [f32; 3],
    status: GaitStatus,
    pub(crate) last_output: Option<HandOutput>,
    /// 3D layout: each distal link's direction along the bar.
    line_contacts: Option<[Vector3<f32>; 3]>,
}

fn polar(v: &Vector3<f32>) -> f32 {
    v.y.atan2(v.x)
}

impl TwirlController {
    /// A controller for the hand of `setup`, ticking every `period_s`.
    pub fn new(
        setup: &HandSetup,
        layout: HandLayoutKind,
        servo_config: ServoConfig,
        gait_config: GaitConfig,
        period_s: f32,
        wrist: WristGains,
    ) -> Result<Self, String> {
        let servo = ForceServo::new(setup.geometry, servo_config).map_err(|e| format!("{e:?}"))?;
        let input = HandInput::new(setup.initial_joint_angles, [[0.0; 3]; 3]);
        let pose = servo.sense(&input).map_err(|e| format!("{e:?}"))?;
        let senses = Senses::from_pose(&pose);
        let gait = Gait::new(gait_config, &senses).map_err(|e| format!("{e:?}"))?;
        let status = gait.status();
        let start_distal = pose.kinematics.map(|k| k.distal_direction);
        let start_polar = pose
            .kinematics
            .map(|k| polar(&(k.tip - status.centre_estimate)));
        Ok(Self {
            servo,
            gait,
            period_s,
            wrist: (layout == HandLayoutKind::Planar).then_some(wrist),
            start_distal,
            start_polar,
            status,
            last_output: None,
            line_contacts: (layout == HandLayoutKind::StanfordJpl)
                .then(|| pose.kinematics.map(|k| k.distal_direction)),
        })
    }

    /// The gait's status after the last tick.
    pub fn status(&self) -> &GaitStatus {
        &self.status
    }
}

impl HandController for TwirlController {
    fn period_s(&self) -> f32 {
        self.period_s
    }

    fn update(&mut self, _time_s: f64, sensors: &JointSensors) -> Result<[[f32; 3]; 3], String> {
        let input = HandInput::new(sensors.angles, sensors.velocities);
        let pose = self.servo.sense(&input).map_err(|e| format!("{e:?}"))?;
        let senses = Senses::from_pose(&pose);
        let mut setpoints = self
            .gait
            .update(self.period_s, &senses)
            .map_err(|e| format!("{e:?}"))?;
        self.status = self.gait.status();
        if let Some(w) = self.wrist {
            for (f, s) in setpoints.iter_mut().enumerate() {
                let tip = pose.kinematics[f].tip - self.status.centre_estimate;
                let mut turn = polar(&tip) - self.start_polar[f];
                turn = twirl_core::angle::wrap_angle(turn);
                let direction = Rotation3::from_axis_angle(&Vector3::z_axis(), WRIST_FOLLOW * turn)
                    * self.start_distal[f];
                s.distal = Some(DistalHold {
                    direction,
                    stiffness_nm_per_rad: w.stiffness_nm_per_rad,
                    damping_nms_per_rad: w.damping_nms_per_rad,
                });
            }
        }
        if let Some(along_bar) = &self.line_contacts {
            hold_line_contacts(&mut setpoints, along_bar, LineContactGains::default());
        }
        let out = self
            .servo
            .forces(&pose, None, &setpoints)
            .map_err(|e| format!("{e:?}"))?;
        self.last_output = Some(out);
        Ok(out.torques().map(Into::into))
    }

    fn progress(&self) -> Progress {
        let slip_phase = match self.status.statics {
            StaticsLabels::ThreeFinger {
                pusher,
                fixed,
                disturbance,
            } => Some(SlipLabels {
                pusher,
                fixed,
                disturbance,
            }),
            _ => None,
        };
        Progress {
            regrasp: self.status.regrasp + 1,
            slip_phase,
        }
    }
}
