//! A simple motor and tendon: the plant under twirl-servo's tension servo.
//!
//! Each tendon runs from a motor's capstan (radius r_c) to the finger's
//! pulleys. Its tension is a spring's, `T = k_t (r_c theta_m - s)`, with
//! `s` the length the joints take up (`s = (A q)_i`, `A^T` the routing, so
//! that tension T_i does work `T^T A dq` on the joints). The motor's rotor,
//! of inertia J (at the capstan's shaft), is driven by its torque command
//! `u` against the tendon's pull `r_c T`, viscous friction `b omega` and
//! Coulomb friction:
//!
//! ```text
//! J domega/dt = u - r_c T - b omega - tau_c sgn(omega)   (moving)
//! omega = 0 while |u - r_c T| <= tau_s                    (stuck: stiction)
//! dT/dt = k_t (r_c omega - ds/dt)
//! ```
//!
//! Seen from the tendon the rotor is a mass `J / r_c^2` on the spring
//! k_t, so while the motor turns the tension follows its command to second
//! order,
//!
//! ```text
//! tau_J^2 d2T/dt2 + tau_T dT/dt + T = (u - tau_c sgn omega) / r_c - (tendon take-up terms),
//! tau_T = b / (k_t r_c^2),   tau_J^2 = J / (k_t r_c^2),
//! ```
//!
//! and with a massless rotor (J = 0) to first order, `tau_T dT/dt + T =
//! ...`. While the motor is stuck the tendon is a spring on the joints
//! (`dT/dt = -k_t ds/dt`). A stuck motor starts when the net drive
//! `|u - r_c T|` exceeds the breakaway torque tau_s; a moving one stops
//! when its speed reaches zero (massless: when the drive in its direction
//! falls to tau_c). Under the PD servo `u = r_c (T_d + kp e)`,
//! `e = T_d - T`, a stuck motor needs `|e| > tau_s / (r_c (1 + kp))` to
//! start: the dead band that a high gain shrinks, which is why the paper
//! set it high.
//!
//! *The stability limit.* The discrete servo (period h, the command held,
//! no derivative term, no friction) is stable for `kp` below
//! [`MotorTendonParams::stability_limit_kp`]. Massless, the plant sampled
//! at h is `(1 - a) / (z - a)`, `a = exp(-h / tau_T)`, and the limit is
//! `kp < (1 + a) / (1 - a)`: 20 at 1 ms with tau_T = 10 ms, 2.2 at the
//! paper's 10 ms (`a = 1/e`). With the rotor the sampled plant is second order,
//! `(b1 z + b0) / (z^2 + a1 z + a0)` (the zero-order-hold equivalent of the
//! two-state system `(T, omega)`), the closed loop's characteristic
//! polynomial is `z^2 + (a1 + kp b1) z + (a0 + kp b0)`, and Jury's
//! conditions for a second-order polynomial give
//!
//! ```text
//! kp < (1 - a0) / b0                 (complex roots leave the unit circle, if b0 > 0)
//! kp < (1 - a1 + a0) / (b1 - b0)     (a real root passes z = -1, if b1 > b0)
//! ```
//!
//! (`1 + c1 + c0 > 0` holds for every kp >= 0, since the plant's gain at
//! z = 1 is one). As J goes to zero the second condition becomes the
//! massless one. The default rotor (2e-6 kg m^2, whose fast pole attenuates
//! the loop at the Nyquist frequency where the held command made the
//! massless loop ring) raises the limit a little, to 23.7 at 1 ms and 2.30
//! at 10 ms; a heavier one's lightly damped complex roots bring the first
//! condition in. tests/tendon_stability.rs steps the simulated motor on
//! both sides of the limit.
//!
//! Each regime is integrated exactly (an exponential: a scalar one for the
//! massless rotor, the 2x2 matrix one with the rotor); [`SUBSTEPS`]
//! substeps per call place the switches between them, and a rotor that
//! reverses inside a substep stops where its speed crosses zero (found by
//! linear interpolation) before the rest of the substep. A tendon never
//! pushes: the tension is clamped at zero (slack).

use nalgebra::{Matrix2, Vector2, Vector4};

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
    /// Rotor inertia J at the capstan's shaft (the rotor's own times the
    /// square of any gear ratio between them), kg m^2; 0 is a massless
    /// rotor.
    pub rotor_inertia_kgm2: f32,
}

