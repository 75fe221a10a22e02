//! The three-finger servo tick: joint angles and set points in, torques out.

use nalgebra::Vector3;
use twirl_core::finger::{FingerChain, FingerKinematics, HandGeometry};
use twirl_core::finite::check_entries;
use twirl_core::spherical::{SphericalForce, SphericalFrame, spherical_force};

use super::error::{ForceServoSetupError, ServoConfigError, ServoError, ServoErrorKind};
use super::sensing::ObjectEstimate;
use super::setpoint::{DampingReference, DistalHold, FingerSetpoint, Origin};

/// What the servo reads each tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandInput {
    /// Joint angles of each finger, rad.
    pub joint_angles: [[f32; 3]; 3],
    /// Joint velocities of each finger, rad/s.
    pub joint_velocities: [[f32; 3]; 3],
    /// An object-pose estimate, needed only by [`Origin::ObjectCentre`].
    pub object: Option<ObjectEstimate>,
}

impl HandInput {
    /// Angles and velocities, no estimates.
    pub fn new(joint_angles: [[f32; 3]; 3], joint_velocities: [[f32; 3]; 3]) -> Self {
        Self {
            joint_angles,
            joint_velocities,
            object: None,
        }
    }
}

/// Where the fingers are this tick: forward kinematics, Jacobians and
/// fingertip velocities `J q'`. The gait reads these (its only sense of the
/// fingers' positions) before the forces are computed from them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandPose {
    /// Each finger's kinematics (fingertip, Jacobian, axes).
    pub kinematics: [FingerKinematics; 3],
    /// Each fingertip's world velocity, m/s.
    pub fingertip_velocities: [Vector3<f32>; 3],
    /// Each finger's joint velocities, rad/s.
    pub joint_velocities: [Vector3<f32>; 3],
}

impl HandPose {
    /// The fingertips (the servo's nominal contact points), world, m.
    pub fn fingertips(&self) -> [Vector3<f32>; 3] {
        self.kinematics.map(|k| k.tip)
    }
}

/// One finger's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerOutput {
    /// Joint torques, N m: `J^T F_s` (eq 20), plus `W^T M` with a distal
    /// hold.
    pub torques: Vector3<f32>,
    /// F_s, the fingertip force commanded (eq 19, after the force limit),
    /// world, N.
    pub force: Vector3<f32>,
    /// Where the origin was this tick, world, m.
    pub origin: Vector3<f32>,
    /// The spherical steps (eqs 15-19) before the force limit.
    pub spherical: SphericalForce,
}

/// The tick's result for the three fingers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandOutput {
    /// Per finger.
    pub fingers: [FingerOutput; 3],
}

impl HandOutput {
    /// The joint torques of each finger, N m.
    pub fn torques(&self) -> [Vector3<f32>; 3] {
        self.fingers.map(|f| f.torques)
    }
}

/// The servo's own settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoConfig {
    /// Largest fingertip force commanded, N: F_s is scaled down to it (the
    /// planar hand is capped at 5 N; keeps a finger far from its set point
    /// from slamming).
    pub max_force_n: f32,
}

impl Default for ServoConfig {
    fn default() -> Self {
        Self { max_force_n: 5.0 }
    }
}

/// The three-finger spherical force servo (eqs 14-20).
///
/// Stateless between ticks: every origin and transform is recomputed from
/// the tick's joint angles. No allocation, no dynamic dispatch: usable from
/// an interrupt handler.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceServo {
    hand: HandGeometry,
    config: ServoConfig,
    /// The fingers' closed-form kinematics for
    /// [`tick_torques`](Self::tick_torques), when all three have one.
    pub(super) chains: Option<[FingerChain; 3]>,
}

impl ForceServo {
    /// A servo for `hand`; checks the geometry and the configuration once,
    /// so ticks need not.
    pub fn new(hand: HandGeometry, config: ServoConfig) -> Result<Self, ForceServoSetupError> {
        hand.validate().map_err(ForceServoSetupError::Hand)?;
        if !(config.max_force_n.is_finite() && config.max_force_n > 0.0) {
            return Err(ForceServoSetupError::Config(ServoConfigError {
                field: "max_force_n",
                value: config.max_force_n,
            }));
        }
        let [a, b, c] = hand.fingers.each_ref().map(FingerChain::new);
        let chains = a.zip(b).zip(c).map(|((a, b), c)| [a, b, c]);
        Ok(Self {
            hand,
            config,
            chains,
        })
    }

