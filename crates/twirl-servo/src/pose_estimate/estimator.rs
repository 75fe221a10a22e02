//! The estimator: the angle from a same-face pair, the position across
//! the faces from every contact, the position along them carried by the
//! fingertips' rolling.

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use twirl_core::angle::wrap_angle;
use twirl_core::finite::check_values;
use twirl_core::trig::{atan2, sin_cos};

use super::error::PoseEstimateError;
use super::section::{Section, SectionFace};

/// The estimator's fixed knowledge: the bar's section and the fingertips'
/// radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseEstimatorConfig {
    /// The bar's cross-section.
    pub section: Section,
    /// r_f, the fingertip cylinder's radius, m: a fingertip's centre (the
    /// point forward kinematics gives) sits this far outside its face.
    pub fingertip_radius_m: f32,
    /// The least distance between two fingertips on one face for their
    /// line to give the bar's angle, m (> 0). Default 2 mm: at the gait's
    /// 10 mm spacing 0.1 mm of fingertip error tilts the line by 0.02 rad;
    /// at 2 mm it would be 0.1 rad, the most worth believing.
    pub min_pair_separation_m: f32,
}

impl PoseEstimatorConfig {
    /// `section` with r_f `fingertip_radius_m` and the default pair
    /// separation.
    pub fn new(section: Section, fingertip_radius_m: f32) -> Self {
        Self {
            section,
            fingertip_radius_m,
            min_pair_separation_m: 0.002,
        }
    }

    /// Checks every field, naming the one at fault.
    pub fn validate(&self) -> Result<(), PoseEstimateError> {
        self.section.validate()?;
        let r = self.fingertip_radius_m;
        if !(r.is_finite() && r >= 0.0) {
            return Err(PoseEstimateError::OutOfRange {
                field: "fingertip_radius_m",
                value: r,
            });
        }
        let s = self.min_pair_separation_m;
        if !(s.is_finite() && s > 0.0) {
            return Err(PoseEstimateError::OutOfRange {
                field: "min_pair_separation_m",
                value: s,
            });
        }
        Ok(())
    }
}

/// The bar's pose in the twirling plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarPose {
    /// The section's centre, plane coordinates, m.
    pub centre_m: Vector2<f32>,
    /// The section's turn from its own frame (face 0 at the bottom),
    /// counter-clockwise, rad. Continuous: it is not wrapped, so a
    /// hexagon turned by a regrasp reads 60 degrees, not 0.
    pub angle_rad: f32,
}

/// Where one component of the estimate came from this tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// From this tick's fingertips: its error is bounded by theirs.
    Measured,
    /// Not observable from the fingertips alone: dead-reckoned with the
    /// fingertips' rolling (the position along the faces; a 1+1 pinch's
    /// angle), or held from the last tick. Its error drifts with slip.
    Carried,
}

/// Which parts of the pose this tick measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Observability {
    /// The bar's angle.
    pub angle: Source,
    /// The centre's position across the held faces (along their normal).
    pub across: Source,
    /// The centre's position along the held faces.
    pub along: Source,
}

/// One tick's estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseEstimate {
    /// The estimated pose.
    pub pose: PlanarPose,
    /// What this tick measured and what it carried.
    pub observability: Observability,
    /// Unit direction along the first touching finger's face (its
    /// counter-clockwise tangent), plane coordinates: the unobservable
    /// direction when `observability.along` is carried.
    pub along_direction: Vector2<f32>,
    /// RMS over the touching fingers of each fingertip's distance from its
    /// face less r_f, m: how far the measured fingertips disagree with a
    /// rigid section (sensor bias, a fingertip off its face).
    pub residual_m: f32,
    /// How far the centre's place along the faces has been dead-reckoned
    /// since it was last measured (the sum of its steps), m: the quantity
    /// whose error drifts, reported apart from the observable error.
    pub along_carried_m: f32,
    /// The spread of the touching fingers' carried contact places (each
    /// finger's own reckoning of the centre along the faces, largest less
    /// smallest), m: slip at a contact shows here.
    pub along_spread_m: f32,
    /// How many fingers the estimate holds on faces.
    pub touching: usize,
}

/// How an estimate errs against a true pose, split into the observable
/// parts and the unobservable one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseErrorSplit {
    /// Estimated less true angle, wrapped into (-pi, pi], rad.
    pub angle_rad: f32,
    /// Centre error across the held faces (normal to `along_direction`), m.
    pub across_m: f32,
    /// Centre error along the held faces (along `along_direction`), m.
    pub along_m: f32,
}

