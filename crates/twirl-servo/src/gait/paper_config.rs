//! The paper gait's configuration: every number with its unit and default.
//! The geometry (pinch width, face length, r_f, the pivot's first place) is
//! the bar's and the hand's: twirl-sim's `paper_config` fills it in from the
//! scene. The forces, landing offset, leans and expected slip are the design
//! for the 40 mm hexagon, r_f 5 mm, mu 0.5, reasoned in the module docs of
//! [`super`]; the rest are tuning, measured to work in twirl-sim.

use core::f32::consts::FRAC_PI_3;

use nalgebra::Rotation3;

use super::config::TwirlDirection;
use super::error::{GaitError, check_shared, refuse_config_if};
use super::roles::Roles;

/// The paper gait's configuration. Distances m, forces N, stiffness N/m,
/// damping N s/m, times s, angles rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperConfig {
    /// World to spherical-frame rotation; the frame's z is the bar's axis.
    pub orientation: Rotation3<f32>,
    /// The sense the bar turns in.
    pub direction: TwirlDirection,
    /// The roles of the first regrasp: H (brought around) and P (the roll's
    /// pivot) on one face, Q (the roller) alone on the opposite one.
    /// Default H = 2, P = 1, Q = 0: in phase a of Figure 3-3 finger a is
    /// brought around, a + 1 rolls about a + 2.
    pub first_roles: Roles,
    /// Distance between the pinched parallel faces, m.
    pub pinch_width_m: f32,
    /// Length of each pinched face, m.
    pub face_length_m: f32,
    /// r_f, the fingertip cylinder's radius: the servo's fingertip point
    /// sits this far outside the face it touches, m.
    pub fingertip_radius_m: f32,
    /// The friction coefficient the controller assumes at every contact.
    pub nominal_mu: f32,
    /// The turn of one regrasp: 60 degrees, the paper's.
    pub regrasp_angle_rad: f32,
    /// The Figure 2-3 rotation the design expects from each slip, rad; the
    /// roll is commanded to the regrasp angle less this.
    pub expected_slip_rad: f32,
    /// P and Q's pinch toward each other while two fingers hold, N.
    pub pinch_force_n: f32,
    /// F1r: the pusher's force toward the fixed finger in the slip, N.
    /// Lower pushes slide the pusher in more slips and turn the bar more
    /// by slip, at the cost of regrasps before a failure (README, "What
    /// moves the bar"): 1.1 keeps the pusher sliding in most slips.
    pub push_force_n: f32,
    /// F3r: the disturbance finger's force toward the fixed finger, N.
    pub disturbance_radial_n: f32,
    /// F3theta: the disturbance finger's force about the fixed finger in
    /// the twirl's sense, N (the slip's, unless `disturbance_from_statics`
    /// chooses it).
    pub disturbance_tangential_n: f32,
    /// Whether each slip chooses its F3theta with eq 13 (twirl-core's
    /// rounded Figure 2-3 model on the grasp the joint sensors show at the
    /// landing, with the nominal mu): the F3theta, from 0 to
    /// `disturbance_tangential_max_n`, whose predicted turn is
    /// `expected_slip_rad`.
    pub disturbance_from_statics: bool,
    /// The most F3theta that choice may command, N.
    pub disturbance_tangential_max_n: f32,
    /// The least gap that choice leaves between the pusher's fingertip and
    /// the disturbance finger's at the slip's predicted end, m (the roller
    /// lifts next, beside it).
    pub slip_clearance_m: f32,
    /// Where H lands: this far behind the pivot's foot on the landing
    /// face, along the face, fingertip line, m ("behind" is against the
    /// way the pusher slides); [`PaperConfig::landing_offset_for`] the
    /// fingertip radius by default.
    pub landing_offset_m: f32,
    /// Where the pivot's contact sits on its face at a regrasp's start,
    /// from the face's middle in the sliding sense, m: the design's
    /// pattern. It places the centre estimate at the first regrasp, and
    /// each regrasp creeps P's contact back toward it (`pivot_follow_band`).
    pub pivot_offset_m: f32,
    /// The pivot's fingertip turn as a fraction of the bar's (1: it turns
    /// with the bar, so its contact does not roll along the face).
    pub pivot_follow: f32,
    /// How far a regrasp may move the pivot's fraction from
    /// `pivot_follow` to creep its contact back to the pattern's place
    /// (`pivot_offset_m`), which the fingertips do not observe but the
    /// carried centre estimate does.
    pub pivot_follow_band: f32,
    /// How much of the roll's swing of the bar's centre the pivot takes
    /// back, 0 to 1: at 0 the pivot's fingertip stands still and the bar
    /// turns about it (its centre swings by about the pinch width times
    /// the roll); at 1 the pivot carries its fingertip round the estimated
    /// centre so that the bar turns in place, and brings that estimate to
    /// the regrasp's aim (see `home_learning`).
    /// The roller rides on the pivot either way.
    pub recentre: f32,
    /// The roll's centre feedback, 1/s: through the roll, the pivot's
    /// target moves by this times the integral of the centre estimate's
    /// error from its planned place (0: off, the holds' give stands).
    pub centre_gain_per_s: f32,
    /// The pivot holds a world point from the lift to the landing (stiff across
    /// and along its face, its pinch a bias), rather than only its
    /// direction from the roller.
    pub pivot_world_hold: bool,
    /// How much of each regrasp's ending error from home the next rolls
    /// aim against, 0 to 1 (in each regrasp's own frame; 0: off).
    pub home_learning: f32,
    /// The most the centre feedback moves the pivot's target, and the most
    /// displacement the aim learns, m.
    pub centre_correction_max_m: f32,
    /// The roller's fingertip turn as a fraction of the bar's, at most
    /// (below 0: it turns against the bar, rolling its contact forward
    /// along the face). Each regrasp sets the fraction that rolls the
    /// roller to `roller_end_ahead_m` at the roll's end, from where the
    /// fingertips show it starts, clamped to this and `roller_follow_min`.
    pub roller_follow: f32,
    /// The least roller fraction a regrasp may set (the most a roller
    /// turns against the bar; its distal link must stay off the face).
    pub roller_follow_min: f32,
    /// Where the roller should sit at the roll's end: this far ahead of the
    /// pivot's foot on its face, m. Steers the grasp's place along the
    /// faces, which nothing else observes or holds. The design's follows
    /// the fingertip radius ([`PaperConfig::roller_end_ahead_for`]).
    pub roller_end_ahead_m: f32,
    /// How far the landing finger's distal link leans from the landing
    /// face's normal, toward the side behind, rad.
    pub landing_tilt_rad: f32,
    /// Distal-link hold stiffness for a finger with a spare wrist, N m/rad.
    /// A contact creeps along its face by r_f times its fingertip's turn
    /// relative to the bar, so the pattern's place along the faces lasts
    /// only as long as each fingertip turns as planned: 0.2 holds it (a
    /// third as long at 0.05; 0.5 unstable), as the README's "What moves
    /// the bar" measures.
    pub wrist_stiffness_nm_per_rad: f32,
    /// Its damping, N m s/rad.
    pub wrist_damping_nms_per_rad: f32,
    /// Stiffness of a held coordinate (the pinch sideways, the fixed
    /// finger, the pusher's line), N/m.
    pub hold_stiffness_n_per_m: f32,
    /// Stiffness of the pusher's line about the fixed finger in the slip
    /// (its theta), N/m: 0 leaves F1 the paper's pure push toward the
    /// fixed finger, free to slide wherever the bar takes it.
    pub pusher_line_stiffness_n_per_m: f32,
    /// The least gap between the pusher's fingertip and the disturbance
    /// finger's, m: the slip ends there if it has not stopped by itself.
    pub pusher_gap_m: f32,
    /// Stiffness of the fixed finger's world hold in the slip, N/m.
    pub fixed_stiffness_n_per_m: f32,
    /// Stiffness of a moving finger (H's travel, the roll), N/m.
    pub move_stiffness_n_per_m: f32,
    /// Damping of every set point, N s/m (eq 19's k_v). 5 by default: at
    /// 2 the two-finger hold of the roll wobbles, the bar turning back and
    /// forth at about 22 Hz with a swing growing through the roll to 4
    /// rad/s, and that shake, not the statics, decided where the slips
    /// stopped; from 3 up it is gone, and at 5 the slips are longest (the
    /// README's "What moves the bar" gives the sweep;
    /// `tests/sim_paper.rs` the shake).
    pub damping_ns_per_m: f32,
    /// How long a finger's command takes to move from one operation to
    /// the next, s.
    pub ramp_time_s: f32,
    /// Lift duration, s.
    pub lift_time_s: f32,
    /// How far H lifts off its face, m.
    pub lift_distance_m: f32,
    /// Roll duration (H travels meanwhile), s.
    pub roll_time_s: f32,
    /// H's clearance beyond the bar's corners while it travels, m.
    pub travel_clearance_m: f32,
    /// Where H's travel ends, outside the landing face, in fingertip
    /// radii: H comes down from there beside the roller's fingertip, so the
    /// gap it must clear scales with r_f. 1.2 (6 mm at r_f = 5 mm) by
    /// default, where H's distal link passes the roller's with 2.4 mm to
    /// spare when the fingers are placed exactly; under 2-3 mm of
    /// placement error 2.4 met the roller least often (the README's
    /// robustness section, `examples/robustness/approach.toml`).
    pub approach_clearance_radii: f32,
    /// Land at least this long, s.
    pub land_min_time_s: f32,
    /// Land at most this long, s.
    pub land_max_time_s: f32,
    /// H has landed when its fingertip is this close to the landing face's
    /// fingertip line, m.
    pub contact_tolerance_m: f32,
    /// ... and slower than this, m/s.
    pub settle_speed_m_per_s: f32,
    /// With tactile sensing ([`Senses::tactile`](super::Senses)): end a
    /// landing only once the landing finger's sensor reports its contact
    /// (or at `land_max_time_s`), instead of when its fingertip reaches
    /// the face where the dead reckoning puts it. Off by default: the
    /// open-loop landing already ends with the fingertip on the face (the
    /// umbrella's `tests/sim_tactile.rs`), and in the README's tactile
    /// section the rule neither costs nor buys a regrasp.
    pub land_on_touch: bool,
    /// How long the disturbance force takes to build up, s.
    pub disturbance_ramp_s: f32,
    /// The slip has stopped when the disturbance finger turns about the
    /// fixed finger slower than this, rad/s ...
    pub slip_stop_rate_rad_per_s: f32,
    /// ... for this long, s.
    pub slip_settle_s: f32,
    /// The slip phase ends after this long even if the bar still turns
    /// (a guard: the failure monitor names a stuck bar), s.
    pub slip_max_time_s: f32,
}