/// `exp(m)` of a 2x2 matrix in closed form (trace and determinant), with
/// the exponentials combined so that a stiff matrix neither overflows nor
/// leaves `inf * 0`.
fn exp2(m: &Matrix2<f64>) -> Matrix2<f64> {
    let half = 0.5 * m.trace();
    let n = m - Matrix2::identity() * half;
    // n^2 = -delta I.
    let delta = m.determinant() - half * half;
    let (c, s_over) = if delta > 0.0 {
        let w = delta.sqrt();
        (half.exp() * w.cos(), half.exp() * w.sin() / w)
    } else if delta < 0.0 {
        let w = (-delta).sqrt();
        let (up, down) = ((half + w).exp(), (half - w).exp());
        (0.5 * (up + down), 0.5 * (up - down) / w)
    } else {
        (half.exp(), half.exp())
    };
    Matrix2::identity() * c + n * s_over
}

impl MotorTendonParams {
    /// The tension time constant of the massless rotor `tau_T = b / (k_t
    /// r_c^2)`, s.
    pub fn tension_time_constant_s(&self) -> f32 {
        self.motor_damping_nms
            / (self.tendon_stiffness_n_per_m * self.capstan_radius_m * self.capstan_radius_m)
    }

    /// The rotor's inertia reflected through the capstan to the tendon,
    /// `J / r_c^2`, kg: the mass the tendon's spring carries.
    pub fn reflected_mass_kg(&self) -> f32 {
        self.rotor_inertia_kgm2 / (self.capstan_radius_m * self.capstan_radius_m)
    }

    /// The moving rotor's linear system in `(T, omega)`: `x' = A x + c`.
    fn moving_matrix(&self) -> Matrix2<f64> {
        let kt = f64::from(self.tendon_stiffness_n_per_m);
        let rc = f64::from(self.capstan_radius_m);
        let j = f64::from(self.rotor_inertia_kgm2);
        let b = f64::from(self.motor_damping_nms);
        Matrix2::new(0.0, kt * rc, -rc / j, -b / j)
    }

    /// The greatest proportional gain under which the tension servo of
    /// period `period_s` (command held, no derivative term, no friction)
    /// is stable: the module docs' formula, massless or with the rotor.
    /// `None` for a period that is not finite and positive.
    pub fn stability_limit_kp(&self, period_s: f32) -> Option<f32> {
        if !(period_s.is_finite() && period_s > 0.0) {
            return None;
        }
        let h = f64::from(period_s);
        if self.rotor_inertia_kgm2 <= 0.0 {
            let a = (-h / f64::from(self.tension_time_constant_s())).exp();
            return Some(((1.0 + a) / (1.0 - a)) as f32);
        }
        let a = self.moving_matrix();
        let phi = exp2(&(a * h));
        // Input: the command in tension units, u / r_c.
        let rc = f64::from(self.capstan_radius_m);
        let input = Vector2::new(0.0, rc / f64::from(self.rotor_inertia_kgm2));
        // The zero-order hold: Gamma = A^-1 (Phi - I) B (A is invertible,
        // det A = k_t r_c^2 / J > 0).
        let gamma = a.try_inverse()? * (phi - Matrix2::identity()) * input;
        let (a1, a0) = (-phi.trace(), phi.determinant());
        let b1 = gamma[0];
        let b0 = ((phi - Matrix2::identity() * phi.trace()) * gamma)[0];
        let mut limit = f64::INFINITY;
        if b0 > 0.0 {
            limit = limit.min((1.0 - a0) / b0);
        } else if b0 < 0.0 {
            limit = limit.min((1.0 + a0) / -b0);
        }
        if b1 > b0 {
            limit = limit.min((1.0 - a1 + a0) / (b1 - b0));
        }
        Some(limit as f32)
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

    /// The motion of a massless rotor after a drive `drive_nm = u - r_c T`.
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
    speeds_rad_s: Vector4<f32>,
    motion: [MotorMotion; 4],
}

/// One tendon's state with the rotor, in f64 for the matrix exponentials.
struct RotorState {
    tension_n: f64,
    speed_rad_s: f64,
    motion: MotorMotion,
}

/// The rotor's moving system over a substep: `x' = A x + c`.
struct RotorSystem {
    a: Matrix2<f64>,
    phi: Matrix2<f64>,
    substep_s: f64,
    kt: f64,
    rc: f64,
    b: f64,
    tau_c: f64,
    tau_s: f64,
}

impl RotorSystem {
    fn new(p: &MotorTendonParams, substep_s: f32) -> Self {
        let a = p.moving_matrix();
        let substep_s = f64::from(substep_s);
        Self {
            a,
            phi: exp2(&(a * substep_s)),
            substep_s,
            kt: f64::from(p.tendon_stiffness_n_per_m),
            rc: f64::from(p.capstan_radius_m),
            b: f64::from(p.motor_damping_nms),
            tau_c: f64::from(p.coulomb_friction_nm),
            tau_s: f64::from(p.stiction_nm),
        }
    }

