//! The rapier3d world: the bar as a convex prism, each finger a fixed base
//! and three links on revolute multibody joints.
//!
//! - A link's frame is twirl-core's link frame (origin at its joint,
//!   rotation R_i of [`FingerGeometry`](twirl_core::finger::FingerGeometry)),
//!   so the tip is the same point in both.
//! - In planar mode the bar's rotation about x and y is locked; its z
//!   translation stays free (see [`SpatialWorld::new`]).
//! - The fingertip collider lies along the bar for line contacts: for the
//!   planar layout a capsule along the bar's axis at the end of the distal
//!   link; for Stanford/JPL the distal link's own capsule, which runs along
//!   the bar.

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;

use super::ContactImpulses;
use super::convert::spatial::{
    array_to_glam, pose_to_na, rotation_to_glam, rotation_to_na, to_glam, to_na,
};
use super::tip_cover::{COVER_MARGIN_M, TipCover, covered_links};
use crate::bar_section::BarSection;
use crate::config::{HandLayoutKind, Mode, SimConfig};
use crate::config_error::ConfigError;
use crate::hand_setup::HandSetup;
use crate::scene::{BarPose, FingertipShape, LINK_RADIUS_M};

/// The rapier bodies of one finger.
#[derive(Debug, Clone)]
struct FingerBodies {
    /// Links 1, 2, 3 (base outward).
    links: [RigidBodyHandle; 3],
    /// The joint driving each link.
    joints: [MultibodyJointHandle; 3],
    /// Each joint's axis in its link's frame.
    axes: [Vector; 3],
    /// Colliders of the distal link: its fingertip.
    tip_colliders: Vec<ColliderHandle>,
    /// Colliders of links 1 and 2.
    link_colliders: [ColliderHandle; 2],
}

impl FingerBodies {
    /// Every collider of the finger: the fingertip's, then links 1 and 2.
    fn colliders(&self) -> impl Iterator<Item = ColliderHandle> + '_ {
        self.tip_colliders
            .iter()
            .chain(self.link_colliders.iter())
            .copied()
    }
}

/// The rapier3d world of a scene.
pub(crate) struct SpatialWorld {
    world: PhysicsWorld,
    bar: RigidBodyHandle,
    bar_collider: ColliderHandle,
    fingers: [FingerBodies; 3],
    hook: CoverHook,
}

super::tip_cover::cover_hook!(rapier3d, to_na);

impl SpatialWorld {
    /// Builds the bar and the fingers of `setup`, at rest.
    pub fn new(
        config: &SimConfig,
        setup: &HandSetup,
        section: &BarSection,
        shape: FingertipShape,
    ) -> Result<Self, ConfigError> {
        let mut world = PhysicsWorld::new();
        world.gravity = array_to_glam(config.physics.gravity_m_s2);
        world.integration_parameters = super::integration_parameters!(rapier3d, config);
        let (bar, bar_collider) = insert_bar(&mut world, config, section)?;
        let fingers = [0, 1, 2].map(|i| insert_finger(&mut world, config, setup, i, shape));
        let hook = cover_distal_links(&mut world, config, setup, &fingers, bar_collider);
        Ok(Self {
            world,
            bar,
            bar_collider,
            fingers,
            hook,
        })
    }

    pub fn step(&mut self, torques: &[[f32; 3]; 3], bar_moment: &Vector3<f32>) {
        for (f, finger) in self.fingers.iter().enumerate() {
            for &link in &finger.links {
                if let Some(rb) = self.world.bodies.get_mut(link) {
                    rb.reset_torques(false);
                }
            }
            for (j, &tau) in torques[f].iter().enumerate() {
                if tau == 0.0 || !tau.is_finite() {
                    continue;
                }
                let Some(child) = self.world.bodies.get(finger.links[j]) else {
                    continue;
                };
                let axis = *child.rotation() * finger.axes[j];
                if let Some(rb) = self.world.bodies.get_mut(finger.links[j]) {
                    rb.add_torque(axis * tau, false);
                }
                if j > 0
                    && let Some(rb) = self.world.bodies.get_mut(finger.links[j - 1])
                {
                    rb.add_torque(-axis * tau, false);
                }
            }
        }
        if let Some(rb) = self.world.bodies.get_mut(self.bar) {
            rb.reset_torques(false);
            if bar_moment.iter().all(|m| m.is_finite()) && *bar_moment != Vector3::zeros() {
                rb.add_torque(to_glam(bar_moment), true);
            }
        }
        self.world.step_with_events(&self.hook, &());
    }