impl Default for PaperConfig {
    /// The design for the 40 mm hexagon, r_f 5 mm, mu 0.5 (see the module
    /// docs of [`super`]).
    fn default() -> Self {
        Self {
            orientation: Rotation3::identity(),
            direction: TwirlDirection::CounterClockwise,
            first_roles: Roles { h: 2, p: 1, q: 0 },
            pinch_width_m: 0.04,
            face_length_m: 0.04 / 1.732_050_8,
            fingertip_radius_m: 0.005,
            nominal_mu: 0.5,
            regrasp_angle_rad: FRAC_PI_3,
            expected_slip_rad: 6.0_f32.to_radians(),
            pinch_force_n: 1.0,
            push_force_n: 1.1,
            disturbance_radial_n: 2.5,
            disturbance_tangential_n: 0.3,
            disturbance_from_statics: true,
            disturbance_tangential_max_n: 0.6,
            slip_clearance_m: 0.0005,
            landing_offset_m: Self::landing_offset_for(0.005),
            pivot_offset_m: -0.00365,
            pivot_follow: 1.0,
            pivot_follow_band: 0.4,
            recentre: 1.0,
            centre_gain_per_s: 10.0,
            pivot_world_hold: true,
            home_learning: 1.0,
            centre_correction_max_m: 0.008,
            roller_follow: 0.0,
            roller_follow_min: -1.3,
            roller_end_ahead_m: Self::roller_end_ahead_for(0.005),
            landing_tilt_rad: 63.0_f32.to_radians(),
            wrist_stiffness_nm_per_rad: 0.2,
            wrist_damping_nms_per_rad: 1e-3,
            hold_stiffness_n_per_m: 800.0,
            pusher_line_stiffness_n_per_m: 800.0,
            pusher_gap_m: 0.0005,
            fixed_stiffness_n_per_m: 2000.0,
            move_stiffness_n_per_m: 400.0,
            damping_ns_per_m: 5.0,
            ramp_time_s: 0.05,
            lift_time_s: 0.1,
            lift_distance_m: 0.006,
            roll_time_s: 1.0,
            travel_clearance_m: 0.006,
            approach_clearance_radii: 1.2,
            land_min_time_s: 0.08,
            land_max_time_s: 0.3,
            contact_tolerance_m: 0.001,
            settle_speed_m_per_s: 0.01,
            land_on_touch: false,
            disturbance_ramp_s: 0.15,
            slip_stop_rate_rad_per_s: 2.0_f32.to_radians(),
            slip_settle_s: 0.05,
            slip_max_time_s: 1.5,
        }
    }
}

