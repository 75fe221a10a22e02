//! The paper's twirl: Figure 3-3's three operations, the bar turned by the
//! roll about the next higher finger and by the Figure 2-3 slip, never by a
//! commanded rotation while three fingers touch. See the module docs of
//! [`super`] for the design and its reasoning.

use nalgebra::{Vector2, Vector3};
use twirl_core::spherical::{SphericalSetpoint, cartesian_to_spherical};
use twirl_core::trig::sin_cos;

use super::error::GaitError;
use super::machine::GaitStatus;
use super::paper_config::PaperConfig;
use super::plan::{coords_of, smoothstep};
use super::plane::{Plane, Turn};
use super::roles::{Operation, Phase, Roles, StaticsLabels};
use super::senses::Senses;
use super::slip_plan::LandedGrasp;
use super::transition::Blend;
use crate::force_servo::{DampingReference, DistalHold, FingerSetpoint, Origin};

/// One finger's command for one tick: hold the world point `target` about
/// `origin`, with a bias (spherical components) and gains.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Command {
    origin: Origin,
    /// The origin's position now, world, m.
    origin_at: Vector3<f32>,
    target: Vector3<f32>,
    bias: Vector3<f32>,
    stiffness: Vector3<f32>,
    damping: f32,
}

/// What the gait measured when a regrasp began (three fingers on the bar:
/// H and P on face A, Q alone on face B).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Start {
    /// Fingertips, world, m.
    tips: [Vector3<f32>; 3],
    /// Face A's outward normal (unit, in the plane).
    normal_a: Vector3<f32>,
    /// The direction the pusher slides along face B (unit, in the plane).
    forward_b: Vector3<f32>,
    /// Q's fingertip ahead of P's foot on face B, along `forward_b`, m.
    lateral: f32,
    /// Each fingertip body's in-plane reference direction.
    references: [Vector3<f32>; 3],
    /// Each distal link's in-plane angle, rad (counter-clockwise).
    distal: [f32; 3],
    /// The bar's centre estimate, world, m.
    centre: Vector3<f32>,
}

/// Where the gait is, for the log and the record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperStatus {
    /// The bar's turn since the regrasp began, estimated from the
    /// fingertips and the rolling kinematics, rad (in the twirl's sense).
    pub turn_estimate_rad: f32,
    /// The roll commanded this regrasp, rad.
    pub roll_target_rad: f32,
    /// F3theta of this regrasp's slip, N (chosen at the landing).
    pub disturbance_tangential_n: f32,
}

/// The paper's twirling gait.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperGait {
    config: PaperConfig,
    plane: Plane,
    /// The plane's basis: `e1`, `e2` (axis = e1 x e2).
    e1: Vector3<f32>,
    e2: Vector3<f32>,
    sign: f32,
    roles: Roles,
    regrasp: u32,
    phase: Phase,
    phase_time: f32,
    start: Start,
    /// The face pair's normal angle at the first regrasp, rad.
    first_pair_angle: f32,
    /// The bar's turn since this regrasp began, rad, twirl sense.
    turn: f32,
    /// The roll commanded, rad (twirl sense).
    roll: f32,
    /// The chord P-Q's commanded turn at the roll's end, rad (twirl sense).
    chord_turn: f32,
    /// H's travel: start-frame lift point, the approach point, the
    /// centre, and the polar sweep (signed, rad).
    travel_from: Vector3<f32>,
    travel_to: Vector3<f32>,
    travel_sweep: f32,
    /// The landing point and H's line toward P, world.
    landing: Vector3<f32>,
    /// Where the fixed finger is held in the slip, world.
    fixed_at: Vector3<f32>,
    fixed_bias: Vector3<f32>,
    disturbance_bias: Vector3<f32>,
    slow_for: f32,
    blends: [Option<Blend>; 3],
    last: Option<[FingerSetpoint; 3]>,
    /// P's fingertip at the last tick, world, m.
    pivot_now: Vector3<f32>,
    /// F3 as planned for this slip, world, N.
    planned_f3: Vector3<f32>,
    /// F3theta of this slip, N.
    disturbance_tangential: f32,
    /// This regrasp's roller fraction (see `PaperConfig::roller_follow`).
    roller_follow: f32,
    /// This regrasp's pivot fraction (see `PaperConfig::pivot_follow`).
    pivot_follow: f32,
    /// Where the bar's centre was estimated at the first regrasp, world,
    /// m: each regrasp is aimed to end there.
    home: Vector3<f32>,
    /// Where this regrasp's roll brings the centre estimate, world, m:
    /// home less the landing and slip's learnt displacement.
    aim: Vector3<f32>,
    /// The landing and slip's displacement of the centre as learnt from
    /// the regrasps so far, in a regrasp's start frame (along face A's
    /// outward normal, along `forward_b`), m.
    learnt_shift: Vector2<f32>,
    /// The pivot's target offset that the roll's centre feedback has
    /// integrated this regrasp, world, m.
    centre_correction: Vector3<f32>,
}

/// The in-plane angle of `v` in the basis (e1, e2), rad.
fn angle_in(e1: &Vector3<f32>, e2: &Vector3<f32>, v: &Vector3<f32>) -> f32 {
    libm::atan2f(v.dot(e2), v.dot(e1))
}

