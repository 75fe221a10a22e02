//! The twirling gait's state machine.

use core::f32::consts::TAU;

use nalgebra::Vector3;
use twirl_core::angle::wrap_angle;
use twirl_core::spherical::cartesian_to_spherical;
use twirl_core::trig::sin_cos;

use super::config::GaitConfig;
use super::error::GaitError;
use super::plan::{
    Load, Plan, PlanOrigin, Profile, coords_of, finger_setpoint, hold_point, world_hold,
};
use super::plane::{Plane, Turn};
use super::roles::{FixedFinger, Operation, Phase, Roles, StaticsLabels};
use super::senses::Senses;
use super::transition::Blend;
use crate::force_servo::{FingerSetpoint, Origin};

/// How the last sweep ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepEnd {
    /// The H-Q line reached its nominal world angle (the sensed stop).
    Sensed,
    /// `sweep_max_time_s` ran out first.
    Timeout,
}

/// Where the gait is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitStatus {
    /// Regrasps begun before this one (0 for the first).
    pub regrasp: u32,
    /// The phase of this regrasp.
    pub phase: Phase,
    /// Time in this phase, s.
    pub phase_time_s: f32,
    /// This regrasp's roles.
    pub roles: Roles,
    /// Each finger's operation (Figure 3-3).
    pub operations: [Operation; 3],
    /// The phase in section 2's terms.
    pub statics: StaticsLabels,
    /// The estimate of the bar's centre the set points used, world, m.
    pub centre_estimate: Vector3<f32>,
    /// How the previous sweep ended (`None` before the first).
    pub last_sweep: Option<SweepEnd>,
}

/// The face geometry the gait tracks from fingertips alone.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Estimate {
    centre: Vector3<f32>,
    /// The landing face's outward normal, now (unit, in the plane).
    normal: Vector3<f32>,
}

/// The twirling gait: from the controller's senses each tick, three
/// spherical set points for the force servo. See the module docs for the
/// table it runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gait {
    config: GaitConfig,
    plane: Plane,
    regrasp_turn: Turn,
    roles: Roles,
    regrasp: u32,
    phase: Phase,
    phase_time: f32,
    plans: [Plan; 3],
    plan_time: [f32; 3],
    blends: [Option<Blend>; 3],
    last: Option<[FingerSetpoint; 3]>,
    /// At the regrasp's start: the landing face's outward normal, the unit
    /// P-to-Q chord, and the centre relative to the P-Q midpoint.
    start_normal: Vector3<f32>,
    start_chord: Vector3<f32>,
    centre_offset: Vector3<f32>,
    /// The landing face's nominal outward normal at this regrasp's end: the
    /// sweep's stop.
    nominal_normal: Vector3<f32>,
    centre: Vector3<f32>,
    /// The centre estimate of the start grasp: the sweep turns the bar
    /// about this fixed world point, so the pattern stays put in the world.
    anchor: Vector3<f32>,
    last_sweep: Option<SweepEnd>,
}

impl Gait {
    /// A gait starting its first regrasp from the grasp the senses show:
    /// `first_roles.h` and `.p` on one face, `.q` on the opposite one. The
    /// nominal world angle of every later regrasp is fixed from this grasp.
    pub fn new(config: GaitConfig, senses: &Senses) -> Result<Self, GaitError> {
        config.validate()?;
        senses.validate()?;
        let plane = Plane::of(&config.orientation);
        let (s, c) = sin_cos(config.regrasp_angle_rad * config.direction.sign());
        let idle = Plan {
            origin: PlanOrigin::Centre,
            r: Profile::Const(0.0),
            theta: Profile::Const(0.0),
            phi: Profile::Const(0.0),
            load: Load {
                bias: Vector3::zeros(),
                stiffness: Vector3::zeros(),
                damping: 0.0,
            },
        };
        let mut gait = Self {
            config,
            plane,
            regrasp_turn: Turn { cos: c, sin: s },
            roles: config.first_roles,
            regrasp: 0,
            phase: Phase::Lift,
            phase_time: 0.0,
            plans: [idle; 3],
            plan_time: [0.0; 3],
            blends: [None; 3],
            last: None,
            start_normal: Vector3::zeros(),
            start_chord: Vector3::zeros(),
            centre_offset: Vector3::zeros(),
            nominal_normal: Vector3::zeros(),
            centre: Vector3::zeros(),
            anchor: Vector3::zeros(),
            last_sweep: None,
        };
        gait.begin_regrasp(senses)?;
        gait.anchor = gait.centre;
        gait.nominal_normal = gait.plane.rotate(&gait.start_normal, gait.regrasp_turn);
        Ok(gait)
    }

