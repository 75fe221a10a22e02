//! Planar vector helpers shared by the statics (z is out of the plane).

use nalgebra::Vector2;

use crate::trig::sin_cos;

/// `v` rotated by +90 degrees: the tangent `t` of an inward normal `n`.
#[inline]
pub(crate) fn perp(v: Vector2<f32>) -> Vector2<f32> {
    Vector2::new(-v.y, v.x)
}

/// The z component of `a x b` (a moment when `a` is a lever arm, `b` a force).
#[inline]
pub(crate) fn cross(a: Vector2<f32>, b: Vector2<f32>) -> f32 {
    a.x * b.y - a.y * b.x
}

/// `v` rotated by `angle` radians, counterclockwise positive.
#[inline]
pub(crate) fn rotate(v: Vector2<f32>, angle: f32) -> Vector2<f32> {
    let (s, c) = sin_cos(angle);
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Euclidean length, overflow-safe.
#[inline]
pub(crate) fn length(v: Vector2<f32>) -> f32 {
    libm::hypotf(v.x, v.y)
}

/// The signed angle (radians, in (-pi, pi]) that turns `from` onto `to`.
#[inline]
pub(crate) fn angle_between(from: Vector2<f32>, to: Vector2<f32>) -> f32 {
    libm::atan2f(cross(from, to), from.dot(&to))
}
