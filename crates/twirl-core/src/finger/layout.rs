//! Constructors for the finger layouts of the project.
//!
//! All build straight fingers: at zero angles every link points along the
//! base frame's +x.
//!
//! - *Stanford/JPL*: joint 1 turns about the straight finger's own axis
//!   (base +x), joints 2 and 3 about base +y, so the pad (the side a
//!   positive joint 3 angle curls toward) is base -z. With joint 1 along
//!   the finger, a posture with q2 + q3 = 0 lays the distal link parallel
//!   to joint 1's axis, and turning joint 1 then carries a line contact
//!   round without tilting it (tried in twirl-sim). Putting joint 1's
//!   axis across the finger instead would be the same mechanism with q2
//!   offset by a right angle.
//! - *Planar*: all three axes along base +z, the pad on base +y. This is
//!   the stand-in that twirls the bar in twirl-sim; it is not the Stanford/JPL finger, whose joints 2 and 3
//!   alone form a two-link chain in their plane.

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::error::{GeometryError, InverseKinematicsError, Layout};
use super::geometry::{FingerGeometry, Joint, check_ranges};
use super::hand::{HandGeometry, check_pinch, pinch_contacts};
use super::inverse::{ElbowBranch, PARALLEL_TOLERANCE};
use crate::finite::check_vector;
use crate::trig::sin_cos;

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
    /// middle link of the best sweep tried in twirl-sim.
    pub middle_length: f32,
    /// l_f, joint 3 to the nominal contact: 0.05, the paper's value.
    pub contact_length: f32,
    /// Joint 3 to the fingertip's end: 0.06, "about 1 cm" beyond l_f as in
    /// the paper.
    pub distal_length: f32,
    /// r_f: 0.005. Two fingertips 10 mm across fit side by side on one
    /// 23.1 mm face of the 4 cm hexagonal bar, and rolling the bar 60
    /// degrees on one moves the contact r_f pi/3 = 5.2 mm, inside the
    /// 11.5 mm half face (choose bar and fingertip together).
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
    /// contact: 0.06, 0.06, 0.025, the planar hand's links, which
    /// swept about 170 degrees round the 4 cm bar without the distal link
    /// entering it. The nominal contact is the end of the distal link,
    /// where a capsule fingertip touched end-on.
    pub link_lengths: [f32; 3],
    /// r_f, the distal capsule's radius: 0.005.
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

