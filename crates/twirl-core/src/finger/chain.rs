//! Forward kinematics in closed form for the project's two finger layouts:
//! the servo tick's fast path.

use nalgebra::{Matrix3, Vector3};

use super::geometry::FingerGeometry;
use crate::trig::sin_cos_bounded;

/// A finger's forward kinematics and Jacobian in closed form, for the two
/// layouts the constructors build ([`FingerGeometry::stanford_jpl`],
/// [`FingerGeometry::planar`]).
///
/// The chain of [`FingerGeometry`] (`R_i = R_{i-1} Rot(axis_i, q_i)`,
/// `p_{i+1} = p_i + R_i link_i`) is the same; with its axes and links along
/// the base frame's x, y and z the rotations multiply out. In the base frame,
/// with `c_i = cos q_i`, `s_i = sin q_i` and `c_23 = cos(q2 + q3)`:
///
/// ```text
/// Stanford/JPL (joint 1 about x, joints 2 and 3 about y, links along x):
///   rho = l2 s2 + lf s23,  u = l2 c2 + lf c23
///   tip = (k + u, s1 rho, -c1 rho)
///   J   = | 0        -rho      -lf s23    |
///         | c1 rho    s1 u      s1 lf c23 |
///         | s1 rho   -c1 u     -c1 lf c23 |
/// Planar (all axes along z, links along x; c_1i = cos(q1 + .. + qi)):
///   tip = sum_i l_i (c_1i, s_1i, 0),  J column i = z x (tip - p_i)
/// ```
///
/// Three sines and cosines and a few dozen products, against the generic
/// chain's three 3x3 matrix products. World vectors follow by the base
/// rotation: `J_world q' = R_0 (J q')` and `J_world^T F = J^T (R_0^T F)`,
/// so the world Jacobian is never formed. Equal to
/// [`FingerGeometry::kinematics`] up to rounding (tests/finger_kinematics.rs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerChain {
    base_position: Vector3<f32>,
    base_rotation: BaseRotation,
    form: Form,
}

/// `R_0`, kept in the form that costs least to apply.
#[derive(Debug, Clone, Copy, PartialEq)]
enum BaseRotation {
    /// Any rotation.
    General(Matrix3<f32>),
    /// The Stanford/JPL layout's ([`crate::finger::StanfordJplHandLayout`]):
    /// base x along world -z (the distal link hanging down at the nominal
    /// posture), base z along a horizontal `-n = (-n_x, -n_y, 0)`, so
    /// `R_0` has the columns `(0, 0, -1)`, `(n_y, -n_x, 0)` and
    /// `(-n_x, -n_y, 0)`: four products a turn instead of nine.
    PadHorizontal { nx: f32, ny: f32 },
}

impl BaseRotation {
    /// The cheapest form that is `m` exactly.
    fn of(m: &Matrix3<f32>) -> Self {
        let (nx, ny) = (-m.m13, -m.m23);
        let pad_horizontal = m.m11 == 0.0
            && m.m21 == 0.0
            && m.m31 == -1.0
            && m.m12 == ny
            && m.m22 == -nx
            && m.m32 == 0.0
            && m.m33 == 0.0;
        if pad_horizontal {
            Self::PadHorizontal { nx, ny }
        } else {
            Self::General(*m)
        }
    }

    /// `R_0 v`.
    #[inline(always)]
    fn apply(&self, v: &Vector3<f32>) -> Vector3<f32> {
        match *self {
            Self::General(m) => rotate(&m, v),
            Self::PadHorizontal { nx, ny } => {
                Vector3::new(ny * v.y - nx * v.z, -(nx * v.y + ny * v.z), -v.x)
            }
        }
    }

