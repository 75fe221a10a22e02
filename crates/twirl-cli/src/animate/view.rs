//! What the cross-section view draws of one frame, in the world's x-y plane.
//!
//! The view looks down world z, which is the bar's axis in planar runs; in 3D runs it is
//! the projection onto that plane. Force arrows end at the contact point and have
//! [`FORCE_ARROW_M_PER_N`] of length a newton; a friction cone has its apex at the contact
//! point and opens away from the bar, [`FRICTION_CONE_HEIGHT_M`] long, so the arrow lies
//! inside it exactly when the force is inside the cone (as in the 3D scene).

use nalgebra::{Rotation2, Vector2};

use crate::log::geometry::{orientation, vector};
use crate::log::scene::{FORCE_ARROW_M_PER_N, FRICTION_CONE_HEIGHT_M};
use crate::log::{ContactFrame, FingerFrame, LogFrame};

/// A point of the view, m.
pub(crate) type Point = [f64; 2];

/// One frame's drawing.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FrameView {
    /// The bar's cross-section in the world.
    pub bar: Vec<Point>,
    /// The bar's centre, where its orientation mark starts (the mark ends at the first
    /// vertex, so the turning shows although the polygon looks alike every face).
    pub centre: Point,
    /// One entry a finger.
    pub fingers: Vec<FingerView>,
    /// The gait label.
    pub label: String,
}

/// One finger's drawing.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FingerView {
    /// The chain of link ends, base first.
    pub chain: Vec<Point>,
    /// Link width, m.
    pub link_width_m: f64,
    /// Fingertip centre.
    pub tip: Point,
    /// Fingertip radius, m.
    pub tip_radius_m: f64,
    /// The contact, if any.
    pub contact: Option<ContactView>,
}

/// One contact's drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ContactView {
    /// The contact point: the arrow's head and the cone's apex.
    pub point: Point,
    /// The arrow's tail.
    pub tail: Point,
    /// The cone's two far corners.
    pub cone: [Point; 2],
    /// Whether the contact slides.
    pub slipping: bool,
}

fn finite(x: f64) -> f64 {
    if x.is_finite() { x } else { 0.0 }
}

fn xy(p: [f64; 3]) -> Point {
    [finite(p[0]), finite(p[1])]
}

impl FrameView {
    /// The drawing of `frame`.
    pub(crate) fn of(frame: &LogFrame) -> Self {
        let rotation = orientation(frame.bar.orientation_xyzw);
        let centre = vector(frame.bar.position_m);
        let bar = frame
            .bar
            .cross_section_m
            .iter()
            .map(|v| {
                let p = centre + rotation * nalgebra::Vector3::new(finite(v[0]), finite(v[1]), 0.0);
                [p.x, p.y]
            })
            .collect();
        let label = format!(
            "{}, regrasps: {}",
            frame.gait.phase_name, frame.gait.regrasps
        );
        Self {
            bar,
            centre: [centre.x, centre.y],
            fingers: frame.fingers.iter().map(FingerView::of).collect(),
            label,
        }
    }

    /// Every point drawn, for the view's bounds.
    pub(crate) fn points(&self) -> impl Iterator<Item = Point> + '_ {
        self.bar
            .iter()
            .copied()
            .chain([self.centre])
            .chain(self.fingers.iter().flat_map(|f| {
                let r = f.tip_radius_m.max(f.link_width_m / 2.0);
                let [x, y] = f.tip;
                f.chain
                    .iter()
                    .copied()
                    .chain([[x - r, y - r], [x + r, y + r]])
                    .chain(
                        f.contact
                            .iter()
                            .flat_map(|c| [c.point, c.tail, c.cone[0], c.cone[1]]),
                    )
            }))
    }
}

impl FingerView {
    fn of(finger: &FingerFrame) -> Self {
        let mut chain: Vec<Point> = finger
            .links
            .first()
            .map(|l| xy(l.start_m))
            .into_iter()
            .collect();
        chain.extend(finger.links.iter().map(|l| xy(l.end_m)));
        let link_width_m = finger
            .links
            .iter()
            .map(|l| 2.0 * finite(l.radius_m))
            .fold(0.0, f64::max);
        Self {
            chain,
            link_width_m,
            tip: xy(finger.tip.position_m),
            tip_radius_m: finite(finger.tip.radius_m).max(0.0),
            contact: finger.contact.as_ref().map(ContactView::of),
        }
    }
}

impl ContactView {
    fn of(contact: &ContactFrame) -> Self {
        let point = xy(contact.point_m);
        let p = Vector2::from(point);
        let force = Vector2::from(xy(contact.force_n));
        let tail = p - force * FORCE_ARROW_M_PER_N;
        let normal = Vector2::from(xy(contact.normal));
        let cone = match normal.try_normalize(1e-12) {
            Some(inward) => {
                let half = finite(contact.friction_angle_rad).clamp(0.0, 1.5);
                let slant = FRICTION_CONE_HEIGHT_M / half.cos();
                [half, -half].map(|a| {
                    let edge = p - Rotation2::new(a) * inward * slant;
                    [edge.x, edge.y]
                })
            }
            None => [point, point],
        };
        Self {
            point,
            tail: [tail.x, tail.y],
            cone,
            slipping: contact.slipping,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::synthetic::{APOTHEM_M, rotating_bar};

    #[test]
    fn the_bar_is_drawn_turned_by_its_orientation() {
        let frames = rotating_bar(std::f64::consts::FRAC_PI_2, 2, 1_000);
        let before = FrameView::of(&frames[0]);
        let after = FrameView::of(&frames[1]);
        // A quarter turn counter-clockwise: (x, y) -> (-y, x).
        for (a, b) in before.bar.iter().zip(&after.bar) {
            assert!(
                (b[0] + a[1]).abs() < 1e-12 && (b[1] - a[0]).abs() < 1e-12,
                "{a:?} {b:?}"
            );
        }
    }

    #[test]
    fn the_cone_opens_outward_at_the_friction_angle_around_the_force() {
        let frame = &rotating_bar(0.0, 1, 0)[0];
        let view = FrameView::of(frame);
        let contact = view.fingers[1].contact.unwrap();
        let p = Vector2::from(contact.point);
        let outward = p.normalize();
        for corner in contact.cone {
            let edge = Vector2::from(corner) - p;
            let angle = edge.angle(&outward);
            assert!((angle - crate::log::synthetic::MU.atan()).abs() < 1e-9);
            assert!((edge.dot(&outward) - FRICTION_CONE_HEIGHT_M).abs() < 1e-12);
        }
        // The force (0.2 N tangential on 1 N normal) is inside its cone at mu 0.5, so the
        // arrow's tail lies between the cone's edges.
        let tail = Vector2::from(contact.tail) - p;
        assert!(tail.angle(&outward) < crate::log::synthetic::MU.atan());
        assert!((p.norm() - APOTHEM_M).abs() < 1e-12);
    }

    #[test]
    fn non_finite_input_is_drawn_at_zero() {
        let mut frame = rotating_bar(0.0, 1, 0).remove(0);
        frame.bar.cross_section_m[0] = [f64::NAN, f64::INFINITY];
        frame.fingers[0].tip.position_m = [f64::NAN; 3];
        frame.fingers[1].contact.as_mut().unwrap().normal = [f64::NAN; 3];
        let view = FrameView::of(&frame);
        assert!(view.points().all(|[x, y]| x.is_finite() && y.is_finite()));
    }
}
