//! A tactile sensor on each fingertip (`hand.tactile`, off when absent):
//! where on its cylinder the fingertip is touched, as a real sensor would
//! say it.
//!
//! From the simulator's contact at each fingertip ([`FingerContact`]: the
//! force-weighted contact point and the normal force) the sensor reports
//! the contact's place on the fingertip cylinder, in section 4's terms
//! (twirl-core's `contact` module, eqs 21-22): `length_m` along the
//! cylinder's axis and `angle_rad` round it, as
//! [`ContactLocation`]. It
//! reads only the contact and the fingertip's own frame
//! ([`FingertipFrame`]), never the bar's pose: the same contacts give the
//! same report wherever the bar is.
//!
//! The cylinder is the one that touches the bar ([`TipCylinder`]): for the
//! Stanford/JPL layout the distal link itself, so `length_m` is l_f from
//! joint 3 and `angle_rad` is theta_c from the pad, exactly twirl-core's
//! `ContactLocation` (with r_f); for the planar layout the capsule lying
//! along the bar at the end of the distal link, `length_m` from its end
//! along joint 3's axis and `angle_rad` about that axis from the pad
//! direction. [`FingertipFrame::point`] turns a report back into a point
//! for either, from the controller's own forward kinematics.
//!
//! # Degradation, and the defaults (assumptions, not measurements)
//!
//! The paper names no tactile sensor; every default below is an
//! assumption, chosen against this repository's own numbers:
//!
//! - **Taxel pitch, 1 mm** ([`TactileConfig::taxel_pitch_m`]). The report
//!   is the centre of the taxel under the contact: taxels sit every pitch
//!   along the cylinder from its end, and a whole number of them round it
//!   (`round(2 pi r_f / pitch)`, 31 on the default 5 mm tip, 0.2 rad
//!   each). A 1 mm pitch keeps the place error (at most half a pitch,
//!   0.5 mm) below the fingertip placement errors issue 14's comparison
//!   sweeps (up to 3 mm) and a fifth of r_f, so a contact's
//!   r_f pi/3 = 5.2 mm roll per regrasp spans five taxels.
//! - **Noise, 0.2 mm** ([`TactileConfig::noise_m`]): Gaussian, added to
//!   the taxel centre along the cylinder and (as an arc, so divided by
//!   r_f) round it, each sample and each finger drawn independently from
//!   the run's seed ([`crate::rng`]). A fifth of the pitch: the readout
//!   rarely reports a neighbouring taxel's place.
//! - **Force threshold, 0.05 N** ([`TactileConfig::threshold_n`]): a
//!   contact pressing less is not reported at all. A twentieth of the
//!   paper gait's 1 N pinch force, so every holding finger is sensed,
//!   while a landing finger is sensed only once it presses.
//! - **Rate, 100 Hz** ([`TactileConfig::rate_hz`]): one sample every 10
//!   ms, held between samples. The gait's shortest phases (the 50 ms
//!   ramps, the 80 ms least landing) then see five or more samples, and a
//!   1 s roll a hundred; ten times slower than the 1 ms physics step, as a
//!   scanned taxel array is slower than joint sensing.
//!
//! Quantisation comes before noise: the array finds the most loaded taxel,
//! and the reported place is that taxel's centre plus readout noise.
//! Noise is drawn for all three fingers at every sample, touching or not,
//! so one finger's contact never shifts another's noise.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use twirl_core::finger::{FingerKinematics, KinematicsError};
use twirl_servo::force_servo::ContactLocation;

use crate::config::HandLayoutKind;
use crate::config_error::{ConfigError, non_negative, positive};
use crate::contact_truth::FingerContact;
use crate::rng::SplitMix64;
use crate::scene::Scene;

