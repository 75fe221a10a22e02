//! The pieces of the `twirl` command line, as a library so integration tests and other
//! tools can use them: the simulator run behind `twirl sim` ([`run`]), its log ([`log`]),
//! the animated cross-section ([`animate`]), all-or-nothing output files ([`output`]) and
//! the Monte Carlo sweeps of many runs behind `twirl sweep` ([`sweep`]).
pub mod animate;
pub mod log;
pub mod output;
pub mod run;
pub mod sweep;