impl PaperConfig {
    /// The design's landing offset for fingertips of radius
    /// `fingertip_radius_m` (m): 9 mm plus the radius, at most 14 mm.
    ///
    /// Why it shrinks with the fingertip: the slide ends where the next
    /// regrasp's pivot must be, and the roller has to get ahead of it by
    /// the time the pusher lands, by creeping along its face, r_f times
    /// its turn against the bar, which its distal link bounds. With smaller
    /// fingertips the roller gets less far, so the pusher must land nearer
    /// for its slide to end where the pattern wants it. Measured in
    /// twirl-sim (planar, 40 mm hexagon): with 14 mm at every radius the
    /// pusher stops slipping after 3 regrasps at 4 and 4.5 mm and the runs
    /// at 2 and 3 mm end in collisions within five; with this rule 2, 2.5,
    /// 3, 3.5 and 5.5 mm slip in every one of 12 regrasps (README, "What
    /// moves the bar"). 14 mm is where the 5 mm fingertip's slips are
    /// longest (6 degrees planned) before the pattern no longer fits the
    /// 23 mm faces.
    pub fn landing_offset_for(fingertip_radius_m: f32) -> f32 {
        0.014 - (0.005 - fingertip_radius_m).max(0.0)
    }

    /// The design's roller end (`roller_end_ahead_m`) for fingertips of
    /// radius `fingertip_radius_m` (m): 2.1 mm at 5 mm, twice the change
    /// in r_f either way, from 0.5 to 2.4 mm (1.1 mm at 4.5 mm).
    ///
    /// Why it follows the fingertip: the roller creeps along its face each
    /// roll by r_f times its turn against the bar, which its distal link
    /// bounds (`roller_follow_min`), so its reach shrinks with r_f. A
    /// roller that cannot reach its end leaves the next pusher less room,
    /// the slip ends short, and the next roller has farther to go: once
    /// the bound is met the slips fade regrasp by regrasp and the roll
    /// makes up the turn. Measured in twirl-sim (12 regrasps): with 2.4 mm
    /// at every radius the pusher stopped slipping after 6 and 5 regrasps
    /// at 4 and 4.5 mm planar (after 4 and 3 in 3D), and at 5 mm after 2
    /// on rapier2d, whose one-point contact meets the bound sooner; with
    /// this rule all of them slip in every regrasp (README, "What moves
    /// the bar"). Nearer still costs the pusher's room: at 1.8 mm (5 mm)
    /// the travelling finger, which runs on past its landing point as its
    /// sweep round the bar stops, struck the roller in 4 of 32 trials at
    /// 0.2 mm of placement error; at 2.1 mm in none.
    pub fn roller_end_ahead_for(fingertip_radius_m: f32) -> f32 {
        (0.0021 - 2.0 * (0.005 - fingertip_radius_m)).clamp(0.0005, 0.0024)
    }