    /// `R_0^T v`.
    #[inline(always)]
    fn apply_inverse(&self, v: &Vector3<f32>) -> Vector3<f32> {
        match *self {
            Self::General(m) => rotate_back(&m, v),
            Self::PadHorizontal { nx, ny } => {
                Vector3::new(-v.z, ny * v.x - nx * v.y, -(nx * v.x + ny * v.y))
            }
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Form {
    /// Knuckle k, middle link l2, contact length lf, m.
    StanfordJpl {
        knuckle: f32,
        middle: f32,
        contact: f32,
    },
    /// l1, l2, l3, m.
    Planar { links: [f32; 3] },
}

/// One posture of a [`FingerChain`]: the fingertip in the world, and what
/// the Jacobian and the distal link's direction are made of, in the base
/// frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainPosture {
    /// The nominal contact (the servo's fingertip), world, m.
    pub tip: Vector3<f32>,
    local: Local,
}

/// The Jacobian's factors, kept as the closed form gives them (no zero
/// entries stored, no world-frame product formed).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Local {
    /// sin and cos of q1 and of q2 + q3, rho and u (see [`FingerChain`]).
    StanfordJpl {
        s1: f32,
        c1: f32,
        s23: f32,
        c23: f32,
        rho: f32,
        u: f32,
    },
    /// Joint i to the tip, (x, y) for i = 1, 2, 3, and the distal
    /// direction's (cos, sin).
    Planar { d: [[f32; 2]; 3], distal: [f32; 2] },
}

/// `v` is `(a, 0, 0)` exactly.
fn along_x(v: &Vector3<f32>) -> Option<f32> {
    (v.y == 0.0 && v.z == 0.0).then_some(v.x)
}

impl FingerChain {
    /// The closed form of `finger`, or `None` when its joints are not laid
    /// out as one of the two constructors lays them (axes exactly along the
    /// base frame's axes, links along its x): such a finger keeps the
    /// generic [`FingerGeometry::kinematics`].
    ///
    /// Checks the layout only; [`FingerGeometry::validate`] the rest.
    pub fn new(finger: &FingerGeometry) -> Option<Self> {
        let [j1, j2, j3] = &finger.joints;
        let links = [along_x(&j1.link)?, along_x(&j2.link)?, along_x(&j3.link)?];
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        let form = if j1.axis == x && j2.axis == y && j3.axis == y {
            Form::StanfordJpl {
                knuckle: links[0],
                middle: links[1],
                contact: links[2],
            }
        } else if j1.axis == z && j2.axis == z && j3.axis == z {
            Form::Planar { links }
        } else {
            return None;
        };
        Some(Self {
            base_position: finger.base_position,
            base_rotation: BaseRotation::of(finger.base_rotation.matrix()),
            form,
        })
    }

    /// The posture at joint angles `q` (rad), unchecked: the caller bounds
    /// `|q_i| <= trig::REDUCTION_LIMIT` (NaN or larger angles give NaN or
    /// wrong numbers, never a panic).
    #[inline(always)]
    pub fn posture(&self, q: &[f32; 3]) -> ChainPosture {
        let (tip, local) = match self.form {
            Form::StanfordJpl {
                knuckle,
                middle,
                contact,
            } => {
                let (s1, c1) = sin_cos_bounded(q[0]);
                let (s2, c2) = sin_cos_bounded(q[1]);
                let (s23, c23) = sin_cos_bounded(q[1] + q[2]);
                let rho = middle * s2 + contact * s23;
                let u = middle * c2 + contact * c23;
                let tip = Vector3::new(knuckle + u, s1 * rho, -c1 * rho);
                (
                    tip,
                    Local::StanfordJpl {
                        s1,
                        c1,
                        s23,
                        c23,
                        rho,
                        u,
                    },
                )
            }
            Form::Planar {
                links: [l1, l2, l3],
            } => {
                let (s1, c1) = sin_cos_bounded(q[0]);
                let (s12, c12) = sin_cos_bounded(q[0] + q[1]);
                let (s123, c123) = sin_cos_bounded(q[0] + q[1] + q[2]);
                let d3 = [l3 * c123, l3 * s123];
                let d2 = [d3[0] + l2 * c12, d3[1] + l2 * s12];
                let d1 = [d2[0] + l1 * c1, d2[1] + l1 * s1];
                (
                    Vector3::new(d1[0], d1[1], 0.0),
                    Local::Planar {
                        d: [d1, d2, d3],
                        distal: [c123, s123],
                    },
                )
            }
        };
        ChainPosture {
            tip: self.base_position + self.in_world(&tip),
            local,
        }
    }