    pub fn bar_pose(&self) -> BarPose {
        let rb = &self.world.bodies[self.bar];
        BarPose {
            position: to_na(rb.translation()),
            rotation: rotation_to_na(*rb.rotation()),
            linear_velocity: to_na(rb.linvel()),
            angular_velocity: to_na(rb.angvel()),
        }
    }

    /// Moves the bar by `by` (m, in the plane) without stepping: the last
    /// step's contacts stay as they were.
    #[cfg(test)]
    pub fn shift_bar(&mut self, by: [f32; 2]) {
        if let Some(rb) = self.world.bodies.get_mut(self.bar) {
            let moved = rb.translation() + Vector::new(by[0], by[1], 0.0);
            rb.set_translation(moved, false);
        }
    }

    pub fn joint_state(&self) -> ([[f32; 3]; 3], [[f32; 3]; 3]) {
        let mut q = [[0.0; 3]; 3];
        let mut qd = [[0.0; 3]; 3];
        for (f, finger) in self.fingers.iter().enumerate() {
            for (j, handle) in finger.joints.iter().enumerate() {
                if let Some((mb, id)) = self.world.multibody_joints.get(*handle)
                    && let Some(link) = mb.link(id)
                {
                    // A revolute joint's one coordinate is its angle about
                    // the joint frame's x axis (the given axis).
                    q[f][j] = link.joint().coords()[3];
                    qd[f][j] = mb.joint_velocity(link).get(0).copied().unwrap_or(0.0);
                }
            }
        }
        (q, qd)
    }

    pub fn inverse_joint_inertia(&self, f: usize) -> Option<nalgebra::Matrix3<f32>> {
        let finger = self.fingers.get(f)?;
        super::inverse_joint_inertia!(self.world, &finger.joints, [1.0; 3])
    }

    pub fn link_pose(&self, f: usize, j: usize) -> Option<Isometry3<f32>> {
        let body = self.world.bodies.get(*self.fingers.get(f)?.links.get(j)?)?;
        Some(pose_to_na(body.position()))
    }

    pub fn fingertip_segment(&self, f: usize) -> Option<(Vector3<f32>, Vector3<f32>, f32)> {
        let bodies = self.fingers.get(f)?;
        let collider = bodies
            .tip_colliders
            .last()
            .and_then(|h| self.world.colliders.get(*h))?;
        let capsule = collider.shape().as_capsule()?;
        // From the distal link's pose, not the collider's own: rapier moves
        // colliders to their bodies only when it steps.
        let body = self.world.bodies.get(bodies.links[2])?;
        let pose = match collider.position_wrt_parent() {
            Some(relative) => *body.position() * *relative,
            None => *collider.position(),
        };
        Some((
            to_na(pose.transform_point(capsule.segment.a)),
            to_na(pose.transform_point(capsule.segment.b)),
            capsule.radius,
        ))
    }

    pub fn contact_impulses(&self, f: usize) -> (ContactImpulses, ContactImpulses) {
        let finger = &self.fingers[f];
        let mut tip = ContactImpulses::default();
        for &c in &finger.tip_colliders {
            self.pair_impulses(c, &mut tip);
        }
        let mut links = ContactImpulses::default();
        for &c in &finger.link_colliders {
            self.pair_impulses(c, &mut links);
        }
        (tip, links)
    }

    /// Normal impulse, summed over the step's substeps and contact points,
    /// between any collider of finger `a` and any of finger `b`, N s.
    pub fn finger_pair_impulse(&self, a: usize, b: usize) -> f32 {
        let mut sum = 0.0;
        for x in self.fingers[a].colliders() {
            for y in self.fingers[b].colliders() {
                let Some(pair) = self.world.narrow_phase.contact_pair(x, y) else {
                    continue;
                };
                for manifold in pair.solver_manifolds() {
                    sum += manifold
                        .points
                        .iter()
                        .map(|p| p.data.impulse.max(0.0))
                        .sum::<f32>();
                }
            }
        }
        sum
    }

