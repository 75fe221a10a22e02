//! Sine and cosine for the servo's hot path, in single precision.
//!
//! Every sine and cosine of the core goes through [`sin_cos`], so the
//! implementation is chosen in one place. On a Cortex-M4F libm's
//! `sinf`/`cosf` compute in f64, which the single-precision FPU emulates in
//! software: about 1,250 instructions a call, most of a servo tick. This
//! version stays in f32 throughout:
//!
//! - Cody-Waite reduction by pi/2: `k = round(x * 2/pi)` and
//!   `y = ((x - k C1) - k C2) - k C3` with `C1 + C2 + C3 = pi/2` to 43 bits.
//!   `C1` and `C2` carry few enough significant bits that `k C1` and `k C2`
//!   are exact for `|k| < 2^13`, and `x - k C1` is exact (Sterbenz), so the
//!   reduced argument is within about an ulp of its true value for
//!   `|x| <= REDUCTION_LIMIT`.
//! - Cephes' `sinf`/`cosf` polynomials on `[-pi/4, pi/4]`.
//! - Beyond [`REDUCTION_LIMIT`] (1e4 rad) the reduction is no longer exact:
//!   fall back to `libm::sincosf` (correct for all finite input, slow on the
//!   M4F; the servo never sends such angles).
//!
//! Measured against f64 `libm::sin`/`libm::cos` of the same f32 input
//! (tests/trig_accuracy.rs): max abs error 9.2e-8 (1.5 ulp of 1) on
//! 2,000,001 points of [-10, 10] and on 2,000,001 points of [-1e4, 1e4],
//! 3.0e-8 next to multiples of pi/2; `libm::sincosf`, correctly rounded
//! through f64, gets 3.0e-8.
//!
//! ```
//! let (s, c) = twirl_core::trig::sin_cos(core::f32::consts::FRAC_PI_6);
//! assert!((s - 0.5).abs() < 1e-7 && (c - 0.866_025_4).abs() < 1e-7);
//! ```

/// Largest |x| (rad) reduced in f32; larger finite input goes to libm.
///
/// `|k| = round(|x| 2/pi) <= 6367` here, inside the `2^13` for which the
/// products `k C1` and `k C2` are exact.
pub const REDUCTION_LIMIT: f32 = 1.0e4;

/// Below 2^-12 sin x rounds to x and cos x to 1 in f32.
const TINY: f32 = 2.441_406_3e-4;

/// pi/2 in three parts: 8 significant bits, 11 bits, and the f32 rounding
/// of the rest. Their sum is within 1.8e-15 of pi/2.
const PIO2_1: f32 = 1.570_312_5;
const PIO2_2: f32 = 4.837_513e-4;
const PIO2_3: f32 = 7.549_79e-8;

/// Sine and cosine of `x` (radians), as `(sin, cos)`.
///
/// Accurate to 1.5 ulp of 1 (9.2e-8 absolute, measured) for every finite
/// `x`. Non-finite input gives `(NaN, NaN)`, as libm does: callers validate
/// their inputs before using angles.
#[inline]
pub fn sin_cos(x: f32) -> (f32, f32) {
    let ax = x.abs();
    if ax > REDUCTION_LIMIT || ax.is_nan() {
        // Infinities land here too: libm returns NaN for them.
        return libm::sincosf(x);
    }
    if ax < TINY {
        // Exact here, and keeps the sign of -0.
        return (x, 1.0);
    }
    // Round half away from zero; `as` truncates and |x 2/pi| < 2^13.
    let q = x * core::f32::consts::FRAC_2_PI;
    let k = (q + if q < 0.0 { -0.5 } else { 0.5 }) as i32;
    let kf = k as f32;
    let y = ((x - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3;
    let (s, c) = (sin_kernel(y), cos_kernel(y));
    match k & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// Cephes `sinf` polynomial, for |y| <= pi/4 (a little beyond is harmless).
#[inline]
fn sin_kernel(y: f32) -> f32 {
    let z = y * y;
    let p = (-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1;
    y + y * z * p
}

/// Cephes `cosf` polynomial, for |y| <= pi/4.
#[inline]
fn cos_kernel(y: f32) -> f32 {
    let z = y * y;
    let p = (2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2;
    1.0 - 0.5 * z + z * z * p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduction_products_are_exact_up_to_the_limit() {
        let k_max = (REDUCTION_LIMIT * core::f32::consts::FRAC_2_PI) as i32 + 1;
        for k in 0..=k_max {
            let kf = k as f32;
            assert_eq!(f64::from(kf * PIO2_1), f64::from(kf) * f64::from(PIO2_1));
            assert_eq!(f64::from(kf * PIO2_2), f64::from(kf) * f64::from(PIO2_2));
        }
    }

    #[test]
    fn three_parts_sum_to_half_pi() {
        let sum = f64::from(PIO2_1) + f64::from(PIO2_2) + f64::from(PIO2_3);
        assert!((sum - core::f64::consts::FRAC_PI_2).abs() < 2e-15);
    }
}