    /// The configuration.
    pub fn config(&self) -> &GaitConfig {
        &self.config
    }

    /// Where the gait is.
    pub fn status(&self) -> GaitStatus {
        GaitStatus {
            regrasp: self.regrasp,
            phase: self.phase,
            phase_time_s: self.phase_time,
            roles: self.roles,
            operations: self.operations(),
            statics: self.statics(),
            centre_estimate: self.centre,
            last_sweep: self.last_sweep,
        }
    }

    /// Each finger's operation in this regrasp (by its role).
    pub fn operations(&self) -> [Operation; 3] {
        [0, 1, 2].map(|f| {
            self.roles
                .role_of(f)
                .map_or(Operation::BringAround, |r| r.operation())
        })
    }

    /// This phase's fingers in section 2's terms (see the module docs).
    pub fn statics(&self) -> StaticsLabels {
        let Roles { h, p, q } = self.roles;
        match (self.phase, self.config.fixed_finger) {
            (Phase::Lift | Phase::Travel | Phase::Roll, _) => StaticsLabels::Pinch {
                fingers: [p, q],
                free: h,
            },
            (Phase::Land, FixedFinger::Q) => StaticsLabels::ThreeFinger {
                pusher: p,
                fixed: q,
                disturbance: h,
            },
            (Phase::Land, FixedFinger::P) => StaticsLabels::ThreeFinger {
                pusher: h,
                fixed: p,
                disturbance: q,
            },
            (Phase::Sweep | Phase::Slip, _) => StaticsLabels::CommandedRotation,
        }
    }

    /// One gait tick, `dt_s` after the last: advance the phase on time and
    /// on the senses, and return each finger's set point.
    ///
    /// # Errors
    /// A non-finite or negative `dt_s` or sense, fingertips where a needed
    /// direction is undefined, or a set point the servo would refuse (a
    /// huge step or jolt overflowing f32). A tick that fails leaves the
    /// gait as it was before the call.
    pub fn update(&mut self, dt_s: f32, senses: &Senses) -> Result<[FingerSetpoint; 3], GaitError> {
        // Worked on a copy: a phase change can fail half way (new roles,
        // old plans), and the next tick must not run from that.
        let mut next = *self;
        let out = next.tick(dt_s, senses)?;
        *self = next;
        Ok(out)
    }

    fn tick(&mut self, dt_s: f32, senses: &Senses) -> Result<[FingerSetpoint; 3], GaitError> {
        senses.validate_tick(dt_s)?;
        self.phase_time += dt_s;
        for t in &mut self.plan_time {
            *t += dt_s;
        }
        for blend in self.blends.iter_mut().flatten() {
            blend.elapsed += dt_s;
        }
        let mut estimate = self.estimate(senses)?;
        self.centre = estimate.centre;
        if self.advance(senses, &estimate)? {
            estimate = self.estimate(senses)?;
            self.centre = estimate.centre;
        }
        let ramp = self.config.ramp_time_s;
        let orientation = self.config.orientation;
        let out = [0, 1, 2].map(|f| {
            let plan = &self.plans[f];
            let mut spherical = plan.spherical(self.plan_time[f]);
            if let Some(blend) = &self.blends[f] {
                spherical = blend.mix(&spherical, ramp);
            }
            finger_setpoint(
                plan.origin.servo_origin(&estimate.centre),
                spherical,
                &orientation,
            )
        });
        for (finger, setpoint) in out.iter().enumerate() {
            setpoint
                .spherical
                .validate()
                .map_err(|source| GaitError::SetPoint { finger, source })?;
        }
        for blend in &mut self.blends {
            if blend.is_some_and(|b| b.done(ramp)) {
                *blend = None;
            }
        }
        self.last = Some(out);
        Ok(out)
    }

