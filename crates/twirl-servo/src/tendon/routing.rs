//! The n+1 tendon routing of one finger: tau = A^T T.

use nalgebra::{Matrix3, Matrix3x4, Matrix4x3, Vector3, Vector4};

use super::error::TendonError;

/// Pulley radii of the Stanford/JPL routing, in metres.
///
/// Never published: R3 > R1 > R2 is all the patent's figures show. The
/// defaults (6, 5, 7 mm) are chosen to fit a finger of the size the paper
/// implies; every radius is configurable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulleyRadii {
    /// R1, in metres.
    pub r1_m: f32,
    /// R2, in metres.
    pub r2_m: f32,
    /// R3, in metres.
    pub r3_m: f32,
}

impl Default for PulleyRadii {
    fn default() -> Self {
        Self {
            r1_m: 0.006,
            r2_m: 0.005,
            r3_m: 0.007,
        }
    }
}

/// How four tendons drive a finger's three joints: `tau = A^T T`, with
/// `A^T` the 3x4 routing matrix (metres: joint torque per newton of tension).
///
/// Construction checks the routing is an n+1 arrangement: rank 3, and a
/// null vector `t0` with every component positive, so that adding `t0`
/// raises every tension without changing any torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TendonRouting {
    routing: Matrix3x4<f32>,
    /// The minimum-norm right inverse of `A^T`.
    pseudo_inverse: Matrix4x3<f32>,
    /// The null vector of `A^T`, scaled so its smallest component is 1.
    null_tensions: Vector4<f32>,
}

impl Default for TendonRouting {
    /// The Stanford/JPL routing with the default radii.
    fn default() -> Self {
        let routing = Self::stanford_jpl_matrix(PulleyRadii::default());
        // The default radii pass `new`'s checks (tested), so the parts are
        // the checked ones.
        Self::from_parts(routing, Self::cofactor_null_vector(&routing))
    }
}

impl TendonRouting {
    /// The routing of the Stanford/JPL hand's patent (US 4,921,293):
    ///
    /// ```text
    /// tau1 = -R1 T1 + R2 T2 + R2 T3 - R1 T4
    /// tau2 =  R3 T1 + R2 T2 - R2 T3 - R3 T4
    /// tau3 =          R2 T2 - R2 T3
    /// ```
    ///
    /// whose null vector is `t0 = (1, R1/R2, R1/R2, 1)`.
    pub fn stanford_jpl(radii: PulleyRadii) -> Result<Self, TendonError> {
        for (name, value_m) in [("r1", radii.r1_m), ("r2", radii.r2_m), ("r3", radii.r3_m)] {
            if !(value_m.is_finite() && value_m > 0.0) {
                return Err(TendonError::Radius { name, value_m });
            }
        }
        Self::new(Self::stanford_jpl_matrix(radii))
    }

    fn stanford_jpl_matrix(radii: PulleyRadii) -> Matrix3x4<f32> {
        let PulleyRadii {
            r1_m: r1,
            r2_m: r2,
            r3_m: r3,
        } = radii;
        #[rustfmt::skip]
        let routing = Matrix3x4::new(
            -r1, r2, r2, -r1,
            r3, r2, -r2, -r3,
            0.0, r2, -r2, 0.0,
        );
        routing
    }

    /// Any routing matrix `A^T` (3 joints x 4 tendons, metres).
    pub fn new(routing: Matrix3x4<f32>) -> Result<Self, TendonError> {
        for joint in 0..3 {
            for tendon in 0..4 {
                let value_m = routing[(joint, tendon)];
                if !value_m.is_finite() {
                    return Err(TendonError::RoutingEntry {
                        joint,
                        tendon,
                        value_m,
                    });
                }
            }
        }
        let scale = routing.amax();
        if scale <= 0.0 {
            return Err(TendonError::RoutingSingular { relative_det: 0.0 });
        }
        // Checks on the unit-scaled matrix, so they do not depend on size.
        let unit = routing / scale;
        let relative_det = (unit * unit.transpose()).determinant();
        if relative_det.is_nan() || relative_det <= 1e-6 {
            return Err(TendonError::RoutingSingular { relative_det });
        }
        let null_tensions = Self::cofactor_null_vector(&unit);
        let largest = null_tensions.max();
        for (tendon, &component) in null_tensions.iter().enumerate() {
            // A component not clearly positive leaves that tendon unable to
            // be pretensioned without disturbing the joints.
            let share = component / largest;
            if share.is_nan() || share <= 1e-4 {
                return Err(TendonError::RoutingNotTaut {
                    tendon,
                    component: share,
                });
            }
        }
        Ok(Self::from_parts(routing, null_tensions))
    }

    /// Precomputes the right inverse and scales the (all-positive) null
    /// vector so its smallest component is 1.
    fn from_parts(routing: Matrix3x4<f32>, null_tensions: Vector4<f32>) -> Self {
        let gram_inv: Matrix3<f32> = (routing * routing.transpose())
            .try_inverse()
            .unwrap_or_else(Matrix3::zeros);
        let null_tensions = null_tensions / null_tensions.min();
        Self {
            routing,
            pseudo_inverse: routing.transpose() * gram_inv,
            null_tensions,
        }
    }

    /// The null vector of a 3x4 matrix by cofactors (the generalised cross
    /// product of its rows), its sign chosen so its largest-magnitude
    /// component is positive.
    fn cofactor_null_vector(m: &Matrix3x4<f32>) -> Vector4<f32> {
        let minor = |skip: usize| {
            let mut cols = [0usize; 3];
            for (slot, c) in cols.iter_mut().zip((0..4).filter(|&c| c != skip)) {
                *slot = c;
            }
            Matrix3::from_columns(&[m.column(cols[0]), m.column(cols[1]), m.column(cols[2])])
                .determinant()
        };
        let n = Vector4::new(minor(0), -minor(1), minor(2), -minor(3));
        if n.max() >= -n.min() { n } else { -n }
    }

    /// The routing matrix `A^T` (joint torque per tendon tension, metres).
    pub fn matrix(&self) -> &Matrix3x4<f32> {
        &self.routing
    }

    /// The null vector `t0`: tensions producing no torque, smallest 1 N.
    pub fn null_tensions(&self) -> &Vector4<f32> {
        &self.null_tensions
    }

    /// Joint torques from tendon tensions, `tau = A^T T` (N m from N): what
    /// the tendon tension sensors say the joints carry.
    #[inline]
    pub fn joint_torques(&self, tensions_n: &Vector4<f32>) -> Vector3<f32> {
        self.routing * tensions_n
    }

    /// The minimum-norm tensions for `torques_nm`, before any pretension
    /// (some are negative: tendons can only pull).
    #[inline]
    pub(super) fn minimum_norm_tensions(&self, torques_nm: &Vector3<f32>) -> Vector4<f32> {
        self.pseudo_inverse * torques_nm
    }
}
