//! The one boundary between twirl-core's nalgebra types and rapier's glam
//! types. Nothing else in the crate converts between them.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rapier3d::math::{Rotation, Vector};

/// nalgebra vector to rapier (glam) vector.
#[inline]
pub fn to_glam(v: &Vector3<f32>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// rapier (glam) vector to nalgebra vector.
#[inline]
pub fn to_na(v: Vector) -> Vector3<f32> {
    Vector3::new(v.x, v.y, v.z)
}

/// nalgebra rotation matrix to rapier (glam) quaternion.
pub fn rotation_to_glam(r: &Rotation3<f32>) -> Rotation {
    let q = UnitQuaternion::from_rotation_matrix(r);
    Rotation::from_xyzw(q.i, q.j, q.k, q.w).normalize()
}

/// rapier (glam) quaternion to nalgebra rotation matrix.
pub fn rotation_to_na(r: Rotation) -> Rotation3<f32> {
    let m = Matrix3::from_columns(&[
        to_na(r * Vector::X),
        to_na(r * Vector::Y),
        to_na(r * Vector::Z),
    ]);
    Rotation3::from_matrix_unchecked(m)
}

/// A `[x, y, z]` array to a rapier vector.
#[inline]
pub fn array_to_glam(a: [f32; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn rotations_and_vectors_round_trip(
            ax in -1.0f32..1.0, ay in -1.0f32..1.0, az in -1.0f32..1.0, angle in -3.1f32..3.1,
            vx in -1.0f32..1.0, vy in -1.0f32..1.0, vz in -1.0f32..1.0,
        ) {
            let axis = Vector3::new(ax, ay, az);
            prop_assume!(axis.norm() > 0.1);
            let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
            let v = Vector3::new(vx, vy, vz);
            let g = rotation_to_glam(&r);
            // Both libraries rotate the vector the same way.
            prop_assert!((to_na(g * to_glam(&v)) - r * v).norm() < 1e-5);
            prop_assert!((rotation_to_na(g).matrix() - r.matrix()).amax() < 1e-5);
        }
    }
}
