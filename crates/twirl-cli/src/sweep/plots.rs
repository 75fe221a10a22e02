//! SVG plots of a [`Report`], one file per swept column: the success rate, the
//! half-revolutions (median bar, quartiles as a line), the bar's net displacement per
//! revolution (median) and the failure modes stacked, each against the column's values or
//! bins.

use std::io::Write;
use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;

use super::report::{ColumnReport, Report};
use crate::output::OutputFile;

const WIDTH: u32 = 900;
const PANEL_HEIGHT: u32 = 300;

/// The colours of the failure modes, in the report's order (most frequent first).
const MODE_COLOURS: [RGBColor; 7] = [
    RGBColor(214, 39, 40),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];
const BAR: RGBColor = RGBColor(31, 119, 180);

fn drawing<E: std::fmt::Display>(e: E) -> String {
    format!("drawing the plot: {e}")
}

/// The file name of `column`'s plot: `sim.hand.friction[1]` gives `sim.hand.friction-1.svg`.
pub fn file_name(column: &str) -> String {
    let name: String = column
        .chars()
        .filter(|c| *c != ']')
        .map(|c| match c {
            '[' => '-',
            c if c.is_ascii_alphanumeric() || "._-".contains(c) => c,
            _ => '_',
        })
        .collect();
    format!("{name}.svg")
}

