//! The parallel-edged bar of Figures 2-2 and 2-3, and the flags that set it.
//!
//! The paper gives no dimensions for its example, only that the bar has
//! parallel edges, that finger 3 shares finger 1's side ("the first finger
//! to slip will be on the side of the object with two fingers") and that
//! finger 1's slip turns the bar counterclockwise about finger 2. The
//! defaults are the project's: the 4 cm bar, the hand's 12 mm finger
//! spacing, mu 0.5. Finger 1 sits directly opposite finger 2, where the
//! paper's claim about which finger slips first is exact (twirl-core's
//! statics module docs).
//!
//! Frame: the bottom face y = 0 carries finger 2 at x = 0 (inward normal
//! +y); the top face y = width carries fingers 1 and 3 (inward normal -y,
//! so its tangent t = n turned +90 degrees is +x). Force angles are
//! atan2(F.t, F.n) at each contact, counterclockwise positive.

use clap::Args;
use nalgebra::Vector2;
use twirl_core::statics::{Contact, Face, FaceContact, Finger, GraspSolution};

use std::fmt::Display;

use super::plot::{Panel, Series};
use super::{Csv, OutputArgs, check, deg, finite, friction};
use crate::error::CliError;

/// The largest bar dimension accepted, m (larger ones are typos, and
/// overflow the face geometry in f32 long before they mean anything).
pub const MAX_LENGTH_M: f32 = 10.0;
/// The largest force accepted, N.
pub const MAX_FORCE_N: f32 = 1e6;

/// The settings of Figures 2-2 and 2-3.
#[derive(Debug, Args)]
#[command(next_help_heading = "Figure 2-2 and 2-3 settings (with --figure)")]
pub struct BarFigureArgs {
    /// Distance between the bar's parallel faces, m; the default is the
    /// project's 4 cm bar, pinched across its parallel faces.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.04,
        conflicts_with = "grasp"
    )]
    pub width: f32,
    /// Length of each face in the cross-section, m, centred on finger 2.
    /// In Figure 2-3 finger 1 slides along its face; the rotation cannot go
    /// past where it runs off.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.08,
        conflicts_with = "grasp"
    )]
    pub face_length: f32,
    /// Finger 1's position along the top face, from finger 2, m; the
    /// default puts it directly opposite finger 2, the paper's example.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        conflicts_with = "grasp"
    )]
    pub x1: f32,
    /// Finger 3's position along the top face, from finger 2, m; the
    /// default is 12 mm from finger 1 (the hand's finger spacing), on the
    /// side that turns the bar counterclockwise (beta > 0) when finger 1
    /// slips, as in the paper.
    #[arg(long, value_name = "M", default_value_t = -0.012, conflicts_with = "grasp")]
    pub x3: f32,
    /// Friction coefficient at all three contacts (the paper's "equal
    /// coefficients of friction"); the default is the simulator's.
    #[arg(
        long,
        value_name = "MU",
        default_value_t = 0.5,
        conflicts_with = "grasp"
    )]
    pub mu: f32,
    /// F1r, N: finger 1's push toward finger 2.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1.0,
        conflicts_with = "grasp"
    )]
    pub f1r: f32,
    /// Direction of finger 3's force, deg from its inward normal toward +t
    /// (+x on the top face), in (-90, 90); the default is inside finger 3's
    /// own cone at mu 0.5 (26.6 deg) and pushes away from finger 1, so that
    /// its normal and tangential parts turn the bar the same way.
    #[arg(long, value_name = "DEG", default_value_t = -20.0, conflicts_with = "grasp")]
    pub f3_angle: f32,
    /// Figure 2-2 only: F3's magnitude runs from START to END, N [default:
    /// 0,2; with the other defaults finger 1 leaves its cone at 0.8 N].
    #[arg(long, value_name = "START,END", value_parser = super::parse_pair, allow_hyphen_values = true, conflicts_with = "grasp")]
    pub f3_range: Option<[f32; 2]>,
    /// Figure 2-3 only: F3's magnitude, N, fixed on the bar while it turns
    /// [default: 1.2, one and a half times what makes finger 1 slip].
    #[arg(long, value_name = "N", conflicts_with = "grasp")]
    pub f3: Option<f32>,
    /// Figure 2-3 only: the rotation about finger 2 runs from 0 (the grasp
    /// as set) to this, deg [default: 20; finger 1 sticks again near 10].
    #[arg(long, value_name = "DEG", conflicts_with = "grasp")]
    pub beta_end: Option<f32>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The grasp the flags describe.
pub struct BarGrasp {
    /// Fingers 1, 2, 3 on their faces.
    pub grasp: [FaceContact; 3],
    /// The unit direction of finger 3's force on the bar.
    pub f3_direction: Vector2<f32>,
    pub f1r: f32,
    /// The friction angle, deg.
    pub friction_angle_deg: f32,
}

impl BarGrasp {
    /// The plain contacts, fingers 1, 2, 3.
    pub fn contacts(&self) -> [Contact; 3] {
        self.grasp.map(|g| *g.contact())
    }
}

