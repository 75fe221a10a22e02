//! The rapier2d world: planar mode in the twirling plane itself.
//!
//! The same bodies as the rapier3d scene, seen along the bar: the bar is
//! its convex cross-section, each link a 2D capsule, and the planar
//! layout's fingertip cylinder (lying along the bar) a disc of radius r_f
//! at the nominal contact, so each line contact is one point here. Every
//! joint axis of the planar layout is +z or -z, so a joint angle is the
//! 2D joint's angle times that sign, and so is its torque.
//!
//! What it leaves out, checked when it is built: motion along the bar
//! (gravity must lie in the plane) and any layout that is not planar
//! (`physics.planar_engine = "rapier3d"` keeps both). Heights along the
//! bar are kept for reporting: each finger works in the plane through its
//! base, and its contact points and link poses carry that z.

use nalgebra::{Isometry3, Point3, Vector3};
use rapier2d::prelude::*;

use super::ContactImpulses;
use super::convert::planar::{pose_to_na, rotation_angle, rotation_to_na, to_glam, to_na};
use super::tip_cover::{COVER_MARGIN_M, TipCover, covered_links};
use crate::bar_section::BarSection;
use crate::config::SimConfig;
use crate::config_error::ConfigError;
use crate::hand_setup::HandSetup;
use crate::scene::{BarPose, LINK_RADIUS_M};

/// How far from the plane a planar layout's vectors may stray (rounding).
const PLANE_TOLERANCE: f32 = 1e-5;

