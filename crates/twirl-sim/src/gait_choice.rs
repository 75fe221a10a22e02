//! Which gait drives the hand, and the paper gait's settings as a user sets
//! them: the `[gait]` table of a run's configuration.
//!
//! Two gaits:
//! - [`GaitKind::Paper`], the default: Figure 3-3's three operations
//!   (twirl-servo's [`PaperGait`](twirl_servo::gait::PaperGait)): the bar is turned by the roll about the
//!   next higher finger and by the Figure 2-3 slip of the pusher, never by
//!   a commanded rotation while three fingers touch.
//! - [`GaitKind::Sweep`]: twirl-servo's [`Gait`](twirl_servo::gait::Gait),
//!   in which all three fingers turn about a fixed world point with every
//!   contact sticking. It is not the paper's strategy; it is kept as the
//!   comparison it makes (and for the Stanford/JPL layout, where the paper
//!   gait's leaning distal links do not exist).
//!
//! [`paper_config`] derives the gait's geometry from the scene (which faces
//! are held, how far apart, how long, r_f) and checks that the grasp is one
//! the gait can start from. Its refusals name the field and the reason.

use serde::{Deserialize, Serialize};
use twirl_servo::gait::PaperConfig;

use crate::bar_section::BarSection;
use crate::config::{ContactPlacement, HandLayoutKind, SimConfig};
use crate::config_error::ConfigError;
use crate::scene::Scene;

/// Which gait drives the hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum GaitKind {
    /// Figure 3-3's operations: roll and slip (twirl-servo's `PaperGait`).
    #[default]
    #[serde(rename = "paper")]
    Paper,
    /// All three fingers sweep the bar about a fixed point, sticking.
    #[serde(rename = "sweep")]
    Sweep,
}

impl core::fmt::Display for GaitKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            GaitKind::Paper => "paper",
            GaitKind::Sweep => "sweep",
        })
    }
}

/// The paper gait's settings a user changes; everything else of
/// [`PaperConfig`] keeps its default or follows from the scene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PaperSettings {
    /// F1r: the pusher's force toward the fixed finger in the slip, N.
    pub push_force_n: f32,
    /// F3r: the disturbance finger's force toward the fixed finger, N.
    pub disturbance_radial_n: f32,
    /// F3theta: the disturbance finger's force about the fixed finger in
    /// the twirl's sense, N: what turns the bar in the slip (used as it is
    /// only when `disturbance_from_statics` is off, or the grasp sensed at
    /// the landing cannot be modelled).
    pub disturbance_tangential_n: f32,
    /// Each slip chooses its F3theta with eq 13 at the landing: the one
    /// whose predicted turn, on the grasp the joint sensors show, is
    /// `expected_slip_deg`, from 0 to `disturbance_tangential_max_n`, and
    /// whose predicted slide leaves `slip_clearance_m` before the roller.
    pub disturbance_from_statics: bool,
    /// The most F3theta that choice commands, N.
    pub disturbance_tangential_max_n: f32,
    /// The least gap that choice leaves between the pusher's fingertip and
    /// the roller's at the slip's predicted end, m.
    pub slip_clearance_m: f32,
    /// The Figure 2-3 turn the design expects of each slip, degrees; the
    /// roll is commanded to 60 degrees less this.
    pub expected_slip_deg: f32,
    /// Where the pusher lands: this far behind the pivot's foot on the
    /// landing face, m; 0 (the default): follows the fingertip radius
    /// ([`PaperConfig::landing_offset_for`], 14 mm at 5 mm).
    pub landing_offset_m: f32,
    /// Where the roller ends each roll: this far ahead of the pivot's foot
    /// on its face, m; 0 (the default): follows the fingertip radius
    /// ([`PaperConfig::roller_end_ahead_for`], 2.1 mm at 5 mm).
    pub roller_end_ahead_m: f32,
    /// Where the pattern holds the bar: the pivot (finger 1) and the
    /// roller (the thumb) start this far either side of their faces'
    /// middles, the pivot behind, m. The gait keeps each regrasp's pivot
    /// at the place the first started from (`PaperConfig::pivot_offset_m`),
    /// so every slip happens there: nearer the middle leaves the pusher
    /// more face to slide on before the roller.
    pub pivot_start_m: f32,
    /// How far the landing finger's distal link leans from the landing
    /// face's normal, toward behind, degrees. The fingers start leaned by
    /// the same pattern (see [`paper_leans`]).
    pub landing_tilt_deg: f32,
    /// Where the travelling finger's path ends, outside the landing face,
    /// in fingertip radii: it comes down from there beside the roller.
    pub approach_clearance_radii: f32,
    /// The roll's duration (the travelling finger goes round meanwhile), s.
    pub roll_time_s: f32,
    /// The pivot holds a world point from the lift to the landing, stiff across
    /// and along its face with the pinch as a bias (off: only its
    /// direction from the roller is held, and the pair's place is left to
    /// the holds' give).
    pub pivot_world_hold: bool,
    /// The roll's centre feedback, 1/s: the pivot's target moves by this
    /// times the integral of the centre estimate's error from where the
    /// regrasp aims it (0: off).
    pub centre_gain_per_s: f32,
    /// How much of each regrasp's ending error from where the bar began
    /// the next rolls aim against, in each regrasp's own frame, 0 to 1
    /// (0: the rolls aim at the start and the slips' displacement stands).
    pub home_learning: f32,
    /// The friction coefficient the controller assumes at every contact
    /// (it is never told the simulator's).
    pub nominal_mu: f32,
    /// Damping of every set point (eq 19's k_v), N s/m.
    pub damping_ns_per_m: f32,
    /// How many times slower than the design the gait runs (> 0): every
    /// phase's duration times this, the speeds and rates that end them
    /// divided by it ([`PaperConfig::slowed`]); `roll_time_s` is the
    /// duration before it. 1: about 1.5 s a regrasp; the paper's 8 s is
    /// 5.33 (`twirl sim --preset paper` sets it).
    pub pace: f32,
}

