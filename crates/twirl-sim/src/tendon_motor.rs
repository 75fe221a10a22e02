//! A simple motor and tendon: the plant under twirl-servo's tension servo.
//!
//! Each tendon runs from a motor's capstan (radius r_c) to the finger's
//! pulleys. Its tension is a spring's, `T = k_t (r_c theta_m - s)`, with
//! `s` the length the joints take up (`s = (A q)_i`, `A^T` the routing, so
//! that tension T_i does work `T^T A dq` on the joints). The motor's rotor
//! is taken as massless: its torque command `u`, the tendon's pull `r_c T`,
//! viscous friction `b omega` and Coulomb friction balance,
//!
//! ```text
//! b omega = u - r_c T - tau_c sgn(omega)          (moving)
//! omega = 0 while |u - r_c T| <= tau_s            (stuck: stiction)
//! dT/dt = k_t (r_c omega - ds/dt)
//! ```
//!
//! so while the motor turns, the tension follows its command to first
//! order,
//!
//! ```text
//! dT/dt = ((u - tau_c sgn omega) / r_c - T) / tau_T - k_t ds/dt,
//! tau_T = b / (k_t r_c^2),
//! ```
//!
//! and while it is stuck the tendon is a spring on the joints
//! (`dT/dt = -k_t ds/dt`). A stuck motor starts when the net drive
//! `|u - r_c T|` exceeds the breakaway torque tau_s, and stops when the
//! drive in its direction falls to tau_c. Under the PD servo
//! `u = r_c (T_d + kp e)`, `e = T_d - T`, a stuck motor needs
//! `|e| > tau_s / (r_c (1 + kp))` to start: the dead band that a high gain
//! shrinks, which is why the paper set it high. The discrete servo (period
//! h, the command held) is stable for `kp < (1 + a) / (1 - a)`,
//! `a = exp(-h / tau_T)`: kp < 20 at 1 ms with tau_T = 10 ms, kp < 4 at
//! the paper's 10 ms.
//!
//! Each regime is integrated exactly (an exponential); [`SUBSTEPS`]
//! substeps per call place the switches between them. A tendon never
//! pushes: the tension is clamped at zero (slack).

use nalgebra::Vector4;

/// Substeps per [`FingerMotors::advance`] call, for the stick-slip switches.
pub const SUBSTEPS: usize = 4;

/// The physical parameters of each motor and its tendon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorTendonParams {
    /// Capstan radius r_c, m.
    pub capstan_radius_m: f32,
    /// Tendon stiffness k_t, N/m.
    pub tendon_stiffness_n_per_m: f32,
    /// Viscous friction b, N m s/rad.
    pub motor_damping_nms: f32,
    /// Breakaway friction tau_s, N m.
    pub stiction_nm: f32,
    /// Sliding friction tau_c, N m.
    pub coulomb_friction_nm: f32,
}

impl MotorTendonParams {
    /// The first-order tension time constant `tau_T = b / (k_t r_c^2)`, s.
    pub fn tension_time_constant_s(&self) -> f32 {
        self.motor_damping_nms
            / (self.tendon_stiffness_n_per_m * self.capstan_radius_m * self.capstan_radius_m)
    }
}

/// Which way a motor turns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MotorMotion {
    /// Held by stiction.
    #[default]
    Stuck,
    /// Reeling its tendon in (omega > 0).
    Reeling,
    /// Paying it out (omega < 0).
    Paying,
}

impl MotorMotion {
    fn sign(self) -> f32 {
        match self {
            MotorMotion::Stuck => 0.0,
            MotorMotion::Reeling => 1.0,
            MotorMotion::Paying => -1.0,
        }
    }

    fn of(drive_nm: f32) -> Self {
        if drive_nm > 0.0 {
            MotorMotion::Reeling
        } else {
            MotorMotion::Paying
        }
    }

    /// The motion after a drive `drive_nm = u - r_c T`.
    fn next(self, drive_nm: f32, p: &MotorTendonParams) -> Self {
        let keeps_going =
            self != MotorMotion::Stuck && drive_nm * self.sign() > p.coulomb_friction_nm;
        if keeps_going {
            self
        } else if drive_nm.abs() > p.stiction_nm {
            Self::of(drive_nm)
        } else {
            MotorMotion::Stuck
        }
    }
}

/// One finger's four motors and tendons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerMotors {
    tensions_n: Vector4<f32>,
    motion: [MotorMotion; 4],
}

impl FingerMotors {
    /// At rest, every motor stuck, with these tensions (N).
    pub fn new(tensions_n: Vector4<f32>) -> Self {
        Self {
            tensions_n: tensions_n.map(|t| t.max(0.0)),
            motion: [MotorMotion::Stuck; 4],
        }
    }

    /// The tendon tensions, N: what the tension sensors read.
    pub fn tensions(&self) -> &Vector4<f32> {
        &self.tensions_n
    }

    /// How each motor is moving.
    pub fn motion(&self) -> [MotorMotion; 4] {
        self.motion
    }

