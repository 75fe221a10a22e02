//! A rapier3d-only reproduction of the friction defects twirl's simulator
//! ran into, drafted for an upstream report (dimforge/rapier, not yet
//! filed). It uses no twirl code: run it with
//! `cargo run --release -p twirl-sim --example rapier_friction_repro`; it
//! prints a trace per case and a table.
//!
//! A 2R finger (fixed base, two revolute multibody links about z, no
//! gravity) presses its fingertip on the top face (normal +y) of a box with
//! constant joint torques tau = J^T f, f = (ft, -FN, 0): FN = 1 N into the
//! face, ft along it, well inside mu FN = 0.5 N. twirl's solver settings.
//!
//! - B (what keeps rapier2d from being planar mode's default): a
//!   multibody fingertip slides along the face while its penetration is
//!   corrected. Starting 0.1 mm deep (B1) it slides 15 mm/s for about 10
//!   ms, 114 um, with 0.001 N of friction; a free rigid body (B9) does not
//!   slide; one link on a dynamic box (D1) is the smallest case. Zero
//!   stabilization iterations or friction in the biased pass stop it only
//!   with contact recycling off (B6, B7, D2).
//! - C: after a step a link's `RigidBody` velocity is the biased sweep's,
//!   not the chain's (B1: angvel 0.207 rad/s, generalized velocity 0), so
//!   slip read from `velocity_at_point` is wrong; twirl reads it from poses.
//! - A: a tangent direction in which neither body can move (a planar
//!   chain on a fixed box: z) takes the whole friction budget, none is
//!   left in the plane (A1-A3); a rigid ball with z translation locked gets
//!   no friction at all (A6, A7). twirl's planar scene leaves the bar's z
//!   translation free for this reason.
//!
//! Draft title: "Multibody contact slides tangentially while its
//! penetration is corrected (friction skipped in the biased pass); link
//! RigidBody velocities keep the bias velocity", and a second one,
//! "Friction vanishes, or goes entirely into a locked direction, when a
//! contact tangent has no mobility".
use rapier3d::prelude::*;

const L: [f32; 2] = [0.05, 0.04]; // link lengths, m
const Q: [f32; 2] = [-core::f32::consts::FRAC_PI_6, -0.8727]; // joint angles, rad (-30, -50 deg)
const R: f32 = 0.005; // fingertip radius, m
const MASS: [f32; 2] = [0.02, 0.01]; // link masses, kg
const FN: f32 = 1.0; // N
const MU: f32 = 0.5;

#[derive(Clone, Copy, Default)]
struct Case {
    ft: f32,            // tangential load, N
    pen0: f32,          // initial penetration of the fingertip into the face, m
    capsule: bool,      // capsule lying flat on the face along z (line contact) instead of a ball
    no_stab: bool,      // num_internal_stabilization_iterations = 0
    fib: bool,          // friction_in_bias_pass = true
    no_recycling: bool, // contact_recycling = false
    abduct: bool,       // extra base joint about x (angle 0, no torque): the tip can move along z
    dynamic_box: bool,  // box of 0.05 kg (x, y rotations locked) held by -f at the contact
    rigid: bool,        // no multibody: the ball on a free body (rotations locked) pushed by f
    lock_z: bool,       // the rigid body's translation along z locked too
    coulomb: bool,      // friction_model = FrictionModel::Coulomb
    one_link: bool,     // only link 1 (at -60 deg), the fingertip at its end
}

struct Scene {
    w: PhysicsWorld,
    box_b: RigidBodyHandle,
    box_c: ColliderHandle,
    tip_b: RigidBodyHandle,
    tip_c: ColliderHandle,
    center: Vector,
}

