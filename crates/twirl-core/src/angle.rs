//! Angle helpers shared by the statics and the spherical servo.
//!
//! ```
//! use core::f32::consts::PI;
//! use twirl_core::angle::wrap_angle;
//! // The spherical servo's theta error takes the short way round.
//! assert!((wrap_angle(3.0 - (-3.0)) - (6.0 - 2.0 * PI)).abs() < 1e-6);
//! assert_eq!(wrap_angle(-PI), PI);
//! ```

use core::f32::consts::{PI, TAU};

/// Wraps an angle in radians into (-pi, pi].
///
/// Non-finite input is returned unchanged (NaN stays NaN): callers check
/// finiteness of their inputs and return an error before wrapping.
pub fn wrap_angle(angle: f32) -> f32 {
    if !angle.is_finite() {
        return angle;
    }
    let mut a = libm::remainderf(angle, TAU);
    if a <= -PI {
        a += TAU;
    } else if a > PI {
        a -= TAU;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_into_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-5);
        assert!((wrap_angle(0.5 + TAU) - 0.5).abs() < 1e-5);
        assert!((wrap_angle(-0.5 - 2.0 * TAU) + 0.5).abs() < 1e-5);
        assert!(wrap_angle(f32::NAN).is_nan());
    }
}
