//! The fixed-rate multi-rate scheduler.
