//! The yardstick for the servo tick's speed: eqs 14-20 for three fingers
//! written the plain way a user would, in f32 over arrays, with libm's
//! trigonometry and square root and one finiteness check of the result.
//!
//! Same equations and conventions as twirl-servo's `ForceServo::tick`:
//! forward kinematics of each finger from its data (`FingerGeometry`'s
//! chain, `R_i = Rot(R_{i-1} axis_i, q_i) R_{i-1}`, `p_{i+1} = p_i + R_i
//! link_i`, Rodrigues matrices), the Jacobian by cross products, the
//! fingertip velocity `J q'`, r from the fingertip to the origin (a world
//! point or another fingertip), eq 17 by atan2, eq 15 with the theta error
//! wrapped, eq 16, K_s of eq 18 from the components of r, eq 19's damping
//! on the fingertip's world velocity, the force limit, and `tau = J^T F`
//! (eq 20). The spherical frame has the world's axes.
//!
//! Kept unchanged once committed: benches/servo.rs times the servo's tick
//! against it in the same run.

/// One finger as plain arrays (world, m): the data of a `FingerGeometry`.
#[derive(Debug, Clone, Copy)]
pub struct Finger {
    /// Joint 1's position.
    pub base_position: [f32; 3],
    /// World from base, row-major.
    pub base_rotation: [[f32; 3]; 3],
    /// Each joint's unit axis, in the frame before the joint at zero angles.
    pub axes: [[f32; 3]; 3],
    /// Each joint's link vector, likewise.
    pub links: [[f32; 3]; 3],
}

/// Where a finger's spherical origin sits.
#[derive(Debug, Clone, Copy)]
pub enum Origin {
    /// A world point, m.
    World([f32; 3]),
    /// Another finger's fingertip.
    Fingertip(usize),
}

/// One finger's set point (eqs 15-16, 19).
#[derive(Debug, Clone, Copy)]
pub struct Setpoint {
    /// The spherical origin.
    pub origin: Origin,
    /// r_o m, theta_o rad, phi_o rad.
    pub target: [f32; 3],
    /// F_o (r, theta, phi), N.
    pub bias: [f32; 3],
    /// (k_r, k_theta, k_phi), N/m.
    pub stiffness: [f32; 3],
    /// k_v, N s/m.
    pub damping: f32,
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn mat_vec(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

fn mat_mul(a: &[[f32; 3]; 3], b: &[[f32; 3]; 3]) -> [[f32; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    m
}

/// Rotation by `angle` about unit axis `a` (Rodrigues).
fn rotation(a: [f32; 3], angle: f32) -> [[f32; 3]; 3] {
    let (s, c) = (libm::sinf(angle), libm::cosf(angle));
    let t = 1.0 - c;
    let [x, y, z] = a;
    [
        [c + t * x * x, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, c + t * y * y, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, c + t * z * z],
    ]
}

/// Forward kinematics: the tip (world, m) and the Jacobian (row-major,
/// m/rad).
fn kinematics(finger: &Finger, q: &[f32; 3]) -> ([f32; 3], [[f32; 3]; 3]) {
    let mut r = finger.base_rotation;
    let mut p = finger.base_position;
    let mut joint_positions = [[0.0; 3]; 3];
    let mut joint_axes = [[0.0; 3]; 3];
    for i in 0..3 {
        let axis = mat_vec(&r, finger.axes[i]);
        joint_positions[i] = p;
        joint_axes[i] = axis;
        r = mat_mul(&rotation(axis, q[i]), &r);
        let step = mat_vec(&r, finger.links[i]);
        p = [p[0] + step[0], p[1] + step[1], p[2] + step[2]];
    }
    let mut jacobian = [[0.0; 3]; 3];
    for i in 0..3 {
        let d = [
            p[0] - joint_positions[i][0],
            p[1] - joint_positions[i][1],
            p[2] - joint_positions[i][2],
        ];
        let column = cross(joint_axes[i], d);
        for row in 0..3 {
            jacobian[row][i] = column[row];
        }
    }
    (p, jacobian)
}

/// Eqs 14-19 for one fingertip: the Cartesian force, N.
fn spherical_force(tip: [f32; 3], velocity: [f32; 3], origin: [f32; 3], s: &Setpoint) -> [f32; 3] {
    use core::f32::consts::{PI, TAU};
    let r = [origin[0] - tip[0], origin[1] - tip[1], origin[2] - tip[2]];
    let r_xy = libm::sqrtf(r[0] * r[0] + r[1] * r[1]);
    let norm = libm::sqrtf(r_xy * r_xy + r[2] * r[2]);
    let theta = libm::atan2f(r[1], r[0]);
    let phi = libm::atan2f(r_xy, r[2]);
    let mut d_theta = theta - s.target[1];
    while d_theta > PI {
        d_theta -= TAU;
    }
    while d_theta <= -PI {
        d_theta += TAU;
    }
    let d_phi = phi - s.target[2];
    let error = [
        norm - s.target[0],
        norm * (r_xy / norm) * d_theta,
        norm * d_phi,
    ];
    let f = [
        s.bias[0] + s.stiffness[0] * error[0],
        s.bias[1] + s.stiffness[1] * error[1],
        s.bias[2] + s.stiffness[2] * error[2],
    ];
    let (sp, cp) = (r_xy / norm, r[2] / norm);
    let (st, ct) = (r[1] / r_xy, r[0] / r_xy);
    let k_s = [
        [sp * ct, -st, ct * cp],
        [sp * st, ct, st * cp],
        [cp, 0.0, -sp],
    ];
    let force = mat_vec(&k_s, f);
    [
        force[0] - s.damping * velocity[0],
        force[1] - s.damping * velocity[1],
        force[2] - s.damping * velocity[2],
    ]
}

/// One three-finger tick: joint torques (N m), or `None` if any came out
/// NaN or infinite.
pub fn tick(
    fingers: &[Finger; 3],
    q: &[[f32; 3]; 3],
    q_dot: &[[f32; 3]; 3],
    setpoints: &[Setpoint; 3],
    max_force_n: f32,
) -> Option<[[f32; 3]; 3]> {
    let mut tips = [[0.0; 3]; 3];
    let mut jacobians = [[[0.0; 3]; 3]; 3];
    for i in 0..3 {
        (tips[i], jacobians[i]) = kinematics(&fingers[i], &q[i]);
    }
    let mut torques = [[0.0; 3]; 3];
    for i in 0..3 {
        let s = &setpoints[i];
        let origin = match s.origin {
            Origin::World(p) => p,
            Origin::Fingertip(j) => tips[j],
        };
        let velocity = mat_vec(&jacobians[i], q_dot[i]);
        let mut force = spherical_force(tips[i], velocity, origin, s);
        let norm = libm::sqrtf(force[0] * force[0] + force[1] * force[1] + force[2] * force[2]);
        if norm > max_force_n {
            let scale = max_force_n / norm;
            force = [force[0] * scale, force[1] * scale, force[2] * scale];
        }
        let j = &jacobians[i];
        for k in 0..3 {
            torques[i][k] = j[0][k] * force[0] + j[1][k] * force[1] + j[2][k] * force[2];
        }
    }
    torques
        .iter()
        .flatten()
        .all(|t| t.is_finite())
        .then_some(torques)
}
