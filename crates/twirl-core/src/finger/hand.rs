//! The hand: three fingers placed round the bar, and the two default
//! layouts.
//!
//! World frame (the whole project's): origin at the nominal bar centre, z
//! along the bar (the twirl axis), twirling plane x-y. The bar is a hexagon
//! of 4 cm across flats with a parallel pair of faces at y = +-2 cm.
//!
//! Finger order follows the planar hand, whose gait the
//! simulator starts from: `fingers[0]` is the thumb, alone on the -y face;
//! `fingers[1]` and `fingers[2]` oppose it on the +y face, at -x and +x.
//! Two fingers that hold must sit on (nearly) parallel faces (below mu =
//! tan 30 no pinch on other hexagon faces holds), hence a thumb opposing
//! two fingers.

use core::f32::consts::FRAC_PI_4;
use core::fmt;

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::error::GeometryError;
use super::geometry::{FingerGeometry, check_ranges};
use super::layout::{PlanarDimensions, StanfordJplDimensions};
use crate::trig::sin_cos;

/// Three fingers; see the module docs for their order and frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandGeometry {
    /// The thumb, then the two fingers opposing it.
    pub fingers: [FingerGeometry; 3],
}

/// A finger of a [`HandGeometry`] is unusable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandGeometryError {
    /// 0, 1 or 2.
    pub finger: usize,
    /// What is wrong with it.
    pub error: GeometryError,
}

impl fmt::Display for HandGeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "fingers[{}]: {}", self.finger, self.error)
    }
}

impl core::error::Error for HandGeometryError {}

impl Default for HandGeometry {
    /// The Stanford/JPL layout of [`StanfordJplHandLayout::default`].
    fn default() -> Self {
        StanfordJplHandLayout::default().build()
    }
}

impl HandGeometry {
    /// The planar stand-in of [`PlanarHandLayout::default`].
    pub fn planar_default() -> Self {
        PlanarHandLayout::default().build()
    }

    /// [`FingerGeometry::validate`] for each finger.
    pub fn validate(&self) -> Result<(), HandGeometryError> {
        for (finger, geometry) in self.fingers.iter().enumerate() {
            geometry
                .validate()
                .map_err(|error| HandGeometryError { finger, error })?;
        }
        Ok(())
    }
}

/// The checks every pinch layout makes of its bar size (> 0), finger
/// spacing (>= 0) and contact height (finite), naming the field.
pub(super) fn check_pinch(
    bar_across_flats: f32,
    finger_spacing: f32,
    contact_height: f32,
) -> Result<(), GeometryError> {
    check_ranges(&[
        (
            "bar_across_flats",
            bar_across_flats,
            f32::MIN_POSITIVE,
            f32::MAX,
        ),
        ("finger_spacing", finger_spacing, 0.0, f32::MAX),
        ("contact_height", contact_height, f32::MIN, f32::MAX),
    ])
}

/// Contacts on the bar's parallel faces: the thumb centred on the -y face,
/// fingers 2 and 3 at -x and +x on the +y face; returned with the faces'
/// inward normals.
pub(super) fn pinch_contacts(
    across_flats: f32,
    spacing: f32,
    z: f32,
) -> [(Vector3<f32>, Vector3<f32>); 3] {
    let a = 0.5 * across_flats;
    let s = 0.5 * spacing;
    [
        (Vector3::new(0.0, -a, z), Vector3::y()),
        (Vector3::new(-s, a, z), -Vector3::y()),
        (Vector3::new(s, a, z), -Vector3::y()),
    ]
}

/// The default 3D hand: Stanford/JPL-layout fingers holding the bar from
/// above its +z end, each fingertip lying along the bar (a line contact, as
/// the paper needed to stop yaw) with its pad on a face.
///
/// Each finger's nominal posture is q = (0, t, -t), t =
/// `middle_link_tilt`: the distal link parallel to the bar's axis pointing
/// -z, the middle link tilted outward by t, joint 1's axis along the distal
/// link (so joint 1 swings the line contact round without tilting it) and
/// joint 3 bent back by t. The pad touches the face at the nominal contact
/// point; the servo's assumed point (r_f = 0) is r_f outside the face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StanfordJplHandLayout {
    /// The fingers' links (the same for all three).
    pub dimensions: StanfordJplDimensions,
    /// Bar size across flats: 0.04 m, the bar twirl-sim twirls (a 2.5 cm bar
    /// left too little face for two fingertips).
    pub bar_across_flats: f32,
    /// Centre distance between fingers 2 and 3 along their face: 0.012 m,
    /// leaving 2 mm between 10 mm fingertips and 5.5 mm from each
    /// fingertip's contact to the face's corner.
    pub finger_spacing: f32,
    /// t, rad: pi/4. Joint 3 bent back by t keeps the posture away from the
    /// straight (singular) finger, puts the fingertip's singular point r_f
    /// cot t = 5 mm from joint 3, far behind the contact at l_f, and makes
    /// the posture convergent (section 4; see `contact`).
    pub middle_link_tilt: f32,
    /// z of the contacts, m: 0, the twirling plane through the bar centre.
    pub contact_height: f32,
}

impl Default for StanfordJplHandLayout {
    fn default() -> Self {
        Self {
            dimensions: StanfordJplDimensions::default(),
            bar_across_flats: 0.04,
            finger_spacing: 0.012,
            middle_link_tilt: FRAC_PI_4,
            contact_height: 0.0,
        }
    }
}

