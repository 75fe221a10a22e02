//! The paper's figures: each one a CSV of its samples and an SVG plot.
//!
//! - Figure 2-2, force angles at fingers 1 and 2 against the force at
//!   finger 3 ([`figure_2_2`]), and Figure 2-3, against the rotation beta
//!   ([`figure_2_3`]), for a parallel-edged bar ([`bar`]);
//! - Figure 4-2, the actual force direction along the fingertip
//!   ([`figure_4_2`]), and Figure 4-3, around it ([`figure_4_3`]), for the
//!   default hand's thumb ([`fingertip`]).
//!
//! The numbers come from twirl-core; this module only chooses the
//! settings (flags, documented where they are declared), samples, and
//! writes `figure-N-M.csv` and `figure-N-M.svg` into `--out-dir`.

pub mod bar;
pub mod figure_2_2;
pub mod figure_2_3;
pub mod figure_4_2;
pub mod figure_4_3;
pub mod fingertip;
pub mod plot;

use std::fmt::Display;
use std::path::{Path, PathBuf};

use clap::Args;

use crate::error::CliError;

/// Where the figure goes and how finely it is sampled.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Samples along the figure's x axis (each figure has its own default,
    /// fine enough for a smooth line: 201 for 2-2, 181 for 2-3, 121 for
    /// 4-2, 72 round the fingertip for 4-3).
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// The directory for figure-N-M.csv and figure-N-M.svg (default: the
    /// current directory; created if missing; files there of those names
    /// are replaced).
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
}

impl OutputArgs {
    /// The directory to write into.
    pub fn dir(&self) -> &Path {
        self.out_dir.as_deref().unwrap_or(Path::new("."))
    }

    /// The first of these flags given, if any (for commands where they do
    /// not apply).
    pub fn given(&self) -> Option<&'static str> {
        if self.samples.is_some() {
            Some("--samples")
        } else if self.out_dir.is_some() {
            Some("--out-dir")
        } else {
            None
        }
    }
}

/// A figure ready to be written.
pub struct Figure {
    /// The file stem, e.g. "figure-2-2".
    pub name: &'static str,
    pub csv: Csv,
    pub plot: plot::Plot,
    /// One-line findings printed after the paths (where finger 1 slips...).
    pub notes: Vec<String>,
}

/// CSV text with a fixed number of columns.
pub struct Csv {
    text: String,
    columns: usize,
}

impl Csv {
    /// A CSV with this header line.
    pub fn new(header: &[&str]) -> Self {
        Self {
            text: format!("{}\n", header.join(",")),
            columns: header.len(),
        }
    }

    /// Appends a row; `None` fields stay empty (no value there).
    pub fn row(&mut self, fields: &[Option<&dyn Display>]) {
        debug_assert_eq!(fields.len(), self.columns);
        let line: Vec<String> = fields
            .iter()
            .map(|f| f.map(|v| v.to_string()).unwrap_or_default())
            .collect();
        self.text.push_str(&line.join(","));
        self.text.push('\n');
    }
}

/// Writes the figure's CSV and SVG into `out_dir` (created if missing) and
/// prints their paths, then the notes.
pub fn write_and_report(out_dir: &Path, figure: &Figure) -> Result<(), CliError> {
    let svg = plot::render_svg(&figure.plot).map_err(CliError::Failed)?;
    let unwritable = |path: &Path, e: std::io::Error| {
        CliError::BadInput(format!(
            "--out-dir {}: cannot write {}: {e}",
            out_dir.display(),
            path.display()
        ))
    };
    std::fs::create_dir_all(out_dir).map_err(|e| unwritable(out_dir, e))?;
    let mut written: Vec<PathBuf> = Vec::new();
    for (extension, text) in [("csv", figure.csv.text.as_str()), ("svg", svg.as_str())] {
        let path = out_dir.join(format!("{}.{extension}", figure.name));
        std::fs::write(&path, text).map_err(|e| unwritable(&path, e))?;
        written.push(path);
    }
    let mut out = String::new();
    for path in &written {
        out.push_str(&format!("wrote {}\n", path.display()));
    }
    for note in &figure.notes {
        out.push_str(note);
        out.push('\n');
    }
    print_stdout(&out)
}

