//! Failure detection from ground truth, named as the paper names its
//! failures: the run stops cleanly at the first one.
//!
//! The paper's second failure (section 3): "translation of the bar so that
//! it collides with the finger at an inappropriate location, which can
//! force the object out of the grasp". [`FailureMode::Collision`] is that
//! meeting, seen two ways: the bar pushing on a finger's links 1 or 2, or a
//! fingertip pushing on the bar at a face it was never meant to touch. The
//! gait hands one pair of parallel faces from finger to finger for good
//! (twirl-servo's `gait` docs), so the faces the fingers hold at the start are the only
//! right places; a fingertip whose contact normal, in the bar's frame,
//! stays more than [`FailureLimits::wrong_face_deg`] from every one of them
//! (and their opposites) has met a corner or the next face. Measured in
//! planar mode (README, failure sweep): each run that ended with the bar
//! more than 15 mm off had first had the landing finger on the next face,
//! 46-54 degrees off, 0.7-0.8 s before; without this check those runs are
//! named "dropped", the consequence rather than the cause. The check is off
//! in [`FailureLimits::default`] (see its field) and on in the CLI.

use core::fmt;

use serde::{Deserialize, Serialize};

use nalgebra::Vector3;

use crate::bar_truth::BarTracker;
use crate::contact_truth::FingerContact;
use crate::scene::BarPose;

/// How a run failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureMode {
    /// Held by fewer than two fingers for longer than the grace time, or
    /// moved off beyond the hand's reach.
    Dropped,
    /// The bar's long axis tilted off the twirl axis past the threshold
    /// (3D).
    Yaw,
    /// The bar met a finger at the wrong place: on a link other than the
    /// fingertip, or on a face other than those first held (see the module
    /// docs).
    Collision,
    /// Two fingers pressed on each other (any link or fingertip of one on
    /// any of the other) past the threshold for longer than its grace.
    FingerCollision,
    /// No rotation progress for the set time.
    Jammed,
    /// Non-finite or runaway state.
    Diverged,
    /// The controller refused a set point outside a finger's reachable
    /// workspace (inverse kinematics within the joint limits) before it
    /// was commanded.
    Unreachable,
}

impl fmt::Display for FailureMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FailureMode::Dropped => "dropped",
            FailureMode::Yaw => "yaw",
            FailureMode::Collision => "collision",
            FailureMode::FingerCollision => "finger_collision",
            FailureMode::Jammed => "jammed",
            FailureMode::Diverged => "diverged",
            FailureMode::Unreachable => "unreachable",
        })
    }
}

/// A failure, when and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// Which failure.
    pub mode: FailureMode,
    /// Simulated time, s.
    pub time_s: f64,
    /// What was seen.
    pub detail: String,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} at {:.3} s: {}", self.mode, self.time_s, self.detail)
    }
}

/// A threshold for [`FailureLimits::wrong_face_deg`], degrees: a
/// hexagon's next face is 60 away, and a fingertip riding over a corner
/// passed through up to 35 for a few steps in planar runs that went on
/// fine.
pub const WRONG_FACE_DEG: f32 = 40.0;

