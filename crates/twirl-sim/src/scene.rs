//! The rapier scene: the bar as a convex prism and the hand's three fingers
//! as multibody (reduced-coordinate) chains driven by joint torques.
//!
//! Design, with the reasons:
//! - One rapier3d scene serves both modes. In planar mode the bar's motion
//!   is locked to the twirling plane (rotation about x and y locked); the planar layout's joint axes all lie along z,
//!   so its fingers move in the plane by construction. The CLI then picks
//!   the mode at run time in one binary, and planar and 3D share every line
//!   of contact, sensor and measurement code.
//! - Each finger is a fixed base and three links on revolute multibody
//!   joints: FACTS.md measured under 0.1 mm of drift for multibody fingers
//!   where impulse-joint fingers let the bar drift and spin. A link's frame
//!   is twirl-core's link frame (origin at its joint, rotation R_i of
//!   [`FingerGeometry`](twirl_core::finger::FingerGeometry)), so the tip is
//!   the same point in both.
//! - Joint torques are body torques, +tau on the child link and -tau on the
//!   parent, about the joint's current world axis; rapier keeps torques
//!   between steps, so they are reset and re-applied every step. Joint
//!   damping and armature are set from the configuration (rapier's default
//!   0.1 N m s/rad would be about 10 N s/m at the fingertip).
//! - The distal link is rigid with its fingertip, so the tip cannot spin
//!   like a free roller (FACTS.md: free discs roll the bar out at once).
//!   The fingertip collider lies along the bar for line contacts: for the
//!   planar layout a capsule along the bar's axis at the end of the distal
//!   link; for Stanford/JPL the distal link's own capsule, which runs along
//!   the bar. Links 1 and 2 collide too: the bar touching them is the
//!   "collision" failure.
//! - Contacts are stiffer than rapier's default (configurable natural
//!   frequency, 300 Hz by default) and `length_unit` is 1 cm: the default
//!   1 m allows 5 mm of penetration.

use nalgebra::{Rotation3, Vector3};
use rapier3d::prelude::*;

use crate::bar_section::BarSection;
use crate::config::{HandLayoutKind, Mode, SimConfig};
use crate::config_error::ConfigError;
use crate::convert::{array_to_glam, rotation_to_glam, rotation_to_na, to_glam, to_na};
use crate::hand_setup::{HandSetup, hand_setup};
use crate::sensors::JointSensors;

/// Radius of links 1 and 2 as colliders, m.
pub const LINK_RADIUS_M: f32 = 0.004;

/// The Stanford/JPL layout's fingertip as a collider
/// (`hand.fingertip_shape`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FingertipShape {
    /// The distal link's own capsule, lying along the bar: a line contact,
    /// as the paper's cylindrical fingertips made.
    #[default]
    Line,
    /// A ball of radius r_f at the nominal contact and nothing else on the
    /// distal link: a point contact, which rapier gives no twisting
    /// friction (FACTS.md, fourth spike), for showing the paper's yaw
    /// failure.
    Point,
}

/// The rapier bodies of one finger.
#[derive(Debug, Clone)]
pub(crate) struct FingerBodies {
    /// Links 1, 2, 3 (base outward).
    pub links: [RigidBodyHandle; 3],
    /// The joint driving each link.
    pub joints: [MultibodyJointHandle; 3],
    /// Colliders of the distal link: its fingertip.
    pub tip_colliders: Vec<ColliderHandle>,
    /// Colliders of links 1 and 2.
    pub link_colliders: [ColliderHandle; 2],
}

/// The bar's pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarPose {
    /// Centre of mass, m.
    pub position: Vector3<f32>,
    /// World from bar.
    pub rotation: Rotation3<f32>,
    /// Linear velocity, m/s.
    pub linear_velocity: Vector3<f32>,
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3<f32>,
}

/// The simulated world: bar, hand and the rapier state.
pub struct Scene {
    pub(crate) world: PhysicsWorld,
    pub(crate) bar: RigidBodyHandle,
    pub(crate) bar_collider: ColliderHandle,
    pub(crate) fingers: [FingerBodies; 3],
    pub(crate) setup: HandSetup,
    pub(crate) section: BarSection,
    pub(crate) config: SimConfig,
    torques: [[f32; 3]; 3],
    bar_moment: Vector3<f32>,
    steps: u64,
}

fn integration_parameters(config: &SimConfig) -> IntegrationParameters {
    let p = &config.physics;
    let softness = SpringCoefficients::new(p.contact_frequency_hz, p.contact_damping_ratio);
    IntegrationParameters {
        dt: p.dt_s,
        contact_softness: softness,
        static_contact_softness: softness,
        num_solver_iterations: p.solver_iterations,
        num_internal_pgs_iterations: p.pgs_iterations,
        num_internal_stabilization_iterations: p.stabilization_iterations,
        normalized_prediction_distance: p.prediction_distance_m / p.length_unit_m,
        max_ccd_substeps: p.ccd_substeps,
        contact_recycling: p.contact_recycling,
        length_unit: p.length_unit_m,
        ..IntegrationParameters::default()
    }
}

