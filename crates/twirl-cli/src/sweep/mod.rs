//! `twirl sweep` as a library: many `twirl sim` runs over a grid or random draws of the
//! configuration's fields, to measure how robust the twirl is.
//!
//! A [`spec::Spec`] names the fields by their TOML path ([`toml_path`]) and how each takes
//! its values ([`draw`]); [`plan`] draws and checks every trial before any runs;
//! [`shard`] picks a batch job's slice; [`execute`] runs the trials on every core, each
//! appending its row to the [`table`] as it finishes; [`sidecar`] says which spec and
//! which twirl made them; [`report`] and [`plots`] summarise them, in the [`results`]
//! directory; [`merge`] joins the shards of a batch job.
//!
//! ```no_run
//! use std::path::Path;
//! use twirl_cli::sweep::{plan::plan, spec::Spec};
//! let spec = Spec::read(Path::new("sweep.toml"))?;
//! let trials = plan(&spec)?;
//! println!("{} trials over {:?}", trials.trials.len(), trials.columns);
//! # Ok::<(), twirl_cli::sweep::spec::SpecError>(())
//! ```

pub mod draw;
pub mod execute;
pub mod merge;
pub mod plan;
pub mod plots;
pub mod report;
pub mod results;
pub mod shard;
pub mod sidecar;
pub mod spec;
pub mod table;
pub mod toml_path;
