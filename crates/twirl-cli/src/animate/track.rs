//! SMIL `<animate>` elements: one attribute's value at every frame.

use std::fmt::Write;

/// When each frame is shown, as SMIL `keyTimes` over one loop of `duration_s`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Timeline {
    /// `keyTimes`, from 0 to 1.
    pub key_times: String,
    /// Length of one loop, s.
    pub duration_s: f64,
}

/// Shortest loop, s, so a run of one instant still plays.
const MIN_DURATION_S: f64 = 0.5;

impl Timeline {
    /// Frames at `times_ns`, played `speed` times faster than simulated time. Times that go
    /// back, or a run of no length, are shown evenly spaced.
    pub(crate) fn new(times_ns: &[u64], speed: f64) -> Self {
        let n = times_ns.len();
        let (first, last) = match (times_ns.first(), times_ns.last()) {
            (Some(&first), Some(&last)) => (first, last),
            _ => (0, 0),
        };
        let span_ns = last.saturating_sub(first);
        let ordered = times_ns.windows(2).all(|w| w[0] <= w[1]);
        let fractions: Vec<f64> = if ordered && span_ns > 0 {
            times_ns
                .iter()
                .map(|&t| (t - first) as f64 / span_ns as f64)
                .collect()
        } else {
            let last_index = n.saturating_sub(1).max(1) as f64;
            (0..n).map(|i| i as f64 / last_index).collect()
        };
        let mut key_times = String::new();
        for (i, f) in fractions.iter().enumerate() {
            if i > 0 {
                key_times.push(';');
            }
            // SMIL wants the first key time 0 and, for linear interpolation, the last 1.
            let f = match i {
                0 => 0.0,
                _ if i + 1 == n => 1.0,
                _ => *f,
            };
            let _ = write!(key_times, "{f:.6}");
        }
        let speed = if speed.is_finite() && speed > 0.0 {
            speed
        } else {
            1.0
        };
        let duration_s = if ordered && span_ns > 0 {
            span_ns as f64 * 1e-9 / speed
        } else {
            0.1 * n as f64
        };
        Self {
            key_times,
            duration_s: duration_s.max(MIN_DURATION_S),
        }
    }
}

/// How values between frames are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Interpolation {
    /// Moved smoothly (positions).
    Linear,
    /// Switched at each frame (visibility, colour).
    Discrete,
}

/// One attribute's values, one a frame.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Track {
    attribute: &'static str,
    values: Vec<String>,
    interpolation: Interpolation,
}

impl Track {
    /// An empty track of `attribute`.
    pub(crate) fn new(attribute: &'static str, interpolation: Interpolation) -> Self {
        Self {
            attribute,
            values: Vec::new(),
            interpolation,
        }
    }

    /// Appends the next frame's value.
    pub(crate) fn push(&mut self, value: String) {
        self.values.push(value);
    }

    /// Appends the previous frame's value again (nothing before: empty).
    pub(crate) fn repeat_last(&mut self) {
        let last = self.values.last().cloned().unwrap_or_default();
        self.values.push(last);
    }

    /// The first frame's value, for the element's own attribute.
    pub(crate) fn initial(&self) -> &str {
        self.values.first().map_or("", String::as_str)
    }

    /// `attribute="initial"` and, if the value ever changes, an `<animate>` child to append.
    pub(crate) fn render(&self, timeline: &Timeline) -> (String, String) {
        let attribute = format!(" {}=\"{}\"", self.attribute, self.initial());
        if self.values.iter().all(|v| v == self.initial()) {
            return (attribute, String::new());
        }
        let calc_mode = match self.interpolation {
            Interpolation::Linear => "linear",
            Interpolation::Discrete => "discrete",
        };
        let animate = format!(
            "<animate attributeName=\"{}\" dur=\"{:.3}s\" repeatCount=\"indefinite\" calcMode=\"{calc_mode}\" keyTimes=\"{}\" values=\"{}\"/>",
            self.attribute,
            timeline.duration_s,
            timeline.key_times,
            self.values.join(";")
        );
        (attribute, animate)
    }
}

/// An element with animated attributes: `<name fixed tracks...>children</name>`.
pub(crate) fn element(
    name: &str,
    fixed: &str,
    tracks: &[&Track],
    timeline: &Timeline,
    content: &str,
) -> String {
    let mut attributes = String::new();
    let mut animations = String::new();
    for track in tracks {
        let (attribute, animate) = track.render(timeline);
        attributes.push_str(&attribute);
        animations.push_str(&animate);
    }
    format!("<{name} {fixed}{attributes}>{content}{animations}</{name}>\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_times_follow_the_frame_times_and_end_at_one() {
        let t = Timeline::new(&[0, 1_000_000_000, 4_000_000_000], 2.0);
        assert_eq!(t.key_times, "0.000000;0.250000;1.000000");
        assert!((t.duration_s - 2.0).abs() < 1e-12, "4 s at double speed");
    }

    #[test]
    fn disordered_or_instant_runs_are_spaced_evenly() {
        for times in [[5_u64, 5, 5], [0, 2, 1]] {
            let t = Timeline::new(&times, 1.0);
            assert_eq!(t.key_times, "0.000000;0.500000;1.000000");
            assert!(t.duration_s >= MIN_DURATION_S);
        }
        let t = Timeline::new(&[7], f64::NAN);
        assert_eq!(t.key_times, "0.000000");
    }

    #[test]
    fn a_constant_track_has_no_animation() {
        let timeline = Timeline::new(&[0, 1, 2], 1.0);
        let mut track = Track::new("opacity", Interpolation::Discrete);
        for _ in 0..3 {
            track.push("1".into());
        }
        assert_eq!(
            track.render(&timeline),
            (" opacity=\"1\"".into(), String::new())
        );
        track.push("0".into());
        let (_, animate) = track.render(&timeline);
        assert!(
            animate.contains("calcMode=\"discrete\"") && animate.contains("values=\"1;1;1;0\"")
        );
    }
}