    /// Advances `dt_s` seconds under motor torques `motor_nm` (N m) with
    /// the joints taking up tendon at `take_up_m_s` (m/s, `A qdot`).
    /// Non-finite inputs or a non-positive `dt_s` change nothing.
    pub fn advance(
        &mut self,
        p: &MotorTendonParams,
        motor_nm: &Vector4<f32>,
        take_up_m_s: &Vector4<f32>,
        dt_s: f32,
    ) {
        let finite = |v: &Vector4<f32>| v.iter().all(|x| x.is_finite());
        if !(dt_s.is_finite() && dt_s > 0.0 && finite(motor_nm) && finite(take_up_m_s)) {
            return;
        }
        let h = dt_s / SUBSTEPS as f32;
        let tau_t = p.tension_time_constant_s();
        let decay = (-h / tau_t).exp();
        for i in 0..4 {
            let (u, ds) = (motor_nm[i], take_up_m_s[i]);
            let mut t = self.tensions_n[i];
            let mut motion = self.motion[i];
            for _ in 0..SUBSTEPS {
                motion = motion.next(u - p.capstan_radius_m * t, p);
                t = match motion {
                    MotorMotion::Stuck => t - p.tendon_stiffness_n_per_m * ds * h,
                    moving => {
                        let settled = (u - moving.sign() * p.coulomb_friction_nm)
                            / p.capstan_radius_m
                            - p.tendon_stiffness_n_per_m * ds * tau_t;
                        settled + (t - settled) * decay
                    }
                }
                .max(0.0);
            }
            if t.is_finite() {
                self.tensions_n[i] = t;
                self.motion[i] = motion;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> MotorTendonParams {
        MotorTendonParams {
            capstan_radius_m: 0.006,
            tendon_stiffness_n_per_m: 5000.0,
            motor_damping_nms: 1.8e-3,
            stiction_nm: 3e-3,
            coulomb_friction_nm: 2e-3,
        }
    }

    #[test]
    fn a_turning_motor_brings_the_tension_to_its_command_to_first_order() {
        let p = params();
        let tau_t = p.tension_time_constant_s();
        assert!((tau_t - 0.01).abs() < 1e-6);
        let mut m = FingerMotors::new(Vector4::repeat(1.0));
        // 3 N worth of torque plus the sliding friction.
        let u = Vector4::repeat(p.capstan_radius_m * 3.0 + p.coulomb_friction_nm);
        m.advance(&p, &u, &Vector4::zeros(), tau_t);
        // One time constant: 1 - 1/e of the way from 1 N to 3 N.
        let expected = 3.0 - 2.0 * (-1.0f32).exp();
        assert!(
            (m.tensions()[0] - expected).abs() < 1e-4,
            "{}",
            m.tensions()
        );
        assert_eq!(m.motion()[0], MotorMotion::Reeling);
        for _ in 0..20 {
            m.advance(&p, &u, &Vector4::zeros(), tau_t);
        }
        assert!((m.tensions()[0] - 3.0).abs() < 1e-4);
    }

    #[test]
    fn stiction_holds_until_the_drive_breaks_it_away() {
        let p = params();
        let mut m = FingerMotors::new(Vector4::repeat(1.0));
        // Net drive 2.9 mN m < 3 mN m: nothing moves.
        let hold = p.capstan_radius_m * 1.0 + 2.9e-3;
        m.advance(&p, &Vector4::repeat(hold), &Vector4::zeros(), 0.05);
        assert_eq!(m.tensions(), &Vector4::repeat(1.0));
        assert_eq!(m.motion(), [MotorMotion::Stuck; 4]);
        // 3.1 mN m breaks it away; it settles where the drive falls to the
        // sliding friction, and stays stuck there when the drive drops.
        let go = p.capstan_radius_m * 1.0 + 3.1e-3;
        m.advance(&p, &Vector4::repeat(go), &Vector4::zeros(), 0.2);
        let settled = (go - p.coulomb_friction_nm) / p.capstan_radius_m;
        assert!((m.tensions()[0] - settled).abs() < 1e-4, "{}", m.tensions());
        m.advance(&p, &Vector4::repeat(hold), &Vector4::zeros(), 0.05);
        assert!((m.tensions()[0] - settled).abs() < 1e-3);
        assert_eq!(m.motion()[0], MotorMotion::Stuck);
    }

    #[test]
    fn a_stuck_motor_leaves_its_tendon_a_spring_on_the_joints() {
        let p = params();
        let mut m = FingerMotors::new(Vector4::repeat(2.0));
        let u = Vector4::repeat(p.capstan_radius_m * 2.0);
        // Joints paying out 0.1 mm of tendon 0 stretch it by k_t x 0.1 mm.
        let take_up = Vector4::new(-0.01, 0.0, 0.0, 0.0);
        m.advance(&p, &u, &take_up, 0.01);
        assert!((m.tensions()[0] - 2.5).abs() < 1e-4, "{}", m.tensions());
        assert_eq!(m.tensions()[1], 2.0);
        // A tendon never pushes.
        m.advance(&p, &u, &Vector4::new(0.0, 1.0, 0.0, 0.0), 0.01);
        assert_eq!(m.tensions()[1], 0.0);
        // Bad input changes nothing.
        let before = m;
        m.advance(&p, &Vector4::repeat(f32::NAN), &Vector4::zeros(), 0.01);
        m.advance(&p, &u, &Vector4::zeros(), -1.0);
        assert_eq!(m, before);
    }
}
