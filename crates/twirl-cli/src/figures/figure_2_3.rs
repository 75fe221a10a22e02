//! Figure 2-3: the force angles as the bar turns about finger 2 by beta,
//! finger 1 sliding along its face while it keeps pushing along its
//! world-fixed line to finger 2 (eq 5), finger 3's force fixed on the bar
//! (twirl-core's `SlipRotationModel`). Where finger 1 is back inside its
//! cone the rotation stops (eq 13).

use twirl_core::statics::{GraspLoad, SlipRotationModel, rotation_sweep};

use super::bar::{ANGLE_COLUMNS, BarFigureArgs, MAX_FORCE_N, angle_row, force_angle_panel};
use super::plot::{Marker, Plot};
use super::{Csv, Figure, check, deg, finite, only_for, samples};
use crate::error::CliError;

/// F3's magnitude without --f3, N.
pub const DEFAULT_F3: f32 = 1.2;
/// The end of the rotation without --beta-end, deg.
pub const DEFAULT_BETA_END_DEG: f32 = 20.0;
/// Samples without --samples.
pub const DEFAULT_SAMPLES: usize = 181;

/// Samples the rotation and lays out the figure.
pub fn figure(args: &BarFigureArgs) -> Result<Figure, CliError> {
    only_for("--f3-range", &args.f3_range, "2-2", "2-3")?;
    let bar = args.grasp()?;
    let f3 = finite("--f3", args.f3.unwrap_or(DEFAULT_F3))?;
    check(
        "--f3",
        f3,
        (0.0..=MAX_FORCE_N).contains(&f3),
        &format!("finger 3's force magnitude must be from 0 to {MAX_FORCE_N} N"),
    )?;
    let beta_end_deg = finite("--beta-end", args.beta_end.unwrap_or(DEFAULT_BETA_END_DEG))?;
    check(
        "--beta-end",
        beta_end_deg,
        beta_end_deg != 0.0,
        "need a rotation other than 0",
    )?;
    let load = GraspLoad {
        f1r: bar.f1r,
        f3: f3 * bar.f3_direction,
    };
    let model =
        SlipRotationModel::new(&bar.grasp, &load).map_err(|e| CliError::BadInput(e.to_string()))?;
    let (lo, hi) = model.beta_limits();
    let beta_end = beta_end_deg.to_radians();
    let limit = if beta_end > 0.0 { hi } else { lo };
    check(
        "--beta-end",
        beta_end_deg,
        beta_end.abs() <= limit.abs(),
        &format!(
            "finger 1 runs off its face at beta = {:.1} deg (--face-length {})",
            deg(limit),
            args.face_length
        ),
    )?;
    let n = samples(args.output.samples, DEFAULT_SAMPLES)?;

    let mut header = vec!["beta_deg", "finger1_x_m", "slip_m"];
    header.extend(ANGLE_COLUMNS);
    let mut csv = Csv::new(&header);
    let mut points = Vec::with_capacity(n);
    for rotated in rotation_sweep(&model, beta_end, n) {
        let r = rotated.map_err(|e| CliError::Failed(format!("figure 2-3: {e}")))?;
        let beta = deg(r.beta);
        angle_row(
            &mut csv,
            &[&beta, &r.finger1_contact.x, &r.slip_distance],
            &r.solution,
        );
        points.push((f64::from(beta), r.solution));
    }

    let mut markers = Vec::new();
    let note = match model.predict() {
        Ok(end) => {
            let b = deg(end.beta);
            markers.push(Marker {
                x: f64::from(b),
                label: format!("finger 1 sticks again, beta = {b:.1} deg"),
            });
            format!(
                "figure 2-3: finger 1 is back inside its friction cone at beta = {b:.2} deg, \
                 having slid {:.2} mm along its face (eq 13)",
                1e3 * end.slip_distance
            )
        }
        Err(e) => format!("figure 2-3: no stopping rotation: {e}"),
    };
    Ok(Figure {
        name: "figure-2-3",
        csv,
        plot: Plot {
            title: format!(
                "Figure 2-3: force angles vs rotation about finger 2 (F1r = {} N, F3 = {f3} N at {} deg)",
                bar.f1r, args.f3_angle
            ),
            x_label: "rotation of the bar about finger 2, beta (deg)".into(),
            panels: vec![force_angle_panel(&points, bar.friction_angle_deg)],
            markers,
        },
        notes: vec![note],
    })
}