/// Renders one column's plot as an SVG document.
pub fn render(report: &Report, column: &ColumnReport) -> Result<String, String> {
    let n = column.bins.len() as i32;
    // plotters' integer range a..b holds b too, and its segmented axis one more slot after
    // it: 0..n-1 gives the n bins n slots, the last bar ending at the axis' end. (A single
    // bin gets 0..1, and the left half.)
    let last = (n - 1).max(1);
    let end = move |i: i32| {
        if n >= 2 && i == n - 1 {
            SegmentValue::Last
        } else {
            SegmentValue::Exact(i + 1)
        }
    };
    // Each value with its trials: a bin without any reads 0 like a bin that all failed.
    let labels: Vec<String> = column
        .bins
        .iter()
        .map(|b| format!("{} (n = {})", b.bin, b.trials))
        .collect();
    let label = |v: &SegmentValue<i32>| match v {
        SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => {
            labels.get(*i as usize).cloned().unwrap_or_default()
        }
        SegmentValue::Last => String::new(),
    };
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (WIDTH, 4 * PANEL_HEIGHT + 40)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        let root = root
            .titled(
                &format!(
                    "{}: {} trials, cap {} regrasps",
                    column.column, report.recorded, report.max_regrasps
                ),
                ("sans-serif", 20),
            )
            .map_err(drawing)?;
        let panels = root.split_evenly((4, 1));
        let bar = |i: i32, lo: f64, hi: f64, colour: RGBColor| {
            Rectangle::new(
                [(SegmentValue::Exact(i), lo), (end(i), hi)],
                colour.mix(0.8).filled(),
            )
        };

        let mut success = ChartBuilder::on(&panels[0])
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d((0..last).into_segmented(), 0.0..100.0)
            .map_err(drawing)?;
        success
            .configure_mesh()
            .disable_x_mesh()
            .x_label_formatter(&label)
            .y_desc("success (censored), %")
            .draw()
            .map_err(drawing)?;
        success
            .draw_series(
                column
                    .bins
                    .iter()
                    .enumerate()
                    .map(|(i, b)| bar(i as i32, 0.0, b.success_percent().unwrap_or(0.0), BAR)),
            )
            .map_err(drawing)?;

        let top = column
            .bins
            .iter()
            .filter_map(|b| b.quartiles.map(|q| q.1))
            .fold(1.0, f64::max)
            * 1.1;
        let mut half = ChartBuilder::on(&panels[1])
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d((0..last).into_segmented(), 0.0..top)
            .map_err(drawing)?;
        half.configure_mesh()
            .disable_x_mesh()
            .x_label_formatter(&label)
            .y_desc("half-revolutions (median, quartiles)")
            .draw()
            .map_err(drawing)?;
        half.draw_series(column.bins.iter().enumerate().filter_map(|(i, b)| {
            b.median_half_revolutions
                .map(|m| bar(i as i32, 0.0, m, BAR))
        }))
        .map_err(drawing)?;
        half.draw_series(column.bins.iter().enumerate().filter_map(|(i, b)| {
            b.quartiles.map(|(lo, hi)| {
                PathElement::new(
                    [
                        (SegmentValue::CenterOf(i as i32), lo),
                        (SegmentValue::CenterOf(i as i32), hi),
                    ],
                    BLACK.stroke_width(2),
                )
            })
        }))
        .map_err(drawing)?;

        // The paper: "the net displacement should be zero after 1 full revolution", and
        // unequal friction makes it grow.
        let most = column
            .bins
            .iter()
            .filter_map(|b| b.median_displacement_mm)
            .fold(1.0, f64::max)
            * 1.1;
        let mut moved = ChartBuilder::on(&panels[2])
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d((0..last).into_segmented(), 0.0..most)
            .map_err(drawing)?;
        moved
            .configure_mesh()
            .disable_x_mesh()
            .x_label_formatter(&label)
            .y_desc("displacement per rev., mm (median)")
            .draw()
            .map_err(drawing)?;
        moved
            .draw_series(
                column.bins.iter().enumerate().filter_map(|(i, b)| {
                    b.median_displacement_mm.map(|d| bar(i as i32, 0.0, d, BAR))
                }),
            )
            .map_err(drawing)?;

        let mut modes = ChartBuilder::on(&panels[3])
            .margin(10)
            .x_label_area_size(48)
            .y_label_area_size(60)
            .build_cartesian_2d((0..last).into_segmented(), 0.0..100.0)
            .map_err(drawing)?;
        modes
            .configure_mesh()
            .disable_x_mesh()
            .x_label_formatter(&label)
            .x_desc(column.column.as_str())
            .y_desc("failed, by mode, %")
            .draw()
            .map_err(drawing)?;
        let mut below = vec![0.0; column.bins.len()];
        for (m, mode) in report.failure_modes().iter().enumerate() {
            let colour = MODE_COLOURS[m % MODE_COLOURS.len()];
            let bars: Vec<_> = column
                .bins
                .iter()
                .enumerate()
                .map(|(i, b)| {
                    let share = match b.trials {
                        0 => 0.0,
                        t => 100.0 * *b.failures.get(mode).unwrap_or(&0) as f64 / t as f64,
                    };
                    let r = bar(i as i32, below[i], below[i] + share, colour);
                    below[i] += share;
                    r
                })
                .collect();
            modes
                .draw_series(bars)
                .map_err(drawing)?
                .label(mode.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 10, y + 5)], colour.filled())
                });
        }
        if !report.failure_modes().is_empty() {
            modes
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(drawing)?;
        }
        root.present().map_err(drawing)?;
    }
    Ok(svg)
}

