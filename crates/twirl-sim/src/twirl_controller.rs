//! twirl-servo's force servo and twirling gait as the simulator's
//! controller: joint sensors in, the gait's spherical set points through the
//! force servo (eqs 14-20), joint torques out.
//!
//! The gait leaves the planar stand-in's third degree of freedom (its
//! redundant wrist) free; this adapter adds a distal-link hold
//! ([`DistalHold`]). Each finger keeps to its own sector of the bar (it
//! rides the bar forward about 150 degrees and hops back), centred
//! [`SECTOR_LAG_RAD`] behind its base's polar angle about the bar. The
//! distal link points at the bar from that sector's centre, turned by
//! [`WRIST_FOLLOW`] of the fingertip's polar angle from there: at both ends
//! of the sector it then comes at its face from the base's side. Turning
//! it from its start direction instead (the start posture puts it along
//! the face normal) left the finger brought round with its distal link
//! pointing through the bar: it struck a corner and landed on the wrong
//! face. The start posture's offset from this rule is kept until the
//! finger's first Travel, when it is off the bar, and fades out there.
//! Holding the link radial needed over 230 degrees of wrist travel
//! (measured here); a small follow also leaves the locked fingertips to roll on
//! their faces as the bar turns, which is the contact creep the gait's
//! landing offset matches. The Stanford/JPL layout needs no hold (its
//! Jacobian is square).

use nalgebra::Vector3;
use twirl_core::angle::wrap_angle;
use twirl_core::finger::JointLimits;
use twirl_servo::force_servo::{
    DistalHold, FingerSetpoint, ForceServo, HandInput, HandOutput, HandPose, ServoConfig,
};
use twirl_servo::gait::{
    Gait, GaitConfig, GaitStatus, PaperConfig, PaperGait, Phase, Reach, Roles, Senses,
    StaticsLabels, Workspace,
};
use twirl_servo::pose_estimate::{PoseEstimate, PoseEstimator};

use crate::config::{HandLayoutKind, SimConfig};
use crate::gait_choice::TactileUses;
use crate::hand_setup::HandSetup;
use crate::line_contact::{LineContactGains, hold_line_contacts};
use crate::object_pose::twirl_plane;
use crate::scene::Scene;
use crate::sensors::JointSensors;
use crate::simulation::{ControllerError, HandController, Progress, SlipLabels};
use crate::tactile::{FingertipFrame, TipCylinder};

/// Fraction of the fingertip's polar angle the planar distal link follows.
pub const WRIST_FOLLOW: f32 = 0.15;

/// How far a finger's sector centre lags its base's polar angle about
/// the bar, against the turn, rad: 25 degrees, chosen from the gait's
/// geometry (a finger's ride, from landing to lift, sits a little behind
/// its base), not tuned.
pub const SECTOR_LAG_RAD: f32 = 0.44;

/// Distal hold of the planar stand-in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WristGains {
    /// Fraction of the fingertip's polar angle the distal link follows.
    pub follow: f32,
    /// How far each finger's sector centre lags its base's polar angle
    /// about the bar, against the turn, rad.
    pub sector_lag_rad: f32,
    /// N m/rad.
    pub stiffness_nm_per_rad: f32,
    /// N m s/rad.
    pub damping_nms_per_rad: f32,
}

