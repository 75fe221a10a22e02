#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

// Tests use std's collections and formatting; the library itself stays core-only.
#[cfg(test)]
extern crate std;

pub mod force_servo;
pub mod gait;
pub mod pose_estimate;
#[cfg(feature = "std")]
pub mod runner;
pub mod scheduler;
pub mod tendon;
