#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod angle;
pub mod contact;
pub mod finger;
pub mod finite;
#[cfg(feature = "proptest")]
pub mod proptest_strategies;
pub mod spherical;
pub mod statics;
pub mod trig;
