//! The one way the figures are drawn: stacked panels sharing an x axis,
//! line series with a legend, the friction cone as dashed horizontal
//! lines at +-friction angle, and marked x positions as vertical lines.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// Width of a figure and height of one panel, px.
const WIDTH: u32 = 960;
const PANEL_HEIGHT: u32 = 360;
const TITLE_HEIGHT: u32 = 40;

/// A named line; NaN points break it (a contact with no force, say).
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// One chart of the figure.
pub struct Panel {
    /// The y axis label, with its unit.
    pub y_label: String,
    pub series: Vec<Series>,
    /// Draw the friction cone: dashed lines at +-this angle (deg).
    pub friction_angle_deg: Option<f64>,
    /// A logarithmic y axis (for force ratios spanning decades).
    pub log_y: bool,
}

/// A vertical line at `x` with a legend entry.
pub struct Marker {
    pub x: f64,
    pub label: String,
}

/// A whole figure.
pub struct Plot {
    pub title: String,
    /// The x axis label, with its unit.
    pub x_label: String,
    pub panels: Vec<Panel>,
    /// Drawn on every panel, in the first panel's legend.
    pub markers: Vec<Marker>,
}

type DrawResult<T> = Result<T, String>;

fn drawing<E: std::fmt::Display>(e: E) -> String {
    format!("drawing the plot: {e}")
}

/// Renders `plot` as an SVG document.
pub fn render_svg(plot: &Plot) -> DrawResult<String> {
    let mut svg = String::new();
    {
        let height = TITLE_HEIGHT + PANEL_HEIGHT * plot.panels.len().max(1) as u32;
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        let root = root
            .titled(&plot.title, ("sans-serif", 22))
            .map_err(drawing)?;
        let areas = root.split_evenly((plot.panels.len().max(1), 1));
        let x_range = x_range(plot);
        for (i, (area, panel)) in areas.iter().zip(&plot.panels).enumerate() {
            // Markers are drawn on every panel, named in the first legend.
            let name_markers = i == 0;
            let (lo, hi) = y_range(panel);
            if panel.log_y {
                draw_panel(
                    area,
                    plot,
                    panel,
                    x_range.clone(),
                    (lo..hi).log_scale(),
                    (lo, hi),
                    name_markers,
                )?;
            } else {
                draw_panel(
                    area,
                    plot,
                    panel,
                    x_range.clone(),
                    lo..hi,
                    (lo, hi),
                    name_markers,
                )?;
            }
        }
        root.present().map_err(drawing)?;
    }
    Ok(svg)
}

/// The line colours, in order of the series.
fn colour(i: usize) -> RGBColor {
    const COLOURS: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(23, 190, 207),
    ];
    COLOURS[i % COLOURS.len()]
}

const CONE: RGBColor = RGBColor(90, 90, 90);

/// The marker colours, in order (muted, unlike the data lines).
fn marker_colour(i: usize) -> RGBColor {
    const COLOURS: [RGBColor; 3] = [
        RGBColor(188, 189, 34),
        RGBColor(140, 86, 75),
        RGBColor(150, 150, 150),
    ];
    COLOURS[i % COLOURS.len()]
}

