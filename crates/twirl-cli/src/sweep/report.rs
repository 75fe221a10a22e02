//! [`Report`]: what a sweep's rows say, printed at its end and kept in `summary.txt`: how
//! many trials were censored (reached the cap without failing: a success) and how the
//! others failed, then per swept column the success rate and the median half-revolutions
//! of each value, continuous draws in equal bins ([`super::draw::Draw::bins`]).

use std::collections::BTreeMap;
use std::fmt;

use super::draw::Bin;
use super::spec::Spec;
use super::table::Row;

/// The trials of one bin of one column.
#[derive(Debug, Clone, PartialEq)]
pub struct BinReport {
    /// The bin.
    pub bin: Bin,
    /// Trials in it.
    pub trials: usize,
    /// Of which censored (no failure before the cap).
    pub censored: usize,
    /// Median half-revolutions (`None` without trials).
    pub median_half_revolutions: Option<f64>,
    /// Lower and upper quartile of the half-revolutions.
    pub quartiles: Option<(f64, f64)>,
    /// Median of the bar's net displacement per revolution, mm, over the
    /// trials that made a revolution (`None` if none did).
    pub median_displacement_mm: Option<f64>,
    /// Failures by mode.
    pub failures: BTreeMap<String, usize>,
}

impl BinReport {
    /// The share of its trials that were censored, %.
    pub fn success_percent(&self) -> Option<f64> {
        (self.trials > 0).then(|| 100.0 * self.censored as f64 / self.trials as f64)
    }
}

/// One swept column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnReport {
    /// The column.
    pub column: String,
    /// Its bins.
    pub bins: Vec<BinReport>,
}

/// A sweep's rows, summarised.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Trials in the sweep (or the shard).
    pub planned: u64,
    /// Rows recorded.
    pub recorded: usize,
    /// The cap, regrasps.
    pub max_regrasps: u32,
    /// Every recorded trial, as one bin.
    pub all: BinReport,
    /// Per swept column.
    pub columns: Vec<ColumnReport>,
}

/// The `q`-quantile of sorted `values`, interpolated.
fn quantile<T: Copy + Into<f64>>(sorted: &[T], q: f64) -> Option<f64> {
    let last = sorted.len().checked_sub(1)?;
    let at = q * last as f64;
    let (lo, hi) = (at.floor() as usize, at.ceil() as usize);
    let (a, b) = (sorted[lo].into(), sorted[hi].into());
    Some(a + (b - a) * (at - lo as f64))
}

fn bin_report(bin: Bin, rows: &[&Row]) -> BinReport {
    let mut half: Vec<u32> = rows.iter().map(|r| r.outcome.half_revolutions).collect();
    half.sort_unstable();
    let mut failures = BTreeMap::new();
    for r in rows {
        if let Some(mode) = &r.outcome.failure {
            *failures.entry(mode.clone()).or_insert(0) += 1;
        }
    }
    let mut displacement: Vec<f64> = rows
        .iter()
        .filter_map(|r| r.outcome.translation_per_revolution_mm)
        .filter(|d| d.is_finite())
        .collect();
    displacement.sort_unstable_by(f64::total_cmp);
    BinReport {
        bin,
        trials: rows.len(),
        censored: rows.iter().filter(|r| r.outcome.censored).count(),
        median_half_revolutions: quantile(&half, 0.5),
        quartiles: quantile(&half, 0.25).zip(quantile(&half, 0.75)),
        median_displacement_mm: quantile(&displacement, 0.5),
        failures,
    }
}

impl Report {
    /// Summarises `rows` of `spec`'s sweep of `planned` trials.
    pub fn new(spec: &Spec, planned: u64, rows: &[Row]) -> Self {
        let all_rows: Vec<&Row> = rows.iter().collect();
        let mut columns = Vec::new();
        let mut index = 0;
        for param in &spec.params {
            for column in param.columns() {
                let bins = param.draw.bins();
                let last = bins.len().saturating_sub(1);
                let bins = bins
                    .into_iter()
                    .enumerate()
                    .map(|(b, bin)| {
                        let inside: Vec<&Row> = rows
                            .iter()
                            .filter(|r| {
                                r.values.get(index).is_some_and(|v| bin.holds(v, b == last))
                            })
                            .collect();
                        bin_report(bin, &inside)
                    })
                    .collect();
                columns.push(ColumnReport { column, bins });
                index += 1;
            }
        }
        Self {
            planned,
            recorded: rows.len(),
            max_regrasps: spec.max_regrasps,
            all: bin_report(Bin::Exact("all".into()), &all_rows),
            columns,
        }
    }