impl PaperSettings {
    /// The roller's end for fingertips of radius `fingertip_radius_m`:
    /// `roller_end_ahead_m`, or the design's when it is 0, m.
    pub fn roller_end_ahead_for(&self, fingertip_radius_m: f32) -> f32 {
        set_or(self.roller_end_ahead_m, || {
            PaperConfig::roller_end_ahead_for(fingertip_radius_m)
        })
    }

    /// The landing offset for fingertips of radius `fingertip_radius_m`:
    /// `landing_offset_m`, or the design's when it is 0, m.
    pub fn landing_offset_for(&self, fingertip_radius_m: f32) -> f32 {
        set_or(self.landing_offset_m, || {
            PaperConfig::landing_offset_for(fingertip_radius_m)
        })
    }
}

/// A length setting: `value` when set (above 0), else the design's.
fn set_or(value: f32, design: impl FnOnce() -> f32) -> f32 {
    if value > 0.0 { value } else { design() }
}

impl Default for PaperSettings {
    fn default() -> Self {
        let c = PaperConfig::default();
        Self {
            push_force_n: c.push_force_n,
            disturbance_radial_n: c.disturbance_radial_n,
            disturbance_tangential_n: c.disturbance_tangential_n,
            disturbance_from_statics: c.disturbance_from_statics,
            disturbance_tangential_max_n: c.disturbance_tangential_max_n,
            slip_clearance_m: c.slip_clearance_m,
            expected_slip_deg: c.expected_slip_rad.to_degrees(),
            landing_offset_m: 0.0,
            roller_end_ahead_m: 0.0,
            pivot_start_m: -c.pivot_offset_m,
            landing_tilt_deg: c.landing_tilt_rad.to_degrees(),
            approach_clearance_radii: c.approach_clearance_radii,
            roll_time_s: c.roll_time_s,
            pivot_world_hold: c.pivot_world_hold,
            centre_gain_per_s: c.centre_gain_per_s,
            home_learning: c.home_learning,
            nominal_mu: c.nominal_mu,
            damping_ns_per_m: c.damping_ns_per_m,
            pace: 1.0,
        }
    }
}

