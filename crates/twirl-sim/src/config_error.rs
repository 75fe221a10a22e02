//! The one error a configuration can fail with: the field, its value, and
//! what was wrong.

use std::fmt;

/// A configuration that cannot be simulated.
///
/// Displays as `field = value: reason`, e.g. `bar.mass_kg = -1: must be > 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    /// Path of the offending field, as written in a configuration file
    /// (`hand.friction[1]`).
    pub field: String,
    /// The value found, formatted.
    pub value: String,
    /// What the value must satisfy, or why it cannot be used.
    pub reason: String,
}

impl ConfigError {
    /// An error for `field` holding `value`.
    pub fn new(
        field: impl Into<String>,
        value: impl fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.reason)
    }
}

impl std::error::Error for ConfigError {}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &str, value: f32) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(field, value, "must be finite and > 0"))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(field: &str, value: f32) -> Result<(), ConfigError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(field, value, "must be finite and >= 0"))
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &str, value: f32) -> Result<(), ConfigError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::new(field, value, "must be finite"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_field_and_value() {
        let e = positive("bar.mass_kg", -1.0).unwrap_err();
        assert_eq!(e.to_string(), "bar.mass_kg = -1: must be finite and > 0");
        assert!(positive("x", f32::NAN).is_err());
        assert!(positive("x", 0.0).is_err());
        assert!(non_negative("x", 0.0).is_ok());
        assert!(non_negative("x", -1e-9).is_err());
        assert!(finite("x", f32::INFINITY).is_err());
    }
}