/// The tactile sensors' configuration, the same for every fingertip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TactileConfig {
    /// Distance between taxel centres on the fingertip's surface, m
    /// (0: no quantisation). Default 1 mm (module docs).
    pub taxel_pitch_m: f32,
    /// Standard deviation of the reported place along the cylinder and of
    /// its arc round it, m (0: none). Default 0.2 mm.
    pub noise_m: f32,
    /// The least normal force reported, N. Default 0.05 N.
    pub threshold_n: f32,
    /// Samples per second; reports are held between samples. Default 100.
    pub rate_hz: f32,
}

impl Default for TactileConfig {
    fn default() -> Self {
        Self {
            taxel_pitch_m: 1e-3,
            noise_m: 2e-4,
            threshold_n: 0.05,
            rate_hz: 100.0,
        }
    }
}

impl TactileConfig {
    /// Checks the fields on their own (each finite, the rate positive, the
    /// rest not negative), naming the field under `field`.
    pub fn validate_values(&self, field: &str) -> Result<(), ConfigError> {
        non_negative(&format!("{field}.taxel_pitch_m"), self.taxel_pitch_m)?;
        non_negative(&format!("{field}.noise_m"), self.noise_m)?;
        non_negative(&format!("{field}.threshold_n"), self.threshold_n)?;
        positive(&format!("{field}.rate_hz"), self.rate_hz)
    }

    /// Checks every field for a fingertip of radius `fingertip_radius_m`
    /// and a physics step `dt_s`, naming the field (`field` is the table's
    /// path, `hand.tactile`).
    pub fn validate(
        &self,
        field: &str,
        fingertip_radius_m: f32,
        dt_s: f32,
    ) -> Result<(), ConfigError> {
        self.validate_values(field)?;
        let pitch = format!("{field}.taxel_pitch_m");
        let circumference = core::f32::consts::TAU * fingertip_radius_m;
        if self.taxel_pitch_m > 0.5 * circumference {
            return Err(ConfigError::new(
                pitch,
                self.taxel_pitch_m,
                format!(
                    "must be at most half the fingertip's circumference 2 pi r_f = {circumference} m (two taxels round it)"
                ),
            ));
        }
        let rate = format!("{field}.rate_hz");
        if f64::from(self.rate_hz) * f64::from(dt_s) > 1.0 + 1e-6 {
            return Err(ConfigError::new(
                rate,
                self.rate_hz,
                format!("must be at most one sample a physics step (physics.dt_s = {dt_s} s)"),
            ));
        }
        Ok(())
    }
}

/// Which cylinder of a fingertip touches the bar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TipCylinder {
    /// The distal link from joint 3 (the Stanford/JPL fingertip, and the
    /// planar one without a line capsule): section 4's cylinder.
    DistalLink,
    /// A capsule of `length_m` along joint 3's axis, centred on the
    /// nominal fingertip point (the planar layout's line contact along the
    /// bar).
    AlongJointAxis {
        /// Its length, m.
        length_m: f32,
    },
}

/// A fingertip cylinder in the world: where `length_m` and `angle_rad`
/// are measured from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingertipFrame {
    /// The point on the axis at length 0, world, m.
    pub origin: Vector3<f32>,
    /// Unit axis; length grows along it.
    pub axis: Vector3<f32>,
    /// Unit direction perpendicular to `axis` at angle 0 (the pad, twirl-core's
    /// `axis_3 x distal`); the angle grows right-handedly about `axis`.
    pub pad: Vector3<f32>,
    /// r_f, m.
    pub radius_m: f32,
}

impl FingertipFrame {
    /// The frame of `cylinder` on a finger at posture `kinematics` with
    /// fingertip radius `radius_m`: the controller's, from its forward
    /// kinematics of the sensed joint angles.
    pub fn from_kinematics(
        kinematics: &FingerKinematics,
        cylinder: TipCylinder,
        radius_m: f32,
    ) -> Self {
        Self::from_distal(
            &kinematics.joint_positions[2],
            &kinematics.joint_axes[2],
            &kinematics.tip,
            cylinder,
            radius_m,
        )
    }