    /// The same gait `pace` times slower: each phase's duration (the
    /// command ramps, lift, roll, landing bounds, disturbance ramp, slip
    /// settle and guard) multiplied by `pace`, and the speed, turn rate and
    /// feedback gain that end or steer them divided by it, so every
    /// motion's path is the same, taken slower. Forces, stiffnesses and
    /// damping are unchanged. The paper ran about 8 s a regrasp; this
    /// design takes about 1.5 s (the umbrella's `tests/sim_paper.rs` runs it
    /// at the paper's pace).
    ///
    /// # Errors
    /// `pace` not finite and > 0 (field "pace").
    pub fn slowed(mut self, pace: f32) -> Result<Self, GaitError> {
        refuse_config_if(!(pace.is_finite() && pace > 0.0), "pace", pace)?;
        for duration in [
            &mut self.ramp_time_s,
            &mut self.lift_time_s,
            &mut self.roll_time_s,
            &mut self.land_min_time_s,
            &mut self.land_max_time_s,
            &mut self.disturbance_ramp_s,
            &mut self.slip_settle_s,
            &mut self.slip_max_time_s,
        ] {
            *duration *= pace;
        }
        for rate in [
            &mut self.settle_speed_m_per_s,
            &mut self.slip_stop_rate_rad_per_s,
            &mut self.centre_gain_per_s,
        ] {
            *rate /= pace;
        }
        Ok(self)
    }

    /// The distance between the fingertip lines of the two pinched faces:
    /// W + 2 r_f, m.
    pub(super) fn tip_width_m(&self) -> f32 {
        self.pinch_width_m + 2.0 * self.fingertip_radius_m
    }

