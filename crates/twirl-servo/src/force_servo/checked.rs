//! Set points checked once, where they enter, for the fast tick.

use nalgebra::{Matrix3, Vector3};
use twirl_core::angle::wrap_angle;
use twirl_core::finite::check_entries;
use twirl_core::spherical::{SphericalError, SphericalSetpoint};

use super::error::{ServoError, ServoErrorKind};
use super::servo::distal_checks;
use super::setpoint::{DistalHold, FingerSetpoint, Origin};

/// Three set points [`ForceServo::tick_torques`](super::ForceServo::tick_torques)
/// may use without checking them again, with what the tick derives from
/// them: each theta_o wrapped into (-pi, pi] and whether each frame is
/// turned.
///
/// Build it when the set points change (the gait's every tick, while theta
/// sweeps) and keep it while they do not. The checks are
/// [`ForceServo::tick`](super::ForceServo::tick)'s own and fail with its
/// errors: a set point [`SphericalSetpoint::validate`] refuses, an origin
/// naming the finger itself or no finger, a non-finite world origin or
/// orientation, a bad distal hold. All are first tested by one cheap pass
/// that can only err on the safe side (a sum that overflows, a gain of
/// -0.0, an orientation entry of magnitude 2 or more); the exact checks run
/// when it does, and decide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckedSetpoints<'a> {
    setpoints: &'a [FingerSetpoint; 3],
    pub(super) theta_o: [f32; 3],
    pub(super) rotated: [bool; 3],
}

impl<'a> CheckedSetpoints<'a> {
    /// Checks `setpoints` (fingers 0, 1, 2 in order).
    ///
    /// One branch-free pass over the three set points first (a sum of the
    /// values with no range for finiteness; the bits of those with one:
    /// finite and >= 0, phi_o in [0, pi]; the orientations' bits for
    /// identity and bounds): when it passes, every exact check passes. When it doubts anything, the exact checks run,
    /// finger by finger, and decide.
    ///
    /// # Errors
    /// The first bad set point's [`ServoError`], as the tick would report it.
    #[inline(always)]
    pub fn new(setpoints: &'a [FingerSetpoint; 3]) -> Result<Self, ServoError> {
        let [a, b, c] = setpoints;
        let mut pass = Screen {
            sum: 0.0,
            signs: 0,
            fingers_ok: true,
        };
        let rotated = [pass.finger(0, a), pass.finger(1, b), pass.finger(2, c)];
        if pass.passed() {
            Ok(Self {
                setpoints,
                theta_o: [
                    wrapped(a.spherical.theta_o),
                    wrapped(b.spherical.theta_o),
                    wrapped(c.spherical.theta_o),
                ],
                rotated,
            })
        } else {
            Self::new_exact(setpoints)
        }
    }

    /// The exact checks, finger by finger, and the theta wrap: where the
    /// cheap pass doubts.
    #[cold]
    #[inline(never)]
    fn new_exact(setpoints: &'a [FingerSetpoint; 3]) -> Result<Self, ServoError> {
        let mut checked = Self {
            setpoints,
            theta_o: [0.0; 3],
            rotated: [false; 3],
        };
        for (finger, s) in setpoints.iter().enumerate() {
            checked.rotated[finger] =
                check_setpoint(finger, s).map_err(|kind| ServoError { finger, kind })?;
            checked.theta_o[finger] = wrapped(s.spherical.theta_o);
        }
        Ok(checked)
    }

    /// The set points.
    pub fn setpoints(&self) -> &'a [FingerSetpoint; 3] {
        self.setpoints
    }
}