/// The 3D hand (the simulator's default in 3D): three Stanford/JPL fingers
/// whose joint 1 runs parallel to the bar's axis, so that joint 1 carries a
/// fingertip lying along the bar round the bar without tilting it.
///
/// # Why this layout
///
/// A three-joint finger sets only its tip; the distal link's direction
/// follows. For a line contact the fingertip cylinder must lie flat on the
/// face: its axis parallel to the face plane. With joint 1 parallel to the
/// bar and the finger in the posture (q1, q2, -q2), the distal link is
/// parallel to joint 1 and so to the bar *exactly*, for every q1 and q2:
/// the fingertip lies along the bar's axis wherever it is, and its contact
/// with any face is a line. What the posture cannot choose is the contact's
/// height: the tip sits `l_2 cos q2` along the axis from joint 2, and q2 is
/// set by the tip's distance from joint 1's axis (`l_2 sin |q2|`). So the
/// layout asks the twirling gait to leave the height along the bar free
/// (zero stiffness along the bar) and to hold the distal link along the
/// bar; the height then moves by at most 2.6 mm over a finger's sector
/// (twirl-sim's `hand_setup` tests: 170-degree sectors, contacts up to 8
/// mm along a face), which a 70 mm line contact does not mind.
///
/// - The thumb (`fingers[0]`) comes from the -z end of the bar with joint 1
///   *on* the bar's axis: its distance from joint 1 is the fingertip's from
///   the bar, so it can ride a full circle at constant height.
/// - Fingers 2 and 3 come from the +z end: two fingers cannot share the
///   axis, so their joint 1 axes sit `base_offsets` (6 mm) off it, each on
///   the side of its own sector (polar angles `base_angles`, the third
///   planar hand's sector centres, 155 and 33 degrees). Each middle link
///   then reaches outward from its own side and the two never cross; the
///   knuckles stand 10.5 mm apart, clear of each other at a link radius of
///   4 mm; the closest two fingers' links come in any order the gait
///   keeps is 1.7 mm (two fingertip cylinders sharing a face). The thumb
///   works the bar's lower half and the fingers its upper half, so the
///   thumb and a finger pass one another staggered along the bar's length.
/// - Rejected: joint 1 across the bar (tried in twirl-sim: 171-192 degrees
///   of sweep with 15-17 degrees of tilt, at a constant height), and joint
///   1 along the distal link but off the bar's axis at a constant height
///   (the tilt grows with the tip's distance change from joint 1's axis;
///   7.7 degrees over 315 degrees when tried), because any tilt of a
///   50-70 mm cylinder into the face lifts one end and leaves a point
///   contact: 1 degree lifts the far end 1 mm, three times the contacts'
///   0.3 mm sink.
/// - l_f = 60 mm puts joint 3 10 mm beyond the end of the 10 cm bar when
///   the contact is at its middle (z = 0), so the middle link clears the
///   bar's end; the distal cylinder (80 mm) lies on the face from 20 mm
///   past the middle to the bar's end: a 70 mm line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialHandLayout {
    /// The fingers' links (the same for all three): knuckle 0.02, middle
    /// 0.05, l_f 0.06, distal cylinder 0.08, r_f 0.005.
    pub dimensions: StanfordJplDimensions,
    /// Bar size across flats: 0.04 m.
    pub bar_across_flats: f32,
    /// Centre distance of fingers 2 and 3 along their face: 0.012 m. It
    /// sets the nominal contacts, and from them each finger's base height
    /// along the bar and its joint 1 zero; the joint 1 axes themselves
    /// (`base_offsets`, `base_angles`) are the hand's and stay 10.5 mm
    /// apart whatever the grasp's spacing.
    pub finger_spacing: f32,
    /// Height of the nominal contacts along the bar, m: 0 (the bar's
    /// middle).
    pub contact_height: f32,
    /// The end of the bar each finger comes from: -1 (the -z end) or +1.
    /// Default [-1, 1, 1]: the thumb from below, the fingers from above.
    pub ends: [f32; 3],
    /// Distance of each joint 1 axis from the bar's axis, m: [0, 0.006,
    /// 0.006].
    pub base_offsets: [f32; 3],
    /// Polar angle (about z) of each offset, rad: 272, 155 and 33 degrees
    /// (the thumb's is unused at zero offset).
    pub base_angles: [f32; 3],
}

impl Default for AxialHandLayout {
    fn default() -> Self {
        Self {
            dimensions: StanfordJplDimensions {
                knuckle_offset: 0.02,
                middle_length: 0.05,
                contact_length: 0.06,
                distal_length: 0.08,
                fingertip_radius: 0.005,
            },
            bar_across_flats: 0.04,
            finger_spacing: 0.012,
            contact_height: 0.0,
            ends: [-1.0, 1.0, 1.0],
            base_offsets: [0.0, 0.006, 0.006],
            base_angles: [
                272.0_f32.to_radians(),
                155.0_f32.to_radians(),
                33.0_f32.to_radians(),
            ],
        }
    }
}

const END_FIELDS: [&str; 3] = ["ends[0]", "ends[1]", "ends[2]"];
const OFFSET_FIELDS: [&str; 3] = ["base_offsets[0]", "base_offsets[1]", "base_offsets[2]"];
const ANGLE_FIELDS: [&str; 3] = ["base_angles[0]", "base_angles[1]", "base_angles[2]"];

