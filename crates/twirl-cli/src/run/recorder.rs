//! [`drive`]: a [`Run`] stepped to its end, as `twirl sim` and each trial of `twirl sweep`
//! run it, with its frames kept by a [`Recorder`]: every frame at the log rate goes to the
//! MCAP log, every frame at the animation rate to the animation, and the last state always
//! to both.

use std::sync::atomic::{AtomicBool, Ordering};

use super::Run;
use super::summary::RunSummary;
use crate::log::{Decimator, EncodedFrame, LogError, LogFrame, LogStats, LogWriter};

/// Where each logged frame also goes, as it is logged (the live view).
pub trait FrameSink {
    /// One frame, encoded as the log holds it.
    fn publish(&mut self, frame: &EncodedFrame);
}

/// The kept frames of a run.
pub struct Recorder<'a> {
    log: LogWriter,
    log_every: Decimator,
    animation: Option<(Decimator, Vec<LogFrame>)>,
    sink: Option<&'a mut dyn FrameSink>,
    last_logged_ns: Option<u64>,
}

impl<'a> Recorder<'a> {
    /// Keeps frames at `log_rate_hz` in `log`, and at `animation_rate_hz` in memory when
    /// it is given.
    pub fn new(log: LogWriter, log_rate_hz: f64, animation_rate_hz: Option<f64>) -> Self {
        Self {
            log,
            log_every: Decimator::from_rate_hz(log_rate_hz),
            animation: animation_rate_hz.map(|hz| (Decimator::from_rate_hz(hz), Vec::new())),
            sink: None,
            last_logged_ns: None,
        }
    }

    /// Also hands every logged frame to `sink`.
    pub fn with_sink(mut self, sink: &'a mut dyn FrameSink) -> Self {
        self.sink = Some(sink);
        self
    }

    /// Keeps the state of `run` where a rate asks for it, or always when it is the `last`.
    pub fn record(&mut self, run: &Run, last: bool) -> Result<(), LogError> {
        let t = run.time_ns();
        let to_log = if last {
            self.last_logged_ns != Some(t)
        } else {
            self.log_every.keep(t)
        };
        let to_animation = match &mut self.animation {
            Some((every, frames)) => {
                if last {
                    frames.last().is_none_or(|f| f.time_ns != t)
                } else {
                    every.keep(t)
                }
            }
            None => false,
        };
        if !(to_log || to_animation) {
            return Ok(());
        }
        let frame = run.frame();
        if to_log {
            let encoded = EncodedFrame::of(&frame)?;
            self.log.write_encoded(&encoded)?;
            self.last_logged_ns = Some(t);
            if let Some(sink) = self.sink.as_deref_mut() {
                sink.publish(&encoded);
            }
        }
        if to_animation && let Some((_, frames)) = &mut self.animation {
            frames.push(frame);
        }
        Ok(())
    }

    /// Completes the log with `summary` and renames it into place; gives the animation's
    /// frames, if it kept them.
    pub fn finish(
        self,
        summary: &RunSummary,
    ) -> Result<(LogStats, Option<Vec<LogFrame>>), LogError> {
        let stats = self.log.finish(summary)?;
        Ok((stats, self.animation.map(|(_, frames)| frames)))
    }
}

/// Steps `run` until it stops by itself or `interrupt` is set, recording every state in
/// `recorder` (the last one included) and calling `progress` after each step with the
/// steps taken. Returns whether `interrupt` stopped it.
pub fn drive(
    run: &mut Run,
    mut recorder: Option<&mut Recorder<'_>>,
    interrupt: &AtomicBool,
    mut progress: impl FnMut(&Run, u64),
) -> Result<bool, LogError> {
    let mut steps = 0_u64;
    let interrupted = loop {
        if let Some(recorder) = recorder.as_deref_mut() {
            recorder.record(run, false)?;
        }
        if run.stop().is_some() {
            break false;
        }
        if interrupt.load(Ordering::Relaxed) {
            break true;
        }
        run.step();
        steps += 1;
        progress(run, steps);
    };
    if let Some(recorder) = recorder {
        recorder.record(run, true)?;
    }
    Ok(interrupted)
}
