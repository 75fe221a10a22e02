//! How slowly the servo may tick: the stiffness and damping of eqs 16-19,
//! sampled every period and held, on the fingertip's mass.
//!
//! Along one direction the servo pushes the fingertip (mass m) with
//! `F = -k x - b v`, computed from x and v at the tick and held for the
//! period T. Integrating the free mass exactly over the period gives the
//! map `x' = (1 - kT^2/2m) x + T (1 - bT/2m) v`, `v' = -(kT/m) x + (1 -
//! bT/m) v`, whose determinant is `1 - bT/m + kT^2/2m` and trace `2 -
//! kT^2/2m - bT/m`. Jury's conditions make it stable exactly when
//!
//! `k T / 2 < b < 2 m / T`:
//!
//! the damping must outweigh the half period's worth of stiffness the hold
//! lets through, and stay below what the mass can take in one period. The
//! window is open only for `T < 2 sqrt(m / k)`, whatever the damping. It
//! holds for every stiff component of a set point along the direction in
//! which the fingertip is lightest, and explains the servo rate below which
//! the simulated twirl falls apart (the README's "The paper's rates").
//!
//! ```
//! use twirl_servo::force_servo::SampledAxis;
//!
//! // An 800 N/m hold, 2 N s/m of damping, a 14 g fingertip.
//! let axis = SampledAxis { stiffness_n_per_m: 800.0, damping_ns_per_m: 2.0, mass_kg: 0.014 };
//! assert!(axis.is_stable(1e-3).unwrap());
//! assert!(!axis.is_stable(1.0 / 150.0).unwrap());
//! // 5 ms: the stiffness's bound, 2 b / k.
//! assert!((axis.longest_period_s().unwrap() - 0.005).abs() < 1e-7);
//! ```

use super::error::ServoConfigError;

/// One direction of a fingertip under the sampled servo.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledAxis {
    /// The set point's stiffness along the direction, N/m (> 0).
    pub stiffness_n_per_m: f32,
    /// The servo's damping, N s/m (> 0).
    pub damping_ns_per_m: f32,
    /// The fingertip's effective mass along the direction, kg (> 0).
    pub mass_kg: f32,
}

impl SampledAxis {
    fn checked(&self) -> Result<(f32, f32, f32), ServoConfigError> {
        for (field, value) in [
            ("stiffness_n_per_m", self.stiffness_n_per_m),
            ("damping_ns_per_m", self.damping_ns_per_m),
            ("mass_kg", self.mass_kg),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ServoConfigError { field, value });
            }
        }
        Ok((self.stiffness_n_per_m, self.damping_ns_per_m, self.mass_kg))
    }

    /// Whether the servo ticking every `period_s` holds this axis:
    /// `k T / 2 < b < 2 m / T`.
    ///
    /// # Errors
    /// A field or `period_s` not finite and > 0, named.
    pub fn is_stable(&self, period_s: f32) -> Result<bool, ServoConfigError> {
        let (k, b, m) = self.checked()?;
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(ServoConfigError {
                field: "period_s",
                value: period_s,
            });
        }
        Ok(k * period_s < 2.0 * b && b * period_s < 2.0 * m)
    }

    /// The longest stable period, s: `min(2 b / k, 2 m / b)`.
    ///
    /// # Errors
    /// A field not finite and > 0, named.
    pub fn longest_period_s(&self) -> Result<f32, ServoConfigError> {
        let (k, b, m) = self.checked()?;
        Ok((2.0 * b / k).min(2.0 * m / b))
    }

    /// The longest period any damping makes stable, s: `2 sqrt(m / k)`,
    /// reached at `b = sqrt(k m)`.
    ///
    /// # Errors
    /// A field not finite and > 0, named (the damping too, for one rule).
    pub fn period_limit_s(&self) -> Result<f32, ServoConfigError> {
        let (k, _, m) = self.checked()?;
        Ok(2.0 * libm::sqrtf(m / k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spectral radius of the exact free-mass map over one period, its
    /// matrix built by stepping the two unit states, in f64.
    fn spectral_radius(k: f64, b: f64, m: f64, t: f64) -> f64 {
        let step = |x: f64, v: f64| {
            let f = -k * x - b * v;
            (x + t * v + f * t * t / (2.0 * m), v + f * t / m)
        };
        let (a11, a21) = step(1.0, 0.0);
        let (a12, a22) = step(0.0, 1.0);
        let (tr, det) = (a11 + a22, a11 * a22 - a12 * a21);
        let disc = 0.25 * tr * tr - det;
        if disc < 0.0 {
            det.sqrt()
        } else {
            (0.5 * tr).abs() + disc.sqrt()
        }
    }

    #[test]
    fn the_window_is_where_the_sampled_mass_rings_down() {
        let mut checked = 0;
        for k in [50.0_f32, 200.0, 800.0, 2000.0] {
            for m in [0.005_f32, 0.014, 0.05, 0.2] {
                for b in [0.1_f32, 0.5, 1.0, 2.0, 3.0, 5.0, 12.0] {
                    let axis = SampledAxis {
                        stiffness_n_per_m: k,
                        damping_ns_per_m: b,
                        mass_kg: m,
                    };
                    let edges = [2.0 * b / k, 2.0 * m / b];
                    for t in [1e-3_f32, 3e-3, 5e-3, 1.0 / 150.0, 0.01, 0.03] {
                        // Clear of the edges, where f32 rounding decides.
                        if edges.iter().any(|e| (t / e - 1.0).abs() < 1e-3) {
                            continue;
                        }
                        let radius = spectral_radius(k.into(), b.into(), m.into(), t.into());
                        let stable = axis.is_stable(t).unwrap();
                        assert_eq!(stable, radius < 1.0, "k {k} b {b} m {m} T {t}: {radius}");
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 500, "{checked}");
    }

    #[test]
    fn the_best_damping_opens_the_window_to_two_root_m_over_k() {
        let (k, m) = (800.0_f32, 0.014_f32);
        let best = SampledAxis {
            stiffness_n_per_m: k,
            damping_ns_per_m: (k * m).sqrt(),
            mass_kg: m,
        };
        let limit = best.period_limit_s().unwrap();
        assert!((limit - 2.0 * (m / k).sqrt()).abs() < 1e-7);
        assert!((best.longest_period_s().unwrap() - limit).abs() < 1e-6);
        assert!(best.is_stable(0.99 * limit).unwrap());
        for b in [0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 10.0] {
            let axis = SampledAxis {
                damping_ns_per_m: b,
                ..best
            };
            assert!(!axis.is_stable(1.01 * limit).unwrap(), "b {b}");
            assert!(axis.longest_period_s().unwrap() <= limit * (1.0 + 1e-6));
        }
    }

    #[test]
    fn a_bad_field_is_named() {
        let ok = SampledAxis {
            stiffness_n_per_m: 800.0,
            damping_ns_per_m: 2.0,
            mass_kg: 0.014,
        };
        let e = SampledAxis {
            mass_kg: f32::NAN,
            ..ok
        }
        .is_stable(1e-3)
        .unwrap_err();
        assert_eq!(e.field, "mass_kg");
        assert_eq!(ok.is_stable(0.0).unwrap_err().field, "period_s");
        assert_eq!(
            SampledAxis {
                damping_ns_per_m: -1.0,
                ..ok
            }
            .longest_period_s()
            .unwrap_err()
            .field,
            "damping_ns_per_m"
        );
    }
}
