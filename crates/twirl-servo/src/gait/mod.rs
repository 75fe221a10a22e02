//! The twirling gait (Figures 2-4 and 3-3).
//!
//! A state machine that turns the controller's own senses (fingertips from
//! joint angles, their velocities, phase time) into one spherical set point
//! per finger each tick. Every operation is a spherical set point: an
//! origin (a fingertip, a world point, or the bar's centre estimated from
//! the fingertips), r_o, theta_o, phi_o, a bias force and gains. It never
//! reads the bar's pose; an object-pose estimate and tactile contact
//! locations are accepted in [`Senses`] for later (the first replaces the
//! centre estimate; the second is unused).
//!
//! # The default: the third planar spike (FACTS.md)
//!
//! Fingers keep one parallel pair of bar faces for good and hand them to
//! one another. In each regrasp (nominally 60 degrees of bar turn, three
//! regrasps a half turn, six a revolution) the roles are
//! H (brought around), P (the other finger on H's face) and Q (alone on the
//! opposite face); next regrasp H becomes P, Q becomes H, P becomes Q
//! ([`Roles::next`]). Defaults: H = 2, P = 1, Q = 0 (the thumb alone),
//! counter-clockwise turn.
//!
//! | phase | ends | H | P | Q |
//! |---|---|---|---|---|
//! | Lift | `lift_time_s` | about the centre estimate, `lift_distance_m` off its face, stiffness 200 | origin Q's fingertip, radial bias 1 N, sideways 800 | origin P's fingertip, radial bias 1 N, sideways 800 |
//! | Travel | `travel_time_s` | about the centre, theta swept against the turn (~147 deg) at the corners' radius plus clearance, to just outside its landing point | as Lift | as Lift |
//! | Land | H on Q's face line and still (after `land_min_time_s`), or `land_max_time_s` | origin across the bar from its landing point (`landing_offset_m` beside Q), radial bias 0.5 N, sideways 200 | as Lift | world position hold, 800 on all axes, radial bias 0.5 N |
//! | Sweep | the H-Q line at its nominal world angle, or `sweep_max_time_s` | about the anchor, theta swept forward, 0.5 N along its face normal | same, 1 N | same, 0.5 N |
//!
//! Why these numbers (measured in twirl-sim, planar stand-in fingers):
//! - Normal forces balance per face in Land as in Sweep (H + Q = P). With H
//!   pushing 1 N against P's 1 N, Q (a position hold) had nothing left to
//!   push and came off the bar; the bar was then dropped.
//! - The sweep turns every finger about the anchor, the start grasp's
//!   centre estimate, a fixed world point, not about the estimate of the
//!   moment: about a point computed from the fingertips themselves the
//!   grasp's translation is unrestrained, and the bar drifted 9 mm in one
//!   sweep. Each finger's place relative to the current estimate is kept,
//!   so a drift from the start is pulled back at 200 N/m.
//! - `landing_offset_m` (10.5 mm, with the simulator's pair spacing the
//!   same) must equal how far a sweep moves the lone finger's contact along
//!   its face relative to the pair's: the locked fingertips roll about
//!   5 mm each way in 60 degrees. Then the grasp at each regrasp's start
//!   repeats the first; 12 mm landed H on the face's corner.
//!
//! The centre estimate: midway between the pinched faces and, along them,
//! midway between the pair's midpoint and the lone finger (exact for the
//! nominal layout, the plain centroid is not: FACTS.md found it drifts).
//! While H is off the bar the estimate rides on the P-Q chord, turning with
//! it. The sweep's stop is the world-angle correction that kept the spike's
//! pattern fixed: the landing face's direction, read from the H-Q line (two
//! fingertips on one face), is compared with its nominal direction, the
//! start grasp's turned by 60 degrees a regrasp, so an over- or under-turn
//! is taken back in the next regrasp. No trigonometry runs per tick: sweeps
//! and stops use dot and cross products; angles are found at phase changes.
//!
//! # Mapping to the paper
//!
//! The paper's three operations (Figure 3-3) are the three roles:
//! H = "bringing a finger around to the other side of the object",
//! P = "applying a force directed towards the next lower number finger" (its
//! origin is Q's fingertip, positive radial bias), Q = "rolling about the
//! next higher number finger" (its origin is P's fingertip, r held, theta
//! the roll: zero by default, `travel_roll_rad` for the paper's extra
//! workspace roll). With the default roles, numbering fingers as the hand
//! does, Q = P - 1 and P = Q + 1 (mod 3), so "next lower" and "next higher"
//! hold literally, and as roles pass on each finger runs BringAround, then
//! ForceTowardNextLower, then RollAboutNextHigher, the paper's order.
//! FACTS.md's reading of the table agrees: in phase a, H = a, Q = a + 1,
//! P = a + 2.
//!
//! Section 2's fingers ([`StaticsLabels`], from [`Gait::statics`]):
//! - Lift and Travel: the two-finger case, P and Q pinching on parallel
//!   faces (two fingers hold only there below mu = tan 30).
//! - Land, default ([`FixedFinger::Q`], the spike): finger 2 (fixed) = Q,
//!   the position hold; finger 1 (pusher) = P, whose force is specified
//!   along the line toward Q with its sideways force a reaction; finger 3
//!   (disturbance) = H, on the fixed finger's side (the eq 12 case).
//! - Land, [`FixedFinger::P`] (the paper's reading): finger 1 = H (the
//!   regrabbing finger pushes toward P: "when finger one regrabs the object,
//!   the motion described by Figure 2-3 is obtained"), finger 2 = P,
//!   finger 3 = Q, a pure force (`land_disturbance_n` tangential).
//! - Sweep: all three servo about the centre and the bar turns by command,
//!   not by slip at a pusher: no section 2 label.
//!
//! Why the default departs from the paper's Figure 2-3 motion: turning the
//! bar by slip about the fixed finger did not stop by itself and, when
//! tuned to, failed by the second regrasp as the wrong finger slipped
//! (second spike); turning about a contact also carries the bar's centre
//! round, out of a real hand's workspace. A commanded sweep about the
//! centre with the world-angle stop turned 60.0 degrees a regrasp for 30 of
//! 30 regrasps, each fingertip inside its own sector.
//!
//! Which finger slips: this gait does not agree with the paper. In the
//! simulator's Land phase (the only three-finger phase with section 2's
//! labels) the bar turns a degree or two about the pusher P, and the one
//! that slides (0.3-1 mm) is the fixed finger Q, the position hold; the
//! pusher and the landing finger stay put. Eq 13, taken once all three
//! touch, mostly says the same from the measured forces: the pusher
//! sticks (`Finger1DoesNotSlip`), so there is no Figure 2-3 rotation to
//! predict. The 60 degrees come from the commanded sweep, not from slip at
//! a pusher. With [`FixedFinger::P`] (the paper's labels: H pushes toward
//! the fixed P) the simulator twirls as well (12 regrasps, planar and
//! 3D), and the bar again turns 1.2-1.5 degrees in Land, but no finger
//! slides more than 0.12 mm: the turn is rolling and compliance, not
//! slip (twirl's `tests/sim_claims.rs`).
//!
//! # Transitions
//!
//! At every phase change the commanded Cartesian target and bias force of
//! each finger whose operation changes move continuously over
//! `ramp_time_s`, even when the origin jumps to another finger (see
//! `transition.rs`: the previous command is re-expressed about the new
//! origin, then blended into the new one).
//!
//! ```
//! use nalgebra::Vector3;
//! use twirl_servo::gait::{Gait, GaitConfig, Phase, Senses};
//! // The default grasp: thumb alone on the -y face, fingers 1 and 2 on +y.
//! let tips = [
//!     Vector3::new(0.0, -0.025, 0.0),
//!     Vector3::new(-0.006, 0.025, 0.0),
//!     Vector3::new(0.006, 0.025, 0.0),
//! ];
//! let senses = Senses::from_fingertips(tips, [Vector3::zeros(); 3]);
//! let mut gait = Gait::new(GaitConfig::default(), &senses).unwrap();
//! let setpoints = gait.update(0.001, &senses).unwrap();
//! assert_eq!(gait.status().phase, Phase::Lift);
//! // P (finger 1) pushes toward Q (the thumb) with 1 N.
//! assert_eq!(setpoints[1].origin, twirl_servo::force_servo::Origin::Fingertip(0));
//! ```

mod config;
mod error;
mod machine;
mod plan;
mod plane;
mod roles;
mod senses;
mod transition;

pub use config::{GaitConfig, TwirlDirection};
pub use error::GaitError;
pub use machine::{Gait, GaitStatus, SweepEnd};
pub use roles::{FixedFinger, Operation, Phase, Role, Roles, StaticsLabels};
pub use senses::Senses;

#[cfg(test)]
mod tests;