impl Scene {
    /// Validates `config` (every field, then reachability) and builds the
    /// scene with the fingertips (`hand.fingertip_shape`) on their first
    /// contacts, at rest.
    pub fn new(config: &SimConfig) -> Result<Self, ConfigError> {
        Self::with_fingertip(config, config.hand.fingertip_shape)
    }

    /// [`Scene::new`] with the Stanford/JPL fingertips of `shape` whatever
    /// `hand.fingertip_shape` says (the planar layout's are unchanged).
    pub fn with_fingertip(config: &SimConfig, shape: FingertipShape) -> Result<Self, ConfigError> {
        let section = config.validate_fields()?;
        let setup = hand_setup(config, &section)?;
        let mut world = PhysicsWorld::new();
        world.gravity = array_to_glam(config.physics.gravity_m_s2);
        world.integration_parameters = integration_parameters(config);

        let (bar, bar_collider) = Self::insert_bar(&mut world, config, &section)?;
        let fingers = [0, 1, 2].map(|i| Self::insert_finger(&mut world, config, &setup, i, shape));
        Ok(Self {
            world,
            bar,
            bar_collider,
            fingers,
            setup,
            section,
            config: config.clone(),
            torques: [[0.0; 3]; 3],
            bar_moment: Vector3::zeros(),
            steps: 0,
        })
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
            let body =
                world.insert_body(RigidBodyBuilder::dynamic().pose(base_pose).can_sleep(false));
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
                let point =
                    h.layout == HandLayoutKind::StanfordJpl && shape == FingertipShape::Point;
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
            // Joint j sits at the parent's link-(j-1) vector, in the
            // parent's frame; the child's frame starts at the joint.
            let anchor = if j == 0 {
                Vector::ZERO
            } else {
                to_glam(&finger.joints[j - 1].link)
            };
            let revolute = RevoluteJointBuilder::new(to_glam(&joint.axis))
                .local_anchor1(anchor)
                .local_anchor2(Vector::ZERO)
                .contacts_enabled(false);
            let handle = world
                .multibody_joints
                .insert(parent, body, revolute, true)
                .expect("a new link always joins its finger's chain");
            joints.push(handle);
            links[j] = body;
            parent = body;
        }
        let joints: [MultibodyJointHandle; 3] = [joints[0], joints[1], joints[2]];
        Self::pose_finger(world, &joints, &setup.initial_joint_angles[i], config);
        FingerBodies {
            links,
            joints,
            tip_colliders,
            link_colliders: [link_colliders[0], link_colliders[1]],
        }
    }

    /// Puts the chain at joint angles `q`, at rest, and sets its damping
    /// and armature.
    fn pose_finger(
        world: &mut PhysicsWorld,
        joints: &[MultibodyJointHandle; 3],
        q: &[f32; 3],
        config: &SimConfig,
    ) {
        let Some((mb, _)) = world.multibody_joints.get_mut(joints[0]) else {
            return;
        };
        // The first forward kinematics fixes the root's type (a fixed base
        // has no degrees of freedom); before it the base counts as free.
        mb.forward_kinematics(&world.bodies, true);
        let mut disp = vec![0.0; mb.ndofs()];
        for (k, link) in mb.links().enumerate().skip(1) {
            if let Some(d) = disp.get_mut(link.assembly_id()) {
                *d = q[k - 1];
            }
        }
        mb.apply_displacements(&disp);
        mb.damping_mut().fill(config.hand.joint_damping_nms);
        mb.armature_mut().fill(config.hand.joint_armature_kgm2);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&world.bodies, false);
        mb.update_rigid_bodies(&mut world.bodies, true);
    }

    /// Sets the joint torques (N m, thumb first, joint 1 first), held until
    /// changed.
    pub fn set_joint_torques(&mut self, torques: &[[f32; 3]; 3]) {
        self.torques = *torques;
    }

    /// The joint torques being applied, N m.
    pub fn joint_torques(&self) -> [[f32; 3]; 3] {
        self.torques
    }

    fn apply_torques(&mut self) {
        for (f, finger) in self.fingers.iter().enumerate() {
            for &link in &finger.links {
                if let Some(rb) = self.world.bodies.get_mut(link) {
                    rb.reset_torques(false);
                }
            }
            for j in 0..3 {
                let tau = self.torques[f][j];
                if tau == 0.0 || !tau.is_finite() {
                    continue;
                }
                let Some(child) = self.world.bodies.get(finger.links[j]) else {
                    continue;
                };
                let axis =
                    *child.rotation() * to_glam(&self.setup.geometry.fingers[f].joints[j].axis);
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
    }

    /// Sets an external moment on the bar (world, N m), held until changed:
    /// a disturbance for showing which grasps resist yaw. Zero by default.
    pub fn set_bar_moment(&mut self, moment: Vector3<f32>) {
        self.bar_moment = moment;
    }

    /// Advances the physics by one step.
    pub fn step(&mut self) {
        self.apply_torques();
        if let Some(rb) = self.world.bodies.get_mut(self.bar) {
            rb.reset_torques(false);
            if self.bar_moment.iter().all(|m| m.is_finite()) && self.bar_moment != Vector3::zeros()
            {
                rb.add_torque(to_glam(&self.bar_moment), true);
            }
        }
        self.world.step();
        self.steps += 1;
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.steps as f64 * f64::from(self.config.physics.dt_s)
    }

    /// Physics step, s.
    pub fn dt_s(&self) -> f32 {
        self.config.physics.dt_s
    }

    /// The configuration the scene was built from.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The hand as built.
    pub fn setup(&self) -> &HandSetup {
        &self.setup
    }

    /// The bar's cross-section.
    pub fn section(&self) -> &BarSection {
        &self.section
    }

    /// Ground truth: the bar's pose and velocity (never for the
    /// controller).
    pub fn bar_pose(&self) -> BarPose {
        let rb = &self.world.bodies[self.bar];
        BarPose {
            position: to_na(rb.translation()),
            rotation: rotation_to_na(*rb.rotation()),
            linear_velocity: to_na(rb.linvel()),
            angular_velocity: to_na(rb.angvel()),
        }
    }

    /// What the hand's joint sensors read.
    pub fn joint_sensors(&self) -> JointSensors {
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
        JointSensors {
            angles: q,
            velocities: qd,
            tendon_tensions_n: None,
        }
    }

    /// World position of finger `f`'s nominal fingertip point (ground
    /// truth from rapier's link pose).
    pub fn tip_position(&self, f: usize) -> Vector3<f32> {
        let rb = &self.world.bodies[self.fingers[f].links[2]];
        let link = to_glam(&self.setup.geometry.fingers[f].joints[2].link);
        to_na(rb.position().transform_point(link))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_physics_keeps_rapiers_own_solver_and_contact_settings() {
        // The speed settings' defaults are rapier's, bit for bit, so that
        // naming them changed no run.
        let ours = integration_parameters(&SimConfig::default());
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
        assert_eq!(ours.contact_recycling, rapier.contact_recycling);
        assert_eq!(
            ours.prediction_distance().to_bits(),
            rapier.prediction_distance().to_bits()
        );
        // A setting reaches rapier.
        let mut config = SimConfig::default();
        config.physics.ccd_substeps = 0;
        config.physics.pgs_iterations = 3;
        let p = integration_parameters(&config);
        assert_eq!((p.max_ccd_substeps, p.num_internal_pgs_iterations), (0, 3));
    }

    #[test]
    fn rapier_chain_matches_core_kinematics_at_the_initial_posture() {
        for (mode, layout) in crate::config::TEST_HANDS {
            let scene = Scene::new(&SimConfig::for_layout(mode, layout)).unwrap();
            let JointSensors {
                angles: q,
                velocities: qd,
                ..
            } = scene.joint_sensors();
            for f in 0..3 {
                let q0 = scene.setup.initial_joint_angles[f];
                for j in 0..3 {
                    assert!(
                        (q[f][j] - q0[j]).abs() < 1e-6,
                        "{mode} finger {f} joint {j}: {} vs {}",
                        q[f][j],
                        q0[j]
                    );
                    assert_eq!(qd[f][j], 0.0);
                }
                let core_tip = scene.setup.geometry.fingers[f].kinematics(&q0).unwrap().tip;
                assert!(
                    (scene.tip_position(f) - core_tip).norm() < 1e-5,
                    "{mode} finger {f}"
                );
                let (mb, _) = scene
                    .world
                    .multibody_joints
                    .get(scene.fingers[f].joints[0])
                    .unwrap();
                assert_eq!(mb.ndofs(), 3);
            }
        }
    }

    #[test]
    fn a_joint_torque_turns_its_joint_the_right_way_and_only_it_directly() {
        let mut c = SimConfig::default();
        // Fingertips 5 mm off the bar: free fingers.
        c.hand.placement_offset_m = [[0.0, -0.005, 0.0], [0.0, 0.005, 0.0], [0.0, 0.005, 0.0]];
        let mut scene = Scene::new(&c).unwrap();
        let q0 = scene.joint_sensors().angles;
        let mut tau = [[0.0; 3]; 3];
        tau[0][2] = 1e-3;
        scene.set_joint_torques(&tau);
        for _ in 0..20 {
            scene.step();
        }
        let JointSensors {
            angles: q,
            velocities: qd,
            ..
        } = scene.joint_sensors();
        // A positive torque on joint 3 speeds joint 3 positively; the
        // reaction on link 2 turns joint 2 the other way.
        assert!(qd[0][2] > 0.0 && q[0][2] > q0[0][2], "{:?}", qd[0]);
        assert!(qd[0][1] < 0.0, "{:?}", qd[0]);
        // The other fingers never moved.
        assert_eq!(q[1], q0[1]);
    }
}