    /// Adds the impulses on the bar from collider `other`.
    ///
    /// rapier stores, per contact point, the normal impulse summed over the
    /// step's substeps (`ContactData::impulse`) and the friction impulse
    /// summed likewise in a two-vector tangent basis that it does not keep.
    /// The basis is recovered from the last substep's friction impulse,
    /// which rapier keeps both in that basis (`warmstart_tangent_impulse`)
    /// and in world coordinates (`warmstart_tangent_world`).
    fn pair_impulses(&self, other: ColliderHandle, acc: &mut ContactImpulses) {
        let Some(pair) = self
            .world
            .narrow_phase
            .contact_pair(self.bar_collider, other)
        else {
            return;
        };
        let bar_first = pair.collider1 == self.bar_collider;
        let Some(c1) = self.world.colliders.get(pair.collider1) else {
            return;
        };
        for manifold in pair.solver_manifolds() {
            // rapier's normal points out of collider 1; the impulse pushes
            // collider 1 along -normal.
            let dir1 = -manifold.data.normal;
            // Only the points the solver saw this step: a point it left
            // out (`CoverHook`) keeps the impulse of its last solve.
            let solved = manifold
                .data
                .solver_contacts
                .iter()
                .filter_map(|c| manifold.points.get(c.contact_indices()[0] as usize));
            for point in solved {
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
                let sign = if bar_first { 1.0 } else { -1.0 };
                let world_point = c1.position().transform_point(point.local_p1);
                acc.add_point(
                    to_na(on_1 * sign),
                    to_na(world_point),
                    to_na(dir1 * sign),
                    d.impulse,
                );
            }
        }
    }

    #[cfg(test)]
    pub fn finger_dofs(&self, f: usize) -> usize {
        self.world
            .multibody_joints
            .get(self.fingers[f].joints[0])
            .map_or(0, |(mb, _)| mb.ndofs())
    }
}

fn insert_bar(
    world: &mut PhysicsWorld,
    config: &SimConfig,
    section: &BarSection,
) -> Result<(RigidBodyHandle, ColliderHandle), ConfigError> {
    let half = 0.5 * config.bar.length_m;
    let points: Vec<Vector> = section
        .vertices()
        .iter()
        .flat_map(|v| {
            [
                Vector::new(v[0], v[1], -half),
                Vector::new(v[0], v[1], half),
            ]
        })
        .collect();
    let collider = ColliderBuilder::convex_hull(&points)
        .ok_or_else(|| {
            ConfigError::new(
                "bar.shape",
                format!("{:?}", config.bar.shape),
                "no convex hull",
            )
        })?
        .mass(config.bar.mass_kg)
        // The finger's coefficient is the contact's: 1 x mu.
        .friction(1.0)
        .friction_combine_rule(CoefficientCombineRule::Multiply)
        .restitution(0.0);
    let mut body = RigidBodyBuilder::dynamic().can_sleep(false);
    if config.mode == Mode::Planar {
        // Translation along z stays free: locking it too leaves the
        // contacts' friction along z acting on no degree of freedom
        // (planar fingers cannot move along z either), and rapier's
        // solver then fills it up to the friction limit, leaving none
        // for the plane (measured: every fingertip at T = mu N along z,
        // and the bar slid out under its own weight). Nothing pushes
        // along z unless gravity does, and then friction holds the bar
        // as it should.
        body = body.locked_axes(LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y);
    }
    Ok(world.insert(body, collider))
}

/// The hook that drops each planar-layout distal link's contacts inside
/// its fingertip's line capsule (`physics.dedupe_fingertip_contacts`); on
/// any other hand, or with no line, it drops nothing.
fn cover_distal_links(
    world: &mut PhysicsWorld,
    config: &SimConfig,
    setup: &HandSetup,
    fingers: &[FingerBodies; 3],
    bar: ColliderHandle,
) -> CoverHook {
    if !config.physics.dedupe_fingertip_contacts.unwrap_or(true) {
        return CoverHook::default();
    }
    let half_length_m = 0.5 * config.hand.fingertip_line_length_m;
    let tips = fingers.iter().map(|b| b.tip_colliders.as_slice());
    let covers = covered_links(setup, tips, |finger| {
        let joint = &finger.joints[2];
        TipCover {
            centre: joint.link,
            axis: joint.axis.normalize(),
            radius_m: finger.fingertip_radius + COVER_MARGIN_M,
            half_length_m,
        }
    });
    CoverHook::new(&mut world.colliders, bar, covers)
}