/// Writes `text` to stdout; a failure (a closed pipe) is one error line.
pub fn print_stdout(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(|e| CliError::Failed(format!("writing stdout: {e}")))
}

/// The flag's value if `ok`, else the one-line error "`flag` = value: `why`".
pub fn check<T: Display>(flag: &str, value: T, ok: bool, why: &str) -> Result<(), CliError> {
    if ok {
        Ok(())
    } else {
        Err(CliError::BadInput(format!("{flag} = {value}: {why}")))
    }
}

/// A finite value, or the one-line error naming the flag.
pub fn finite(flag: &str, value: f32) -> Result<f32, CliError> {
    check(flag, value, value.is_finite(), "must be a finite number")?;
    Ok(value)
}

/// A friction coefficient: finite and >= 0.
pub fn friction(flag: &str, mu: f32) -> Result<f32, CliError> {
    check(
        flag,
        mu,
        mu.is_finite() && mu >= 0.0,
        "the friction coefficient must be finite and >= 0",
    )?;
    Ok(mu)
}

/// The most samples a figure takes (a CSV of about 10 MB).
pub const MAX_SAMPLES: usize = 100_000;

/// `--samples`, or the figure's default: at least 2, at most [`MAX_SAMPLES`].
pub fn samples(value: Option<usize>, default: usize) -> Result<usize, CliError> {
    let n = value.unwrap_or(default);
    check(
        "--samples",
        n,
        (2..=MAX_SAMPLES).contains(&n),
        &format!("need 2 to {MAX_SAMPLES} samples"),
    )?;
    Ok(n)
}

/// Refuses a figure-specific flag given for another figure.
pub fn only_for<T>(
    flag: &str,
    value: &Option<T>,
    figure: &str,
    asked: &str,
) -> Result<(), CliError> {
    if value.is_some() {
        Err(CliError::BadInput(format!(
            "{flag} is a setting of figure {figure}, not of figure {asked}"
        )))
    } else {
        Ok(())
    }
}

/// A comma-separated list of numbers, checked by the figure that uses it.
#[derive(Debug, Clone, PartialEq)]
pub struct Numbers(pub Vec<f32>);

/// clap parser for "A,B,..." (one or more numbers).
pub fn parse_list(text: &str) -> Result<Numbers, String> {
    text.split(',')
        .map(|part| {
            part.trim()
                .parse::<f32>()
                .map_err(|_| format!("{part} is not a number"))
        })
        .collect::<Result<Vec<f32>, String>>()
        .map(Numbers)
}

/// clap parser for "A,B" (two numbers).
pub fn parse_pair(text: &str) -> Result<[f32; 2], String> {
    parse_numbers(text)
}

/// clap parser for "A,B,C" (three numbers).
pub fn parse_triple(text: &str) -> Result<[f32; 3], String> {
    parse_numbers(text)
}

fn parse_numbers<const N: usize>(text: &str) -> Result<[f32; N], String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let wrong = || format!("need {N} numbers separated by commas");
    if parts.len() != N {
        return Err(wrong());
    }
    let mut out = [0.0f32; N];
    for (slot, part) in out.iter_mut().zip(parts) {
        *slot = part.parse().map_err(|_| wrong())?;
        if !slot.is_finite() {
            return Err(format!("{part} is not a finite number"));
        }
    }
    Ok(out)
}