impl StanfordJplHandLayout {
    /// The hand. Errors: a non-finite number, a bar size not > 0, a
    /// negative spacing, a tilt outside (0, pi/2], or a finger that
    /// [`FingerGeometry::stanford_jpl`] rejects.
    pub fn hand(&self) -> Result<HandGeometry, GeometryError> {
        check_pinch(
            self.bar_across_flats,
            self.finger_spacing,
            self.contact_height,
        )?;
        check_ranges(&[(
            "middle_link_tilt",
            self.middle_link_tilt,
            1e-3,
            core::f32::consts::FRAC_PI_2,
        )])?;
        let hand = self.build();
        for finger in &hand.fingers {
            FingerGeometry::stanford_jpl(
                finger.base_position,
                finger.base_rotation,
                &self.dimensions,
            )?;
        }
        Ok(hand)
    }

    /// The nominal joint angles of each finger, rad: (0, t, -t).
    pub fn nominal_joint_angles(&self) -> [[f32; 3]; 3] {
        let t = self.middle_link_tilt;
        [[0.0, t, -t]; 3]
    }

    /// Where each pad touches the bar at the nominal posture (world, m),
    /// with the face's inward normal.
    pub fn nominal_contacts(&self) -> [(Vector3<f32>, Vector3<f32>); 3] {
        pinch_contacts(
            self.bar_across_flats,
            self.finger_spacing,
            self.contact_height,
        )
    }

    fn build(&self) -> HandGeometry {
        let d = &self.dimensions;
        let (s, c) = sin_cos(self.middle_link_tilt);
        let distal = -Vector3::z();
        HandGeometry {
            fingers: self.nominal_contacts().map(|(contact, normal)| {
                let joint3 = contact - normal * d.fingertip_radius - distal * d.contact_length;
                let middle = distal * c + normal * s;
                let joint2 = joint3 - middle * d.middle_length;
                let base = joint2 - distal * d.knuckle_offset;
                // Base frame: x along the distal link at the nominal
                // posture (joint 1's axis), z = -pad.
                let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
                    distal,
                    (-normal).cross(&distal),
                    -normal,
                ]));
                FingerGeometry::stanford_jpl_unchecked(base, rotation, d)
            }),
        }
    }
}

/// The planar stand-in: three in-plane fingers in
/// the twirling plane, bases 0.12 m from the bar centre, each pointing at
/// the bar at zero angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarHandLayout {
    /// The fingers' links (the same for all three).
    pub dimensions: PlanarDimensions,
    /// Distance of the bases from the bar centre: 0.12 m.
    pub base_radius: f32,
    /// Polar angles of the bases about z, rad: 272, 155 and 33 degrees,
    /// chosen so that each fingertip stayed inside its own sector of
    /// 146-167 degrees while the gait turned the bar.
    pub base_angles: [f32; 3],
    /// Bar size across flats for [`nominal_tip_targets`](Self::nominal_tip_targets): 0.04 m.
    pub bar_across_flats: f32,
    /// Centre distance between fingers 2 and 3 along their face: 0.012 m.
    pub finger_spacing: f32,
}

impl Default for PlanarHandLayout {
    fn default() -> Self {
        Self {
            dimensions: PlanarDimensions::default(),
            base_radius: 0.12,
            base_angles: [
                272.0_f32.to_radians(),
                155.0_f32.to_radians(),
                33.0_f32.to_radians(),
            ],
            bar_across_flats: 0.04,
            finger_spacing: 0.012,
        }
    }
}

impl PlanarHandLayout {
    /// The hand. Errors: a non-finite number, a base radius or bar size not
    /// > 0, or a finger that [`FingerGeometry::planar`] rejects.
    pub fn hand(&self) -> Result<HandGeometry, GeometryError> {
        let [b0, b1, b2] = self.base_angles;
        check_ranges(&[
            ("base_radius", self.base_radius, f32::MIN_POSITIVE, f32::MAX),
            ("base_angles[0]", b0, f32::MIN, f32::MAX),
            ("base_angles[1]", b1, f32::MIN, f32::MAX),
            ("base_angles[2]", b2, f32::MIN, f32::MAX),
        ])?;
        check_pinch(self.bar_across_flats, self.finger_spacing, 0.0)?;
        let hand = self.build();
        for finger in &hand.fingers {
            FingerGeometry::planar(finger.base_position, finger.base_rotation, &self.dimensions)?;
        }
        Ok(hand)
    }

    /// For each finger, a tip target touching the bar end-on and the distal
    /// direction to ask for (along the face's inward normal): the tip is
    /// the capsule's end centre, r_f outside the contact on the face (the
    /// same contacts as [`StanfordJplHandLayout::nominal_contacts`], in the
    /// plane z = 0).
    pub fn nominal_tip_targets(&self) -> [(Vector3<f32>, Vector3<f32>); 3] {
        pinch_contacts(self.bar_across_flats, self.finger_spacing, 0.0)
            .map(|(contact, normal)| (contact - normal * self.dimensions.fingertip_radius, normal))
    }

    fn build(&self) -> HandGeometry {
        HandGeometry {
            fingers: self.base_angles.map(|angle| {
                let (s, c) = sin_cos(angle);
                let base = Vector3::new(c, s, 0.0) * self.base_radius;
                // Base x toward the bar centre: turned by angle + pi.
                let rotation = Rotation3::from_matrix_unchecked(Matrix3::new(
                    -c, s, 0.0, -s, -c, 0.0, 0.0, 0.0, 1.0,
                ));
                FingerGeometry::planar_unchecked(base, rotation, &self.dimensions)
            }),
        }
    }
}