/// `theta` (finite) wrapped into (-pi, pi] as [`wrap_angle`] wraps it,
/// without its remainder where the answer is plain.
#[inline(always)]
fn wrapped(theta: f32) -> f32 {
    use core::f32::consts::PI;
    // |theta| on its bits: for a clear sign bit they order as the values
    // do (NaN above pi).
    let magnitude = theta.to_bits() & 0x7fff_ffff;
    if magnitude < PI.to_bits() {
        theta
    } else if magnitude == PI.to_bits() {
        // wrap_angle(-pi) is pi (-pi + 2 pi rounds to pi).
        PI
    } else {
        wrap_angle(theta)
    }
}

/// The cheap pass of [`CheckedSetpoints::new`], accumulated over the
/// fingers. It can only err on the safe side: a sum of finite values that
/// overflows, a gain or distance of -0.0, an orientation entry of
/// magnitude 2 or more all fail it, and the exact checks then decide.
struct Screen {
    /// The values that must be finite and have no range, summed: NaN or
    /// infinite when one is (or when the sum overflows).
    sum: f32,
    /// Bit 31 set when a value with a range is out of it (not finite, or
    /// negative, -0.0 included) or an orientation entry is not finite or
    /// has magnitude 2 or more.
    signs: u32,
    /// No origin names the finger itself or no finger.
    fingers_ok: bool,
}

impl Screen {
    /// Whether every exact check passes (and the orientation test holds).
    #[inline(always)]
    fn passed(&self) -> bool {
        sum_is_finite(self.sum) && self.signs >> 31 == 0 && self.fingers_ok
    }

    /// Adds finger `finger`'s set point; returns whether its frame is
    /// turned (meaningful when the pass passes).
    #[inline(always)]
    fn finger(&mut self, finger: usize, s: &FingerSetpoint) -> bool {
        match s.origin {
            Origin::World(p) => self.sum += p.x + p.y + p.z,
            Origin::Fingertip(index) => self.fingers_ok &= index != finger && index <= 2,
            Origin::ObjectCentre => {}
        }
        let sp = &s.spherical;
        let (b, k) = (&sp.bias, &sp.stiffness);
        self.sum += sp.theta_o + b.x + b.y + b.z;
        // r_o, the gains >= 0 and finite, phi_o in [0, pi], all on their
        // bits (bit 31 set when one is not).
        self.signs |= finite_nonnegative(sp.r_o)
            | finite_nonnegative(sp.damping)
            | finite_nonnegative(k.x)
            | finite_nonnegative(k.y)
            | finite_nonnegative(k.z)
            | polar_angle(sp.phi_o);
        if let Some(hold) = &s.distal {
            let d = &hold.direction;
            self.sum += d.x + d.y + d.z;
            self.signs |= finite_nonnegative(hold.stiffness_nm_per_rad)
                | finite_nonnegative(hold.damping_nms_per_rad);
        }
        let (turned, entries) = orientation_bits(s.orientation.matrix());
        // Bit 30 of an entry is set for |v| >= 2, infinity and NaN: shifted
        // to bit 31, it fails the pass.
        self.signs |= entries << 1;
        turned
    }
}

/// Bit 31 clear exactly when `v` is finite with its sign bit clear (+0.0
/// up to f32::MAX): `v`'s own sign bit, or the carry of an exponent of
/// all ones into it.
#[inline(always)]
fn finite_nonnegative(v: f32) -> u32 {
    let bits = v.to_bits();
    bits | bits.wrapping_add(0x0080_0000)
}

/// Bit 31 clear exactly when `phi` is in [+0.0, pi]: for a sign bit clear
/// the bits order as the values do, so `PI - phi` on the bits wraps (and
/// sets bit 31) past pi, NaN and infinity included.
#[inline(always)]
fn polar_angle(phi: f32) -> u32 {
    let bits = phi.to_bits();
    bits | core::f32::consts::PI.to_bits().wrapping_sub(bits)
}

