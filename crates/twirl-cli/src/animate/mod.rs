//! `twirl sim --animate FILE.svg`: the run's cross-section as an animated SVG that any
//! browser plays (SMIL), for a look without installing anything.
//!
//! Drawn from the same [`LogFrame`](crate::log::LogFrame) snapshots as the log, decimated by
//! the caller (a [`Decimator`](crate::log::Decimator) at 25 Hz keeps a minute of run near
//! a megabyte): the bar's polygon, each finger's links and fingertip, and at each contact
//! the force the finger applies (an arrow ending at the contact point) inside its friction
//! cone (apex at the contact point, opening away from the bar), the contact point turning
//! orange while it slips; the gait phase and regrasp count at the top. Positions move
//! smoothly between frames, visibility and colours switch.
//!
//! ```
//! use twirl_cli::animate::{AnimateOptions, render_svg};
//! let frames = twirl_cli::log::synthetic::rotating_bar(1.0, 20, 2_000_000_000);
//! let svg = render_svg(&frames, &AnimateOptions::default())?;
//! assert!(svg.starts_with("<svg") && svg.contains("<animate"));
//! # Ok::<(), twirl_cli::animate::AnimateError>(())
//! ```

mod svg;
mod track;
mod view;

pub use svg::{AnimateError, AnimateOptions, render_svg, write_svg};

#[cfg(test)]
mod tests;
