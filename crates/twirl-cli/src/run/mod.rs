//! `twirl sim` as a library: the run's configuration ([`config`]), the simulator built from
//! it ([`Run`]), its state as log frames ([`frame_of`]), the loop that steps it to its end
//! and records it ([`recorder`]) and its summary ([`summary`]).
//!
//! ```no_run
//! use twirl_cli::run::{Run, config::RunConfig};
//! let mut config = RunConfig::default();
//! config.run.duration_s = 1.0;
//! let mut run = Run::new(&config)?;
//! while run.stop().is_none() {
//!     run.step();
//! }
//! println!("{}", run.summary(0.0, false));
//! # Ok::<(), twirl_cli::run::RunError>(())
//! ```

pub mod config;
pub mod frame_of;
pub mod recorder;
pub mod summary;
pub mod timed;

use std::fmt;

use twirl_servo::scheduler::SchedulerConfig;
use twirl_sim::{
    GaitKind, HandLayoutKind, Scene, SimConfig, Simulation, TwirlController, paper_contacts,
    paper_leans,
};

use self::config::RunConfig;
use self::frame_of::TwirlSimulation;
use self::summary::RunSummary;
use self::timed::Timed;
use crate::log::LogFrame;

/// The paper's rates (twirl-servo's [`SchedulerConfig::paper`]): force servo, tendon
/// servo, Hz.
pub fn paper_rates_hz() -> (f64, f64) {
    let paper = SchedulerConfig::paper();
    let base = paper.base_hz();
    let [tendon, force] = paper.groups;
    (
        f64::from(force.rate_hz(base)),
        f64::from(tendon.rate_hz(base)),
    )
}

/// The paper's pace, s a regrasp: "about 8 s" on the Stanford/JPL hand.
pub const PAPER_REGRASP_S: f64 = 8.0;

/// The simulator's own pace with the default rates, s a regrasp (the README's "What moves
/// the bar": about 1.5 s), against which [`RunSettings::duration_s`](config::RunSettings)
/// and the jam time were chosen.
pub const DEFAULT_REGRASP_S: f64 = 1.5;

/// The tension servo's gain margin under `--preset paper`: its `kp` is the stability limit
/// ([`twirl_sim::TendonConfig::stability_limit_kp`]) divided by this.
pub const PAPER_TENDON_GAIN_MARGIN: f32 = 2.0;

/// `--preset paper` applied to `config`: the paper's rates (force servo 33 Hz and, where
/// the tendon model is on, tendon servo 100 Hz); the tension servo's `kp` at half its
/// stability limit at that period with these motors, and no derivative term (the limit is
/// derived without one; at 10 ms the default `kd_s` would weigh 1 % of `kp`); and the
/// run's duration and jam time, and the paper gait itself (`gait.paper.pace`), scaled from
/// the simulator's pace to the paper's ([`PAPER_REGRASP_S`] / [`DEFAULT_REGRASP_S`]), since
/// at the paper's rates the run is meant to take the paper's time. Fields a file gave are
/// overridden, like a flag's.
pub fn apply_paper_preset(config: &mut RunConfig) -> Result<(), RunError> {
    let (servo_hz, tendon_hz) = paper_rates_hz();
    config.run.servo_rate_hz = servo_hz;
    let scale = PAPER_REGRASP_S / DEFAULT_REGRASP_S;
    config.run.duration_s *= scale;
    config.failure.jam_time_s *= scale;
    config.gait.paper.pace = scale as f32;
    if let Some(tendons) = &mut config.sim.hand.tendons {
        tendons.servo_period_s = (1.0 / tendon_hz) as f32;
        let limit = tendons.stability_limit_kp().ok_or_else(|| {
            RunError::Config(format!(
                "sim.hand.tendons.servo_period_s = {}: no stability limit",
                tendons.servo_period_s
            ))
        })?;
        tendons.kp = limit / PAPER_TENDON_GAIN_MARGIN;
        tendons.kd_s = 0.0;
    }
    Ok(())
}