    /// Checks every field against its range.
    pub fn validate(&self) -> Result<(), GaitError> {
        let positive = [
            ("pinch_width_m", self.pinch_width_m),
            ("face_length_m", self.face_length_m),
            ("nominal_mu", self.nominal_mu),
            ("regrasp_angle_rad", self.regrasp_angle_rad),
            ("push_force_n", self.push_force_n),
            ("disturbance_radial_n", self.disturbance_radial_n),
            ("lift_time_s", self.lift_time_s),
            ("roll_time_s", self.roll_time_s),
            ("land_max_time_s", self.land_max_time_s),
            ("slip_max_time_s", self.slip_max_time_s),
            ("slip_stop_rate_rad_per_s", self.slip_stop_rate_rad_per_s),
        ];
        for (field, value) in positive {
            refuse_config_if(!(value.is_finite() && value > 0.0), field, value)?;
        }
        let non_negative = [
            ("fingertip_radius_m", self.fingertip_radius_m),
            ("expected_slip_rad", self.expected_slip_rad),
            ("pinch_force_n", self.pinch_force_n),
            ("disturbance_tangential_n", self.disturbance_tangential_n),
            (
                "disturbance_tangential_max_n",
                self.disturbance_tangential_max_n,
            ),
            ("landing_offset_m", self.landing_offset_m),
            ("landing_tilt_rad", self.landing_tilt_rad),
            (
                "wrist_stiffness_nm_per_rad",
                self.wrist_stiffness_nm_per_rad,
            ),
            ("wrist_damping_nms_per_rad", self.wrist_damping_nms_per_rad),
            ("hold_stiffness_n_per_m", self.hold_stiffness_n_per_m),
            ("fixed_stiffness_n_per_m", self.fixed_stiffness_n_per_m),
            ("move_stiffness_n_per_m", self.move_stiffness_n_per_m),
            (
                "pusher_line_stiffness_n_per_m",
                self.pusher_line_stiffness_n_per_m,
            ),
            ("damping_ns_per_m", self.damping_ns_per_m),
            ("ramp_time_s", self.ramp_time_s),
            ("lift_distance_m", self.lift_distance_m),
            ("travel_clearance_m", self.travel_clearance_m),
            ("approach_clearance_radii", self.approach_clearance_radii),
            ("land_min_time_s", self.land_min_time_s),
            ("contact_tolerance_m", self.contact_tolerance_m),
            ("settle_speed_m_per_s", self.settle_speed_m_per_s),
            ("disturbance_ramp_s", self.disturbance_ramp_s),
            ("slip_settle_s", self.slip_settle_s),
            ("pusher_gap_m", self.pusher_gap_m),
            ("slip_clearance_m", self.slip_clearance_m),
            ("pivot_follow_band", self.pivot_follow_band),
            ("centre_gain_per_s", self.centre_gain_per_s),
            ("centre_correction_max_m", self.centre_correction_max_m),
        ];
        for (field, value) in non_negative {
            refuse_config_if(!(value.is_finite() && value >= 0.0), field, value)?;
        }
        for (field, value) in [
            ("pivot_offset_m", self.pivot_offset_m),
            ("pivot_follow", self.pivot_follow),
            ("roller_follow", self.roller_follow),
            ("roller_follow_min", self.roller_follow_min),
            ("roller_end_ahead_m", self.roller_end_ahead_m),
        ] {
            refuse_config_if(!value.is_finite(), field, value)?;
        }
        refuse_config_if(
            self.roller_follow_min > self.roller_follow,
            "roller_follow_min",
            self.roller_follow_min,
        )?;
        refuse_config_if(
            !(0.0..=1.0).contains(&self.recentre),
            "recentre",
            self.recentre,
        )?;
        refuse_config_if(
            !(0.0..=1.0).contains(&self.home_learning),
            "home_learning",
            self.home_learning,
        )?;
        refuse_config_if(
            self.regrasp_angle_rad >= core::f32::consts::PI,
            "regrasp_angle_rad",
            self.regrasp_angle_rad,
        )?;
        refuse_config_if(
            self.expected_slip_rad >= self.regrasp_angle_rad,
            "expected_slip_rad",
            self.expected_slip_rad,
        )?;
        check_shared(
            self.land_min_time_s,
            self.land_max_time_s,
            &self.first_roles,
            &self.orientation,
        )
    }
}
