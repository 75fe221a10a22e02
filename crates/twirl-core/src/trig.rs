//! Sine, cosine and atan2 for the servo's hot path, in single precision.
//!
//! Every sine and cosine of the core goes through [`sin_cos`] (or, for
//! arguments the caller has bounded, [`sin_cos_bounded`]), so the
//! implementation is chosen in one place; [`atan2`] is the servo tick's. On a Cortex-M4F libm's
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
    reduced(x, k as f32, k as u32)
}

/// 1.5 2^23: adding it to |q| < 2^22 rounds q to an integer (half to even)
/// in the low bits of the sum's significand.
const ROUNDER: f32 = 12_582_912.0;

/// [`sin_cos`] for `|x| <= REDUCTION_LIMIT`, without the checks: the servo
/// tick bounds all its joint angles in one pass instead of once a call.
///
/// The same reduction and polynomials as [`sin_cos`], and the same value,
/// but for two cases where both are as accurate: the sine of -0 is +0, and
/// where `x 2/pi` falls halfway between integers it rounds to even (by
/// adding `ROUNDER`, three instructions against eight), not away from
/// zero. Outside the range the result is wrong, and for NaN or infinite `x`
/// it is NaN.
#[inline(always)]
pub fn sin_cos_bounded(x: f32) -> (f32, f32) {
    let rounded = x * core::f32::consts::FRAC_2_PI + ROUNDER;
    reduced(x, rounded - ROUNDER, rounded.to_bits())
}

/// `(sin x, cos x)` given `kf`, the multiple of pi/2 nearest `x` (an
/// integer), and `quadrant`, whose low two bits are `kf`'s.
#[inline(always)]
fn reduced(x: f32, kf: f32, quadrant: u32) -> (f32, f32) {
    let y = ((x - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3;
    let (s, c) = (sin_kernel(y), cos_kernel(y));
    match quadrant & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// pi/4 in two parts: 20 significant bits (so `n PIO4_HI` is exact for
/// n <= 4) and the f32 rounding of the rest; their sum is within 2.6e-14
/// of pi/4.
const PIO4_HI: f32 = 0.785_397_5;
const PIO4_LO: f32 = 6.337_954e-7;

/// atan2(y, x) in radians, in [-pi, pi], as `libm::atan2f` defines it
/// (the angle of the point (x, y); signed zeros and infinities included).
///
/// f32 throughout: the ratio `t = min(|x|, |y|) / max(|x|, |y|)` in [0, 1],
/// a minimax polynomial for atan on [0, 1] (`t + t z P(z)`, `z = t^2`, P of
/// degree 8, fitted for this crate: 6.5e-8 rad in f32), then the octant as
/// `n pi/4 +- atan(t)` with n pi/4 in two parts, so the only rounding of
/// size is the final sum's. Within 2.2e-7 rad (measured 2.0e-7) of the f64
/// atan2 of the same input (tests/trig_accuracy.rs). Zeros, infinities and NaN go to
/// `libm::atan2f`.
#[inline]
pub fn atan2(y: f32, x: f32) -> f32 {
    let den = x.abs().max(y.abs());
    // Fails for den = 0 (both zero), den infinite and NaN; y = +-0 goes to
    // libm too, for the sign of its +-0 and +-pi.
    if !(den > 0.0 && den <= f32::MAX) || y == 0.0 {
        return libm::atan2f(y, x);
    }
    atan2_finite(y, x)
}

/// [`atan2`] for finite `x` and `y`, not both zero, without the checks
/// (the spherical servo's tick, which has ruled those out already). Signs
/// by comparison, not by sign bit: for y = -0 it gives +0 or +pi where
/// libm gives -0 or -pi (the same angle).
#[inline(always)]
pub(crate) fn atan2_finite(y: f32, x: f32) -> f32 {
    let a = angle_of_upper(y.abs(), x);
    if y < 0.0 { -a } else { a }
}

/// [`atan2_finite`] for `y >= +0` (the upper half plane, where the result
/// is in [0, pi]): the polar angle's case, which needs no final sign.
#[inline(always)]
pub(crate) fn atan2_upper(y: f32, x: f32) -> f32 {
    angle_of_upper(y, x)
}

/// The angle of `(x, ay)` for `ay >= +0`, in [0, pi].
///
/// `n pi/4 + atan(t)` with `t` in [-1, 1]: `t = ay / x` (n = 0, or 4 for
/// x < 0) off the steep octants, `t = -x / ay` (n = 2) on them. The signs
/// ride in the ratio, as atan's polynomial is odd (negating t negates it
/// exactly), so no branch negates the result: the same value, bit for bit,
/// as `n pi/4 +- atan(|t|)`.
#[inline(always)]
fn angle_of_upper(ay: f32, x: f32) -> f32 {
    let steep = ay > x.abs();
    let (num, den) = if steep { (-x, ay) } else { (ay, x) };
    let t = num / den;
    let z = t * t;
    let p = (((((((1.602_295e-3 * -z + 1.002_499_6e-2) * z - 2.944_527_4e-2) * z
        + 5.612_604e-2)
        * z
        - 8.289_678_4e-2)
        * z
        + 1.091_024_9e-1)
        * z
        - 1.425_545_7e-1)
        * z
        + 1.999_761_9e-1)
        * z
        - 3.333_326_3e-1;
    let atan_t = t + t * (z * p);
    // pi/2 on the steep octants, pi left of them (x = -0 only with y
    // nonzero: steep).
    let n = if steep {
        2.0
    } else if x < 0.0 {
        4.0
    } else {
        0.0
    };
    n * PIO4_HI + (atan_t + n * PIO4_LO)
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
