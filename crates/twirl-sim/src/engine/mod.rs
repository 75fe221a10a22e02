//! The physics engines behind [`Scene`](crate::Scene): the only code that
//! touches rapier, and the boundary between its glam types and twirl-core's
//! nalgebra ones ([`convert`]).
//!
//! - [`spatial`]: rapier3d. 3D mode, and planar mode by default
//!   (`physics.planar_engine = "rapier3d"`: the bar's rotation locked to
//!   the twirling plane in a 3D scene, its z translation free, so that
//!   gravity along the bar is carried by friction).
//! - [`planar`]: rapier2d, `physics.planar_engine = "rapier2d"`: the same
//!   hand and bar in the twirling plane, about twice as fast (the crate
//!   docs' "Planar mode" and "Speed").
//!
//! Both build the same bodies from the same [`HandSetup`] and answer the
//! same questions in twirl-core's units and frames: the bar's pose, the
//! joint sensors, each link's pose, the contact impulses on the bar. Joint
//! torques follow one rule in both: +tau on the child link, -tau on the
//! parent, about the joint's axis.

mod convert;
pub(crate) mod planar;
pub(crate) mod spatial;
mod tip_cover;

use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::config::SimConfig;
use crate::config_error::ConfigError;
use crate::hand_setup::HandSetup;
use crate::scene::{BarPose, FingertipShape};

/// The solver and contact settings of `config.physics` in the given
/// rapier's `IntegrationParameters` (the two engines' types differ, the
/// fields do not).
macro_rules! integration_parameters {
    ($rapier:ident, $config:expr) => {{
        let p = &$config.physics;
        let softness = $rapier::prelude::SpringCoefficients::new(
            p.contact_frequency_hz,
            p.contact_damping_ratio,
        );
        $rapier::prelude::IntegrationParameters {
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
            ..$rapier::prelude::IntegrationParameters::default()
        }
    }};
}
pub(crate) use integration_parameters;

/// Puts the chain of the multibody joint `$root` at joint angles `$q`
/// (rad, joint 1 first, in the engine's own sense), at rest, and sets its
/// damping and armature from `$config` (the same calls on either
/// rapier's types).
macro_rules! pose_finger {
    ($world:expr, $root:expr, $q:expr, $config:expr) => {{
        let world = &mut *$world;
        let q: &[f32; 3] = $q;
        if let Some((mb, _)) = world.multibody_joints.get_mut($root) {
            // The first forward kinematics fixes the root's type (a fixed
            // base has no degrees of freedom); before it the base counts
            // as free.
            mb.forward_kinematics(&world.bodies, true);
            let mut disp = vec![0.0; mb.ndofs()];
            for (k, link) in mb.links().enumerate().skip(1) {
                if let Some(d) = disp.get_mut(link.assembly_id()) {
                    *d = q[k - 1];
                }
            }
            mb.apply_displacements(&disp);
            mb.damping_mut().fill($config.hand.joint_damping_nms);
            mb.armature_mut().fill($config.hand.joint_armature_kgm2);
            mb.generalized_velocity_mut().fill(0.0);
            mb.forward_kinematics(&world.bodies, false);
            mb.update_rigid_bodies(&mut world.bodies, true);
        }
    }};
}
pub(crate) use pose_finger;

/// The inverse of a finger's joint-space inertia as rapier last solved with
/// it (links, armature and dt times the joint damping: the multibody's
/// augmented mass), 1/(kg m^2), in twirl-core's joint order and sense
/// (`$signs`: each joint's engine sense); `None` before the first step or
/// for a chain other than three free joints. The same calls on either
/// rapier's types.
macro_rules! inverse_joint_inertia {
    ($world:expr, $joints:expr, $signs:expr) => {{
        let world = &$world;
        let joints: &[_; 3] = $joints;
        let signs: [f32; 3] = $signs;
        (|| {
            let (mb, _) = world.multibody_joints.get(joints[0])?;
            let lu = mb.inv_augmented_mass();
            if mb.ndofs() != 3 || lu.l().nrows() != 3 {
                return None;
            }
            let mut ids = [0_usize; 3];
            for (id, handle) in ids.iter_mut().zip(joints) {
                let (_, link) = world.multibody_joints.get(*handle)?;
                *id = mb.link(link)?.assembly_id();
            }
            let mut inverse = nalgebra::Matrix3::zeros();
            for c in 0..3 {
                let mut column = nalgebra::DVector::<f32>::zeros(3);
                column[ids[c]] = 1.0;
                if !lu.solve_mut(&mut column) {
                    return None;
                }
                for r in 0..3 {
                    inverse[(r, c)] = column[ids[r]] * signs[r] * signs[c];
                }
            }
            Some(inverse)
        })()
    }};
}
pub(crate) use inverse_joint_inertia;

/// Contact impulses on the bar from one finger's colliders over the last
/// step, summed over contact points, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ContactImpulses {
    /// Impulse on the bar, N s.
    pub impulse: Vector3<f32>,
    /// Contact points weighted by their normal impulses, m N s.
    pub weighted_point: Vector3<f32>,
    /// Inward normals (into the bar) weighted by their normal impulses.
    pub normals: Vector3<f32>,
    /// Sum of the normal impulses, N s.
    pub normal_impulse: f32,
    /// Points that carried a normal impulse.
    pub points: usize,
}

