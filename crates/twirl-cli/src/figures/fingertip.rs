//! The finger of Figures 4-2 and 4-3, its flags, and how one actual force
//! (eq 22) becomes a CSV row and plot points.
//!
//! The paper's example is "the finger of the Stanford/JPL hand in the pose
//! used to obtain line contact with the object in the twirling operation",
//! with "a desired force in the y direction". The defaults are the default
//! hand's thumb (twirl-core's `StanfordJplHandLayout`: links 50 mm, l_f = 5
//! cm, fingertip 6 cm long, r_f = 5 mm) at its nominal twirling posture,
//! pressing +y into the bar.
//!
//! The actual force F_a is described against F_d in the frame
//! u = F_d / |F_d|, v = the distal direction made orthogonal to u (toward
//! the fingertip's end), w = v x u (the way theta_c grows at the pad):
//! `along` = atan2(F_a . v, F_a . u) is its tilt along the fingertip (the
//! azimuth in the plane of F_d and the fingertip, +-180 where the force
//! has turned round), `around` = atan2(F_a . w, |(F_a . u, F_a . v)|) its
//! tilt out of that plane, round the fingertip. With F_d along the contact
//! normal these are force angles, and past the friction angle the contact
//! slips, hence the cone drawn on both.

use clap::Args;
use nalgebra::Vector3;
use twirl_core::contact::{ContactError, ForceErrorAnalysis, ForceSample};
use twirl_core::finger::{StanfordJplDimensions, StanfordJplHandLayout};

use super::bar::MAX_FORCE_N;
use super::plot::{Panel, Series};
use super::{Csv, Numbers, OutputArgs, check, deg, finite, friction};
use crate::error::CliError;

/// The largest fingertip radius accepted, m.
pub const MAX_RADIUS_M: f32 = 0.1;
/// The largest |l_f| accepted, m: well past any fingertip.
pub const MAX_LENGTH_M: f32 = 1.0;
/// The most lines (theta_c values or l_f circles) in one figure.
pub const MAX_LINES: usize = 12;