/// Degrees for CSVs and plots (no "-0").
pub fn deg(radians: f32) -> f32 {
    radians.to_degrees() + 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_lists() {
        assert_eq!(parse_pair("0, 2.5"), Ok([0.0, 2.5]));
        assert_eq!(parse_triple("0,45,-45"), Ok([0.0, 45.0, -45.0]));
        assert!(parse_pair("1").is_err());
        assert!(parse_pair("1,x").is_err());
        assert!(parse_triple("1,2,inf").is_err());
    }

    #[test]
    fn csv_rows_leave_missing_values_empty() {
        let mut csv = Csv::new(&["a", "b"]);
        csv.row(&[Some(&1.5f32), None]);
        assert_eq!(csv.text, "a,b\n1.5,\n");
    }

    use proptest::prelude::*;

    /// Mostly in `lo..hi`, sometimes any f32 at all (NaN, inf, huge, tiny).
    fn near(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
        prop_oneof![9 => lo..hi, 1 => proptest::num::f32::ANY]
    }

    fn output(samples: usize) -> OutputArgs {
        OutputArgs {
            samples: Some(samples),
            out_dir: None,
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// No setting of Figures 2-2 and 2-3 panics: each is refused with a
        /// message or gives a figure that renders.
        #[test]
        fn bar_figures_never_panic(
            (width, face_length, x1, x3) in (near(0.0, 0.1), near(0.0, 0.3), near(-0.05, 0.05), near(-0.05, 0.05)),
            (mu, f1r, f3_angle) in (near(0.0, 2.0), near(0.0, 5.0), near(-95.0, 95.0)),
            (f3_start, f3_end, f3, beta_end) in (near(0.0, 5.0), near(0.0, 5.0), near(0.0, 5.0), near(-60.0, 60.0)),
            samples in 2usize..12,
        ) {
            let args = bar::BarFigureArgs {
                width, face_length, x1, x3, mu, f1r, f3_angle,
                f3_range: Some([f3_start, f3_end]),
                f3: None,
                beta_end: None,
                output: output(samples),
            };
            if let Ok(f) = figure_2_2::figure(&args) {
                prop_assert!(plot::render_svg(&f.plot).is_ok());
            }
            let args = bar::BarFigureArgs { f3_range: None, f3: Some(f3), beta_end: Some(beta_end), ..args };
            if let Ok(f) = figure_2_3::figure(&args) {
                prop_assert!(plot::render_svg(&f.plot).is_ok());
            }
        }

        /// Nor does any setting of Figures 4-2 and 4-3.
        #[test]
        fn fingertip_figures_never_panic(
            posture in proptest::array::uniform3(near(-180.0, 180.0)),
            force in proptest::array::uniform3(near(-2.0, 2.0)),
            (r_f, mu) in (near(0.0, 0.02), near(0.0, 2.0)),
            (l0, l1, theta) in (near(-0.02, 0.08), near(-0.02, 0.08), near(-180.0, 180.0)),
            samples in 2usize..12,
        ) {
            let args = fingertip::FingertipArgs {
                posture, force, r_f, mu,
                l_f_range: Some([l0, l1]),
                theta_c: Some(Numbers(vec![theta])),
                l_f: None,
                output: output(samples),
            };
            if let Ok(f) = figure_4_2::figure(&args) {
                prop_assert!(plot::render_svg(&f.plot).is_ok());
            }
            let args = fingertip::FingertipArgs { l_f_range: None, theta_c: None, l_f: Some(Numbers(vec![l0, l1])), ..args };
            if let Ok(f) = figure_4_3::figure(&args) {
                prop_assert!(plot::render_svg(&f.plot).is_ok());
            }
        }
    }

    #[test]
    fn bad_values_name_the_flag() {
        let e = friction("--mu", -1.0).unwrap_err().to_string();
        assert_eq!(
            e,
            "--mu = -1: the friction coefficient must be finite and >= 0"
        );
        assert!(
            samples(Some(1), 10)
                .unwrap_err()
                .to_string()
                .starts_with("--samples = 1: ")
        );
    }
}