impl Default for WristGains {
    fn default() -> Self {
        Self {
            follow: WRIST_FOLLOW,
            sector_lag_rad: SECTOR_LAG_RAD,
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
    sector_centre: [f32; 3],
    start_offset: [f32; 3],
    offset_left: [f32; 3],
    status: GaitStatus,
    pub(crate) last_output: Option<HandOutput>,
    /// 3D layout: each distal link's direction along the bar.
    line_contacts: Option<[Vector3<f32>; 3]>,
    /// The paper's gait, when it drives the hand instead of the sweep.
    paper: Option<PaperGait>,
    /// The bar's pose from the joint sensors alone, kept beside the paper
    /// gait (which lifts and lands the fingers it follows).
    pose: Option<PoseTracking>,
    /// The fingertips' cylinder, where a tactile report is placed.
    tip_cylinder: TipCylinder,
    /// What the tactile reports are used for, when there are any.
    tactile_uses: TactileUses,
    /// The fingers' reachable workspace every set point is checked
    /// against before it is commanded (`None`: the axial layout, whose
    /// fingertip lies flat along the bar, has no closed form for it).
    workspace: Option<Workspace>,
}

/// The workspace the set points of a hand of `layout`, within `limits`,
/// are checked against.
fn workspace_for(
    layout: HandLayoutKind,
    limits: Option<JointLimits>,
) -> Result<Option<Workspace>, String> {
    let reach = match layout {
        HandLayoutKind::Planar => Reach::Planar,
        HandLayoutKind::StanfordJpl => Reach::StanfordJpl,
        HandLayoutKind::Axial => return Ok(None),
    };
    Workspace::new(reach, limits)
        .map(Some)
        .map_err(|e| e.to_string())
}

/// The pose estimate and what it last gave.
#[derive(Debug, Clone, Copy)]
struct PoseTracking {
    estimator: PoseEstimator,
    /// The last estimate; `None` once the estimator refused an input or an
    /// event (it then stops: the gait does not depend on it).
    estimate: Option<PoseEstimate>,
    lost: bool,
    /// The paper gait's phase at the last tick.
    phase: Phase,
    /// A landing finger and its face, waiting for its tactile sensor to
    /// feel the bar before it is anchored there.
    pending: Option<(usize, usize)>,
}

impl PoseTracking {
    /// Tracking from the first grasp, all three fingers on their faces:
    /// the gait's first tick lifts H as any regrasp's does.
    fn new(estimator: PoseEstimator) -> Self {
        Self {
            estimator,
            estimate: None,
            lost: false,
            phase: Phase::Slip,
            pending: None,
        }
    }

    /// Follows the paper gait's lifts and landings (the face each finger
    /// holds comes from the gait, never from the contacts), then updates
    /// from the fingertips of the sensed `pose`. With `felt` (which
    /// fingertips a tactile sensor feels touching), a landing finger is
    /// anchored to its face once it is felt, not when the slip begins.
    fn update(&mut self, gait: &PaperGait, pose: &HandPose, felt: Option<[bool; 3]>) {
        if self.lost {
            return;
        }
        let phase = gait.phase();
        let Roles { h, p, q } = gait.roles();
        let mut event = Ok(());
        if phase != self.phase {
            event = match phase {
                // A regrasp begins: H lifts, and the last slip's pusher (now
                // P) slid, which the rolling model does not follow, so its
                // place is anchored afresh from the fixed finger, which
                // stuck (the angle is held meanwhile: the slip's pair gave
                // it).
                Phase::Lift => {
                    self.pending = self.pending.filter(|&(f, _)| f != h);
                    let face_p = self.estimator.faces().get(p).copied().flatten();
                    self.estimator.release(h).and_then(|()| match face_p {
                        Some(face) if self.phase == Phase::Slip => self.estimator.land(p, face),
                        _ => Ok(()),
                    })
                }
                // The pusher lands on the roller's face.
                Phase::Slip => {
                    let face = self.estimator.faces().get(q).copied().flatten();
                    self.pending = face.map(|face| (h, face));
                    Ok(())
                }
                _ => Ok(()),
            };
            self.phase = phase;
        }
        if let Some((finger, face)) = self.pending {
            let touching = felt.is_none_or(|felt| felt[finger]);
            if touching && event.is_ok() {
                self.pending = None;
                event = self.estimator.land(finger, face);
            }
        }
        let (tips, angles) = twirl_plane().fingertips(&pose.kinematics);
        match event.and_then(|()| self.estimator.update(&tips, &angles)) {
            Ok(estimate) => self.estimate = Some(estimate),
            Err(_) => {
                self.lost = true;
                self.estimate = None;
            }
        }
    }
}

fn polar(v: &Vector3<f32>) -> f32 {
    v.y.atan2(v.x)
}

/// The distal link's world angle for a fingertip at polar angle `theta`
/// about the bar: pointing at the bar from the sector's centre `centre`,
/// turned by `follow` of the tip's polar angle from there.
fn distal_rule(centre: f32, follow: f32, theta: f32) -> f32 {
    centre + core::f32::consts::PI + follow * wrap_angle(theta - centre)
}

impl TwirlController {
    /// The controller for the hand of `scene`, built from `config`, with
    /// the default servo and wrist gains and the gait `gait_config`,
    /// ticking every `period_s`: what the CLI, the tests and the benches run.
    pub fn for_scene(
        scene: &Scene,
        config: &SimConfig,
        gait_config: GaitConfig,
        period_s: f32,
    ) -> Result<Self, String> {
        let mut c = Self::new(
            scene.setup(),
            config.hand.layout,
            scene.tip_cylinder(),
            ServoConfig::default(),
            gait_config,
            period_s,
            WristGains::default(),
        )?;
        c.workspace = workspace_for(config.hand.layout, config.hand.joint_limits())?;
        Ok(c)
    }

    /// A controller for the hand of `setup` (its fingertips' cylinder
    /// `tip_cylinder`, where tactile reports are placed), ticking every
    /// `period_s`.
    pub fn new(
        setup: &HandSetup,
        layout: HandLayoutKind,
        tip_cylinder: TipCylinder,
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
        let sign = gait_config.direction.sign();
        let sector_centre = [0, 1, 2].map(|f| {
            polar(&(setup.geometry.fingers[f].base_position - status.centre_estimate))
                - wrist.sector_lag_rad * sign
        });
        let start_offset = [0, 1, 2].map(|f| {
            let k = &pose.kinematics[f];
            let rule = distal_rule(
                sector_centre[f],
                wrist.follow,
                polar(&(k.tip - status.centre_estimate)),
            );
            wrap_angle(polar(&k.distal_direction) - rule)
        });
        Ok(Self {
            servo,
            gait,
            period_s,
            wrist: (layout == HandLayoutKind::Planar).then_some(wrist),
            sector_centre,
            start_offset,
            offset_left: [1.0; 3],
            status,
            last_output: None,
            line_contacts: (layout != HandLayoutKind::Planar)
                .then(|| pose.kinematics.map(|k| k.distal_direction)),
            paper: None,
            pose: None,
            tip_cylinder,
            tactile_uses: TactileUses::default(),
            workspace: workspace_for(layout, None)?,
        })
    }

    /// The controller driving the hand with the paper's gait.
    pub fn paper(
        scene: &Scene,
        config: &SimConfig,
        paper: PaperConfig,
        period_s: f32,
    ) -> Result<Self, String> {
        let mut c = Self::for_scene(scene, config, GaitConfig::default(), period_s)?;
        let input = HandInput::new(scene.setup().initial_joint_angles, [[0.0; 3]; 3]);
        let pose = c.servo.sense(&input).map_err(|e| format!("{e:?}"))?;
        let gait =
            PaperGait::new(paper, &Senses::from_pose(&pose)).map_err(|e| format!("{e:?}"))?;
        c.status = gait.gait_status();
        // A bar the estimator does not know (a general polygon) runs
        // without an estimate.
        c.pose = crate::object_pose::pose_estimator(scene)
            .ok()
            .map(PoseTracking::new);
        c.paper = Some(gait);
        Ok(c)
    }

    /// The controller for the gait `gait` chooses: the paper gait (its
    /// configuration from [`crate::gait_choice::paper_config`]) or the
    /// sweep with its defaults.
    pub fn for_gait(
        scene: &Scene,
        config: &SimConfig,
        gait: &crate::gait_choice::GaitSettings,
        period_s: f32,
    ) -> Result<Self, String> {
        match gait.kind {
            crate::gait_choice::GaitKind::Sweep => {
                Self::for_scene(scene, config, GaitConfig::default(), period_s)
            }
            crate::gait_choice::GaitKind::Paper => {
                let mut paper = crate::gait_choice::paper_config(scene, config, &gait.paper)
                    .map_err(|e| e.to_string())?;
                paper.land_on_touch = gait.tactile.land_on_touch;
                Self::paper(scene, config, paper, period_s)
            }
        }
        .map(|c| c.with_tactile_uses(gait.tactile))
    }

    /// This controller using the tactile reports (when the hand has
    /// sensors) for `uses`; the gait's own use, `land_on_touch`, is set in
    /// its configuration.
    pub fn with_tactile_uses(mut self, uses: TactileUses) -> Self {
        self.tactile_uses = uses;
        self
    }

    /// The paper gait, when it drives the hand.
    pub fn paper_gait(&self) -> Option<&PaperGait> {
        self.paper.as_ref()
    }

    /// The sweep gait's set points this tick, with its wrist rule.
    fn sweep_setpoints(
        &mut self,
        pose: &HandPose,
        senses: &Senses,
    ) -> Result<[FingerSetpoint; 3], String> {
        let mut setpoints = self
            .gait
            .update(self.period_s, senses)
            .map_err(|e| format!("{e:?}"))?;
        self.status = self.gait.status();
        if let Some(w) = self.wrist {
            let st = &self.status;
            if st.phase == Phase::Travel {
                let h = st.roles.h;
                let s = (st.phase_time_s / self.gait.config().travel_time_s).clamp(0.0, 1.0);
                if let Some(left) = self.offset_left.get_mut(h) {
                    *left = left.min(1.0 - s * s * (3.0 - 2.0 * s));
                }
            }
            for (f, s) in setpoints.iter_mut().enumerate() {
                let tip = pose.kinematics[f].tip - st.centre_estimate;
                let angle = distal_rule(self.sector_centre[f], w.follow, polar(&tip))
                    + self.start_offset[f] * self.offset_left[f];
                s.distal = Some(DistalHold {
                    direction: Vector3::new(angle.cos(), angle.sin(), 0.0),
                    stiffness_nm_per_rad: w.stiffness_nm_per_rad,
                    damping_nms_per_rad: w.damping_nms_per_rad,
                });
            }
        }
        Ok(setpoints)
    }

    /// The gait's status after the last tick.
    pub fn status(&self) -> &GaitStatus {
        &self.status
    }

    /// Where each fingertip's tactile sensor says it touches, as a world
    /// point from the controller's own forward kinematics of the sensed
    /// joint angles (the servo applies its force there); `None` for a
    /// finger without a report, or without tactile sensors.
    fn sensed_contact_points(
        &self,
        pose: &HandPose,
        sensors: &JointSensors,
    ) -> [Option<Vector3<f32>>; 3] {
        let Some(report) = sensors.tactile.filter(|_| self.tactile_uses.servo_contact) else {
            return [None; 3];
        };
        let fingers = &self.servo.hand().fingers;
        [0, 1, 2].map(|f| {
            let location = report.contacts[f]?;
            let frame = FingertipFrame::from_kinematics(
                &pose.kinematics[f],
                self.tip_cylinder,
                fingers[f].fingertip_radius,
            );
            Some(frame.point(&location))
        })
    }
}

impl HandController for TwirlController {
    fn period_s(&self) -> f32 {
        self.period_s
    }

    fn update(
        &mut self,
        _time_s: f64,
        sensors: &JointSensors,
    ) -> Result<[[f32; 3]; 3], ControllerError> {
        let input = HandInput::new(sensors.angles, sensors.velocities);
        let pose = self.servo.sense(&input).map_err(|e| format!("{e:?}"))?;
        let mut senses = Senses::from_pose(&pose);
        senses.tactile = sensors.tactile.map(|report| report.contacts);
        let mut setpoints = match &mut self.paper {
            Some(paper) => {
                let mut setpoints = paper
                    .update(self.period_s, &senses)
                    .map_err(|e| format!("{e:?}"))?;
                if self.wrist.is_none() {
                    for s in &mut setpoints {
                        s.distal = None;
                    }
                }
                self.status = paper.gait_status();
                setpoints
            }
            None => self.sweep_setpoints(&pose, &senses)?,
        };
        if let Some(along_bar) = &self.line_contacts {
            hold_line_contacts(&mut setpoints, along_bar, LineContactGains::default());
        }
        if let Some(workspace) = &self.workspace {
            workspace
                .check(self.servo.hand(), &pose, &setpoints, None)
                .map_err(|e| ControllerError::Unreachable(e.to_string()))?;
        }
        let contacts = self.sensed_contact_points(&pose, sensors);
        let out = self
            .servo
            .forces_at_contacts(&pose, None, &setpoints, &contacts)
            .map_err(|e| format!("{e:?}"))?;
        self.last_output = Some(out);
        if let (Some(paper), Some(tracking)) = (&self.paper, &mut self.pose) {
            let felt = sensors
                .tactile
                .filter(|_| self.tactile_uses.estimate_on_touch)
                .map(|report| report.contacts.map(|c| c.is_some()));
            tracking.update(paper, &pose, felt);
        }
        Ok(out.torques().map(Into::into))
    }

    fn progress(&self) -> Progress {
        if let Some(paper) = &self.paper {
            return Progress {
                regrasp: paper.regrasp() + 1,
                slip_phase: paper
                    .slip_labels()
                    .map(|(pusher, fixed, disturbance)| SlipLabels {
                        pusher,
                        fixed,
                        disturbance,
                    }),
                rolling: paper.phase() == Phase::Roll,
                commanded_load: paper
                    .slip_load()
                    .map(|(f1r_n, f3_n)| crate::simulation::CommandedLoad { f1r_n, f3_n }),
                object_estimate: self.pose.and_then(|t| t.estimate),
            };
        }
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
            ..Progress::default()
        }
    }
}
