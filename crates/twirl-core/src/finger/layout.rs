//! Constructors for the two finger layouts of the project.
//!
//! Both build straight fingers: at zero angles every link points along the
//! base frame's +x.
//!
//! - *Stanford/JPL*: joint 1 turns about the straight finger's own axis
//!   (base +x), joints 2 and 3 about base +y, so the pad (the side a
//!   positive joint 3 angle curls toward) is base -z. With joint 1 along
//!   the finger, a posture with q2 + q3 = 0 lays the distal link parallel
//!   to joint 1's axis, and turning joint 1 then carries a line contact
//!   round without tilting it (FACTS.md, fourth spike). Putting joint 1's
//!   axis across the finger instead would be the same mechanism with q2
//!   offset by a right angle.
//! - *Planar*: all three axes along base +z, the pad on base +y. This is
//!   the stand-in that made the planar sweep round the bar (FACTS.md,
//!   third spike); it is not the Stanford/JPL finger, whose joints 2 and 3
//!   alone form a two-link chain in their plane.

use nalgebra::{Rotation3, Vector3};

use super::error::GeometryError;
use super::geometry::{FingerGeometry, Joint, check_ranges};

/// Link dimensions of a Stanford/JPL-layout finger, m.
///
/// The paper never published its link lengths; these are chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StanfordJplDimensions {
    /// Joint 1 to joint 2, along joint 1's axis: 0.02. It moves the base
    /// away from the object without changing what the tip can reach (joint
    /// 2 stays on joint 1's axis), and gives a simulator a knuckle link.
    pub knuckle_offset: f32,
    /// Joint 2 to joint 3: 0.05. With l_f = 0.05 the tip reaches anywhere
    /// within 0.1 of joint 2 (the annulus 0..0.1), and 50 mm was the
    /// middle link of the fourth spike's best sweep.
    pub middle_length: f32,
    /// l_f, joint 3 to the nominal contact: 0.05, the paper's value.
    pub contact_length: f32,
    /// Joint 3 to the fingertip's end: 0.06, "about 1 cm" beyond l_f as in
    /// the paper.
    pub distal_length: f32,
    /// r_f: 0.005. Two fingertips 10 mm across fit side by side on one
    /// 23.1 mm face of the 4 cm hexagonal bar, and rolling the bar 60
    /// degrees on one moves the contact r_f pi/3 = 5.2 mm, inside the
    /// 11.5 mm half face (FACTS.md: choose bar and fingertip together).
    pub fingertip_radius: f32,
}

impl Default for StanfordJplDimensions {
    fn default() -> Self {
        Self {
            knuckle_offset: 0.02,
            middle_length: 0.05,
            contact_length: 0.05,
            distal_length: 0.06,
            fingertip_radius: 0.005,
        }
    }
}

/// Link dimensions of a planar-layout finger, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarDimensions {
    /// Joint 1 to joint 2, joint 2 to joint 3, joint 3 to the nominal
    /// contact: 0.06, 0.06, 0.025, the links of the third spike, which
    /// swept about 170 degrees round the 4 cm bar without the distal link
    /// entering it. The nominal contact is the end of the distal link,
    /// where the spike's capsule touched end-on.
    pub link_lengths: [f32; 3],
    /// r_f, the distal capsule's radius: 0.005, as in the spike.
    pub fingertip_radius: f32,
}

impl Default for PlanarDimensions {
    fn default() -> Self {
        Self {
            link_lengths: [0.06, 0.06, 0.025],
            fingertip_radius: 0.005,
        }
    }
}

impl FingerGeometry {
    /// A Stanford/JPL-layout finger (see the module docs) with joint 1 at
    /// `base_position` and the base frame `base_rotation` (world from
    /// base).
    ///
    /// Errors: a non-finite or negative dimension, or a result
    /// [`validate`](Self::validate) rejects (for instance a zero contact
    /// length).
    pub fn stanford_jpl(
        base_position: Vector3<f32>,
        base_rotation: Rotation3<f32>,
        dimensions: &StanfordJplDimensions,
    ) -> Result<Self, GeometryError> {
        let d = dimensions;
        check_ranges(&[
            ("knuckle_offset", d.knuckle_offset, 0.0, f32::MAX),
            ("middle_length", d.middle_length, 0.0, f32::MAX),
            ("contact_length", d.contact_length, 0.0, f32::MAX),
            ("distal_length", d.distal_length, 0.0, f32::MAX),
            ("fingertip_radius", d.fingertip_radius, 0.0, f32::MAX),
        ])?;
        let finger = Self::stanford_jpl_unchecked(base_position, base_rotation, d);
        finger.validate()?;
        Ok(finger)
    }

    pub(crate) fn stanford_jpl_unchecked(
        base_position: Vector3<f32>,
        base_rotation: Rotation3<f32>,
        d: &StanfordJplDimensions,
    ) -> Self {
        Self {
            base_position,
            base_rotation,
            joints: [
                Joint {
                    axis: Vector3::x(),
                    link: Vector3::x() * d.knuckle_offset,
                },
                Joint {
                    axis: Vector3::y(),
                    link: Vector3::x() * d.middle_length,
                },
                Joint {
                    axis: Vector3::y(),
                    link: Vector3::x() * d.contact_length,
                },
            ],
            distal_length: d.distal_length,
            fingertip_radius: d.fingertip_radius,
        }
    }

    /// A planar-layout finger (see the module docs): all axes along the
    /// base frame's z.
    ///
    /// Errors: a non-finite or negative dimension, or a result
    /// [`validate`](Self::validate) rejects.
    pub fn planar(
        base_position: Vector3<f32>,
        base_rotation: Rotation3<f32>,
        dimensions: &PlanarDimensions,
    ) -> Result<Self, GeometryError> {
        let d = dimensions;
        check_ranges(&[
            ("link_lengths[0]", d.link_lengths[0], 0.0, f32::MAX),
            ("link_lengths[1]", d.link_lengths[1], 0.0, f32::MAX),
            ("link_lengths[2]", d.link_lengths[2], 0.0, f32::MAX),
            ("fingertip_radius", d.fingertip_radius, 0.0, f32::MAX),
        ])?;
        let finger = Self::planar_unchecked(base_position, base_rotation, d);
        finger.validate()?;
        Ok(finger)
    }

    pub(crate) fn planar_unchecked(
        base_position: Vector3<f32>,
        base_rotation: Rotation3<f32>,
        d: &PlanarDimensions,
    ) -> Self {
        let [l1, l2, l3] = d.link_lengths;
        let joint = |length: f32| Joint {
            axis: Vector3::z(),
            link: Vector3::x() * length,
        };
        Self {
            base_position,
            base_rotation,
            joints: [joint(l1), joint(l2), joint(l3)],
            distal_length: l3,
            fingertip_radius: d.fingertip_radius,
        }
    }

    /// A planar finger with the default dimensions at the world origin,
    /// pointing along world +x (for examples and tests).
    pub fn planar_default_finger() -> Self {
        Self::planar_unchecked(
            Vector3::zeros(),
            Rotation3::identity(),
            &PlanarDimensions::default(),
        )
    }
}
