//! The closed forms of eqs 5-12 in polar coordinates about finger 2,
//! re-derived in twirl's convention.
//!
//! The printed eqs 9, 10 and 12 use other signs (eq 9 matches outward
//! normals with F1r pointing from finger 2 to finger 1), and eq 10 is garbled
//! in the transcription. Here, as everywhere in twirl: normals `n` point into
//! the object, tangents are `t = n` rotated +90 degrees, angles are
//! counterclockwise positive, `r_i` points from finger 2 to finger i and
//! `theta_i = r_i` rotated +90 degrees, and `F1 = -F1r r_1 + F1theta theta_1`
//! with `F1r > 0` squeezing toward finger 2. The angles are
//!
//! - `alpha1'`: from `n_1` to `-r_1`, the direction of F1r (eq 5's alpha_1 - beta);
//! - `psi`: from `n_2` to `-n_1` (zero when the normals directly oppose);
//! - `theta3`: from `n_2` to `r_3`.
//!
//! With `r_o = |r_1| cos(alpha1')` the normal distance from finger 2 to face 1
//! (eq 5) and `k = (r_3 / r_o) F3theta`:
//!
//! - eq 8 (as printed): `F1theta = -k cos(alpha1')`;
//! - eq 9: `F1n = F1r cos(alpha1') - k sin(alpha1') cos(alpha1')`,
//!   `F1t = F1r sin(alpha1') + k cos^2(alpha1')`;
//! - eq 10, from `F2 = -(F1 + F3)` (eq 3), with `g = psi + alpha1'`:
//!   `F2n = F1r cos g - k cos(alpha1') sin g - F3r cos(theta3) + F3theta sin(theta3)`,
//!   `F2t = F1r sin g + k cos(alpha1') cos g - F3r sin(theta3) - F3theta cos(theta3)`;
//! - eq 12, finger 3 on finger 2's face: the same with `theta3 = +-90 degrees`,
//!   leaving `-+F3r` in F2t and `+-F3theta` in F2n, as the printed eq 12 has
//!   up to sign.
//!
//! The components are returned rather than the printed ratios F.t/F.n, whose
//! quadrant (and division by zero) the ratio loses.

use super::planar::{angle_between, length, perp};
use super::{Contact, GraspLoad, MIN_FINGER_SEPARATION, StaticsError};
use crate::trig::sin_cos;

/// A grasp in the polar representation of Figure 2-1 about finger 2, and
/// the closed forms of eqs 7-10 and 12 on it (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarGrasp {
    f1r: f32,
    r_o: f32,
    alpha1: f32,
    psi: f32,
    r3: f32,
    theta3: f32,
    f3r: f32,
    f3_theta: f32,
}

impl PolarGrasp {
    /// Eqs. 2 and 5: the polar quantities of a grasp (contacts in the order
    /// finger 1, 2, 3): `r_o` and `alpha1'` of eq 5, `psi`, and finger 3's
    /// force in its polar frame about finger 2 (eq 2).
    ///
    /// When finger 3 sits on finger 2 (`r_3 = 0`) the polar frame of finger
    /// 3 is taken as `(n_2, t_2)`, i.e. `theta3 = 0`.
    ///
    /// # Errors
    /// Those of [`GraspLoad::validate`], [`StaticsError::FingersCoincide`],
    /// [`StaticsError::PivotNotOpposite`] when finger 2 is not on the inner
    /// side of face 1 (`r_o <= 0`: eq 5 has no solution), and
    /// [`StaticsError::Overflow`] when a distance or a component of eqs 7-10
    /// overflows f32 (so every getter returns a finite number).
    pub fn new(contacts: &[Contact; 3], load: &GraspLoad) -> Result<Self, StaticsError> {
        load.validate()?;
        let [c1, c2, c3] = contacts;
        let p2 = c2.position();
        let r1 = c1.position() - p2;
        let distance = length(r1);
        if !(distance >= MIN_FINGER_SEPARATION) {
            return Err(StaticsError::FingersCoincide { distance });
        }
        let r_o = c1.normal().dot(&-r1);
        if !(r_o > 0.0) {
            return Err(StaticsError::PivotNotOpposite { r_o });
        }
        let r3_vec = c3.position() - p2;
        let r3 = length(r3_vec);
        let r3_hat = if r3 > 0.0 { r3_vec / r3 } else { c2.normal() };
        let f3 = load.f3;
        let polar = Self {
            f1r: load.f1r,
            r_o,
            alpha1: angle_between(c1.normal(), -r1),
            psi: angle_between(c2.normal(), -c1.normal()),
            r3,
            theta3: angle_between(c2.normal(), r3_hat),
            f3r: f3.dot(&r3_hat),
            f3_theta: f3.dot(&perp(r3_hat)),
        };
        let (f1n, f1t) = polar.finger1_components();
        let (f2n, f2t) = polar.finger2_components();
        let values = [f1n, f1t, f2n, f2t, polar.f1_theta(), polar.finger3_moment()];
        let polar_values = [polar.r_o, polar.alpha1, polar.psi, polar.r3, polar.theta3];
        let f3_polar = [polar.f3r, polar.f3_theta];
        let all = values.iter().chain(&polar_values).chain(&f3_polar);
        if all.copied().all(f32::is_finite) {
            Ok(polar)
        } else {
            Err(StaticsError::Overflow)
        }
    }

