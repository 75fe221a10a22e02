//! Shared geometry and checks for the statics integration tests.
#![allow(dead_code)]

use nalgebra::Vector2;
use twirl_core::statics::{Contact, Face, FaceContact, GraspSolution};

/// Which face of a parallel-edged bar finger 3 shares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The top face, with finger 1 (the eq 10 case).
    WithFinger1,
    /// The bottom face, with finger 2 (the eq 12 case).
    WithFinger2,
}

/// A parallel-edged bar of `width` (m) and `length` (m) centred on x = 0:
/// bottom face y = 0 (inward normal +y), top face y = width (normal -y),
/// both in counterclockwise order.
pub struct Bar {
    pub width: f32,
    pub length: f32,
}

impl Bar {
    pub fn bottom(&self) -> Face {
        Face::new(
            Vector2::new(-self.length / 2.0, 0.0),
            Vector2::new(self.length / 2.0, 0.0),
        )
        .unwrap()
    }
    pub fn top(&self) -> Face {
        Face::new(
            Vector2::new(self.length / 2.0, self.width),
            Vector2::new(-self.length / 2.0, self.width),
        )
        .unwrap()
    }
    pub fn polygon(&self) -> [Vector2<f32>; 4] {
        let (h, w) = (self.length / 2.0, self.width);
        [
            Vector2::new(-h, 0.0),
            Vector2::new(h, 0.0),
            Vector2::new(h, w),
            Vector2::new(-h, w),
        ]
    }
    /// Finger 1 on top at x1, finger 2 below at x2, finger 3 at x3 on `side`.
    pub fn grasp(&self, x1: f32, x2: f32, x3: f32, side: Side, mu: f32) -> [FaceContact; 3] {
        let top = self.top();
        let bottom = self.bottom();
        let f3_face = if side == Side::WithFinger1 {
            top
        } else {
            bottom
        };
        let y3 = if side == Side::WithFinger1 {
            self.width
        } else {
            0.0
        };
        [
            top.contact(Vector2::new(x1, self.width), mu, 1e-6).unwrap(),
            bottom.contact(Vector2::new(x2, 0.0), mu, 1e-6).unwrap(),
            f3_face.contact(Vector2::new(x3, y3), mu, 1e-6).unwrap(),
        ]
    }
}

/// Finger 3's force from its normal and tangential components at its contact.
pub fn force_at(contact: &Contact, normal: f32, tangential: f32) -> Vector2<f32> {
    normal * contact.normal() + tangential * contact.tangent()
}

/// The plain contacts of a face grasp.
pub fn contacts(grasp: &[FaceContact; 3]) -> [Contact; 3] {
    grasp.map(|g| *g.contact())
}

/// Relative force and moment residuals of a solution, in f64: |sum F| over
/// sum |F_i|, and |sum r x F| about `point` over sum |r_i| |F_i| (r from the
/// contacts' centroid, so the scale does not depend on the frame).
pub fn residuals(contacts: &[Contact; 3], s: &GraspSolution, point: Vector2<f32>) -> (f64, f64) {
    let p = |v: Vector2<f32>| (f64::from(v.x), f64::from(v.y));
    let centroid = contacts.iter().fold((0.0, 0.0), |acc, c| {
        let (x, y) = p(c.position());
        (acc.0 + x / 3.0, acc.1 + y / 3.0)
    });
    let (px, py) = p(point);
    let (mut fx, mut fy, mut m, mut f_scale, mut m_scale) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (c, f) in contacts.iter().zip(&s.fingers) {
        let (x, y) = p(c.position());
        let (gx, gy) = p(f.force);
        fx += gx;
        fy += gy;
        m += (x - px) * gy - (y - py) * gx;
        let mag = gx.hypot(gy);
        f_scale += mag;
        m_scale += (x - centroid.0).hypot(y - centroid.1) * mag;
    }
    let f_scale = f_scale.max(1e-30);
    let m_scale = (m_scale + f_scale * ((px - centroid.0).hypot(py - centroid.1))).max(1e-30);
    (fx.hypot(fy) / f_scale, m.abs() / m_scale)
}
