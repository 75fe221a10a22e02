//! Divergent or convergent postures, and the fingertip's singular point
//! (section 4, Figure 4-2).
//!
//! *The measure.* Slide the actual contact along the fingertip by dl
//! (toward the tip for dl > 0) at fixed theta_c and r_f, the joints keeping
//! the torques of eq 21. The tangential force along the fingertip, F_a . d
//! (d the distal direction), changes by
//!
//! ```text
//! sensitivity = (1 / |F_d|) d(F_a . d)/dl   at l = nominal l_f   (1/m)
//! dF_a/dl = -J'^-T (dJ'/dl)^T F_a,   column i of dJ'/dl = axis_i x d
//! ```
//!
//! F_a is the force the finger applies to the object, so a positive
//! sensitivity pushes an object whose contact sits beyond the nominal point
//! further out (and one short of it further in): *divergent*, the paper's
//! unstable case. A negative one pulls the contact back: *convergent*.
//!
//! For a contact on the centre line (r_f = 0) and F_d along the pad, the
//! joint 3 torque gives the normal force F_d l_f / l and joint 2 fixes the
//! force across the middle link, which yields
//!
//! ```text
//! sensitivity = cot(bend) / l_f
//! ```
//!
//! with `bend` the angle from the middle link to the distal link toward the
//! pad (q3 for the project's fingers): divergent when the fingertip is
//! curled by less than a right angle or bent back by more than one,
//! convergent when bent back by less than a right angle or curled past one.
//! A finger reaching past the object to press it toward the opposing finger
//! is bent back; the default hand's fingers are bent back by 45 degrees,
//! convergent. Pinching nearer together straightens them and converges
//! more, while a wide pinch near the palm bends them back past a right
//! angle and diverges: convergent "with the fingers closer together", as
//! the paper found (tested).
//!
//! *The singular point.* With r_f > 0 the pad line is offset from the
//! centre line, and where it crosses the line through joints 2 and 3
//! (l = -r_f cot(bend) on the pad, on the fingertip for a finger bent back
//! by less than a right angle), joints 2 and 3 move the contact along one
//! line only: J' is singular, and toward the base from there the torques
//! push the other way. [`ForceErrorAnalysis::singular_point`] finds the
//! point as the outermost root of det J'(l) on the fingertip: J' is affine
//! in l, so the determinant is a cubic, solved between its turning points.

use nalgebra::Matrix3;

use super::error::ContactError;
use super::force_error::ForceErrorAnalysis;
use super::jacobian::ContactLocation;

/// |sensitivity l_f| below which a posture counts as neutral.
pub const NEUTRAL_BAND: f32 = 1e-3;

/// Whether a contact offset along the fingertip grows or shrinks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StabilityClass {
    /// The tangential force error pushes the contact further from the
    /// nominal point (unstable).
    Divergent,
    /// It pulls the contact back toward the nominal point.
    Convergent,
    /// Within [`NEUTRAL_BAND`].
    Neutral,
}

/// The measure of the module docs and its verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingertipStability {
    /// (1 / |F_d|) d(F_a . d)/dl at the nominal l_f, 1/m.
    pub sensitivity: f32,
    /// Its sign, with a neutral band.
    pub class: StabilityClass,
}

/// det(A + u B) = c0 + c1 u + c2 u^2 + c3 u^3 for 3x3 A, B.
struct DetCubic([f32; 4]);

/// adj(M): its rows are the cross products of M's columns in turn.
fn adjugate(m: &Matrix3<f32>) -> Matrix3<f32> {
    let (a, b, c) = (m.column(0), m.column(1), m.column(2));
    Matrix3::from_rows(&[
        b.cross(&c).transpose(),
        c.cross(&a).transpose(),
        a.cross(&b).transpose(),
    ])
}

impl DetCubic {
    fn new(a: &Matrix3<f32>, b: &Matrix3<f32>) -> Self {
        Self([
            a.determinant(),
            (adjugate(a) * b).trace(),
            (adjugate(b) * a).trace(),
            b.determinant(),
        ])
    }

    fn at(&self, u: f32) -> f32 {
        let [c0, c1, c2, c3] = self.0;
        c0 + u * (c1 + u * (c2 + u * c3))
    }

    /// The largest |c_i|: the largest term over u in [0, 1].
    fn largest_coefficient(&self) -> f32 {
        self.0.iter().fold(0.0, |largest, c| largest.max(c.abs()))
    }

    /// Roots of the derivative c1 + 2 c2 u + 3 c3 u^2.
    fn turning_points(&self) -> [Option<f32>; 2] {
        let [_, c1, c2, c3] = self.0;
        let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, c1);
        if qa.abs() <= 1e-12 * (qb.abs() + qc.abs()) {
            return [(qb != 0.0).then(|| -qc / qb), None];
        }
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return [None, None];
        }
        let root = libm::sqrtf(disc);
        // The stable pair of quadratic roots.
        let q = -0.5 * (qb + if qb < 0.0 { -root } else { root });
        [Some(q / qa), (q != 0.0).then(|| qc / q)]
    }
}