    /// The frame of `cylinder` on a distal link with joint 3 at `joint`,
    /// its (unit) axis `axis` and the nominal fingertip point `tip`
    /// (world, m).
    pub fn from_distal(
        joint: &Vector3<f32>,
        axis: &Vector3<f32>,
        tip: &Vector3<f32>,
        cylinder: TipCylinder,
        radius_m: f32,
    ) -> Self {
        let distal = (tip - joint).normalize();
        // twirl-core's pad: axis_3 x distal.
        let pad = axis.cross(&distal).normalize();
        match cylinder {
            TipCylinder::DistalLink => Self {
                origin: *joint,
                axis: distal,
                pad,
                radius_m,
            },
            TipCylinder::AlongJointAxis { length_m } => Self {
                origin: tip - axis * (0.5 * length_m),
                axis: *axis,
                pad,
                radius_m,
            },
        }
    }

    /// Where world point `point` (on or near the cylinder's surface) lies:
    /// its length along the axis and its angle round it.
    pub fn locate(&self, point: &Vector3<f32>) -> ContactLocation {
        let v = point - self.origin;
        let length_m = v.dot(&self.axis);
        let radial = v - self.axis * length_m;
        let side = self.axis.cross(&self.pad);
        ContactLocation {
            length_m,
            angle_rad: radial.dot(&side).atan2(radial.dot(&self.pad)),
        }
    }

    /// The point on the cylinder's surface at `location`, world, m.
    pub fn point(&self, location: &ContactLocation) -> Vector3<f32> {
        let (s, c) = location.angle_rad.sin_cos();
        let side = self.axis.cross(&self.pad);
        self.origin + self.axis * location.length_m + (self.pad * c + side * s) * self.radius_m
    }
}

impl FingertipFrame {
    /// Eq 22's J' for a sensed contact: the contact point of `location`
    /// on this fingertip, and `d point / d q` with the point fixed on the
    /// distal link (twirl-core's [`FingerKinematics::at_contact_point`]),
    /// for a finger at posture `kinematics` (the frame's own posture). What
    /// the servo puts in J^T instead of its assumed contact's Jacobian.
    ///
    /// Errors: a point or Jacobian that is not finite.
    pub fn contact_jacobian(
        &self,
        kinematics: &FingerKinematics,
        location: &ContactLocation,
    ) -> Result<(Vector3<f32>, Matrix3<f32>), KinematicsError> {
        let at = kinematics.at_contact_point(&self.point(location))?;
        Ok((at.tip, at.jacobian))
    }
}

/// One sample of the three fingertips' sensors.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TactileReport {
    /// When the sample was taken, s (the run's time); held until the next.
    pub sampled_at_s: f64,
    /// Each fingertip's sensed contact (thumb first), `None` where nothing
    /// presses above the threshold.
    pub contacts: [Option<ContactLocation>; 3],
}

/// Kept apart from the placement noise's stream (`seed` itself).
const TACTILE_STREAM: u64 = 0x7AC7_11E5_EB5E_D001;

/// The three fingertips' tactile sensors.
#[derive(Debug, Clone)]
pub struct TactileSensor {
    config: TactileConfig,
    rng: SplitMix64,
    next_sample: u64,
    report: TactileReport,
}