/// Thresholds of [`FailureMonitor`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FailureLimits {
    /// How long fewer than two fingers may touch, s (a finger lands a
    /// little after another lifts).
    pub drop_grace_s: f64,
    /// Distance of the bar's centre from its start counted as dropped, m;
    /// 0 (the default): the hand's reach, the farthest the bar can go
    /// before a finger can no longer follow it
    /// ([`HandSetup::reach_slack_m`](crate::HandSetup::reach_slack_m)).
    /// The paper turns the bar about a contact, so its centre swings about
    /// the pinch width times the turn (20 mm for 60 degrees about a contact
    /// 20 mm away): a fixed distance short of the reach would name a held
    /// bar dropped.
    pub drop_distance_m: f32,
    /// Tilt of the long axis counted as yaw, degrees.
    pub yaw_deg: f32,
    /// Force on a finger's links 1 or 2, or of a fingertip on a wrong
    /// face, counted as collision, N.
    pub collision_force_n: f32,
    /// How far a fingertip's contact normal (bar frame) may stay from every
    /// face first held before it counts as a collision, degrees (0: never).
    /// [`WRONG_FACE_DEG`] suits the hexagon. Off by default, like the jam
    /// check, so that runs and tests judged before it existed are judged
    /// the same; the CLI and the planar failure sweep turn it on.
    pub wrong_face_deg: f32,
    /// How long a fingertip may push on a wrong face before it counts, s.
    pub wrong_face_grace_s: f64,
    /// Force between two fingers counted as a finger collision, N (0:
    /// never). Off by default like the jam check; the CLI turns it on at
    /// 0.05 N.
    pub finger_collision_n: f32,
    /// How long two fingers may press on each other past it, s.
    pub finger_collision_grace_s: f64,
    /// Time without rotation progress counted as jammed, s (0: never).
    pub jam_time_s: f64,
    /// Rotation that counts as progress within `jam_time_s`, degrees.
    pub jam_progress_deg: f32,
    /// Bar speed counted as diverged, m/s.
    pub diverged_speed_m_s: f32,
}

impl Default for FailureLimits {
    fn default() -> Self {
        Self {
            drop_grace_s: 0.1,
            drop_distance_m: 0.0,
            yaw_deg: 10.0,
            collision_force_n: 0.05,
            wrong_face_deg: 0.0,
            wrong_face_grace_s: 0.05,
            finger_collision_n: 0.0,
            finger_collision_grace_s: 0.02,
            jam_time_s: 0.0,
            jam_progress_deg: 2.0,
            diverged_speed_m_s: 5.0,
        }
    }
}

/// Watches a run for failures.
#[derive(Debug, Clone, PartialEq)]
pub struct FailureMonitor {
    /// Thresholds.
    pub limits: FailureLimits,
    few_contacts_since: Option<f64>,
    progress_mark: (f64, f64),
    /// Inward normals (bar frame) of the faces first held.
    held_normals: Vec<Vector3<f32>>,
    wrong_face_since: [Option<f64>; 3],
    fingers_touching_since: Option<f64>,
}

impl FailureMonitor {
    /// A monitor with `limits`.
    /// A monitor of `limits` for a hand that can follow the bar
    /// `reach_m` from its start (used where `drop_distance_m` is 0).
    pub fn new(limits: FailureLimits, reach_m: f32) -> Self {
        let drop_distance_m = if limits.drop_distance_m > 0.0 {
            limits.drop_distance_m
        } else {
            reach_m
        };
        Self {
            limits: FailureLimits {
                drop_distance_m,
                ..limits
            },
            few_contacts_since: None,
            progress_mark: (0.0, 0.0),
            held_normals: Vec::new(),
            wrong_face_since: [None; 3],
            fingers_touching_since: None,
        }
    }

    /// Checks the forces between the fingers (pairs 0-1, 0-2, 1-2, N) after
    /// a step: a [`FailureMode::FingerCollision`] once a pair has pressed
    /// past [`FailureLimits::finger_collision_n`] for longer than its grace.
    pub fn check_fingers(&mut self, time_s: f64, pair_forces_n: [f32; 3]) -> Option<Failure> {
        let l = &self.limits;
        if l.finger_collision_n <= 0.0 {
            return None;
        }
        const PAIRS: [(usize, usize); 3] = [(0, 1), (0, 2), (1, 2)];
        let worst = (0..3).max_by(|&a, &b| pair_forces_n[a].total_cmp(&pair_forces_n[b]))?;
        if pair_forces_n[worst] <= l.finger_collision_n {
            self.fingers_touching_since = None;
            return None;
        }
        let since = *self.fingers_touching_since.get_or_insert(time_s);
        (time_s - since > l.finger_collision_grace_s).then(|| {
            let (a, b) = PAIRS[worst];
            Failure {
                mode: FailureMode::FingerCollision,
                time_s,
                detail: format!(
                    "fingers {a} and {b} press on each other with {:.2} N",
                    pair_forces_n[worst]
                ),
            }
        })
    }

