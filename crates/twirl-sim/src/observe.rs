//! Read-only views of a run for loggers and viewers: where each finger's links and
//! fingertip stand in the world, and what the controller last commanded. Ground truth,
//! never for the controller.

use nalgebra::{Point3, Vector3};
use twirl_servo::force_servo::HandOutput;

use crate::scene::{LINK_RADIUS_M, Scene};
use crate::twirl_controller::TwirlController;

/// A capsule in the world: its axis from `start_m` to `end_m` and its radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapsulePose {
    /// One end of the axis, world, m.
    pub start_m: Vector3<f32>,
    /// The other end, world, m.
    pub end_m: Vector3<f32>,
    /// Radius, m.
    pub radius_m: f32,
}

/// One finger's body as it stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerShape {
    /// Links 1, 2, 3, each from its joint to the next joint (the distal link to the nominal
    /// fingertip point).
    pub links: [CapsulePose; 3],
    /// The fingertip cylinder that touches the bar (the planar layout's line capsule along
    /// the bar; the Stanford/JPL distal link itself).
    pub fingertip: CapsulePose,
}

impl Scene {
    /// Finger `f`'s links and fingertip in the world, `None` for a finger the hand lacks.
    pub fn finger_shape(&self, f: usize) -> Option<FingerShape> {
        let geometry = self.setup.geometry.fingers.get(f)?;
        let mut links = [CapsulePose {
            start_m: Vector3::zeros(),
            end_m: Vector3::zeros(),
            radius_m: LINK_RADIUS_M,
        }; 3];
        for (j, link) in links.iter_mut().enumerate() {
            let pose = self.engine.link_pose(f, j)?;
            link.start_m = pose.translation.vector;
            link.end_m = (pose * Point3::from(geometry.joints[j].link)).coords;
            if j == 2 {
                link.radius_m = geometry.fingertip_radius;
            }
        }
        let (start_m, end_m, radius_m) = self.engine.fingertip_segment(f)?;
        let fingertip = CapsulePose {
            start_m,
            end_m,
            radius_m,
        };
        Some(FingerShape { links, fingertip })
    }
}

impl TwirlController {
    /// What the force servo commanded at the last tick (each finger's Cartesian force, its
    /// spherical components and torques), `None` before the first tick.
    pub fn last_output(&self) -> Option<&HandOutput> {
        self.last_output.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_chain_from_the_base_to_the_fingertip_touching_the_bar() {
        for (mode, config) in crate::config::test_scenes() {
            let scene = Scene::new(&config).unwrap();
            for f in 0..3 {
                let s = scene.finger_shape(f).unwrap();
                // Each link starts where the previous ends.
                for j in 1..3 {
                    assert!((s.links[j].start_m - s.links[j - 1].end_m).norm() < 1e-5);
                }
                assert!(
                    (s.links[2].end_m - scene.tip_position(f)).norm() < 1e-5,
                    "{mode} {f}"
                );
                // The fingertip lies against the bar at its first contact: its axis is one
                // fingertip radius from the contact point.
                let contact = scene.setup().contacts[f];
                let (a, b) = (s.fingertip.start_m, s.fingertip.end_m);
                let t = ((contact - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
                let distance = (a + (b - a) * t - contact).norm();
                assert!(
                    (distance - s.fingertip.radius_m).abs() < 1e-3,
                    "{mode} finger {f}: axis {distance} m from the contact"
                );
            }
            assert_eq!(scene.finger_shape(3), None);
        }
    }
}
