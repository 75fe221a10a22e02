//! Figure 4-3: the force the servo's torques actually apply (eq 22) for
//! contacts round the fingertip's circumference (theta_c) at several
//! lengths l_f. The direction stays close to F_d; the magnitude grows
//! toward the base (a shorter lever for the same joint 3 torque).

use super::fingertip::{COLUMNS, FingertipArgs, MAX_LENGTH_M, SweepLines, list};
use super::plot::Plot;
use super::{Csv, Figure, only_for, samples};
use crate::error::CliError;

/// Contacts round the fingertip without --samples (every 5 degrees).
pub const DEFAULT_SAMPLES: usize = 72;
/// The circles of contacts without --l-f, m.
pub const DEFAULT_LENGTHS: [f32; 5] = [0.02, 0.03, 0.04, 0.05, 0.06];

/// Samples the contacts and lays out the figure.
pub fn figure(args: &FingertipArgs) -> Result<Figure, CliError> {
    only_for("--l-f-range", &args.l_f_range, "4-2", "4-3")?;
    only_for("--theta-c", &args.theta_c, "4-2", "4-3")?;
    let tip = args.fingertip()?;
    let lengths = args
        .l_f
        .clone()
        .map_or_else(|| DEFAULT_LENGTHS.to_vec(), |n| n.0);
    list(
        "--l-f",
        &lengths,
        |l| l.abs() <= MAX_LENGTH_M,
        &format!("must be a length within +-{MAX_LENGTH_M} m"),
    )?;
    let n = samples(args.output.samples, DEFAULT_SAMPLES)?;

    let mut csv = Csv::new(&COLUMNS);
    let mut sweeps = Vec::new();
    let mut notes = Vec::new();
    for &length in &lengths {
        let mut lines = SweepLines::default();
        for sample in tip.analysis.around_fingertip(length, n) {
            let x = f64::from(sample.contact.angle.to_degrees());
            tip.record(&mut csv, &mut lines, x, &sample)?;
        }
        let mm = 1e3 * length;
        notes.push(match lines.ratio_range {
            Some((lo, hi)) => format!(
                "figure 4-3: at l_f = {mm} mm the force stays within {:.1} deg of F_d, |F_a| / |F_d| from {lo:.3} to {hi:.3}",
                lines.worst_deviation_deg
            ),
            None => format!("figure 4-3: at l_f = {mm} mm the fingertip is singular all round"),
        });
        sweeps.push((format!("l_f = {mm} mm"), lines));
    }
    Ok(Figure {
        name: "figure-4-3",
        csv,
        plot: Plot {
            title: format!(
                "Figure 4-3: force errors around the fingertip (r_f = {} mm, posture {:?} deg)",
                1e3 * tip.r_f,
                args.posture
            ),
            x_label: "contact angle round the fingertip from the pad, theta_c (deg)".into(),
            panels: tip.panels(sweeps),
            markers: Vec::new(),
        },
        notes,
    })
}