/// Writes every column's plot into `dir`; gives the files written.
pub fn write_all(report: &Report, dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot make {}: {e}", dir.display()))?;
    let mut written = Vec::new();
    for column in &report.columns {
        let svg = render(report, column)?;
        let path = dir.join(file_name(&column.column));
        let mut output = OutputFile::create(&path, true).map_err(|e| e.to_string())?;
        output
            .file_mut()
            .write_all(svg.as_bytes())
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        written.push(output.persist().map_err(|e| e.to_string())?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    use std::path::Path;

    use super::super::spec::Spec;
    use super::super::table::{Outcome, Row};

    fn report(values: &[&str]) -> Report {
        let list = values.join(", ");
        let spec = Spec::parse(
            &format!("[[param]]\nfield = \"sim.bar.mass_kg\"\nvalues = [{list}]\n"),
            "s.toml",
            Path::new("."),
        )
        .unwrap();
        let rows: Vec<Row> = values
            .iter()
            .enumerate()
            .map(|(i, v)| Row {
                trial: i as u64,
                seed: 1,
                values: vec![v.to_string()],
                outcome: Outcome {
                    regrasps_completed: 3,
                    half_revolutions: 1,
                    censored: i != 0,
                    rotation_deg: 180.0,
                    translation_per_revolution_mm: None,
                    failure: (i == 0).then(|| "dropped".to_owned()),
                    failure_time_s: None,
                    failure_detail: None,
                    sim_seconds: 3.0,
                    wall_seconds: 1.0,
                },
            })
            .collect();
        Report::new(&spec, rows.len() as u64, &rows)
    }

    #[test]
    fn each_value_has_its_median_displacement_per_revolution() {
        let mut report_rows = report(&["0.05", "0.1"]);
        assert_eq!(report_rows.columns[0].bins[0].median_displacement_mm, None);
        // Rebuilt with two trials a value: 1 and 3 mm at 0.05, one trial without a
        // revolution and 4 mm at 0.1.
        let spec = Spec::parse(
            "[sweep]\nrepeats = 2\n[[param]]\nfield = \"sim.bar.mass_kg\"\nvalues = [0.05, 0.1]\n",
            "s.toml",
            Path::new("."),
        )
        .unwrap();
        let moved = [Some(1.0), Some(3.0), None, Some(4.0)];
        let rows: Vec<Row> = moved
            .iter()
            .enumerate()
            .map(|(i, &d)| Row {
                trial: i as u64,
                seed: 1,
                values: vec![["0.05", "0.1"][i / 2].to_string()],
                outcome: Outcome {
                    regrasps_completed: 6,
                    half_revolutions: 2,
                    censored: true,
                    rotation_deg: 360.0,
                    translation_per_revolution_mm: d,
                    failure: None,
                    failure_time_s: None,
                    failure_detail: None,
                    sim_seconds: 9.0,
                    wall_seconds: 1.0,
                },
            })
            .collect();
        report_rows = Report::new(&spec, 4, &rows);
        let bins = &report_rows.columns[0].bins;
        assert_eq!(bins[0].median_displacement_mm, Some(2.0));
        assert_eq!(bins[1].median_displacement_mm, Some(4.0));
        let svg = render(&report_rows, &report_rows.columns[0]).unwrap();
        assert!(svg.contains("displacement per rev., mm (median)"));
    }

    /// The right edges of the bars of `colour` and of the mesh lines, pixels.
    fn right_edges(svg: &str, colour: &str) -> (Vec<i64>, i64) {
        let attr = |tag: &str, name: &str| -> i64 {
            let at = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            tag[at..].split('"').next().unwrap().parse().unwrap()
        };
        let bars = svg
            .split('<')
            .filter(|t| t.starts_with("rect") && t.contains(&format!("fill=\"{colour}\"")))
            .map(|t| attr(t, "x") + attr(t, "width"))
            .collect();
        let mesh = svg
            .split('<')
            .filter(|t| t.starts_with("line"))
            .map(|t| attr(t, "x2"))
            .max()
            .unwrap();
        (bars, mesh)
    }

    #[test]
    fn the_bars_fill_the_axis_one_slot_a_value() {
        for values in [
            &["0.05", "0.1"][..],
            &["0.05", "0.1", "0.2", "0.3", "0.4"][..],
        ] {
            let report = report(values);
            let svg = render(&report, &report.columns[0]).unwrap();
            let (bars, axis_end) = right_edges(&svg, "#1F77B4");
            // The last value's bar ends where the axis does: no empty slot after it.
            assert!(bars.len() >= values.len(), "{bars:?}");
            let widest = *bars.iter().max().unwrap();
            assert!((widest - axis_end).abs() <= 1, "{widest} {axis_end}");
            for label in values {
                assert!(svg.contains(&format!("\n{label} (n = 1)\n")), "{label}");
            }
        }
    }

    #[test]
    fn file_names_keep_the_path_readable() {
        assert_eq!(file_name("sim.hand.friction[1]"), "sim.hand.friction-1.svg");
        assert_eq!(file_name("gait.kind"), "gait.kind.svg");
    }
}
