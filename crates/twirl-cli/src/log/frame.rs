//! [`LogFrame`]: one snapshot of a run, the only input of the log and the animation.
//!
//! Plain data, independent of the simulator's types, so the simulator is adapted to it by
//! one conversion function. World frame: metres, radians, newtons, seconds; the bar's axis is
//! its local z axis (planar runs keep it along world z and view the x-y plane).

/// Everything logged at one instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LogFrame {
    /// Simulated time since the start of the run, ns (the MCAP log time).
    pub time_ns: u64,
    /// The bar, ground truth.
    pub bar: BarFrame,
    /// The fingers, in the paper's numbering (index 0 is finger 1).
    pub fingers: Vec<FingerFrame>,
    /// Where the gait is.
    pub gait: GaitFrame,
    /// How the servo loop kept time.
    pub servo: ServoFrame,
    /// The controller's estimate of the bar's pose, when it keeps one.
    pub estimate: Option<PoseFrame>,
    /// The fingertips' tactile sensors' last report, when the hand has them.
    pub tactile: Option<TactileFrame>,
}

/// One report of the fingertips' tactile sensors (what the controller reads).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TactileFrame {
    /// When the report was sampled, s (held until the next sample).
    pub sampled_at_s: f64,
    /// Each finger's sensed contact, paper numbering; `None` where nothing presses
    /// above the sensor's threshold.
    pub fingers: Vec<Option<SensedContact>>,
}

/// Where one fingertip's sensor says it is touched.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensedContact {
    /// Along the fingertip cylinder, m.
    pub length_m: f64,
    /// Round it from the pad, rad.
    pub angle_rad: f64,
    /// The sensed place on the fingertip in the world, m.
    pub point_m: [f64; 3],
}

/// A pose in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseFrame {
    /// Position, m.
    pub position_m: [f64; 3],
    /// Orientation as a unit quaternion `[x, y, z, w]`.
    pub orientation_xyzw: [f64; 4],
}

/// The bar: a prism whose cross-section is a polygon in its local x-y plane.
#[derive(Debug, Clone, PartialEq)]
pub struct BarFrame {
    /// Centre of the bar in the world, m.
    pub position_m: [f64; 3],
    /// Orientation as a unit quaternion `[x, y, z, w]`.
    pub orientation_xyzw: [f64; 4],
    /// Cross-section vertices in the bar's frame, m, counter-clockwise.
    pub cross_section_m: Vec<[f64; 2]>,
    /// Length of the prism along its local z axis, m.
    pub length_m: f64,
    /// Rotation about the bar's axis since the start of the run, unwrapped (the run's own
    /// measure, the one its summary reports), rad.
    pub rotation_rad: f64,
}

impl Default for BarFrame {
    fn default() -> Self {
        Self {
            position_m: [0.0; 3],
            orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
            cross_section_m: Vec::new(),
            length_m: 0.0,
            rotation_rad: 0.0,
        }
    }
}

/// One finger at one instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FingerFrame {
    /// The links from base to fingertip, as capsule axes.
    pub links: Vec<LinkSegment>,
    /// The fingertip cylinder.
    pub tip: Fingertip,
    /// Joint angles, velocities and torques, base joint first.
    pub joints: JointFrame,
    /// The force the servo commanded at the fingertip.
    pub commanded: CommandedForce,
    /// Ground-truth contact with the bar, `None` while the finger is in the air.
    pub contact: Option<ContactFrame>,
    /// What the gait has this finger doing ("roll", "push", "bring around", ...).
    pub operation: String,
    /// Tendon tensions, N, when tendons are simulated.
    pub tendon_tensions_n: Option<Vec<f64>>,
}

/// One link: a capsule from `start_m` to `end_m`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkSegment {
    /// Proximal end in the world, m.
    pub start_m: [f64; 3],
    /// Distal end in the world, m.
    pub end_m: [f64; 3],
    /// Capsule radius, m.
    pub radius_m: f64,
}

