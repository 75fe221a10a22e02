//! The servo tick's fast path: joint torques only, set points checked
//! beforehand, one cheap pass over the sensors.

use nalgebra::Vector3;
use twirl_core::finger::{ChainPosture, FingerChain, rotate, rotate_back};
use twirl_core::spherical::spherical_force_unchecked;
use twirl_core::trig::REDUCTION_LIMIT;

use super::checked::{CheckedSetpoints, sum_is_finite};
use super::error::ServoError;
use super::servo::{ForceServo, HandInput};
use super::setpoint::{DampingReference, Origin};

impl ForceServo {
    /// One servo tick, torques only, written into `torques` (N m, finger by
    /// finger): the torques of [`Self::tick`] for the same input and set
    /// points, to rounding, at a fraction of its cost (`benches/servo.rs`;
    /// on a Cortex-M4F, firmware/README.md).
    ///
    /// The set points were checked when they entered
    /// ([`CheckedSetpoints::new`]). The sensor values are checked here in
    /// one pass: every joint velocity finite and every joint angle within
    /// [`REDUCTION_LIMIT`] (one sum of the angles' squares and the rates
    /// times zero, so any NaN or infinity fails it), and the result once
    /// more before it is written. The equations are those of
    /// [`Self::tick`] in closed form: each finger's
    /// [`FingerChain`](twirl_core::finger::FingerChain), eqs 14-19 by
    /// [`spherical_force_unchecked`], the force limit, eq 20 (and the
    /// distal hold's `W^T M`).
    ///
    /// Whatever the fast path does not take (a check that fails, the
    /// fingertip on its origin or on the polar axis, a result that is not
    /// finite, a finger with no closed form) goes to [`Self::tick`], which
    /// returns the torques or names the error: the fast path adds no
    /// behaviour of its own.
    ///
    /// # Errors
    /// [`Self::tick`]'s, for the same input; `torques` is then left as it
    /// was.
    pub fn tick_torques(
        &self,
        input: &HandInput,
        setpoints: &CheckedSetpoints<'_>,
        torques: &mut [[f32; 3]; 3],
    ) -> Result<(), ServoError> {
        match self.fast_torques(input, setpoints) {
            Some(t) => {
                *torques = t;
                Ok(())
            }
            None => self.checked_torques(input, setpoints, torques),
        }
    }

    /// [`Self::tick`]'s torques into `torques`, or its error: out of line,
    /// so that the fast path's frame stays small.
    #[cold]
    #[inline(never)]
    fn checked_torques(
        &self,
        input: &HandInput,
        setpoints: &CheckedSetpoints<'_>,
        torques: &mut [[f32; 3]; 3],
    ) -> Result<(), ServoError> {
        *torques = self
            .tick(input, setpoints.setpoints())?
            .torques()
            .map(Into::into);
        Ok(())
    }

    /// The fast path, or `None` where [`Self::tick`] must decide.
    #[inline(always)]
    fn fast_torques(
        &self,
        input: &HandInput,
        setpoints: &CheckedSetpoints<'_>,
    ) -> Option<[[f32; 3]; 3]> {
        let chains = self.chains.as_ref()?;
        let (q, q_dot) = (&input.joint_angles, &input.joint_velocities);
        // One multiply-add a value: the squares of the angles, and the
        // rates times zero (zero when finite, NaN otherwise).
        let mut sum = 0.0;
        for (qf, rf) in q.iter().zip(q_dot) {
            for (a, r) in qf.iter().zip(rf) {
                sum += a * a;
                sum += r * 0.0;
            }
        }
        // False for any NaN, an infinite angle or rate, or an angle beyond
        // the bounded sine's range (a sum of squares at most the limit's
        // square bounds every angle by the limit).
        let in_range = sum <= REDUCTION_LIMIT * REDUCTION_LIMIT;
        if !in_range {
            return None;
        }
        let postures = [
            chains[0].posture(&q[0]),
            chains[1].posture(&q[1]),
            chains[2].posture(&q[2]),
        ];
        let tips = [postures[0].tip, postures[1].tip, postures[2].tip];
        let fingertips = Fingertips {
            tips: &tips,
            postures: &postures,
            rates: q_dot,
        };
        let t0 = self.finger_torques(0, &postures[0], &fingertips, input, setpoints)?;
        let t1 = self.finger_torques(1, &postures[1], &fingertips, input, setpoints)?;
        let t2 = self.finger_torques(2, &postures[2], &fingertips, input, setpoints)?;
        let sum = (t0.x + t0.y + t0.z) + (t1.x + t1.y + t1.z) + (t2.x + t2.y + t2.z);
        sum_is_finite(sum).then_some([t0.into(), t1.into(), t2.into()])
    }