/// `a` wrapped into (-pi, pi].
fn wrap(a: f32) -> f32 {
    twirl_core::angle::wrap_angle(a)
}

impl PaperGait {
    /// A gait starting its first regrasp from the grasp the senses show.
    pub fn new(config: PaperConfig, senses: &Senses) -> Result<Self, GaitError> {
        config.validate()?;
        senses.validate()?;
        let plane = Plane::of(&config.orientation);
        let e1 = config.orientation.inverse_transform_vector(&Vector3::x());
        let e2 = config.orientation.inverse_transform_vector(&Vector3::y());
        let zero = Vector3::zeros();
        let mut gait = Self {
            config,
            plane,
            e1,
            e2,
            sign: config.direction.sign(),
            roles: config.first_roles,
            regrasp: 0,
            phase: Phase::Lift,
            phase_time: 0.0,
            start: Start {
                tips: [zero; 3],
                normal_a: zero,
                forward_b: zero,
                lateral: 0.0,
                references: [zero; 3],
                distal: [0.0; 3],
                centre: zero,
            },
            first_pair_angle: 0.0,
            turn: 0.0,
            roll: 0.0,
            chord_turn: 0.0,
            travel_from: zero,
            travel_to: zero,
            travel_sweep: 0.0,
            landing: zero,
            fixed_at: zero,
            fixed_bias: zero,
            disturbance_bias: zero,
            slow_for: 0.0,
            blends: [None; 3],
            last: None,
            pivot_now: zero,
            home: zero,
            aim: zero,
            learnt_shift: Vector2::zeros(),
            centre_correction: zero,
            roller_follow: config.roller_follow,
            planned_f3: zero,
            disturbance_tangential: config.disturbance_tangential_n,
            pivot_follow: config.pivot_follow,
        };
        gait.begin_regrasp(senses, None)?;
        gait.home = gait.start.centre;
        gait.aim = gait.home;
        gait.first_pair_angle = gait.pair_angle();
        gait.roll = gait.roll_for_regrasp();
        gait.plan_roll()?;
        Ok(gait)
    }

    /// The configuration.
    pub fn config(&self) -> &PaperConfig {
        &self.config
    }