    /// `exp(A t)`, the substep's own without recomputing it.
    fn phi(&self, t: f64) -> Matrix2<f64> {
        if t == self.substep_s {
            self.phi
        } else {
            exp2(&(self.a * t))
        }
    }

    /// One substep under the command `u` (N m) and take-up `ds` (m/s).
    fn substep(&self, x: &mut RotorState, u: f64, ds: f64) {
        let mut left = self.substep_s;
        // A stop and a start, at most twice, then stuck for what is left.
        for _ in 0..4 {
            if left <= 0.0 {
                return;
            }
            if x.motion == MotorMotion::Stuck {
                let drive = u - self.rc * x.tension_n;
                if drive.abs() <= self.tau_s {
                    break;
                }
                x.motion = MotorMotion::of(drive as f32);
            }
            let sigma = f64::from(x.motion.sign());
            let speed = ds / self.rc;
            let settled = Vector2::new((u - self.tau_c * sigma - self.b * speed) / self.rc, speed);
            let from = Vector2::new(x.tension_n, x.speed_rad_s) - settled;
            let to = settled + self.phi(left) * from;
            // A frictionless rotor reverses without a change of regime.
            if to[1] * sigma > 0.0 || self.tau_s == 0.0 {
                x.tension_n = to[0].max(0.0);
                x.speed_rad_s = to[1];
                if to[1] != 0.0 {
                    x.motion = MotorMotion::of(to[1] as f32);
                }
                return;
            }
            // It stops inside the substep: where its speed crosses zero.
            let w0 = x.speed_rad_s;
            let fraction = if w0 == to[1] {
                0.0
            } else {
                (w0 / (w0 - to[1])).clamp(0.0, 1.0)
            };
            let t = fraction * left;
            let stop = settled + self.phi(t) * from;
            x.tension_n = stop[0].max(0.0);
            x.speed_rad_s = 0.0;
            x.motion = MotorMotion::Stuck;
            left -= t;
        }
        x.speed_rad_s = 0.0;
        x.motion = MotorMotion::Stuck;
        x.tension_n = (x.tension_n - self.kt * ds * left).max(0.0);
    }
}

impl FingerMotors {
    /// At rest, every motor stuck, with these tensions (N).
    pub fn new(tensions_n: Vector4<f32>) -> Self {
        Self {
            tensions_n: tensions_n.map(|t| t.max(0.0)),
            speeds_rad_s: Vector4::zeros(),
            motion: [MotorMotion::Stuck; 4],
        }
    }

    /// The tendon tensions, N: what the tension sensors read.
    pub fn tensions(&self) -> &Vector4<f32> {
        &self.tensions_n
    }