/// The fingertip cylinder (the paper's fingertips are cylinders lying along the bar).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fingertip {
    /// Centre of the cylinder in the world, m.
    pub position_m: [f64; 3],
    /// Direction of the cylinder's axis in the world (normalised when drawn).
    pub axis: [f64; 3],
    /// Cylinder radius, m.
    pub radius_m: f64,
    /// Cylinder length, m.
    pub length_m: f64,
}

impl Default for Fingertip {
    fn default() -> Self {
        Self {
            position_m: [0.0; 3],
            axis: [0.0, 0.0, 1.0],
            radius_m: 0.0,
            length_m: 0.0,
        }
    }
}

/// Joint state of one finger, base joint first; the three vectors have one entry a joint.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointFrame {
    /// Joint angles, rad.
    pub angles_rad: Vec<f64>,
    /// Joint velocities, rad/s.
    pub velocities_rad_s: Vec<f64>,
    /// Joint torques applied, N m.
    pub torques_nm: Vec<f64>,
    /// Each joint at a limit of `sim.hand.joint_limits_deg`: -1 at its lower, 1 at its
    /// upper, 0 inside its range (always 0 without limits).
    pub at_limit: Vec<i32>,
}

/// The commanded fingertip force, in the spherical servo's frame and in the world.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CommandedForce {
    /// `[F_r, F_theta, F_phi]` about the servo's origin (eq. 16), N.
    pub spherical_n: [f64; 3],
    /// The same force in world coordinates, N.
    pub cartesian_n: [f64; 3],
}

/// Ground truth at one finger's contact with the bar.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactFrame {
    /// Contact point in the world, m.
    pub point_m: [f64; 3],
    /// Unit normal pointing into the bar.
    pub normal: [f64; 3],
    /// Force the finger applies to the bar, world, N.
    pub force_n: [f64; 3],
    /// Component of the force along the inward normal, N.
    pub normal_force_n: f64,
    /// Tangential component, N; in planar runs signed along t = n rotated +90 degrees.
    pub tangential_force_n: f64,
    /// Angle of the force from the inward normal, rad.
    pub force_angle_rad: f64,
    /// Friction angle atan(mu) of this contact, rad.
    pub friction_angle_rad: f64,
    /// Whether the contact slides.
    pub slipping: bool,
}

/// Where the gait is.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GaitFrame {
    /// Phase number, counting from 0.
    pub phase: u32,
    /// Human name of the phase.
    pub phase_name: String,
    /// Regrasps completed so far.
    pub regrasps: u32,
    /// The last completed regrasp, `None` before the first.
    pub last_regrasp: Option<RegraspFrame>,
}

/// One completed regrasp, as the run's table and `--json` report it.
#[derive(Debug, Clone, PartialEq)]
pub struct RegraspFrame {
    /// 1 for the first.
    pub index: u32,
    /// The bar's turn over the regrasp, rad.
    pub rotation_rad: f64,
    /// Of it, while exactly two fingers held (the roll), rad.
    pub roll_rad: f64,
    /// Of it, in the slip phase (the Figure 2-3 slip), rad.
    pub slip_rad: f64,
    /// The rest, rad.
    pub other_rad: f64,
    /// Eq 13's turn (rad) and the pusher's slide (m) for the slip, or why there is none.
    pub predicted: Result<(f64, f64), String>,
    /// The slip phase's pusher (section 2's finger 1), paper numbering from 1.
    pub pusher: Option<u32>,
    /// The finger that slid most in the slip phase, numbered from 1.
    pub slipped_finger: Option<u32>,
    /// How far the pusher slid in the slip phase, m.
    pub pusher_slide_m: Option<f64>,
}

/// Timing of the servo loop.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ServoFrame {
    /// Execution time of the last servo tick, s.
    pub execution_time_s: f64,
    /// Deviation of the last tick's start from its schedule, s.
    pub jitter_s: f64,
    /// Ticks that overran their period so far.
    pub overruns: u64,
}