impl PoseEstimate {
    /// This estimate's error against `truth`.
    pub fn error_against(&self, truth: &PlanarPose) -> PoseErrorSplit {
        let d = self.pose.centre_m - truth.centre_m;
        let t = self.along_direction;
        PoseErrorSplit {
            angle_rad: wrap_angle(self.pose.angle_rad - truth.angle_rad),
            across_m: d.x * t.y - d.y * t.x,
            along_m: d.dot(&t),
        }
    }
}

/// The twirling plane: world points and directions in the plane frame of
/// a world-to-frame rotation whose z is the bar's axis (the gait's
/// `orientation`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwirlPlane {
    /// World to plane frame.
    pub orientation: Rotation3<f32>,
}

impl TwirlPlane {
    /// A world point's plane coordinates, m.
    pub fn point(&self, p: &Vector3<f32>) -> Vector2<f32> {
        let q = self.orientation * p;
        Vector2::new(q.x, q.y)
    }

    /// A world point's coordinate along the bar's axis, m.
    pub fn axial(&self, p: &Vector3<f32>) -> f32 {
        (self.orientation * p).z
    }

    /// The angle about the bar's axis of a world direction's projection
    /// into the plane, rad (0 along the frame's x).
    pub fn angle(&self, direction: &Vector3<f32>) -> f32 {
        let q = self.orientation * direction;
        atan2(q.y, q.x)
    }

    /// The bar's frame in the world for `pose` with its centre at `axial`
    /// along the bar's axis: the rotation turns the section's frame by the
    /// pose's angle about the axis (the pose of the gait's and the servo's
    /// [`ObjectEstimate`](crate::force_servo::ObjectEstimate)).
    pub fn isometry(&self, pose: &PlanarPose, axial: f32) -> Isometry3<f32> {
        let about_axis = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), pose.angle_rad);
        let plane_to_world = UnitQuaternion::from_rotation_matrix(&self.orientation.inverse());
        Isometry3::from_parts(
            Translation3::from(self.to_world(&pose.centre_m, axial)),
            plane_to_world * about_axis,
        )
    }

    /// The estimator's inputs from the three fingers' kinematics (forward
    /// kinematics of the sensed joint angles): each fingertip point in the
    /// plane (the servo's fingertip point, on the fingertip cylinder's
    /// axis) and each fingertip body's angle about the bar's axis, from its
    /// distal direction, or its pad direction when the distal link lies
    /// along the bar (a Stanford/JPL fingertip, whose cylinder turns about
    /// the bar's axis as its pad does): the rule of the gait's `Senses`.
    pub fn fingertips(
        &self,
        kinematics: &[twirl_core::finger::FingerKinematics; 3],
    ) -> ([Vector2<f32>; 3], [f32; 3]) {
        let axis = self.orientation.inverse_transform_vector(&Vector3::z());
        let tips = kinematics.each_ref().map(|k| self.point(&k.tip));
        let angles = kinematics.each_ref().map(|k| {
            if k.distal_direction.dot(&axis).abs() < 0.9 {
                self.angle(&k.distal_direction)
            } else {
                self.angle(&k.pad_direction)
            }
        });
        (tips, angles)
    }

    /// The world point at plane coordinates `p` and axial coordinate
    /// `axial`, m.
    pub fn to_world(&self, p: &Vector2<f32>, axial: f32) -> Vector3<f32> {
        self.orientation
            .inverse_transform_vector(&Vector3::new(p.x, p.y, axial))
    }
}

/// The bar's pose from the fingertips, tracked through regrasps.
///
/// Each tick: [`land`](Self::land) and [`release`](Self::release) for any
/// finger the gait put down or lifted since the last, then
/// [`update`](Self::update) with the fingertips (plane coordinates, from
/// forward kinematics of the sensed joint angles) and the fingertips'
/// angles about the bar's axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseEstimator {
    config: PoseEstimatorConfig,
    pose: PlanarPose,
    faces: [Option<usize>; 3],
    /// Each anchored finger's contact place along its face from the face's
    /// midpoint, along the face's tangent (bar frame), m.
    contact_along: [f32; 3],
    anchored: [bool; 3],
    last_angles: Option<[f32; 3]>,
    along_carried_m: f32,
    along_direction: Vector2<f32>,
}

const TIP_FIELDS: [[&str; 2]; 3] = [
    ["fingertips[0].x", "fingertips[0].y"],
    ["fingertips[1].x", "fingertips[1].y"],
    ["fingertips[2].x", "fingertips[2].y"],
];

/// The smaller eigenvalue of the contact normals' scatter over the larger
/// below which the normals count as parallel (one face pair): the
/// position along the faces is then unobservable. Normals of a hexagon's
/// neighbouring faces give 1/3.
const PARALLEL_RATIO: f32 = 1e-2;

