//! The servo tick's golden vectors: cases spread over the default
//! (Stanford/JPL) hand's reachable workspace, their torques from an
//! independent f64 evaluation of eqs 14-20, stored in firmware/golden.txt.
//!
//! The host's ticks (`ForceServo::tick` and the fast `tick_torques`) are
//! held here within 1e-5 N m of the f64 torques; firmware/run.sh holds the
//! Cortex-M4F's to the same file. The file is what this test computes: it
//! fails when they differ, and only `UPDATE_GOLDEN=1` rewrites it
//! (`UPDATE_GOLDEN=1 cargo test --test servo_golden`).
//!
//! The cases (see `cases()`): joint angles and rates across the joint
//! ranges; origins at world points, on other fingertips and at an object
//! estimate; frames turned and not; damping on world or relative
//! velocity; distal holds; the force limit active; fingertips down to
//! phi = 1 degree from either pole; theta across atan2's cut (+-180
//! degrees) with a small theta error; and bad inputs, whose error the tick
//! must give word for word. The pole itself, where theta is undefined, is
//! tested on its own below. Theta errors near +-180 degrees, where either
//! sense of turn is right and f32 and f64 may pick differently, are kept
//! out (checked).

#[path = "../firmware/src/golden.rs"]
mod golden;

use std::fmt::Write as _;

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use twirl::core::finger::{FingerGeometry, HandGeometry, StanfordJplHandLayout};
use twirl::servo::force_servo::{
    CheckedSetpoints, DampingReference, FingerSetpoint, ForceServo, HandInput, Origin, ServoConfig,
};

const TOLERANCE_NM: f64 = 1e-5;
const PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/firmware/golden.txt");

// ---------------------------------------------------------------- f64 ---

fn v64(v: &Vector3<f32>) -> Vector3<f64> {
    v.map(f64::from)
}

/// One finger in f64 from its data (FingerGeometry's documented chain, by
/// axis-angle rotations): tip, Jacobian, joint axes, distal direction.
struct Kinematics64 {
    tip: Vector3<f64>,
    jacobian: Matrix3<f64>,
    axes: [Vector3<f64>; 3],
    distal: Vector3<f64>,
}

fn kinematics_f64(finger: &FingerGeometry, q: &[f32; 3]) -> Kinematics64 {
    let mut rotation = finger.base_rotation.matrix().map(f64::from);
    let mut position = v64(&finger.base_position);
    let mut joints = [(Vector3::zeros(), Vector3::zeros()); 3];
    for (i, joint) in finger.joints.iter().enumerate() {
        let axis = rotation * v64(&joint.axis);
        joints[i] = (position, axis);
        let turn = Rotation3::from_axis_angle(&Unit::new_normalize(axis), f64::from(q[i]));
        rotation = turn.matrix() * rotation;
        position += rotation * v64(&joint.link);
    }
    let columns = joints.map(|(p, a)| a.cross(&(position - p)));
    Kinematics64 {
        tip: position,
        jacobian: Matrix3::from_columns(&columns),
        axes: joints.map(|(_, a)| a),
        distal: (position - joints[2].0).normalize(),
    }
}

fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(core::f64::consts::TAU);
    if w > core::f64::consts::PI {
        w - core::f64::consts::TAU
    } else {
        w
    }
}

/// What the f64 evaluation found for one finger: torques, and the theta
/// error (rad) the check must keep away from +-pi.
struct Finger64 {
    torques: Vector3<f64>,
    theta_error: f64,
}

