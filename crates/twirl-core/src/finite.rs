//! The finite-number checks every validating function of twirl shares: one
//! place that says "NaN or infinite" and names the field.
//!
//! Each error enum of the crates that has a `NotFinite { field, value }`
//! variant converts from [`NotFinite`], so a check is one line with `?`:
//!
//! ```
//! use nalgebra::Vector3;
//! use twirl_core::finite::{NotFinite, check_vector};
//! use twirl_core::spherical::SphericalError;
//!
//! fn speed(v: &Vector3<f32>) -> Result<f32, SphericalError> {
//!     check_vector(v, ["v.x", "v.y", "v.z"])?;
//!     Ok(v.norm())
//! }
//! assert_eq!(
//!     speed(&Vector3::new(1.0, f32::NAN, 0.0)).unwrap_err().to_string(),
//!     "v.y must be finite, got NaN"
//! );
//! # let _ = NotFinite { field: "", value: 0.0 };
//! ```

use core::fmt;

use nalgebra::SVector;

/// An input that is NaN or infinite: which one, and its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotFinite {
    /// The input's name as the caller wrote it (`"fingertip.x"`).
    pub field: &'static str,
    /// Its value.
    pub value: f32,
}

impl fmt::Display for NotFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} must be finite, got {}", self.field, self.value)
    }
}

impl core::error::Error for NotFinite {}

/// Implements `From<NotFinite>` for error enums with a
/// `NotFinite { field, value }` variant, so that the checks below work with
/// `?`.
macro_rules! from_not_finite {
    ($($error:ty),+) => {$(
        impl From<$crate::finite::NotFinite> for $error {
            fn from($crate::finite::NotFinite { field, value }: $crate::finite::NotFinite) -> Self {
                Self::NotFinite { field, value }
            }
        }
    )+};
}
pub(crate) use from_not_finite;

/// The message of an input outside its range, naming it and its value:
/// the `OutOfRange` arm of every [`input_error_enum`]'s `Display`.
pub(crate) fn write_out_of_range(
    f: &mut fmt::Formatter<'_>,
    field: &'static str,
    value: f32,
) -> fmt::Result {
    write!(f, "{field} is out of its range, got {value}")
}

/// Declares an input error enum whose first two variants are the shared
/// `NotFinite { field, value }` and `OutOfRange { field, value }`, each
/// documented with the caller's examples of `field`, and implements
/// `From<NotFinite>` for it. The caller writes the other variants and the
/// `Display`, whose two shared arms show [`NotFinite`] and
/// [`write_out_of_range`].
macro_rules! input_error_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            not_finite: $not_finite:literal,
            out_of_range: $out_of_range:literal,
            $($variants:tt)*
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            #[doc = concat!("An input is NaN or infinite (", $not_finite, ").")]
            NotFinite {
                /// The offending input.
                field: &'static str,
                /// Its value.
                value: f32,
            },
            #[doc = concat!("An input is outside its range (", $out_of_range, ").")]
            OutOfRange {
                /// The offending input.
                field: &'static str,
                /// Its value.
                value: f32,
            },
            $($variants)*
        }

        $crate::finite::from_not_finite!($name);
    };
}
pub(crate) use input_error_enum;

/// `Ok` if every value is finite, else the first that is not, named.
#[inline]
pub fn check_values<const N: usize>(fields: [(&'static str, f32); N]) -> Result<(), NotFinite> {
    match fields.into_iter().find(|(_, value)| !value.is_finite()) {
        Some((field, value)) => Err(NotFinite { field, value }),
        None => Ok(()),
    }
}

/// `Ok` if every component of `v` is finite, else the first that is not,
/// named from `names` (`["tip.x", "tip.y", "tip.z"]`).
#[inline]
pub fn check_vector<const N: usize>(
    v: &SVector<f32, N>,
    names: [&'static str; N],
) -> Result<(), NotFinite> {
    match v.iter().zip(names).find(|(value, _)| !value.is_finite()) {
        Some((&value, field)) => Err(NotFinite { field, value }),
        None => Ok(()),
    }
}

/// `Ok` if every entry (of a matrix, a rotation, ...) is finite, else the
/// first that is not, under the one name `field`.
#[inline]
pub fn check_entries<'a>(
    field: &'static str,
    values: impl IntoIterator<Item = &'a f32>,
) -> Result<(), NotFinite> {
    match values.into_iter().find(|value| !value.is_finite()) {
        Some(&value) => Err(NotFinite { field, value }),
        None => Ok(()),
    }
}

/// Whether every value is finite: for results, whose overflow each caller
/// reports in its own terms.
#[inline]
pub fn all_finite<'a>(values: impl IntoIterator<Item = &'a f32>) -> bool {
    // No early exit: the servo tick's checks are of a few fixed-size
    // vectors, for which a branch-free loop is cheapest.
    values
        .into_iter()
        .fold(true, |finite, value| finite & value.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn names_the_first_offender() {
        assert_eq!(check_values([("a", 1.0), ("b", 2.0)]), Ok(()));
        let e = check_values([("a", 1.0), ("b", f32::INFINITY), ("c", f32::NAN)]).unwrap_err();
        assert_eq!((e.field, e.value), ("b", f32::INFINITY));
        let e = check_vector(&Vector2::new(f32::NEG_INFINITY, 0.0), ["v.x", "v.y"]).unwrap_err();
        assert_eq!((e.field, e.value), ("v.x", f32::NEG_INFINITY));
        let e = check_entries("m", Matrix2::new(0.0, 1.0, f32::NAN, 2.0).iter()).unwrap_err();
        assert_eq!(e.field, "m");
        assert!(e.value.is_nan());
        assert!(all_finite(&[0.0, -f32::MAX, f32::MIN_POSITIVE]));
        assert!(!all_finite(&[0.0, f32::NAN]));
    }
}