impl BarFigureArgs {
    /// Checks the flags and places the fingers.
    pub fn grasp(&self) -> Result<BarGrasp, CliError> {
        let width = finite("--width", self.width)?;
        check(
            "--width",
            width,
            width > 0.0 && width <= MAX_LENGTH_M,
            &format!("the bar's width must be > 0 and at most {MAX_LENGTH_M} m"),
        )?;
        let length = finite("--face-length", self.face_length)?;
        check(
            "--face-length",
            length,
            length > 0.0 && length <= MAX_LENGTH_M,
            &format!("the face's length must be > 0 and at most {MAX_LENGTH_M} m"),
        )?;
        let half = 0.5 * length;
        for (flag, x) in [("--x1", self.x1), ("--x3", self.x3)] {
            finite(flag, x)?;
            check(
                flag,
                x,
                x.abs() <= half,
                &format!(
                    "the finger must lie on its face, within +-{half} m of finger 2 (--face-length {length})"
                ),
            )?;
        }
        let mu = friction("--mu", self.mu)?;
        let f1r = finite("--f1r", self.f1r)?;
        check(
            "--f1r",
            f1r,
            f1r > 0.0 && f1r <= MAX_FORCE_N,
            &format!("finger 1 must push toward finger 2: 0 < F1r <= {MAX_FORCE_N} N"),
        )?;
        let angle = finite("--f3-angle", self.f3_angle)?;
        check(
            "--f3-angle",
            angle,
            angle.abs() < 90.0,
            "finger 3 must push on the bar: the angle from its normal lies in (-90, 90)",
        )?;
        let bottom = face([-half, 0.0], [half, 0.0])?;
        let top = face([half, width], [-half, width])?;
        let on = |face: &Face, x: f32, y: f32| {
            face.contact(Vector2::new(x, y), mu, 1e-6)
                .map_err(|e| CliError::BadInput(e.to_string()))
        };
        let grasp = [
            on(&top, self.x1, width)?,
            on(&bottom, 0.0, 0.0)?,
            on(&top, self.x3, width)?,
        ];
        let c3 = grasp[2].contact();
        let a = angle.to_radians();
        Ok(BarGrasp {
            f3_direction: a.cos() * c3.normal() + a.sin() * c3.tangent(),
            grasp,
            f1r,
            friction_angle_deg: deg(c3.friction_angle()),
        })
    }
}

fn face(start: [f32; 2], end: [f32; 2]) -> Result<Face, CliError> {
    Face::new(start.into(), end.into()).map_err(|e| CliError::BadInput(e.to_string()))
}

/// The CSV columns every bar figure ends with.
pub const ANGLE_COLUMNS: [&str; 7] = [
    "force_angle_1_deg",
    "force_angle_2_deg",
    "force_angle_3_deg",
    "friction_angle_deg",
    "state_1",
    "state_2",
    "state_3",
];

/// Appends a row: the `leading` values, then [`ANGLE_COLUMNS`] for `s`.
pub fn angle_row(csv: &mut Csv, leading: &[&dyn Display], s: &GraspSolution) {
    let f = |finger: Finger| s.finger(finger);
    let angles = [
        deg(f(Finger::One).force_angle),
        deg(f(Finger::Two).force_angle),
        deg(f(Finger::Three).force_angle),
        deg(f(Finger::One).friction_angle),
    ];
    let states = Finger::ALL.map(|finger| f(finger).state.as_str());
    let mut fields: Vec<Option<&dyn Display>> = leading.iter().map(|v| Some(*v)).collect();
    fields.extend(angles.iter().map(|a| Some(a as &dyn Display)));
    fields.extend(states.iter().map(|s| Some(s as &dyn Display)));
    csv.row(&fields);
}

/// The one panel of Figures 2-2 and 2-3: the force angles of fingers 1
/// and 2, as the paper plots them, inside the friction cone.
pub fn force_angle_panel(points: &[(f64, GraspSolution)], friction_angle_deg: f32) -> Panel {
    let series = [Finger::One, Finger::Two]
        .into_iter()
        .map(|finger| Series {
            label: format!("finger {}", finger.number()),
            points: points
                .iter()
                .map(|(x, s)| (*x, f64::from(deg(s.finger(finger).force_angle))))
                .collect(),
        })
        .collect();
    Panel {
        y_label: "force angle (deg)".into(),
        series,
        friction_angle_deg: Some(f64::from(friction_angle_deg)),
        log_y: false,
    }
}

/// The first x at which `finger`'s force angle leaves the cone, linearly
/// interpolated between samples.
pub fn leaves_cone(points: &[(f64, GraspSolution)], finger: Finger) -> Option<f64> {
    let excess = |s: &GraspSolution| {
        let f = s.finger(finger);
        f64::from(f.force_angle.abs() - f.friction_angle)
    };
    let first = points.first()?;
    if excess(&first.1) > 0.0 {
        return Some(first.0);
    }
    points.windows(2).find_map(|w| {
        let ((x0, s0), (x1, s1)) = (&w[0], &w[1]);
        let (e0, e1) = (excess(s0), excess(s1));
        (e0 <= 0.0 && e1 > 0.0).then(|| x0 + (x1 - x0) * e0 / (e0 - e1))
    })
}