/// Eqs 14-20 for the three fingers in f64: r from the fingertip to the
/// origin in the frame's axes, atan2 angles (on the polar axis theta is
/// theta_o, the servo's convention), theta error wrapped, eqs 15-16, K_s
/// from the angles' own sines and cosines, eq 19, the 5 N limit, J^T F and
/// the distal hold's W^T M.
fn tick_f64(
    hand: &HandGeometry,
    input: &HandInput,
    setpoints: &[FingerSetpoint; 3],
) -> [Finger64; 3] {
    let kin: [Kinematics64; 3] =
        core::array::from_fn(|i| kinematics_f64(&hand.fingers[i], &input.joint_angles[i]));
    let qd = |i: usize| Vector3::from(input.joint_velocities[i].map(f64::from));
    let vel = |i: usize| kin[i].jacobian * qd(i);
    core::array::from_fn(|i| {
        let s = &setpoints[i];
        let (origin, origin_velocity) = match s.origin {
            Origin::World(p) => (v64(&p), Vector3::zeros()),
            Origin::Fingertip(j) => (kin[j].tip, vel(j)),
            Origin::ObjectCentre => {
                let o = input.object.expect("an object estimate");
                (v64(&o.pose.translation.vector), v64(&o.velocity))
            }
        };
        let turn = s.orientation.matrix().map(f64::from);
        let mut v = vel(i);
        if s.damping_reference == DampingReference::Origin {
            v -= origin_velocity;
        }
        let r = turn * (origin - kin[i].tip);
        let v = turn * v;
        let sp = &s.spherical;
        let norm = r.norm();
        let r_xy = r.x.hypot(r.y);
        let theta_o = f64::from(sp.theta_o);
        let (theta, phi) = if r_xy <= 1e-6 * norm {
            (
                wrap(theta_o),
                if r.z < 0.0 {
                    core::f64::consts::PI
                } else {
                    0.0
                },
            )
        } else {
            (r.y.atan2(r.x), r_xy.atan2(r.z))
        };
        let theta_error = wrap(theta - theta_o);
        let error = Vector3::new(
            norm - f64::from(sp.r_o),
            norm * phi.sin() * theta_error,
            norm * wrap(phi - f64::from(sp.phi_o)),
        );
        let f = v64(&sp.bias) + v64(&sp.stiffness).component_mul(&error);
        let (st, ct, sph, cph) = (theta.sin(), theta.cos(), phi.sin(), phi.cos());
        let k_s = Matrix3::new(
            sph * ct,
            -st,
            ct * cph,
            sph * st,
            ct,
            st * cph,
            cph,
            0.0,
            -sph,
        );
        let mut force = turn.transpose() * (k_s * f - v * f64::from(sp.damping));
        let max = f64::from(ServoConfig::default().max_force_n);
        if force.norm() > max {
            force *= max / force.norm();
        }
        let mut torques = kin[i].jacobian.tr_mul(&force);
        if let Some(hold) = &s.distal {
            let w = kin[i].axes[0] * qd(i).x + kin[i].axes[1] * qd(i).y + kin[i].axes[2] * qd(i).z;
            let m = kin[i].distal.cross(&v64(&hold.direction))
                * f64::from(hold.stiffness_nm_per_rad)
                - w * f64::from(hold.damping_nms_per_rad);
            torques += Vector3::new(
                kin[i].axes[0].dot(&m),
                kin[i].axes[1].dot(&m),
                kin[i].axes[2].dot(&m),
            );
        }
        Finger64 {
            torques,
            theta_error,
        }
    })
}

// -------------------------------------------------------------- cases ---

/// A fixed-seed xorshift: the same cases on every run.
struct Draw(u64);

impl Draw {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f32 {
        (lo + (hi - lo) * self.unit()) as f32
    }
    fn pick<T: Copy>(&mut self, from: &[T]) -> T {
        from[((self.unit() * from.len() as f64) as usize).min(from.len() - 1)]
    }
}

/// Where a case puts a finger's origin.
#[derive(Clone, Copy)]
enum Place {
    /// A world point at (r, theta, phi) from the fingertip, in the frame.
    At { r: f64, theta: f64, phi: f64 },
    /// Another fingertip.
    Tip(usize),
    /// The object estimate.
    Object,
}

/// One finger of a case before its numbers are fixed.
#[derive(Clone, Copy)]
struct FingerPlan {
    place: Place,
    /// Offsets of (r_o, theta_o, phi_o) from where the fingertip is.
    offsets: [f64; 3],
    bias: [f32; 3],
    stiffness: [f32; 3],
    damping: f32,
    turn: [f32; 3],
    relative: bool,
    hold: Option<[f32; 5]>,
}

