//! The Stanford/JPL hand as the paper used it: three fingers of three
//! joints on one palm, the thumb opposing two fingers, the cylindrical
//! fingertips lying along the bar.
//!
//! What the paper gives: each finger has three joints, joint 1
//! perpendicular to joints 2 and 3, which are parallel; the thumb opposes
//! the two fingers; the fingertips are cylinders whose line contacts lie
//! along the bar in the twirling pose (Figure 4-2); the servo's contact is
//! l_f = 5 cm along the distal link, "about 1 cm less than the length to
//! the tip". Everything else here is a choice, labelled on its field and
//! justified there; no other source was at hand.
//!
//! The palm is a plane across the bar's axis at `palm_height` above the
//! contacts, every finger pointing from it along -z (toward the bar) at
//! zero joint 1. Each finger's joint 1 axis is fixed in the palm
//! (`mount_offset` from the palm's centre line, fingers 2 and 3
//! `finger_separation` apart): unlike [`super::AxialHandLayout`], no joint
//! 1 runs along the bar's axis, so turning joint 1 swings a fingertip
//! round its own finger's axis, not round the bar. In the twirling posture
//! q = (0, t, -t) the middle link leans out by t toward the palm's edge and
//! joint 3 bends back by t, laying the distal link along the bar with its
//! pad on the face: `sin t = (mount_offset - a - r_f) / middle_length` (a
//! the bar's half size across flats), and the distal link lies along the
//! bar exactly when `palm_height = knuckle + l_f + middle cos t`, the
//! default ([`StanfordJplPalmLayout::line_contact_palm_height`]).
//!
//! The bar: its near end must stay below joint 3 (so links 1 and 2 and
//! joint 3 pass above it, never over its end) and its far end beyond the
//! fingertip's, so the whole fingertip cylinder below the bar's end lies on
//! the face ([`StanfordJplPalmLayout::bar_end_clearances`]). With the
//! contacts at the bar's middle and l_f = 5 cm, an 8 cm bar leaves 1 cm
//! between its end and joint 3 (a 4 mm link radius and 6 mm to spare) and
//! 3 cm beyond the fingertip's end: a 5 cm line contact.
//!
//! What the layout cannot do: bring a finger round to the other side of
//! the bar. Each joint 1 stands `mount_offset` off the centre line on its
//! own side, and no joint angles put a fingertip on a face across the bar
//! (`tests/palm_hand.rs`, `no_finger_reaches_a_face_across_the_bar`), so
//! the paper gait's role cycle, in which every finger takes every face of
//! the held pair in turn, cannot run on it. Other mounts would not be
//! enough: the cycle needs the pinch's contacts to roll along their faces,
//! and a fingertip of this finger lying along the bar rolls only if its
//! distance from joint 1's axis changes, which moves it along the bar
//! (`a_line_contact_that_rolls_along_its_face_moves_along_the_bar`).

use core::f32::consts::PI;

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::error::{GeometryError, InverseKinematicsError};
use super::geometry::{FingerGeometry, check_ranges};
use super::hand::{HandGeometry, check_pinch, pinch_contacts};
use super::inverse::ElbowBranch;
use super::layout::StanfordJplDimensions;
use super::limits::JointLimits;

/// Degrees to radians in a const.
const DEG: f32 = PI / 180.0;

/// The Stanford/JPL hand on one palm; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StanfordJplPalmLayout {
    /// The fingers' links, the same for all three: l_f = 0.05 and the
    /// distal cylinder 0.06 from the paper; knuckle 0.02, middle 0.05 and
    /// r_f = 0.005 are [`StanfordJplDimensions`]'s labelled choices.
    pub dimensions: StanfordJplDimensions,
    /// Bar size across flats, m: 0.04, the simulator's hexagon (a choice:
    /// two 10 mm fingertips side by side fit on one 23.1 mm face).
    pub bar_across_flats: f32,
    /// Distance of each joint 1 axis from the palm's centre line (the
    /// plane through the bar's axis between the thumb and the fingers), m:
    /// 0.06, a choice: with the 4 cm bar and r_f = 5 mm it leans the
    /// middle link out by t = asin(0.035 / 0.05) = 44.4 degrees, near the
    /// 45 degrees that keeps the finger far from straight (singular).
    pub mount_offset: f32,
    /// Distance between fingers 2 and 3's joint 1 axes, m: 0.012, a choice
    /// leaving 2 mm between their 10 mm fingertips and 5.5 mm from each
    /// contact to the face's corner.
    pub finger_separation: f32,
    /// The palm's distance above the contacts along the bar, m: the bar's
    /// pose in the palm. Default
    /// [`StanfordJplPalmLayout::line_contact_palm_height`], 0.1057: the
    /// distance that lays the distal links along the bar.
    pub palm_height: f32,
    /// Height of the contacts along the bar, m: 0, the bar's middle (the
    /// bar's centre is the world origin).
    pub contact_height: f32,
    /// Each joint's range, the same for every finger (a choice: the paper
    /// gives none). Joint 1 +-40 degrees: the twirl moves a contact a few
    /// mm along its face, a few degrees of joint 1 at the 35 mm the
    /// fingertip sits from joint 1's axis, and 40 degrees swings it 24 mm,
    /// past the face. Joint 2 -10..100 and joint 3 -100..10 degrees:
    /// contain the twirling posture (t, -t) for t from 0 to 90 degrees
    /// with 10 degrees to spare, and keep the distal link from folding onto
    /// the middle link.
    pub joint_limits: JointLimits,
}