/// The `[gait]` table: which gait, and the paper gait's settings.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaitSettings {
    /// Which gait drives the hand.
    pub kind: GaitKind,
    /// The paper gait's settings (unused by the sweep).
    pub paper: PaperSettings,
    /// What the controller does with the fingertips' tactile reports
    /// (unused without `hand.tactile`).
    pub tactile: TactileUses,
}

/// The `[gait.tactile]` table: each use of the tactile reports, on or off.
/// Every use reads only the sensor model's reports (`hand.tactile`), never
/// the simulator's contacts; the README's tactile section measures each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TactileUses {
    /// The servo applies each finger's force at its sensed contact (eq
    /// 20 with eq 22's J' there, the error of eqs 21-22 removed) instead
    /// of at the assumed one. Off by default: the paper gait's forces were
    /// chosen with the assumed contact; measured in the README's tactile
    /// section, it neither costs nor buys a regrasp at 0.2 mm of placement
    /// error.
    pub servo_contact: bool,
    /// The paper gait ends a landing when the landing finger feels the
    /// bar (twirl-servo's `PaperConfig::land_on_touch`). Off by default:
    /// the open-loop landing already ends on the face (README, tactile
    /// section).
    pub land_on_touch: bool,
    /// The pose estimate anchors a landing finger to its face only once
    /// its sensor feels the bar, instead of when the gait's slip begins.
    /// On by default: the estimate then never takes a hovering fingertip
    /// for a contact, and the twirl is unchanged (the gait does not read
    /// the estimate).
    pub estimate_on_touch: bool,
}

impl Default for TactileUses {
    fn default() -> Self {
        Self {
            servo_contact: false,
            land_on_touch: false,
            estimate_on_touch: true,
        }
    }
}

/// The initial distal-link leans, degrees counter-clockwise (see
/// `hand.distal_lean_deg`), that the paper gait's pattern starts from, for
/// its first roles (H = 2, P = 1, Q = 0) and a counter-clockwise twirl: P
/// and Q lean toward behind as the pusher landed, H toward ahead as a
/// roller leaves. Each finger's lean swings from one to the other while it
/// is pivot and roller, which is how its contact creeps along the face.
pub fn paper_leans(settings: &PaperSettings) -> [f32; 3] {
    let t = settings.landing_tilt_deg;
    [t, t, -t]
}