struct Plan {
    label: &'static str,
    q: [[f32; 3]; 3],
    qd: [[f32; 3]; 3],
    object: Option<[f32; 6]>,
    fingers: [FingerPlan; 3],
}

/// The joint ranges the cases spread over, rad: about the nominal
/// (0, pi/4, -pi/4), each finger's pad kept toward the bar.
const RANGES: [(f64, f64); 3] = [(-0.6, 0.6), (0.25, 1.35), (-1.35, -0.25)];

fn random_finger(d: &mut Draw, place: Place) -> FingerPlan {
    let gains = [0.0, 50.0, 200.0, 800.0];
    FingerPlan {
        place,
        offsets: [
            d.range(-0.01, 0.01).into(),
            d.range(-0.6, 0.6).into(),
            d.range(-0.4, 0.4).into(),
        ],
        bias: [d.range(-1.5, 1.5), d.range(-1.0, 1.0), d.range(-1.0, 1.0)],
        stiffness: [d.pick(&gains), d.pick(&gains), d.pick(&gains)],
        damping: d.pick(&[0.0, 0.5, 2.0]),
        turn: [0.0; 3],
        relative: false,
        hold: None,
    }
}

fn random_q(d: &mut Draw) -> [[f32; 3]; 3] {
    core::array::from_fn(|_| core::array::from_fn(|j| d.range(RANGES[j].0, RANGES[j].1)))
}

fn random_qd(d: &mut Draw, scale: f64) -> [[f32; 3]; 3] {
    core::array::from_fn(|_| core::array::from_fn(|_| d.range(-scale, scale)))
}

/// A plan about world origins only (no object), joints drawn after the
/// fingers.
fn world_plan(label: &'static str, d: &mut Draw, fingers: [FingerPlan; 3]) -> Plan {
    Plan {
        label,
        q: random_q(d),
        qd: random_qd(d, 0.5),
        object: None,
        fingers,
    }
}