fn build(c: Case) -> Scene {
    let mut w = PhysicsWorld::new();
    w.gravity = Vector::ZERO;
    let soft = SpringCoefficients::new(300.0, 1.0);
    w.integration_parameters = IntegrationParameters {
        dt: 1e-3,
        contact_softness: soft,
        static_contact_softness: soft,
        num_solver_iterations: 4,
        num_internal_pgs_iterations: 1,
        num_internal_stabilization_iterations: if c.no_stab { 0 } else { 1 },
        normalized_prediction_distance: 2e-4 / 0.01,
        length_unit: 0.01,
        friction_in_bias_pass: c.fib,
        contact_recycling: !c.no_recycling,
        friction_model: if c.coulomb {
            FrictionModel::Coulomb
        } else {
            FrictionModel::Simplified
        },
        ..IntegrationParameters::default()
    };
    let shape = if c.capsule {
        ColliderBuilder::capsule_z(0.01, R)
    } else {
        ColliderBuilder::ball(R)
    };
    let f = Vector::new(c.ft, -FN, 0.0);
    let dyn_body = |mp| {
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .additional_mass_properties(mp)
    };
    let (tip_b, center) = if c.rigid {
        let b = w.insert_body(
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .locked_axes(
                    LockedAxes::ROTATION_LOCKED
                        | if c.lock_z {
                            LockedAxes::TRANSLATION_LOCKED_Z
                        } else {
                            LockedAxes::empty()
                        },
                )
                .additional_mass(MASS[1]),
        );
        w.bodies[b].add_force(f, true);
        (b, Vector::ZERO)
    } else {
        let mut parent = w.insert_body(RigidBodyBuilder::fixed());
        let mut root = None;
        if c.abduct {
            let body = w.insert_body(dyn_body(MassProperties::new(
                Vector::ZERO,
                0.01,
                Vector::splat(1e-6),
            )));
            root =
                w.multibody_joints
                    .insert(parent, body, RevoluteJointBuilder::new(Vector::X), true);
            parent = body;
        }
        let mut links = vec![parent];
        let nl = if c.one_link { 1 } else { 2 };
        for j in 0..nl {
            let i = MASS[j] * L[j] * L[j] / 12.0;
            let body = w.insert_body(dyn_body(MassProperties::new(
                Vector::X * (L[j] / 2.0),
                MASS[j],
                Vector::new(1e-7, i, i),
            )));
            let anchor = if j == 0 {
                Vector::ZERO
            } else {
                Vector::X * L[0]
            };
            let joint = RevoluteJointBuilder::new(Vector::Z)
                .local_anchor1(anchor)
                .contacts_enabled(false);
            let h = w
                .multibody_joints
                .insert(parent, body, joint, true)
                .unwrap();
            root.get_or_insert(h);
            links.push(body);
            parent = body;
        }
        // Pose the chain at Q, at rest: forward kinematics, then the link bodies.
        let (mb, _) = w.multibody_joints.get_mut(root.unwrap()).unwrap();
        mb.forward_kinematics(&w.bodies, true);
        let mut disp = vec![0.0; mb.ndofs()];
        let skip = 1 + c.abduct as usize;
        for (k, link) in mb.links().enumerate().skip(skip) {
            disp[link.assembly_id()] = if c.one_link {
                -core::f32::consts::FRAC_PI_3
            } else {
                Q[k - skip]
            };
        }
        mb.apply_displacements(&disp);
        mb.damping_mut().fill(1e-3);
        mb.armature_mut().fill(1e-5);
        mb.forward_kinematics(&w.bodies, false);
        mb.update_rigid_bodies(&mut w.bodies, true);
        // Joint torques tau_j = z . ((p - o_j) x f) at the contact p: +tau on the link, -tau on its parent.
        let p = w.bodies[links[nl]]
            .position()
            .transform_point(Vector::X * L[nl - 1])
            - Vector::Y * R;
        for j in 1..=nl {
            let tau = (p - w.bodies[links[j]].translation()).cross(f).z;
            w.bodies[links[j]].add_torque(Vector::Z * tau, true);
            w.bodies[links[j - 1]].add_torque(-Vector::Z * tau, true);
        }
        (links[nl], Vector::X * L[nl - 1])
    };
    let tip_c = w.insert_collider(
        shape.translation(center).density(0.0).friction(MU),
        Some(tip_b),
    );
    // The box's top face touches the fingertip's lowest point p.
    let p = w.bodies[tip_b].position().transform_point(center) - Vector::Y * R;
    let box_body = if c.dynamic_box {
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .locked_axes(LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y)
    } else {
        RigidBodyBuilder::fixed()
    };
    let box_b = w.insert_body(box_body.translation(p - Vector::Y * (0.01 - c.pen0)));
    let box_c = w.insert_collider(
        ColliderBuilder::cuboid(0.05, 0.01, 0.05)
            .mass(0.05)
            .friction(MU),
        Some(box_b),
    );
    if c.dynamic_box {
        w.bodies[box_b].add_force_at_point(-f, p, true);
    }
    Scene {
        w,
        box_b,
        box_c,
        tip_b,
        tip_c,
        center,
    }
}