/// The rapier bodies of one finger.
#[derive(Debug, Clone)]
struct FingerBodies {
    /// Links 1, 2, 3 (base outward).
    links: [RigidBodyHandle; 3],
    /// The joint driving each link.
    joints: [MultibodyJointHandle; 3],
    /// +1 for a joint about +z, -1 about -z.
    signs: [f32; 3],
    /// Height of the finger's plane along the bar, m.
    z: f32,
    /// The rapier3d scene's fingertip cylinder in the distal link's frame:
    /// its axis ends (m) and radius (m).
    tip_cylinder: (Vector3<f32>, Vector3<f32>, f32),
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

/// The rapier2d world of a scene.
pub(crate) struct PlanarWorld {
    world: PhysicsWorld,
    bar: RigidBodyHandle,
    bar_collider: ColliderHandle,
    fingers: [FingerBodies; 3],
    hook: CoverHook,
}

super::tip_cover::cover_hook!(rapier2d, |p| to_na(p, 0.0));

/// The refusal of a hand this engine cannot build.
fn not_planar(value: impl std::fmt::Display, why: &str) -> ConfigError {
    ConfigError::new(
        "hand.layout",
        value,
        format!(
            "{why}: the rapier2d planar scene needs every joint along the bar (physics.planar_engine = \"rapier3d\" takes any hand)"
        ),
    )
}

impl PlanarWorld {
    /// Builds the bar and the fingers of `setup`, at rest. The hand must be
    /// planar (`SimConfig::validate_fields` refuses other layouts): every
    /// base turned about z only, every joint axis along +-z, every link in
    /// the plane.
    pub fn new(
        config: &SimConfig,
        setup: &HandSetup,
        section: &BarSection,
    ) -> Result<Self, ConfigError> {
        let mut world = PhysicsWorld::new();
        let g = config.physics.gravity_m_s2;
        world.gravity = Vector::new(g[0], g[1]);
        world.integration_parameters = super::integration_parameters!(rapier2d, config);
        let (bar, bar_collider) = insert_bar(&mut world, config, section)?;
        let [a, b, c] = [0, 1, 2].map(|i| insert_finger(&mut world, config, setup, i));
        let fingers = [a?, b?, c?];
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
                let tau = tau * finger.signs[j];
                if tau == 0.0 || !tau.is_finite() {
                    continue;
                }
                if let Some(rb) = self.world.bodies.get_mut(finger.links[j]) {
                    rb.add_torque(tau, false);
                }
                if j > 0
                    && let Some(rb) = self.world.bodies.get_mut(finger.links[j - 1])
                {
                    rb.add_torque(-tau, false);
                }
            }
        }
        if let Some(rb) = self.world.bodies.get_mut(self.bar) {
            rb.reset_torques(false);
            // Only the moment about the bar's axis acts in the plane.
            if bar_moment.z.is_finite() && bar_moment.z != 0.0 {
                rb.add_torque(bar_moment.z, true);
            }
        }
        self.world.step_with_events(&self.hook, &());
    }

    pub fn bar_pose(&self) -> BarPose {
        let rb = &self.world.bodies[self.bar];
        BarPose {
            position: to_na(rb.translation(), 0.0),
            rotation: rotation_to_na(rb.rotation().angle()),
            linear_velocity: to_na(rb.linvel(), 0.0),
            angular_velocity: Vector3::new(0.0, 0.0, rb.angvel()),
        }
    }

    /// Moves the bar by `by` (m, in the plane) without stepping: the last
    /// step's contacts stay as they were.
    #[cfg(test)]
    pub fn shift_bar(&mut self, by: [f32; 2]) {
        if let Some(rb) = self.world.bodies.get_mut(self.bar) {
            let moved = rb.translation() + Vector::new(by[0], by[1]);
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
                    // A 2D revolute joint's coordinate is its angle about
                    // +z, the third of (x, y, angle).
                    q[f][j] = link.joint().coords()[2] * finger.signs[j];
                    qd[f][j] =
                        mb.joint_velocity(link).get(0).copied().unwrap_or(0.0) * finger.signs[j];
                }
            }
        }
        (q, qd)
    }

    pub fn inverse_joint_inertia(&self, f: usize) -> Option<nalgebra::Matrix3<f32>> {
        let finger = self.fingers.get(f)?;
        super::inverse_joint_inertia!(self.world, &finger.joints, finger.signs)
    }

    pub fn link_pose(&self, f: usize, j: usize) -> Option<Isometry3<f32>> {
        let finger = self.fingers.get(f)?;
        let body = self.world.bodies.get(*finger.links.get(j)?)?;
        Some(pose_to_na(body.position(), finger.z))
    }

    pub fn fingertip_segment(&self, f: usize) -> Option<(Vector3<f32>, Vector3<f32>, f32)> {
        let (a, b, radius) = self.fingers.get(f)?.tip_cylinder;
        let pose = self.link_pose(f, 2)?;
        Some((
            (pose * Point3::from(a)).coords,
            (pose * Point3::from(b)).coords,
            radius,
        ))
    }

    pub fn contact_impulses(&self, f: usize) -> (ContactImpulses, ContactImpulses) {
        let finger = &self.fingers[f];
        let mut tip = ContactImpulses::default();
        for &c in &finger.tip_colliders {
            self.pair_impulses(c, finger.z, &mut tip);
        }
        let mut links = ContactImpulses::default();
        for &c in &finger.link_colliders {
            self.pair_impulses(c, finger.z, &mut links);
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

    /// Adds the impulses on the bar from collider `other`, its points at
    /// height `z`. In 2D the one friction direction is rapier's
    /// `dir1.orthonormal_basis()`: the contact direction turned +90
    /// degrees.
    fn pair_impulses(&self, other: ColliderHandle, z: f32, acc: &mut ContactImpulses) {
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
            let tangent = Vector::new(-dir1.y, dir1.x);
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
                let on_1 = dir1 * d.impulse + tangent * d.tangent_impulse.x;
                let sign = if bar_first { 1.0 } else { -1.0 };
                let world_point = c1.position().transform_point(point.local_p1);
                acc.add_point(
                    to_na(on_1 * sign, 0.0),
                    to_na(world_point, z),
                    to_na(dir1 * sign, 0.0),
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
    let points: Vec<Vector> = section
        .vertices()
        .iter()
        .map(|v| Vector::new(v[0], v[1]))
        .collect();
    let collider = ColliderBuilder::convex_polyline(points)
        .ok_or_else(|| {
            ConfigError::new(
                "bar.shape",
                format!("{:?}", config.bar.shape),
                "no convex polygon",
            )
        })?
        .mass(config.bar.mass_kg)
        // The finger's coefficient is the contact's: 1 x mu.
        .friction(1.0)
        .friction_combine_rule(CoefficientCombineRule::Multiply)
        .restitution(0.0);
    Ok(world.insert(RigidBodyBuilder::dynamic().can_sleep(false), collider))
}

/// The hook that drops each distal link's contacts inside its fingertip's
/// disc (`physics.dedupe_fingertip_contacts`, off unless set): the shaft's
/// capsule has the disc's radius, so its cap there is the disc itself.
/// With no line the shaft is the fingertip and nothing is dropped.
fn cover_distal_links(
    world: &mut PhysicsWorld,
    config: &SimConfig,
    setup: &HandSetup,
    fingers: &[FingerBodies; 3],
    bar: ColliderHandle,
) -> CoverHook {
    // Off unless asked for: rapier2d's one-point contact slides while it
    // loads, and with one solve of it a finger lets the bar go.
    if !config.physics.dedupe_fingertip_contacts.unwrap_or(false) {
        return CoverHook::default();
    }
    let tips = fingers.iter().map(|b| b.tip_colliders.as_slice());
    let covers = covered_links(setup, tips, |finger| {
        let tip = finger.joints[2].link;
        TipCover {
            centre: Vector3::new(tip.x, tip.y, 0.0),
            axis: Vector3::z(),
            radius_m: finger.fingertip_radius + COVER_MARGIN_M,
            half_length_m: 0.0,
        }
    });
    CoverHook::new(&mut world.colliders, bar, covers)
}

fn insert_finger(
    world: &mut PhysicsWorld,
    config: &SimConfig,
    setup: &HandSetup,
    i: usize,
) -> Result<FingerBodies, ConfigError> {
    let finger = &setup.geometry.fingers[i];
    let h = &config.hand;
    let Some(base_angle) = rotation_angle(&finger.base_rotation) else {
        return Err(not_planar("planar", "a base tilts out of the plane"));
    };
    let mut signs = [1.0; 3];
    for (sign, joint) in signs.iter_mut().zip(&finger.joints) {
        let (a, l) = (&joint.axis, &joint.link);
        if (a.z.abs() - 1.0).abs() > PLANE_TOLERANCE || l.z.abs() > PLANE_TOLERANCE {
            return Err(not_planar("planar", "a joint or link leaves the plane"));
        }
        *sign = a.z.signum();
    }
    let base_pose = Pose::new(to_glam(&finger.base_position), base_angle);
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
            let shaft = ColliderBuilder::capsule_from_endpoints(
                Vector::ZERO,
                distal,
                finger.fingertip_radius,
            )
            .mass(h.link_mass_kg[j])
            .friction(h.friction[i])
            .friction_combine_rule(CoefficientCombineRule::Multiply)
            .restitution(0.0);
            tip_colliders.push(world.insert_collider(shaft, Some(body)));
            if h.fingertip_line_length_m > 0.0 {
                // The line contact along the bar, seen end-on.
                let line = ColliderBuilder::ball(finger.fingertip_radius)
                    .translation(link)
                    .density(0.0)
                    .friction(h.friction[i])
                    .friction_combine_rule(CoefficientCombineRule::Multiply)
                    .restitution(0.0);
                tip_colliders.push(world.insert_collider(line, Some(body)));
            }
        }
        let anchor = if j == 0 {
            Vector::ZERO
        } else {
            to_glam(&finger.joints[j - 1].link)
        };
        let mut revolute = RevoluteJointBuilder::new()
            .local_anchor1(anchor)
            .local_anchor2(Vector::ZERO)
            .contacts_enabled(false);
        if let Some(limits) = h.joint_limits() {
            // rapier2d's angle is about +z: a joint about -z runs the other way.
            let (lo, hi) = (limits.lower_rad[j], limits.upper_rad[j]);
            let s = signs[j];
            revolute = revolute.limits([(lo * s).min(hi * s), (lo * s).max(hi * s)]);
        }
        let Some(handle) = world.multibody_joints.insert(parent, body, revolute, true) else {
            return Err(not_planar("planar", "a link did not join its chain"));
        };
        joints.push(handle);
        links[j] = body;
        parent = body;
    }
    let joints: [MultibodyJointHandle; 3] = [joints[0], joints[1], joints[2]];
    let q = setup.initial_joint_angles[i];
    // rapier2d's joint angles are about +z.
    super::pose_finger!(
        world,
        joints[0],
        &[0, 1, 2].map(|j| q[j] * signs[j]),
        config
    );
    let tip = &finger.joints[2];
    // What rapier3d's planar scene collides with: the line along the bar
    // at the nominal contact, or the shaft itself when the line has no
    // length.
    let tip_cylinder = if h.fingertip_line_length_m > 0.0 {
        let half = tip.axis * (0.5 * h.fingertip_line_length_m);
        (tip.link - half, tip.link + half, finger.fingertip_radius)
    } else {
        let distal = tip.link.normalize() * finger.distal_length;
        (Vector3::zeros(), distal, finger.fingertip_radius)
    };
    Ok(FingerBodies {
        links,
        joints,
        signs,
        z: finger.base_position.z,
        tip_cylinder,
        tip_colliders,
        link_colliders: [link_colliders[0], link_colliders[1]],
    })
}