    /// Checks the state after a step; the first failure found, if any.
    pub fn check(
        &mut self,
        time_s: f64,
        pose: &BarPose,
        contacts: &[FingerContact; 3],
        tracker: &BarTracker,
    ) -> Option<Failure> {
        let l = &self.limits;
        let fail = |mode, detail: String| {
            Some(Failure {
                mode,
                time_s,
                detail,
            })
        };
        let finite = pose.position.iter().all(|v| v.is_finite())
            && pose.rotation.matrix().iter().all(|v| v.is_finite())
            && pose.linear_velocity.iter().all(|v| v.is_finite());
        if !finite {
            return fail(FailureMode::Diverged, "non-finite bar state".into());
        }
        let speed = pose.linear_velocity.norm();
        if speed > l.diverged_speed_m_s {
            return fail(FailureMode::Diverged, format!("bar speed {speed:.2} m/s"));
        }
        if let Some((f, c)) = contacts
            .iter()
            .enumerate()
            .find(|(_, c)| c.link_force > l.collision_force_n)
        {
            return fail(
                FailureMode::Collision,
                format!("bar against finger {f}'s links with {:.3} N", c.link_force),
            );
        }
        if let Some((f, off_deg, force)) = self.wrong_face(time_s, pose, contacts) {
            let moved = (pose.position - tracker.start()).norm();
            return fail(
                FailureMode::Collision,
                format!(
                    "finger {f} pushes {force:.2} N on the bar {off_deg:.0} degrees off the faces \
                     first held (a corner or the next face), the bar {:.1} mm from its start",
                    moved * 1e3
                ),
            );
        }
        let l = &self.limits;
        let tilt = tracker.max_tilt().to_degrees();
        if tilt > l.yaw_deg {
            return fail(
                FailureMode::Yaw,
                format!("long axis tilted {tilt:.1} degrees"),
            );
        }
        let moved = (pose.position - tracker.start()).norm();
        if moved > l.drop_distance_m {
            return fail(
                FailureMode::Dropped,
                format!("bar centre {:.1} mm from its start", moved * 1e3),
            );
        }
        let touching = contacts.iter().filter(|c| c.touching).count();
        if touching < 2 {
            let since = *self.few_contacts_since.get_or_insert(time_s);
            if time_s - since > l.drop_grace_s {
                return fail(
                    FailureMode::Dropped,
                    format!("held by {touching} finger(s) for {:.3} s", time_s - since),
                );
            }
        } else {
            self.few_contacts_since = None;
        }
        if l.jam_time_s > 0.0 {
            let rotation = tracker.rotation();
            if (rotation - self.progress_mark.1).abs() >= f64::from(l.jam_progress_deg.to_radians())
            {
                self.progress_mark = (time_s, rotation);
            } else if time_s - self.progress_mark.0 > l.jam_time_s {
                return fail(
                    FailureMode::Jammed,
                    format!(
                        "turned under {} degrees in {:.1} s",
                        l.jam_progress_deg, l.jam_time_s
                    ),
                );
            }
        }
        None
    }

