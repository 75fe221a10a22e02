//! Ground truth at each finger's contact, from rapier's contact impulses:
//! for the summary and the tests, never for the controller.
//!
//! Each engine sums, per finger, the impulses its contact points put on
//! the bar over the step (normal and friction, world frame); force =
//! impulse / dt, the mean force over the step. The readout is tested
//! against statics (a pinch's normal forces equal the commanded force;
//! friction carries the bar's weight).

use nalgebra::Vector3;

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
    /// contact, in the contact plane, m/s.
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
        let relative = self.engine.bar_velocity_relative_to_tip(f, &point);
        let slip_velocity = relative - normal * relative.dot(&normal);
        let points = tip.points;
        FingerContact {
            touching: true,
            force,
            normal_force,
            tangential_force: tangential.norm(),
            normal,
            point,
            slip_velocity,
            points,
            link_force,
        }
    }

    /// [`Scene::finger_contact`] for all three fingers.
    pub fn contacts(&self) -> [FingerContact; 3] {
        [0, 1, 2].map(|f| self.finger_contact(f))
    }
}