impl ContactImpulses {
    /// Adds one contact point at `point` (world, m): `on_bar` its impulse on
    /// the bar (N s), `inward` the unit normal into the bar and
    /// `normal_impulse` (N s, > 0) the weight of the point and the normal.
    pub fn add_point(
        &mut self,
        on_bar: Vector3<f32>,
        point: Vector3<f32>,
        inward: Vector3<f32>,
        normal_impulse: f32,
    ) {
        self.impulse += on_bar;
        self.weighted_point += point * normal_impulse;
        self.normals += inward * normal_impulse;
        self.normal_impulse += normal_impulse;
        self.points += 1;
    }
}

/// The rapier world of a scene.
pub(crate) enum Engine {
    /// rapier3d.
    Spatial(Box<spatial::SpatialWorld>),
    /// rapier2d, the twirling plane.
    Planar(Box<planar::PlanarWorld>),
}

impl Engine {
    /// Builds the bar and the hand at rest, fingertips on their first
    /// contacts.
    pub fn new(
        config: &SimConfig,
        setup: &HandSetup,
        section: &crate::bar_section::BarSection,
        shape: FingertipShape,
    ) -> Result<Self, ConfigError> {
        if config.uses_rapier2d() {
            planar::PlanarWorld::new(config, setup, section).map(|w| Engine::Planar(Box::new(w)))
        } else {
            spatial::SpatialWorld::new(config, setup, section, shape)
                .map(|w| Engine::Spatial(Box::new(w)))
        }
    }

    /// One physics step with joint torques `torques` (N m, thumb first)
    /// and the external moment `bar_moment` (world, N m) on the bar.
    pub fn step(&mut self, torques: &[[f32; 3]; 3], bar_moment: &Vector3<f32>) {
        match self {
            Engine::Spatial(w) => w.step(torques, bar_moment),
            Engine::Planar(w) => w.step(torques, bar_moment),
        }
    }

    /// The bar's pose and velocity.
    pub fn bar_pose(&self) -> BarPose {
        match self {
            Engine::Spatial(w) => w.bar_pose(),
            Engine::Planar(w) => w.bar_pose(),
        }
    }

    /// Joint angles (rad) and velocities (rad/s), thumb first.
    pub fn joint_state(&self) -> ([[f32; 3]; 3], [[f32; 3]; 3]) {
        match self {
            Engine::Spatial(w) => w.joint_state(),
            Engine::Planar(w) => w.joint_state(),
        }
    }

    /// World pose of finger `f`'s link `j` (twirl-core's link frame: origin
    /// at its joint).
    pub fn link_pose(&self, f: usize, j: usize) -> Option<Isometry3<f32>> {
        match self {
            Engine::Spatial(w) => w.link_pose(f, j),
            Engine::Planar(w) => w.link_pose(f, j),
        }
    }

    /// The axis ends (m) and radius (m) of finger `f`'s fingertip cylinder
    /// that touches the bar.
    pub fn fingertip_segment(&self, f: usize) -> Option<(Vector3<f32>, Vector3<f32>, f32)> {
        match self {
            Engine::Spatial(w) => w.fingertip_segment(f),
            Engine::Planar(w) => w.fingertip_segment(f),
        }
    }

    /// Impulses on the bar from finger `f`'s fingertip and from its links 1
    /// and 2, over the last step.
    pub fn contact_impulses(&self, f: usize) -> (ContactImpulses, ContactImpulses) {
        match self {
            Engine::Spatial(w) => w.contact_impulses(f),
            Engine::Planar(w) => w.contact_impulses(f),
        }
    }

    /// Finger `f`'s inverse joint-space inertia as the last step solved
    /// with it ([`inverse_joint_inertia`]); `None` before the first step.
    pub fn inverse_joint_inertia(&self, f: usize) -> Option<Matrix3<f32>> {
        match self {
            Engine::Spatial(w) => w.inverse_joint_inertia(f),
            Engine::Planar(w) => w.inverse_joint_inertia(f),
        }
    }

    /// Normal impulse between fingers `a` and `b` (any link or fingertip
    /// of one on any of the other) over the last step, N s.
    pub fn finger_pair_impulse(&self, a: usize, b: usize) -> f32 {
        match self {
            Engine::Spatial(w) => w.finger_pair_impulse(a, b),
            Engine::Planar(w) => w.finger_pair_impulse(a, b),
        }
    }

    /// Moves the bar by `by` (m, in the plane) without stepping.
    #[cfg(test)]
    pub fn shift_bar(&mut self, by: [f32; 2]) {
        match self {
            Engine::Spatial(w) => w.shift_bar(by),
            Engine::Planar(w) => w.shift_bar(by),
        }
    }

    /// Degrees of freedom of finger `f`'s chain.
    #[cfg(test)]
    pub fn finger_dofs(&self, f: usize) -> usize {
        match self {
            Engine::Spatial(w) => w.finger_dofs(f),
            Engine::Planar(w) => w.finger_dofs(f),
        }
    }
}
