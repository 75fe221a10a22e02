//! `twirl config`: the default configuration of `twirl sim` as TOML, every field
//! documented; `twirl sim --config FILE` reads it back.

use clap::Args;
use twirl_cli::run::config::{RunConfig, documented_toml};
use twirl_sim::SimConfig;

use super::sim::{LayoutArg, ModeArg};
use crate::error::CliError;
use crate::figures::print_stdout;

/// Arguments of `twirl config`.
#[derive(Debug, Args)]
pub struct ConfigArgs {
    /// Print the defaults of this mode.
    #[arg(long, value_enum, default_value = "planar")]
    pub mode: ModeArg,
    /// With this finger layout (and its first finger spacing).
    #[arg(long, value_enum, default_value = "planar")]
    pub layout: LayoutArg,
}

/// Prints the documented defaults on stdout.
pub fn run(args: &ConfigArgs) -> Result<(), CliError> {
    let config = RunConfig {
        sim: SimConfig::for_layout(args.mode.into(), args.layout.into()),
        ..RunConfig::default()
    };
    let text = documented_toml(&config).map_err(|e| CliError::Failed(e.to_string()))?;
    print_stdout(&text)
}
