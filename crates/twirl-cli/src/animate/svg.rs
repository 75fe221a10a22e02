//! The animated SVG document.

use std::fmt;
use std::io::Write;
use std::path::Path;

use super::track::{Interpolation, Timeline, Track, element};
use super::view::{ContactView, FrameView, Point};
use crate::log::LogFrame;
use crate::output::{OutputError, OutputFile};

/// How the animation is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimateOptions {
    /// Playback speed: 1 plays in simulated time, 0.5 at half speed.
    pub speed: f64,
    /// Width of the picture, px.
    pub width_px: u32,
}

impl Default for AnimateOptions {
    fn default() -> Self {
        Self {
            speed: 1.0,
            width_px: 640,
        }
    }
}

/// Why the animation could not be written.
#[derive(Debug)]
pub enum AnimateError {
    /// No frames were given.
    NoFrames,
    /// The file could not be written.
    Output(OutputError),
}

impl fmt::Display for AnimateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoFrames => write!(f, "nothing to animate: the run produced no frames"),
            Self::Output(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for AnimateError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::NoFrames => None,
            Self::Output(e) => Some(e),
        }
    }
}

impl From<OutputError> for AnimateError {
    fn from(e: OutputError) -> Self {
        Self::Output(e)
    }
}

const BAR_FILL: &str = "#c9bd8e";
const FORCE_COLOUR: &str = "#d4a017";
const CONE_FILL: &str = "#4cc3ff";
const STICK_FILL: &str = "#ffffff";
const SLIP_FILL: &str = "#ff8c00";
const FINGER_COLOURS: [&str; 3] = ["#d9402f", "#33a64d", "#3366d9"];

/// Millimetres, y up, two decimals: the SVG's user units.
fn mm(p: Point) -> String {
    format!("{:.2},{:.2}", p[0] * 1e3, -p[1] * 1e3)
}

fn polyline(points: &[Point]) -> String {
    points.iter().map(|&p| mm(p)).collect::<Vec<_>>().join(" ")
}

fn same_length<'a>(mut lengths: impl Iterator<Item = usize> + 'a) -> Interpolation {
    let first = lengths.next();
    if lengths.all(|n| Some(n) == first) {
        Interpolation::Linear
    } else {
        Interpolation::Discrete
    }
}