    /// Regrasps begun before this one.
    pub fn regrasp(&self) -> u32 {
        self.regrasp
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Time in this phase, s.
    pub fn phase_time_s(&self) -> f32 {
        self.phase_time
    }

    /// This regrasp's roles.
    pub fn roles(&self) -> Roles {
        self.roles
    }

    /// The estimate of the bar's centre at the last tick, world, m.
    pub fn centre_estimate(&self) -> Vector3<f32> {
        self.in_world_now(&self.start.centre, &self.pivot_now)
    }

    /// The set points of the last tick, `None` before the first.
    pub fn last_setpoints(&self) -> Option<[FingerSetpoint; 3]> {
        self.last
    }

    /// The turn estimate and the commanded roll.
    pub fn paper_status(&self) -> PaperStatus {
        PaperStatus {
            turn_estimate_rad: self.turn,
            roll_target_rad: self.roll,
            disturbance_tangential_n: self.disturbance_tangential,
        }
    }

    /// Where the gait is, in the sweep gait's terms (for loggers that read
    /// either): it has no sweep, so `last_sweep` is `None`.
    pub fn gait_status(&self) -> GaitStatus {
        GaitStatus {
            regrasp: self.regrasp,
            phase: self.phase,
            phase_time_s: self.phase_time,
            roles: self.roles,
            operations: self.operations(),
            statics: self.statics(),
            centre_estimate: self.centre_estimate(),
            last_sweep: None,
        }
    }

    /// Each finger's operation (Figure 3-3).
    pub fn operations(&self) -> [Operation; 3] {
        [0, 1, 2].map(|f| {
            self.roles
                .role_of(f)
                .map_or(Operation::BringAround, |r| r.operation())
        })
    }

    /// The phase in section 2's terms: a two-finger pinch until H pushes,
    /// then the three-finger grasp of Figure 2-1 with H the pusher (finger
    /// 1), P the fixed finger (2) and Q the disturbance (3).
    pub fn statics(&self) -> StaticsLabels {
        let Roles { h, p, q } = self.roles;
        match self.phase {
            Phase::Slip => StaticsLabels::ThreeFinger {
                pusher: h,
                fixed: p,
                disturbance: q,
            },
            _ => StaticsLabels::Pinch {
                fingers: [p, q],
                free: h,
            },
        }
    }

    /// Section 2's labels (pusher, fixed, disturbance) from the pusher's
    /// landing until the slip stops.
    pub fn slip_labels(&self) -> Option<(usize, usize, usize)> {
        let Roles { h, p, q } = self.roles;
        (self.phase == Phase::Slip).then_some((h, p, q))
    }

    /// The slip's commanded load: F1r (N) and F3 (world, N), planned when
    /// the pusher landed; `None` outside the slip.
    pub fn slip_load(&self) -> Option<(f32, Vector3<f32>)> {
        (self.phase == Phase::Slip).then_some((self.config.push_force_n, self.planned_f3))
    }

    /// One tick, `dt_s` after the last. A tick that fails leaves the gait
    /// as it was.
    pub fn update(&mut self, dt_s: f32, senses: &Senses) -> Result<[FingerSetpoint; 3], GaitError> {
        let mut next = *self;
        let out = next.tick(dt_s, senses)?;
        *self = next;
        Ok(out)
    }

    fn tick(&mut self, dt_s: f32, senses: &Senses) -> Result<[FingerSetpoint; 3], GaitError> {
        senses.validate_tick(dt_s)?;
        self.phase_time += dt_s;
        for b in self.blends.iter_mut().flatten() {
            b.elapsed += dt_s;
        }
        self.turn = self.turn_estimate(senses);
        self.advance(dt_s, senses)?;
        self.pivot_now = senses.fingertips[self.roles.p];
        self.correct_centre(dt_s);
        let commands = self.commands(senses)?;
        let distal = self.distal_angles(senses);
        let o = self.config.orientation;
        let mut out =
            [FingerSetpoint::new(Origin::World(Vector3::zeros()), SphericalSetpoint::IDLE); 3];
        for f in 0..3 {
            let c = &commands[f];
            let coords = coords_of(&c.target, &c.origin_at, &o, "set point on its origin")?;
            let mut spherical = SphericalSetpoint {
                r_o: coords.r(),
                theta_o: coords.theta(),
                phi_o: coords.phi(),
                bias: c.bias,
                stiffness: c.stiffness,
                damping: c.damping,
            };
            if let Some(blend) = &self.blends[f] {
                spherical = blend.mix(&spherical, self.ramp_of(f));
            }
            let (s, cs) = sin_cos(distal[f]);
            out[f] = FingerSetpoint {
                orientation: o,
                damping_reference: DampingReference::World,
                distal: Some(DistalHold {
                    direction: self.e1 * cs + self.e2 * s,
                    stiffness_nm_per_rad: self.config.wrist_stiffness_nm_per_rad,
                    damping_nms_per_rad: self.config.wrist_damping_nms_per_rad,
                }),
                ..FingerSetpoint::new(c.origin, spherical)
            };
            out[f]
                .spherical
                .validate()
                .map_err(|source| GaitError::SetPoint { finger: f, source })?;
        }
        for f in 0..3 {
            if self.blends[f].is_some_and(|b| b.done(self.ramp_of(f))) {
                self.blends[f] = None;
            }
        }
        self.last = Some(out);
        Ok(out)
    }

    fn ramp_of(&self, finger: usize) -> f32 {
        if self.phase == Phase::Slip && finger == self.roles.q {
            self.config.disturbance_ramp_s
        } else {
            self.config.ramp_time_s
        }
    }

    /// Moves to the next phase when this one is over.
    fn advance(&mut self, dt_s: f32, senses: &Senses) -> Result<(), GaitError> {
        let c = self.config;
        match self.phase {
            Phase::Lift if self.phase_time >= c.lift_time_s => {
                self.enter(Phase::Roll, senses)?;
            }
            Phase::Roll if self.phase_time >= c.roll_time_s => {
                self.plan_landing(senses);
                self.enter(Phase::Land, senses)?;
            }
            Phase::Land => {
                let h = self.roles.h;
                let touching = match (&senses.tactile, c.land_on_touch) {
                    (Some(sensed), true) => sensed[h].is_some(),
                    _ => self.h_on_face(senses) <= c.contact_tolerance_m,
                };
                let landed = self.phase_time >= c.land_min_time_s
                    && touching
                    && senses.fingertip_velocities[h].norm() <= c.settle_speed_m_per_s;
                if landed || self.phase_time >= c.land_max_time_s {
                    self.plan_slip(senses);
                    self.slow_for = 0.0;
                    self.enter(Phase::Slip, senses)?;
                }
            }
            Phase::Slip => {
                let rate = self.disturbance_rate(senses);
                let built = self.phase_time >= c.disturbance_ramp_s + c.ramp_time_s;
                if built && rate.abs() <= c.slip_stop_rate_rad_per_s {
                    self.slow_for += dt_s;
                } else {
                    self.slow_for = 0.0;
                }
                // The pusher slides toward Q: the slip ends before it reaches
                // it, or the two fingertips would press on each other.
                let gap = (senses.fingertips[self.roles.h] - senses.fingertips[self.roles.q])
                    .norm()
                    - 2.0 * c.fingertip_radius_m;
                let closing = built && gap <= c.pusher_gap_m;
                if closing
                    || self.slow_for >= c.slip_settle_s
                    || self.phase_time >= c.slip_max_time_s
                {
                    let carried =
                        self.in_world_now(&self.start.centre, &senses.fingertips[self.roles.p]);
                    self.learn_shift(&carried);
                    self.regrasp = self.regrasp.saturating_add(1);
                    self.roles = self.roles.next();
                    self.begin_regrasp(senses, Some(carried))?;
                    self.aim = self.home
                        - (self.start.normal_a * self.learnt_shift.x
                            + self.start.forward_b * self.learnt_shift.y);
                    self.roll = self.roll_for_regrasp();
                    self.plan_roll()?;
                    self.enter(Phase::Lift, senses)?;
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Starts `phase`: every finger blends from its last command,
    /// re-expressed about the origin of its new one.
    fn enter(&mut self, phase: Phase, senses: &Senses) -> Result<(), GaitError> {
        self.phase = phase;
        self.phase_time = 0.0;
        let o = self.config.orientation;
        let Some(last) = self.last else {
            return Ok(());
        };
        let x = &senses.fingertips;
        let next = self.commands(senses)?;
        for f in 0..3 {
            let last_origin = match last[f].origin {
                Origin::World(w) => w,
                Origin::Fingertip(j) => x.get(j).copied().unwrap_or(x[f]),
                Origin::ObjectCentre => x[f],
            };
            self.blends[f] = Blend::from_command(&last[f], &last_origin, &next[f].origin_at, &o);
        }
        Ok(())
    }

    /// A regrasp begins: H and P share face A, Q is alone on face B. The
    /// centre's place across the faces follows from P's contact and the
    /// pinch width; along them it is not observable from the fingertips,
    /// so it is `carried` from the last regrasp's estimate (dead reckoning:
    /// P sticks in the slip and its creep in the roll is modelled), or, at
    /// the first regrasp, taken from `pivot_offset_m`.
    fn begin_regrasp(
        &mut self,
        senses: &Senses,
        carried: Option<Vector3<f32>>,
    ) -> Result<(), GaitError> {
        let c = self.config;
        let Roles { h, p, q } = self.roles;
        let x = senses.fingertips;
        let along = self
            .plane
            .direction(&(x[h] - x[p]), "chord of two fingertips on one face")?;
        let mut n_a = self.plane.perpendicular(&along);
        if (x[p] - x[q]).dot(&n_a) < 0.0 {
            n_a = -n_a;
        }
        let n_b = -n_a;
        // Forward on face B: its outward normal turned a quarter turn against
        // the twirl (the way the bar's surface moves past a fixed pusher).
        let forward_b = self.rotate(&n_b, -self.sign * core::f32::consts::FRAC_PI_2);
        let lateral = (x[q] - x[p]).dot(&forward_b);
        let references = senses.fingertip_references;
        let distal = references.map(|r| angle_in(&self.e1, &self.e2, &r));
        let contact_p = x[p] - n_a * c.fingertip_radius_m;
        let along = carried.map_or(c.pivot_offset_m, |centre| {
            (centre - contact_p).dot(&forward_b)
        });
        let centre = contact_p - n_a * (0.5 * c.pinch_width_m) + forward_b * along;
        self.start = Start {
            tips: x,
            normal_a: n_a,
            forward_b,
            lateral,
            references,
            distal,
            centre,
        };
        self.turn = 0.0;
        self.centre_correction = Vector3::zeros();
        Ok(())
    }

    /// The centre estimate's planned place, `progress` (0 to 1) through
    /// the roll: from where the regrasp began to its aim.
    fn planned_centre(&self, progress: f32) -> Vector3<f32> {
        self.start.centre + (self.aim - self.start.centre) * progress
    }

    /// The roll's centre feedback: through the roll, while two fingers
    /// hold, the pivot's target moves by the integral of the centre
    /// estimate's error from its planned place, so the bar is where the
    /// regrasp aims it when the pusher comes down, whatever the holds'
    /// give. A translation only (the bar's turn is the roller's), and none
    /// once the pusher may touch: the landing and the slip command no
    /// motion of the bar.
    fn correct_centre(&mut self, dt_s: f32) {
        let c = &self.config;
        let progress = match self.phase {
            Phase::Roll => smoothstep(self.phase_time / c.roll_time_s),
            _ => return,
        };
        if c.centre_gain_per_s <= 0.0 || c.recentre <= 0.0 {
            return;
        }
        let error = self
            .plane
            .project(&(self.planned_centre(progress) - self.centre_estimate()));
        self.centre_correction = (self.centre_correction + error * (c.centre_gain_per_s * dt_s))
            .cap_magnitude(c.centre_correction_max_m);
    }

    /// At a regrasp's end, with the centre estimate `end`: its error from
    /// home, in this regrasp's start frame, is added (times
    /// `home_learning`) to the displacement the next rolls aim against.
    /// Every regrasp is the same motion in its own frame (the roles and
    /// the face pair turn with it), so the landing and the slip displace
    /// the centre alike in each.
    fn learn_shift(&mut self, end: &Vector3<f32>) {
        let error = self.plane.project(&(end - self.home));
        let in_frame = Vector2::new(
            error.dot(&self.start.normal_a),
            error.dot(&self.start.forward_b),
        );
        self.learnt_shift = (self.learnt_shift + in_frame * self.config.home_learning)
            .cap_magnitude(self.config.centre_correction_max_m);
    }

    /// The angle of the pinched pair's normal, modulo a half turn, rad.
    fn pair_angle(&self) -> f32 {
        angle_in(&self.e1, &self.e2, &self.start.normal_a)
    }

    /// The roll of this regrasp: the regrasp angle less the expected slip,
    /// less how far the face pair is ahead of its nominal world angle
    /// (measured exactly from H and P on one face), so that an over- or
    /// under-turn is taken back in the next roll.
    fn roll_for_regrasp(&self) -> f32 {
        let c = &self.config;
        let nominal =
            self.first_pair_angle + self.sign * c.regrasp_angle_rad * (self.regrasp as f32);
        // Modulo a half turn: faces A and B swap each regrasp.
        let mut ahead = wrap(self.pair_angle() - nominal) * self.sign;
        let half = core::f32::consts::FRAC_PI_2;
        if ahead > half {
            ahead -= 2.0 * half;
        } else if ahead < -half {
            ahead += 2.0 * half;
        }
        (c.regrasp_angle_rad - c.expected_slip_rad - ahead)
            .clamp(0.25 * c.regrasp_angle_rad, c.regrasp_angle_rad)
    }

    /// The P-Q chord, in the start frame, when the bar has turned `turn`
    /// with the planned fingertip turns.
    fn planned_chord(&self, turn: f32) -> Vector3<f32> {
        let c = &self.config;
        let creep = c.fingertip_radius_m * (2.0 - self.pivot_follow - self.roller_follow) * turn;
        self.start.forward_b * (self.start.lateral + creep) - self.start.normal_a * c.tip_width_m()
    }

    /// Plans the roller's fraction, the roll's chord turn and H's travel.
    fn plan_roll(&mut self) -> Result<(), GaitError> {
        let c = self.config;
        let creep_per_rad = c.fingertip_radius_m * self.roll;
        // P's place along its face from the carried centre estimate: its
        // fingertip turns a little more or less than the bar so that its
        // contact creeps back toward the pattern's.
        let contact_p = self.start.tips[self.roles.p] - self.start.normal_a * c.fingertip_radius_m;
        let along = (self.start.centre - contact_p).dot(&self.start.forward_b);
        self.pivot_follow = if creep_per_rad > 0.0 {
            let band = c.pivot_follow_band;
            (c.pivot_follow - (c.pivot_offset_m - along) / creep_per_rad)
                .clamp(c.pivot_follow - band, c.pivot_follow + band)
        } else {
            c.pivot_follow
        };
        self.roller_follow = if creep_per_rad > 0.0 {
            let needed = c.roller_end_ahead_m - self.start.lateral;
            (2.0 - self.pivot_follow - needed / creep_per_rad)
                .clamp(c.roller_follow_min, c.roller_follow)
        } else {
            c.roller_follow
        };
        let p0 = self.start.tips[self.roles.p];
        let h0 = self.start.tips[self.roles.h];
        let b0 = self.planned_chord(0.0);
        let b1 = self.planned_chord(self.roll);
        self.chord_turn = self.roll + self.sign * self.signed_angle(&b0, &b1);
        // Travel, in the start frame: from H's lift point round the bar,
        // against the twirl, to just outside the landing point.
        let n_b = -self.start.normal_a;
        let creep_p = c.fingertip_radius_m * (1.0 - self.pivot_follow) * self.roll;
        self.travel_from = h0 + self.start.normal_a * c.lift_distance_m;
        let approach = c.approach_clearance_radii * c.fingertip_radius_m;
        self.travel_to = p0 + n_b * (c.tip_width_m() + approach)
            - self.start.forward_b * (c.landing_offset_m + creep_p);
        let centre = self.start.centre;
        let a0 = self
            .plane
            .direction(&(self.travel_from - centre), "H about the centre")?;
        let a1 = self
            .plane
            .direction(&(self.travel_to - centre), "landing about the centre")?;
        let mut sweep = self.signed_angle(&a0, &a1);
        if sweep * self.sign > 0.0 {
            sweep -= 2.0 * core::f32::consts::PI * self.sign;
        }
        self.travel_sweep = sweep;
        Ok(())
    }

    /// Fixes the landing point from P's fingertip and the bar's turn now.
    fn plan_landing(&mut self, senses: &Senses) {
        let c = self.config;
        let p = senses.fingertips[self.roles.p];
        let n_b = self.rotate(&-self.start.normal_a, self.sign * self.turn);
        let forward = self.rotate(&self.start.forward_b, self.sign * self.turn);
        self.landing = p + n_b * c.tip_width_m() - forward * c.landing_offset_m;
    }

    /// The slip's fixed-finger hold and the disturbance force.
    fn plan_slip(&mut self, senses: &Senses) {
        let c = self.config;
        let Roles { h, p, q } = self.roles;
        let x = &senses.fingertips;
        let o = &c.orientation;
        self.fixed_at = x[p];
        let toward = |from: &Vector3<f32>| {
            self.plane
                .direction(&(x[p] - from), "toward the fixed finger")
                .unwrap_or(self.start.normal_a)
        };
        let radial_q = toward(&x[q]);
        // About P in the twirl's sense at Q: the axis times r, turned.
        let about = self.plane.perpendicular(&(-radial_q)) * self.sign;
        self.disturbance_tangential = if c.disturbance_from_statics {
            self.tangential_for_slip(senses, &radial_q, &about)
        } else {
            c.disturbance_tangential_n
        };
        let f3 = radial_q * c.disturbance_radial_n + about * self.disturbance_tangential;
        self.planned_f3 = f3;
        let f1 = toward(&x[h]) * c.push_force_n;
        let f2 = -(f1 + f3);
        let q_coords = coords_of(&x[q], &x[p], o, "disturbance on the fixed finger");
        self.disturbance_bias = q_coords
            .ok()
            .and_then(|k| cartesian_to_spherical(&k, &(o * f3)).ok())
            .unwrap_or(Vector3::new(c.disturbance_radial_n, 0.0, 0.0));
        let anchor = self.fixed_anchor();
        self.fixed_bias = coords_of(&self.fixed_at, &anchor, o, "fixed finger hold")
            .ok()
            .and_then(|k| cartesian_to_spherical(&k, &(o * f2)).ok())
            .unwrap_or(Vector3::zeros());
    }

    /// The slip's F3theta (N), chosen with eq 13 on the grasp the joint
    /// sensors show now ([`LandedGrasp::tangential_for`]): P on face A, Q
    /// and H on face B's fingertip line where they stand along it, the
    /// faces as the turn estimate and the carried centre place them, the
    /// nominal mu, F1r the commanded push; H's slide must leave
    /// `slip_clearance_m` before Q.
    fn tangential_for_slip(
        &self,
        senses: &Senses,
        radial_q: &Vector3<f32>,
        about: &Vector3<f32>,
    ) -> f32 {
        let c = &self.config;
        let Roles { h, p, q } = self.roles;
        let x = &senses.fingertips;
        let turn = self.sign * self.turn;
        let (fw, na) = (
            self.rotate(&self.start.forward_b, turn),
            self.rotate(&self.start.normal_a, turn),
        );
        let flat = |v: &Vector3<f32>| Vector2::new(v.dot(&fw), v.dot(&na));
        let along = |f: usize| (x[f] - x[p]).dot(&fw);
        let centre = self.in_world_now(&self.start.centre, &x[p]);
        let grasp = LandedGrasp {
            pusher_along_m: along(h),
            disturbance_along_m: along(q),
            face_middle_m: (centre - x[p]).dot(&fw),
            face_length_m: c.face_length_m,
            pinch_width_m: c.pinch_width_m,
            fingertip_radius_m: c.fingertip_radius_m,
            mu: c.nominal_mu,
            push_force_n: c.push_force_n,
            disturbance_radial_n: c.disturbance_radial_n,
            radial: flat(radial_q),
            about: flat(about),
        };
        let room = along(q) - along(h) - 2.0 * c.fingertip_radius_m - c.slip_clearance_m;
        grasp
            .tangential_for(c.expected_slip_rad, c.disturbance_tangential_max_n, room)
            .unwrap_or(c.disturbance_tangential_n)
    }

    /// A world point inside the bar that the fixed finger's hold is about.
    fn fixed_anchor(&self) -> Vector3<f32> {
        self.across_the_bar_from(&self.fixed_at)
    }

    /// The point across the pinch from `tip` (a fingertip on face A, world),
    /// on face B's fingertip line, with the faces turned as the estimate
    /// has them: what a world hold of P is about, so that its radial bias
    /// pinches into face A.
    fn across_the_bar_from(&self, tip: &Vector3<f32>) -> Vector3<f32> {
        let n_a = self.rotate(&self.start.normal_a, self.sign * self.turn);
        tip - n_a * self.config.tip_width_m()
    }

    /// H's distance from the landing face's fingertip line (through Q's
    /// fingertip), m.
    fn h_on_face(&self, senses: &Senses) -> f32 {
        let x = &senses.fingertips;
        let n_b = self.rotate(&-self.start.normal_a, self.sign * self.turn);
        self.plane
            .project(&(x[self.roles.h] - x[self.roles.q]))
            .dot(&n_b)
            .abs()
    }

    /// Q's angular rate about P, rad/s, twirl sense.
    fn disturbance_rate(&self, senses: &Senses) -> f32 {
        let Roles { p, q, .. } = self.roles;
        let r = self
            .plane
            .project(&(senses.fingertips[q] - senses.fingertips[p]));
        let v = self
            .plane
            .project(&(senses.fingertip_velocities[q] - senses.fingertip_velocities[p]));
        let r2 = r.norm_squared();
        if r2 > 1e-12 {
            self.plane.axis.dot(&r.cross(&v)) / r2 * self.sign
        } else {
            0.0
        }
    }

    /// The bar's turn since the regrasp began, from the P-Q chord with both
    /// contacts rolling (the creep r_f times the bar's turn relative to
    /// each fingertip's own turn, which the joint angles give).
    fn turn_estimate(&self, senses: &Senses) -> f32 {
        let c = &self.config;
        let Roles { p, q, .. } = self.roles;
        let x = &senses.fingertips;
        let chord = self.plane.project(&(x[q] - x[p]));
        if chord.norm() < 1e-6 {
            return self.turn;
        }
        let tip_turn = |f: usize| {
            self.sign
                * self.signed_angle(&self.start.references[f], &senses.fingertip_references[f])
        };
        let (dp, dq) = (tip_turn(p), tip_turn(q));
        let mut turn = self.turn;
        for _ in 0..2 {
            let creep = c.fingertip_radius_m * ((turn - dp) + (turn - dq));
            let b = self.start.forward_b * (self.start.lateral + creep)
                - self.start.normal_a * c.tip_width_m();
            turn = self.sign * self.signed_angle(&b, &chord);
        }
        turn
    }

    /// Start-frame point `x0` where it is now: the bar turned by `turn`
    /// about P's fingertip (now at `p`), P's contact rolled along face A.
    fn in_world_now(&self, x0: &Vector3<f32>, p: &Vector3<f32>) -> Vector3<f32> {
        let c = &self.config;
        let p0 = self.start.tips[self.roles.p];
        let creep_p = c.fingertip_radius_m * (1.0 - self.pivot_follow) * self.turn;
        p + self.rotate(
            &(x0 - p0 + self.start.forward_b * creep_p),
            self.sign * self.turn,
        )
    }

    /// Every finger's command this tick.
    fn commands(&self, senses: &Senses) -> Result<[Command; 3], GaitError> {
        let c = &self.config;
        let Roles { h, p, q } = self.roles;
        let x = &senses.fingertips;
        let s = self.sign;
        let k_hold = c.hold_stiffness_n_per_m;
        let pinch = Vector3::new(c.pinch_force_n, 0.0, 0.0);
        let sideways = Vector3::new(0.0, k_hold, k_hold);
        let hold_start = |f: usize, on: usize| Command {
            origin: Origin::Fingertip(on),
            origin_at: x[on],
            target: self.start.tips[f],
            bias: pinch,
            stiffness: sideways,
            damping: c.damping_ns_per_m,
        };
        let t = self.phase_time;
        let roll_progress = match self.phase {
            Phase::Lift => 0.0,
            Phase::Roll => smoothstep(t / c.roll_time_s),
            _ => 1.0,
        };
        let p0 = self.start.tips[p];
        let q0 = self.start.tips[q];
        let mut out = [hold_start(p, q); 3];
        // The pivot carries its fingertip round the estimated centre by the
        // commanded roll (recentre 1) or stands (0).
        let centre = self.start.centre;
        let swung = self.planned_centre(roll_progress)
            + self.rotate(&(p0 - centre), s * self.roll * roll_progress);
        let pivot_target = p0 + (swung - p0 + self.centre_correction) * c.recentre;
        out[p] = if c.pivot_world_hold {
            // Held in the world: the pinch as a bias into face A, stiff
            // both ways in the plane, so that the pair's place is the
            // pivot's, not only their chord's direction.
            let anchor = self.across_the_bar_from(&pivot_target);
            Command {
                origin: Origin::World(anchor),
                origin_at: anchor,
                target: pivot_target,
                bias: pinch,
                stiffness: Vector3::repeat(k_hold),
                damping: c.damping_ns_per_m,
            }
        } else {
            Command {
                target: pivot_target,
                ..out[p]
            }
        };
        let chord_now = self.rotate(&(q0 - p0), s * self.chord_turn * roll_progress);
        let roller = Command {
            origin: Origin::Fingertip(p),
            origin_at: x[p],
            target: x[p] + chord_now,
            bias: pinch,
            stiffness: Vector3::new(0.0, c.move_stiffness_n_per_m.max(k_hold), k_hold),
            damping: c.damping_ns_per_m,
        };
        out[q] = roller;
        let free = Vector3::repeat(c.move_stiffness_n_per_m);
        match self.phase {
            Phase::Lift => {
                out[h] = Command {
                    origin: Origin::World(self.start.centre),
                    origin_at: self.start.centre,
                    target: self.travel_from,
                    bias: Vector3::zeros(),
                    stiffness: free,
                    damping: c.damping_ns_per_m,
                };
            }
            Phase::Roll => {
                let (target, centre) = self.travel_point(smoothstep(t / c.roll_time_s), &x[p])?;
                out[h] = Command {
                    origin: Origin::World(centre),
                    origin_at: centre,
                    target,
                    bias: Vector3::zeros(),
                    stiffness: free,
                    damping: c.damping_ns_per_m,
                };
            }
            Phase::Land => {
                let push = smoothstep(t / c.land_min_time_s.max(1e-3));
                out[h] = Command {
                    origin: Origin::Fingertip(p),
                    origin_at: x[p],
                    target: self.landing,
                    bias: Vector3::new(c.push_force_n * push, 0.0, 0.0),
                    stiffness: Vector3::new(c.move_stiffness_n_per_m, k_hold, k_hold),
                    damping: c.damping_ns_per_m,
                };
            }
            Phase::Slip => {
                out[h] = Command {
                    origin: Origin::Fingertip(p),
                    origin_at: x[p],
                    target: self.landing,
                    bias: Vector3::new(c.push_force_n, 0.0, 0.0),
                    stiffness: Vector3::new(0.0, c.pusher_line_stiffness_n_per_m, k_hold),
                    damping: c.damping_ns_per_m,
                };
                out[q] = Command {
                    origin: Origin::Fingertip(p),
                    origin_at: x[p],
                    target: x[q],
                    bias: self.disturbance_bias,
                    stiffness: Vector3::new(0.0, 0.0, k_hold),
                    damping: c.damping_ns_per_m,
                };
                let anchor = self.fixed_anchor();
                out[p] = Command {
                    origin: Origin::World(anchor),
                    origin_at: anchor,
                    target: self.fixed_at,
                    bias: self.fixed_bias,
                    stiffness: Vector3::repeat(c.fixed_stiffness_n_per_m),
                    damping: c.damping_ns_per_m,
                };
            }
            _ => {}
        }
        Ok(out)
    }

    /// H's travel target and the estimated centre it goes round, world,
    /// `travel` of the way (0 to 1) from the lift point to the approach
    /// point, with P's fingertip at `p`, in the bar's frame as estimated:
    /// out to the corners' clearance, round the bar against the twirl at
    /// that radius, and in toward the landing face along the approach's
    /// direction from the centre, each part eased in and out.
    fn travel_point(
        &self,
        travel: f32,
        p: &Vector3<f32>,
    ) -> Result<(Vector3<f32>, Vector3<f32>), GaitError> {
        let c = &self.config;
        let centre0 = self.start.centre;
        let a0 = self.travel_from - centre0;
        let r0 = self.plane.project(&a0).norm();
        let r1 = self.plane.project(&(self.travel_to - centre0)).norm();
        let peak = (self.bar_circumradius() + c.fingertip_radius_m + c.travel_clearance_m)
            .max(r0)
            .max(r1);
        let part = |from: f32, to: f32| smoothstep((travel - from) / (to - from));
        let (out, round, inward) = (
            part(0.0, TRAVEL_OUT),
            part(TRAVEL_OUT, TRAVEL_IN),
            part(TRAVEL_IN, 1.0),
        );
        let radius = r0 + (peak - r0) * out + (r1 - peak) * inward;
        let dir = self.rotate(
            &self.plane.direction(&a0, "H about the centre")?,
            self.travel_sweep * round,
        );
        let along = self.plane.axis * self.plane.axis.dot(&a0);
        let point0 = centre0 + dir * radius + along;
        Ok((
            self.in_world_now(&point0, p),
            self.in_world_now(&centre0, p),
        ))
    }

    /// The bar's circumradius for the travel clearance: the corners of a
    /// face pair W apart and L long.
    fn bar_circumradius(&self) -> f32 {
        let c = &self.config;
        libm::sqrtf(
            0.25 * c.pinch_width_m * c.pinch_width_m + 0.25 * c.face_length_m * c.face_length_m,
        )
    }

    /// Each finger's distal-link angle this tick, rad (counter-clockwise,
    /// world): P turns with the bar by this regrasp's pivot fraction, Q by
    /// this regrasp's roller fraction, H swings to its landing lean while it travels.
    fn distal_angles(&self, senses: &Senses) -> [f32; 3] {
        let c = &self.config;
        let Roles { h, p, q } = self.roles;
        let s = self.sign;
        let d = &self.start.distal;
        let mut out = [0.0; 3];
        out[p] = d[p] + s * self.pivot_follow * self.turn;
        out[q] = d[q] + s * self.roller_follow * self.turn;
        out[h] = match self.phase {
            Phase::Lift => d[h],
            Phase::Roll => {
                // A spoke: the lean it lifted with, kept relative to the
                // direction from the centre while H goes round (the link
                // turns away from P, never across it), then turned into
                // the landing lean on the way in.
                let travel = smoothstep(self.phase_time / c.roll_time_s);
                let radial = |at: f32| {
                    self.travel_point(at, &senses.fingertips[p])
                        .map(|(target, centre)| angle_in(&self.e1, &self.e2, &(target - centre)))
                };
                let spoke = match (radial(0.0), radial(travel)) {
                    (Ok(r0), Ok(r)) => d[h] + self.sign * self.turn + wrap(r - r0),
                    _ => d[h],
                };
                let landing = self.landing_distal_planned();
                spoke + wrap(landing - spoke) * smoothstep((travel - TRAVEL_IN) / (1.0 - TRAVEL_IN))
            }
            _ => d[h] + wrap(self.landing_distal_planned() - d[h]),
        };
        out
    }

    /// H's distal angle at landing (wrist to fingertip, like every distal
    /// direction here): into the landing face along its normal at the
    /// planned turn, the link leaned `landing_tilt_rad` toward behind.
    fn landing_distal_planned(&self) -> f32 {
        let inward_b = self.rotate(&self.start.normal_a, self.sign * self.roll);
        angle_in(&self.e1, &self.e2, &inward_b) + self.sign * self.config.landing_tilt_rad
    }

    fn signed_angle(&self, from: &Vector3<f32>, to: &Vector3<f32>) -> f32 {
        let Turn { cos, sin } = self.plane.turn_between(from, to);
        libm::atan2f(sin, cos)
    }

    fn rotate(&self, v: &Vector3<f32>, angle: f32) -> Vector3<f32> {
        let (sin, cos) = sin_cos(angle);
        self.plane.rotate(v, Turn { cos, sin })
    }
}

/// Where H's travel stops moving out and starts going round, and stops
/// going round and starts coming in, as fractions of the travel.
const TRAVEL_OUT: f32 = 0.2;
const TRAVEL_IN: f32 = 0.75;
