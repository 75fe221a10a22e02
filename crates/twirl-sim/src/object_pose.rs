//! twirl-servo's pose estimate ([`twirl_servo::pose_estimate`]) set up for
//! a scene, and the ground truth to compare it with: the pieces a
//! controller and a run's summary need, not wired into either.
//!
//! The controller knows the bar's section, r_f, the nominal placement (the
//! bar's centre at the world origin, face 0 at the bottom, as
//! [`crate::bar_section`] builds it) and which face each finger first
//! holds ([`HandSetup::faces`](crate::HandSetup)); each tick it gives the
//! estimator the fingertips from forward kinematics of the joint sensors
//! ([`estimator_inputs`]). The twirling plane is the world's x-y: the
//! bar's axis is world z.

use nalgebra::{Rotation3, Vector2};
use twirl_core::finger::{FingerKinematics, HandGeometry};
use twirl_servo::pose_estimate::{
    PlanarPose, PoseErrorSplit, PoseEstimateError, PoseEstimator, PoseEstimatorConfig, Section,
    TwirlPlane,
};

use crate::bar_section::BarShape;
use crate::bar_truth::twist_about_z;
use crate::config_error::ConfigError;
use crate::scene::{BarPose, Scene};
use crate::sensors::JointSensors;

/// The estimator's section for `shape`: the regular shapes and the
/// rectangle; a general polygon is refused, naming `bar.shape`.
pub fn estimator_section(shape: &BarShape) -> Result<Section, ConfigError> {
    match *shape {
        BarShape::Hexagon { across_flats_m } => Ok(Section::hexagon(across_flats_m)),
        BarShape::Rectangle { width_m, height_m } => Ok(Section::Rectangle {
            half_width_m: 0.5 * width_m,
            half_height_m: 0.5 * height_m,
        }),
        BarShape::Triangle { side_m } => Ok(Section::Regular {
            faces: 3,
            circumradius_m: side_m / 3f32.sqrt(),
        }),
        BarShape::Polygon { .. } => Err(ConfigError::new(
            "bar.shape",
            "polygon",
            "the pose estimate knows regular polygons and rectangles only",
        )),
    }
}

/// The twirling plane of every scene: world x-y.
pub fn twirl_plane() -> TwirlPlane {
    TwirlPlane {
        orientation: Rotation3::identity(),
    }
}

/// An estimator for `scene` from what its controller knows: the section,
/// r_f, the nominal placement and the first faces.
pub fn pose_estimator(scene: &Scene) -> Result<PoseEstimator, ConfigError> {
    let config = scene.config();
    let section = estimator_section(&config.bar.shape)?;
    let estimator_config = PoseEstimatorConfig::new(section, config.hand.fingertip_radius_m);
    let placed = PlanarPose {
        centre_m: Vector2::zeros(),
        angle_rad: 0.0,
    };
    PoseEstimator::new(estimator_config, placed, scene.setup().faces.map(Some)).map_err(|e| {
        // A validated scene passes; name the configuration behind the
        // estimator's field if not.
        let (field, value) = match e {
            PoseEstimateError::OutOfRange {
                field: "fingertip_radius_m",
                value,
            } => ("hand.fingertip_radius_m", value.to_string()),
            PoseEstimateError::UnknownFace { face, .. } => ("hand.contacts", face.to_string()),
            _ => ("bar.shape", format!("{:?}", config.bar.shape)),
        };
        ConfigError::new(field, value, e.to_string())
    })
}

/// The estimator's inputs from the joint sensors alone: fingertips in the
/// plane and fingertip angles, from forward kinematics of `sensors` on
/// `geometry`; `None` if a finger's kinematics fail (non-finite angles).
pub fn estimator_inputs(
    geometry: &HandGeometry,
    sensors: &JointSensors,
) -> Option<([Vector2<f32>; 3], [f32; 3])> {
    let mut kinematics: [Option<FingerKinematics>; 3] = [None; 3];
    for (k, (finger, q)) in kinematics
        .iter_mut()
        .zip(geometry.fingers.iter().zip(&sensors.angles))
    {
        *k = finger.kinematics(q).ok();
    }
    let [Some(a), Some(b), Some(c)] = kinematics else {
        return None;
    };
    Some(twirl_plane().fingertips(&[a, b, c]))
}

