//! From the configuration to the hand: twirl-core's finger layout, where
//! each fingertip first touches the bar, and the joint angles that put it
//! there (inverse kinematics; an unreachable placement is a configuration
//! error).
//!
//! The Stanford/JPL layout (3D mode's default) is twirl-core's
//! [`AxialHandLayout`]: joint 1 of every finger parallel to the bar, the
//! thumb from the bar's -z end on its axis, the two fingers from the +z end
//! 6 mm off it, each fingertip cylinder lying along the bar (the reasoning
//! is in twirl-core's docs of that type; `sector_tests` below check it
//! through the gait's sectors). Its fingertips are posed by
//! [`FingerGeometry::posture_along_joint_1`](twirl_core::finger::FingerGeometry::posture_along_joint_1),
//! which lays the cylinder flat on the face; the contact's height along
//! the bar follows from where on the face it sits, so a placement cannot
//! also ask for a height (`z_m` and the offset's z must be 0). l_f is set
//! from the bar's length, half of it plus 10 mm, so that joint 3 and the
//! middle link stay beyond the bar's end.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use twirl_core::finger::{
    AxialHandLayout, ElbowBranch, HandGeometry, PlanarDimensions, PlanarHandLayout,
    StanfordJplDimensions, StanfordJplPalmLayout,
};

use crate::bar_section::BarSection;
use crate::config::{ContactPlacement, HandLayoutKind, SimConfig};
use crate::config_error::ConfigError;
use crate::rng::SplitMix64;

/// Which way each finger's two-link part bends in the initial posture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Elbow {
    /// The layout's own choice. Stanford/JPL: flexed, the pad toward joint
    /// 1's axis and so toward the bar. The planar stand-in: extended
    /// (bent back), measured: with flexed elbows the finger brought
    /// round hit the bar with its middle link during the gait's travel,
    /// and the first regrasp turned 16 degrees against 49 extended.
    #[default]
    Auto,
    /// Curled toward the pad.
    Flexed,
    /// Bent back, away from the pad.
    Extended,
}

/// The hand as built: geometry, first contacts and initial joint angles.
#[derive(Debug, Clone, PartialEq)]
pub struct HandSetup {
    /// The three fingers (thumb first).
    pub geometry: HandGeometry,
    /// Joint angles putting each fingertip on its first contact, rad.
    pub initial_joint_angles: [[f32; 3]; 3],
    /// First contact points on the bar (placement errors included), m.
    pub contacts: [Vector3<f32>; 3],
    /// Inward normals of the faces touched.
    pub normals: [Vector3<f32>; 3],
    /// Faces touched.
    pub faces: [usize; 3],
}

impl HandSetup {
    /// How far the bar's centre can move from its start before a finger can
    /// no longer reach its first contact carried with it, m: over the
    /// fingers, the least of the chain's full stretch to the contact (its
    /// three links, the last to the servo's contact, and r_f) less the
    /// distance from its base to that contact at the start. A bar moved
    /// farther, the wrong way, is out of that finger's reach: lost.
    pub fn reach_slack_m(&self) -> f32 {
        self.geometry
            .fingers
            .iter()
            .zip(&self.contacts)
            .map(|(finger, contact)| {
                let stretch: f32 = finger.joints.iter().map(|j| j.link.norm()).sum::<f32>()
                    + finger.fingertip_radius;
                stretch - (contact - finger.base_position).norm()
            })
            .fold(f32::INFINITY, f32::min)
    }
}

/// The nominal pinch: the thumb centred on the bottom face, fingers 2 and 3
/// at -x and +x of the face opposite, `spacing` apart.
pub fn nominal_contacts(section: &BarSection, spacing: f32) -> [ContactPlacement; 3] {
    let bottom = section.face_facing([0.0, 1.0]);
    let top = section.face_facing([0.0, -1.0]);
    // `along` is counter-clockwise along the face: pick the sign that puts
    // finger 2 at smaller x than finger 3.
    let s = -0.5 * spacing * section.face(top).direction[0].signum();
    [
        ContactPlacement {
            face: bottom,
            along_m: 0.0,
            z_m: 0.0,
        },
        ContactPlacement {
            face: top,
            along_m: s,
            z_m: 0.0,
        },
        ContactPlacement {
            face: top,
            along_m: -s,
            z_m: 0.0,
        },
    ]
}