    /// The hand.
    pub fn hand(&self) -> &HandGeometry {
        &self.hand
    }

    /// The configuration.
    pub fn config(&self) -> &ServoConfig {
        &self.config
    }

    /// One servo tick: [`Self::sense`] then [`Self::forces`].
    pub fn tick(
        &self,
        input: &HandInput,
        setpoints: &[FingerSetpoint; 3],
    ) -> Result<HandOutput, ServoError> {
        let pose = self.sense(input)?;
        self.forces(&pose, input.object.as_ref(), setpoints)
    }

    /// Forward kinematics, Jacobians and fingertip velocities of the three
    /// fingers.
    pub fn sense(&self, input: &HandInput) -> Result<HandPose, ServoError> {
        let [a, b, c] = [0, 1, 2].map(|finger| {
            let fail = |kind| ServoError { finger, kind };
            let (geometry, q, qd) = (
                &self.hand.fingers[finger],
                &input.joint_angles[finger],
                Vector3::from(input.joint_velocities[finger]),
            );
            check_entries("joint_velocities", qd.iter()).map_err(|e| fail(e.into()))?;
            let k = geometry
                .kinematics(q)
                .map_err(|e| fail(ServoErrorKind::Kinematics(e)))?;
            Ok((k, k.jacobian * qd, qd))
        });
        let [a, b, c] = [a?, b?, c?];
        Ok(HandPose {
            kinematics: [a.0, b.0, c.0],
            fingertip_velocities: [a.1, b.1, c.1],
            joint_velocities: [a.2, b.2, c.2],
        })
    }

    /// Eqs 14-20 for each finger about its origin, from a sensed pose.
    pub fn forces(
        &self,
        pose: &HandPose,
        object: Option<&ObjectEstimate>,
        setpoints: &[FingerSetpoint; 3],
    ) -> Result<HandOutput, ServoError> {
        self.forces_at_contacts(pose, object, setpoints, &[None; 3])
    }

    /// [`Self::forces`] with each force applied where a tactile sensor
    /// found the contact: for a finger with a point in `contacts` (world,
    /// m, on its fingertip), tau = J'^T F with eq 22's J' at that point
    /// ([`FingerKinematics::at_contact_point`]) instead of eq 20's J at
    /// the assumed contact, so the force the fingertip exerts is the one
    /// commanded (eqs 21-22's error removed). The stiffness law (eqs
    /// 14-19) still acts on the nominal fingertip: the set points are
    /// planned for it (a landing target already allows for r_f), and
    /// moving the law's point by r_f would shift every stiffness force by
    /// K r_f. A finger with `None` keeps the assumed contact.
    ///
    /// Errors: as [`Self::forces`], and a non-finite contact point
    /// (`Kinematics`, field `"point"`).
    pub fn forces_at_contacts(
        &self,
        pose: &HandPose,
        object: Option<&ObjectEstimate>,
        setpoints: &[FingerSetpoint; 3],
        contacts: &[Option<Vector3<f32>>; 3],
    ) -> Result<HandOutput, ServoError> {
        let [a, b, c] = [0, 1, 2].map(|finger| {
            let contact = contacts[finger].as_ref();
            self.finger_force(finger, pose, object, &setpoints[finger], contact)
        });
        Ok(HandOutput {
            fingers: [a?, b?, c?],
        })
    }