fn draw_panel<Y>(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    plot: &Plot,
    panel: &Panel,
    x: Range<f64>,
    y: Y,
    (y_lo, y_hi): (f64, f64),
    name_markers: bool,
) -> DrawResult<()>
where
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let (x_lo, x_hi) = (x.start, x.end);
    let legend = legend_corner(
        panel,
        (x_lo, x_hi),
        (y_lo, y_hi),
        name_markers,
        plot.markers.len(),
    );
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(drawing)?;
    let mut mesh = chart.configure_mesh();
    if panel.log_y {
        // A log axis labels every 1..9 of a decade otherwise, overprinting.
        mesh.y_labels(5);
    }
    let x_tick = |v: &f64| tick_label(*v, x_hi - x_lo);
    let y_tick = |v: &f64| tick_label(*v, if panel.log_y { v.abs() } else { y_hi - y_lo });
    mesh.x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .x_desc(plot.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(drawing)?;

    if let Some(phi) = panel.friction_angle_deg {
        for (sign, label) in [(1.0, true), (-1.0, false)] {
            let line = [(x_lo, sign * phi), (x_hi, sign * phi)];
            let drawn = chart
                .draw_series(DashedLineSeries::new(line, 8, 5, CONE.stroke_width(1)))
                .map_err(drawing)?;
            if label {
                drawn
                    .label(format!("friction cone +-{phi:.1} deg"))
                    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], CONE));
            }
        }
    }
    for (i, m) in plot.markers.iter().enumerate() {
        // plotters' pixel mapping overflows i32 far outside the axes.
        if !(x_lo..=x_hi).contains(&m.x) {
            continue;
        }
        let c = marker_colour(i);
        let drawn = chart
            .draw_series(LineSeries::new(
                [(m.x, y_lo), (m.x, y_hi)],
                c.stroke_width(1),
            ))
            .map_err(drawing)?;
        if name_markers {
            drawn
                .label(m.label.as_str())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2)));
        }
    }
    for (i, series) in panel.series.iter().enumerate() {
        let c = colour(i);
        let mut first = true;
        for piece in pieces(&series.points, panel.log_y) {
            let drawn = chart
                .draw_series(LineSeries::new(piece, c.stroke_width(2)))
                .map_err(drawing)?;
            if first {
                drawn.label(series.label.as_str()).legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2))
                });
                first = false;
            }
        }
    }
    chart
        .configure_series_labels()
        .position(legend)
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(drawing)
}

/// The corner of the panel whose legend-sized box holds the fewest data
/// points (upper right on a tie).
fn legend_corner(
    panel: &Panel,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
    name_markers: bool,
    markers: usize,
) -> SeriesLabelPosition {
    let entries = panel.series.len()
        + usize::from(panel.friction_angle_deg.is_some())
        + if name_markers { markers } else { 0 };
    // The legend's share of the plotting area: about 260 px of 870 wide,
    // 18 px an entry of 290 high.
    let (w, h) = (0.3, ((entries as f64 * 18.0 + 12.0) / 290.0).min(1.0));
    let y_of = |y: f64| {
        if panel.log_y {
            (y.ln() - y_lo.ln()) / (y_hi.ln() - y_lo.ln())
        } else {
            (y - y_lo) / (y_hi - y_lo)
        }
    };
    let corners = [
        (SeriesLabelPosition::UpperRight, 1.0 - w, 1.0 - h),
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - h),
        (SeriesLabelPosition::LowerRight, 1.0 - w, 0.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
    ];
    let covered = |&(_, x0, y0): &(SeriesLabelPosition, f64, f64)| {
        panel
            .series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|(x, y)| {
                let (u, v) = ((x - x_lo) / (x_hi - x_lo), y_of(*y));
                (x0..=x0 + w).contains(&u) && (y0..=y0 + h).contains(&v)
            })
            .count()
    };
    let mut best = corners[0].clone();
    let mut least = covered(&best);
    for corner in corners.into_iter().skip(1) {
        let n = covered(&corner);
        if n < least {
            least = n;
            best = corner;
        }
    }
    best.0
}

/// A tick label with as many decimals as an axis spanning `span` needs;
/// plotters' own printer overflows on very small or large values.
fn tick_label(v: f64, span: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if !(1e-4..=1e6).contains(&span) || v.abs() >= 1e6 {
        return format!("{v:.2e}");
    }
    let decimals = (1.0 - span.log10().floor()).clamp(0.0, 5.0) as usize;
    // + 0.0 turns -0 into 0.
    format!("{:.*}", decimals, v + 0.0)
}

/// The runs of drawable points: NaN ones (and y <= 0 on a log axis) are
/// dropped as breaks.
fn pieces(points: &[(f64, f64)], log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() && (!log_y || y > 0.0) {
            if let Some(last) = out.last_mut() {
                last.push((x, y));
            }
        } else if out.last().is_some_and(|p| !p.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|p| !p.is_empty());
    out
}