    /// Eq. 5: `r_o` (m), the normal distance from finger 2 to face 1's line.
    pub fn r_o(&self) -> f32 {
        self.r_o
    }

    /// Eq. 5: `alpha1'` (rad), the angle from `n_1` to the direction of F1r.
    pub fn alpha1(&self) -> f32 {
        self.alpha1
    }

    /// `psi` (rad, Figure 2-1 and eq 5): the angle from `n_2` to `-n_1`.
    pub fn psi(&self) -> f32 {
        self.psi
    }

    /// Eq. 7's `|r_3|` (m): the distance from finger 2 to finger 3.
    pub fn r3(&self) -> f32 {
        self.r3
    }

    /// `theta3` (rad, eq 10): the angle from `n_2` to `r_3`.
    pub fn theta3(&self) -> f32 {
        self.theta3
    }

    /// Eq. 2: `(F3r, F3theta)` (N), finger 3's force in its polar frame
    /// about finger 2.
    pub fn f3_polar(&self) -> (f32, f32) {
        (self.f3r, self.f3_theta)
    }

    /// Eq. 7 over eq. 5: the moment of F3 about finger 2 divided by `r_o`,
    /// `k = (r_3 / r_o) F3theta` (N).
    fn k(&self) -> f32 {
        self.r3 / self.r_o * self.f3_theta
    }

    /// Eq. 8: `F1theta = -(r_3 / r_o) F3theta cos(alpha1')` (N), the reaction
    /// at finger 1 that balances finger 3's moment about finger 2.
    pub fn f1_theta(&self) -> f32 {
        let (_, c) = sin_cos(self.alpha1);
        -self.k() * c
    }

    /// Eq. 9: finger 1's `(F1n, F1t)` (N).
    pub fn finger1_components(&self) -> (f32, f32) {
        let (s, c) = sin_cos(self.alpha1);
        let k = self.k();
        (self.f1r * c - k * s * c, self.f1r * s + k * c * c)
    }

    /// Eqs. 10 and 12 (re-derived from eq 3, `F2 = -(F1 + F3)`): finger 2's
    /// `(F2n, F2t)` (N), finger 3 on either side of the object.
    pub fn finger2_components(&self) -> (f32, f32) {
        let (_, ca) = sin_cos(self.alpha1);
        let (sg, cg) = sin_cos(self.psi + self.alpha1);
        let (s3, c3) = sin_cos(self.theta3);
        let kc = self.k() * ca;
        (
            self.f1r * cg - kc * sg - self.f3r * c3 + self.f3_theta * s3,
            self.f1r * sg + kc * cg - self.f3r * s3 - self.f3_theta * c3,
        )
    }

    /// Eq. 7: the moment of F3 about finger 2 (N m), `|r_3| F3theta`.
    pub fn finger3_moment(&self) -> f32 {
        self.r3 * self.f3_theta
    }
}
