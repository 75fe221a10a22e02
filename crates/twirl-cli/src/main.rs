//! The `twirl` command line.
//!
//! Each subcommand lives in `commands/`; every failure comes back as a
//! [`error::CliError`], printed as one line on stderr with its exit code.

mod commands;
mod error;
mod figures;
mod grasp_file;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Twirl: Fearing's force strategy for re-orienting a grasped bar, in Rust.
#[derive(Debug, Parser)]
#[command(name = "twirl", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Twirl the bar in the simulator: the hand re-orients it by finger forces alone
    /// (the paper's gait), writing an MCAP log for Foxglove and a summary.
    Sim(Box<commands::sim::SimArgs>),
    /// Print the default `twirl sim` configuration as TOML, every field documented
    /// (edit it and pass it back with `twirl sim --config FILE`).
    Config(commands::config::ConfigArgs),
    /// Evaluate one planar three-finger grasp (section 2, eqs 1-12): each
    /// finger's force, force angle, friction angle and whether it sticks;
    /// or draw the paper's Figure 2-2 or 2-3 (--figure).
    Statics(commands::statics::StaticsArgs),
    /// Summarise a log written by `twirl sim`: its channels, message counts,
    /// simulated duration and the run's summary.
    Info(commands::info::InfoArgs),
    /// Print the Foxglove layout made for twirl's logs (save it, then in Foxglove:
    /// Layouts, Import from file): the 3D scene, force and friction angles, the gait,
    /// commanded against measured force, servo timing.
    Layout(commands::layout::LayoutArgs),
    /// Run many simulations over a grid or random draws of the configuration's fields,
    /// on every core or as a batch job's shards, to measure how robust the twirl is
    /// (`twirl sweep --example` prints a spec to start from); `twirl sweep merge` joins
    /// the shards.
    Sweep(Box<commands::sweep::SweepArgs>),
    /// Draw the paper's Figure 4-2 or 4-3 (section 4, eqs 21-22): the force
    /// a cylindrical fingertip actually applies when the contact is not
    /// where the servo assumes.
    Errors(commands::errors::ErrorsArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Sim(args) => commands::sim::run(&args),
        Command::Config(args) => commands::config::run(&args),
        Command::Statics(args) => commands::statics::run(&args),
        Command::Info(args) => commands::info::run(&args),
        Command::Layout(args) => commands::layout::run(&args),
        Command::Errors(args) => commands::errors::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}
