//! Every tuning number of the gait, with its default and why.

use core::f32::consts::{FRAC_PI_3, PI};

use nalgebra::Rotation3;

use super::error::{GaitError, check_shared, refuse_config_if};
use super::roles::{FixedFinger, Roles};

/// sqrt 3: a hexagon's circumradius is its across-flats size over this.
const SQRT_3: f32 = 1.732_050_8;

/// The sense in which the bar is turned, about the spherical frame's polar
/// axis (the bar's axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TwirlDirection {
    /// Counter-clockwise seen from the axis' tip (right-handed, positive).
    CounterClockwise,
    /// Clockwise.
    Clockwise,
}

impl TwirlDirection {
    /// +1 or -1.
    pub const fn sign(self) -> f32 {
        match self {
            Self::CounterClockwise => 1.0,
            Self::Clockwise => -1.0,
        }
    }
}

/// The gait's configuration. The defaults are the values measured to
/// work in twirl-sim's planar hand where there is one, else chosen and said so; the
/// simulator tunes them. Distances m, forces N, stiffness N/m, damping
/// N s/m, times s, angles rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitConfig {
    /// World to spherical-frame rotation, the same for every set point; the
    /// frame's z (the polar axis) is the bar's axis. Identity: world z, the
    /// project's bar axis.
    pub orientation: Rotation3<f32>,
    /// The sense the bar turns in. Default counter-clockwise.
    pub direction: TwirlDirection,
    /// The roles of the first regrasp. Default H = 2, P = 1, Q = 0: the
    /// thumb (finger 0) alone on the -y face, fingers 1 (-x) and 2 (+x) on
    /// the +y face (`twirl_core::finger::HandGeometry`'s order), H the one
    /// that leads against a counter-clockwise turn. The paper's numbering
    /// (next lower = P's target) then holds with Q = P - 1 (mod 3).
    pub first_roles: Roles,
    /// Which finger holds position while H lands. Default Q.
    pub fixed_finger: FixedFinger,
    /// The bar's size across flats: 0.04, twirl-sim's bar.
    pub bar_across_flats_m: f32,
    /// How far the servo's fingertip point sits outside a face it touches
    /// (the fingertip radius): 0.005, the planar stand-in's capsule. Set it
    /// to the hand's value.
    pub fingertip_radius_m: f32,
    /// The nominal turn of one regrasp: 60 degrees, the paper's. The sweep
    /// stops on the nominal world angle this implies.
    pub regrasp_angle_rad: f32,
    /// P and Q's pinch force toward each other: 1.0 (measured in twirl-sim).
    pub pinch_force_n: f32,
    /// H's push along the pinch normal while it lands: 0.5, so that the
    /// landing face's two fingers together balance P's pinch (H + Q = P).
    /// At 1.0 (H alone matching P) the simulator's Q, a position hold, was
    /// pushed off the bar and lost contact.
    pub land_push_n: f32,
    /// Q's tangential force about P while H lands, only with
    /// [`FixedFinger::P`] (section 2's disturbance F3theta): 0.0. Positive
    /// turns the bar forward.
    pub land_disturbance_n: f32,
    /// The normal force of the finger alone on its face during the sweep
    /// (P): 1.0 (measured in twirl-sim).
    pub sweep_lone_force_n: f32,
    /// The normal force of each of the two fingers sharing a face during the
    /// sweep (H and Q): 0.5, so the faces balance.
    pub sweep_pair_force_n: f32,
    /// Sideways stiffness of the pinch and of the fixed finger's hold: 800
    /// (measured in twirl-sim).
    pub hold_stiffness_n_per_m: f32,
    /// Stiffness of a moving finger (H's moves, the sweep): 200.
    pub move_stiffness_n_per_m: f32,
    /// Damping of every set point: 2.0.
    pub damping_ns_per_m: f32,
    /// How long a finger's commanded target and force take to move from
    /// one operation to the next: 0.05 (chosen: a few 1 kHz ticks, one and a
    /// half of the paper's 33 Hz ones).
    pub ramp_time_s: f32,
    /// Lift duration: 0.1 (a lift takes about 0.05; a little more for the
    /// ramp).
    pub lift_time_s: f32,
    /// How far H lifts off its face: 0.006 (chosen: clear of a 5 mm
    /// fingertip's sink and face irregularity).
    pub lift_distance_m: f32,
    /// Travel duration: 0.5 (chosen; a regrasp takes about 1.3 s
    /// in all).
    pub travel_time_s: f32,
    /// H's clearance beyond the bar's corners while it travels: 0.006.
    pub travel_clearance_m: f32,
    /// The fraction of the travel over which H rises to the travel radius
    /// (and, at the end, comes down from it): 0.25 (chosen).
    pub travel_rise_fraction: f32,
    /// An extra roll of the pinch (Q about P, P's aim co-swept) over lift
    /// and travel, forward: 0.0 (the sweep needs none; the paper's
    /// workspace roll, tried at 40-50 degrees, is this).
    pub travel_roll_rad: f32,
    /// Where travel ends, outside the landing face: 0.004.
    pub approach_clearance_m: f32,
    /// Where H lands, along the face from Q toward the bar's turn: 0.0105.
    /// The grasp repeats from regrasp to regrasp only if this equals how far
    /// the sweep moves the lone finger's contact relative to the pair's (the
    /// contacts creep along their faces as the locked fingertips roll, about
    /// 5 mm each way in a 60-degree sweep, measured); it must also exceed
    /// the fingertip's diameter. 12 mm landed on the face's corner.
    pub landing_offset_m: f32,
    /// Land at least this long before the sweep may start: 0.1.
    pub land_min_time_s: f32,
    /// Land at most this long: 0.4.
    pub land_max_time_s: f32,
    /// H has landed when its fingertip is this close to Q's face line:
    /// 0.001.
    pub contact_tolerance_m: f32,
    /// ... and slower than this: 0.01.
    pub settle_speed_m_per_s: f32,
    /// The sweep's angle rate: 60 degrees in 0.5 s.
    pub sweep_rate_rad_per_s: f32,
    /// The sweep gives up after this long (a stuck bar): 1.0.
    pub sweep_max_time_s: f32,
}

