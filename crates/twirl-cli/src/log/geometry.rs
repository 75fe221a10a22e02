//! Rotations for drawing, proof against degenerate input: a zero or non-finite quaternion
//! or direction draws as the identity rather than producing NaN.

use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};

/// The bar's orientation `[x, y, z, w]` as a unit quaternion, identity if degenerate.
pub fn orientation(xyzw: [f64; 4]) -> UnitQuaternion<f64> {
    let [x, y, z, w] = xyzw;
    let q = Quaternion::new(w, x, y, z);
    let norm = q.norm();
    if norm.is_finite() && norm > 1e-12 {
        UnitQuaternion::new_unchecked(q / norm)
    } else {
        UnitQuaternion::identity()
    }
}

/// `v` as a vector, zeros for non-finite components.
pub fn vector(v: [f64; 3]) -> Vector3<f64> {
    Vector3::from(v.map(|c| if c.is_finite() { c } else { 0.0 }))
}

/// The unit direction of `v`, `None` if it is zero or not finite.
pub fn direction(v: Vector3<f64>) -> Option<Unit<Vector3<f64>>> {
    let norm = v.norm();
    (norm.is_finite() && norm > 1e-12).then(|| Unit::new_unchecked(v / norm))
}

/// The rotation taking `from` onto the direction of `to` (identity if `to` is degenerate;
/// a half turn about an axis perpendicular to `from` if `to` opposes it).
pub fn rotation_onto(from: Unit<Vector3<f64>>, to: Vector3<f64>) -> UnitQuaternion<f64> {
    let Some(to) = direction(to) else {
        return UnitQuaternion::identity();
    };
    UnitQuaternion::rotation_between_axis(&from, &to).unwrap_or_else(|| {
        let perpendicular = if from.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let axis = direction(from.cross(&perpendicular)).unwrap_or(Vector3::z_axis());
        UnitQuaternion::from_axis_angle(&axis, std::f64::consts::PI)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_zero_quaternion_is_the_identity() {
        assert_eq!(orientation([0.0; 4]), UnitQuaternion::identity());
        assert_eq!(
            orientation([f64::NAN, 0.0, 0.0, 1.0]),
            UnitQuaternion::identity()
        );
    }

    #[test]
    fn an_unnormalised_quaternion_is_normalised() {
        let q = orientation([0.0, 0.0, 2.0, 2.0]);
        let turned = q * Vector3::x();
        assert!((turned - Vector3::y()).norm() < 1e-12, "{turned}");
    }

    #[test]
    fn rotation_onto_reaches_every_direction_including_the_opposite() {
        for to in [
            Vector3::new(0.0, 0.0, -3.0),
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(-1.0, 0.0, 0.0),
        ] {
            let q = rotation_onto(Vector3::z_axis(), to);
            let got = q * Vector3::z();
            assert!((got - to.normalize()).norm() < 1e-9, "{to} -> {got}");
        }
        let q = rotation_onto(Vector3::x_axis(), Vector3::new(-2.0, 0.0, 0.0));
        assert!((q * Vector3::x() + Vector3::x()).norm() < 1e-9);
    }

    #[test]
    fn rotation_onto_a_degenerate_direction_is_the_identity() {
        assert_eq!(
            rotation_onto(Vector3::z_axis(), Vector3::zeros()),
            UnitQuaternion::identity()
        );
        assert_eq!(
            rotation_onto(Vector3::z_axis(), Vector3::new(f64::NAN, 0.0, 1.0)),
            UnitQuaternion::identity()
        );
    }
}
