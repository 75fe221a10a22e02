//! The slip's disturbance, chosen with eq 13: the F3theta whose Figure 2-3
//! turn, on the grasp the joint sensors show at the landing, is the one the
//! design expects.
//!
//! The grasp is described in the twirling plane with the fixed finger's
//! fingertip centre at the origin: `x` along the landing face in the way
//! the pusher slides, `y` along the fixed finger's face's outward normal
//! (a reflection of the plane when that pair turns clockwise, which the
//! turn's magnitude does not see). Both held faces are parallel, `W` apart;
//! the fixed finger touches its face at `(0, -r_f)`, the pusher and the
//! disturbance finger the landing face at `y = -(W + r_f)`.
//!
//! More F3theta turns the bar farther: F1theta reacts to F3's moment about
//! the fixed finger and tips the pusher's force out of its cone. Too much
//! makes the fixed or the disturbance finger slip (the model then breaks),
//! and a long slide brings the pusher onto the disturbance finger, which
//! lifts off right beside it next.

use nalgebra::Vector2;
use twirl_core::statics::{Face, GraspLoad, SlipRotationError, SlipRotationModel};

/// Bisections of F3theta: its range to within 1e-4 of itself.
const BISECTIONS: u32 = 13;

/// A landed grasp and the slip's commanded load, in the plane's
/// coordinates described in the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandedGrasp {
    /// The pusher's fingertip centre along the landing face, m (negative:
    /// behind the fixed finger's foot).
    pub pusher_along_m: f32,
    /// The disturbance finger's fingertip centre along it, m.
    pub disturbance_along_m: f32,
    /// The held faces' middle along them, m.
    pub face_middle_m: f32,
    /// Each held face's length, m.
    pub face_length_m: f32,
    /// W, the distance between the held faces, m.
    pub pinch_width_m: f32,
    /// r_f, m.
    pub fingertip_radius_m: f32,
    /// The friction coefficient assumed at every contact.
    pub mu: f32,
    /// F1r, N.
    pub push_force_n: f32,
    /// F3r, N, along `radial`.
    pub disturbance_radial_n: f32,
    /// Unit direction of F3r (toward the fixed finger).
    pub radial: Vector2<f32>,
    /// Unit direction of F3theta (about the fixed finger, the twirl's sense).
    pub about: Vector2<f32>,
}

/// What eq 13 predicts for one F3theta.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictedSlip {
    /// The turn, rad (magnitude; 0 when the pusher would stick).
    pub turn_rad: f32,
    /// The pusher's move along its face, m (magnitude).
    pub slide_m: f32,
}

impl LandedGrasp {
    /// Eq 13 (twirl-core's rounded Figure 2-3 model) with F3theta
    /// `tangential_n`.
    ///
    /// # Errors
    /// Those of [`SlipRotationModel::rounded`] and its `predict`, except
    /// that a pusher that sticks is a turn of 0; a grasp the faces cannot
    /// place is [`SlipRotationError::Statics`].
    pub fn predict(&self, tangential_n: f32) -> Result<PredictedSlip, SlipRotationError> {
        let r_f = self.fingertip_radius_m;
        let y_b = -(self.pinch_width_m + r_f);
        let half = 0.5 * self.face_length_m;
        let m = self.face_middle_m;
        // Faces run counter-clockwise about the bar: the landing face's
        // inward normal is +y.
        let face_a = Face::new(Vector2::new(m + half, -r_f), Vector2::new(m - half, -r_f))?;
        let face_b = Face::new(Vector2::new(m - half, y_b), Vector2::new(m + half, y_b))?;
        let tolerance = 1e-6;
        let grasp = [
            face_b.contact(Vector2::new(self.pusher_along_m, y_b), self.mu, tolerance)?,
            face_a.contact(Vector2::new(0.0, -r_f), self.mu, tolerance)?,
            face_b.contact(
                Vector2::new(self.disturbance_along_m, y_b),
                self.mu,
                tolerance,
            )?,
        ];
        let load = GraspLoad {
            f1r: self.push_force_n,
            f3: self.radial * self.disturbance_radial_n + self.about * tangential_n,
        };
        match SlipRotationModel::rounded(&grasp, &load, r_f).and_then(|m| m.predict()) {
            Ok(end) => Ok(PredictedSlip {
                turn_rad: end.beta.abs(),
                slide_m: end.slip_distance.abs(),
            }),
            Err(SlipRotationError::Finger1DoesNotSlip { .. }) => Ok(PredictedSlip {
                turn_rad: 0.0,
                slide_m: 0.0,
            }),
            Err(e) => Err(e),
        }
    }