/// Normal force (N), friction on the tip (world, N), contact points.
fn contact(s: &Scene) -> (f32, Vector, usize) {
    let (mut n, mut t, mut pts) = (0.0, Vector::ZERO, 0);
    let ip = &s.w.integration_parameters;
    let Some(pair) = s.w.narrow_phase.contact_pair(s.box_c, s.tip_c) else {
        return (0.0, t, 0);
    };
    for m in pair.solver_manifolds() {
        for pt in m.points.iter().filter(|pt| pt.data.impulse > 0.0) {
            // Not every solver path keeps the step's total friction impulse: use the last
            // substep's world-frame impulse (on collider 1) times the substep count.
            t += pt.data.warmstart_tangent_world * ip.num_solver_iterations as f32;
            n += pt.data.impulse;
            pts += 1;
        }
    }
    if pair.collider1 == s.box_c {
        t = -t;
    }
    (n / ip.dt, t / ip.dt, pts)
}

fn run(name: &str, c: Case) -> String {
    let mut s = build(c);
    println!(
        "\n== {name}\n  t_ms      N  F_t,x  F_t,z  contact_x_um  slipped_um  slip_mm/s  v_rb_x_mm/s  w_rb  w_gen  pts"
    );
    let dt = s.w.integration_parameters.dt;
    let (mut max_rate, mut max_v, mut f10) = (0.0f32, 0.0f32, (0.0, 0.0, 0.0));
    // Slip from poses: the step's displacement, relative to the box, of the fingertip's material
    // point that was at the contact at the step's start (rolling does not count).
    let contact_at =
        |s: &Scene| s.w.bodies[s.tip_b].position().transform_point(s.center) - Vector::Y * R;
    let rel =
        |s: &Scene| s.w.bodies[s.box_b].position().inverse() * *s.w.bodies[s.tip_b].position();
    let (p0, mut dist) = (contact_at(&s), 0.0f32);
    for step in 1..=300 {
        let (before, material) = (
            rel(&s),
            s.w.bodies[s.tip_b]
                .position()
                .inverse_transform_point(contact_at(&s)),
        );
        s.w.step();
        let (n, t, pts) = contact(&s);
        let d = rel(&s).transform_point(material) - before.transform_point(material);
        let rate = Vector::new(d.x, 0.0, d.z).length() / dt;
        dist += rate * dt;
        // What rapier reports as the link's velocity, and the multibody's own (generalized) one.
        let tip = &s.w.bodies[s.tip_b];
        let at = tip.position().transform_point(s.center) - Vector::Y * R;
        let v = tip.velocity_at_point(at) - s.w.bodies[s.box_b].velocity_at_point(at);
        let w_gen: f32 =
            s.w.multibody_joints
                .rigid_body_link(s.tip_b)
                .map_or(0.0, |l| {
                    s.w.multibody_joints[l.multibody]
                        .generalized_velocity()
                        .iter()
                        .skip(c.abduct as usize)
                        .sum()
                });
        (max_rate, max_v) = (
            max_rate.max(rate),
            max_v.max(Vector::new(v.x, 0.0, v.z).length()),
        );
        if step == 10 {
            f10 = (n, t.x, t.z);
        }
        if step <= 3 || step % 10 == 0 {
            let moved = (contact_at(&s) - p0) * 1e6;
            println!(
                "{step:>6} {n:>6.3} {:>6.3} {:>6.3} {:>12.1} {:>10.2} {:>10.2} {:>12.2} {:>6.3} {:>6.3} {pts:>4}",
                t.x,
                t.z,
                moved.x,
                dist * 1e6,
                rate * 1e3,
                v.x * 1e3,
                tip.angvel().z,
                w_gen
            );
        }
    }
    format!(
        "| {name} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} | {:.1} |",
        f10.0,
        f10.1,
        f10.2,
        max_rate * 1e3,
        max_v * 1e3,
        dist * 1e6
    )
}