/// Why a run could not start.
#[derive(Debug, Clone, PartialEq)]
pub enum RunError {
    /// The configuration is invalid: `field = value: reason`.
    Config(String),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Config(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for RunError {}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The requested regrasps are done.
    Regrasps,
    /// The requested simulated time is up.
    Duration,
    /// A failure ended it.
    Failure,
}

/// The scene `config` runs: its `[sim]` table with what the paper gait starts
/// from where the table leaves it open (the pattern's first contacts and
/// distal leans, planar layout only).
pub fn scene_config(config: &RunConfig) -> Result<SimConfig, twirl_sim::ConfigError> {
    let mut sim = config.sim.clone();
    if config.gait.kind == GaitKind::Paper && sim.hand.layout == HandLayoutKind::Planar {
        let section = sim.validate_fields()?;
        if sim.hand.contacts.is_none() {
            sim.hand.contacts = Some(paper_contacts(
                &section,
                sim.hand.fingertip_radius_m,
                &config.gait.paper,
            )?);
        }
        if sim.hand.distal_lean_deg.is_none() {
            sim.hand.distal_lean_deg = Some(paper_leans(&config.gait.paper));
        }
    }
    Ok(sim)
}

/// A run of the twirl in the simulator.
pub struct Run {
    sim: TwirlSimulation,
    regrasps: usize,
    end_s: f64,
}

impl Run {
    /// Builds the scene and the controller of `config`, checking it first.
    pub fn new(config: &RunConfig) -> Result<Self, RunError> {
        config.validate().map_err(RunError::Config)?;
        // twirl-sim names its own fields from `[sim]`; the paper gait's
        // start pattern names `[gait]` fields whole.
        let sim_error = |e: twirl_sim::ConfigError| {
            RunError::Config(if e.field.starts_with("gait.") {
                e.to_string()
            } else {
                format!("sim.{e}")
            })
        };
        let sim_config = scene_config(config).map_err(sim_error)?;
        let scene = Scene::new(&sim_config).map_err(sim_error)?;
        let controller = TwirlController::for_gait(
            &scene,
            &sim_config,
            &config.gait,
            (1.0 / config.run.servo_rate_hz) as f32,
        )
        .map_err(|e| {
            RunError::Config(format!(
                "the {} gait cannot start on this hand: {e}",
                config.gait.kind
            ))
        })?;
        let sim = Simulation::new(&sim_config, Timed::new(controller), config.failure)
            .map_err(sim_error)?;
        Ok(Self {
            sim,
            regrasps: config.run.regrasps as usize,
            end_s: config.run.duration_s,
        })
    }

    /// Why the run should stop now, if it should (checked before each step, as
    /// [`Simulation::run`] does).
    pub fn stop(&self) -> Option<Stop> {
        if self.sim.failure().is_some() {
            Some(Stop::Failure)
        } else if self.sim.regrasps().len() >= self.regrasps {
            Some(Stop::Regrasps)
        } else if self.sim.scene().time_s() >= self.end_s {
            Some(Stop::Duration)
        } else {
            None
        }
    }

    /// One physics step.
    pub fn step(&mut self) {
        self.sim.step();
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.sim.scene().time_s()
    }

    /// Simulated time, ns (the log time).
    pub fn time_ns(&self) -> u64 {
        (self.time_s() * 1e9).round() as u64
    }

    /// Regrasps completed.
    pub fn regrasps(&self) -> usize {
        self.sim.regrasps().len()
    }

    /// Regrasps the run stops at.
    pub fn target_regrasps(&self) -> usize {
        self.regrasps
    }

    /// The bar's rotation so far, degrees.
    pub fn rotation_deg(&self) -> f64 {
        self.sim.tracker().rotation().to_degrees()
    }

    /// The state now, for the log and the animation.
    pub fn frame(&self) -> LogFrame {
        frame_of::log_frame(&self.sim)
    }

    /// The simulation.
    pub fn simulation(&self) -> &TwirlSimulation {
        &self.sim
    }

    /// The summary so far, with the run's whole wall time.
    pub fn summary(&self, wall_seconds: f64, interrupted: bool) -> RunSummary {
        RunSummary::new(&self.sim.summary(), wall_seconds, interrupted)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_preset_is_33_and_100_hz() {
        let (servo, tendon) = paper_rates_hz();
        assert!((servo - 100.0 / 3.0).abs() < 1e-3, "{servo}");
        assert!((tendon - 100.0).abs() < 1e-6, "{tendon}");
    }

    #[test]
    fn bad_fields_are_named() {
        let mut c = RunConfig::default();
        c.sim.hand.friction[2] = -0.5;
        let e = Run::new(&c).err().unwrap();
        assert_eq!(
            e.to_string(),
            "sim.hand.friction[2] = -0.5: must be finite and >= 0"
        );
    }
}
