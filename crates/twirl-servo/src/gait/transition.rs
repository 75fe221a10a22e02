//! Continuity across a change of operation: the commanded Cartesian target
//! and force move smoothly even where the origin jumps to another finger.
//!
//! At the change the previous command is re-expressed about the new origin:
//! its Cartesian target becomes (r_o, theta_o, phi_o) about the new origin
//! and its Cartesian bias (K_s F_o at the target) becomes spherical
//! components in the new frame at that same point. Over the ramp time the
//! set point then blends, coordinate by coordinate in the new frame, from
//! that start to the new operation's own (moving) set point. At the change
//! the target and bias are those of the previous command; after, they move
//! continuously. Only the stiffness's axes turn at once (they are the new
//! frame's); with the fingertip on its target that force is small.

use nalgebra::{Rotation3, Vector3};
use twirl_core::angle::wrap_angle;
use twirl_core::spherical::{SphericalSetpoint, cartesian_to_spherical};

use super::plan::{coords_of, smoothstep};
use crate::force_servo::FingerSetpoint;

/// A blend in progress: where it starts, about the new origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Blend {
    pub start: SphericalSetpoint,
    pub elapsed: f32,
}

impl Blend {
    /// The previous command `last` (its origin now at `last_origin`)
    /// re-expressed about `new_origin`. `None` when the old target sits on
    /// the new origin (no direction): the new set point then starts at once.
    pub fn from_command(
        last: &FingerSetpoint,
        last_origin: &Vector3<f32>,
        new_origin: &Vector3<f32>,
        orientation: &Rotation3<f32>,
    ) -> Option<Self> {
        let target = last.cartesian_target(last_origin).ok()?;
        let bias_world = last.cartesian_bias().ok()?;
        let c = coords_of(&target, new_origin, orientation, "blend").ok()?;
        let bias = cartesian_to_spherical(&c, &(orientation * bias_world)).ok()?;
        Some(Self {
            start: SphericalSetpoint {
                r_o: c.r(),
                theta_o: c.theta(),
                phi_o: c.phi(),
                bias,
                ..last.spherical
            },
            elapsed: 0.0,
        })
    }

    /// A start at the fingertip `tip` with no force (the gait's first tick).
    pub fn from_rest(
        tip: &Vector3<f32>,
        new_origin: &Vector3<f32>,
        orientation: &Rotation3<f32>,
        gains: &SphericalSetpoint,
    ) -> Option<Self> {
        let c = coords_of(tip, new_origin, orientation, "blend").ok()?;
        Some(Self {
            start: SphericalSetpoint {
                r_o: c.r(),
                theta_o: c.theta(),
                phi_o: c.phi(),
                bias: Vector3::zeros(),
                ..*gains
            },
            elapsed: 0.0,
        })
    }

    /// The blend of the start and `to` after `elapsed` of `duration`
    /// (theta the short way round).
    pub fn mix(&self, to: &SphericalSetpoint, duration: f32) -> SphericalSetpoint {
        let s = if duration > 0.0 {
            smoothstep(self.elapsed / duration)
        } else {
            1.0
        };
        let a = &self.start;
        let lerp = |x: f32, y: f32| x + (y - x) * s;
        SphericalSetpoint {
            r_o: lerp(a.r_o, to.r_o),
            theta_o: a.theta_o + wrap_angle(to.theta_o - a.theta_o) * s,
            phi_o: lerp(a.phi_o, to.phi_o),
            bias: a.bias.lerp(&to.bias, s),
            stiffness: a.stiffness.lerp(&to.stiffness, s),
            damping: lerp(a.damping, to.damping),
        }
    }

    pub fn done(&self, duration: f32) -> bool {
        self.elapsed >= duration
    }
}
