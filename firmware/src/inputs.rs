//! The fixed inputs of the measured tick, as plain numbers. A module of
//! the firmware and (by `#[path]`) of the host's f64 reference,
//! crates/twirl-core/tests/spherical_firmware.rs, so both evaluate exactly
//! these. The hand is `HandGeometry::default()` (Stanford/JPL layout: the
//! thumb, fingers[0], alone on the bar's -y face; fingers[1] and [2] on the
//! +y face at -x and +x), each finger a little off its nominal posture.
//!
//! The set points are a snapshot of a twirling phase (FACTS.md, third
//! spike): the thumb holds its place about the bar centre with a 0.5 N
//! squeeze; finger 1 pushes 1 N toward the thumb, held across the pinch
//! line; finger 2 rolls about finger 1 (constant r, theta swept past its
//! position, so the theta error wraps across +-pi).

use twirl_core::finger::StanfordJplHandLayout;
use twirl_core::spherical::SphericalSetpoint;

/// Where a finger's spherical origin sits.
#[derive(Clone, Copy)]
pub enum Origin {
    /// A fixed world point, m.
    Point([f32; 3]),
    /// Another finger's fingertip (index).
    Fingertip(usize),
}

/// One finger's inputs for the tick.
#[derive(Clone, Copy)]
pub struct FingerInput {
    /// Offset from the layout's nominal joint angles, rad.
    pub q_offset: [f32; 3],
    /// Joint rates, rad/s.
    pub q_dot: [f32; 3],
    /// The spherical frame's origin (world axes, identity orientation).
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

/// The three fingers' inputs, thumb first.
pub const FINGERS: [FingerInput; 3] = [
    FingerInput {
        q_offset: [0.03, -0.02, 0.04],
        q_dot: [0.2, -0.1, 0.3],
        origin: Origin::Point([0.0, 0.0, 0.0]),
        target: [
            0.025,
            core::f32::consts::FRAC_PI_2,
            core::f32::consts::FRAC_PI_2,
        ],
        bias: [0.5, 0.0, 0.0],
        stiffness: [800.0, 800.0, 800.0],
        damping: 2.0,
    },
    FingerInput {
        q_offset: [-0.02, 0.03, -0.01],
        q_dot: [-0.15, 0.05, 0.1],
        origin: Origin::Fingertip(0),
        target: [0.05, -1.45, core::f32::consts::FRAC_PI_2],
        bias: [1.0, 0.0, 0.0],
        stiffness: [0.0, 200.0, 200.0],
        damping: 2.0,
    },
    FingerInput {
        q_offset: [0.01, 0.02, -0.03],
        q_dot: [0.1, 0.2, -0.25],
        origin: Origin::Fingertip(1),
        target: [0.012, 3.0, core::f32::consts::FRAC_PI_2],
        bias: [0.3, 0.35, 0.0],
        stiffness: [200.0, 200.0, 200.0],
        damping: 2.0,
    },
];

impl FingerInput {
    /// The finger's spherical set point.
    pub fn setpoint(&self) -> SphericalSetpoint {
        SphericalSetpoint {
            r_o: self.target[0],
            theta_o: self.target[1],
            phi_o: self.target[2],
            bias: self.bias.into(),
            stiffness: self.stiffness.into(),
            damping: self.damping,
        }
    }
}

/// The three fingers' joint angles, rad: the default Stanford/JPL layout's
/// nominal posture plus each finger's offset (added in f32).
pub fn joint_angles() -> [[f32; 3]; 3] {
    let nominal = StanfordJplHandLayout::default().nominal_joint_angles();
    core::array::from_fn(|i| core::array::from_fn(|j| nominal[i][j] + FINGERS[i].q_offset[j]))
}
