#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod bar_section;
pub mod config;
pub mod config_error;
pub mod hand_setup;
pub mod rng;

pub use bar_section::{BarSection, BarShape};
pub use config::{
    BarConfig, ContactPlacement, HandConfig, HandLayoutKind, Mode, PhysicsConfig, SimConfig,
};
pub use config_error::ConfigError;
pub use hand_setup::{Elbow, HandSetup};
