//! The twirling gaits (Figures 2-4 and 3-3).
//!
//! State machines that turn the controller's own senses (fingertips from
//! joint angles, their velocities, each fingertip's turn, phase time) into
//! one spherical set point per finger each tick (eqs 14-19). They never
//! read the bar's pose. An object-pose estimate is accepted in [`Senses`]
//! (unused by the paper gait); tactile contact locations are too, and the
//! paper gait can end its landings on them (`PaperConfig::land_on_touch`,
//! off by default: measured in the README's tactile section).
//!
//! Both gaits keep one parallel pair of bar faces for good and hand it
//! from finger to finger. In each regrasp (60 degrees of bar turn, three a
//! half turn, six a revolution) the roles are H (brought around), P (the
//! other finger on H's face) and Q (alone on the opposite face); next
//! regrasp H becomes P, Q becomes H, P becomes Q ([`Roles::next`]).
//! Defaults: H = 2, P = 1, Q = 0 (the thumb alone), counter-clockwise.
//! Sixty degrees a regrasp follows from that role cycle, whatever the bar:
//! the face pair is back at its world angle, its faces swapped, after half
//! a turn, and the three roles are back after three regrasps, so each
//! turns 180 / 3 degrees (the 60 x 40 mm rectangle too:
//! `tests/sim_paper.rs`).
//!
//! # The paper gait ([`PaperGait`], the default)
//!
//! Only Figure 3-3's three operations, one per finger at a time:
//!
//! | phase | ends | H | P (the pivot) | Q (the roller) |
//! |---|---|---|---|---|
//! | Lift | `lift_time_s` | off its face, about the centre estimate | pinch toward Q (origin on Q) | pinch toward P (origin on P) |
//! | Roll | `roll_time_s` | brought around: out past the corners, round the bar against the twirl, in to just outside its landing point | carries its fingertip round the centre estimate by the commanded roll | rolls about P: its origin rides on P's fingertip, theta swept by the roll |
//! | Land | H on Q's face and still, or `land_max_time_s` | comes down `landing_offset_m` behind P's foot, its push toward P ramped in | as Roll | as Roll |
//! | Slip | the bar's turn rate about P below `slip_stop_rate_rad_per_s` | section 2's finger 1: F1r toward P | finger 2: a stiff world hold | finger 3: F3 (radial and about P) |
//!
//! The roll is "rolling about the next higher number finger" (Q about P,
//! Figure 2-4's roll about finger 3): while exactly two fingers hold, Q's
//! spherical origin rides on P's fingertip, as section 3 says an origin can
//! ("attached to a moving finger"), and its theta is swept. The roll is
//! commanded to the regrasp angle less the slip the design expects, less
//! how far the face pair is ahead of its nominal world angle (measured
//! exactly from H and P on one face), so an over- or under-turn is taken
//! back next regrasp. The slip is Figure 2-3's motion: when H regrabs, it
//! pushes toward P ("when finger one regrabs the object, the motion
//! described by Figure 2-3 is obtained"), Q's F3 turns the bar about P and
//! H slides along its face until the turn stops by itself. The statics
//! labels are section 2's: pusher H, fixed P, disturbance Q
//! ([`PaperGait::statics`]). The slip's load is chosen with twirl-core's
//! statics when H lands ([`LandedGrasp`], `disturbance_from_statics`):
//! F1r and F3r are the configured ones, and F3theta is the one whose eq 13
//! turn (the rounded Figure 2-3 model, on the grasp the joint sensors show,
//! with the nominal mu) is the expected slip, as long as only the pusher's
//! force leaves its cone (more would make P or Q slip, which the model
//! refuses) and H's predicted slide leaves `slip_clearance_m` before Q.
//!
//! Design decisions the paper leaves open, and why:
//! - Where the bar turns. Rolling about P's fingertip carries the bar's
//!   centre round by about the pinch width times the roll (20 mm a
//!   regrasp here), out of a real hand's workspace. P therefore carries
//!   its fingertip round the centre estimate (`recentre`, 1 by default),
//!   so the bar turns in place; Q still rolls about P. At `recentre = 0`
//!   P stands still and the bar turns about it.
//! - Where each regrasp leaves the bar. From the lift to the landing P
//!   holds a world point (`pivot_world_hold`: stiff across and along its face,
//!   the pinch a bias into it). Held only by its direction from Q (its
//!   origin on Q's fingertip, as Q's is on P's), the pair's place was left
//!   to the holds' give: the roll ended 1.5-2.7 mm off its aim and the
//!   landing pushed the bar 2.5 mm more. The slip then turns the bar
//!   about P, which moves its centre by design (about 3 mm at 6 degrees
//!   here), and it does so alike in every regrasp's own frame (face A's
//!   normal, `forward_b`), the roles and the face pair turning with the
//!   bar. So each roll aims the centre estimate at the start less that
//!   displacement, learnt from the regrasps before in their own frames
//!   (`home_learning`; the first regrasp aims at the start), and closes a
//!   loop on the estimate through the roll (`centre_gain_per_s`:
//!   P's target moves by the integral of the estimate's error from its
//!   planned place; a translation, the turn is Q's). Every regrasp then
//!   ends near where the bar began: measured over 30 regrasps, planar
//!   and 3D, with 0.2 mm of placement error (README, "What moves the
//!   bar"), each revolution moves the centre under 0.5 mm, the first
//!   included, where without the aim the regrasps ended at three places
//!   4-6 mm round the start. The stiffer hold also keeps the slip when
//!   the pusher's friction is above the nominal mu (README, "Robustness
//!   of the paper gait").
//! - The contacts must creep. At the slip's end the pusher and Q share a
//!   face; next regrasp Q lifts (it is H) and the pusher is P, and the old
//!   P is the new Q, behind the pusher's foot by where the pusher stopped.
//!   For the next slip Q must again sit ahead of the next pusher by a
//!   fingertip diameter: each regrasp Q's contact has to move along its face,
//!   relative to P's foot, by more than 2 r_f. A rolling contact moves by
//!   r_f times the bar's turn relative to the fingertip's, so over a 55
//!   degree roll Q and P between them turn about 120 degrees against the
//!   bar, whatever r_f is. Each finger's distal link therefore lands leaned
//!   `landing_tilt_rad` toward behind and leaves, as a roller, leaned as far
//!   ahead; the hand starts in that pattern (twirl-sim's `paper_leans` and
//!   `paper_contacts`). Q's share is set each regrasp from where the
//!   fingertips show it starts (`roller_end_ahead_m`), and P's from where
//!   the carried centre estimate puts it (`pivot_offset_m`).
//! - The roller's reach bounds the pattern. Q's turn against the bar is
//!   bounded (`roller_follow_min`: its distal link must stay off the
//!   face), so each roll creeps Q at most about r_f x roll x 2.3 along
//!   its face. A Q held short of its end leaves the next pusher less
//!   room, the slip stops short and the next Q has farther to go: at the
//!   bound the slips fade regrasp by regrasp until the roll makes the
//!   whole turn. So Q's end comes nearer P with smaller fingertips
//!   ([`PaperConfig::roller_end_ahead_for`]: 2.1 mm at 5 mm, 1.1 at 4.5);
//!   at 2.4 mm the slips faded at r_f 4 and 4.5 mm and on rapier2d, and
//!   at 1.8 mm (5 mm) the pusher had too little room.
//! - The bar's turn is estimated from the P-Q chord with both contacts
//!   rolling by the fingertips' own turns (joint angles); the place along
//!   the faces, which no fingertip observes, is carried by dead reckoning
//!   from one regrasp to the next.
//!
//! - How far the slip turns the bar. The room on the landing face between
//!   where H lands and Q caps H's slide (eq 13: about 0.8 mm a degree at
//!   r_f 5 mm on the 40 mm hexagon's 23 mm faces), and with it the slip.
//!   The design plans 6 degrees (`expected_slip_rad`): H lands 14 mm
//!   behind P's foot (`landing_offset_m`; 9 mm plus r_f below 5 mm,
//!   [`PaperConfig::landing_offset_for`]), the slip's predicted end leaves
//!   0.5 mm before Q (`slip_clearance_m`), and the pattern holds P 3.65 mm
//!   behind the faces' middle (`pivot_offset_m`, where the hand starts).
//!   The simulated bar turns 5.9-6.9 degrees from the pusher's first
//!   contact (5.8-6.3 with the bar free in 3D), within max(1 degree, 30 %)
//!   of eq 13's prediction in every regrasp (README, "What moves the
//!   bar"). The earlier design, 12.3 mm and 1.5 mm for 5 degrees, turned
//!   3.0-3.9. Above the nominal mu (0.55 and more) the pusher stops
//!   slipping after a few regrasps and the roll makes up the turn (README,
//!   "What moves the bar", and "Robustness of the paper gait"). Where the
//!   hand starts matters because the pattern keeps P's place: starting P and Q 4.5 mm from
//!   the middle (the place the earlier rule, half of the landing offset
//!   less 5 mm, gave for 14 mm) every third slip stopped at 4.8 degrees
//!   (measured with the pivot's earlier hold).
//!
//! What moves the bar, measured in twirl-sim (planar, 40 mm hexagon, r_f
//! 5 mm, mu 0.5; README, "What moves the bar"): about 89 % of each
//! regrasp's turn comes from the roll, 5.9-6.9 degrees from the slip (the
//! pusher sliding, in every regrasp), under a degree from the landing and
//! the turn before the pusher touches.
//!
//! # The sweep gait ([`Gait`], the comparison)
//!
//! Not the paper's strategy: after the same bring-around, all three
//! fingers turn the bar about a fixed world point with every contact
//! sticking, stopped at the face pair's nominal world angle. It runs on
//! every layout (the Stanford/JPL finger has no spare joint for the paper
//! gait's leans).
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
//!   centre estimate, a fixed world point: about a point computed from the
//!   fingertips themselves the grasp's translation is unrestrained, and the
//!   bar drifted 9 mm in one sweep.
//! - `landing_offset_m` (10.5 mm, with the simulator's pair spacing the
//!   same) must equal how far a sweep moves the lone finger's contact along
//!   its face relative to the pair's: the locked fingertips roll about
//!   5 mm each way in 60 degrees. 12 mm landed H on the face's corner.
//!
//! # The sweep gait's mapping to the paper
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
//! Read as a table of phases, Figure 3-3 gives the same: in phase a,
//! H = a, Q = a + 1, P = a + 2.
//!
//! Section 2's fingers ([`StaticsLabels`], from [`Gait::statics`]):
//! - Lift and Travel: the two-finger case, P and Q pinching on parallel
//!   faces (two fingers hold only there below mu = tan 30).
//! - Land, default ([`FixedFinger::Q`]): finger 2 (fixed) = Q,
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
//! Which finger slips: the sweep gait does not agree with the paper. In the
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
//!
//! The paper gait from its pattern's first grasp: the roller (the thumb)
//! rides on the pivot (finger 1) from the first tick, and once the lift is
//! over the roll begins.
//!
//! ```
//! use nalgebra::Vector3;
//! use twirl_servo::force_servo::Origin;
//! use twirl_servo::gait::{PaperConfig, PaperGait, Phase, Senses};
//! let tips = [
//!     Vector3::new(0.0037, -0.025, 0.0),
//!     Vector3::new(-0.0037, 0.025, 0.0),
//!     Vector3::new(0.0073, 0.025, 0.0),
//! ];
//! let senses = Senses::from_fingertips(tips, [Vector3::zeros(); 3]);
//! let mut gait = PaperGait::new(PaperConfig::default(), &senses).unwrap();
//! let setpoints = gait.update(0.001, &senses).unwrap();
//! assert_eq!(setpoints[0].origin, Origin::Fingertip(1));
//! for _ in 0..100 {
//!     gait.update(0.001, &senses).unwrap();
//! }
//! assert_eq!(gait.phase(), Phase::Roll);
//! ```
//!
//! # Reach
//! Either gait's set points can be checked against the fingers' reachable
//! workspace before they are commanded ([`Workspace::check`]: inverse
//! kinematics within the joint limits); the simulator's controller does so
//! every tick and stops a run whose gait asks for a place no posture
//! reaches.

mod config;
mod error;
mod machine;
mod paper;
mod paper_config;
mod plan;
mod plane;
mod reach;
mod roles;
mod senses;
mod slip_plan;
mod transition;

pub use config::{GaitConfig, TwirlDirection};
pub use error::GaitError;
pub use machine::{Gait, GaitStatus, SweepEnd};
pub use paper::{PaperGait, PaperStatus};
pub use paper_config::PaperConfig;
pub use reach::{Reach, Workspace};
pub use roles::{FixedFinger, Operation, Phase, Role, Roles, StaticsLabels};
pub use senses::Senses;
pub use slip_plan::{LandedGrasp, PredictedSlip};

#[cfg(test)]
mod paper_tests;
#[cfg(test)]
mod tests;
