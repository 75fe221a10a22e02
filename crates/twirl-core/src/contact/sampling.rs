//! Sweeps of actual contacts for drawing Figures 4-2 (along the fingertip)
//! and 4-3 (around it), without allocating.

use core::f32::consts::{PI, TAU};

use super::error::ContactError;
use super::force_error::{ActualForce, ForceErrorAnalysis};
use super::jacobian::ContactLocation;

/// One contact of a sweep and what eq 22 gives there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSample {
    /// Where the contact is.
    pub contact: ContactLocation,
    /// The actual force there, or why there is none (near the singular
    /// point: [`ContactError::Singular`]).
    pub result: Result<ActualForce, ContactError>,
}

/// Iterator of [`ForceSample`]s, evenly spaced from one contact to another,
/// both ends included.
#[derive(Debug, Clone)]
pub struct ForceSweep<'a> {
    analysis: &'a ForceErrorAnalysis,
    from: ContactLocation,
    to: ContactLocation,
    count: usize,
    next: usize,
}

impl Iterator for ForceSweep<'_> {
    type Item = ForceSample;

    fn next(&mut self) -> Option<ForceSample> {
        if self.next >= self.count {
            return None;
        }
        let t = if self.count > 1 {
            self.next as f32 / (self.count - 1) as f32
        } else {
            0.0
        };
        self.next += 1;
        let lerp = |a: f32, b: f32| a + (b - a) * t;
        let contact = ContactLocation {
            length: lerp(self.from.length, self.to.length),
            angle: lerp(self.from.angle, self.to.angle),
            radius: lerp(self.from.radius, self.to.radius),
        };
        Some(ForceSample {
            contact,
            result: self.analysis.actual_force(&contact),
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.count - self.next.min(self.count);
        (left, Some(left))
    }
}

impl ExactSizeIterator for ForceSweep<'_> {}

impl ForceErrorAnalysis {
    /// `count` contacts evenly from `from` to `to` (each coordinate
    /// interpolated linearly, both ends included; `count` = 1 gives `from`).
    pub fn sweep(
        &self,
        from: ContactLocation,
        to: ContactLocation,
        count: usize,
    ) -> ForceSweep<'_> {
        ForceSweep {
            analysis: self,
            from,
            to,
            count,
            next: 0,
        }
    }

    /// Figure 4-2: `count` contacts along the whole fingertip (l from 0 to
    /// `distal_length`) at `angle` (theta_c, rad) on the finger's own
    /// r_f.
    pub fn along_fingertip(&self, angle: f32, count: usize) -> ForceSweep<'_> {
        let at = |length| ContactLocation {
            length,
            angle,
            radius: self.fingertip_radius(),
        };
        self.sweep(at(0.0), at(self.distal_length()), count)
    }

    /// Figure 4-3: `count` contacts once round the fingertip (theta_c from
    /// -pi, spaced 2 pi / `count`) at `length` (l_f, m) on the finger's own
    /// r_f.
    pub fn around_fingertip(&self, length: f32, count: usize) -> ForceSweep<'_> {
        let at = |angle| ContactLocation {
            length,
            angle,
            radius: self.fingertip_radius(),
        };
        let last = PI - TAU / count.max(1) as f32;
        self.sweep(at(-PI), at(last), count)
    }
}
