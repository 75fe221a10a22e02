//! Figure 4-2: the force the servo's torques actually apply (eq 22) for
//! contacts along the fingertip, at fixed theta_c and r_f. The pattern is
//! convergent or divergent with the posture, and the fingertip has a
//! singular point, toward the base from which the force turns round.

use twirl_core::contact::{ContactLocation, StabilityClass};

use super::fingertip::{COLUMNS, FingertipArgs, MAX_LENGTH_M, SweepLines, list};
use super::plot::{Marker, Plot};
use super::{Csv, Figure, check, deg, only_for, samples};
use crate::error::CliError;

/// Samples along the fingertip without --samples.
pub const DEFAULT_SAMPLES: usize = 121;

/// Samples the contacts and lays out the figure.
pub fn figure(args: &FingertipArgs) -> Result<Figure, CliError> {
    only_for("--l-f", &args.l_f, "4-3", "4-2")?;
    let tip = args.fingertip()?;
    let a = &tip.analysis;
    let [start, end] = args.l_f_range.unwrap_or([0.0, a.distal_length()]);
    check(
        "--l-f-range",
        format!("{start},{end}"),
        start != end && start.abs() <= MAX_LENGTH_M && end.abs() <= MAX_LENGTH_M,
        &format!("need two different lengths within +-{MAX_LENGTH_M} m"),
    )?;
    let thetas = args.theta_c.clone().map_or_else(|| vec![0.0], |n| n.0);
    list(
        "--theta-c",
        &thetas,
        |_| true,
        "must be a finite angle (deg)",
    )?;
    let n = samples(args.output.samples, DEFAULT_SAMPLES)?;

    let mut csv = Csv::new(&COLUMNS);
    let mut sweeps = Vec::new();
    for &theta in &thetas {
        let at = |length| ContactLocation {
            length,
            angle: theta.to_radians(),
            radius: tip.r_f,
        };
        let mut lines = SweepLines::default();
        for sample in a.sweep(at(start), at(end), n) {
            let x = 1e3 * f64::from(sample.contact.length);
            tip.record(&mut csv, &mut lines, x, &sample)?;
        }
        sweeps.push((format!("theta_c = {theta} deg"), lines));
    }

    let first = thetas.first().copied().unwrap_or(0.0).to_radians();
    let nominal = a.nominal_length();
    let mut markers = vec![Marker {
        x: 1e3 * f64::from(nominal),
        label: format!("assumed contact, l_f = {:.0} mm", 1e3 * nominal),
    }];
    let mut notes = Vec::new();
    match a.stability(first, tip.r_f) {
        Ok(s) => {
            let what = match s.class {
                StabilityClass::Convergent => "convergent: an offset contact is pushed back",
                StabilityClass::Divergent => "divergent: an offset contact is pushed further out",
                StabilityClass::Neutral => "neutral",
            };
            notes.push(format!(
                "figure 4-2: the posture is {what} (d(F_a . d)/dl / |F_d| = {:.1} /m)",
                s.sensitivity
            ));
        }
        Err(e) => notes.push(format!("figure 4-2: no stability verdict: {e}")),
    }
    if let Ok(Some(l)) = a.singular_point(first, tip.r_f) {
        let inside = (start.min(end)..=start.max(end)).contains(&l);
        if inside {
            markers.push(Marker {
                x: 1e3 * f64::from(l),
                label: format!("singular point, l_f = {:.1} mm", 1e3 * l),
            });
        }
        notes.push(format!(
            "figure 4-2: singular point at l_f = {:.2} mm (theta_c = {} deg); avoid it and contacts toward the base from it",
            1e3 * l,
            deg(first)
        ));
    }
    Ok(Figure {
        name: "figure-4-2",
        csv,
        plot: Plot {
            title: format!(
                "Figure 4-2: force errors along the fingertip (r_f = {} mm, posture {:?} deg)",
                1e3 * tip.r_f,
                args.posture
            ),
            x_label: "contact position along the fingertip, l_f (mm)".into(),
            panels: tip.panels(sweeps),
            markers,
        },
        notes,
    })
}
