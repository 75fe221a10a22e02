//! The general solver of the three equilibrium equations (eqs 1-4).

use nalgebra::{Matrix3, Vector2, Vector3};

use super::planar::{cross, length, perp};
use super::{Contact, FingerForce, GraspLoad, GraspSolution, StaticsError};
use crate::finite::all_finite;

/// The least distance (m) between fingers 1 and 2 for which the direction of
/// F1r is defined.
pub const MIN_FINGER_SEPARATION: f32 = 1e-6;

/// Eqs. 1-4: solves force and moment balance for the three unknowns, F1theta
/// and the two components of F2, for contacts in the order finger 1, 2, 3.
///
/// Finger 1's force is `F1 = -F1r r_1 + F1theta theta_1`, with `r_1` the unit
/// vector from finger 2 to finger 1 and `theta_1 = r_1` rotated +90 degrees
/// (so `F1r > 0` squeezes toward finger 2). Finger 3 carries `F3` as given.
/// The 3x3 linear system (two force rows, one moment row about the contacts'
/// centroid, lengths scaled by the finger 1-2 distance so that its
/// determinant is 1) is solved by LU; it is independent of the closed forms
/// of eqs 8-12, which the tests compare against it. Any contact geometry is
/// accepted, finger 3 on either side of the object.
///
/// # Errors
/// [`StaticsError::AppliedForceNotPositive`], [`StaticsError::DisturbanceNotFinite`],
/// [`StaticsError::FingersCoincide`] when fingers 1 and 2 are closer than
/// [`MIN_FINGER_SEPARATION`], [`StaticsError::Overflow`] when a force is too
/// large for f32.
///
/// ```
/// use nalgebra::Vector2;
/// use twirl_core::statics::{Contact, ContactState, GraspLoad, solve_grasp};
///
/// let c = |x, y, ny| Contact::new(Vector2::new(x, y), Vector2::new(0.0, ny), 0.4).unwrap();
/// let contacts = [c(0.0, 0.025, -1.0), c(0.0, 0.0, 1.0), c(0.03, 0.025, -1.0)];
/// let load = GraspLoad { f1r: 2.0, f3: Vector2::new(0.2, -0.8) };
/// let s = solve_grasp(&contacts, &load)?;
/// assert!((s.fingers[0].force - Vector2::new(-1.16, -2.0)).norm() < 1e-5);
/// assert_eq!(s.fingers[0].state, ContactState::Slips);
/// assert!(!s.in_equilibrium());
/// # Ok::<(), twirl_core::statics::StaticsError>(())
/// ```
pub fn solve_grasp(
    contacts: &[Contact; 3],
    load: &GraspLoad,
) -> Result<GraspSolution, StaticsError> {
    load.validate()?;
    let distance = separation(contacts)?;
    let r1 = (contacts[0].position() - contacts[1].position()) / distance;
    solve(contacts, load, r1, distance)
}

/// Eqs. 1-4 with F1r along a given line: `push` is the direction of F1r
/// (from finger 1 toward the point its servo pushes at), which for
/// fingertips of radius r_f is the line between the fingertip centres, not
/// the contacts (see [`SlipRotationModel::rounded`](super::SlipRotationModel::rounded)).
/// `F1 = F1r push + F1theta theta_1`, `theta_1` being `-push` turned +90
/// degrees; [`solve_grasp`] is the case `push = -r_1`.
///
/// # Errors
/// Those of [`solve_grasp`], and [`StaticsError::PushLineInvalid`] when
/// `push` is not a finite vector of non-zero length or points less than
/// [`MIN_PUSH_COSINE`] toward finger 2.
///
/// ```
/// use nalgebra::Vector2;
/// use twirl_core::statics::{Contact, GraspLoad, solve_grasp, solve_grasp_along};
///
/// let c = |x, y, ny| Contact::new(Vector2::new(x, y), Vector2::new(0.0, ny), 0.4).unwrap();
/// let contacts = [c(0.01, 0.025, -1.0), c(0.0, 0.0, 1.0), c(0.03, 0.025, -1.0)];
/// let load = GraspLoad { f1r: 2.0, f3: Vector2::new(0.2, -0.8) };
/// let along_contacts = contacts[1].position() - contacts[0].position();
/// let a = solve_grasp_along(&contacts, &load, along_contacts)?;
/// let b = solve_grasp(&contacts, &load)?;
/// assert!((a.fingers[1].force - b.fingers[1].force).norm() < 1e-5);
/// # Ok::<(), twirl_core::statics::StaticsError>(())
/// ```
pub fn solve_grasp_along(
    contacts: &[Contact; 3],
    load: &GraspLoad,
    push: Vector2<f32>,
) -> Result<GraspSolution, StaticsError> {
    load.validate()?;
    let distance = separation(contacts)?;
    let norm = length(push);
    if !(all_finite(&push) && norm > 0.0 && norm.is_finite()) {
        return Err(StaticsError::PushLineInvalid {
            direction: [push.x, push.y],
        });
    }
    let r1 = -push / norm;
    let line = (contacts[0].position() - contacts[1].position()) / distance;
    if !(line.dot(&r1) >= MIN_PUSH_COSINE) {
        return Err(StaticsError::PushLineInvalid {
            direction: [push.x, push.y],
        });
    }
    solve(contacts, load, r1, distance)
}