fn rotate(v: &Vector2<f32>, (s, c): (f32, f32)) -> Vector2<f32> {
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

impl PoseEstimator {
    /// An estimator starting from `initial` (the bar's placed pose) with
    /// finger `f` on face `faces[f]` (`None`: not touching).
    ///
    /// Errors: a bad configuration, a non-finite initial pose, or a face
    /// the section lacks.
    pub fn new(
        config: PoseEstimatorConfig,
        initial: PlanarPose,
        faces: [Option<usize>; 3],
    ) -> Result<Self, PoseEstimateError> {
        config.validate()?;
        check_values([
            ("initial.centre_m.x", initial.centre_m.x),
            ("initial.centre_m.y", initial.centre_m.y),
            ("initial.angle_rad", initial.angle_rad),
        ])?;
        let mut estimator = Self {
            config,
            pose: initial,
            faces: [None; 3],
            contact_along: [0.0; 3],
            anchored: [false; 3],
            last_angles: None,
            along_carried_m: 0.0,
            along_direction: Vector2::x(),
        };
        for (finger, face) in faces.into_iter().enumerate() {
            if let Some(face) = face {
                estimator.land(finger, face)?;
            }
        }
        Ok(estimator)
    }

    /// The configuration.
    pub fn config(&self) -> &PoseEstimatorConfig {
        &self.config
    }

    /// The last estimate's pose (the initial pose before any update).
    pub fn pose(&self) -> PlanarPose {
        self.pose
    }

    /// The face each finger is held on (`None`: lifted).
    pub fn faces(&self) -> [Option<usize>; 3] {
        self.faces
    }

    /// The face whose outward normal, at the estimated angle, points
    /// closest to `direction` (plane coordinates, any length): the face a
    /// finger approaching from `direction` lands on.
    pub fn face_toward(&self, direction: &Vector2<f32>) -> usize {
        let turn = sin_cos(self.pose.angle_rad);
        let section = &self.config.section;
        let mut best = (0, f32::NEG_INFINITY);
        for i in 0..section.face_count() {
            if let Some(face) = section.face(i) {
                let along = rotate(&face.outward, turn).dot(direction);
                if along > best.1 {
                    best = (i, along);
                }
            }
        }
        best.0
    }

    /// Finger `finger` has landed on face `face` (the gait says which).
    /// Its contact's place along the face is taken from the estimate at
    /// the next [`update`](Self::update): a landing adds no knowledge of
    /// the place along the faces, only a finger to carry it.
    ///
    /// Errors: a finger other than 0, 1, 2 or a face the section lacks.
    pub fn land(&mut self, finger: usize, face: usize) -> Result<(), PoseEstimateError> {
        if finger >= 3 {
            return Err(PoseEstimateError::UnknownFinger { finger });
        }
        let faces = self.config.section.face_count();
        if face >= faces {
            return Err(PoseEstimateError::UnknownFace {
                finger,
                face,
                faces,
            });
        }
        self.faces[finger] = Some(face);
        self.anchored[finger] = false;
        Ok(())
    }

    /// Finger `finger` has lifted off its face.
    ///
    /// Errors: a finger other than 0, 1, 2.
    pub fn release(&mut self, finger: usize) -> Result<(), PoseEstimateError> {
        if finger >= 3 {
            return Err(PoseEstimateError::UnknownFinger { finger });
        }
        self.faces[finger] = None;
        self.anchored[finger] = false;
        Ok(())
    }

    /// Finger `f`'s face in the world (plane) at angle `angle`.
    fn world_face(&self, f: usize, turn: (f32, f32)) -> Option<SectionFace> {
        let face = self.config.section.face(self.faces[f]?)?;
        Some(SectionFace {
            outward: rotate(&face.outward, turn),
            tangent: rotate(&face.tangent, turn),
            ..face
        })
    }

    /// The angle from the widest same-face pair of at least the minimum
    /// separation, chosen within 90 degrees of the last angle.
    fn measured_angle(&self, tips: &[Vector2<f32>; 3]) -> Option<f32> {
        let mut best: Option<(f32, usize, usize)> = None;
        for a in 0..3 {
            for b in a + 1..3 {
                if self.faces[a].is_none() || self.faces[a] != self.faces[b] {
                    continue;
                }
                let separation = (tips[b] - tips[a]).norm();
                let wider = best.is_none_or(|(s, _, _)| separation > s);
                if separation >= self.config.min_pair_separation_m && wider {
                    best = Some((separation, a, b));
                }
            }
        }
        let (_, a, b) = best?;
        let tangent = self.config.section.face(self.faces[a]?)?.tangent;
        let line = tips[b] - tips[a];
        let measured = atan2(line.y, line.x) - atan2(tangent.y, tangent.x);
        // The line gives the face's direction up to its sign: the turn
        // nearest the last angle.
        let step = 0.5 * wrap_angle(2.0 * wrap_angle(measured - self.pose.angle_rad));
        Some(self.pose.angle_rad + step)
    }

    /// The angle of a 1+1 pinch (one anchored finger on each face of a
    /// parallel pair, no other finger down), from the direction of the
    /// line between the two fingertips: in the bar's frame that line runs
    /// from one contact's place to the other's and across the faces'
    /// separation, and the places roll with the bar's turn, so the turn
    /// that makes the line's bar-frame direction match its world direction
    /// is the bar's. Relies on the contacts rolling without slip.
    fn rolled_angle(&self, tips: &[Vector2<f32>; 3], tip_turns: &[f32; 3]) -> Option<f32> {
        let down: ([usize; 3], usize) = (0..3).fold(([0; 3], 0), |(mut list, n), f| {
            if self.faces[f].is_some() {
                list[n] = f;
                (list, n + 1)
            } else {
                (list, n)
            }
        });
        let ([a, b, _], 2) = down else {
            return None;
        };
        let (face_a, face_b) = (self.faces[a]?, self.faces[b]?);
        if !(self.anchored[a] && self.anchored[b])
            || self.config.section.opposite(face_a) != Some(face_b)
        {
            return None;
        }
        let section = &self.config.section;
        let (fa, fb) = (section.face(face_a)?, section.face(face_b)?);
        let r_f = self.config.fingertip_radius_m;
        let last = self.pose.angle_rad;
        let line = tips[a] - tips[b];
        if line.norm() < self.config.min_pair_separation_m {
            return None;
        }
        let world = atan2(line.y, line.x);
        // The line's direction in the bar's frame at a bar turn of `phi`.
        let bar_frame = |phi: f32| {
            let place = |face: &SectionFace, f: usize| {
                let along = self.contact_along[f] + r_f * (tip_turns[f] - (phi - last));
                face.tangent * along + face.outward * (face.offset_m + r_f)
            };
            let d = place(&fa, a) - place(&fb, b);
            atan2(d.y, d.x)
        };
        // Newton on phi + bar_frame(phi) = world; the derivative is about
        // 1 + 2 r_f / separation, so a few steps converge.
        let mut phi = last;
        for _ in 0..4 {
            let residual = wrap_angle(phi + bar_frame(phi) - world);
            let h = 1e-3;
            let slope = 1.0 + wrap_angle(bar_frame(phi + h) - bar_frame(phi)) / h;
            // NaN fails this too.
            if slope.abs().partial_cmp(&0.1) != Some(core::cmp::Ordering::Greater) {
                return None;
            }
            phi -= residual / slope;
        }
        phi.is_finite().then_some(phi)
    }

    /// One tick: `fingertips` are the fingertip centres (plane coordinates,
    /// m), `fingertip_angles` each fingertip body's angle about the bar's
    /// axis (rad, any fixed reference; [`TwirlPlane::angle`] of a direction
    /// fixed to the distal link). Returns the estimate, also kept for the
    /// next tick.
    ///
    /// Errors: a non-finite input, named (`"fingertips[1].y"`,
    /// `"fingertip_angles[2]"`); nothing is changed then.
    pub fn update(
        &mut self,
        fingertips: &[Vector2<f32>; 3],
        fingertip_angles: &[f32; 3],
    ) -> Result<PoseEstimate, PoseEstimateError> {
        for (tip, names) in fingertips.iter().zip(TIP_FIELDS) {
            check_values([(names[0], tip.x), (names[1], tip.y)])?;
        }
        check_values([
            ("fingertip_angles[0]", fingertip_angles[0]),
            ("fingertip_angles[1]", fingertip_angles[1]),
            ("fingertip_angles[2]", fingertip_angles[2]),
        ])?;
        let r_f = self.config.fingertip_radius_m;
        let last = self.pose;

        // Each fingertip's turn since the last tick.
        let tip_turns = self.last_angles.map_or([0.0; 3], |previous| {
            [0, 1, 2].map(|f| wrap_angle(fingertip_angles[f] - previous[f]))
        });
        // The angle: measured from a same-face pair, else reckoned from a
        // 1+1 pinch's line and its rolled contacts, else held.
        let measured = self.measured_angle(fingertips);
        let angle = measured
            .or_else(|| self.rolled_angle(fingertips, &tip_turns))
            .unwrap_or(last.angle_rad);
        let turn = sin_cos(angle);

        // Roll each anchored contact along its face by r_f times the
        // fingertip's turn relative to the bar.
        let bar_turn = angle - last.angle_rad;
        for (f, tip_turn) in tip_turns.iter().enumerate() {
            if self.anchored[f] && self.faces[f].is_some() {
                self.contact_along[f] += r_f * (tip_turn - bar_turn);
            }
        }
        self.last_angles = Some(*fingertip_angles);

        // The position: each touching finger's face plane,
        // outward . (tip - c) = offset + r_f.
        let faces = [0, 1, 2].map(|f| self.world_face(f, turn));
        let touching = faces.iter().flatten().count();
        let (mut scatter, mut rhs) = (nalgebra::Matrix2::<f32>::zeros(), Vector2::zeros());
        for (face, tip) in faces.iter().zip(fingertips) {
            if let Some(face) = face {
                let u = face.outward;
                scatter += u * u.transpose();
                rhs += u * (u.dot(tip) - face.offset_m - r_f);
            }
        }
        if let Some(face) = faces.iter().flatten().next() {
            self.along_direction = face.tangent;
        }
        let t = self.along_direction;
        let n = Vector2::new(t.y, -t.x);
        let trace = scatter.trace();
        let det = scatter.determinant();
        let disc = libm::sqrtf((0.25 * trace * trace - det).max(0.0));
        let (big, small) = (0.5 * trace + disc, 0.5 * trace - disc);
        let mut centre = last.centre_m;
        let mut spread = 0.0f32;
        let observability = if touching == 0 {
            Observability {
                angle: Source::Carried,
                across: Source::Carried,
                along: Source::Carried,
            }
        } else if small > PARALLEL_RATIO * big {
            // Normals in two directions: the centre is fixed.
            if let Some(c) = scatter.try_inverse().map(|inv| inv * rhs) {
                centre = c;
            }
            for f in 0..3 {
                if let Some(face) = &faces[f] {
                    self.contact_along[f] = face.tangent.dot(&(fingertips[f] - centre));
                    self.anchored[f] = true;
                }
            }
            self.along_carried_m = 0.0;
            Observability {
                angle: source(measured.is_some()),
                across: Source::Measured,
                along: Source::Measured,
            }
        } else {
            // One face pair: across from the faces, along from the
            // anchored fingers' contact places.
            let across = rhs.dot(&n) / big;
            let mut reckoned = (0usize, 0.0f32, f32::INFINITY, f32::NEG_INFINITY);
            for f in 0..3 {
                if let (Some(face), true) = (&faces[f], self.anchored[f]) {
                    let along_tangent = face.tangent.dot(&fingertips[f]) - self.contact_along[f];
                    let along = t.dot(&face.tangent) * along_tangent;
                    reckoned.0 += 1;
                    reckoned.1 += along;
                    reckoned.2 = reckoned.2.min(along);
                    reckoned.3 = reckoned.3.max(along);
                }
            }
            let along = if reckoned.0 > 0 {
                spread = reckoned.3 - reckoned.2;
                reckoned.1 / reckoned.0 as f32
            } else {
                last.centre_m.dot(&t)
            };
            self.along_carried_m += (along - last.centre_m.dot(&t)).abs();
            centre = n * across + t * along;
            Observability {
                angle: source(measured.is_some()),
                across: Source::Measured,
                along: Source::Carried,
            }
        };

        // Anchor the fingers that landed since the last tick.
        for f in 0..3 {
            if let (Some(face), false) = (&faces[f], self.anchored[f]) {
                self.contact_along[f] = face.tangent.dot(&(fingertips[f] - centre));
                self.anchored[f] = true;
            }
        }
        let mut sum_sq = 0.0f32;
        for (face, tip) in faces.iter().zip(fingertips) {
            if let Some(face) = face {
                let gap = face.outward.dot(&(tip - centre)) - face.offset_m - r_f;
                sum_sq += gap * gap;
            }
        }
        let residual_m = if touching > 0 {
            libm::sqrtf(sum_sq / touching as f32)
        } else {
            0.0
        };
        self.pose = PlanarPose {
            centre_m: centre,
            angle_rad: angle,
        };
        Ok(PoseEstimate {
            pose: self.pose,
            observability,
            along_direction: t,
            residual_m,
            along_carried_m: self.along_carried_m,
            along_spread_m: spread,
            touching,
        })
    }
}

fn source(measured: bool) -> Source {
    if measured {
        Source::Measured
    } else {
        Source::Carried
    }
}