/// The x span of every finite point, widened if it is a single value.
fn x_range(plot: &Plot) -> Range<f64> {
    let xs = plot
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| &s.points)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, _)| *x);
    let (lo, hi) = span(xs).unwrap_or((0.0, 1.0));
    widen(lo, hi, 0.0, false)
}

/// The y span of a panel's data and friction lines with a margin; for a
/// log axis, positive values only.
fn y_range(panel: &Panel) -> (f64, f64) {
    let ys = panel
        .series
        .iter()
        .flat_map(|s| &s.points)
        .filter(|(x, y)| x.is_finite() && y.is_finite() && (!panel.log_y || *y > 0.0))
        .map(|(_, y)| *y);
    let cone = panel
        .friction_angle_deg
        .into_iter()
        .flat_map(|phi| [phi, -phi]);
    let (lo, hi) = span(ys.chain(cone)).unwrap_or(if panel.log_y {
        (0.1, 10.0)
    } else {
        (-1.0, 1.0)
    });
    let r = widen(lo, hi, 0.06, panel.log_y);
    (r.start, r.end)
}

fn span(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// `lo..hi` grown by `margin` of its span (a factor on a log axis), and
/// opened up when it is empty.
fn widen(lo: f64, hi: f64, margin: f64, log: bool) -> Range<f64> {
    if log {
        let (lo, hi) = if hi / lo < 1.5 {
            (lo / 1.5, hi * 1.5)
        } else {
            (lo, hi)
        };
        let factor = (hi / lo).powf(margin);
        return lo / factor..hi * factor;
    }
    let span = hi - lo;
    if span <= f64::EPSILON * (lo.abs() + hi.abs()).max(1.0) {
        let pad = (0.1 * lo.abs()).max(0.5);
        return lo - pad..hi + pad;
    }
    lo - margin * span..hi + margin * span
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_points_break_a_line() {
        let p = pieces(
            &[
                (0.0, 1.0),
                (1.0, f64::NAN),
                (2.0, 2.0),
                (3.0, 3.0),
                (4.0, f64::NAN),
            ],
            false,
        );
        assert_eq!(p, vec![vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
        assert!(pieces(&[(0.0, f64::NAN)], false).is_empty());
        assert_eq!(pieces(&[(0.0, 1.0), (1.0, 0.0), (2.0, 2.0)], true).len(), 2);
    }

    #[test]
    fn tick_labels_fit_the_axis() {
        assert_eq!(tick_label(20.0, 60.0), "20");
        assert_eq!(tick_label(0.25, 2.0), "0.2");
        assert_eq!(tick_label(-0.0, 2.0), "0.0");
        assert_eq!(tick_label(5.0e-6, 1e-5), "5.00e-6");
        assert_eq!(tick_label(3.0e9, 1e10), "3.00e9");
    }

    #[test]
    fn ranges_are_never_empty() {
        let r = widen(2.0, 2.0, 0.06, false);
        assert!(r.start < 2.0 && r.end > 2.0);
        let r = widen(1.0, 1.0, 0.06, true);
        assert!(r.start > 0.0 && r.start < 1.0 && r.end > 1.0);
    }

    #[test]
    fn the_svg_carries_labels_and_legend() {
        let plot = Plot {
            title: "T".into(),
            x_label: "x label (m)".into(),
            panels: vec![Panel {
                y_label: "y label (deg)".into(),
                series: vec![Series {
                    label: "finger 1".into(),
                    points: vec![(0.0, 0.0), (1.0, 10.0)],
                }],
                friction_angle_deg: Some(26.6),
                log_y: false,
            }],
            markers: vec![Marker {
                x: 0.5,
                label: "here".into(),
            }],
        };
        let svg = render_svg(&plot).unwrap();
        for text in [
            "x label (m)",
            "y label (deg)",
            "finger 1",
            "friction cone +-26.6 deg",
            "here",
        ] {
            assert!(svg.contains(text), "{text}");
        }
    }
}
