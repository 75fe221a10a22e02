//! Samples for Figures 2-2 and 2-3: force angles against finger 3's force,
//! and against the rotation `beta`. Iterators, so that no memory is needed.

use nalgebra::Vector2;

use super::{
    Contact, GraspLoad, GraspSolution, RotatedGrasp, SlipRotationError, SlipRotationModel,
    StaticsError, solve_grasp,
};
use crate::finite::all_finite;

/// One sample of Figure 2-2: finger 3's force and the grasp it makes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct F3Sample {
    /// Finger 3's force on the object (N).
    pub f3: Vector2<f32>,
    /// The equilibrium forces and their force angles.
    pub solution: GraspSolution,
}

/// The fraction `i / (samples - 1)` in [0, 1] (0 for a single sample).
fn fraction(i: usize, samples: usize) -> f32 {
    if samples < 2 {
        0.0
    } else {
        i as f32 / (samples - 1) as f32
    }
}

/// Figure 2-2, eqs 9-11 plotted: the grasp for `samples` values of finger 3's force spaced
/// evenly from `f3_start` to `f3_end` (N), both included; F1r fixed.
///
/// For the paper's plot take `f3_start = 0` and `f3_end` along the
/// direction of the disturbance.
///
/// # Errors
/// Up front, those of [`solve_grasp`] for either end; each item can still
/// carry [`StaticsError::Overflow`].
pub fn f3_sweep(
    contacts: &[Contact; 3],
    f1r: f32,
    f3_start: Vector2<f32>,
    f3_end: Vector2<f32>,
    samples: usize,
) -> Result<impl Iterator<Item = Result<F3Sample, StaticsError>>, StaticsError> {
    let start = GraspLoad { f1r, f3: f3_start };
    solve_grasp(contacts, &start)?;
    if !all_finite(&f3_end) {
        return Err(StaticsError::DisturbanceNotFinite {
            f3: [f3_end.x, f3_end.y],
        });
    }
    let contacts = *contacts;
    Ok((0..samples).map(move |i| {
        let s = fraction(i, samples);
        let f3 = f3_start + s * (f3_end - f3_start);
        solve_grasp(&contacts, &GraspLoad { f1r, f3 }).map(|solution| F3Sample { f3, solution })
    }))
}

/// Figure 2-3, eqs 5 and 8-11 against rotation: the grasp at `samples` rotations spaced evenly from 0 to
/// `beta_end` (rad), both included. Rotations past the end of finger 1's
/// face yield [`SlipRotationError::FaceExhausted`].
pub fn rotation_sweep(
    model: &SlipRotationModel,
    beta_end: f32,
    samples: usize,
) -> impl Iterator<Item = Result<RotatedGrasp, SlipRotationError>> + '_ {
    (0..samples).map(move |i| model.at(beta_end * fraction(i, samples)))
}