    /// The rotors' speeds, rad/s (reeling in positive); zero for a
    /// massless rotor, whose speed is not a state.
    pub fn speeds(&self) -> &Vector4<f32> {
        &self.speeds_rad_s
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
        if p.rotor_inertia_kgm2 > 0.0 {
            self.advance_with_rotor(p, motor_nm, take_up_m_s, h);
            return;
        }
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

    fn advance_with_rotor(
        &mut self,
        p: &MotorTendonParams,
        motor_nm: &Vector4<f32>,
        take_up_m_s: &Vector4<f32>,
        substep_s: f32,
    ) {
        let system = RotorSystem::new(p, substep_s);
        for i in 0..4 {
            let mut x = RotorState {
                tension_n: f64::from(self.tensions_n[i]),
                speed_rad_s: f64::from(self.speeds_rad_s[i]),
                motion: self.motion[i],
            };
            for _ in 0..SUBSTEPS {
                system.substep(&mut x, f64::from(motor_nm[i]), f64::from(take_up_m_s[i]));
            }
            let (t, w) = (x.tension_n as f32, x.speed_rad_s as f32);
            if t.is_finite() && w.is_finite() {
                self.tensions_n[i] = t;
                self.speeds_rad_s[i] = w;
                self.motion[i] = x.motion;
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
            rotor_inertia_kgm2: 0.0,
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

    fn with_rotor(j: f32) -> MotorTendonParams {
        MotorTendonParams {
            rotor_inertia_kgm2: j,
            ..params()
        }
    }

    #[test]
    fn the_closed_form_exponential_matches_its_series() {
        for m in [
            Matrix2::new(0.0, 1.0, -4.0, -0.4),
            Matrix2::new(0.0, 2.0, -0.5, -3.0),
            Matrix2::new(-1.0, 1.0, 0.0, -1.0),
        ] {
            let mut term = Matrix2::identity();
            let mut series = Matrix2::identity();
            for k in 1..40 {
                term = term * m / f64::from(k);
                series += term;
            }
            assert!((exp2(&m) - series).norm() < 1e-12, "{m}");
        }
        // Stiff: no overflow, no NaN, the fast mode gone.
        let stiff = exp2(&Matrix2::new(0.0, 30.0, -6e3, -1.8e3));
        assert!(stiff.iter().all(|x| x.is_finite()), "{stiff}");
    }

    #[test]
    fn a_rotor_settles_on_the_same_tension_and_reels_at_the_take_up_speed() {
        let p = with_rotor(2e-6);
        let mut m = FingerMotors::new(Vector4::repeat(1.0));
        let u = Vector4::repeat(p.capstan_radius_m * 3.0 + p.coulomb_friction_nm);
        for _ in 0..50 {
            m.advance(&p, &u, &Vector4::zeros(), 0.01);
        }
        assert!((m.tensions()[0] - 3.0).abs() < 1e-3, "{}", m.tensions());
        // The massless rotor's tension leads the rotor's: the rotor must
        // first gather speed (the mass J / r_c^2 on the tendon's spring).
        let (mut light, mut heavy) = (FingerMotors::new(Vector4::repeat(1.0)), {
            FingerMotors::new(Vector4::repeat(1.0))
        });
        light.advance(&params(), &u, &Vector4::zeros(), 1e-3);
        heavy.advance(&p, &u, &Vector4::zeros(), 1e-3);
        assert!(heavy.tensions()[0] < light.tensions()[0] - 0.05);
        assert!(heavy.speeds()[0] > 0.0);
        // Joints taking up 1 mm/s: the rotor reels at 1 mm/s / r_c.
        let take_up = Vector4::repeat(1e-3);
        for _ in 0..50 {
            m.advance(&p, &u, &take_up, 0.01);
        }
        let speed = 1e-3 / p.capstan_radius_m;
        assert!(
            (m.speeds()[0] - speed).abs() < 1e-3 * speed,
            "{}",
            m.speeds()
        );
        assert!((p.reflected_mass_kg() - 2e-6 / 36e-6).abs() < 1e-6);
    }

    #[test]
    fn a_rotor_stops_by_stiction_when_its_drive_falls() {
        let p = with_rotor(2e-6);
        let mut m = FingerMotors::new(Vector4::repeat(1.0));
        let go = Vector4::repeat(p.capstan_radius_m * 1.0 + 3.1e-3);
        m.advance(&p, &go, &Vector4::zeros(), 0.2);
        let hold = Vector4::repeat(p.capstan_radius_m * 1.0 + 2.9e-3);
        for _ in 0..20 {
            m.advance(&p, &hold, &Vector4::zeros(), 0.01);
        }
        assert_eq!(m.motion()[0], MotorMotion::Stuck);
        assert_eq!(m.speeds()[0], 0.0);
        let before = *m.tensions();
        m.advance(&p, &hold, &Vector4::zeros(), 0.05);
        assert_eq!(m.tensions(), &before);
    }

    #[test]
    fn the_limit_with_a_vanishing_rotor_is_the_massless_one() {
        let massless = params().stability_limit_kp(0.01).unwrap();
        // (1 + 1/e) / (1 - 1/e).
        let e = (-1.0f32).exp();
        assert!(
            (massless - (1.0 + e) / (1.0 - e)).abs() < 1e-4,
            "{massless}"
        );
        let nearly = with_rotor(1e-10).stability_limit_kp(0.01).unwrap();
        assert!(
            (nearly - massless).abs() < 1e-3 * massless,
            "{nearly} {massless}"
        );
        // The default rotor's fast pole attenuates the loop at the
        // Nyquist frequency, where the held command made the massless loop
        // ring: it raises the limit a little.
        for h in [1e-3, 1e-2] {
            let light = params().stability_limit_kp(h).unwrap();
            let heavy = with_rotor(2e-6).stability_limit_kp(h).unwrap();
            assert!(heavy > light && heavy < 1.3 * light, "{h}: {heavy} {light}");
        }
        assert_eq!(params().stability_limit_kp(0.0), None);
        assert_eq!(params().stability_limit_kp(f32::NAN), None);
    }
}
