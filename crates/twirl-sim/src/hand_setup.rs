//! From the configuration to the hand: twirl-core's finger layout, where
//! each fingertip first touches the bar, and the joint angles that put it
//! there (inverse kinematics; an unreachable placement is a configuration
//! error).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use twirl_core::finger::{
    ElbowBranch, HandGeometry, PlanarDimensions, PlanarHandLayout, StanfordJplDimensions,
    StanfordJplHandLayout,
};

use crate::bar_section::BarSection;
use crate::config::{ContactPlacement, HandLayoutKind, SimConfig};
use crate::config_error::ConfigError;
use crate::rng::SplitMix64;

/// Which way each finger's two-link part bends in the initial posture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Elbow {
    /// The layout's own choice: extended (bent back) for both. For
    /// Stanford/JPL it is twirl-core's default hand; for the planar
    /// stand-in it was measured: with flexed elbows the finger brought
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
    // Two fingertips closer than their diameter would start inside each
    // other.
    for i in 0..3 {
        for j in i + 1..3 {
            let gap = (contacts[i] - contacts[j]).norm();
            if gap < 2.0 * h.fingertip_radius_m {
                return Err(ConfigError::new(
                    if h.contacts.is_some() {
                        field(j)
                    } else {
                        "hand.finger_spacing_m".into()
                    },
                    if h.contacts.is_some() {
                        format!("{:?}", placements[j])
                    } else {
                        h.finger_spacing_m.to_string()
                    },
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

    let geometry = match h.layout {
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
        HandLayoutKind::StanfordJpl => StanfordJplHandLayout {
            dimensions: StanfordJplDimensions {
                fingertip_radius: r_f,
                ..StanfordJplDimensions::default()
            },
            bar_across_flats: across,
            finger_spacing: h.finger_spacing_m,
            ..StanfordJplHandLayout::default()
        }
        .hand()
        .map_err(|e| layout_error(&e))?,
    };

    let elbow = match h.elbow {
        Elbow::Flexed => ElbowBranch::Flexed,
        Elbow::Extended | Elbow::Auto => ElbowBranch::Extended,
    };
    let mut initial_joint_angles = [[0.0; 3]; 3];
    for i in 0..3 {
        let finger = &geometry.fingers[i];
        // The servo's fingertip point is the fingertip's axis, r_f outside
        // the face.
        let tip = contacts[i] - normals[i] * r_f;
        let q = match h.layout {
            HandLayoutKind::Planar => finger.inverse_kinematics_planar(&tip, &normals[i], elbow),
            HandLayoutKind::StanfordJpl => finger.inverse_kinematics_stanford_jpl(&tip, elbow),
        }
        .map_err(|e| {
            ConfigError::new(
                field(i),
                format!(
                    "contact ({:.4}, {:.4}, {:.4}) m",
                    contacts[i].x, contacts[i].y, contacts[i].z
                ),
                format!("finger {i} cannot reach it: {e}"),
            )
        })?;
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
        for mode in [Mode::Planar, Mode::ThreeD] {
            let c = SimConfig::for_mode(mode);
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