    /// A fingertip pushing, for longer than the grace, on a face other than
    /// those held at the first check where two or more fingers touched:
    /// (finger, degrees off the nearest face held, its normal force in N).
    fn wrong_face(
        &mut self,
        time_s: f64,
        pose: &BarPose,
        contacts: &[FingerContact; 3],
    ) -> Option<(usize, f32, f32)> {
        let l = &self.limits;
        if l.wrong_face_deg <= 0.0 {
            return None;
        }
        let pushing = |c: &&FingerContact| c.touching && c.normal_force > l.collision_force_n;
        let in_bar = |c: &FingerContact| pose.rotation.inverse() * c.normal;
        if self.held_normals.is_empty() {
            if contacts.iter().filter(pushing).count() >= 2 {
                self.held_normals = contacts.iter().filter(pushing).map(in_bar).collect();
            }
            return None;
        }
        let cos_limit = l.wrong_face_deg.to_radians().cos();
        for (f, c) in contacts.iter().enumerate() {
            let normal = in_bar(c);
            let best = self
                .held_normals
                .iter()
                .map(|n| n.dot(&normal).abs())
                .fold(0.0, f32::max);
            if !pushing(&c) || best >= cos_limit {
                self.wrong_face_since[f] = None;
                continue;
            }
            let since = *self.wrong_face_since[f].get_or_insert(time_s);
            if time_s - since > l.wrong_face_grace_s {
                let off = best.clamp(0.0, 1.0).acos().to_degrees();
                return Some((f, off, c.normal_force));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    fn pose(position: Vector3<f32>, rotation: Rotation3<f32>) -> BarPose {
        BarPose {
            position,
            rotation,
            linear_velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
        }
    }

    fn touching(n: usize) -> [FingerContact; 3] {
        let mut c = [FingerContact::default(); 3];
        for k in c.iter_mut().take(n) {
            k.touching = true;
        }
        c
    }

    #[test]
    fn the_drop_distance_is_the_hands_reach_unless_set() {
        let start = pose(Vector3::zeros(), Rotation3::identity());
        let tracker = BarTracker::new(&start);
        let at = |x: f32| pose(Vector3::new(x, 0.0, 0.0), Rotation3::identity());
        // Derived (0): a bar 20 mm off is still within a 30 mm reach.
        let mut m = FailureMonitor::new(FailureLimits::default(), 0.03);
        assert_eq!(m.check(0.0, &at(0.02), &touching(3), &tracker), None);
        let f = m.check(0.0, &at(0.031), &touching(3), &tracker).unwrap();
        assert_eq!(f.mode, FailureMode::Dropped);
        // Set: it wins over the reach.
        let set = FailureLimits {
            drop_distance_m: 0.015,
            ..FailureLimits::default()
        };
        let mut m = FailureMonitor::new(set, 0.03);
        let f = m.check(0.0, &at(0.02), &touching(3), &tracker).unwrap();
        assert_eq!(f.mode, FailureMode::Dropped);
    }

    #[test]
    fn each_failure_is_named() {
        let still = pose(Vector3::zeros(), Rotation3::identity());
        let tracker = BarTracker::new(&still);
        let mut m = FailureMonitor::new(FailureLimits::default(), 0.015);
        assert_eq!(m.check(0.0, &still, &touching(3), &tracker), None);

        // Two fingers hold: fine; one finger for longer than the grace: dropped.
        assert_eq!(m.check(0.01, &still, &touching(2), &tracker), None);
        assert_eq!(m.check(0.02, &still, &touching(1), &tracker), None);
        let f = m.check(0.2, &still, &touching(1), &tracker).unwrap();
        assert_eq!(f.mode, FailureMode::Dropped);
        assert!(f.to_string().starts_with("dropped at 0.200 s"), "{f}");

        let mut m = FailureMonitor::new(FailureLimits::default(), 0.015);
        let far = pose(Vector3::new(0.02, 0.0, 0.0), Rotation3::identity());
        assert_eq!(
            m.check(0.0, &far, &touching(3), &tracker).unwrap().mode,
            FailureMode::Dropped
        );

        let tilted = pose(
            Vector3::zeros(),
            Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3),
        );
        let mut t = tracker.clone();
        t.update(&tilted);
        assert_eq!(
            m.check(0.0, &tilted, &touching(3), &t).unwrap().mode,
            FailureMode::Yaw
        );

        let mut c = touching(3);
        c[2].link_force = 0.2;
        assert_eq!(
            m.check(0.0, &still, &c, &tracker).unwrap().mode,
            FailureMode::Collision
        );

        let mut nan = still;
        nan.position.x = f32::NAN;
        assert_eq!(
            m.check(0.0, &nan, &touching(3), &tracker).unwrap().mode,
            FailureMode::Diverged
        );
        let mut fast = still;
        fast.linear_velocity.x = 10.0;
        assert_eq!(
            m.check(0.0, &fast, &touching(3), &tracker).unwrap().mode,
            FailureMode::Diverged
        );
    }

    /// The pinch of the hand's start: the thumb on the -y face pushing +y,
    /// fingers 1 and 2 on the +y face, all turned with the bar by `turn`.
    fn pinch(turn: &Rotation3<f32>) -> [FingerContact; 3] {
        let mut c = touching(3);
        for (k, n) in c.iter_mut().zip([1.0, -1.0, -1.0]) {
            k.normal = turn * Vector3::new(0.0, n, 0.0);
            k.normal_force = 1.0;
        }
        c
    }

    #[test]
    fn a_fingertip_on_a_face_not_first_held_is_a_collision_after_the_grace() {
        let turn = |deg: f32| Rotation3::from_axis_angle(&Vector3::z_axis(), deg.to_radians());
        let on = FailureLimits {
            wrong_face_deg: WRONG_FACE_DEG,
            ..FailureLimits::default()
        };
        let mut m = FailureMonitor::new(on, 0.015);
        let start = pose(Vector3::zeros(), Rotation3::identity());
        let tracker = BarTracker::new(&start);
        assert_eq!(m.check(0.0, &start, &pinch(&turn(0.0)), &tracker), None);
        // The bar turned 120 degrees with the fingers still on the faces
        // first held (in the bar's frame): fine; a corner's 30 degrees too.
        let turned = pose(Vector3::zeros(), turn(120.0));
        let mut c = pinch(&turn(120.0));
        c[1].normal = turn(150.0) * Vector3::new(0.0, -1.0, 0.0);
        for k in 0..100 {
            assert_eq!(m.check(0.01 * f64::from(k), &turned, &c, &tracker), None);
        }
        // Finger 1 on the next face (60 degrees on): within the grace it
        // may pass, beyond it is named, with how far the bar moved.
        c[1].normal = turn(180.0) * Vector3::new(0.0, -1.0, 0.0);
        assert_eq!(m.check(1.0, &turned, &c, &tracker), None);
        assert_eq!(m.check(1.04, &turned, &c, &tracker), None);
        let f = m.check(1.06, &turned, &c, &tracker).unwrap();
        assert_eq!(f.mode, FailureMode::Collision);
        assert!(f.detail.starts_with("finger 1 pushes 1.00 N"), "{f}");
        assert!(f.detail.contains("60 degrees off"), "{f}");
        // Off by default.
        let mut m = FailureMonitor::new(FailureLimits::default(), 0.015);
        m.check(0.0, &start, &pinch(&turn(0.0)), &tracker);
        assert_eq!(m.check(2.0, &turned, &c, &tracker), None);
        // A finger barely touching there is not pushing the bar.
        let mut m = FailureMonitor::new(on, 0.015);
        m.check(0.0, &start, &pinch(&turn(0.0)), &tracker);
        c[1].normal_force = 0.01;
        assert_eq!(m.check(1.0, &turned, &c, &tracker), None);
        assert_eq!(m.check(2.0, &turned, &c, &tracker), None);
    }

    #[test]
    fn jammed_only_when_enabled_and_stuck() {
        let still = pose(Vector3::zeros(), Rotation3::identity());
        let mut tracker = BarTracker::new(&still);
        let mut m = FailureMonitor::new(FailureLimits::default(), 0.015);
        assert_eq!(m.check(100.0, &still, &touching(3), &tracker), None);
        let mut m = FailureMonitor::new(
            FailureLimits {
                jam_time_s: 1.0,
                ..FailureLimits::default()
            },
            0.015,
        );
        // Turning steadily is progress.
        for k in 0..300 {
            let t = k as f64 * 0.01;
            let p = pose(
                Vector3::zeros(),
                Rotation3::from_axis_angle(&Vector3::z_axis(), 0.01 * k as f32),
            );
            tracker.update(&p);
            assert_eq!(m.check(t, &p, &touching(3), &tracker), None);
        }
        let p = pose(
            Vector3::zeros(),
            Rotation3::from_axis_angle(&Vector3::z_axis(), 2.99),
        );
        let f = (300..500)
            .find_map(|k| m.check(k as f64 * 0.01, &p, &touching(3), &tracker))
            .unwrap();
        assert_eq!(f.mode, FailureMode::Jammed);
        assert!(f.time_s > 3.9 && f.time_s < 4.1, "{}", f.time_s);
    }
}
