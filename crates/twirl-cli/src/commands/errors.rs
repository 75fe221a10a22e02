//! `twirl errors --figure 4-2|4-3`: the paper's Figures 4-2 and 4-3, the
//! force errors from contacts off the servo's assumed point (section 4).

use clap::{Args, ValueEnum};

use crate::error::CliError;
use crate::figures::{self, fingertip::FingertipArgs};

/// Which of section 4's figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ErrorsFigure {
    /// Figure 4-2: the actual force along the fingertip's length.
    #[value(name = "4-2")]
    AlongFingertip,
    /// Figure 4-3: the actual force around the fingertip's circumference.
    #[value(name = "4-3")]
    AroundFingertip,
}

/// Arguments of `twirl errors`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ErrorsArgs {
    /// The figure to draw: figure-4-2.csv/.svg or figure-4-3.csv/.svg.
    #[arg(long, value_enum)]
    pub figure: ErrorsFigure,
    #[command(flatten)]
    pub fingertip: FingertipArgs,
}

/// Samples the figure and writes it.
pub fn run(args: &ErrorsArgs) -> Result<(), CliError> {
    let figure = match args.figure {
        ErrorsFigure::AlongFingertip => figures::figure_4_2::figure(&args.fingertip)?,
        ErrorsFigure::AroundFingertip => figures::figure_4_3::figure(&args.fingertip)?,
    };
    figures::write_and_report(args.fingertip.output.dir(), &figure)
}