fn plans() -> Vec<Plan> {
    let mut d = Draw(0x7719_2026_0016_0001);
    let mut plans = Vec::new();
    let nominal = StanfordJplHandLayout::default().nominal_joint_angles();
    // The twirling snapshot the harness measured first: thumb about the bar
    // centre, finger 1 pushing toward the thumb, finger 2 rolling about
    // finger 1 with its theta set point across the cut.
    let mut first = random_finger(&mut d, Place::Object);
    first.offsets = [0.0; 3];
    plans.push(Plan {
        label: "nominal_still",
        q: nominal,
        qd: [[0.0; 3]; 3],
        object: Some([0.0; 6]),
        fingers: [
            first,
            FingerPlan {
                place: Place::Tip(0),
                ..first
            },
            FingerPlan {
                place: Place::Tip(1),
                ..first
            },
        ],
    });
    // The workspace: joint angles and rates across their ranges, each
    // kind of origin, some frames turned, some damping relative, some holds.
    for i in 0..52 {
        let fingers = core::array::from_fn(|f| {
            let place = match (i + f) % 3 {
                0 => Place::At {
                    r: d.range(0.01, 0.08).into(),
                    theta: d.range(-3.1, 3.1).into(),
                    phi: d.range(0.3, 2.8).into(),
                },
                1 => Place::Tip((f + 1 + (i / 3) % 2) % 3),
                _ => Place::Object,
            };
            let mut plan = random_finger(&mut d, place);
            if i % 4 == 1 {
                plan.turn = [d.range(-1.0, 1.0), d.range(-1.0, 1.0), d.range(-1.0, 1.0)];
            }
            plan.relative = i % 5 == 2;
            if i % 6 == 3 {
                plan.hold = Some([
                    d.range(-1.0, 1.0),
                    d.range(-1.0, 1.0),
                    d.range(-1.0, 1.0),
                    d.range(0.0, 0.05),
                    d.range(0.0, 0.005),
                ]);
            }
            plan
        });
        plans.push(Plan {
            label: "workspace",
            q: random_q(&mut d),
            qd: random_qd(&mut d, 1.0),
            object: Some([
                d.range(-0.01, 0.01),
                d.range(-0.01, 0.01),
                d.range(-0.01, 0.01),
                d.range(-0.05, 0.05),
                d.range(-0.05, 0.05),
                0.0,
            ]),
            fingers,
        });
    }
    // Down to phi = 1 degree from either pole (a world origin straight
    // above or below the fingertip, slightly off the axis).
    for phi_deg in [1.0_f64, 2.0, 5.0, 175.0, 178.0, 179.0] {
        let phi = phi_deg.to_radians();
        let fingers = core::array::from_fn(|_| {
            let place = Place::At {
                r: d.range(0.02, 0.06).into(),
                theta: d.range(-3.0, 3.0).into(),
                phi,
            };
            let mut plan = random_finger(&mut d, place);
            plan.offsets[2] = d.range(-0.02, 0.02).into();
            plan
        });
        plans.push(world_plan("near_pole", &mut d, fingers));
    }
    // Across atan2's cut: the fingertip's theta just either side of +-180
    // degrees and theta_o just across it, a small error the short way.
    for (theta_deg, offset_deg) in [
        (179.5_f64, 1.0_f64),
        (-179.5, -1.0),
        (179.9, 0.3),
        (-179.9, -0.3),
        (178.0, 4.0),
        (-178.0, -4.0),
    ] {
        let fingers = core::array::from_fn(|_| {
            let place = Place::At {
                r: d.range(0.02, 0.06).into(),
                theta: theta_deg.to_radians(),
                phi: d.range(1.2, 1.9).into(),
            };
            let mut plan = random_finger(&mut d, place);
            plan.offsets[1] = offset_deg.to_radians();
            plan.stiffness[1] = 800.0;
            plan
        });
        plans.push(world_plan("atan2_cut", &mut d, fingers));
    }
    // The 5 N force limit active on every finger.
    for _ in 0..4 {
        let fingers = core::array::from_fn(|f| {
            let mut plan = random_finger(
                &mut d,
                if f == 0 {
                    Place::Object
                } else {
                    Place::Tip(f - 1)
                },
            );
            plan.offsets = [0.03, 0.8, 0.5];
            plan.stiffness = [800.0; 3];
            plan
        });
        plans.push(Plan {
            label: "force_limit",
            q: random_q(&mut d),
            qd: random_qd(&mut d, 1.0),
            object: Some([0.0; 6]),
            fingers,
        });
    }
    plans
}