    /// The Jacobian `d tip / d q` in the base frame, m/rad.
    pub fn jacobian(&self, posture: &ChainPosture) -> Matrix3<f32> {
        match (posture.local, self.form) {
            (
                Local::StanfordJpl {
                    s1,
                    c1,
                    s23,
                    c23,
                    rho,
                    u,
                },
                Form::StanfordJpl { contact, .. },
            ) => {
                let (ls, lc) = (contact * s23, contact * c23);
                #[rustfmt::skip]
                let j = Matrix3::new(
                    0.0, -rho, -ls,
                    c1 * rho, s1 * u, s1 * lc,
                    s1 * rho, -c1 * u, -c1 * lc,
                );
                j
            }
            (Local::Planar { d, .. }, _) => {
                #[rustfmt::skip]
                let j = Matrix3::new(
                    -d[0][1], -d[1][1], -d[2][1],
                    d[0][0], d[1][0], d[2][0],
                    0.0, 0.0, 0.0,
                );
                j
            }
            // A posture of another chain: no closed form applies.
            _ => Matrix3::from_element(f32::NAN),
        }
    }

    /// The fingertip's world velocity `J q'` (m/s) for joint rates `q_dot`
    /// (rad/s).
    #[inline(always)]
    pub fn tip_velocity(&self, posture: &ChainPosture, q_dot: &[f32; 3]) -> Vector3<f32> {
        self.in_world(&self.tip_velocity_in_base(posture, q_dot))
    }

    /// [`Self::tip_velocity`] in the finger's base frame, `R_0^T J q'`.
    #[inline(always)]
    pub fn tip_velocity_in_base(&self, posture: &ChainPosture, q_dot: &[f32; 3]) -> Vector3<f32> {
        let [w1, w2, w3] = *q_dot;
        match posture.local {
            Local::StanfordJpl {
                s1,
                c1,
                s23,
                c23,
                rho,
                u,
            } => {
                let lf = self.contact_length();
                let w = u * w2 + lf * c23 * w3;
                Vector3::new(
                    -(rho * w2 + lf * s23 * w3),
                    c1 * rho * w1 + s1 * w,
                    s1 * rho * w1 - c1 * w,
                )
            }
            Local::Planar { d, .. } => {
                let x = d[0][0] * w1 + d[1][0] * w2 + d[2][0] * w3;
                let y = d[0][1] * w1 + d[1][1] * w2 + d[2][1] * w3;
                Vector3::new(-y, x, 0.0)
            }
        }
    }

    /// Eq. 20 at this posture: `tau = J^T F` (N m) for a world force `F`
    /// (N), unchecked.
    #[inline(always)]
    pub fn joint_torques(&self, posture: &ChainPosture, force: &Vector3<f32>) -> Vector3<f32> {
        self.joint_torques_in_base(posture, &self.to_base(force))
    }

    /// [`Self::joint_torques`] for a force `g` given in the finger's base
    /// frame, `R_0^T F`.
    #[inline(always)]
    pub fn joint_torques_in_base(&self, posture: &ChainPosture, g: &Vector3<f32>) -> Vector3<f32> {
        match posture.local {
            Local::StanfordJpl {
                s1,
                c1,
                s23,
                c23,
                rho,
                u,
            } => {
                let lf = self.contact_length();
                let across = s1 * g.y - c1 * g.z;
                Vector3::new(
                    rho * (c1 * g.y + s1 * g.z),
                    u * across - rho * g.x,
                    lf * (c23 * across - s23 * g.x),
                )
            }
            Local::Planar { d, .. } => Vector3::new(
                d[0][0] * g.y - d[0][1] * g.x,
                d[1][0] * g.y - d[1][1] * g.x,
                d[2][0] * g.y - d[2][1] * g.x,
            ),
        }
    }