/// The view's bounds in user units (mm, y down): `[x, y, width, height]`.
fn view_box(views: &[FrameView]) -> [f64; 4] {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for [x, y] in views.iter().flat_map(FrameView::points) {
        let p = [x * 1e3, -y * 1e3];
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if !(lo[0] <= hi[0] && lo[1] <= hi[1]) {
        return [-50.0, -50.0, 100.0, 100.0];
    }
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(10.0);
    let margin = 0.08 * size;
    // Room at the top for the gait label.
    let label = 0.1 * size;
    [
        lo[0] - margin,
        lo[1] - margin - label,
        hi[0] - lo[0] + 2.0 * margin,
        hi[1] - lo[1] + 2.0 * margin + label,
    ]
}

/// The animation of `frames` as an SVG document.
pub fn render_svg(frames: &[LogFrame], options: &AnimateOptions) -> Result<String, AnimateError> {
    if frames.is_empty() {
        return Err(AnimateError::NoFrames);
    }
    let views: Vec<FrameView> = frames.iter().map(FrameView::of).collect();
    let times: Vec<u64> = frames.iter().map(|f| f.time_ns).collect();
    let timeline = Timeline::new(&times, options.speed);
    let [x, y, w, h] = view_box(&views);
    let width_px = options.width_px.max(1);
    let height_px = (f64::from(width_px) * h / w).round().max(1.0);
    let font = 0.045 * w;

    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"{x:.2} {y:.2} {w:.2} {h:.2}\" width=\"{width_px}\" height=\"{height_px}\">\n\
         <title>twirl: cross-section of the bar and fingertips</title>\n\
         <defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerWidth=\"5\" markerHeight=\"5\" orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"{FORCE_COLOUR}\"/></marker></defs>\n\
         <rect x=\"{x:.2}\" y=\"{y:.2}\" width=\"{w:.2}\" height=\"{h:.2}\" fill=\"#fafafa\"/>\n"
    );

    let mut bar = Track::new("points", same_length(views.iter().map(|v| v.bar.len())));
    for v in &views {
        bar.push(polyline(&v.bar));
    }
    let outline = format!(
        "fill=\"{BAR_FILL}\" stroke=\"#333\" stroke-width=\"{:.2}\" stroke-linejoin=\"round\"",
        0.004 * w
    );
    svg.push_str(&element("polygon", &outline, &[&bar], &timeline, ""));
    let mut mark = SegmentTracks::new();
    for v in &views {
        mark.push(v.centre, v.bar.first().copied().unwrap_or(v.centre));
    }
    svg.push_str(&mark.line(
        &format!(
            "stroke=\"#333\" stroke-width=\"{:.2}\" stroke-dasharray=\"{:.2}\"",
            0.004 * w,
            0.01 * w
        ),
        &timeline,
    ));

    let finger_count = views.iter().map(|v| v.fingers.len()).max().unwrap_or(0);
    for j in 0..finger_count {
        svg.push_str(&finger_group(j, &views, &timeline, w));
    }

    let mut labels: Vec<&str> = views.iter().map(|v| v.label.as_str()).collect();
    labels.sort_unstable();
    labels.dedup();
    for label in labels {
        let mut shown = Track::new("opacity", Interpolation::Discrete);
        for v in &views {
            shown.push(if v.label == label { "1" } else { "0" }.to_owned());
        }
        let fixed = format!(
            "x=\"{:.2}\" y=\"{:.2}\" font-family=\"sans-serif\" font-size=\"{font:.2}\" fill=\"#222\"",
            x + 0.03 * w,
            y + 1.3 * font
        );
        svg.push_str(&element(
            "text",
            &fixed,
            &[&shown],
            &timeline,
            &xml_escape(label),
        ));
    }
    svg.push_str("</svg>\n");
    Ok(svg)
}

/// The four end coordinates of an animated `<line>`.
struct SegmentTracks([Track; 4]);

impl SegmentTracks {
    fn new() -> Self {
        Self(["x1", "y1", "x2", "y2"].map(|a| Track::new(a, Interpolation::Linear)))
    }

    fn push(&mut self, from: Point, to: Point) {
        let [x1, y1] = mm_pair(from);
        let [x2, y2] = mm_pair(to);
        for (track, value) in self.0.iter_mut().zip([x1, y1, x2, y2]) {
            track.push(value);
        }
    }

    fn line(&self, fixed: &str, timeline: &Timeline) -> String {
        let [x1, y1, x2, y2] = &self.0;
        element("line", fixed, &[x1, y1, x2, y2], timeline, "")
    }
}

/// A contact's drawing over the run: friction cone, force arrow, contact point.
struct ContactTracks {
    shown: Track,
    cone: Track,
    arrow: SegmentTracks,
    point_x: Track,
    point_y: Track,
    fill: Track,
    last: Option<ContactView>,
}

impl ContactTracks {
    fn new() -> Self {
        Self {
            shown: Track::new("opacity", Interpolation::Discrete),
            cone: Track::new("points", Interpolation::Linear),
            arrow: SegmentTracks::new(),
            point_x: Track::new("cx", Interpolation::Linear),
            point_y: Track::new("cy", Interpolation::Linear),
            fill: Track::new("fill", Interpolation::Discrete),
            last: None,
        }
    }

    /// Appends one frame: the contact if there is one, else the last one (or nothing at
    /// the origin) hidden, so positions stay put while it is out of sight.
    fn push(&mut self, contact: Option<ContactView>) {
        if contact.is_some() {
            self.last = contact;
        }
        let c = self.last.unwrap_or(ContactView {
            point: [0.0; 2],
            tail: [0.0; 2],
            cone: [[0.0; 2]; 2],
            slipping: false,
        });
        self.shown
            .push(if contact.is_some() { "1" } else { "0" }.to_owned());
        self.cone.push(polyline(&[c.point, c.cone[0], c.cone[1]]));
        self.arrow.push(c.tail, c.point);
        let [x, y] = mm_pair(c.point);
        self.point_x.push(x);
        self.point_y.push(y);
        self.fill
            .push(if c.slipping { SLIP_FILL } else { STICK_FILL }.to_owned());
    }