/// The set points, input and text of a plan: origins placed from the f32
/// fingertips the servo will see.
fn realise(plan: &Plan, hand: &HandGeometry) -> String {
    let tips: [Vector3<f32>; 3] =
        core::array::from_fn(|i| hand.fingers[i].kinematics(&plan.q[i]).unwrap().tip);
    let object = plan.object.map(|o| Vector3::new(o[0], o[1], o[2]));
    let flat = |a: &[[f32; 3]; 3]| {
        a.iter()
            .flatten()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut text = format!("q {}\nqd {}\n", flat(&plan.q), flat(&plan.qd));
    match plan.object {
        None => text.push_str("object none\n"),
        Some(o) => writeln!(text, "object {}", o.map(|v| v.to_string()).join(" ")).unwrap(),
    }
    for (i, f) in plan.fingers.iter().enumerate() {
        let turn = Rotation3::new(Vector3::from(f.turn))
            .matrix()
            .map(f64::from);
        let turn = if f.turn == [0.0; 3] {
            Matrix3::identity()
        } else {
            turn
        };
        let tip = v64(&tips[i]);
        let (origin_text, origin) = match f.place {
            Place::At { r, theta, phi } => {
                let u = Vector3::new(phi.sin() * theta.cos(), phi.sin() * theta.sin(), phi.cos());
                let p = (tip + turn.transpose() * (u * r)).map(|v| v as f32);
                (format!("world {} {} {}", p.x, p.y, p.z), v64(&p))
            }
            Place::Tip(j) => (format!("tip {j}"), v64(&tips[j])),
            Place::Object => (
                "object".to_owned(),
                v64(&object.expect("an object estimate")),
            ),
        };
        let r = turn * (origin - tip);
        let (norm, theta, phi) = (r.norm(), r.y.atan2(r.x), r.x.hypot(r.y).atan2(r.z));
        let r_o = (norm + f.offsets[0]).max(0.0) as f32;
        let theta_o = wrap(theta + f.offsets[1]) as f32;
        let phi_o = (phi + f.offsets[2]).clamp(0.0, core::f64::consts::PI) as f32;
        let nums = [
            r_o,
            theta_o,
            phi_o,
            f.bias[0],
            f.bias[1],
            f.bias[2],
            f.stiffness[0],
            f.stiffness[1],
            f.stiffness[2],
            f.damping,
        ];
        write!(
            text,
            "finger {i} {origin_text} setpoint {} turn {} damping {}",
            nums.map(|v| v.to_string()).join(" "),
            f.turn.map(|v| v.to_string()).join(" "),
            if f.relative { "origin" } else { "world" },
        )
        .unwrap();
        if let Some(h) = f.hold {
            write!(text, " hold {}", h.map(|v| v.to_string()).join(" ")).unwrap();
        }
        text.push('\n');
    }
    text
}

/// Bad inputs: each is a case whose expected output is the tick's error.
fn bad_inputs(good: &str) -> Vec<(&'static str, String)> {
    let lines: Vec<&str> = good.lines().collect();
    let replace = |index: usize, from: &str, to: &str| {
        let mut l = lines.clone();
        let changed = l[index].replacen(from, to, 1);
        assert_ne!(changed, l[index], "{from} in {}", l[index]);
        l[index] = &changed;
        l.join("\n") + "\n"
    };
    // Word `at` of line `index` (0 the line's name) set to `to`.
    let word = |index: usize, at: usize, to: &str| {
        let mut words: Vec<&str> = lines[index].split_whitespace().collect();
        words[at] = to;
        let mut l: Vec<String> = lines.iter().map(|s| (*s).to_owned()).collect();
        l[index] = words.join(" ");
        l.join("\n") + "\n"
    };
    // The setpoint's fields sit after the word "setpoint": r_o first.
    let field = |index: usize, which: usize, to: &str| {
        let words: Vec<&str> = lines[index].split_whitespace().collect();
        let at = words.iter().position(|w| *w == "setpoint").unwrap() + 1 + which;
        word(index, at, to)
    };
    vec![
        ("joint_angle_nan", word(0, 5, "NaN")),
        ("joint_rate_inf", word(1, 8, "inf")),
        ("r_o_nan", field(3, 0, "NaN")),
        ("stiffness_negative", field(4, 7, "-200")),
        ("phi_o_beyond_pi", field(5, 2, "3.2")),
        ("damping_inf", field(4, 9, "inf")),
        (
            "origin_own_finger",
            replace(4, "finger 1 tip 2", "finger 1 tip 1"),
        ),
        ("no_object", replace(2, lines[2], "object none")),
    ]
}

/// The case the bad inputs spoil: still, nominal, finger 0 about the
/// object estimate, finger 1 about finger 2's fingertip, finger 2 about a
/// world point.
fn plain_case() -> String {
    let mut d = Draw(1);
    let q = StanfordJplHandLayout::default().nominal_joint_angles();
    let finger = |d: &mut Draw, place| FingerPlan {
        offsets: [0.002, 0.1, 0.05],
        ..random_finger(d, place)
    };
    let plan = Plan {
        label: "plain",
        q,
        qd: [[0.1, -0.1, 0.2]; 3],
        object: Some([0.0; 6]),
        fingers: [
            finger(&mut d, Place::Object),
            finger(&mut d, Place::Tip(2)),
            finger(
                &mut d,
                Place::At {
                    r: 0.04,
                    theta: 1.0,
                    phi: 1.5,
                },
            ),
        ],
    };
    realise(&plan, &HandGeometry::default())
}

/// The whole file: every case's inputs, then its f64 torques or the
/// tick's error. Asserts the host's ticks against them on the way.
fn golden_text() -> String {
    let hand = HandGeometry::default();
    let servo = ForceServo::new(hand, ServoConfig::default()).unwrap();
    let mut text = String::from(
        "# Golden cases of the servo tick (tests/servo_golden.rs writes this file:\n\
         # UPDATE_GOLDEN=1 cargo test --test servo_golden). Inputs, then the f64\n\
         # torques, N m, or the error the tick must give. firmware/run.sh holds\n\
         # the Cortex-M4F's results to it within 1e-5 N m.\n",
    );
    let plans = plans();
    let mut number = 0;
    let mut bodies = Vec::new();
    for plan in &plans {
        bodies.push((plan.label, realise(plan, &hand), true));
    }
    for (label, body) in bad_inputs(&plain_case()) {
        bodies.push((label, body, false));
    }
    let mut numeric = 0;
    for (label, body, expect_ok) in bodies {
        let block = format!("case {number} {label}\n{body}");
        let case = golden::cases(&block).next().unwrap().unwrap();
        assert_eq!((case.number, case.label), (number, label));
        let fast = CheckedSetpoints::new(&case.setpoints).and_then(|c| {
            let mut t = [[0.0; 3]; 3];
            servo.tick_torques(&case.input, &c, &mut t).map(|()| t)
        });
        let slow = servo.tick(&case.input, &case.setpoints);
        text.push_str(&block);
        if expect_ok {
            let reference = tick_f64(&hand, &case.input, &case.setpoints);
            let (fast, slow) = (fast.unwrap(), slow.unwrap().torques());
            for (i, r) in reference.iter().enumerate() {
                let t = r.torques;
                assert!(
                    r.theta_error.abs() < 170f64.to_radians(),
                    "case {number} finger {i}: theta error {}",
                    r.theta_error
                );
                assert!(t.iter().all(|v| v.is_finite()));
                for (which, got) in [
                    ("tick_torques", v64(&Vector3::from(fast[i]))),
                    ("tick", v64(&slow[i])),
                ] {
                    let diff = (got - t).amax();
                    assert!(
                        diff < TOLERANCE_NM,
                        "case {number} {label} finger {i}: {which} {got} vs f64 {t} (diff {diff:e})"
                    );
                }
                writeln!(text, "torque {i}: {:.9} {:.9} {:.9}", t.x, t.y, t.z).unwrap();
            }
            numeric += 1;
        } else {
            let err = slow.expect_err(label);
            let fast_err = fast.expect_err(label);
            // Validated where they enter: a set point's error comes from
            // CheckedSetpoints, a sensor's from the tick; the same words.
            assert_eq!(fast_err.to_string(), err.to_string(), "{label}");
            writeln!(text, "error: {err}").unwrap();
        }
        number += 1;
    }
    assert!(numeric >= 64, "{numeric} numeric cases");
    text
}

#[test]
fn golden_file_is_the_f64_evaluation() {
    let text = golden_text();
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(PATH, &text).unwrap();
    }
    let stored = std::fs::read_to_string(PATH).unwrap_or_default();
    assert!(
        stored == text,
        "firmware/golden.txt differs from what this test computes; \
        if the change is meant, rewrite it with UPDATE_GOLDEN=1 cargo test --test servo_golden"
    );
}