    /// A moment on the distal link as joint torques, `W^T M` (N m), for
    /// the moment `M = k (d x target) - b w` of a distal hold: `d` the
    /// distal link's direction, `w = W q'` its angular velocity, `W` the
    /// angular Jacobian (its columns the joint axes), `target` (unit,
    /// world), `k` (N m/rad) and `b` (N m s/rad). In the base frame, where
    /// the axes are x and (0, c1, s1) (planar: all z), so the products
    /// with their zeros are never formed.
    #[inline(always)]
    pub fn distal_hold_torques(
        &self,
        posture: &ChainPosture,
        q_dot: &[f32; 3],
        target: &Vector3<f32>,
        k: f32,
        b: f32,
    ) -> Vector3<f32> {
        let t = self.to_base(target);
        let [w1, w2, w3] = *q_dot;
        match posture.local {
            Local::StanfordJpl {
                s1, c1, s23, c23, ..
            } => {
                // d = (c23, s1 s23, -c1 s23); w = (w1, c1 w23, s1 w23); the
                // hinge axes (0, c1, s1). W^T M is then (M_x, a . M, a . M)
                // with a . M multiplied out, c1^2 + s1^2 = 1:
                //   M_x   = k s23 (c1 t_y + s1 t_z) - b w1
                //   a . M = k (c23 (s1 t_y - c1 t_z) - s23 t_x) - b w23
                let across = s1 * t.y - c1 * t.z;
                let along = c1 * t.y + s1 * t.z;
                let m_x = k * (s23 * along) - b * w1;
                let hinge = k * (c23 * across - s23 * t.x) - b * (w2 + w3);
                Vector3::new(m_x, hinge, hinge)
            }
            Local::Planar { distal: [c, s], .. } => {
                // d = (c, s, 0), w = (0, 0, w1 + w2 + w3): only M_z turns
                // the joints.
                let m_z = k * (c * t.y - s * t.x) - b * (w1 + w2 + w3);
                Vector3::new(m_z, m_z, m_z)
            }
        }
    }

    /// l_f for the Stanford/JPL form (0 for the planar, which never asks).
    #[inline(always)]
    fn contact_length(&self) -> f32 {
        match self.form {
            Form::StanfordJpl { contact, .. } => contact,
            Form::Planar { .. } => 0.0,
        }
    }

    /// A world vector in the finger's base frame, `R_0^T v`.
    #[inline(always)]
    pub fn to_base(&self, v: &Vector3<f32>) -> Vector3<f32> {
        self.base_rotation.apply_inverse(v)
    }

    /// A base-frame vector in the world, `R_0 v`.
    #[inline(always)]
    pub fn in_world(&self, v: &Vector3<f32>) -> Vector3<f32> {
        self.base_rotation.apply(v)
    }
}

/// `m v` for a 3x3 `m`, written out (nalgebra's generic product copies
/// `m` first, which costs more on the M4F; firmware/README.md).
#[inline(always)]
pub fn rotate(m: &Matrix3<f32>, v: &Vector3<f32>) -> Vector3<f32> {
    Vector3::new(
        m.m11 * v.x + m.m12 * v.y + m.m13 * v.z,
        m.m21 * v.x + m.m22 * v.y + m.m23 * v.z,
        m.m31 * v.x + m.m32 * v.y + m.m33 * v.z,
    )
}

/// `m^T v` for a 3x3 `m`, written out: a rotation's inverse.
#[inline(always)]
pub fn rotate_back(m: &Matrix3<f32>, v: &Vector3<f32>) -> Vector3<f32> {
    Vector3::new(
        m.m11 * v.x + m.m21 * v.y + m.m31 * v.z,
        m.m12 * v.x + m.m22 * v.y + m.m32 * v.z,
        m.m13 * v.x + m.m23 * v.y + m.m33 * v.z,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::finger::HandGeometry;

    /// The default hand's base rotations take the four-product form, and
    /// it turns vectors as the matrix does, to rounding; a rotation of
    /// another shape keeps the matrix.
    #[test]
    fn pad_horizontal_form_is_the_matrix() {
        for finger in &HandGeometry::default().fingers {
            let m = finger.base_rotation.matrix();
            let form = BaseRotation::of(m);
            assert!(matches!(form, BaseRotation::PadHorizontal { .. }), "{m}");
            for v in [Vector3::new(1.0, -2.0, 0.5), Vector3::new(-0.3, 0.04, 7.0)] {
                assert!((form.apply(&v) - m * v).amax() < 1e-6);
                assert!((form.apply_inverse(&v) - m.tr_mul(&v)).amax() < 1e-6);
            }
        }
        let turned = nalgebra::Rotation3::from_euler_angles(0.1, 0.2, 0.3);
        assert!(matches!(
            BaseRotation::of(turned.matrix()),
            BaseRotation::General(_)
        ));
    }
}