/// Ground truth in the estimate's terms: the bar's centre in the plane
/// and its turn about the bar's axis, `unwrapped_twist_rad` (a
/// [`BarTracker`](crate::BarTracker)'s rotation, or [`twist_about_z`] for
/// less than half a turn).
pub fn planar_truth(pose: &BarPose, unwrapped_twist_rad: f32) -> PlanarPose {
    PlanarPose {
        centre_m: Vector2::new(pose.position.x, pose.position.y),
        angle_rad: unwrapped_twist_rad,
    }
}

/// [`planar_truth`] for a bar turned less than half a turn.
pub fn planar_truth_near_start(pose: &BarPose) -> PlanarPose {
    planar_truth(pose, twist_about_z(pose))
}

/// RMS and worst of one error component over a run.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ErrorStat {
    /// Root mean square.
    pub rms: f32,
    /// Largest magnitude.
    pub worst: f32,
}

/// A run's pose-estimate error against ground truth, for its summary:
/// the observable parts (angle, position across the held faces) apart
/// from the carried one (position along them), each RMS and worst.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PoseErrorSummary {
    /// Ticks counted.
    pub samples: u64,
    /// Angle error, rad.
    pub angle_rad: ErrorStat,
    /// Centre error across the held faces, m.
    pub across_m: ErrorStat,
    /// Centre error along the held faces (not observable: carried), m.
    pub along_m: ErrorStat,
    /// Whole centre error (across and along together), m.
    pub position_m: ErrorStat,
}

/// Accumulates [`PoseErrorSummary`] tick by tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PoseErrorTracker {
    samples: u64,
    sums: [f64; 4],
    worst: [f32; 4],
}

impl PoseErrorTracker {
    /// Adds one tick's error (non-finite errors are counted as infinite
    /// worst and make the RMS infinite, never NaN).
    pub fn add(&mut self, error: &PoseErrorSplit) {
        let position = error.across_m.hypot(error.along_m);
        let parts = [error.angle_rad, error.across_m, error.along_m, position];
        for (k, part) in parts.into_iter().enumerate() {
            let magnitude = if part.is_finite() {
                part.abs()
            } else {
                f32::INFINITY
            };
            self.sums[k] += f64::from(magnitude) * f64::from(magnitude);
            self.worst[k] = self.worst[k].max(magnitude);
        }
        self.samples += 1;
    }

