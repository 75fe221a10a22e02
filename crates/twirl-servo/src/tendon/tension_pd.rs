//! The per-tendon PD tension servo (the paper's 100 Hz level).

use nalgebra::Vector4;

use super::error::TendonError;

/// Gains of the tension servo, the same for each tendon.
///
/// The motor command is a motor torque,
/// `tau_m = r_c (T_d + k_p e + k_d de/dt)`, `e = T_d - T`: the feedforward
/// `r_c T_d` holds the desired tension on a capstan of radius `r_c`, and the
/// proportional gain is set high (the paper: "to minimize the effects of
/// motor stiction"). Defaults are starting points for the simulator to tune.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionPdGains {
    /// Capstan (motor pulley) radius `r_c`, in metres (> 0).
    pub capstan_radius_m: f32,
    /// Proportional gain on the tension error, dimensionless (N per N).
    pub kp: f32,
    /// Derivative gain on the tension error, in seconds (N per N/s).
    pub kd_s: f32,
    /// Magnitude limit of the motor torque command, in N m (> 0).
    pub max_motor_torque_nm: f32,
}

impl Default for TensionPdGains {
    fn default() -> Self {
        Self {
            capstan_radius_m: 0.006,
            kp: 4.0,
            kd_s: 0.01,
            max_motor_torque_nm: 0.5,
        }
    }
}

impl TensionPdGains {
    /// Checks every gain is finite, `kp`, `kd_s` >= 0, the radius and the
    /// limit > 0.
    pub fn validate(&self) -> Result<(), TendonError> {
        let checks = [
            ("capstan_radius_m", self.capstan_radius_m, true),
            ("kp", self.kp, false),
            ("kd_s", self.kd_s, false),
            ("max_motor_torque_nm", self.max_motor_torque_nm, true),
        ];
        for (name, value, strict) in checks {
            let ok = value.is_finite() && if strict { value > 0.0 } else { value >= 0.0 };
            if !ok {
                return Err(TendonError::Gain { name, value });
            }
        }
        Ok(())
    }
}

/// The PD tension servo of one finger's four tendons.
///
/// Each tendon is servoed alone: the coupling through the joints is
/// ignored, as in the paper (after Salisbury and Craig, 1982), which is
/// what limits the finger's bandwidth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionServo {
    gains: TensionPdGains,
    /// The last tension error, once there is one.
    last_error_n: Option<Vector4<f32>>,
}

impl TensionServo {
    /// A servo with these gains.
    pub fn new(gains: TensionPdGains) -> Result<Self, TendonError> {
        gains.validate()?;
        Ok(Self {
            gains,
            last_error_n: None,
        })
    }

    /// The gains.
    pub fn gains(&self) -> &TensionPdGains {
        &self.gains
    }

    /// Forgets the last error (the next step has no derivative term).
    pub fn reset(&mut self) {
        self.last_error_n = None;
    }

    /// One step: motor torque commands (N m, each within the limit) from
    /// desired and measured tensions (N) after `dt_s` seconds. The first
    /// step after construction or [`TensionServo::reset`] has no derivative
    /// term. On an error the state is unchanged.
    ///
    /// # Errors
    /// [`TendonError::ServoInput`] for a non-finite tension or a `dt_s`
    /// not finite and positive; [`TendonError::ServoOverflow`] when finite
    /// inputs overflow into a command with no sign.
    pub fn step(
        &mut self,
        desired_n: &Vector4<f32>,
        measured_n: &Vector4<f32>,
        dt_s: f32,
    ) -> Result<Vector4<f32>, TendonError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(TendonError::ServoInput {
                name: "dt_s",
                tendon: 0,
                value: dt_s,
            });
        }
        for (name, values) in [("desired_n", desired_n), ("measured_n", measured_n)] {
            if let Some((tendon, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite())
            {
                return Err(TendonError::ServoInput {
                    name,
                    tendon,
                    value,
                });
            }
        }
        let g = &self.gains;
        let error = desired_n - measured_n;
        let rate = match self.last_error_n {
            Some(last) => (error - last) / dt_s,
            None => Vector4::zeros(),
        };
        let pull_n = desired_n + error * g.kp + rate * g.kd_s;
        // Finite inputs can still overflow (a tension error beyond f32, a
        // derivative over a tiny dt_s); infinities clamp to the limit, but
        // inf - inf or inf * 0 leaves no sign to clamp.
        if let Some(tendon) = pull_n.iter().position(|p| p.is_nan()) {
            return Err(TendonError::ServoOverflow { tendon });
        }
        self.last_error_n = Some(error);
        let limit = g.max_motor_torque_nm;
        Ok(pull_n.map(|pull_n| (g.capstan_radius_m * pull_n).clamp(-limit, limit)))
    }
}