impl AxialHandLayout {
    /// The hand. Errors: a non-finite number, a bar size not > 0, a
    /// negative spacing or offset, an end other than -1 or +1, a nominal
    /// contact out of the middle link's reach (`dimensions.middle_length`),
    /// or a finger [`FingerGeometry::stanford_jpl`] rejects.
    pub fn hand(&self) -> Result<HandGeometry, GeometryError> {
        check_pinch(
            self.bar_across_flats,
            self.finger_spacing,
            self.contact_height,
        )?;
        for i in 0..3 {
            check_ranges(&[
                (END_FIELDS[i], self.ends[i], -1.0, 1.0),
                (OFFSET_FIELDS[i], self.base_offsets[i], 0.0, f32::MAX),
                (ANGLE_FIELDS[i], self.base_angles[i], f32::MIN, f32::MAX),
            ])?;
            if self.ends[i].abs() != 1.0 {
                return Err(GeometryError::OutOfRange {
                    field: END_FIELDS[i],
                    value: self.ends[i],
                });
            }
        }
        let d = &self.dimensions;
        // Validates the dimensions once, at the origin.
        FingerGeometry::stanford_jpl(Vector3::zeros(), Rotation3::identity(), d)?;
        let mut fingers =
            [FingerGeometry::stanford_jpl_unchecked(Vector3::zeros(), Rotation3::identity(), d); 3];
        for (i, slot) in fingers.iter_mut().enumerate() {
            let (reach, finger) = self.finger(i);
            if !(reach > 1e-6 && reach <= d.middle_length) {
                return Err(GeometryError::OutOfRange {
                    field: "dimensions.middle_length",
                    value: d.middle_length,
                });
            }
            finger.validate()?;
            *slot = finger;
        }
        Ok(HandGeometry { fingers })
    }

    /// Where each pad touches the bar at the nominal posture (world, m),
    /// with the face's inward normal: the thumb centred on the -y face,
    /// fingers 2 and 3 at -x and +x on the +y face.
    pub fn nominal_contacts(&self) -> [(Vector3<f32>, Vector3<f32>); 3] {
        pinch_contacts(
            self.bar_across_flats,
            self.finger_spacing,
            self.contact_height,
        )
    }

    /// The nominal joint angles, rad: (0, -t, t) with sin t the tip's
    /// distance from joint 1's axis over the middle link (the distal link
    /// along the bar, the pad toward joint 1's axis: the flexed branch).
    pub fn nominal_joint_angles(&self) -> [[f32; 3]; 3] {
        let l2 = self.dimensions.middle_length;
        [0, 1, 2].map(|i| {
            let (reach, _) = self.finger(i);
            let t = libm::asinf((reach / l2).clamp(-1.0, 1.0));
            [0.0, -t, t]
        })
    }

    /// Finger `i` (0..3) without checks, with its nominal tip's distance
    /// from joint 1's axis.
    fn finger(&self, i: usize) -> (f32, FingerGeometry) {
        let d = &self.dimensions;
        let index = i.min(2);
        let (contact, normal) = self.nominal_contacts()[index];
        let tip = contact - normal * d.fingertip_radius;
        let end = self.ends[index];
        let (s, c) = sin_cos(self.base_angles[index]);
        let axis_point = Vector3::new(c, s, 0.0) * self.base_offsets[index];
        let mut offset = tip - axis_point;
        offset.z = 0.0;
        let reach = offset.norm();
        let outward = if reach > 0.0 {
            offset / reach
        } else {
            Vector3::x()
        };
        let l2 = d.middle_length;
        let along = libm::sqrtf((l2 * l2 - reach * reach).max(0.0));
        let height = tip.z + end * (d.knuckle_offset + along + d.contact_length);
        let base = Vector3::new(axis_point.x, axis_point.y, height);
        // Base frame: x along joint 1 (toward the bar's middle), z along
        // the nominal tip's offset from joint 1's axis, so q1 = 0 there and
        // a negative q2 swings the middle link out toward it.
        let x = Vector3::z() * -end;
        let y = outward.cross(&x);
        let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, outward]));
        (
            reach,
            FingerGeometry::stanford_jpl_unchecked(base, rotation, d),
        )
    }
}

