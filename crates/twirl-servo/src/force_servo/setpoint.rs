//! One finger's set point for the spherical force servo.

use nalgebra::{Rotation3, Vector3};
use twirl_core::spherical::{
    SphericalCoords, SphericalError, SphericalFrame, SphericalSetpoint, spherical_to_cartesian,
};

/// Where a finger's spherical origin sits. Resolved to a world point afresh
/// every tick, as the paper requires when the origin rides on a finger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Origin {
    /// A fixed world point, m (or one the caller moves tick by tick).
    World(Vector3<f32>),
    /// Another finger's current fingertip (index 0-2, not the finger's own),
    /// from this tick's forward kinematics.
    Fingertip(usize),
    /// The object-centre estimate given with the tick's input
    /// ([`HandInput::object`](super::HandInput::object)).
    ObjectCentre,
}

/// Which velocity eq 19's damping acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DampingReference {
    /// The fingertip's own world velocity, as eq 19 prints it.
    #[default]
    World,
    /// The fingertip's velocity relative to its origin (a fingertip's from
    /// `J q'`, the object estimate's own, zero for a world point): a finger
    /// riding on a moving origin is then not dragged back.
    Origin,
}

/// A distal-link orientation hold, for a finger with a spare degree of
/// freedom: the planar stand-in's three in-plane links place the tip in the
/// plane with one joint to spare, which nothing else holds (the planar
/// hand steers it with a wrist moment). A Stanford/JPL finger has
/// no spare freedom: leave this off there, or it fights the tip servo.
///
/// Moment `M = k (d x d_target) - b w`, `d` the distal direction and `w`
/// its angular velocity, added as `tau += W^T M` (`W` the distal link's
/// angular Jacobian). Restoring for errors below 90 degrees, with no trig.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistalHold {
    /// The distal link direction to hold, unit, world.
    pub direction: Vector3<f32>,
    /// Stiffness, N m per rad (>= 0).
    pub stiffness_nm_per_rad: f32,
    /// Damping, N m s per rad (>= 0).
    pub damping_nms_per_rad: f32,
}

/// Everything the servo holds one finger to: the paper's set point (origin,
/// orientation of the spherical frame, r_o, theta_o, phi_o, bias F_o,
/// stiffness, damping) and two choices the paper leaves open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerSetpoint {
    /// The spherical origin.
    pub origin: Origin,
    /// World to frame rotation; the frame's z is the polar axis. The
    /// identity puts it on world z, the bar's axis: twirling at phi = 90
    /// degrees. Turning it is how twirling becomes pitching.
    pub orientation: Rotation3<f32>,
    /// r_o, theta_o, phi_o, bias, stiffness and damping (eqs 15-16, 19).
    pub spherical: SphericalSetpoint,
    /// What the damping acts on.
    pub damping_reference: DampingReference,
    /// An optional distal-link hold (planar stand-in only).
    pub distal: Option<DistalHold>,
}

impl FingerSetpoint {
    /// A set point about `origin` in the world's axes, damping as eq 19
    /// prints it, no distal hold.
    pub fn new(origin: Origin, spherical: SphericalSetpoint) -> Self {
        Self {
            origin,
            orientation: Rotation3::identity(),
            spherical,
            damping_reference: DampingReference::World,
            distal: None,
        }
    }

    /// Eq. 14 inverted: the Cartesian point the set point holds the
    /// fingertip to, for an origin at `origin_m` (world):
    /// `origin - R^T (r_o u(theta_o, phi_o))`, u the unit vector along r
    /// (fingertip to origin).
    ///
    /// Uses a sine and cosine of each angle: for logging, gait transitions
    /// and tests, not the servo tick.
    ///
    /// # Errors
    /// The set point's [validation](SphericalSetpoint::validate) errors, a
    /// non-finite `origin_m` or orientation, or a target that overflows.
    pub fn cartesian_target(
        &self,
        origin_m: &Vector3<f32>,
    ) -> Result<Vector3<f32>, SphericalError> {
        let frame = SphericalFrame::at(*origin_m).with_orientation(self.orientation);
        frame.point_at(&self.target_coords()?)
    }

    /// The point the set point holds the fingertip to, for an origin at
    /// `origin_m` and the fingertip at `fingertip_m` (world, m): in each
    /// spherical component with a stiffness, the target's coordinate; in a
    /// component without one, where the fingertip is now, since only the
    /// bias acts there and the target's coordinate pulls on nothing. With
    /// every stiffness set it is [`Self::cartesian_target`]. Trig as there.
    ///
    /// # Errors
    /// As [`Self::cartesian_target`], and a non-finite `fingertip_m`.
    pub fn held_point(
        &self,
        origin_m: &Vector3<f32>,
        fingertip_m: &Vector3<f32>,
    ) -> Result<Vector3<f32>, SphericalError> {
        let frame = SphericalFrame::at(*origin_m).with_orientation(self.orientation);
        let target = self.target_coords()?;
        let k = &self.spherical.stiffness;
        if k.iter().all(|&k| k > 0.0) {
            return frame.point_at(&target);
        }
        let now = frame.coords_of(fingertip_m, target.theta())?;
        let pick = |k: f32, target: f32, now: f32| if k > 0.0 { target } else { now };
        let held = SphericalCoords::from_angles(
            pick(k.x, target.r(), now.r()).max(twirl_core::spherical::MIN_RADIUS_M),
            pick(k.y, target.theta(), now.theta()),
            pick(k.z, target.phi(), now.phi()),
        )?;
        frame.point_at(&held)
    }

    /// Eq. 18 at the target: the bias force F_o as a world vector
    /// (`R^T K_s F_o`, K_s at the target): the force the finger exerts when
    /// it sits on its target. Trig as in [`Self::cartesian_target`].
    ///
    /// # Errors
    /// As [`Self::cartesian_target`].
    pub fn cartesian_bias(&self) -> Result<Vector3<f32>, SphericalError> {
        let k_s = spherical_to_cartesian(&self.target_coords()?);
        let frame = SphericalFrame::at(Vector3::zeros()).with_orientation(self.orientation);
        frame.validate()?;
        let bias = frame.to_world(&(k_s * self.spherical.bias));
        if bias.iter().all(|v| v.is_finite()) {
            Ok(bias)
        } else {
            Err(SphericalError::Overflow { field: "bias" })
        }
    }

    /// The target in the set point's own frame, after validating it.
    fn target_coords(&self) -> Result<SphericalCoords, SphericalError> {
        self.spherical.validate()?;
        let s = &self.spherical;
        // r_o = 0 puts the target on the origin; any direction serves.
        SphericalCoords::from_angles(
            s.r_o.max(twirl_core::spherical::MIN_RADIUS_M),
            s.theta_o,
            s.phi_o,
        )
    }
}