/// Builds the hand of `config` around the bar `section`.
pub fn hand_setup(config: &SimConfig, section: &BarSection) -> Result<HandSetup, ConfigError> {
    let h = &config.hand;
    let placements = h
        .contacts
        .unwrap_or_else(|| nominal_contacts(section, h.finger_spacing_m));
    let field = |i: usize| {
        if h.contacts.is_some() {
            format!("hand.contacts[{i}]")
        } else {
            format!("hand.placement_offset_m[{i}]")
        }
    };

    let mut rng = SplitMix64::new(config.seed);
    let mut contacts = [Vector3::zeros(); 3];
    let mut normals = [Vector3::zeros(); 3];
    for (i, p) in placements.iter().enumerate() {
        let face = section.face(p.face);
        let noise = if h.placement_noise_m > 0.0 {
            h.placement_noise_m * rng.next_normal()
        } else {
            0.0
        };
        let along = p.along_m + noise;
        let o = h.placement_offset_m[i];
        contacts[i] = Vector3::new(
            face.midpoint[0] + face.direction[0] * along + o[0],
            face.midpoint[1] + face.direction[1] * along + o[1],
            p.z_m + o[2],
        );
        normals[i] = Vector3::new(face.inward_normal[0], face.inward_normal[1], 0.0);
    }
    // The field to blame for finger j's first contact: its own placement
    // when given or offset, else the nominal pinch's spacing.
    let blame = |j: usize| {
        if h.contacts.is_some() {
            (field(j), format!("{:?}", placements[j]))
        } else if h.placement_offset_m[j] != [0.0; 3] {
            (field(j), format!("{:?}", h.placement_offset_m[j]))
        } else {
            (
                "hand.finger_spacing_m".to_string(),
                h.finger_spacing_m.to_string(),
            )
        }
    };
    // The nominal pinch must leave each fingertip on its face (given
    // contacts are checked by `validate_fields`).
    if h.contacts.is_none() {
        for (j, p) in placements.iter().enumerate() {
            let half = 0.5 * section.face(p.face).length;
            if p.along_m.abs() >= half {
                return Err(ConfigError::new(
                    "hand.finger_spacing_m",
                    h.finger_spacing_m,
                    format!(
                        "finger {j}'s contact would sit {:.4} m from its face's middle, \
                         off the face ({half:.4} m each side)",
                        p.along_m.abs()
                    ),
                ));
            }
        }
    }
    // Two fingertips closer than their diameter would start inside each
    // other.
    for i in 0..3 {
        for j in i + 1..3 {
            let gap = (contacts[i] - contacts[j]).norm();
            if gap < 2.0 * h.fingertip_radius_m {
                let (field, value) = blame(j);
                return Err(ConfigError::new(
                    field,
                    value,
                    format!(
                        "fingertips {i} and {j} would overlap: contacts {gap:.4} m apart, fingertips {} m across",
                        2.0 * h.fingertip_radius_m
                    ),
                ));
            }
        }
    }

    let bottom = section.face(section.face_facing([0.0, 1.0])).midpoint[1];
    let top = section.face(section.face_facing([0.0, -1.0])).midpoint[1];
    let across = top - bottom;
    let r_f = h.fingertip_radius_m;
    let layout_error = |e: &dyn core::fmt::Display| {
        ConfigError::new("hand.layout", format!("{:?}", h.layout), e.to_string())
    };

    let mut geometry = match h.layout {
        HandLayoutKind::Planar => PlanarHandLayout {
            dimensions: PlanarDimensions {
                fingertip_radius: r_f,
                ..PlanarDimensions::default()
            },
            bar_across_flats: across,
            finger_spacing: h.finger_spacing_m,
            ..PlanarHandLayout::default()
        }
        .hand()
        .map_err(|e| layout_error(&e))?,
        HandLayoutKind::Axial => {
            let contact_length = 0.5 * config.bar.length_m + 0.01;
            AxialHandLayout {
                dimensions: StanfordJplDimensions {
                    fingertip_radius: r_f,
                    contact_length,
                    distal_length: contact_length + 0.02,
                    ..AxialHandLayout::default().dimensions
                },
                bar_across_flats: across,
                finger_spacing: h.finger_spacing_m,
                ..AxialHandLayout::default()
            }
            .hand()
            .map_err(|e| layout_error(&e))?
        }
        HandLayoutKind::StanfordJpl => palm_layout(config, across)
            .hand()
            .map_err(|e| layout_error(&e))?,
    };

    let elbow = match (h.elbow, h.layout) {
        (Elbow::Flexed, _) | (Elbow::Auto, HandLayoutKind::Axial) => ElbowBranch::Flexed,
        (Elbow::Extended, _)
        | (Elbow::Auto, HandLayoutKind::Planar | HandLayoutKind::StanfordJpl) => {
            ElbowBranch::Extended
        }
    };
    let mut initial_joint_angles = [[0.0; 3]; 3];
    for i in 0..3 {
        if h.layout == HandLayoutKind::Planar {
            // The stand-in's joints all run along the bar, so a finger works
            // in one plane across it: the plane through its contact. Contacts
            // at different heights are a placement error the free bar (3D)
            // can yaw from.
            if let Some(f) = geometry.fingers.get_mut(i) {
                f.base_position.z = contacts[i].z;
            }
        }
        let finger = &geometry.fingers[i];
        // The servo's fingertip point is the fingertip's axis, r_f outside
        // the face.
        let tip = contacts[i] - normals[i] * r_f;
        let reach_error = |e: &dyn core::fmt::Display| {
            ConfigError::new(
                field(i),
                format!(
                    "contact ({:.4}, {:.4}, {:.4}) m",
                    contacts[i].x, contacts[i].y, contacts[i].z
                ),
                format!("finger {i} cannot reach it: {e}"),
            )
        };
        let q = match h.layout {
            HandLayoutKind::Planar => finger
                .inverse_kinematics_planar(
                    &tip,
                    &lean(&normals[i], h.distal_lean_deg.map_or(0.0, |l| l[i])),
                    elbow,
                )
                .map_err(|e| reach_error(&e))?,
            HandLayoutKind::Axial => {
                if tip.z != 0.0 {
                    return Err(ConfigError::new(
                        field(i),
                        format!("z = {} m", tip.z),
                        "the Stanford/JPL fingertip lies flat along the bar: its height \
                         follows from where it sits on the face and must be given as 0",
                    ));
                }
                let (q, flat_tip) = finger
                    .posture_along_joint_1(&tip, elbow)
                    .map_err(|e| reach_error(&e))?;
                contacts[i] = flat_tip + normals[i] * r_f;
                q
            }
            HandLayoutKind::StanfordJpl => finger
                .inverse_kinematics_stanford_jpl_within(
                    &tip,
                    elbow,
                    &h.joint_limits().unwrap_or_default(),
                )
                .map_err(|e| reach_error(&e))?,
        };
        if let Some(limits) = h.joint_limits()
            && let Err(e) = limits.check(&q)
        {
            return Err(ConfigError::new(
                format!("hand.joint_limits_deg[{}]", e.joint - 1),
                format!("[{}, {}]", e.lower.to_degrees(), e.upper.to_degrees()),
                format!(
                    "finger {i}'s first grasp needs joint {} at {} degrees",
                    e.joint,
                    e.angle.to_degrees()
                ),
            ));
        }
        initial_joint_angles[i] = q;
    }
    Ok(HandSetup {
        geometry,
        initial_joint_angles,
        contacts,
        normals,
        faces: placements.map(|p| p.face),
    })
}