fn main() {
    let ball = Case {
        abduct: true,
        pen0: 1e-4,
        ..Case::default()
    };
    let planar = Case {
        ft: 0.2,
        ..Case::default()
    };
    let cases = [
        ("A1 planar 2R, fixed box, ball, ft 0.2 N", planar),
        (
            "A2 planar 2R, fixed box, capsule, ft 0.2 N",
            Case {
                capsule: true,
                ..planar
            },
        ),
        (
            "A3 planar 2R, fixed box, ball, ft 0.2 N, no stab.",
            Case {
                no_stab: true,
                ..planar
            },
        ),
        (
            "A4 abduction+2R, fixed box, ball, ft 0.2 N",
            Case {
                abduct: true,
                ..planar
            },
        ),
        (
            "A5 planar 2R, dynamic box, ball, ft 0.2 N",
            Case {
                dynamic_box: true,
                ..planar
            },
        ),
        (
            "A6 rigid body, z translation locked, ball, ft 0.2 N",
            Case {
                rigid: true,
                lock_z: true,
                ..planar
            },
        ),
        (
            "A7 = A6, FrictionModel::Coulomb",
            Case {
                rigid: true,
                lock_z: true,
                coulomb: true,
                ..planar
            },
        ),
        (
            "A8 = A1, FrictionModel::Coulomb",
            Case {
                coulomb: true,
                ..planar
            },
        ),
        ("B1 abduction+2R, ball, pen0 0.1 mm", ball),
        (
            "B2 abduction+2R, capsule, pen0 0.1 mm",
            Case {
                capsule: true,
                ..ball
            },
        ),
        (
            "B3 abduction+2R, ball, pen0 0.1 mm, no stab.",
            Case {
                no_stab: true,
                ..ball
            },
        ),
        (
            "B4 abduction+2R, ball, pen0 0.1 mm, friction_in_bias_pass",
            Case { fib: true, ..ball },
        ),
        (
            "B5 = B1, contact_recycling off",
            Case {
                no_recycling: true,
                ..ball
            },
        ),
        (
            "B6 = B3, contact_recycling off",
            Case {
                no_stab: true,
                no_recycling: true,
                ..ball
            },
        ),
        (
            "B7 = B4, contact_recycling off",
            Case {
                fib: true,
                no_recycling: true,
                ..ball
            },
        ),
        (
            "B8 planar 2R, dynamic box, ball, pen0 0.1 mm",
            Case {
                abduct: false,
                dynamic_box: true,
                ..ball
            },
        ),
        (
            "B9 rigid body, ball, pen0 0.1 mm",
            Case {
                rigid: true,
                ..ball
            },
        ),
        (
            "C1 abduction+2R, capsule, touching, ft 0.2 N (ball: A4)",
            Case {
                pen0: 0.0,
                ft: 0.2,
                capsule: true,
                ..ball
            },
        ),
        (
            "C2 abduction+2R, ball, pen0 0.1 mm, ft 0.2 N",
            Case { ft: 0.2, ..ball },
        ),
        (
            "C3 abduction+2R, capsule, pen0 0.1 mm, ft 0.2 N",
            Case {
                ft: 0.2,
                capsule: true,
                ..ball
            },
        ),
        (
            "D1 one link, dynamic box, ball, pen0 0.1 mm",
            Case {
                one_link: true,
                abduct: false,
                dynamic_box: true,
                ..ball
            },
        ),
        (
            "D2 = D1, no stab., contact_recycling off",
            Case {
                one_link: true,
                abduct: false,
                dynamic_box: true,
                no_stab: true,
                no_recycling: true,
                ..ball
            },
        ),
    ];
    let rows: Vec<String> = cases.iter().map(|(name, c)| run(name, *c)).collect();
    println!(
        "\n| case | N at 10 ms (N) | friction x at 10 ms (N) | friction z at 10 ms (N) | max slip speed, poses (mm/s) | max slip speed, link velocity (mm/s) | slipped in 0.3 s (um) |\n|---|---|---|---|---|---|---|"
    );
    rows.iter().for_each(|r| println!("{r}"));
}