/// The first contacts of the paper gait's pattern (for `hand.contacts`
/// when none are given), on the faces facing -y (fingers 1 and 2) and +y
/// (the thumb) of `section`: the pivot (finger 1) and the roller (the
/// thumb) straddle the faces' middle, the roller behind the pivot's foot by
/// where the last pusher would have stopped (`landing_offset_m` less the
/// pusher's 5 mm slide), and finger 2 ahead of the pivot by a fingertip
/// diameter and 1 mm.
///
/// Errors: a pattern whose contacts do not all lie on their faces (a
/// fingertip too large for the bar, or a landing offset too long), naming
/// `hand.fingertip_radius_m`.
pub fn paper_contacts(
    section: &BarSection,
    fingertip_radius_m: f32,
    settings: &PaperSettings,
) -> Result<[ContactPlacement; 3], ConfigError> {
    let top = section.face_facing([0.0, -1.0]);
    let bottom = section.face_facing([0.0, 1.0]);
    let (nt, nb) = (
        section.face(top).inward_normal,
        section.face(bottom).inward_normal,
    );
    if nt[0] * nb[0] + nt[1] * nb[1] > -0.999 {
        return Err(ConfigError::new(
            "bar.shape",
            format!("a section of {} faces, none parallel", section.face_count()),
            "the paper gait hands one pair of parallel faces from finger to finger (the \
             thumb alone on one, fingers 1 and 2 on the other): this bar has none; use \
             gait.kind = \"sweep\"",
        ));
    }
    // Along each face's own direction (counter-clockwise about the bar):
    // -x on the top face, +x on the bottom one.
    let at = |face: usize, x: f32| {
        let d = section.face(face).direction[0];
        ContactPlacement {
            face,
            along_m: if d.abs() > 1e-6 { x / d } else { 0.0 },
            z_m: 0.0,
        }
    };
    let pivot_x = -settings.pivot_start_m;
    let contacts = [
        at(bottom, settings.pivot_start_m),
        at(top, pivot_x),
        at(top, pivot_x + 2.0 * fingertip_radius_m + 0.001),
    ];
    for (i, c) in contacts.iter().enumerate() {
        let half = 0.5 * section.face(c.face).length;
        if c.along_m.abs() <= half {
            continue;
        }
        // The pivot and the roller sit pivot_start_m from the middle;
        // finger 2 a fingertip diameter and 1 mm beyond the pivot.
        return Err(if i < 2 {
            ConfigError::new(
                "gait.paper.pivot_start_m",
                settings.pivot_start_m,
                format!(
                    "the paper gait's first grasp puts the pivot and the roller {:.1} mm from \
                     the middles of faces {:.1} mm long, off them: use a smaller value",
                    settings.pivot_start_m * 1e3,
                    2.0 * half * 1e3
                ),
            )
        } else {
            ConfigError::new(
                "hand.fingertip_radius_m",
                fingertip_radius_m,
                format!(
                    "the paper gait's first grasp puts two fingertips {:.1} mm apart on a face \
                     {:.1} mm long, and one lands off it: use a smaller fingertip, a larger bar, \
                     a smaller gait.paper.pivot_start_m or gait.kind = \"sweep\"",
                    (2.0 * fingertip_radius_m + 0.001) * 1e3,
                    2.0 * half * 1e3
                ),
            )
        });
    }
    Ok(contacts)
}

