//! [`RunSummary`]: what `twirl sim --json` prints, what the log's `summary` record holds,
//! and the table at the end of a run.

use std::fmt;

use serde::Serialize;
use twirl_sim::Summary;
use twirl_sim::object_pose::PoseErrorSummary;

/// One regrasp, ground truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegraspSummary {
    /// 1 for the first.
    pub index: u32,
    /// Rotation of the bar over the regrasp, degrees.
    pub rotation_deg: f64,
    /// Rotation during its slip phase (section 2's three-finger grasp), degrees: the
    /// Figure 2-3 slip. The same as `measured_slip_deg`.
    pub slip_deg: f64,
    /// Rotation during its slip phase, degrees (the name the top level's list keeps).
    pub measured_slip_deg: f64,
    /// Eq 13's prediction for that phase, degrees; left out when there is none, with
    /// `no_prediction_because` in its place.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicted_slip_deg: Option<f64>,
    /// Eq 13's slide of the pusher for the predicted rotation, less what its fingertip
    /// rolls, mm; left out with the prediction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicted_slide_mm: Option<f64>,
    /// Why there is no prediction, when there is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub no_prediction_because: Option<String>,
    /// The finger that slid most in the slip phase (0 is the thumb); left out if none slid.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slipped_finger: Option<usize>,
    /// Rotation during the roll about the next higher finger, degrees (0 for the sweep).
    pub roll_deg: f64,
    /// The rest of the rotation (lift, landing; the sweep gait's sweep), degrees.
    pub other_deg: f64,
    /// The pusher of the slip phase (section 2's finger 1); left out if it had none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pusher: Option<usize>,
    /// How far each fingertip slid on the bar in the slip phase, mm.
    pub slide_mm: [f64; 3],
    /// Start and end, simulated s.
    pub start_s: f64,
    /// End, simulated s.
    pub end_s: f64,
}

/// The run's summary. The keys the issue asks for come first; `per_regrasp_deg`,
/// `predicted_slip_deg` and `measured_slip_deg` have one entry per completed regrasp.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// Regrasps completed.
    pub regrasps_completed: usize,
    /// Total rotation about the long axis, degrees, unwrapped (counter-clockwise positive).
    pub rotation_deg: f64,
    /// Whole half-revolutions turned.
    pub half_revolutions: u32,
    /// Each completed regrasp's rotation, degrees.
    pub per_regrasp_deg: Vec<f64>,
    /// Eq 13's prediction of each regrasp's slip-phase rotation, degrees (`null` where the
    /// grasp at the phase's start gave none).
    pub predicted_slip_deg: Vec<Option<f64>>,
    /// Each regrasp's measured slip-phase rotation, degrees.
    pub measured_slip_deg: Vec<f64>,
    /// Net translation of the bar's centre from its start, mm.
    pub net_slip_mm: f64,
    /// `null`, or how the run failed: dropped, yaw, collision, finger_collision, jammed or
    /// diverged.
    pub failure: Option<String>,
    /// What was seen at the failure.
    pub failure_detail: Option<String>,
    /// Simulated time of the failure, s.
    pub failure_time_s: Option<f64>,
    /// Simulated time, s.
    pub sim_seconds: f64,
    /// Wall time of the whole run, logging included, s.
    pub wall_seconds: f64,
    /// Physics steps (with the controller) per wall second, logging excluded.
    pub steps_per_second: f64,
    /// Simulated seconds per wall second, logging included.
    pub real_time_factor: f64,
    /// Net translation per revolution, mm (`null` below one revolution).
    pub translation_per_revolution_mm: Option<f64>,
    /// The farthest the bar's centre got from its start, mm.
    pub max_excursion_mm: f64,
    /// The bar's displacement over each whole revolution (six regrasps), mm: from the
    /// start of the revolution's first regrasp to the end of its sixth.
    pub displacement_per_revolution_mm: Vec<f64>,
    /// The controller's estimate of the bar's pose from its joint sensors
    /// alone, against ground truth: left out when the controller keeps none
    /// (the sweep gait).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose_estimate_error: Option<PoseEstimateErrorSummary>,
    /// Physics steps taken.
    pub steps: u64,
    /// Whether Ctrl-C stopped the run.
    pub interrupted: bool,
    /// Per regrasp, in full.
    pub regrasps: Vec<RegraspSummary>,
}