    fn render(&self, timeline: &Timeline, stroke: f64) -> String {
        let cone = element(
            "polygon",
            &format!(
                "fill=\"{CONE_FILL}\" fill-opacity=\"0.3\" stroke=\"{CONE_FILL}\" stroke-width=\"{stroke:.2}\""
            ),
            &[&self.cone],
            timeline,
            "",
        );
        let arrow = self.arrow.line(
            &format!(
                "stroke=\"{FORCE_COLOUR}\" stroke-width=\"{:.2}\" marker-end=\"url(#arrow)\"",
                2.0 * stroke
            ),
            timeline,
        );
        let point = element(
            "circle",
            &format!(
                "r=\"{:.2}\" stroke=\"#222\" stroke-width=\"{stroke:.2}\"",
                3.0 * stroke
            ),
            &[&self.point_x, &self.point_y, &self.fill],
            timeline,
            "",
        );
        element(
            "g",
            "class=\"contact\"",
            &[&self.shown],
            timeline,
            &format!("\n{cone}{arrow}{point}"),
        )
    }
}

fn finger_group(j: usize, views: &[FrameView], timeline: &Timeline, w: f64) -> String {
    let colour = FINGER_COLOURS[j % FINGER_COLOURS.len()];
    let mut present = Track::new("opacity", Interpolation::Discrete);
    let mut chain = Track::new(
        "points",
        same_length(
            views
                .iter()
                .map(|v| v.fingers.get(j).map_or(0, |f| f.chain.len())),
        ),
    );
    let mut tip_x = Track::new("cx", Interpolation::Linear);
    let mut tip_y = Track::new("cy", Interpolation::Linear);
    let mut contact = ContactTracks::new();
    let mut link_width: f64 = 0.0;
    let mut tip_radius: f64 = 0.0;
    for v in views {
        let finger = v.fingers.get(j);
        present.push(if finger.is_some() { "1" } else { "0" }.to_owned());
        contact.push(finger.and_then(|f| f.contact));
        let Some(f) = finger else {
            // Keep the last drawing, hidden.
            for track in [&mut chain, &mut tip_x, &mut tip_y] {
                track.repeat_last();
            }
            continue;
        };
        link_width = link_width.max(f.link_width_m);
        tip_radius = tip_radius.max(f.tip_radius_m);
        chain.push(polyline(&f.chain));
        let [tx, ty] = mm_pair(f.tip);
        tip_x.push(tx);
        tip_y.push(ty);
    }
    let stroke = 0.003 * w;
    let links = element(
        "polyline",
        &format!(
            "fill=\"none\" stroke=\"{colour}\" stroke-opacity=\"0.55\" stroke-width=\"{:.2}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"",
            (link_width * 1e3).max(stroke)
        ),
        &[&chain],
        timeline,
        "",
    );
    let tip = element(
        "circle",
        &format!(
            "r=\"{:.2}\" fill=\"{colour}\" fill-opacity=\"0.8\" stroke=\"#222\" stroke-width=\"{stroke:.2}\"",
            tip_radius * 1e3
        ),
        &[&tip_x, &tip_y],
        timeline,
        "",
    );
    element(
        "g",
        &format!("class=\"finger {}\"", j + 1),
        &[&present],
        timeline,
        &format!("\n{links}{tip}{}", contact.render(timeline, stroke)),
    )
}

fn mm_pair(p: Point) -> [String; 2] {
    [format!("{:.2}", p[0] * 1e3), format!("{:.2}", -p[1] * 1e3)]
}

fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Writes the animation of `frames` to `path`, refusing an existing file unless `force`.
pub fn write_svg(
    path: &Path,
    frames: &[LogFrame],
    options: &AnimateOptions,
    force: bool,
) -> Result<(), AnimateError> {
    let svg = render_svg(frames, options)?;
    let mut out = OutputFile::create(path, force)?;
    out.write_all(svg.as_bytes())
        .map_err(|source| OutputError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    out.persist()?;
    Ok(())
}
