//! Ground truth at each finger's contact, from rapier's contact impulses:
//! for the summary and the tests, never for the controller.
//!
//! Each engine sums, per finger, the impulses its contact points put on
//! the bar over the step (normal and friction, world frame); force =
//! impulse / dt, the mean force over the step. The readout is tested
//! against statics (a pinch's normal forces equal the commanded force;
//! friction carries the bar's weight).
//!
//! The slip is the relative motion of the bar's and the fingertip's
//! material points at the contact over the step, from their poses before
//! and after it. Not from rapier's body velocities: after a step a
//! multibody link's rigid-body velocity is the one the position-correcting
//! (biased) sweep left, not the chain's final velocity (a rapier-only
//! reproduction read 15 mm/s of slip at a fingertip whose generalized
//! velocity was zero), so it shows slip that did not happen and misses
//! slip that did.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::scene::Scene;

/// What one finger does to the bar.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FingerContact {
    /// Any contact point carried force during the step.
    pub touching: bool,
    /// Total force of the fingertip on the bar, N.
    pub force: Vector3<f32>,
    /// Component along the inward normal (pushing into the bar), N; >= 0.
    pub normal_force: f32,
    /// Magnitude of the component in the contact plane, N.
    pub tangential_force: f32,
    /// Unit inward normal of the bar's surface at the contact (the
    /// direction the finger pushes); zero when not touching.
    pub normal: Vector3<f32>,
    /// Force-weighted mean contact point, m.
    pub point: Vector3<f32>,
    /// Velocity of the bar's surface relative to the fingertip at the
    /// contact, in the contact plane, over the step (from the poses), m/s.
    pub slip_velocity: Vector3<f32>,
    /// Number of contact points that carried force.
    pub points: usize,
    /// Force on links 1 and 2 (not the fingertip), N: non-zero is a
    /// collision.
    pub link_force: f32,
}

impl FingerContact {
    /// Tangential over normal force (0 when not pushing).
    pub fn force_ratio(&self) -> f32 {
        if self.normal_force > 0.0 {
            self.tangential_force / self.normal_force
        } else {
            0.0
        }
    }
}

impl Scene {
    /// Ground truth at finger `f`'s contact during the last step.
    pub fn finger_contact(&self, f: usize) -> FingerContact {
        let inv_dt = 1.0 / self.dt_s();
        let (tip, links) = self.engine.contact_impulses(f);
        let link_force = links.impulse.norm() * inv_dt;
        if tip.normal_impulse <= 0.0 {
            return FingerContact {
                link_force,
                ..FingerContact::default()
            };
        }
        let force = tip.impulse * inv_dt;
        let normal = tip
            .normals
            .try_normalize(0.0)
            .unwrap_or_else(Vector3::zeros);
        let point = tip.weighted_point / tip.normal_impulse;
        let normal_force = force.dot(&normal).max(0.0);
        let tangential = force - normal * force.dot(&normal);
        let relative = self.bar_velocity_relative_to_tip(f, &point);
        let slip_velocity = relative - normal * relative.dot(&normal);
        FingerContact {
            touching: true,
            force,
            normal_force,
            tangential_force: tangential.norm(),
            normal,
            point,
            slip_velocity,
            points: tip.points,
            link_force,
        }
    }

    /// Mean velocity over the last step of the bar's material point now at
    /// `point` (world, m) relative to finger `f`'s distal link there, m/s;
    /// zero before the first step.
    fn bar_velocity_relative_to_tip(&self, f: usize, point: &Vector3<f32>) -> Vector3<f32> {
        let (Some(start), Some(tip_now)) = (self.step_start, self.engine.link_pose(f, 2)) else {
            return Vector3::zeros();
        };
        let Some(tip_then) = start.tips[f] else {
            return Vector3::zeros();
        };
        let bar_now = self.bar_pose().isometry();
        relative_velocity(
            [&start.bar, &bar_now],
            [&tip_then, &tip_now],
            point,
            self.dt_s(),
        )
    }

    /// Normal force between fingers `a` and `b` (any link or fingertip of
    /// one pressing on any of the other) during the last step, N.
    pub fn finger_pair_force(&self, a: usize, b: usize) -> f32 {
        self.engine.finger_pair_impulse(a, b) / self.dt_s()
    }

    /// [`Scene::finger_contact`] for all three fingers.
    pub fn contacts(&self) -> [FingerContact; 3] {
        [0, 1, 2].map(|f| self.finger_contact(f))
    }
}

/// Mean velocity over a step of `dt_s` (s) of body a's material point now
/// at `point` (world, m) relative to body b's, from each body's pose at the
/// step's start and end (world from body), m/s. Each point's start is the
/// body's end pose carried back to its start pose; a motion both share
/// (rolling together, the whole hand moving) gives zero.
pub(crate) fn relative_velocity(
    a: [&Isometry3<f32>; 2],
    b: [&Isometry3<f32>; 2],
    point: &Vector3<f32>,
    dt_s: f32,
) -> Vector3<f32> {
    // In f64: a step moves a point by microns, near f32's resolution of
    // these poses, so no rounding of our own is added to theirs.
    let p = Point3::from(*point).cast::<f64>();
    let was = |[then, now]: [&Isometry3<f32>; 2]| {
        then.cast::<f64>() * now.cast::<f64>().inverse_transform_point(&p)
    };
    // a's point moved p - was(a), b's p - was(b).
    ((was(b) - was(a)) / f64::from(dt_s)).cast::<f32>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    const DT: f32 = 1e-3;

    #[test]
    fn a_turning_body_moves_its_point_at_omega_cross_r() {
        let omega = Vector3::new(0.0, 0.0, 2.0);
        let still = Isometry3::identity();
        let turned = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_scaled_axis(omega * DT),
        );
        let p = Vector3::new(0.02, -0.01, 0.005);
        let v = relative_velocity([&still, &turned], [&still, &still], &p, DT);
        // The mean over the step of a point on a circle: within omega dt of
        // the instantaneous omega x r.
        assert!((v - omega.cross(&p)).norm() < 2.0 * DT * v.norm(), "{v:?}");
    }

    #[test]
    fn a_shared_motion_is_no_slip_and_the_sign_is_a_relative_to_b() {
        let start = Isometry3::translation(0.01, 0.02, 0.0);
        let end = Isometry3::from_parts(
            Translation3::new(0.0102, 0.0199, 0.0),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.004)),
        );
        let p = Vector3::new(0.03, 0.0, 0.0);
        let v = relative_velocity([&start, &end], [&start, &end], &p, DT);
        assert!(v.norm() < 1e-6, "{v:?}");
        let moved = Isometry3::translation(0.0, 0.0, 3e-6);
        let still = Isometry3::identity();
        let v = relative_velocity([&still, &moved], [&still, &still], &p, DT);
        assert!((v - Vector3::new(0.0, 0.0, 3e-3)).norm() < 1e-7, "{v:?}");
        let v = relative_velocity([&still, &still], [&still, &moved], &p, DT);
        assert!((v + Vector3::new(0.0, 0.0, 3e-3)).norm() < 1e-7, "{v:?}");
    }
}
