//! twirl: Fearing's force strategy for re-orienting a grasped bar.
//!
//! This umbrella crate re-exports the workspace's crates and owns the
//! cross-crate integration tests (`tests/`) and the criterion benchmarks
//! (`benches/`).
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub use twirl_core as core;
pub use twirl_servo as servo;
pub use twirl_sim as sim;