/// twirl-core's palm hand for this bar (`across` its flats) and these
/// fingertips: the layout's choices otherwise (its palm height lays the
/// distal links along a bar of this size).
fn palm_layout(config: &SimConfig, across: f32) -> StanfordJplPalmLayout {
    let h = &config.hand;
    let mut layout = StanfordJplPalmLayout {
        dimensions: StanfordJplDimensions {
            fingertip_radius: h.fingertip_radius_m,
            ..StanfordJplPalmLayout::default().dimensions
        },
        bar_across_flats: across,
        finger_separation: h.finger_spacing_m,
        ..StanfordJplPalmLayout::default()
    };
    if let Ok(height) = layout.line_contact_palm_height() {
        layout.palm_height = height;
    }
    layout
}

/// `direction` turned `degrees` counter-clockwise about +z.
fn lean(direction: &Vector3<f32>, degrees: f32) -> Vector3<f32> {
    let (s, c) = degrees.to_radians().sin_cos();
    Vector3::new(
        c * direction.x - s * direction.y,
        s * direction.x + c * direction.y,
        direction.z,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Mode;

    fn setup(config: &SimConfig) -> Result<HandSetup, ConfigError> {
        let section = config.validate_fields()?;
        hand_setup(config, &section)
    }

    #[test]
    fn default_fingertips_touch_their_faces_in_both_layouts() {
        for (mode, layout) in crate::config::TEST_HANDS {
            let c = SimConfig::for_layout(mode, layout);
            let s = setup(&c).unwrap();
            for i in 0..3 {
                let k = s.geometry.fingers[i]
                    .kinematics(&s.initial_joint_angles[i])
                    .unwrap();
                let touching = k.tip + s.normals[i] * c.hand.fingertip_radius_m;
                assert!(
                    (touching - s.contacts[i]).norm() < 1e-5,
                    "{mode} finger {i}: {touching:?} vs {:?}",
                    s.contacts[i]
                );
            }
            // Thumb pushes +y, the fingers -y.
            assert!(s.normals[0].y > 0.99 && s.normals[1].y < -0.99 && s.normals[2].y < -0.99);
            assert!(s.contacts[1].x < s.contacts[2].x);
        }
    }

    #[test]
    fn a_stand_in_finger_works_in_the_plane_through_its_contact() {
        // The thumb 15 mm along the bar: its whole finger moves with it,
        // the other two stay in the middle plane.
        let mut c = SimConfig::for_mode(Mode::ThreeD);
        c.hand.placement_offset_m[0] = [0.0, 0.0, 0.015];
        let s = setup(&c).unwrap();
        let k = s.geometry.fingers[0]
            .kinematics(&s.initial_joint_angles[0])
            .unwrap();
        assert!((s.geometry.fingers[0].base_position.z - 0.015).abs() < 1e-7);
        assert!((k.tip.z - 0.015).abs() < 1e-6, "{:?}", k.tip);
        assert!((k.tip + s.normals[0] * c.hand.fingertip_radius_m - s.contacts[0]).norm() < 1e-5);
        assert_eq!(s.geometry.fingers[1].base_position.z, 0.0);
    }

    #[test]
    fn unreachable_placement_is_an_error_naming_the_finger() {
        let mut c = SimConfig::default();
        c.hand.placement_offset_m[1] = [0.0, 0.5, 0.0];
        let e = setup(&c).unwrap_err();
        assert_eq!(e.field, "hand.placement_offset_m[1]");
        assert!(e.reason.contains("cannot reach"), "{e}");
    }

    #[test]
    fn overlapping_fingertips_are_refused() {
        let mut c = SimConfig::default();
        c.hand.finger_spacing_m = 0.008;
        let e = setup(&c).unwrap_err();
        assert_eq!(e.field, "hand.finger_spacing_m");
    }

    #[test]
    fn a_spacing_off_the_face_or_an_offset_into_a_neighbour_is_named() {
        for layout in [HandLayoutKind::Planar, HandLayoutKind::Axial] {
            // The hexagon's faces are 23.1 mm long: 24 mm apart puts both
            // fingers past their corners.
            let mut c = SimConfig::for_layout(Mode::ThreeD, layout);
            c.hand.finger_spacing_m = 0.024;
            let e = setup(&c).unwrap_err();
            assert_eq!(
                (e.field.as_str(), e.value.as_str()),
                ("hand.finger_spacing_m", "0.024")
            );
            assert!(e.reason.contains("off the face"), "{e}");
            // Finger 2 moved onto finger 1: its offset is to blame, not the
            // spacing.
            let mut c = SimConfig::for_layout(Mode::ThreeD, layout);
            c.hand.placement_offset_m[2][0] = -0.003;
            let e = setup(&c).unwrap_err();
            assert_eq!(e.field, "hand.placement_offset_m[2]", "{e}");
            assert!(e.reason.contains("overlap"), "{e}");
        }
    }

    #[test]
    fn the_stanford_jpl_hand_follows_the_finger_spacing() {
        // The spacing moves fingers 1 and 2's first contacts and postures
        // (the joint 1 axes are the hand's and stay put); the thumb's stay.
        let at = |spacing: f32| {
            let mut c = SimConfig::for_layout(Mode::ThreeD, HandLayoutKind::Axial);
            c.hand.finger_spacing_m = spacing;
            setup(&c).unwrap()
        };
        for spacing in [0.0105, 0.012, 0.016] {
            let s = at(spacing);
            let apart = s.contacts[2] - s.contacts[1];
            assert!((apart.x - spacing).abs() < 1e-6, "{spacing}: {apart:?}");
            assert!(apart.y.abs() < 1e-6 && apart.z.abs() < 1e-6, "{apart:?}");
        }
        let (a, b) = (at(0.0105), at(0.012));
        assert_eq!(a.contacts[0], b.contacts[0]);
        assert_eq!(a.initial_joint_angles[0], b.initial_joint_angles[0]);
        for f in [1, 2] {
            assert_ne!(a.initial_joint_angles[f], b.initial_joint_angles[f]);
            let (ga, gb) = (&a.geometry.fingers[f], &b.geometry.fingers[f]);
            let axis =
                |g: &twirl_core::finger::FingerGeometry| (g.base_position.x, g.base_position.y);
            assert_eq!(axis(ga), axis(gb), "finger {f}'s joint 1 axis moved");
        }
    }

    #[test]
    fn placement_noise_follows_the_seed() {
        let mut c = SimConfig::default();
        c.hand.placement_noise_m = 0.0003;
        let a = setup(&c).unwrap();
        let b = setup(&c).unwrap();
        assert_eq!(a, b);
        c.seed = 1;
        let d = setup(&c).unwrap();
        assert_ne!(a.contacts, d.contacts);
        // Noise moves contacts along their faces only.
        for i in 0..3 {
            assert!(((d.contacts[i] - a.contacts[i]).dot(&a.normals[i])).abs() < 1e-6);
        }
    }
}

#[cfg(test)]
mod sector_tests {
    //! The 3D layout through the sectors the twirling gait sweeps: every
    //! fingertip lies flat along the bar, within reach, with no link in the
    //! bar or in another finger.

    use nalgebra::Vector3;
    use twirl_core::finger::{ElbowBranch, FingerGeometry};

    use super::*;
    use crate::config::Mode;
    use crate::scene::LINK_RADIUS_M;

    /// Half the width of each finger's sector about its centre, rad: 85
    /// degrees, past the widest the planar sweep gait's fingers reach (167 degrees).
    const HALF_SECTOR: f32 = 85.0 * core::f32::consts::PI / 180.0;
    /// Finger `f`'s sector, in 35 polar angles about the bar, rad.
    fn sector(f: usize) -> impl Iterator<Item = f32> {
        let centre = AxialHandLayout::default().base_angles[f];
        (-17..=17).map(move |k| centre + HALF_SECTOR * k as f32 / 17.0)
    }

    /// The finger spacings checked: the planar default, 3D's, and wider.
    const SPACINGS: [f32; 3] = [0.0105, 0.012, 0.016];

    /// The 3D hand built for `spacing`, with the least angle round the bar
    /// between two fingertips sharing a face (12 mm: 27 degrees round the
    /// 25 mm circle of the fingertips' axes).
    fn hand_at(spacing: f32) -> (SimConfig, HandSetup, f32) {
        let mut config = SimConfig::for_layout(Mode::ThreeD, HandLayoutKind::Axial);
        config.hand.finger_spacing_m = spacing;
        let section = config.validate_fields().unwrap();
        let s = hand_setup(&config, &section).unwrap();
        (config, s, 2.0 * (0.5 * spacing / 0.025).asin())
    }

    /// A link as a capsule: its two ends and radius.
    type Capsule = (Vector3<f32>, Vector3<f32>, f32);

    /// Closest distance between segments [a0, a1] and [b0, b1] (the
    /// clamped closed form: Ericson, Real-Time Collision Detection 5.1.9).
    fn segment_distance(
        a0: &Vector3<f32>,
        a1: &Vector3<f32>,
        b0: &Vector3<f32>,
        b1: &Vector3<f32>,
    ) -> f32 {
        let (d1, d2, r) = (a1 - a0, b1 - b0, a0 - b0);
        let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
        let (c, b) = (d1.dot(&r), d1.dot(&d2));
        let denom = a * e - b * b;
        let mut s = if denom > 1e-12 {
            ((b * f - c * e) / denom).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mut t = (b * s + f) / e;
        if t < 0.0 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else if t > 1.0 {
            t = 1.0;
            s = ((b - c) / a).clamp(0.0, 1.0);
        }
        ((a0 + d1 * s) - (b0 + d2 * t)).norm()
    }

    /// Gap between two capsules, m.
    fn gap((a0, a1, ra): &Capsule, (b0, b1, rb): &Capsule) -> f32 {
        segment_distance(a0, a1, b0, b1) - ra - rb
    }

    /// The fingertip with its axis `radius` from the bar's axis at polar
    /// angle `angle`, flat on the bar: joint angles, and the finger's three
    /// links as capsules.
    fn posed(finger: &FingerGeometry, radius: f32, angle: f32) -> ([f32; 3], [Capsule; 3]) {
        let point = Vector3::new(angle.cos(), angle.sin(), 0.0) * radius;
        let (q, _) = finger
            .posture_along_joint_1(&point, ElbowBranch::Flexed)
            .unwrap_or_else(|e| panic!("angle {} deg: {e}", angle.to_degrees()));
        let k = finger.kinematics(&q).unwrap();
        let [j1, j2, j3] = k.joint_positions;
        let end = j3 + k.distal_direction * finger.distal_length;
        (
            q,
            [
                (j1, j2, LINK_RADIUS_M),
                (j2, j3, LINK_RADIUS_M),
                (j3, end, finger.fingertip_radius),
            ],
        )
    }

    /// Fingertip axis radii: on a face's middle (20 + 5 mm) and 8 mm along
    /// it.
    const RADII: [f32; 2] = [0.025, 0.026_25];

    #[test]
    fn every_fingertip_lies_flat_through_its_sector_clear_of_the_bar() {
        for spacing in SPACINGS {
            fingertips_lie_flat_clear_of_the_bar(spacing);
        }
    }

    fn fingertips_lie_flat_clear_of_the_bar(spacing: f32) {
        let (config, s, _) = hand_at(spacing);
        let half_length = 0.5 * config.bar.length_m;
        let mut max_height = 0.0_f32;
        for (f, finger) in s.geometry.fingers.iter().enumerate() {
            for angle in sector(f) {
                for radius in RADII {
                    let (q, links) = posed(finger, radius, angle);
                    let k = finger.kinematics(&q).unwrap();
                    // A line contact: the cylinder along the bar, its pad
                    // within 30 degrees of facing the bar's axis.
                    assert!(k.distal_direction.cross(&Vector3::z()).norm() < 1e-5);
                    let inward = -Vector3::new(k.tip.x, k.tip.y, 0.0).normalize();
                    assert!(k.pad_direction.dot(&inward) > 0.866, "finger {f}");
                    // The contact stays near the bar's middle: it is 70 mm
                    // long and only its height moves.
                    max_height = max_height.max(k.tip.z.abs());
                    assert!(k.tip.z.abs() < 0.005, "finger {f}: height {}", k.tip.z);
                    // Knuckle and middle link beyond the bar's end (both
                    // ends of each, so the whole link), with 2 mm to spare.
                    for (a, b, r) in &links[..2] {
                        for z in [a.z, b.z] {
                            assert!(
                                z * z.signum() - half_length - r > 0.002
                                    && z.signum() == k.joint_positions[0].z.signum(),
                                "finger {f} at {} deg: a link reaches z = {z}",
                                angle.to_degrees()
                            );
                        }
                    }
                }
            }
        }
        eprintln!(
            "spacing {spacing}: largest contact height {:.2} mm",
            max_height * 1e3
        );
    }

    #[test]
    fn fingers_keep_clear_of_each_other_in_any_order_the_gait_keeps() {
        for spacing in SPACINGS {
            fingers_keep_clear(spacing);
        }
    }

    fn fingers_keep_clear(spacing: f32) {
        // The gait keeps the fingertips' cyclic order round the bar (finger
        // 3, finger 2, thumb, counter-clockwise) and at least one finger
        // spacing apart: check every such pair of postures in the sectors.
        let (_, s, min_separation) = hand_at(spacing);
        let ccw = |from: f32, to: f32| (to - from).rem_euclid(core::f32::consts::TAU);
        let mut closest = f32::MAX;
        // (behind, ahead): ahead is counter-clockwise of behind.
        for (behind, ahead) in [(2, 1), (1, 0), (0, 2)] {
            for a in sector(behind) {
                for b in sector(ahead) {
                    let gap_ccw = ccw(a, b);
                    // The third finger must fit between them the other way.
                    if gap_ccw < min_separation
                        || core::f32::consts::TAU - gap_ccw < 2.0 * min_separation
                    {
                        continue;
                    }
                    for ra in RADII {
                        for rb in RADII {
                            let (_, la) = posed(&s.geometry.fingers[behind], ra, a);
                            let (_, lb) = posed(&s.geometry.fingers[ahead], rb, b);
                            for x in &la {
                                for y in &lb {
                                    let g = gap(x, y);
                                    closest = closest.min(g);
                                    assert!(
                                        g > 0.001,
                                        "spacing {spacing}: fingers {behind} at {:.0} and {ahead} at {:.0} deg: gap {g}",
                                        a.to_degrees(),
                                        b.to_degrees()
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
        eprintln!(
            "spacing {spacing}: closest links of two fingers {:.2} mm",
            closest * 1e3
        );
    }
}
