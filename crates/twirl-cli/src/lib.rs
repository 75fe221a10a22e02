//! The pieces of the `twirl` command line, as a library so integration tests and other
//! tools can use them: the run log ([`log`]) and all-or-nothing output files ([`output`]).
pub mod log;
pub mod output;