/// The pose estimate's error over a run, RMS and worst of each part: the
/// angle and the centre across the held faces are observed from the
/// fingertips; along the faces the centre is carried (dead reckoning), so
/// its error is a drift, reported apart.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseEstimateErrorSummary {
    /// Controller ticks compared.
    pub samples: u64,
    /// Angle error, RMS and worst, degrees.
    pub angle_rms_deg: f64,
    /// Worst angle error, degrees.
    pub angle_worst_deg: f64,
    /// Centre error across the held faces, RMS, mm.
    pub across_rms_mm: f64,
    /// Worst across the faces, mm.
    pub across_worst_mm: f64,
    /// Centre error along the held faces (carried), RMS, mm.
    pub along_rms_mm: f64,
    /// Worst along the faces, mm.
    pub along_worst_mm: f64,
    /// Whole centre error, RMS, mm.
    pub position_rms_mm: f64,
    /// Worst whole centre error, mm.
    pub position_worst_mm: f64,
}

impl PoseEstimateErrorSummary {
    fn new(e: &PoseErrorSummary) -> Self {
        let mm = |m: f32| f64::from(m) * 1e3;
        Self {
            samples: e.samples,
            angle_rms_deg: f64::from(e.angle_rad.rms).to_degrees(),
            angle_worst_deg: f64::from(e.angle_rad.worst).to_degrees(),
            across_rms_mm: mm(e.across_m.rms),
            across_worst_mm: mm(e.across_m.worst),
            along_rms_mm: mm(e.along_m.rms),
            along_worst_mm: mm(e.along_m.worst),
            position_rms_mm: mm(e.position_m.rms),
            position_worst_mm: mm(e.position_m.worst),
        }
    }
}

impl RunSummary {
    /// From the simulator's summary, the wall time of the whole run, and whether it was
    /// interrupted.
    pub fn new(s: &Summary, wall_seconds: f64, interrupted: bool) -> Self {
        let regrasps: Vec<RegraspSummary> = s
            .regrasps
            .iter()
            .map(|r| RegraspSummary {
                index: r.index,
                rotation_deg: r.rotation_deg,
                slip_deg: r.slip_phase_rotation_deg,
                measured_slip_deg: r.slip_phase_rotation_deg,
                predicted_slide_mm: r.predicted_slide_m.map(|m| f64::from(m) * 1e3),
                predicted_slip_deg: r
                    .predicted_slip_rotation_deg
                    .as_ref()
                    .ok()
                    .map(|&d| f64::from(d)),
                no_prediction_because: r.predicted_slip_rotation_deg.clone().err(),
                slipped_finger: r.slipped_finger,
                roll_deg: r.roll_rotation_deg,
                other_deg: r.other_rotation_deg,
                pusher: r.labels.map(|l| l.pusher),
                slide_mm: r.slide_m.map(|m| f64::from(m) * 1e3),
                start_s: r.start_s,
                end_s: r.end_s,
            })
            .collect();
        Self {
            regrasps_completed: regrasps.len(),
            rotation_deg: s.rotation_deg,
            half_revolutions: s.half_revolutions,
            per_regrasp_deg: regrasps.iter().map(|r| r.rotation_deg).collect(),
            predicted_slip_deg: regrasps.iter().map(|r| r.predicted_slip_deg).collect(),
            measured_slip_deg: regrasps.iter().map(|r| r.measured_slip_deg).collect(),
            net_slip_mm: f64::from(s.translation_m) * 1e3,
            failure: s.failure.as_ref().map(|f| f.mode.to_string()),
            failure_detail: s.failure.as_ref().map(|f| f.detail.clone()),
            failure_time_s: s.failure.as_ref().map(|f| f.time_s),
            sim_seconds: s.sim_time_s,
            wall_seconds,
            steps_per_second: s.steps_per_s(),
            real_time_factor: if wall_seconds > 0.0 {
                s.sim_time_s / wall_seconds
            } else {
                0.0
            },
            translation_per_revolution_mm: s
                .translation_per_revolution_m
                .map(|m| f64::from(m) * 1e3),
            max_excursion_mm: f64::from(s.max_excursion_m) * 1e3,
            displacement_per_revolution_mm: per_revolution(s),
            pose_estimate_error: s
                .pose_estimate_error
                .as_ref()
                .map(PoseEstimateErrorSummary::new),
            steps: s.steps,
            interrupted,
            regrasps,
        }
    }
}