/// Whether `m` is turned (not the identity bit for bit, as [`is_identity`]
/// tests), and the OR of the entries' bits: bit 30 clear in it when
/// every entry is finite and below 2 in magnitude (exponent bits below
/// 128).
#[inline(always)]
fn orientation_bits(m: &Matrix3<f32>) -> (bool, u32) {
    let b = |i: usize| m.as_slice().get(i).map_or(u32::MAX, |v| v.to_bits());
    let one = 1.0_f32.to_bits();
    let off = b(1) | b(2) | b(3) | b(5) | b(6) | b(7);
    let (d0, d4, d8) = (b(0), b(4), b(8));
    let turned = (off | (d0 ^ one) | (d4 ^ one) | (d8 ^ one)) != 0;
    (turned, off | d0 | d4 | d8)
}

/// Whether `m` is the identity bit for bit (a -0.0 entry counts as turned:
/// the tick then turns by the identity, the same result at more cost).
#[inline(always)]
fn is_identity(m: &Matrix3<f32>) -> bool {
    let b = |i: usize| m.as_slice().get(i).map_or(1, |v| v.to_bits());
    let one = 1.0_f32.to_bits();
    ((b(0) ^ one) | b(1) | b(2) | b(3) | (b(4) ^ one) | b(5) | b(6) | b(7) | (b(8) ^ one)) == 0
}

/// `0 == 0` for finite values, NaN otherwise: the one-comparison finiteness
/// test of a sum (an overflowing sum of finite values fails it too, on the
/// safe side).
#[inline(always)]
pub(super) fn sum_is_finite(sum: f32) -> bool {
    sum * 0.0 == 0.0
}

/// Whether every value in `values` has its sign bit clear: `>= 0` and not
/// NaN with the sign set. -0.0 fails it, on the safe side.
#[inline(always)]
fn signs_clear(values: &[f32]) -> bool {
    values.iter().fold(0, |bits, v| bits | v.to_bits()) >> 31 == 0
}

/// Checks finger `finger`'s set point; `Ok(true)` when its frame is turned.
fn check_setpoint(finger: usize, s: &FingerSetpoint) -> Result<bool, ServoErrorKind> {
    match s.origin {
        Origin::World(p) => {
            if !sum_is_finite(p.x + p.y + p.z) {
                check_entries("origin", p.iter())?;
            }
        }
        Origin::Fingertip(index) => {
            if index == finger || index > 2 {
                return Err(ServoErrorKind::OriginFinger { index });
            }
        }
        Origin::ObjectCentre => {}
    }
    check_spherical(&s.spherical).map_err(ServoErrorKind::Spherical)?;
    let m = s.orientation.matrix();
    let rotated = !is_identity(m);
    if rotated && !sum_is_finite(m.iter().sum()) {
        check_entries("orientation", m.iter()).map_err(|e| ServoErrorKind::Spherical(e.into()))?;
    }
    if let Some(hold) = &s.distal {
        check_distal(hold)?;
    }
    Ok(rotated)
}

fn check_spherical(s: &SphericalSetpoint) -> Result<(), SphericalError> {
    let (b, k) = (&s.bias, &s.stiffness);
    let sum = s.r_o + s.theta_o + s.phi_o + s.damping + b.x + b.y + b.z + k.x + k.y + k.z;
    let in_range = signs_clear(&[
        s.r_o,
        s.phi_o,
        core::f32::consts::PI - s.phi_o,
        s.damping,
        k.x,
        k.y,
        k.z,
    ]);
    if sum_is_finite(sum) && in_range {
        Ok(())
    } else {
        s.validate()
    }
}