    /// The F3theta (N, from 0 to `max_n`) whose predicted turn is
    /// `target_rad` and whose slide is under `room_m`, by bisection: the
    /// largest for which the turn is still short of the target, the slide
    /// short of the room and the model whole. `max_n` when even that falls
    /// short; 0 when 0 already turns too far. `None` when the faces cannot
    /// place the grasp (a fingertip off its face): the caller keeps its
    /// configured F3theta.
    pub fn tangential_for(&self, target_rad: f32, max_n: f32, room_m: f32) -> Option<f32> {
        let at_zero = self.predict(0.0);
        if let Err(SlipRotationError::Statics(_)) = at_zero {
            return None;
        }
        let is_short = |p: Result<PredictedSlip, SlipRotationError>| {
            p.is_ok_and(|p| p.turn_rad < target_rad && p.slide_m < room_m)
        };
        let short = |f3t: f32| is_short(self.predict(f3t));
        let (mut lo, mut hi) = (0.0, max_n);
        if short(hi) {
            return Some(hi);
        }
        if !is_short(at_zero) {
            return Some(lo);
        }
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if short(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pattern's landing on the 40 mm hexagon (23 mm faces): the pusher
    /// 12.3 mm behind the fixed finger's foot, the disturbance finger 2.4
    /// mm ahead, r_f 5 mm, mu 0.5, the default F1r and F3r; F3 toward the
    /// fixed finger's centre and about it counter-clockwise.
    fn landing() -> LandedGrasp {
        let (w, r_f) = (0.04, 0.005);
        let q = Vector2::new(0.0024, -(w + 2.0 * r_f));
        let radial = -q.normalize();
        LandedGrasp {
            pusher_along_m: -0.0123,
            disturbance_along_m: q.x,
            face_middle_m: -0.0037,
            face_length_m: 0.04 / 3f32.sqrt(),
            pinch_width_m: w,
            fingertip_radius_m: r_f,
            mu: 0.5,
            push_force_n: 1.1,
            disturbance_radial_n: 2.5,
            radial,
            about: Vector2::new(-radial.y, radial.x),
        }
    }

    #[test]
    fn more_disturbance_turns_the_bar_farther() {
        let g = landing();
        let turns: std::vec::Vec<f32> = (0..=6)
            .map(|i| g.predict(0.1 * i as f32).unwrap().turn_rad)
            .collect();
        // None at first (the pusher sticks), then strictly more.
        assert_eq!(turns[0], 0.0);
        assert!(turns.last().unwrap().to_degrees() > 10.0, "{turns:?}");
        for pair in turns.windows(2) {
            assert!(pair[1] >= pair[0], "{turns:?}");
        }
    }

    #[test]
    fn the_chosen_disturbance_predicts_the_expected_turn() {
        let g = landing();
        let target = 5.0f32.to_radians();
        let f3t = g.tangential_for(target, 0.6, 1.0).unwrap();
        assert!(f3t > 0.0 && f3t < 0.6, "{f3t}");
        let p = g.predict(f3t).unwrap();
        assert!((p.turn_rad - target).abs() < 0.01 * target, "{p:?}");
    }

    #[test]
    fn the_room_before_the_disturbance_finger_caps_the_slide() {
        let g = landing();
        let room = 0.003;
        let f3t = g.tangential_for(10f32.to_radians(), 0.6, room).unwrap();
        let p = g.predict(f3t).unwrap();
        assert!(p.slide_m <= room && p.slide_m > 0.98 * room, "{p:?}");
        assert!(p.turn_rad < 10f32.to_radians());
    }

    #[test]
    fn the_range_ends_when_the_target_is_out_of_reach() {
        let g = landing();
        assert_eq!(g.tangential_for(45f32.to_radians(), 0.2, 1.0), Some(0.2));
        assert_eq!(g.tangential_for(0.0, 0.6, 1.0), Some(0.0));
    }

    #[test]
    fn a_fingertip_off_its_face_keeps_the_configured_disturbance() {
        let g = LandedGrasp {
            pusher_along_m: -0.03,
            ..landing()
        };
        assert!(matches!(g.predict(0.3), Err(SlipRotationError::Statics(_))));
        assert_eq!(g.tangential_for(0.1, 0.6, 1.0), None);
    }
}