    /// Every failure mode seen, the most frequent first.
    pub fn failure_modes(&self) -> Vec<String> {
        let mut modes: Vec<(&String, &usize)> = self.all.failures.iter().collect();
        modes.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        modes.into_iter().map(|(m, _)| m.clone()).collect()
    }
}

fn failures(f: &BTreeMap<String, usize>) -> String {
    if f.is_empty() {
        return "-".into();
    }
    let mut modes: Vec<(&String, &usize)> = f.iter().collect();
    modes.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
    modes
        .iter()
        .map(|(m, n)| format!("{m} {n}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn number(x: Option<f64>, unit: &str) -> String {
    x.map_or_else(|| "-".into(), |x| format!("{x:.1}{unit}"))
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = &self.all;
        writeln!(
            f,
            "trials       {} of {} recorded; {} censored at {} regrasps ({}), {} failed",
            self.recorded,
            self.planned,
            a.censored,
            self.max_regrasps,
            number(a.success_percent(), " %"),
            a.trials - a.censored
        )?;
        writeln!(f, "failures     {}", failures(&a.failures))?;
        write!(
            f,
            "half-revs    median {}, quartiles {}",
            number(a.median_half_revolutions, ""),
            a.quartiles
                .map_or_else(|| "-".into(), |(lo, hi)| format!("{lo:.1} to {hi:.1}"))
        )?;
        for column in &self.columns {
            let labels: Vec<String> = column.bins.iter().map(|b| b.bin.to_string()).collect();
            let width = labels
                .iter()
                .map(String::len)
                .chain([column.column.len()])
                .max()
                .unwrap_or(0);
            write!(
                f,
                "\n\n{:<width$}  trials  success  median half-revs  failures",
                column.column
            )?;
            for (bin, label) in column.bins.iter().zip(&labels) {
                write!(
                    f,
                    "\n{label:<width$}  {:>6}  {:>7}  {:>16}  {}",
                    bin.trials,
                    number(bin.success_percent(), " %"),
                    number(bin.median_half_revolutions, ""),
                    failures(&bin.failures)
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::super::table::Outcome;
    use super::*;

    fn row(trial: u64, values: &[&str], half: u32, failure: Option<&str>) -> Row {
        Row {
            trial,
            seed: trial,
            values: values.iter().map(|v| v.to_string()).collect(),
            outcome: Outcome {
                regrasps_completed: half * 3,
                half_revolutions: half,
                censored: failure.is_none(),
                rotation_deg: f64::from(half) * 180.0,
                translation_per_revolution_mm: None,
                failure: failure.map(str::to_owned),
                failure_time_s: None,
                failure_detail: None,
                sim_seconds: 1.0,
                wall_seconds: 0.1,
            },
        }
    }

    #[test]
    fn success_rate_and_median_per_value_and_bin() {
        let spec = Spec::parse(
            "[sweep]\nmax_regrasps = 6\n[[param]]\nfield = \"sim.hand.placement_noise_m\"\nvalues = [0.0, 0.002]\n\
             [[param]]\nfield = \"sim.bar.mass_kg\"\nuniform = [0.0, 1.0]\n",
            "s.toml",
            Path::new("."),
        )
        .unwrap();
        let rows = [
            row(0, &["0.0", "0.1"], 2, None),
            row(1, &["0.0", "0.9"], 2, None),
            row(2, &["0.002", "0.15"], 1, Some("dropped")),
            row(3, &["0.002", "1"], 0, Some("collision")),
        ];
        let r = Report::new(&spec, 4, &rows);
        assert_eq!((r.all.trials, r.all.censored), (4, 2));
        assert_eq!(r.all.median_half_revolutions, Some(1.5));
        let noise = &r.columns[0].bins;
        assert_eq!(noise[0].success_percent(), Some(100.0));
        assert_eq!(noise[1].success_percent(), Some(0.0));
        assert_eq!(noise[1].median_half_revolutions, Some(0.5));
        let mass = &r.columns[1].bins;
        assert_eq!(mass.len(), 5);
        assert_eq!(mass[0].trials, 2);
        // The top edge of the last bin belongs to it.
        assert_eq!(mass[4].trials, 2);
        assert_eq!(mass[4].failures["collision"], 1);
        let text = r.to_string();
        assert!(
            text.contains("2 censored at 6 regrasps (50.0 %), 2 failed"),
            "{text}"
        );
        assert!(
            text.contains("failures     collision 1, dropped 1"),
            "{text}"
        );
    }
}