/// Six regrasps a revolution: the bar's displacement over each whole one, mm.
fn per_revolution(s: &Summary) -> Vec<f64> {
    let mut out = Vec::new();
    let mut from = [0.0f32; 3];
    for chunk in s.regrasps.chunks_exact(6) {
        let to = chunk[5].position_m;
        let d = ((to[0] - from[0]).powi(2) + (to[1] - from[1]).powi(2) + (to[2] - from[2]).powi(2))
            .sqrt();
        out.push(f64::from(d) * 1e3);
        from = to;
    }
    out
}

fn finger(f: Option<usize>) -> String {
    f.map_or_else(|| "none".to_owned(), |f| format!("finger {f}"))
}

/// The short table printed at the end of a run.
impl fmt::Display for RunSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.regrasps.is_empty() {
            writeln!(
                f,
                "regrasp  rotation   roll       slip phase  eq 13      other      slipped    \
                 slide    eq 13"
            )?;
            for r in &self.regrasps {
                let predicted = r
                    .predicted_slip_deg
                    .map_or_else(|| "none*".to_owned(), |d| format!("{d:.1} deg"));
                // The pusher's slide beside eq 13's: the finger the paper says slips.
                let slide = r
                    .pusher
                    .map_or_else(|| "-".to_owned(), |p| format!("{:.1} mm", r.slide_mm[p]));
                let predicted_slide = r
                    .predicted_slide_mm
                    .map_or_else(|| "-".to_owned(), |d| format!("{d:.1} mm"));
                writeln!(
                    f,
                    "{:<8} {:<10} {:<10} {:<11} {:<10} {:<10} {:<10} {:<8} {}",
                    r.index,
                    format!("{:.1} deg", r.rotation_deg),
                    format!("{:.1} deg", r.roll_deg),
                    format!("{:.1} deg", r.measured_slip_deg),
                    predicted,
                    format!("{:.1} deg", r.other_deg),
                    finger(r.slipped_finger),
                    slide,
                    predicted_slide
                )?;
            }
            if self.regrasps.iter().any(|r| r.predicted_slip_deg.is_none()) {
                let why = self
                    .regrasps
                    .iter()
                    .find_map(|r| r.no_prediction_because.as_deref())
                    .unwrap_or("");
                writeln!(
                    f,
                    "* eq 13 gave none (e.g. {why}); the JSON summary says why for each"
                )?;
            }
        }
        let outcome = match (&self.failure, self.interrupted) {
            (Some(mode), _) => format!(
                "failed: {mode} at {:.2} s ({})",
                self.failure_time_s.unwrap_or(self.sim_seconds),
                self.failure_detail.as_deref().unwrap_or("")
            ),
            (None, true) => "interrupted (Ctrl-C)".to_owned(),
            (None, false) => "no failure".to_owned(),
        };
        writeln!(
            f,
            "regrasps     {} completed, {outcome}",
            self.regrasps_completed
        )?;
        writeln!(
            f,
            "rotation     {:.1} deg ({} half-revolutions)",
            self.rotation_deg, self.half_revolutions
        )?;
        writeln!(
            f,
            "translation  {:.2} mm from the start, {:.2} mm at most",
            self.net_slip_mm, self.max_excursion_mm
        )?;
        if let Some(e) = &self.pose_estimate_error {
            writeln!(
                f,
                "estimate     from the joint sensors: angle {:.2} deg RMS ({:.2} worst), across \
                 the faces {:.2} mm ({:.2}), along them (carried) {:.2} mm ({:.2})",
                e.angle_rms_deg,
                e.angle_worst_deg,
                e.across_rms_mm,
                e.across_worst_mm,
                e.along_rms_mm,
                e.along_worst_mm
            )?;
        }
        write!(
            f,
            "time         {:.2} s simulated in {:.2} s ({:.1}x real time, {:.0} steps/s)",
            self.sim_seconds, self.wall_seconds, self.real_time_factor, self.steps_per_second
        )
    }
}