/// The cases reach what they claim: phi within a degree of either pole,
/// theta on both sides of the cut, the limit active, all three kinds of
/// origin, turned frames and holds.
#[test]
fn golden_cases_cover_the_workspace() {
    let hand = HandGeometry::default();
    let text = golden_text();
    let mut phi_min = f64::MAX;
    let mut phi_max = f64::MIN;
    let (mut cut, mut kinds, mut turned, mut holds) = (0, [0; 3], 0, 0);
    let bad: Vec<&str> = bad_inputs(&plain_case()).iter().map(|(l, _)| *l).collect();
    for case in golden::cases(&text).map(Result::unwrap) {
        if bad.contains(&case.label) {
            continue;
        }
        for (i, s) in case.setpoints.iter().enumerate() {
            let tip = v64(&hand.fingers[i]
                .kinematics(&case.input.joint_angles[i])
                .unwrap()
                .tip);
            let origin = match s.origin {
                Origin::World(p) => {
                    kinds[0] += 1;
                    v64(&p)
                }
                Origin::Fingertip(j) => {
                    kinds[1] += 1;
                    v64(&hand.fingers[j]
                        .kinematics(&case.input.joint_angles[j])
                        .unwrap()
                        .tip)
                }
                Origin::ObjectCentre => {
                    kinds[2] += 1;
                    v64(&case.input.object.unwrap().pose.translation.vector)
                }
            };
            let r = s.orientation.matrix().map(f64::from) * (origin - tip);
            let phi = r.x.hypot(r.y).atan2(r.z).to_degrees();
            phi_min = phi_min.min(phi);
            phi_max = phi_max.max(phi);
            let theta = r.y.atan2(r.x).to_degrees();
            if theta.abs() > 178.0 && (f64::from(s.spherical.theta_o).to_degrees() * theta) < 0.0 {
                cut += 1;
            }
            turned += usize::from(s.orientation != Rotation3::identity());
            holds += usize::from(s.distal.is_some());
        }
    }
    assert!(
        phi_min < 1.01 && phi_max > 178.99,
        "phi {phi_min}..{phi_max}"
    );
    assert!(cut >= 6, "{cut} across the cut");
    assert!(kinds.iter().all(|&k| k >= 20), "{kinds:?}");
    assert!(turned >= 10 && holds >= 8, "{turned} turned, {holds} holds");
    assert!(text.matches("force_limit").count() >= 4);
}

