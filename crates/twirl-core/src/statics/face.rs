//! Faces of the polygonal cross-section, and contacts that know where their
//! face ends.
//!
//! A face is an edge of the object's boundary traversed counterclockwise,
//! so the interior lies on its left: its inward normal is the edge direction
//! rotated +90 degrees, and the contact tangent `t` (the normal rotated +90
//! degrees) points from the face's end back to its start.

use nalgebra::Vector2;

use super::planar::{cross, length, perp};
use super::{Contact, StaticsError};
use crate::finite::all_finite;

/// The least face length (m).
pub const MIN_FACE_LENGTH: f32 = 1e-6;

/// A straight face from `start` to `end` (m), interior on its left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Face {
    start: Vector2<f32>,
    end: Vector2<f32>,
}

impl Face {
    /// The face from `start` to `end`, in counterclockwise order around the object.
    ///
    /// # Errors
    /// [`StaticsError::FaceNotFinite`], [`StaticsError::FaceTooShort`], and
    /// [`StaticsError::Overflow`] when the face's length overflows f32.
    pub fn new(start: Vector2<f32>, end: Vector2<f32>) -> Result<Self, StaticsError> {
        for p in [start, end] {
            if !all_finite(&p) {
                return Err(StaticsError::FaceNotFinite { point: [p.x, p.y] });
            }
        }
        let len = length(end - start);
        if len == f32::INFINITY {
            return Err(StaticsError::Overflow);
        }
        if !(len >= MIN_FACE_LENGTH) {
            return Err(StaticsError::FaceTooShort { length: len });
        }
        Ok(Self { start, end })
    }

    /// The face's first end (m).
    pub fn start(&self) -> Vector2<f32> {
        self.start
    }

    /// The face's second end (m).
    pub fn end(&self) -> Vector2<f32> {
        self.end
    }

    /// Its length (m).
    pub fn length(&self) -> f32 {
        length(self.end - self.start)
    }

    /// The unit inward normal: the edge direction rotated +90 degrees.
    pub fn inward_normal(&self) -> Vector2<f32> {
        perp((self.end - self.start) / self.length())
    }

    /// The distance (m) from `point` to the face segment; infinite when
    /// `point` is not finite or too far for f32.
    pub fn distance_to(&self, point: Vector2<f32>) -> f32 {
        match self.closest_point(point) {
            Some(closest) => length(point - closest),
            None => f32::INFINITY,
        }
    }

    /// The point of the segment nearest to `point`, `None` when `point` is
    /// not finite or its offset from the face's start overflows f32.
    fn closest_point(&self, point: Vector2<f32>) -> Option<Vector2<f32>> {
        let offset = point - self.start;
        if !all_finite(&offset) {
            return None;
        }
        // The length is finite and >= MIN_FACE_LENGTH (checked in `new`):
        // the unit direction avoids squaring the edge, which could overflow.
        let len = self.length();
        let direction = (self.end - self.start) / len;
        Some(self.start + offset.dot(&direction).clamp(0.0, len) * direction)
    }

    /// A contact with friction `mu` at `point`, which must lie within
    /// `tolerance` (m) of the face; it is projected onto the face.
    ///
    /// # Errors
    /// [`StaticsError::PositionNotFinite`], [`StaticsError::ContactOffFace`],
    /// and the friction errors of [`Contact::new`].
    pub fn contact(
        &self,
        point: Vector2<f32>,
        mu: f32,
        tolerance: f32,
    ) -> Result<FaceContact, StaticsError> {
        if !all_finite(&point) {
            return Err(StaticsError::PositionNotFinite {
                position: [point.x, point.y],
            });
        }
        let closest = self.closest_point(point);
        let distance = closest.map_or(f32::INFINITY, |c| length(point - c));
        let (Some(closest), true) = (closest, distance <= tolerance) else {
            return Err(StaticsError::ContactOffFace {
                point: [point.x, point.y],
                distance,
            });
        };
        let contact = Contact::new(closest, self.inward_normal(), mu)?;
        Ok(FaceContact {
            contact,
            face: *self,
        })
    }
}

/// A contact together with the face it lies on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceContact {
    contact: Contact,
    face: Face,
}

impl FaceContact {
    /// A contact with friction `mu` at `point` on the face of the convex,
    /// counterclockwise, simple polygon `vertices` (m) nearest to it; `point` must
    /// lie within `tolerance` (m) of that face.
    ///
    /// # Errors
    /// [`StaticsError::PolygonInvalid`] for fewer than 3 vertices, a
    /// non-finite vertex or a clockwise or degenerate polygon, and the
    /// errors of [`Face::new`] and [`Face::contact`].
    pub fn on_polygon(
        vertices: &[Vector2<f32>],
        point: Vector2<f32>,
        mu: f32,
        tolerance: f32,
    ) -> Result<Self, StaticsError> {
        let area = signed_area(vertices);
        if vertices.len() < 3 || !(area > 0.0) || !vertices.iter().all(all_finite) {
            return Err(StaticsError::PolygonInvalid {
                vertices: vertices.len(),
                area,
            });
        }
        let mut nearest: Option<(f32, Face)> = None;
        let count = vertices.len();
        for (i, &start) in vertices.iter().enumerate() {
            let Some(&end) = vertices.get((i + 1) % count) else {
                continue;
            };
            let face = Face::new(start, end)?;
            let distance = face.distance_to(point);
            if nearest.is_none_or(|(best, _)| distance < best) {
                nearest = Some((distance, face));
            }
        }
        match nearest {
            Some((_, face)) => face.contact(point, mu, tolerance),
            None => Err(StaticsError::PolygonInvalid {
                vertices: vertices.len(),
                area,
            }),
        }
    }

    /// The point contact.
    pub fn contact(&self) -> &Contact {
        &self.contact
    }

    /// The face it lies on.
    pub fn face(&self) -> &Face {
        &self.face
    }
}

/// The shoelace area (m^2), positive for counterclockwise vertices.
fn signed_area(vertices: &[Vector2<f32>]) -> f32 {
    let n = vertices.len();
    let mut twice = 0.0;
    for (i, &a) in vertices.iter().enumerate() {
        if let Some(&b) = vertices.get((i + 1) % n.max(1)) {
            twice += cross(a, b);
        }
    }
    0.5 * twice
}