/// The settings of Figures 4-2 and 4-3.
#[derive(Debug, Args)]
#[command(next_help_heading = "Finger settings")]
pub struct FingertipArgs {
    /// Joint angles q1,q2,q3 of the finger, deg; the default is the
    /// thumb's twirling posture (distal link along the bar, joint 3 bent
    /// back 45 deg), which is convergent; bend joint 3 back past a right
    /// angle (e.g. 0,120,-120) for the divergent pattern.
    #[arg(long, value_name = "Q1,Q2,Q3", value_parser = super::parse_triple, default_value = "0,45,-45", allow_hyphen_values = true)]
    pub posture: [f32; 3],
    /// F_d, the force the servo wants at its assumed contact (r_f = 0,
    /// l_f = 5 cm), world frame, N; the default is the paper's force in the
    /// y direction, into the bar's face under the thumb.
    #[arg(long, value_name = "FX,FY,FZ", value_parser = super::parse_triple, default_value = "0,1,0", allow_hyphen_values = true)]
    pub force: [f32; 3],
    /// r_f, the fingertip cylinder's radius, m (the servo assumes 0).
    #[arg(long = "r-f", value_name = "M", default_value_t = 0.005)]
    pub r_f: f32,
    /// Friction coefficient for the cone drawn on the angle plots.
    #[arg(long, value_name = "MU", default_value_t = 0.5)]
    pub mu: f32,
    /// Figure 4-2 only: contacts along the fingertip from START to END,
    /// l_f in m from joint 3 [default: 0,0.06, the whole fingertip].
    #[arg(long = "l-f-range", value_name = "START,END", value_parser = super::parse_pair, allow_hyphen_values = true)]
    pub l_f_range: Option<[f32; 2]>,
    /// Figure 4-2 only: theta_c of the lines of contacts, deg from the pad
    /// [default: 0, "along the bottom of the finger"].
    #[arg(long = "theta-c", value_name = "DEG,...", value_parser = super::parse_list, allow_hyphen_values = true)]
    pub theta_c: Option<Numbers>,
    /// Figure 4-3 only: l_f of each circle of contacts round the
    /// fingertip, m [default: 0.02,0.03,0.04,0.05,0.06; the servo assumes
    /// 0.05].
    #[arg(long = "l-f", value_name = "M,...", value_parser = super::parse_list, allow_hyphen_values = true)]
    pub l_f: Option<Numbers>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// One posture's analysis and the frame its forces are read in.
pub struct Fingertip {
    pub analysis: ForceErrorAnalysis,
    pub r_f: f32,
    pub friction_angle_deg: f32,
    /// |F_d|, N.
    pub desired: f32,
    u: Vector3<f32>,
    v: Vector3<f32>,
    w: Vector3<f32>,
}

impl FingertipArgs {
    /// Checks the finger's flags and sets up eq 21 at the posture.
    pub fn fingertip(&self) -> Result<Fingertip, CliError> {
        let shown = |v: [f32; 3]| format!("{},{},{}", v[0], v[1], v[2]);
        let r_f = finite("--r-f", self.r_f)?;
        check(
            "--r-f",
            r_f,
            (0.0..=MAX_RADIUS_M).contains(&r_f),
            &format!("the fingertip radius must be from 0 to {MAX_RADIUS_M} m"),
        )?;
        let mu = friction("--mu", self.mu)?;
        let layout = StanfordJplHandLayout {
            dimensions: StanfordJplDimensions {
                fingertip_radius: r_f,
                ..StanfordJplDimensions::default()
            },
            ..StanfordJplHandLayout::default()
        };
        let hand = layout
            .hand()
            .map_err(|e| CliError::BadInput(format!("--r-f = {r_f}: {e}")))?;
        let thumb = hand.fingers[0];
        let q = self.posture.map(f32::to_radians);
        let force = Vector3::from(self.force);
        let desired = force.norm();
        check(
            "--force",
            shown(self.force),
            desired > 0.0 && desired <= MAX_FORCE_N,
            &format!("the desired force must be non-zero and at most {MAX_FORCE_N} N"),
        )?;
        let analysis = ForceErrorAnalysis::new(&thumb, &q, &force)
            .map_err(|e| CliError::BadInput(format!("--posture = {}: {e}", shown(self.posture))))?;
        let u = force / desired;
        let d = analysis.kinematics().distal_direction;
        let across = d - d.dot(&u) * u;
        check(
            "--force",
            shown(self.force),
            across.norm() > 1e-3,
            "the desired force lies along the fingertip; its tilt along and round it is undefined",
        )?;
        let v = across.normalize();
        Ok(Fingertip {
            analysis,
            r_f,
            friction_angle_deg: deg(mu.atan()),
            desired,
            u,
            v,
            w: v.cross(&u),
        })
    }
}

/// The CSV header of Figures 4-2 and 4-3.
pub const COLUMNS: [&str; 10] = [
    "theta_c_deg",
    "l_f_m",
    "status",
    "force_x_N",
    "force_y_N",
    "force_z_N",
    "magnitude_ratio",
    "along_angle_deg",
    "around_angle_deg",
    "condition",
];

/// The three lines (along, around, magnitude) of one sweep.
#[derive(Default)]
pub struct SweepLines {
    pub along: Vec<(f64, f64)>,
    pub around: Vec<(f64, f64)>,
    pub ratio: Vec<(f64, f64)>,
    /// The largest angle between F_a and F_d, deg, and the ratio's range.
    pub worst_deviation_deg: f32,
    pub ratio_range: Option<(f32, f32)>,
}

impl Fingertip {
    /// Writes one sample's row and appends its points at `x` (NaN where
    /// the fingertip is singular, which breaks the lines).
    pub fn record(
        &self,
        csv: &mut Csv,
        lines: &mut SweepLines,
        x: f64,
        sample: &ForceSample,
    ) -> Result<(), CliError> {
        let c = sample.contact;
        let theta = deg(c.angle);
        match sample.result {
            Ok(actual) => {
                let f = actual.force;
                let (fu, fv, fw) = (f.dot(&self.u), f.dot(&self.v), f.dot(&self.w));
                let ratio = f.norm() / self.desired;
                let along = deg(fv.atan2(fu));
                let around = deg(fw.atan2(fu.hypot(fv)));
                let deviation = deg(fv.hypot(fw).atan2(fu));
                csv.row(&[
                    Some(&theta),
                    Some(&c.length),
                    Some(&"ok"),
                    Some(&f.x),
                    Some(&f.y),
                    Some(&f.z),
                    Some(&ratio),
                    Some(&along),
                    Some(&around),
                    Some(&actual.condition),
                ]);
                lines.along.push((x, f64::from(along)));
                lines.around.push((x, f64::from(around)));
                lines.ratio.push((x, f64::from(ratio)));
                lines.worst_deviation_deg = lines.worst_deviation_deg.max(deviation);
                lines.ratio_range = Some(match lines.ratio_range {
                    None => (ratio, ratio),
                    Some((lo, hi)) => (lo.min(ratio), hi.max(ratio)),
                });
            }
            Err(ContactError::Singular { condition, .. }) => {
                csv.row(&[
                    Some(&theta),
                    Some(&c.length),
                    Some(&"singular"),
                    None,
                    None,
                    None,
                    None,
                    None,
                    None,
                    Some(&condition),
                ]);
                for line in [&mut lines.along, &mut lines.around, &mut lines.ratio] {
                    line.push((x, f64::NAN));
                }
            }
            Err(e) => {
                return Err(CliError::BadInput(format!(
                    "contact at l_f = {} m, theta_c = {theta} deg: {e}",
                    c.length
                )));
            }
        }
        Ok(())
    }

    /// The three panels, one line per sweep in each.
    pub fn panels(&self, sweeps: Vec<(String, SweepLines)>) -> Vec<Panel> {
        let phi = Some(f64::from(self.friction_angle_deg));
        let mut along = Vec::new();
        let mut around = Vec::new();
        let mut ratio = Vec::new();
        for (label, lines) in sweeps {
            let series = |points| Series {
                label: label.clone(),
                points,
            };
            along.push(series(lines.along));
            around.push(series(lines.around));
            ratio.push(series(lines.ratio));
        }
        vec![
            Panel {
                y_label: "force tilt along the fingertip (deg)".into(),
                series: along,
                friction_angle_deg: phi,
                log_y: false,
            },
            Panel {
                y_label: "force tilt round the fingertip (deg)".into(),
                series: around,
                friction_angle_deg: phi,
                log_y: false,
            },
            Panel {
                y_label: "force magnitude |F_a| / |F_d|".into(),
                series: ratio,
                friction_angle_deg: None,
                log_y: true,
            },
        ]
    }
}

/// A list flag's values (1 to [`MAX_LINES`] of them), each checked by `ok`.
pub fn list(
    flag: &str,
    values: &[f32],
    ok: impl Fn(f32) -> bool,
    why: &str,
) -> Result<(), CliError> {
    let shown: Vec<String> = values.iter().map(f32::to_string).collect();
    check(
        flag,
        shown.join(","),
        (1..=MAX_LINES).contains(&values.len()),
        &format!("need 1 to {MAX_LINES} values"),
    )?;
    for &v in values {
        check(flag, v, v.is_finite() && ok(v), why)?;
    }
    Ok(())
}