impl ForceErrorAnalysis {
    /// Divergent or convergent (module docs) for actual contacts at
    /// `angle` (theta_c, rad) and `radius` (r_f, m) around the nominal
    /// l_f.
    ///
    /// Errors: a zero desired force (nothing to measure, `"desired_force"`),
    /// a bad contact, or [`ContactError::Singular`] at the nominal contact.
    pub fn stability(&self, angle: f32, radius: f32) -> Result<FingertipStability, ContactError> {
        let magnitude = self.desired_force().norm();
        if !(magnitude > 0.0 && magnitude.is_finite()) {
            return Err(ContactError::OutOfRange {
                field: "desired_force",
                value: magnitude,
            });
        }
        let contact = ContactLocation {
            length: self.nominal_length(),
            angle,
            radius,
        };
        let at = self.kinematics().contact(&contact)?;
        let f = self.actual_force(&contact)?.force;
        let singular = ContactError::Singular {
            contact: Some(contact),
            condition: f32::INFINITY,
        };
        let slope = self.kinematics().contact_jacobian_along_length();
        let df = -at
            .jacobian
            .transpose()
            .lu()
            .solve(&slope.tr_mul(&f))
            .ok_or(singular)?;
        let sensitivity = df.dot(&self.kinematics().distal_direction) / magnitude;
        if !sensitivity.is_finite() {
            return Err(ContactError::Overflow {
                field: "sensitivity",
            });
        }
        let class = if sensitivity * self.nominal_length() > NEUTRAL_BAND {
            StabilityClass::Divergent
        } else if sensitivity * self.nominal_length() < -NEUTRAL_BAND {
            StabilityClass::Convergent
        } else {
            StabilityClass::Neutral
        };
        Ok(FingertipStability { sensitivity, class })
    }

    /// The singular point along the fingertip for contacts at `angle`
    /// (theta_c, rad) and `radius` (r_f, m): the largest l in
    /// 0..`distal_length` where det J'(l) changes sign (to within 1e-7 of
    /// the fingertip's length), or `None` if it keeps its sign there. The
    /// paper's advice: avoid contacts at it and toward the base from it.
    ///
    /// Errors: a bad contact, [`ContactError::Singular`] at the
    /// fingertip's end when J' is singular all along it (the planar
    /// stand-in, whose joints cannot push along their axes), or
    /// [`ContactError::Overflow`] when J' is too large for f32.
    pub fn singular_point(&self, angle: f32, radius: f32) -> Result<Option<f32>, ContactError> {
        let length = self.distal_length();
        let base = self.kinematics().contact(&ContactLocation {
            length: 0.0,
            angle,
            radius,
        })?;
        let slope = self.kinematics().contact_jacobian_along_length();
        let scale = base.jacobian.norm() + slope.norm() * length;
        if !(scale > 0.0 && scale.is_finite()) {
            return Err(ContactError::Overflow {
                field: "contact jacobian",
            });
        }
        // In units of the fingertip's length and of J's size, det J'(l) =
        // scale^3 det(A + u B) with u = l / length in [0, 1]: nothing
        // overflows, whatever the finger's size.
        let cubic = DetCubic::new(&(base.jacobian / scale), &(slope * (length / scale)));
        let negligible = 1e-6;
        if cubic.largest_coefficient() <= negligible {
            let contact = ContactLocation {
                length,
                angle,
                radius,
            };
            let tip = self.kinematics().contact(&contact)?;
            return Err(ContactError::Singular {
                contact: Some(contact),
                condition: super::force_error::condition_number(&tip.jacobian),
            });
        }
        // Split 0..1 where det J' turns, then look for a sign change (or a
        // touching zero at a turn) from the tip inward.
        let mut breaks = [1.0, 1.0, 1.0, 0.0];
        for (slot, turn) in breaks[1..3].iter_mut().zip(cubic.turning_points()) {
            if let Some(u) = turn.filter(|u| (0.0..1.0).contains(u)) {
                *slot = u;
            }
        }
        if breaks[1] < breaks[2] {
            breaks.swap(1, 2);
        }
        for pair in breaks.windows(2) {
            let (outer, inner) = ((pair[0], cubic.at(pair[0])), (pair[1], cubic.at(pair[1])));
            if outer.1.abs() <= negligible {
                return Ok(Some(outer.0 * length));
            }
            if inner.1 != 0.0 && (inner.1 < 0.0) != (outer.1 < 0.0) {
                return Ok(Some(bisect(&|u| cubic.at(u), inner, outer, 1e-7) * length));
            }
        }
        Ok((cubic.at(0.0).abs() <= negligible).then_some(0.0))
    }
}

/// A root of `f` between `a` and `b`, whose values have opposite signs.
fn bisect(f: &impl Fn(f32) -> f32, a: (f32, f32), b: (f32, f32), tolerance: f32) -> f32 {
    let (mut lo, mut hi) = (a, b);
    for _ in 0..60 {
        if (hi.0 - lo.0).abs() <= tolerance {
            break;
        }
        let mid = 0.5 * (lo.0 + hi.0);
        let value = f(mid);
        if value == 0.0 {
            return mid;
        }
        if (value < 0.0) == (lo.1 < 0.0) {
            lo = (mid, value);
        } else {
            hi = (mid, value);
        }
    }
    0.5 * (lo.0 + hi.0)
}