/// On the polar axis theta is undefined and the servo takes theta_o: the
/// fast tick hands such a finger to the checked tick, which gives finite
/// torques equal to the f64 evaluation under the same convention, above
/// the fingertip (phi = 0) and below it (phi = pi).
#[test]
fn the_pole_on_its_own() {
    let hand = HandGeometry::default();
    let servo = ForceServo::new(hand, ServoConfig::default()).unwrap();
    let q = StanfordJplHandLayout::default().nominal_joint_angles();
    let input = HandInput::new(q, [[0.1, -0.2, 0.3]; 3]);
    let tips = servo.sense(&input).unwrap().fingertips();
    let theta_o = 0.7_f32;
    let setpoint = |i: usize| {
        let origin = tips[i] + Vector3::new(0.0, 0.0, 0.03);
        FingerSetpoint::new(
            Origin::World(origin),
            twirl::core::spherical::SphericalSetpoint {
                r_o: 0.025,
                theta_o,
                phi_o: 0.2,
                bias: Vector3::new(0.5, 0.2, -0.1),
                stiffness: Vector3::new(200.0, 200.0, 200.0),
                damping: 1.0,
            },
        )
    };
    // Both ticks, to the f64 evaluation and to each other.
    let check = |setpoints: &[FingerSetpoint; 3]| {
        let checked = CheckedSetpoints::new(setpoints).unwrap();
        let mut torques = [[0.0; 3]; 3];
        servo.tick_torques(&input, &checked, &mut torques).unwrap();
        let reference = tick_f64(&hand, &input, setpoints);
        let slow = servo.tick(&input, setpoints).unwrap().torques();
        for i in 0..3 {
            let t = v64(&Vector3::from(torques[i]));
            let diff = (t - reference[i].torques).amax();
            assert!(diff < TOLERANCE_NM, "{t} vs {}", reference[i].torques);
            assert_eq!(Vector3::from(torques[i]), slow[i]);
            assert!(t.iter().all(|v| v.is_finite()));
        }
    };
    let at_pole = [0, 1, 2].map(setpoint);
    check(&at_pole);
    // And below the fingertip (phi = pi).
    check(&at_pole.map(|mut s| {
        if let Origin::World(p) = &mut s.origin {
            p.z -= 0.06;
        }
        s
    }));
}
