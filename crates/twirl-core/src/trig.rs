//! Sine and cosine for the servo's hot path.
//!
//! Every trigonometric call of the core goes through here, so that the
//! implementation can be chosen in one place for the target (on a
//! Cortex-M4F libm's `sinf`/`cosf` compute in software f64).

/// Sine and cosine of `x` (radians), as `(sin, cos)`.
#[inline]
pub fn sin_cos(x: f32) -> (f32, f32) {
    libm::sincosf(x)
}