    /// The summary so far (zeros before the first tick).
    pub fn summary(&self) -> PoseErrorSummary {
        let stat = |k: usize| ErrorStat {
            rms: if self.samples == 0 {
                0.0
            } else {
                (self.sums[k] / self.samples as f64).sqrt() as f32
            },
            worst: self.worst[k],
        };
        PoseErrorSummary {
            samples: self.samples,
            angle_rad: stat(0),
            across_m: stat(1),
            along_m: stat(2),
            position_m: stat(3),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hold::{PinchGains, PinchHold};
    use twirl_servo::pose_estimate::Source;

    /// A real pinch in each test scene, the bar twisted in it midway: the
    /// estimate follows ground truth from the joint sensors alone.
    #[test]
    fn a_twisted_pinch_is_followed_from_the_joint_sensors() {
        for (mode, config) in crate::config::test_scenes() {
            let mut scene = Scene::new(&config).unwrap();
            let hold = PinchHold::new(scene.setup(), config.hand.layout, PinchGains::default());
            let mut estimator = pose_estimator(&scene).unwrap();
            let geometry = scene.setup().geometry;
            let (mut angle, mut across, mut along, mut residual) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
            let mut truth_moved = (0.0f32, 0.0f32);
            let mut tracker = PoseErrorTracker::default();
            for step in 0..400 {
                // A twist on the bar midway: it turns and shifts in the grasp.
                let moment = if (100..250).contains(&step) {
                    0.01
                } else {
                    0.0
                };
                scene.set_bar_moment(nalgebra::Vector3::new(0.0, 0.0, moment));
                let sensors = scene.joint_sensors();
                scene.set_joint_torques(&hold.torques(&sensors));
                scene.step();
                let (tips, angles) = estimator_inputs(&geometry, &scene.joint_sensors()).unwrap();
                let e = estimator.update(&tips, &angles).unwrap();
                assert_eq!(e.observability.angle, Source::Measured, "{mode}");
                assert_eq!(e.observability.along, Source::Carried, "{mode}");
                if step >= 50 {
                    let truth = planar_truth_near_start(&scene.bar_pose());
                    truth_moved.0 = truth_moved.0.max(truth.angle_rad.abs());
                    truth_moved.1 = truth_moved.1.max(truth.centre_m.norm());
                    let error = e.error_against(&truth);
                    tracker.add(&error);
                    angle = angle.max(error.angle_rad.abs());
                    across = across.max(error.across_m.abs());
                    along = along.max(error.along_m.abs());
                    residual = residual.max(e.residual_m);
                }
            }
            // The twist turned the bar by degrees and moved it by tenths of
            // a millimetre against the hold's stiffness.
            assert!(
                truth_moved.0 > 0.02 && truth_moved.1 > 2e-4,
                "{mode}: {truth_moved:?}"
            );
            // Measured parts: microns across, under 0.002 rad. Carried
            // along the faces: the contacts rolled without slipping, so the
            // rolling model kept it within 0.1 mm.
            assert!(angle < 2e-3, "{mode}: {angle}");
            assert!(across < 2e-5, "{mode}: {across}");
            assert!(along < 1e-4, "{mode}: {along}");
            assert!(residual < 1e-4, "{mode}: {residual}");
            let summary = tracker.summary();
            assert_eq!(summary.samples, 350);
            assert_eq!(summary.angle_rad.worst, angle);
            assert_eq!(summary.along_m.worst, along);
            assert!(summary.angle_rad.rms <= angle && summary.angle_rad.rms > 0.0);
            assert!(summary.position_m.worst >= summary.along_m.worst);
        }
    }

    #[test]
    fn error_summaries_are_rms_and_worst_and_never_nan() {
        let mut t = PoseErrorTracker::default();
        assert_eq!(t.summary(), PoseErrorSummary::default());
        for (angle, across, along) in [(0.03, 0.0003, -0.004), (-0.04, 0.0, 0.0)] {
            t.add(&PoseErrorSplit {
                angle_rad: angle,
                across_m: across,
                along_m: along,
            });
        }
        let s = t.summary();
        assert!((s.angle_rad.rms - 0.035355).abs() < 1e-5, "{s:?}");
        assert_eq!(s.angle_rad.worst, 0.04);
        assert!((s.position_m.worst - 0.0003f32.hypot(0.004)).abs() < 1e-9);
        t.add(&PoseErrorSplit {
            angle_rad: f32::NAN,
            across_m: 0.0,
            along_m: 0.0,
        });
        let s = t.summary();
        assert_eq!(s.angle_rad.worst, f32::INFINITY);
        assert_eq!(s.angle_rad.rms, f32::INFINITY);
    }

    #[test]
    fn sections_follow_the_bar_shape_and_a_polygon_is_refused() {
        assert_eq!(
            estimator_section(&BarShape::default()).unwrap(),
            Section::hexagon(0.04)
        );
        let polygon = BarShape::Polygon {
            vertices_m: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        };
        assert_eq!(estimator_section(&polygon).unwrap_err().field, "bar.shape");
        // The estimator's faces are the simulator's.
        let shape = BarShape::Rectangle {
            width_m: 0.03,
            height_m: 0.02,
        };
        let sim = crate::BarSection::new(&shape, "bar.shape").unwrap();
        let est = estimator_section(&shape).unwrap();
        for i in 0..4 {
            let (a, b) = (sim.face(i), est.face(i).unwrap());
            assert!((a.inward_normal[0] + b.outward.x).abs() < 1e-6);
            assert!((a.inward_normal[1] + b.outward.y).abs() < 1e-6);
            assert!((0.5 * a.length - b.half_length_m).abs() < 1e-6);
        }
    }
}