    /// The origin of `setpoint` for `finger` this tick, and its velocity.
    pub fn resolve_origin(
        finger: usize,
        origin: &Origin,
        pose: &HandPose,
        object: Option<&ObjectEstimate>,
    ) -> Result<(Vector3<f32>, Vector3<f32>), ServoError> {
        let fail = |kind| ServoError { finger, kind };
        match *origin {
            Origin::World(p) => {
                check_entries("origin", p.iter()).map_err(|e| fail(e.into()))?;
                Ok((p, Vector3::zeros()))
            }
            Origin::Fingertip(index) => {
                match (
                    pose.kinematics.get(index),
                    pose.fingertip_velocities.get(index),
                ) {
                    (Some(other), Some(v)) if index != finger => Ok((other.tip, *v)),
                    _ => Err(fail(ServoErrorKind::OriginFinger { index })),
                }
            }
            Origin::ObjectCentre => {
                let object = object.ok_or(fail(ServoErrorKind::NoObjectEstimate))?;
                let centre = object.pose.translation.vector;
                check_entries("object", centre.iter())
                    .and_then(|()| check_entries("object", object.velocity.iter()))
                    .map_err(|e| fail(e.into()))?;
                Ok((centre, object.velocity))
            }
        }
    }

    fn finger_force(
        &self,
        finger: usize,
        pose: &HandPose,
        object: Option<&ObjectEstimate>,
        setpoint: &FingerSetpoint,
        contact: Option<&Vector3<f32>>,
    ) -> Result<FingerOutput, ServoError> {
        let fail = |kind| ServoError { finger, kind };
        let k = &pose.kinematics[finger];
        let (origin, origin_velocity) =
            Self::resolve_origin(finger, &setpoint.origin, pose, object)?;
        let frame = SphericalFrame {
            origin,
            orientation: setpoint.orientation,
            origin_velocity: match setpoint.damping_reference {
                DampingReference::World => None,
                DampingReference::Origin => Some(origin_velocity),
            },
        };
        let spherical = spherical_force(
            &k.tip,
            &pose.fingertip_velocities[finger],
            &frame,
            &setpoint.spherical,
        )
        .map_err(|e| fail(ServoErrorKind::Spherical(e)))?;
        let force = limit_norm(spherical.force, self.config.max_force_n);
        let sensed;
        let at = match contact {
            Some(point) => {
                sensed = k
                    .at_contact_point(point)
                    .map_err(|e| fail(ServoErrorKind::Kinematics(e)))?;
                &sensed
            }
            None => k,
        };
        let torques = match &setpoint.distal {
            None => at.joint_torques(&force),
            Some(hold) => {
                let omega = k.angular_jacobian() * pose.joint_velocities[finger];
                let moment = distal_moment(hold, &k.distal_direction, &omega)
                    .map_err(|(field, value)| fail(ServoErrorKind::Input { field, value }))?;
                at.wrench_torques(&force, &moment)
            }
        }
        .map_err(|e| fail(ServoErrorKind::Kinematics(e)))?;
        Ok(FingerOutput {
            torques,
            force,
            origin,
            spherical,
        })
    }
}

/// `v` (finite) scaled down to norm `max` if longer.
#[inline]
fn limit_norm(v: Vector3<f32>, max: f32) -> Vector3<f32> {
    let n2 = v.norm_squared();
    if n2 <= max * max {
        v
    } else if n2.is_finite() {
        v * (max / libm::sqrtf(n2))
    } else {
        // The square of a finite force above 1.8e19 N overflows f32:
        // divide by the largest component first.
        let unit = v / v.amax();
        unit * (max / libm::sqrtf(unit.norm_squared()))
    }
}

/// The distal hold's moment, N m (see [`DistalHold`]).
fn distal_moment(
    hold: &DistalHold,
    distal: &Vector3<f32>,
    omega: &Vector3<f32>,
) -> Result<Vector3<f32>, (&'static str, f32)> {
    distal_checks(hold)?;
    Ok(
        distal.cross(&hold.direction) * hold.stiffness_nm_per_rad
            - omega * hold.damping_nms_per_rad,
    )
}

/// The distal hold's gains finite and >= 0, its direction finite; else the
/// first bad field and its value.
pub(super) fn distal_checks(hold: &DistalHold) -> Result<(), (&'static str, f32)> {
    let checks = [
        ("distal.stiffness_nm_per_rad", hold.stiffness_nm_per_rad),
        ("distal.damping_nms_per_rad", hold.damping_nms_per_rad),
    ];
    for (field, value) in checks {
        if !(value.is_finite() && value >= 0.0) {
            return Err((field, value));
        }
    }
    check_entries("distal.direction", hold.direction.iter()).map_err(|e| (e.field, e.value))
}