impl Default for GaitConfig {
    fn default() -> Self {
        Self {
            orientation: Rotation3::identity(),
            direction: TwirlDirection::CounterClockwise,
            first_roles: Roles { h: 2, p: 1, q: 0 },
            fixed_finger: FixedFinger::Q,
            bar_across_flats_m: 0.04,
            fingertip_radius_m: 0.005,
            regrasp_angle_rad: FRAC_PI_3,
            pinch_force_n: 1.0,
            land_push_n: 0.5,
            land_disturbance_n: 0.0,
            sweep_lone_force_n: 1.0,
            sweep_pair_force_n: 0.5,
            hold_stiffness_n_per_m: 800.0,
            move_stiffness_n_per_m: 200.0,
            damping_ns_per_m: 2.0,
            ramp_time_s: 0.05,
            lift_time_s: 0.1,
            lift_distance_m: 0.006,
            travel_time_s: 0.5,
            travel_clearance_m: 0.006,
            travel_rise_fraction: 0.25,
            travel_roll_rad: 0.0,
            approach_clearance_m: 0.004,
            landing_offset_m: 0.0105,
            land_min_time_s: 0.1,
            land_max_time_s: 0.4,
            contact_tolerance_m: 0.001,
            settle_speed_m_per_s: 0.01,
            sweep_rate_rad_per_s: FRAC_PI_3 / 0.5,
            sweep_max_time_s: 1.0,
        }
    }
}

impl GaitConfig {
    /// Distance between the fingertip lines of the two pinched faces.
    pub(super) fn pinch_width_m(&self) -> f32 {
        self.bar_across_flats_m + 2.0 * self.fingertip_radius_m
    }

    /// H's travel radius about the centre: the hexagon's corners (across
    /// flats / sqrt 3), the fingertip radius and the clearance.
    pub(super) fn travel_radius_m(&self) -> f32 {
        self.bar_across_flats_m / SQRT_3 + self.fingertip_radius_m + self.travel_clearance_m
    }

    /// Checks every field against its range: lengths, forces, gains and
    /// times finite and >= 0 (sizes, rates and the regrasp angle > 0, the
    /// angle below 180 degrees, the rise fraction at most 0.5),
    /// `land_min_time_s <= land_max_time_s`, roles
    /// a permutation, the orientation finite.
    pub fn validate(&self) -> Result<(), GaitError> {
        let positive = [
            ("bar_across_flats_m", self.bar_across_flats_m),
            ("regrasp_angle_rad", self.regrasp_angle_rad),
            ("sweep_rate_rad_per_s", self.sweep_rate_rad_per_s),
            ("lift_time_s", self.lift_time_s),
            ("travel_time_s", self.travel_time_s),
            ("land_max_time_s", self.land_max_time_s),
            ("sweep_max_time_s", self.sweep_max_time_s),
        ];
        for (field, value) in positive {
            refuse_config_if(!(value.is_finite() && value > 0.0), field, value)?;
        }
        let non_negative = [
            ("fingertip_radius_m", self.fingertip_radius_m),
            ("pinch_force_n", self.pinch_force_n),
            ("land_push_n", self.land_push_n),
            ("sweep_lone_force_n", self.sweep_lone_force_n),
            ("sweep_pair_force_n", self.sweep_pair_force_n),
            ("hold_stiffness_n_per_m", self.hold_stiffness_n_per_m),
            ("move_stiffness_n_per_m", self.move_stiffness_n_per_m),
            ("damping_ns_per_m", self.damping_ns_per_m),
            ("ramp_time_s", self.ramp_time_s),
            ("lift_distance_m", self.lift_distance_m),
            ("travel_clearance_m", self.travel_clearance_m),
            ("travel_rise_fraction", self.travel_rise_fraction),
            ("travel_roll_rad", self.travel_roll_rad),
            ("approach_clearance_m", self.approach_clearance_m),
            ("landing_offset_m", self.landing_offset_m),
            ("land_min_time_s", self.land_min_time_s),
            ("contact_tolerance_m", self.contact_tolerance_m),
            ("settle_speed_m_per_s", self.settle_speed_m_per_s),
        ];
        for (field, value) in non_negative {
            refuse_config_if(!(value.is_finite() && value >= 0.0), field, value)?;
        }
        refuse_config_if(
            !self.land_disturbance_n.is_finite(),
            "land_disturbance_n",
            self.land_disturbance_n,
        )?;
        refuse_config_if(
            self.regrasp_angle_rad >= PI,
            "regrasp_angle_rad",
            self.regrasp_angle_rad,
        )?;
        refuse_config_if(
            self.travel_rise_fraction > 0.5,
            "travel_rise_fraction",
            self.travel_rise_fraction,
        )?;
        check_shared(
            self.land_min_time_s,
            self.land_max_time_s,
            &self.first_roles,
            &self.orientation,
        )
    }
}