/// The least cosine between F1r's line and the line from finger 2 to finger
/// 1 that [`solve_grasp_along`] accepts: nearer perpendicular, F1theta has
/// almost no moment about finger 2 and the system is ill-conditioned.
pub const MIN_PUSH_COSINE: f32 = 0.1;

/// The distance between fingers 1 and 2, refused below [`MIN_FINGER_SEPARATION`].
fn separation(contacts: &[Contact; 3]) -> Result<f32, StaticsError> {
    let distance = length(contacts[0].position() - contacts[1].position());
    if distance >= MIN_FINGER_SEPARATION {
        Ok(distance)
    } else {
        Err(StaticsError::FingersCoincide { distance })
    }
}

/// The 3x3 system with F1r along `-r1` (unit), lengths scaled by `distance`.
fn solve(
    contacts: &[Contact; 3],
    load: &GraspLoad,
    r1: Vector2<f32>,
    distance: f32,
) -> Result<GraspSolution, StaticsError> {
    let [c1, c2, c3] = contacts;
    let (p1, p2, p3) = (c1.position(), c2.position(), c3.position());
    let theta1 = perp(r1);
    let applied = -load.f1r * r1;

    let centroid = (p1 + p2 + p3) / 3.0;
    let arm = |p: Vector2<f32>| (p - centroid) / distance;
    let (q1, q2, q3) = (arm(p1), arm(p2), arm(p3));
    let a = Matrix3::new(
        theta1.x,
        1.0,
        0.0,
        theta1.y,
        0.0,
        1.0,
        cross(q1, theta1),
        -q2.y,
        q2.x,
    );
    let b = Vector3::new(
        -(applied.x + load.f3.x),
        -(applied.y + load.f3.y),
        -(cross(q1, applied) + cross(q3, load.f3)),
    );
    // With lengths scaled by the finger 1-2 distance the determinant is the
    // cosine between r1 and the contacts' line (1 for solve_grasp), which
    // the public callers keep away from 0: LU fails only on overflow.
    let x = a.lu().solve(&b).ok_or(StaticsError::Overflow)?;
    let f1_theta = x[0];
    let f1 = applied + f1_theta * theta1;
    let f2 = Vector2::new(x[1], x[2]);
    if !f1_theta.is_finite() {
        return Err(StaticsError::Overflow);
    }
    Ok(GraspSolution {
        fingers: [resolve(c1, f1)?, resolve(c2, f2)?, resolve(c3, load.f3)?],
        f1_theta,
    })
}

/// Resolves a force at its contact, refusing forces whose components overflow.
fn resolve(contact: &Contact, force: Vector2<f32>) -> Result<FingerForce, StaticsError> {
    let resolved = FingerForce::at(contact, force);
    if all_finite(&force) && resolved.normal.is_finite() && resolved.tangential.is_finite() {
        Ok(resolved)
    } else {
        Err(StaticsError::Overflow)
    }
}