impl Default for StanfordJplPalmLayout {
    fn default() -> Self {
        let mut layout = Self {
            dimensions: StanfordJplDimensions::default(),
            bar_across_flats: 0.04,
            mount_offset: 0.06,
            finger_separation: 0.012,
            palm_height: 0.0,
            contact_height: 0.0,
            joint_limits: JointLimits {
                lower_rad: [-40.0 * DEG, -10.0 * DEG, -100.0 * DEG],
                upper_rad: [40.0 * DEG, 100.0 * DEG, 10.0 * DEG],
            },
        };
        layout.palm_height = layout.line_contact_palm_height().unwrap_or(0.1);
        layout
    }
}

impl StanfordJplPalmLayout {
    /// t, the middle link's lean in the twirling posture, rad: `asin((
    /// mount_offset - a - r_f) / middle_length)`. Errors: the mounts too
    /// close to the bar (t <= 0) or too far for the middle link
    /// (`mount_offset`, named).
    pub fn middle_link_tilt(&self) -> Result<f32, GeometryError> {
        let d = &self.dimensions;
        let reach = self.mount_offset - 0.5 * self.bar_across_flats - d.fingertip_radius;
        let sine = reach / d.middle_length;
        if !(sine.is_finite() && sine > 0.0 && sine <= 1.0) {
            return Err(GeometryError::OutOfRange {
                field: "mount_offset",
                value: self.mount_offset,
            });
        }
        Ok(libm::asinf(sine))
    }

    /// The palm height that lays the distal links along the bar:
    /// `knuckle + l_f + middle cos t`, m.
    pub fn line_contact_palm_height(&self) -> Result<f32, GeometryError> {
        let d = &self.dimensions;
        let t = self.middle_link_tilt()?;
        Ok(d.knuckle_offset + d.contact_length + d.middle_length * libm::cosf(t))
    }

    /// Where each pad touches the bar in the twirling posture (world, m),
    /// with the face's inward normal: the thumb centred on the -y face,
    /// fingers 2 and 3 at -x and +x on the +y face.
    pub fn nominal_contacts(&self) -> [(Vector3<f32>, Vector3<f32>); 3] {
        pinch_contacts(
            self.bar_across_flats,
            self.finger_separation,
            self.contact_height,
        )
    }

    /// The hand: each finger's joint 1 on the palm, above its nominal
    /// contact. Errors name the field: a non-finite number, a bar size
    /// not > 0, a negative separation, a palm height not > 0, mounts the
    /// middle link cannot bring to the bar, bad joint limits, or a finger
    /// [`FingerGeometry::stanford_jpl`] rejects.
    pub fn hand(&self) -> Result<HandGeometry, GeometryError> {
        check_pinch(
            self.bar_across_flats,
            self.finger_separation,
            self.contact_height,
        )?;
        check_ranges(&[
            ("palm_height", self.palm_height, f32::MIN_POSITIVE, f32::MAX),
            ("mount_offset", self.mount_offset, 0.0, f32::MAX),
        ])?;
        self.middle_link_tilt()?;
        self.joint_limits.validate()?;
        let palm_z = self.contact_height + self.palm_height;
        let distal = -Vector3::z();
        let mut fingers = [FingerGeometry::stanford_jpl_unchecked(
            Vector3::zeros(),
            Rotation3::identity(),
            &self.dimensions,
        ); 3];
        for (finger, (contact, normal)) in fingers.iter_mut().zip(self.nominal_contacts()) {
            // The mount: above the contact, mount_offset from the centre
            // line on the contact's side.
            let side = -normal.y.signum();
            let base = Vector3::new(contact.x, side * self.mount_offset, palm_z);
            // Base frame: x along joint 1 (out of the palm, -z), z = -pad.
            let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
                distal,
                (-normal).cross(&distal),
                -normal,
            ]));
            *finger = FingerGeometry::stanford_jpl(base, rotation, &self.dimensions)?;
        }
        Ok(HandGeometry { fingers })
    }

    /// The joint angles putting each finger's servo point (r_f outside its
    /// nominal contact) on its target, joint 3 bent back, within the joint
    /// limits: (0, t, -t) at the default palm height. Errors: the hand's,
    /// or a target out of reach or outside the limits.
    pub fn nominal_joint_angles(&self) -> Result<[[f32; 3]; 3], InverseKinematicsError> {
        let hand = self.hand()?;
        let r_f = self.dimensions.fingertip_radius;
        let mut q = [[0.0; 3]; 3];
        for (i, (contact, normal)) in self.nominal_contacts().iter().enumerate() {
            q[i] = hand.fingers[i].inverse_kinematics_stanford_jpl_within(
                &(contact - normal * r_f),
                ElbowBranch::Extended,
                &self.joint_limits,
            )?;
        }
        Ok(q)
    }

    /// For a bar of length `bar_length` (m) centred on the world origin:
    /// how far joint 3 sits above the bar's near (+z) end, and how far the
    /// bar's far end lies beyond the fingertip's end, m, in the twirling
    /// posture. Both positive: no link reaches the bar's end and the whole
    /// fingertip below it lies on the face.
    pub fn bar_end_clearances(&self, bar_length: f32) -> (f32, f32) {
        let d = &self.dimensions;
        let half = 0.5 * bar_length;
        let joint3 = self.contact_height + d.contact_length;
        let tip_end = joint3 - d.distal_length - d.fingertip_radius;
        (joint3 - half, tip_end + half)
    }
}
