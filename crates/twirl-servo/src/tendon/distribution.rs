//! Desired joint torques to tendon tensions within limits.

use nalgebra::{Vector3, Vector4};

use super::error::TendonError;
use super::routing::TendonRouting;

/// The range every tendon tension must stay in, in newtons.
///
/// The minimum keeps each tendon taut on its pulleys (a slack tendon loses
/// its routing); the maximum is what the tendon and its sensor take. The
/// paper gives neither: 1 N and 60 N are chosen for a finger whose joint
/// torques peak near 0.2 N m (measured in twirl-sim) on 5-7 mm pulleys.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionLimits {
    /// The minimum tension, in newtons (>= 0).
    pub min_n: f32,
    /// The maximum tension, in newtons (> `min_n`).
    pub max_n: f32,
}

impl Default for TensionLimits {
    fn default() -> Self {
        Self {
            min_n: 1.0,
            max_n: 60.0,
        }
    }
}

impl TensionLimits {
    /// Checks `0 <= min_n < max_n`, both finite.
    pub fn validate(&self) -> Result<(), TendonError> {
        if !(self.min_n.is_finite() && self.min_n >= 0.0) {
            return Err(TendonError::Limits {
                name: "min_n",
                value_n: self.min_n,
            });
        }
        if !(self.max_n.is_finite() && self.max_n > self.min_n) {
            return Err(TendonError::Limits {
                name: "max_n",
                value_n: self.max_n,
            });
        }
        Ok(())
    }
}

/// One finger's tendons: their routing and tension limits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FingerTendons {
    /// How the tendons drive the joints.
    pub routing: TendonRouting,
    /// The range each tension must stay in.
    pub limits: TensionLimits,
}

impl FingerTendons {
    /// The tensions that produce `torques_nm` exactly, with every tension at
    /// or above `limits.min_n` and the least such tensions: the
    /// minimum-norm solution plus just enough of the null vector `t0` to
    /// lift the slackest tendon to the minimum (one tendon sits at it).
    ///
    /// Adding more `t0` only raises every tension, so when this solution
    /// needs a tension above `limits.max_n` no solution within the limits
    /// exists: [`TendonError::TensionAboveMax`].
    pub fn tensions(&self, torques_nm: &Vector3<f32>) -> Result<Vector4<f32>, TendonError> {
        self.limits.validate()?;
        for (joint, &value_nm) in torques_nm.iter().enumerate() {
            if !value_nm.is_finite() {
                return Err(TendonError::Torque { joint, value_nm });
            }
        }
        let particular = self.routing.minimum_norm_tensions(torques_nm);
        let t0 = self.routing.null_tensions();
        let lift = particular
            .iter()
            .zip(t0.iter())
            .map(|(&t, &n)| (self.limits.min_n - t) / n)
            .fold(f32::NEG_INFINITY, f32::max);
        // The clamp only absorbs rounding at the slackest tendon.
        let tensions = (particular + t0 * lift).map(|t| t.max(self.limits.min_n));
        for (tendon, &tension_n) in tensions.iter().enumerate() {
            if tension_n.is_nan() || tension_n > self.limits.max_n {
                return Err(TendonError::TensionAboveMax {
                    tendon,
                    tension_n,
                    max_n: self.limits.max_n,
                });
            }
        }
        Ok(tensions)
    }
}
