//! A static pinch by the Jacobian-transpose force law (eq 20 through
//! twirl-core): the simplest controller that holds the bar, used to test
//! the scene before the twirling servo drives it.
//!
//! Each fingertip gets F = f_n n + K_n ((p0 - p).n) n + K_t (p0 - p)_t - k_v
//! v, with p the tip from twirl-core's forward kinematics of the sensed
//! joint angles, v = J qd, p0 and n the first contact's tip point and
//! inward normal. A finger on the bar has K_n = 0: it pushes with exactly
//! f_n along the normal. The planar layout's three joints make a
//! redundant planar chain, so a wrist moment M = k_w (phi0 - phi) - d_w
//! phi' about the joint axis holds the distal link's angle phi (the sum of
//! the joint angles) as well; tau = J^T F + J_w^T M. Only joint sensors are
//! read.

use nalgebra::Vector3;
use twirl_core::finger::HandGeometry;

use crate::config::HandLayoutKind;
use crate::hand_setup::HandSetup;
use crate::sensors::JointSensors;

/// Gains and forces of [`PinchHold`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinchGains {
    /// Force along each finger's inward normal, N (thumb first).
    pub normal_force: [f32; 3],
    /// Stiffness along the normal, N/m, per finger (0 for a pure force).
    pub normal_stiffness: [f32; 3],
    /// Stiffness across the normal, N/m.
    pub tangential_stiffness: f32,
    /// Fingertip damping, N s/m.
    pub damping: f32,
    /// Distal-link angle stiffness (planar layout), N m/rad.
    pub wrist_stiffness: f32,
    /// Distal-link angle damping (planar layout), N m s/rad.
    pub wrist_damping: f32,
}

impl Default for PinchGains {
    /// A 1 N pinch: the thumb against the two fingers at 0.5 N each.
    fn default() -> Self {
        Self {
            normal_force: [1.0, 0.5, 0.5],
            normal_stiffness: [0.0; 3],
            tangential_stiffness: 200.0,
            damping: 2.0,
            wrist_stiffness: 0.05,
            wrist_damping: 5e-4,
        }
    }
}

/// The Jacobian-transpose pinch.
#[derive(Debug, Clone, PartialEq)]
pub struct PinchHold {
    geometry: HandGeometry,
    planar: bool,
    targets: [Vector3<f32>; 3],
    normals: [Vector3<f32>; 3],
    wrist_targets: [f32; 3],
    /// Gains and forces.
    pub gains: PinchGains,
}

impl PinchHold {
    /// Holds each fingertip where `setup` first put it.
    pub fn new(setup: &HandSetup, layout: HandLayoutKind, gains: PinchGains) -> Self {
        let targets = [0, 1, 2].map(|f| {
            setup.geometry.fingers[f]
                .kinematics(&setup.initial_joint_angles[f])
                .map(|k| k.tip)
                .unwrap_or_else(|_| Vector3::zeros())
        });
        Self {
            geometry: setup.geometry,
            planar: layout == HandLayoutKind::Planar,
            targets,
            normals: setup.normals,
            wrist_targets: setup.initial_joint_angles.map(|q| q.iter().sum()),
            gains,
        }
    }

    /// Joint torques, N m, from the joint sensors alone.
    pub fn torques(&self, sensors: &JointSensors) -> [[f32; 3]; 3] {
        let g = &self.gains;
        [0, 1, 2].map(|f| {
            let q = sensors.angles[f];
            let qd = Vector3::from(sensors.velocities[f]);
            let Ok(k) = self.geometry.fingers[f].kinematics(&q) else {
                return [0.0; 3];
            };
            let n = self.normals[f];
            let error = self.targets[f] - k.tip;
            let along = error.dot(&n);
            let velocity = k.jacobian * qd;
            let force = n * (g.normal_force[f] + g.normal_stiffness[f] * along)
                + (error - n * along) * g.tangential_stiffness
                - velocity * g.damping;
            let moment = if self.planar {
                let axis = k.joint_axes[2];
                let phi: f32 = q.iter().sum();
                let phid: f32 = qd.iter().sum();
                axis * (g.wrist_stiffness * (self.wrist_targets[f] - phi) - g.wrist_damping * phid)
            } else {
                Vector3::zeros()
            };
            k.wrench_torques(&force, &moment)
                .map(Into::into)
                .unwrap_or([0.0; 3])
        })
    }
}
