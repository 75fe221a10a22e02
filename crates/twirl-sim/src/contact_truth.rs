//! Ground truth at each finger's contact, from rapier's contact impulses:
//! for the summary and the tests, never for the controller.
//!
//! rapier stores, per contact point, the normal impulse summed over the
//! step's substeps (`ContactData::impulse`) and the friction impulse summed
//! likewise in a two-vector tangent basis that it does not keep. The basis
//! is recovered from the last substep's friction impulse, which rapier
//! keeps both in that basis (`warmstart_tangent_impulse`) and in world
//! coordinates (`warmstart_tangent_world`). Force = impulse / dt: the mean
//! force over the step. The readout is tested against statics (a pinch's
//! normal forces equal the commanded force; friction carries the bar's
//! weight).

use nalgebra::Vector3;
use rapier3d::prelude::*;

use crate::convert::{to_glam, to_na};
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

/// Sum of impulses on the bar from one collider pair: (impulse vector on
/// the bar, sum of |normal impulse| weighted point, normal accumulator,
/// points).
fn pair_impulse(
    scene: &Scene,
    other: ColliderHandle,
    acc: &mut (Vector, Vector, Vector, f32, usize),
) {
    let Some(pair) = scene
        .world
        .narrow_phase
        .contact_pair(scene.bar_collider, other)
    else {
        return;
    };
    let bar_first = pair.collider1 == scene.bar_collider;
    let Some(c1) = scene.world.colliders.get(pair.collider1) else {
        return;
    };
    for manifold in pair.solver_manifolds() {
        // rapier's normal points out of collider 1; the impulse pushes
        // collider 1 along -normal.
        let dir1 = -manifold.data.normal;
        for point in &manifold.points {
            let d = &point.data;
            if d.impulse <= 0.0 {
                continue;
            }
            let w = d.warmstart_tangent_world;
            let (a, b) = (d.warmstart_tangent_impulse.x, d.warmstart_tangent_impulse.y);
            let tangent = if w.length() > 0.0 && (a != 0.0 || b != 0.0) {
                // w = cos(phi) t1 + sin(phi) t2 (normalised), t2 = dir1 x t1.
                let phi = b.atan2(a);
                let (s, c) = phi.sin_cos();
                let wh = w.normalize();
                let u = dir1.cross(wh);
                let t1 = wh * c - u * s;
                let t2 = wh * s + u * c;
                t1 * d.tangent_impulse.x + t2 * d.tangent_impulse.y
            } else {
                Vector::ZERO
            };
            let on_1 = dir1 * d.impulse + tangent;
            let on_bar = if bar_first { on_1 } else { -on_1 };
            let world_point = c1.position().transform_point(point.local_p1);
            acc.0 += on_bar;
            acc.1 += world_point * d.impulse;
            acc.2 += if bar_first { dir1 } else { -dir1 } * d.impulse;
            acc.3 += d.impulse;
            acc.4 += 1;
        }
    }
}

impl Scene {
    /// Ground truth at finger `f`'s contact during the last step.
    pub fn finger_contact(&self, f: usize) -> FingerContact {
        let inv_dt = 1.0 / self.dt_s();
        let finger = &self.fingers[f];
        let mut acc = (Vector::ZERO, Vector::ZERO, Vector::ZERO, 0.0f32, 0usize);
        for &c in &finger.tip_colliders {
            pair_impulse(self, c, &mut acc);
        }
        let mut link_acc = (Vector::ZERO, Vector::ZERO, Vector::ZERO, 0.0f32, 0usize);
        for &c in &finger.link_colliders {
            pair_impulse(self, c, &mut link_acc);
        }
        let link_force = link_acc.0.length() * inv_dt;
        let (impulse, weighted, normals, total, points) = acc;
        if total <= 0.0 {
            return FingerContact {
                link_force,
                ..FingerContact::default()
            };
        }
        let force = to_na(impulse * inv_dt);
        // The pushing direction on the bar: -dir1 seen from the bar's side.
        let normal = to_na(normals.normalize_or_zero());
        let point = to_na(weighted / total);
        let normal_force = force.dot(&normal).max(0.0);
        let tangential = force - normal * force.dot(&normal);
        let bar = &self.world.bodies[self.bar];
        let tip = &self.world.bodies[finger.links[2]];
        let p = to_glam(&point);
        let relative = to_na(bar.velocity_at_point(p) - tip.velocity_at_point(p));
        let slip_velocity = relative - normal * relative.dot(&normal);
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