fn check_distal(hold: &DistalHold) -> Result<(), ServoErrorKind> {
    let d: &Vector3<f32> = &hold.direction;
    let (k, b) = (hold.stiffness_nm_per_rad, hold.damping_nms_per_rad);
    if sum_is_finite(d.x + d.y + d.z + k + b) && signs_clear(&[k, b]) {
        return Ok(());
    }
    distal_checks(hold).map_err(|(field, value)| ServoErrorKind::Input { field, value })
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::PI;
    use nalgebra::Rotation3;
    use proptest::prelude::*;
    use std::format;
    use twirl_core::proptest_strategies::wild_f32;

    /// The cheap wrap is wrap_angle's, bit for bit, at and around +-pi.
    #[test]
    fn wrapped_is_wrap_angle() {
        let next = |x: f32, d: i32| f32::from_bits((x.to_bits() as i32 + d) as u32);
        for theta in [
            0.0,
            -0.0,
            PI,
            -PI,
            next(PI, -1),
            next(PI, 1),
            next(-PI, -1),
            next(-PI, 1),
            3.0 * PI,
            -7.5,
            1.0e4,
            -1.0e30,
        ] {
            assert_eq!(
                wrapped(theta).to_bits(),
                wrap_angle(theta).to_bits(),
                "{theta}"
            );
        }
    }

    /// A value the checks care about at its edge: zeros of both signs, pi
    /// and just past it, negatives, non-finite and huge values.
    fn edgy_f32() -> BoxedStrategy<f32> {
        prop_oneof![
            4 => wild_f32(),
            1 => prop_oneof![
                Just(0.0),
                Just(-0.0),
                Just(PI),
                Just(-PI),
                Just(PI + 1e-6),
                Just(-1.0),
                Just(1.0),
                Just(2.0),
                Just(f32::MAX),
            ],
        ]
        .boxed()
    }

    fn setpoint_from(v: &[f32], tag: u8) -> FingerSetpoint {
        let origin = match tag % 5 {
            0 => Origin::World(Vector3::new(v[0], v[1], v[2])),
            1 => Origin::ObjectCentre,
            t => Origin::Fingertip(usize::from(t - 2) + usize::from(tag >= 128)),
        };
        let spherical = SphericalSetpoint {
            r_o: v[3],
            theta_o: v[4],
            phi_o: v[5],
            bias: Vector3::new(v[6], v[7], v[8]),
            stiffness: Vector3::new(v[9], v[10], v[11]),
            damping: v[12],
        };
        // Half the frames the identity, half any matrix at all.
        let orientation = if tag & 8 == 0 {
            Rotation3::identity()
        } else {
            Rotation3::from_matrix_unchecked(Matrix3::from_column_slice(&v[13..22]))
        };
        let distal = (tag & 16 != 0).then_some(DistalHold {
            direction: Vector3::new(v[22], v[23], v[24]),
            stiffness_nm_per_rad: v[25],
            damping_nms_per_rad: v[26],
        });
        FingerSetpoint {
            orientation,
            distal,
            ..FingerSetpoint::new(origin, spherical)
        }
    }

    proptest! {
        /// The cheap pass decides as the exact checks do: the same error,
        /// or the same wrapped theta_o and turned frames.
        #[test]
        fn one_pass_is_the_exact_checks(
            values in prop::collection::vec(edgy_f32(), 81),
            tags in prop::array::uniform3(any::<u8>()),
            plain in prop::array::uniform3(any::<bool>()),
        ) {
            let setpoints: [FingerSetpoint; 3] = core::array::from_fn(|f| {
                let mut s = setpoint_from(&values[27 * f..27 * (f + 1)], tags[f]);
                if plain[f] {
                    // Mostly good values elsewhere, so that the pass is
                    // tested on what it accepts too.
                    s.spherical = SphericalSetpoint {
                        r_o: 0.05,
                        theta_o: s.spherical.theta_o,
                        phi_o: 1.5,
                        bias: Vector3::new(1.0, -0.5, 0.25),
                        stiffness: Vector3::new(50.0, 200.0, 800.0),
                        damping: 0.5,
                    };
                }
                s
            });
            let quick = CheckedSetpoints::new(&setpoints);
            let exact = CheckedSetpoints::new_exact(&setpoints);
            // Debug, so that a NaN in an error compares equal.
            prop_assert_eq!(format!("{quick:?}"), format!("{exact:?}"));
        }
    }
}
