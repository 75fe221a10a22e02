//! The one boundary between twirl-core's nalgebra types and rapier's glam
//! types, for both engines. Nothing else in the crate converts between
//! them.
//!
//! The planar engine's world is the twirling plane (z = 0 in rapier2d):
//! a vector keeps its x and y, a rotation is its angle about +z.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// rapier3d's types.
pub mod spatial {
    use super::*;
    use rapier3d::math::{Pose, Rotation, Vector};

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

    /// rapier (glam) pose to nalgebra isometry.
    pub fn pose_to_na(pose: &Pose) -> Isometry3<f32> {
        let q = pose.rotation;
        Isometry3::from_parts(
            Translation3::from(to_na(pose.translation)),
            UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
        )
    }
}

/// rapier2d's types: the twirling plane.
pub mod planar {
    use super::*;
    use rapier2d::math::{Pose, Vector};

    /// The in-plane part (x, y) of a nalgebra vector.
    #[inline]
    pub fn to_glam(v: &Vector3<f32>) -> Vector {
        Vector::new(v.x, v.y)
    }

    /// A plane vector to a nalgebra vector at height `z`.
    #[inline]
    pub fn to_na(v: Vector, z: f32) -> Vector3<f32> {
        Vector3::new(v.x, v.y, z)
    }

    /// The angle about +z of a rotation about the z axis, rad; `None` for
    /// a rotation that tilts z (it has no planar counterpart).
    pub fn rotation_angle(r: &Rotation3<f32>) -> Option<f32> {
        let m = r.matrix();
        let tilt = m[(2, 0)].abs() + m[(2, 1)].abs() + m[(0, 2)].abs() + m[(1, 2)].abs();
        (tilt < 1e-5).then(|| m[(1, 0)].atan2(m[(0, 0)]))
    }

    /// The rotation by `angle` rad about +z.
    pub fn rotation_to_na(angle: f32) -> Rotation3<f32> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), angle)
    }

    /// A plane pose to a nalgebra isometry at height `z`.
    pub fn pose_to_na(pose: &Pose, z: f32) -> Isometry3<f32> {
        Isometry3::from_parts(
            Translation3::from(to_na(pose.translation, z)),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), pose.rotation.angle()),
        )
    }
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
            use spatial::*;
            let axis = Vector3::new(ax, ay, az);
            prop_assume!(axis.norm() > 0.1);
            let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
            let v = Vector3::new(vx, vy, vz);
            let g = rotation_to_glam(&r);
            // Both libraries rotate the vector the same way.
            prop_assert!((to_na(g * to_glam(&v)) - r * v).norm() < 1e-5);
            prop_assert!((rotation_to_na(g).matrix() - r.matrix()).amax() < 1e-5);
        }

        #[test]
        fn plane_rotations_round_trip_and_rotate_alike(
            angle in -3.1f32..3.1, vx in -1.0f32..1.0, vy in -1.0f32..1.0,
        ) {
            use planar::*;
            let r = rotation_to_na(angle);
            prop_assert!((rotation_angle(&r).unwrap() - angle).abs() < 1e-5);
            let v = Vector3::new(vx, vy, 0.0);
            let g = rapier2d::math::Rotation::new(angle);
            prop_assert!((to_na(g * to_glam(&v), 0.0) - r * v).norm() < 1e-5);
        }
    }

    #[test]
    fn a_tilting_rotation_has_no_plane_angle() {
        let tilt = Rotation3::from_axis_angle(&Vector3::x_axis(), 0.1);
        assert_eq!(planar::rotation_angle(&tilt), None);
    }
}