    /// Moves to the next phase when this one is over; true if it did.
    fn advance(&mut self, senses: &Senses, estimate: &Estimate) -> Result<bool, GaitError> {
        let c = self.config;
        let Roles { h, q, .. } = self.roles;
        let x = &senses.fingertips;
        match self.phase {
            Phase::Lift if self.phase_time >= c.lift_time_s => {
                self.start_travel(senses, estimate)?
            }
            Phase::Travel if self.phase_time >= c.travel_time_s => {
                self.start_land(senses, estimate)?
            }
            Phase::Land => {
                let touching = self
                    .plane
                    .project(&(x[h] - x[q]))
                    .dot(&estimate.normal)
                    .abs()
                    <= c.contact_tolerance_m
                    && senses.fingertip_velocities[h].norm() <= c.settle_speed_m_per_s;
                let settled = self.phase_time >= c.land_min_time_s && touching;
                if !(settled || self.phase_time >= c.land_max_time_s) {
                    return Ok(false);
                }
                self.start_sweep(senses)?;
            }
            Phase::Sweep => {
                let end = if self.sweep_reached(senses)? {
                    SweepEnd::Sensed
                } else if self.phase_time >= c.sweep_max_time_s {
                    SweepEnd::Timeout
                } else {
                    return Ok(false);
                };
                self.last_sweep = Some(end);
                self.regrasp = self.regrasp.saturating_add(1);
                self.roles = self.roles.next();
                // The next landing face is the opposite one, a regrasp further on.
                self.nominal_normal = -self.plane.rotate(&self.nominal_normal, self.regrasp_turn);
                self.begin_regrasp(senses)?;
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The centre estimate and the landing face's normal from fingertips
    /// (the object estimate's centre instead, when given).
    fn estimate(&self, senses: &Senses) -> Result<Estimate, GaitError> {
        let Roles { h, p, q } = self.roles;
        let x = &senses.fingertips;
        let mut e = match self.phase {
            Phase::Lift | Phase::Travel | Phase::Land | Phase::Roll => {
                // H is off the bar: P and Q alone, one on each face. The
                // chord between them turns with the bar.
                let chord = self.plane.direction(&(x[q] - x[p]), "P-Q chord")?;
                let turn = self.plane.turn_between(&self.start_chord, &chord);
                Estimate {
                    centre: (x[p] + x[q]) * 0.5 + self.plane.rotate(&self.centre_offset, turn),
                    normal: self.plane.rotate(&self.start_normal, turn),
                }
            }
            Phase::Sweep | Phase::Slip => {
                // H and Q share the landing face, P is alone on the other.
                let normal = self.face_normal(&x[h], &x[q], &x[p])?;
                Estimate {
                    centre: ((x[h] + x[q]) * 0.5 + x[p]) * 0.5,
                    normal,
                }
            }
        };
        if let Some(object) = &senses.object {
            e.centre = object.pose.translation.vector;
        }
        Ok(e)
    }

    /// The outward normal of the face through fingertips `a` and `b`, on
    /// the side away from `other` (on the opposite face).
    fn face_normal(
        &self,
        a: &Vector3<f32>,
        b: &Vector3<f32>,
        other: &Vector3<f32>,
    ) -> Result<Vector3<f32>, GaitError> {
        let along = self
            .plane
            .direction(&(b - a), "chord of two fingertips on one face")?;
        let n = self.plane.perpendicular(&along);
        Ok(if (a - other).dot(&n) < 0.0 { -n } else { n })
    }

    /// Where H lands: beside Q, `landing_offset_m` along the face toward
    /// the bar's turn (H arrives from that side, travelling against it).
    fn landing_point(&self, senses: &Senses, estimate: &Estimate) -> Vector3<f32> {
        let c = &self.config;
        let forward = self.plane.perpendicular(&estimate.normal) * c.direction.sign();
        senses.fingertips[self.roles.q] + forward * c.landing_offset_m
    }

    /// A regrasp's first phase, Lift: H lifts off about the centre, P and
    /// Q pinch toward each other.
    fn begin_regrasp(&mut self, senses: &Senses) -> Result<(), GaitError> {
        let c = self.config;
        let Roles { h, p, q } = self.roles;
        let x = senses.fingertips;
        self.start_normal = self.face_normal(&x[p], &x[h], &x[q]).map(|n| -n)?;
        self.start_chord = self.plane.direction(&(x[q] - x[p]), "P-Q chord")?;
        let centre = ((x[h] + x[p]) * 0.5 + x[q]) * 0.5;
        self.centre_offset = centre - (x[p] + x[q]) * 0.5;
        self.centre = senses.object.map_or(centre, |o| o.pose.translation.vector);
        self.phase = Phase::Lift;
        self.phase_time = 0.0;
        let o = &c.orientation;
        let lift = x[h] - self.start_normal * c.lift_distance_m;
        let free = self.load(Vector3::zeros(), self.move_gains());
        let h_plan = hold_point(PlanOrigin::Centre, &self.centre, &lift, o, free)?;
        let pinch = self.load(
            Vector3::new(c.pinch_force_n, 0.0, 0.0),
            Vector3::new(0.0, c.hold_stiffness_n_per_m, c.hold_stiffness_n_per_m),
        );
        let roll = c.travel_roll_rad * c.direction.sign();
        let duration = c.lift_time_s + c.travel_time_s;
        let pinch_plan = |from: usize, to: usize| -> Result<Plan, GaitError> {
            let mut plan = hold_point(PlanOrigin::Finger(to), &x[to], &x[from], o, pinch)?;
            if roll != 0.0 {
                let theta = plan.theta.at(0.0);
                plan.theta = Profile::Ramp {
                    from: theta,
                    to: theta + roll,
                    duration,
                };
            }
            Ok(plan)
        };
        let (p_plan, q_plan) = (pinch_plan(p, q)?, pinch_plan(q, p)?);
        self.replan(h, h_plan, senses);
        self.replan(p, p_plan, senses);
        self.replan(q, q_plan, senses);
        Ok(())
    }

    /// Travel: H swings round the centre at clearance, against the turn, to
    /// just outside its landing point.
    fn start_travel(&mut self, senses: &Senses, estimate: &Estimate) -> Result<(), GaitError> {
        let c = self.config;
        let h = self.roles.h;
        let lift = self.plans[h];
        let t = self.plan_time[h];
        let (r0, theta0, phi0) = (lift.r.at(t), lift.theta.at(t), lift.phi.at(t));
        let approach =
            self.landing_point(senses, estimate) + estimate.normal * c.approach_clearance_m;
        let end = coords_of(
            &approach,
            &estimate.centre,
            &c.orientation,
            "approach on the centre",
        )?;
        let sign = c.direction.sign();
        let mut sweep = wrap_angle(end.theta() - theta0);
        if sweep * sign > 0.0 {
            sweep -= TAU * sign;
        }
        let d = c.travel_time_s;
        let plan = Plan {
            origin: PlanOrigin::Centre,
            r: Profile::Bump {
                from: r0,
                to: end.r(),
                peak: c.travel_radius_m(),
                rise: c.travel_rise_fraction,
                duration: d,
            },
            theta: Profile::Ramp {
                from: theta0,
                to: theta0 + sweep,
                duration: d,
            },
            phi: Profile::Ramp {
                from: phi0,
                to: end.phi(),
                duration: d,
            },
            load: self.load(Vector3::zeros(), self.move_gains()),
        };
        self.phase = Phase::Travel;
        self.phase_time = 0.0;
        self.replan(h, plan, senses);
        Ok(())
    }

    /// Land: H comes down beside Q pushing along the pinch normal while the
    /// fixed finger holds its world position.
    fn start_land(&mut self, senses: &Senses, estimate: &Estimate) -> Result<(), GaitError> {
        let c = self.config;
        let Roles { h, p, q } = self.roles;
        let x = senses.fingertips;
        let o = &c.orientation;
        let n = estimate.normal;
        let width = c.pinch_width_m();
        let landing = self.landing_point(senses, estimate);
        let held = self.load(
            Vector3::new(c.pinch_force_n, 0.0, 0.0),
            Vector3::repeat(c.hold_stiffness_n_per_m),
        );
        let push = self.load(
            Vector3::new(c.land_push_n, 0.0, 0.0),
            Vector3::new(0.0, c.move_stiffness_n_per_m, c.move_stiffness_n_per_m),
        );
        self.phase = Phase::Land;
        self.phase_time = 0.0;
        match c.fixed_finger {
            FixedFinger::Q => {
                // H pushes toward the point across the bar from its landing;
                // Q holds against the point across from itself.
                let h_plan = world_hold(landing - n * width, &landing, o, push)?;
                // Per face the normal forces balance (H + Q = P): Q's hold
                // is biased by what H leaves of P's pinch, so it sits on its
                // target rather than being pushed off the bar.
                let q_load = Load {
                    bias: Vector3::new((c.pinch_force_n - c.land_push_n).max(0.0), 0.0, 0.0),
                    ..held
                };
                let q_plan = world_hold(x[q] - n * width, &x[q], o, q_load)?;
                self.replan(h, h_plan, senses);
                self.replan(q, q_plan, senses);
            }
            FixedFinger::P => {
                // The paper's reading: P holds, H pushes toward P, Q a pure
                // force (in the plane) about P.
                let p_plan = world_hold(x[p] + n * width, &x[p], o, held)?;
                let h_plan = hold_point(PlanOrigin::Finger(p), &x[p], &landing, o, push)?;
                let disturbance = self.load(
                    Vector3::new(
                        c.pinch_force_n,
                        c.land_disturbance_n * c.direction.sign(),
                        0.0,
                    ),
                    Vector3::new(0.0, 0.0, c.hold_stiffness_n_per_m),
                );
                let q_plan = hold_point(PlanOrigin::Finger(p), &x[p], &x[q], o, disturbance)?;
                self.replan(p, p_plan, senses);
                self.replan(h, h_plan, senses);
                self.replan(q, q_plan, senses);
            }
        }
        Ok(())
    }

    /// Sweep: all three about the centre estimate, theta swept forward,
    /// each finger's bias its face's normal force.
    fn start_sweep(&mut self, senses: &Senses) -> Result<(), GaitError> {
        let c = self.config;
        let Roles { h, p, q } = self.roles;
        let x = senses.fingertips;
        self.phase = Phase::Sweep;
        self.phase_time = 0.0;
        let estimate = self.estimate(senses)?;
        self.centre = estimate.centre;
        let o = c.orientation;
        let n = estimate.normal;
        let rate = c.sweep_rate_rad_per_s * c.direction.sign();
        // Each fingertip's place about the estimate, taken about the anchor:
        // a drift of the grasp from the start is pulled back while it turns.
        let shift = self.anchor - estimate.centre;
        for (finger, inward) in [
            (h, -n * c.sweep_pair_force_n),
            (q, -n * c.sweep_pair_force_n),
            (p, n * c.sweep_lone_force_n),
        ] {
            let coords = coords_of(
                &(x[finger] + shift),
                &self.anchor,
                &o,
                "fingertip on the centre",
            )?;
            let bias = cartesian_to_spherical(&coords, &(o * inward))
                .map_err(|_| GaitError::Degenerate { what: "sweep bias" })?;
            let plan = Plan {
                origin: PlanOrigin::World(self.anchor),
                r: Profile::Const(coords.r()),
                theta: Profile::Rate {
                    from: coords.theta(),
                    rate,
                },
                phi: Profile::Const(coords.phi()),
                load: self.load(bias, self.move_gains()),
            };
            self.replan(finger, plan, senses);
        }
        Ok(())
    }

    /// Has the H-to-Q line (both on the landing face) reached its nominal
    /// world direction?
    fn sweep_reached(&self, senses: &Senses) -> Result<bool, GaitError> {
        let Roles { h, q, .. } = self.roles;
        let x = &senses.fingertips;
        let sign = self.config.direction.sign();
        let line = self.plane.direction(&(x[q] - x[h]), "H-Q chord")?;
        // H sits forward of Q, so H->Q points back along the face.
        let target = -self.plane.perpendicular(&self.nominal_normal) * sign;
        let ahead = self.plane.axis.dot(&line.cross(&target)) * sign;
        Ok(ahead <= 0.0 && line.dot(&target) > 0.0)
    }

    /// A load with the configured damping.
    fn load(&self, bias: Vector3<f32>, stiffness: Vector3<f32>) -> Load {
        Load {
            bias,
            stiffness,
            damping: self.config.damping_ns_per_m,
        }
    }

    fn move_gains(&self) -> Vector3<f32> {
        Vector3::repeat(self.config.move_stiffness_n_per_m)
    }

    /// Gives `finger` a new plan, blending from its last command.
    fn replan(&mut self, finger: usize, plan: Plan, senses: &Senses) {
        let x = &senses.fingertips;
        let o = &self.config.orientation;
        let new_origin = plan.origin.position(x, &self.centre);
        let blend = match self.last.as_ref().and_then(|last| last.get(finger)) {
            Some(last) => {
                let last_origin = match last.origin {
                    Origin::World(w) => w,
                    Origin::Fingertip(j) => x.get(j).copied().unwrap_or(self.centre),
                    Origin::ObjectCentre => self.centre,
                };
                Blend::from_command(last, &last_origin, &new_origin, o)
            }
            None => x
                .get(finger)
                .and_then(|tip| Blend::from_rest(tip, &new_origin, o, &plan.spherical(0.0))),
        };
        if let (Some(slot), Some(time), Some(b)) = (
            self.plans.get_mut(finger),
            self.plan_time.get_mut(finger),
            self.blends.get_mut(finger),
        ) {
            *slot = plan;
            *time = 0.0;
            *b = blend;
        }
    }
}