/// The paper gait's configuration for `scene` (built from `config`) with
/// `settings`.
///
/// Errors (each naming the field): a layout other than planar (the gait
/// steers each finger's spare in-plane joint: the Stanford/JPL finger has
/// none); a bar without the parallel pair of faces the gait hands from
/// finger to finger (the triangle); a grasp other than the thumb alone on
/// one face of that pair and fingers 1 and 2 on the other; faces too short
/// for the gait's pattern of contacts; a setting the gait refuses.
pub fn paper_config(
    scene: &Scene,
    config: &SimConfig,
    settings: &PaperSettings,
) -> Result<PaperConfig, ConfigError> {
    let h = &config.hand;
    if h.layout != HandLayoutKind::Planar {
        return Err(ConfigError::new(
            "gait.kind",
            "paper",
            "the paper gait runs on the planar layout: it holds each finger's spare in-plane \
             joint to roll its contact, which the Stanford/JPL finger lacks; use gait.kind = \"sweep\"",
        ));
    }
    let section = scene.section();
    let faces = scene.setup().faces;
    let face = |i: usize| section.face(faces[i]);
    let (a, b) = (face(1), face(0));
    let antiparallel =
        a.inward_normal[0] * b.inward_normal[0] + a.inward_normal[1] * b.inward_normal[1];
    if antiparallel > -0.999 {
        return Err(ConfigError::new(
            "bar.shape",
            format!("{:?}", config.bar.shape),
            "the paper gait needs a pair of parallel faces, the thumb alone on one and fingers 1 \
             and 2 on the other: this bar's held faces are not parallel",
        ));
    }
    if faces[1] != faces[2] {
        return Err(ConfigError::new(
            "hand.contacts",
            format!("faces {faces:?}"),
            "the paper gait starts with fingers 1 and 2 on one face and the thumb alone on the \
             opposite one",
        ));
    }
    let pinch_width_m = ((a.midpoint[0] - b.midpoint[0]) * a.inward_normal[0]
        + (a.midpoint[1] - b.midpoint[1]) * a.inward_normal[1])
        .abs();
    let face_length_m = a.length;
    let r_f = h.fingertip_radius_m;
    // The pattern on one face: the pusher lands `landing_offset_m` behind
    // the pivot's foot and the roller ends `roller_end_ahead_m` ahead of it.
    // A fingertip whose foot is nearer a corner than r_f tan(e/2) (e the
    // corner's exterior angle) touches the next face too.
    let defaults = PaperConfig::default();
    let landing_offset_m = settings.landing_offset_for(r_f);
    let roller_end_ahead_m = settings.roller_end_ahead_for(r_f);
    let span = landing_offset_m + roller_end_ahead_m;
    let n = section.face_count();
    let next = section.face((faces[1] + 1) % n);
    let cos_e = (a.inward_normal[0] * next.inward_normal[0]
        + a.inward_normal[1] * next.inward_normal[1])
        .clamp(-1.0, 1.0);
    let corner_margin = r_f * ((1.0 - cos_e) / (1.0 + cos_e).max(1e-6)).sqrt();
    if span + 2.0 * corner_margin > face_length_m + 1e-6 {
        // Blame the roller's end when it was set, else the landing offset.
        let (field, value) = if settings.roller_end_ahead_m > 0.0 {
            ("gait.paper.roller_end_ahead_m", roller_end_ahead_m)
        } else {
            ("gait.paper.landing_offset_m", landing_offset_m)
        };
        return Err(ConfigError::new(
            field,
            value,
            format!(
                "the pattern needs {:.1} mm of face (landing to roller, plus {:.1} mm at each \
                 end for the fingertip to clear the next face) and the held faces are {:.1} mm \
                 long: use a larger bar, a smaller fingertip, or a smaller landing offset or \
                 roller end",
                (span + 2.0 * corner_margin) * 1e3,
                corner_margin * 1e3,
                face_length_m * 1e3
            ),
        ));
    }
    let paper = PaperConfig {
        pinch_width_m,
        face_length_m,
        fingertip_radius_m: r_f,
        nominal_mu: settings.nominal_mu,
        push_force_n: settings.push_force_n,
        disturbance_radial_n: settings.disturbance_radial_n,
        disturbance_tangential_n: settings.disturbance_tangential_n,
        disturbance_from_statics: settings.disturbance_from_statics,
        disturbance_tangential_max_n: settings.disturbance_tangential_max_n,
        slip_clearance_m: settings.slip_clearance_m,
        expected_slip_rad: settings.expected_slip_deg.to_radians(),
        landing_offset_m,
        roller_end_ahead_m,
        landing_tilt_rad: settings.landing_tilt_deg.to_radians(),
        approach_clearance_radii: settings.approach_clearance_radii,
        roll_time_s: settings.roll_time_s,
        pivot_world_hold: settings.pivot_world_hold,
        centre_gain_per_s: settings.centre_gain_per_s,
        home_learning: settings.home_learning,
        damping_ns_per_m: settings.damping_ns_per_m,
        pivot_offset_m: pivot_offset(scene),
        ..defaults
    };
    let paper = paper.slowed(settings.pace).map_err(|_| {
        ConfigError::new("gait.paper.pace", settings.pace, "must be finite and > 0")
    })?;
    paper.validate().map_err(|e| gait_error(&e))?;
    Ok(paper)
}

/// Where the pivot (finger 1) starts on its face, from the face's middle
/// in the sliding sense of the opposite face (the convention of
/// `PaperConfig::pivot_offset_m`), m.
fn pivot_offset(scene: &Scene) -> f32 {
    let section = scene.section();
    let setup = scene.setup();
    let a = section.face(setup.faces[1]);
    let c = setup.contacts[1];
    let along = (c.x - a.midpoint[0]) * a.direction[0] + (c.y - a.midpoint[1]) * a.direction[1];
    // The face's direction runs counter-clockwise round the bar; the
    // opposite face's sliding sense (counter-clockwise twirl) runs along it.
    -along
}

/// A refusal of the gait's own validation, as a configuration error.
fn gait_error(e: &twirl_servo::gait::GaitError) -> ConfigError {
    ConfigError::new("gait.paper", format!("{e:?}"), "the paper gait refuses it")
}
