//! Figure 2-2: the force angles at fingers 1 and 2 as the force at finger
//! 3 grows from zero along a fixed direction (eqs 9-11), F1r fixed.

use twirl_core::statics::{Finger, f3_sweep};

use super::bar::{
    ANGLE_COLUMNS, BarFigureArgs, MAX_FORCE_N, angle_row, force_angle_panel, leaves_cone,
};
use super::plot::{Marker, Plot};
use super::{Csv, Figure, check, only_for, samples};
use crate::error::CliError;

/// F3's magnitude range without --f3-range, N.
pub const DEFAULT_F3_RANGE: [f32; 2] = [0.0, 2.0];
/// Samples without --samples.
pub const DEFAULT_SAMPLES: usize = 201;

/// Samples the grasp and lays out the figure.
pub fn figure(args: &BarFigureArgs) -> Result<Figure, CliError> {
    only_for("--f3", &args.f3, "2-3", "2-2")?;
    only_for("--beta-end", &args.beta_end, "2-3", "2-2")?;
    let bar = args.grasp()?;
    let [start, end] = args.f3_range.unwrap_or(DEFAULT_F3_RANGE);
    let shown = format!("{start},{end}");
    check(
        "--f3-range",
        &shown,
        [start, end].iter().all(|f| (0.0..=MAX_FORCE_N).contains(f)) && start != end,
        &format!("need two different magnitudes from 0 to {MAX_FORCE_N} N"),
    )?;
    let n = samples(args.output.samples, DEFAULT_SAMPLES)?;
    let dir = bar.f3_direction;
    let contacts = bar.contacts();
    let sweep = f3_sweep(&contacts, bar.f1r, start * dir, end * dir, n)
        .map_err(|e| CliError::BadInput(e.to_string()))?;

    let mut header = vec!["f3_N", "f3_normal_N", "f3_tangential_N"];
    header.extend(ANGLE_COLUMNS);
    let mut csv = Csv::new(&header);
    let mut points = Vec::with_capacity(n);
    for sample in sweep {
        let sample = sample.map_err(|e| CliError::Failed(format!("figure 2-2: {e}")))?;
        let s = sample.solution;
        let magnitude = sample.f3.dot(&dir);
        let f3 = s.finger(Finger::Three);
        angle_row(&mut csv, &[&magnitude, &f3.normal, &f3.tangential], &s);
        points.push((f64::from(magnitude), s));
    }

    let mut markers = Vec::new();
    let mut notes = Vec::new();
    let crossings: Vec<(Finger, f64)> = [Finger::One, Finger::Two]
        .into_iter()
        .filter_map(|f| leaves_cone(&points, f).map(|x| (f, x)))
        .collect();
    match crossings.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
        Some(&(finger, x)) => {
            let n = finger.number();
            notes.push(format!(
                "figure 2-2: finger {n} leaves its friction cone first, at F3 = {x:.3} N"
            ));
            markers.push(Marker {
                x,
                label: format!("finger {n} slips from F3 = {x:.2} N"),
            });
        }
        None => notes.push(format!(
            "figure 2-2: fingers 1 and 2 stay inside their friction cones up to F3 = {end} N"
        )),
    }
    Ok(Figure {
        name: "figure-2-2",
        csv,
        plot: Plot {
            title: format!(
                "Figure 2-2: force angles vs applied force at finger 3 (F1r = {} N, F3 at {} deg)",
                bar.f1r, args.f3_angle
            ),
            x_label: "applied force at finger 3, F3 (N)".into(),
            panels: vec![force_angle_panel(&points, bar.friction_angle_deg)],
            markers,
        },
        notes,
    })
}
