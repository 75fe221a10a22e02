//! Vectors in the twirling plane (perpendicular to the bar's axis), with
//! rotations from dot and cross products: no trigonometric calls.

use nalgebra::{Rotation3, Vector3};

use super::error::GaitError;

/// The twirling plane: everything perpendicular to `axis` (unit, world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Plane {
    pub axis: Vector3<f32>,
}

/// A rotation about the plane's axis by its cosine and sine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Turn {
    pub cos: f32,
    pub sin: f32,
}

impl Plane {
    /// The plane of a frame whose polar axis is its z (world to frame
    /// rotation given).
    pub fn of(orientation: &Rotation3<f32>) -> Self {
        Self {
            axis: orientation.inverse_transform_vector(&Vector3::z()),
        }
    }

    /// `v` without its component along the axis.
    pub fn project(&self, v: &Vector3<f32>) -> Vector3<f32> {
        v - self.axis * self.axis.dot(v)
    }

    /// The unit direction of `v` in the plane.
    pub fn direction(
        &self,
        v: &Vector3<f32>,
        what: &'static str,
    ) -> Result<Vector3<f32>, GaitError> {
        let p = self.project(v);
        let n = p.norm();
        if n > 1e-9 && n.is_finite() {
            Ok(p / n)
        } else {
            Err(GaitError::Degenerate { what })
        }
    }

    /// `v` turned by +90 degrees about the axis.
    pub fn perpendicular(&self, v: &Vector3<f32>) -> Vector3<f32> {
        self.axis.cross(v)
    }

    /// The turn taking unit in-plane `from` to unit in-plane `to`.
    pub fn turn_between(&self, from: &Vector3<f32>, to: &Vector3<f32>) -> Turn {
        Turn {
            cos: from.dot(to),
            sin: self.axis.dot(&from.cross(to)),
        }
    }

    /// `v` turned by `turn` about the axis (its axial part kept).
    pub fn rotate(&self, v: &Vector3<f32>, turn: Turn) -> Vector3<f32> {
        let along = self.axis * self.axis.dot(v);
        let p = v - along;
        along + p * turn.cos + self.axis.cross(&p) * turn.sin
    }
}
