//! `twirl statics --grasp FILE [--json]`: one planar grasp, evaluated;
//! `twirl statics --figure 2-2|2-3`: the paper's Figures 2-2 and 2-3.

use std::io::Write;
use std::path::PathBuf;

use clap::{ArgGroup, Args, ValueEnum};
use serde::Serialize;
use twirl_core::statics::{ContactState, FingerForce, GraspSolution, SlideDirection, solve_grasp};

use crate::error::CliError;
use crate::figures::{self, bar::BarFigureArgs};
use crate::grasp_file;

/// Which of section 2's figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StaticsFigure {
    /// Figure 2-2: force angles at fingers 1 and 2 against the force at finger 3.
    #[value(name = "2-2")]
    ForceAnglesVsF3,
    /// Figure 2-3: force angles against the rotation beta about finger 2.
    #[value(name = "2-3")]
    ForceAnglesVsRotation,
}

/// Arguments of `twirl statics`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("input").required(true).args(["grasp", "figure"])))]
#[command(allow_negative_numbers = true)]
pub struct StaticsArgs {
    /// The grasp, a TOML file: three [[contact]] tables (position in m, unit
    /// inward normal, mu) in the order finger 1, 2, 3, and a [load] table
    /// (f1r in N, finger 1's push toward finger 2; f3 = [x, y] in N, finger
    /// 3's force). See examples/grasp.toml.
    #[arg(long, value_name = "FILE")]
    pub grasp: Option<PathBuf>,
    /// Print one JSON object on stdout instead of the table (with --grasp).
    #[arg(long, conflicts_with = "figure")]
    pub json: bool,
    /// Draw one of the paper's figures instead, for a parallel-edged bar:
    /// writes figure-2-2.csv/.svg or figure-2-3.csv/.svg into --out-dir.
    #[arg(long, value_enum)]
    pub figure: Option<StaticsFigure>,
    #[command(flatten)]
    pub bar: BarFigureArgs,
}

/// Evaluates the grasp file, or draws the figure.
pub fn run(args: &StaticsArgs) -> Result<(), CliError> {
    match (&args.grasp, args.figure) {
        (Some(path), _) => {
            if let Some(flag) = args.bar.output.given() {
                return Err(CliError::BadInput(format!(
                    "{flag} is a setting of --figure, not of --grasp"
                )));
            }
            evaluate(path, args.json)
        }
        (None, Some(which)) => {
            let figure = match which {
                StaticsFigure::ForceAnglesVsF3 => figures::figure_2_2::figure(&args.bar)?,
                StaticsFigure::ForceAnglesVsRotation => figures::figure_2_3::figure(&args.bar)?,
            };
            figures::write_and_report(args.bar.output.dir(), &figure)
        }
        // clap's group requires one of the two.
        (None, None) => Err(CliError::BadInput("need --grasp FILE or --figure".into())),
    }
}

/// Reads the grasp, solves it and prints the report.
fn evaluate(path: &std::path::Path, as_json: bool) -> Result<(), CliError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::BadInput(format!("{name}: cannot read the file: {e}")))?;
    let grasp = grasp_file::parse(&text).map_err(|m| CliError::BadInput(format!("{name}: {m}")))?;
    let solution = solve_grasp(&grasp.contacts, &grasp.load)
        .map_err(|e| CliError::BadInput(format!("{name}: {e}")))?;
    let out = if as_json {
        json(&solution)?
    } else {
        table(&name, &solution)
    };
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(out.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(|e| CliError::Failed(format!("writing stdout: {e}")))
}

/// One finger in the JSON report.
#[derive(Serialize)]
struct FingerReport {
    finger: u8,
    /// N, on the object.
    force: [f32; 2],
    /// N, along the inward normal.
    normal: f32,
    /// N, along t = n rotated +90 degrees.
    tangential: f32,
    force_angle_deg: f32,
    friction_angle_deg: f32,
    state: &'static str,
    /// "+t" or "-t": how the object slides relative to a slipping finger.
    slide: Option<&'static str>,
}

/// The JSON report.
#[derive(Serialize)]
struct Report {
    fingers: Vec<FingerReport>,
    in_equilibrium: bool,
    breaking_fingers: Vec<u8>,
    /// N, eq 8's reaction at finger 1 along theta_1 (r_1 from finger 2 to finger 1, turned +90 degrees).
    f1_theta: f32,
}

fn slide_word(slide: Option<SlideDirection>) -> Option<&'static str> {
    slide.map(|s| match s {
        SlideDirection::PositiveTangent => "+t",
        SlideDirection::NegativeTangent => "-t",
    })
}

fn json(s: &GraspSolution) -> Result<String, CliError> {
    let report = Report {
        fingers: s
            .fingers
            .iter()
            .zip(1u8..)
            .map(|(f, finger)| FingerReport {
                finger,
                force: [f.force.x, f.force.y],
                normal: f.normal,
                tangential: f.tangential,
                force_angle_deg: f.force_angle.to_degrees(),
                friction_angle_deg: f.friction_angle.to_degrees(),
                state: f.state.as_str(),
                slide: slide_word(f.slide),
            })
            .collect(),
        in_equilibrium: s.in_equilibrium(),
        breaking_fingers: s.breaking_fingers().map(|f| f.number()).collect(),
        f1_theta: s.f1_theta,
    };
    serde_json::to_string(&report)
        .map(|mut text| {
            text.push('\n');
            text
        })
        .map_err(|e| CliError::Failed(format!("writing JSON: {e}")))
}

fn state_text(f: &FingerForce) -> String {
    match slide_word(f.slide) {
        Some(dir) if f.state == ContactState::Slips => format!("slips (object slides {dir})"),
        _ => f.state.as_str().to_string(),
    }
}

fn table(name: &str, s: &GraspSolution) -> String {
    let mut out = String::new();
    let verdict = if s.in_equilibrium() {
        "in equilibrium: every finger sticks".to_string()
    } else {
        let breaking: Vec<String> = s
            .breaking_fingers()
            .map(|f| format!("finger {} {}", f.number(), s.finger(f).state.as_str()))
            .collect();
        format!("not in equilibrium: {}", breaking.join(", "))
    };
    out.push_str(&format!("grasp {name}: {verdict}\n\n"));
    out.push_str(
        "finger  force (N)          F.n (N)  F.t (N)  force angle  friction angle  state\n",
    );
    for (f, finger) in s.fingers.iter().zip(1..) {
        let force = format!("({:.2}, {:.2})", f.force.x, f.force.y);
        out.push_str(&format!(
            "{finger:>6}  {force:<17} {:>8.3} {:>8.3}  {:>7.1} deg  {:>10.1} deg  {}\n",
            f.normal,
            f.tangential,
            f.force_angle.to_degrees(),
            f.friction_angle.to_degrees(),
            state_text(f)
        ));
    }
    out.push_str("\nForces on the object; n is the inward normal, t = n turned +90 degrees.\n");
    out
}