fn insert_finger(
    world: &mut PhysicsWorld,
    config: &SimConfig,
    setup: &HandSetup,
    i: usize,
    shape: FingertipShape,
) -> FingerBodies {
    let finger = &setup.geometry.fingers[i];
    let h = &config.hand;
    let base_pose = Pose::from_parts(
        to_glam(&finger.base_position),
        rotation_to_glam(&finger.base_rotation),
    );
    let base = world.insert_body(RigidBodyBuilder::fixed().pose(base_pose));
    let mut links = [base; 3];
    let mut joints = Vec::with_capacity(3);
    let mut link_colliders = Vec::with_capacity(2);
    let mut tip_colliders = Vec::new();
    let mut parent = base;
    for (j, joint) in finger.joints.iter().enumerate() {
        let body = world.insert_body(RigidBodyBuilder::dynamic().pose(base_pose).can_sleep(false));
        let link = to_glam(&joint.link);
        if j < 2 {
            let c = ColliderBuilder::capsule_from_endpoints(Vector::ZERO, link, LINK_RADIUS_M)
                .mass(h.link_mass_kg[j])
                .sensor(!h.link_collisions)
                .friction(0.5)
                .restitution(0.0);
            link_colliders.push(world.insert_collider(c, Some(body)));
        } else {
            let distal = link.normalize() * finger.distal_length;
            let point = h.layout != HandLayoutKind::Planar && shape == FingertipShape::Point;
            let shaft = if point {
                ColliderBuilder::ball(finger.fingertip_radius).translation(link)
            } else {
                ColliderBuilder::capsule_from_endpoints(
                    Vector::ZERO,
                    distal,
                    finger.fingertip_radius,
                )
            }
            .mass(h.link_mass_kg[j])
            .friction(h.friction[i])
            .friction_combine_rule(CoefficientCombineRule::Multiply)
            .restitution(0.0);
            tip_colliders.push(world.insert_collider(shaft, Some(body)));
            if h.layout == HandLayoutKind::Planar && h.fingertip_line_length_m > 0.0 {
                // The line contact along the bar, at the nominal contact.
                let axis = to_glam(&joint.axis) * (0.5 * h.fingertip_line_length_m);
                let line = ColliderBuilder::capsule_from_endpoints(
                    link - axis,
                    link + axis,
                    finger.fingertip_radius,
                )
                .density(0.0)
                .friction(h.friction[i])
                .friction_combine_rule(CoefficientCombineRule::Multiply)
                .restitution(0.0);
                tip_colliders.push(world.insert_collider(line, Some(body)));
            }
        }
        // Joint j sits at the parent's link-(j-1) vector, in the parent's
        // frame; the child's frame starts at the joint.
        let anchor = if j == 0 {
            Vector::ZERO
        } else {
            to_glam(&finger.joints[j - 1].link)
        };
        let mut revolute = RevoluteJointBuilder::new(to_glam(&joint.axis))
            .local_anchor1(anchor)
            .local_anchor2(Vector::ZERO)
            .contacts_enabled(false);
        if let Some(limits) = h.joint_limits() {
            revolute = revolute.limits([limits.lower_rad[j], limits.upper_rad[j]]);
        }
        let handle = world
            .multibody_joints
            .insert(parent, body, revolute, true)
            .expect("a new link always joins its finger's chain");
        joints.push(handle);
        links[j] = body;
        parent = body;
    }
    let joints: [MultibodyJointHandle; 3] = [joints[0], joints[1], joints[2]];
    super::pose_finger!(world, joints[0], &setup.initial_joint_angles[i], config);
    FingerBodies {
        links,
        joints,
        axes: finger.joints.each_ref().map(|j| to_glam(&j.axis)),
        tip_colliders,
        link_colliders: [link_colliders[0], link_colliders[1]],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_physics_keeps_rapiers_own_solver_and_contact_settings() {
        // The speed settings' defaults are rapier's, bit for bit, so that
        // naming them changed no run; all but contact recycling, which is
        // off: with it on, the paper gait's slips stop short of eq 13 (the
        // crate README's "Contact recycling, off").
        let ours: IntegrationParameters =
            super::super::integration_parameters!(rapier3d, SimConfig::default());
        let rapier = IntegrationParameters {
            length_unit: ours.length_unit,
            ..IntegrationParameters::default()
        };
        assert_eq!(
            ours.num_internal_pgs_iterations,
            rapier.num_internal_pgs_iterations
        );
        assert_eq!(
            ours.num_internal_stabilization_iterations,
            rapier.num_internal_stabilization_iterations
        );
        assert_eq!(ours.max_ccd_substeps, rapier.max_ccd_substeps);
        assert!(rapier.contact_recycling && !ours.contact_recycling);
        assert_eq!(
            ours.prediction_distance().to_bits(),
            rapier.prediction_distance().to_bits()
        );
        // A setting reaches rapier.
        let mut config = SimConfig::default();
        config.physics.ccd_substeps = 0;
        config.physics.pgs_iterations = 3;
        let p: IntegrationParameters = super::super::integration_parameters!(rapier3d, config);
        assert_eq!((p.max_ccd_substeps, p.num_internal_pgs_iterations), (0, 3));
    }
}