    /// One finger's torques on the fast path, or `None`.
    #[inline(always)]
    fn finger_torques(
        &self,
        f: usize,
        posture: &ChainPosture,
        fingertips: &Fingertips<'_>,
        input: &HandInput,
        setpoints: &CheckedSetpoints<'_>,
    ) -> Option<Vector3<f32>> {
        let chains = self.chains.as_ref()?;
        let chain = chains.get(f)?;
        let s = setpoints.setpoints().get(f)?;
        let origin = match s.origin {
            Origin::World(p) => p,
            // By constant index, so that the tips need not sit in memory.
            Origin::Fingertip(0) => fingertips.tips[0],
            Origin::Fingertip(1) => fingertips.tips[1],
            Origin::Fingertip(2) => fingertips.tips[2],
            Origin::Fingertip(_) => return None,
            Origin::ObjectCentre => {
                let object = input.object.as_ref()?;
                let (c, v) = (&object.pose.translation.vector, &object.velocity);
                if !sum_is_finite(c.x + c.y + c.z + v.x + v.y + v.z) {
                    return None;
                }
                *c
            }
        };
        // In the finger's base frame: eq 19's damping and eq 20 are formed
        // there, and only a fingertip origin's velocity turns.
        let mut velocity = chain.tip_velocity_in_base(posture, fingertips.rates.get(f)?);
        if s.damping_reference == DampingReference::Origin {
            let origin_velocity = match s.origin {
                Origin::World(_) => None,
                // Formed here, by constant index, as the tips are picked.
                Origin::Fingertip(j) => match j {
                    0 => fingertips.velocity_in_world(chains, 0),
                    1 => fingertips.velocity_in_world(chains, 1),
                    2 => fingertips.velocity_in_world(chains, 2),
                    _ => return None,
                },
                Origin::ObjectCentre => Some(input.object.as_ref()?.velocity),
            };
            if let Some(v) = origin_velocity {
                velocity -= chain.to_base(&v);
            }
        }
        let mut r = origin - posture.tip;
        let rotated = *setpoints.rotated.get(f)?;
        let turn = s.orientation.matrix();
        if rotated {
            r = rotate(turn, &r);
        }
        let theta_o = *setpoints.theta_o.get(f)?;
        // Eq 19 as K_s F - k_v v: K_s F turned back from the frame's axes
        // and into the finger's base frame, where v is (turned to the
        // frame and back, k_v v is k_v v).
        let mut force = spherical_force_unchecked(&r, &s.spherical, theta_o)?;
        if rotated {
            force = rotate_back(turn, &force);
        }
        let mut force = chain.to_base(&force) - velocity * s.spherical.damping;
        let max_force = self.config().max_force_n;
        let n2 = force.norm_squared();
        if n2 > max_force * max_force {
            force *= max_force / twirl_fpu::sqrt(n2);
        }
        let mut tau = chain.joint_torques_in_base(posture, &force);
        if let Some(hold) = &s.distal {
            tau += chain.distal_hold_torques(
                posture,
                input.joint_velocities.get(f)?,
                &hold.direction,
                hold.stiffness_nm_per_rad,
                hold.damping_nms_per_rad,
            );
        }
        Some(tau)
    }
}

/// Every fingertip (world), posture and joint rates: where a finger's
/// origin may sit and how fast it moves.
struct Fingertips<'a> {
    tips: &'a [Vector3<f32>; 3],
    postures: &'a [ChainPosture; 3],
    rates: &'a [[f32; 3]; 3],
}

impl Fingertips<'_> {
    /// Finger `j`'s fingertip velocity in the world (m/s): called with a
    /// constant `j`, so that the postures need not sit in memory for an
    /// index chosen at run time.
    #[inline(always)]
    fn velocity_in_world(&self, chains: &[FingerChain; 3], j: usize) -> Option<Vector3<f32>> {
        let (chain, posture) = (chains.get(j)?, self.postures.get(j)?);
        Some(chain.tip_velocity(posture, self.rates.get(j)?))
    }
}