impl FingerGeometry {
    /// Joint angles (q1, q2, -q2) of a finger built by
    /// [`FingerGeometry::stanford_jpl`] that lay the distal link parallel
    /// to joint 1's axis with its centre line through the line parallel to
    /// that axis through `point` (world, m); returned with the tip (the
    /// nominal contact) they give. This is the line-contact posture of
    /// [`AxialHandLayout`]: only `point`'s offset from joint 1's axis
    /// matters, and the tip's position along the axis follows from it.
    ///
    /// [`ElbowBranch::Flexed`] (q2 <= 0 <= q3) puts the pad toward joint
    /// 1's axis, [`ElbowBranch::Extended`] away from it.
    ///
    /// Errors: a non-finite `point`; [`InverseKinematicsError::WrongLayout`]
    /// unless the joints are as the constructor makes them (joint 1 and
    /// every link along the base x, joints 2 and 3 along base y);
    /// [`InverseKinematicsError::OutOfReach`] if `point` is farther from
    /// joint 1's axis than the middle link is long; a geometry
    /// [`validate`](Self::validate) rejects.
    pub fn posture_along_joint_1(
        &self,
        point: &Vector3<f32>,
        elbow: ElbowBranch,
    ) -> Result<([f32; 3], Vector3<f32>), InverseKinematicsError> {
        self.validate()?;
        check_vector(point, ["point.x", "point.y", "point.z"])?;
        let [j1, j2, j3] = &self.joints;
        let straight = |v: &Vector3<f32>| v.y.abs() + v.z.abs() <= PARALLEL_TOLERANCE * v.norm();
        let x = Vector3::x();
        let y = Vector3::y();
        if (j1.axis - x).norm() > PARALLEL_TOLERANCE
            || (j2.axis - y).norm() > PARALLEL_TOLERANCE
            || (j3.axis - y).norm() > PARALLEL_TOLERANCE
            || !(straight(&j1.link) && straight(&j2.link) && straight(&j3.link))
            || j2.link.x <= 0.0
            || j3.link.x <= 0.0
        {
            return Err(InverseKinematicsError::WrongLayout {
                expected: Layout::StanfordJpl,
                reason: "posture_along_joint_1 needs joint 1 along the straight finger \
                         and joints 2 and 3 across it, as FingerGeometry::stanford_jpl builds",
            });
        }
        let p = self
            .base_rotation
            .inverse_transform_vector(&(point - self.base_position));
        let (knuckle, l2, lf) = (j1.link.x, j2.link.x, j3.link.x);
        let reach = libm::sqrtf(p.y * p.y + p.z * p.z);
        if reach > l2 {
            return Err(InverseKinematicsError::OutOfReach {
                target: (*point).into(),
                distance: reach,
                min: 0.0,
                max: l2,
            });
        }
        // In the base frame the middle link at (q1, q2) points along
        // (cos q2, sin q1 sin q2, -cos q1 sin q2): its (y, z) offset from
        // joint 1's axis, l2 sin q2 (sin q1, -cos q1), must be the point's.
        let tilt = libm::asinf(reach / l2);
        let (q1, q2) = match elbow {
            ElbowBranch::Flexed => (libm::atan2f(-p.y, p.z), -tilt),
            ElbowBranch::Extended => (libm::atan2f(p.y, -p.z), tilt),
        };
        let along = knuckle + l2 * libm::sqrtf((1.0 - (reach / l2) * (reach / l2)).max(0.0)) + lf;
        let tip_base = Vector3::new(along, p.y, p.z);
        let tip = self.base_position + self.base_rotation * tip_base;
        Ok(([q1, q2, -q2], tip))
    }
}