impl TactileSensor {
    /// Sensors of `config`, their noise drawn from the run's `seed`.
    ///
    /// Errors: a field [`TactileConfig::validate_values`] refuses, named
    /// under `hand.tactile` ([`crate::SimConfig::validate_fields`] also
    /// checks the pitch against r_f and the rate against the step).
    pub fn new(config: &TactileConfig, seed: u64) -> Result<Self, ConfigError> {
        config.validate_values("hand.tactile")?;
        Ok(Self {
            config: config.clone(),
            rng: SplitMix64::new(seed ^ TACTILE_STREAM),
            next_sample: 0,
            report: TactileReport::default(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &TactileConfig {
        &self.config
    }

    /// The last report (nothing sensed before the first sample).
    pub fn report(&self) -> &TactileReport {
        &self.report
    }

    /// The report at run time `time_s`: a new sample of `contacts` on the
    /// fingertips at `frames` if one is due (samples fall at k / rate_hz,
    /// the first at the first call), else the last one held.
    pub fn sample(
        &mut self,
        time_s: f64,
        contacts: &[FingerContact; 3],
        frames: &[Option<FingertipFrame>; 3],
    ) -> &TactileReport {
        let period = 1.0 / f64::from(self.config.rate_hz);
        // A sample is due once time reaches its slot, within a part in a
        // million of a period (the run's time is a sum of steps).
        if time_s >= self.next_sample as f64 * period - 1e-6 * period {
            let mut report = TactileReport {
                sampled_at_s: time_s,
                contacts: [None; 3],
            };
            for (f, (contact, frame)) in contacts.iter().zip(frames).enumerate() {
                let noise = [self.rng.next_normal(), self.rng.next_normal()];
                report.contacts[f] = frame.and_then(|frame| self.read(contact, &frame, noise));
            }
            self.report = report;
            self.next_sample = (time_s / period + 1e-6).floor() as u64 + 1;
        }
        &self.report
    }

    /// One fingertip's reading of `contact` with standard-normal draws
    /// `noise` (along, round).
    fn read(
        &self,
        contact: &FingerContact,
        frame: &FingertipFrame,
        noise: [f32; 2],
    ) -> Option<ContactLocation> {
        let c = &self.config;
        if !contact.touching || contact.normal_force < c.threshold_n {
            return None;
        }
        let exact = frame.locate(&contact.point);
        let (mut length, mut angle) = (exact.length_m, exact.angle_rad);
        // A fingertip of no radius has no "round it" to quantise or err.
        let round_it = frame.radius_m > 0.0;
        if c.taxel_pitch_m > 0.0 {
            length = (length / c.taxel_pitch_m).round() * c.taxel_pitch_m;
        }
        if c.taxel_pitch_m > 0.0 && round_it {
            let ring = (core::f32::consts::TAU * frame.radius_m / c.taxel_pitch_m)
                .round()
                .max(1.0);
            let step = core::f32::consts::TAU / ring;
            angle = (angle / step).round() * step;
        }
        length += c.noise_m * noise[0];
        if round_it {
            angle += c.noise_m / frame.radius_m * noise[1];
        }
        Some(ContactLocation {
            length_m: length,
            angle_rad: twirl_core::angle::wrap_angle(angle),
        })
    }
}

impl Scene {
    /// The cylinder of each fingertip that touches the bar.
    pub fn tip_cylinder(&self) -> TipCylinder {
        let h = &self.config.hand;
        if h.layout == HandLayoutKind::Planar && h.fingertip_line_length_m > 0.0 {
            TipCylinder::AlongJointAxis {
                length_m: h.fingertip_line_length_m,
            }
        } else {
            TipCylinder::DistalLink
        }
    }

    /// Each fingertip's cylinder where its distal link stands (rapier's
    /// link pose): where the tactile sensors sit, the hand's own truth, not
    /// the bar's. `None` for a finger the hand lacks.
    pub fn fingertip_frames(&self) -> [Option<FingertipFrame>; 3] {
        let cylinder = self.tip_cylinder();
        [0, 1, 2].map(|f| {
            let finger = self.setup.geometry.fingers.get(f)?;
            let pose = self.engine.link_pose(f, 2)?;
            let joint = &finger.joints[2];
            let tip = (pose * nalgebra::Point3::from(joint.link)).coords;
            Some(FingertipFrame::from_distal(
                &pose.translation.vector,
                &(pose.rotation * joint.axis),
                &tip,
                cylinder,
                finger.fingertip_radius,
            ))
        })
    }

    /// The tactile sensors' inputs after the last step: the contacts and
    /// the fingertips' frames, nothing of the bar.
    pub fn tactile_inputs(&self) -> ([FingerContact; 3], [Option<FingertipFrame>; 3]) {
        (self.contacts(), self.fingertip_frames())
    }
}

#[cfg(test)]
mod tests;
