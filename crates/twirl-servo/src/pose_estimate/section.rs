//! The bar's cross-section as the estimator knows it: a regular polygon or
//! a rectangle, faces numbered counter-clockwise from the bottom one, as
//! twirl-sim's `BarSection` numbers them.

use nalgebra::Vector2;
use twirl_core::trig::sin_cos;

use super::MAX_FACES;
use super::error::PoseEstimateError;

/// The cross-section in the bar's own frame (origin at its centre).
///
/// Faces are numbered counter-clockwise; face 0 is the bottom one (its
/// outward normal is -y), so a hexagon's face 3 and a rectangle's face 2
/// are the top, parallel to it: twirl-sim's `BarSection` convention.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Section {
    /// A regular polygon of `faces` faces and circumradius
    /// `circumradius_m` (m): a hexagon of across-flats w has circumradius
    /// w / sqrt 3.
    Regular {
        /// Number of faces, 3 to [`MAX_FACES`].
        faces: usize,
        /// Centre to vertex, m.
        circumradius_m: f32,
    },
    /// A rectangle: face 0 at y = -half_height, 1 at x = +half_width, 2 at
    /// y = +half_height, 3 at x = -half_width.
    Rectangle {
        /// Half the extent along x, m.
        half_width_m: f32,
        /// Half the extent along y (across faces 0 and 2), m.
        half_height_m: f32,
    },
}

/// One face in the bar's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionFace {
    /// Unit outward normal.
    pub outward: Vector2<f32>,
    /// Unit direction along the face, counter-clockwise about the bar
    /// (`outward` turned by +90 degrees).
    pub tangent: Vector2<f32>,
    /// Distance from the centre to the face's plane, m; the foot of that
    /// perpendicular is the face's midpoint.
    pub offset_m: f32,
    /// Half the face's length, m.
    pub half_length_m: f32,
}

fn positive(field: &'static str, value: f32) -> Result<(), PoseEstimateError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PoseEstimateError::OutOfRange { field, value })
    }
}

impl Section {
    /// The regular hexagon with `across_flats_m` between parallel faces.
    pub fn hexagon(across_flats_m: f32) -> Self {
        Self::Regular {
            faces: 6,
            circumradius_m: across_flats_m / libm::sqrtf(3.0),
        }
    }

    /// Checks the numbers, naming the field at fault.
    pub fn validate(&self) -> Result<(), PoseEstimateError> {
        match *self {
            Self::Regular {
                faces,
                circumradius_m,
            } => {
                if !(3..=MAX_FACES).contains(&faces) {
                    return Err(PoseEstimateError::FaceCount { faces });
                }
                positive("section.circumradius_m", circumradius_m)
            }
            Self::Rectangle {
                half_width_m,
                half_height_m,
            } => {
                positive("section.half_width_m", half_width_m)?;
                positive("section.half_height_m", half_height_m)
            }
        }
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        match *self {
            Self::Regular { faces, .. } => faces,
            Self::Rectangle { .. } => 4,
        }
    }

    /// Face `i`, or `None` past the last face.
    pub fn face(&self, i: usize) -> Option<SectionFace> {
        if i >= self.face_count() {
            return None;
        }
        let (outward, offset_m, half_length_m) = match *self {
            Self::Regular {
                faces,
                circumradius_m,
            } => {
                // Face i's midpoint is at -pi/2 + 2 pi i / n.
                let a = -core::f32::consts::FRAC_PI_2
                    + core::f32::consts::TAU * i as f32 / faces as f32;
                let (s, c) = sin_cos(a);
                let (half_s, half_c) = sin_cos(core::f32::consts::PI / faces as f32);
                (
                    Vector2::new(c, s),
                    circumradius_m * half_c,
                    circumradius_m * half_s,
                )
            }
            Self::Rectangle {
                half_width_m: w,
                half_height_m: h,
            } => match i {
                0 => (Vector2::new(0.0, -1.0), h, w),
                1 => (Vector2::new(1.0, 0.0), w, h),
                2 => (Vector2::new(0.0, 1.0), h, w),
                _ => (Vector2::new(-1.0, 0.0), w, h),
            },
        };
        Some(SectionFace {
            outward,
            tangent: Vector2::new(-outward.y, outward.x),
            offset_m,
            half_length_m,
        })
    }

    /// The face parallel to face `i` on the other side, if there is one
    /// (a regular polygon with an even count, or a rectangle).
    pub fn opposite(&self, i: usize) -> Option<usize> {
        let n = self.face_count();
        (i < n && n.is_multiple_of(2)).then_some((i + n / 2) % n)
    }

    /// Centre to vertex, m: the length scale of the section.
    pub fn circumradius_m(&self) -> f32 {
        match *self {
            Self::Regular { circumradius_m, .. } => circumradius_m,
            Self::Rectangle {
                half_width_m,
                half_height_m,
            } => libm::hypotf(half_width_m, half_height_m),
        }
    }
}
