//! The 3D scene of one [`LogFrame`]: what `/scene`, `/tf` and `/bar/pose` carry.
//!
//! Every frame sends every entity, so an entity that has nothing to show (a contact while
//! the finger is in the air) is sent empty and Foxglove clears it. Entities:
//! - `bar`: the prism as a triangle list (fan-triangulated caps: the cross-section must be
//!   convex, as all of twirl's bars are) and its two end outlines;
//! - `finger N`: a cylinder for each link, spheres at the link ends, the fingertip cylinder;
//! - `contact N`: the contact point (orange while slipping), the force the finger applies
//!   drawn as an arrow ending at the contact point, and the friction cone as a cone whose
//!   apex is the contact point and which opens away from the bar: the arrow lies inside the
//!   cone exactly when the force is inside the friction cone;
//! - `command N`: the commanded Cartesian force, an arrow ending at the fingertip's centre.

use foxglove::messages::line_primitive::Type as LineType;
use foxglove::messages::{
    ArrowPrimitive, Color, CylinderPrimitive, FrameTransform, FrameTransforms, LinePrimitive,
    Point3, Pose, PoseInFrame, Quaternion, SceneEntity, SceneUpdate, SpherePrimitive, Timestamp,
    TriangleListPrimitive,
};
use nalgebra::{UnitQuaternion, Vector3};

use super::frame::{BarFrame, ContactFrame, FingerFrame, LogFrame};
use super::geometry::{direction, orientation, rotation_onto, vector};

/// The world frame's name.
pub const WORLD: &str = "world";
/// The bar's frame in `/tf`.
pub const BAR_FRAME: &str = "bar";
/// Length of a force arrow per newton, m/N.
pub const FORCE_ARROW_M_PER_N: f64 = 0.01;
/// Height of a drawn friction cone, m.
pub const FRICTION_CONE_HEIGHT_M: f64 = 0.02;
/// Friction angles are drawn at most this wide, rad, so a cone stays finite.
const MAX_DRAWN_FRICTION_ANGLE_RAD: f64 = 1.5;

/// Colour of finger `index` (0-based), cycling through three.
pub fn finger_color(index: usize) -> Color {
    const PALETTE: [[f64; 3]; 3] = [[0.85, 0.25, 0.2], [0.2, 0.65, 0.3], [0.2, 0.4, 0.85]];
    let [r, g, b] = PALETTE[index % PALETTE.len()];
    rgba(r, g, b, 1.0)
}

const fn rgba(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

const BAR_COLOR: Color = rgba(0.75, 0.7, 0.55, 0.85);
const OUTLINE_COLOR: Color = rgba(0.2, 0.2, 0.2, 1.0);
const STICK_COLOR: Color = rgba(1.0, 1.0, 1.0, 1.0);
const SLIP_COLOR: Color = rgba(1.0, 0.55, 0.0, 1.0);
const CONTACT_FORCE_COLOR: Color = rgba(0.95, 0.85, 0.1, 1.0);
const CONE_COLOR: Color = rgba(0.3, 0.8, 1.0, 0.25);

/// The timestamp `ns` nanoseconds after the start of the run (seconds saturate after 136
/// years of simulated time).
pub fn timestamp(ns: u64) -> Timestamp {
    const NS_PER_S: u64 = 1_000_000_000;
    let sec = u32::try_from(ns / NS_PER_S).unwrap_or(u32::MAX);
    // The remainder is below 1e9, so it fits.
    Timestamp::new(sec, (ns % NS_PER_S) as u32)
}

fn quaternion(q: UnitQuaternion<f64>) -> Quaternion {
    let q = q.quaternion();
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

fn vector3(v: Vector3<f64>) -> foxglove::messages::Vector3 {
    foxglove::messages::Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn point3(v: Vector3<f64>) -> Point3 {
    Point3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn pose(position: Vector3<f64>, rotation: UnitQuaternion<f64>) -> Pose {
    Pose {
        position: Some(vector3(position)),
        orientation: Some(quaternion(rotation)),
    }
}

/// An empty entity `id` in `frame_id`, living until replaced.
fn entity(time_ns: u64, frame_id: &str, id: String) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp(time_ns)),
        frame_id: frame_id.to_owned(),
        id,
        ..SceneEntity::default()
    }
}

fn bar_pose(bar: &BarFrame) -> Pose {
    pose(vector(bar.position_m), orientation(bar.orientation_xyzw))
}

/// `/bar/pose`: the bar's ground-truth pose in the world.
pub fn bar_pose_message(frame: &LogFrame) -> PoseInFrame {
    PoseInFrame {
        timestamp: Some(timestamp(frame.time_ns)),
        frame_id: WORLD.to_owned(),
        pose: Some(bar_pose(&frame.bar)),
    }
}

/// `/bar/estimate`: the controller's estimate of the bar's pose in the world, from its
/// joint sensors alone, when it keeps one.
pub fn bar_estimate_message(frame: &LogFrame) -> Option<PoseInFrame> {
    let estimate = frame.estimate.as_ref()?;
    Some(PoseInFrame {
        timestamp: Some(timestamp(frame.time_ns)),
        frame_id: WORLD.to_owned(),
        pose: Some(pose(
            vector(estimate.position_m),
            orientation(estimate.orientation_xyzw),
        )),
    })
}

/// `/tf`: world to bar, and world to each fingertip (`finger N tip`, world-aligned).
pub fn transforms_message(frame: &LogFrame) -> FrameTransforms {
    let timestamp = Some(timestamp(frame.time_ns));
    let bar = bar_pose(&frame.bar);
    let mut transforms = vec![FrameTransform {
        timestamp,
        parent_frame_id: WORLD.to_owned(),
        child_frame_id: BAR_FRAME.to_owned(),
        translation: bar.position,
        rotation: bar.orientation,
    }];
    transforms.extend(
        frame
            .fingers
            .iter()
            .enumerate()
            .map(|(i, finger)| FrameTransform {
                timestamp,
                parent_frame_id: WORLD.to_owned(),
                child_frame_id: format!("finger {} tip", i + 1),
                translation: Some(vector3(vector(finger.tip.position_m))),
                rotation: Some(quaternion(UnitQuaternion::identity())),
            }),
    );
    FrameTransforms { transforms }
}

/// `/scene`: the bar, the fingers, their contacts and forces.
pub fn scene_message(frame: &LogFrame) -> SceneUpdate {
    let mut entities = vec![bar_entity(frame.time_ns, &frame.bar)];
    for (i, finger) in frame.fingers.iter().enumerate() {
        entities.push(finger_entity(frame.time_ns, i, finger));
        entities.push(contact_entity(frame.time_ns, i, finger.contact.as_ref()));
        entities.push(command_entity(frame.time_ns, i, finger));
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

fn bar_entity(time_ns: u64, bar: &BarFrame) -> SceneEntity {
    let mut entity = entity(time_ns, WORLD, "bar".to_owned());
    let half = if bar.length_m.is_finite() {
        bar.length_m / 2.0
    } else {
        0.0
    };
    let corner = |v: &[f64; 2], z: f64| point3(vector([v[0], v[1], z]));
    let section = &bar.cross_section_m;
    let mut points = Vec::new();
    for i in 1..section.len().saturating_sub(1) {
        let (a, b, c) = (&section[0], &section[i], &section[i + 1]);
        points.extend([corner(a, half), corner(b, half), corner(c, half)]);
        points.extend([corner(a, -half), corner(c, -half), corner(b, -half)]);
    }
    for (i, a) in section.iter().enumerate() {
        let b = &section[(i + 1) % section.len()];
        points.extend([corner(a, -half), corner(b, -half), corner(b, half)]);
        points.extend([corner(a, -half), corner(b, half), corner(a, half)]);
    }
    let pose = bar_pose(bar);
    entity.triangles.push(TriangleListPrimitive {
        pose: Some(pose),
        points,
        color: Some(BAR_COLOR),
        colors: Vec::new(),
        indices: Vec::new(),
    });
    for z in [-half, half] {
        entity.lines.push(LinePrimitive {
            r#type: LineType::LineLoop.into(),
            pose: Some(pose),
            thickness: 0.0005,
            scale_invariant: false,
            points: section.iter().map(|v| corner(v, z)).collect(),
            color: Some(OUTLINE_COLOR),
            colors: Vec::new(),
            indices: Vec::new(),
        });
    }
    entity
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() { x } else { 0.0 }
}

fn sphere(center: Vector3<f64>, diameter: f64, color: Color) -> SpherePrimitive {
    SpherePrimitive {
        pose: Some(pose(center, UnitQuaternion::identity())),
        size: Some(vector3(vector([diameter; 3]))),
        color: Some(color),
    }
}

/// A cylinder of `radius` with its axis along `axis` through `center`.
fn cylinder(
    center: Vector3<f64>,
    axis: Vector3<f64>,
    radius: f64,
    length: f64,
    color: Color,
) -> CylinderPrimitive {
    let diameter = 2.0 * finite_or_zero(radius);
    CylinderPrimitive {
        pose: Some(pose(center, rotation_onto(Vector3::z_axis(), axis))),
        size: Some(vector3(vector([diameter, diameter, length]))),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(color),
    }
}

fn finger_entity(time_ns: u64, index: usize, finger: &FingerFrame) -> SceneEntity {
    let mut entity = entity(time_ns, WORLD, format!("finger {}", index + 1));
    let color = finger_color(index);
    for link in &finger.links {
        let (start, end) = (vector(link.start_m), vector(link.end_m));
        let diameter = 2.0 * finite_or_zero(link.radius_m);
        entity.cylinders.push(cylinder(
            (start + end) / 2.0,
            end - start,
            link.radius_m,
            (end - start).norm(),
            color,
        ));
        entity.spheres.push(sphere(start, diameter, color));
        entity.spheres.push(sphere(end, diameter, color));
    }
    let tip = &finger.tip;
    let tip_color = Color { a: 0.9, ..color };
    entity.cylinders.push(cylinder(
        vector(tip.position_m),
        vector(tip.axis),
        tip.radius_m,
        finite_or_zero(tip.length_m),
        tip_color,
    ));
    entity
}

/// An arrow whose head ends at `head`, `force_n` long at [`FORCE_ARROW_M_PER_N`].
fn force_arrow(head: Vector3<f64>, force_n: Vector3<f64>, color: Color) -> Option<ArrowPrimitive> {
    let length = force_n.norm() * FORCE_ARROW_M_PER_N;
    let along = direction(force_n)?;
    let tail = head - along.into_inner() * length;
    let head_length = (0.25 * length).min(0.006);
    Some(ArrowPrimitive {
        pose: Some(pose(
            tail,
            rotation_onto(Vector3::x_axis(), along.into_inner()),
        )),
        shaft_length: length - head_length,
        shaft_diameter: 0.0015,
        head_length,
        head_diameter: 0.004,
        color: Some(color),
    })
}

fn contact_entity(time_ns: u64, index: usize, contact: Option<&ContactFrame>) -> SceneEntity {
    let mut entity = entity(time_ns, WORLD, format!("contact {}", index + 1));
    let Some(contact) = contact else {
        return entity;
    };
    let point = vector(contact.point_m);
    let marker = if contact.slipping {
        SLIP_COLOR
    } else {
        STICK_COLOR
    };
    entity.spheres.push(sphere(point, 0.003, marker));
    entity.arrows.extend(force_arrow(
        point,
        vector(contact.force_n),
        CONTACT_FORCE_COLOR,
    ));
    if let Some(inward) = direction(vector(contact.normal)) {
        let angle =
            finite_or_zero(contact.friction_angle_rad).clamp(0.0, MAX_DRAWN_FRICTION_ANGLE_RAD);
        let h = FRICTION_CONE_HEIGHT_M;
        let mut cone = cylinder(
            point - inward.into_inner() * (h / 2.0),
            inward.into_inner(),
            h * angle.tan(),
            h,
            CONE_COLOR,
        );
        cone.top_scale = 0.0;
        entity.cylinders.push(cone);
    }
    entity
}

fn command_entity(time_ns: u64, index: usize, finger: &FingerFrame) -> SceneEntity {
    let mut entity = entity(time_ns, WORLD, format!("command {}", index + 1));
    let color = Color {
        a: 0.6,
        ..finger_color(index)
    };
    entity.arrows.extend(force_arrow(
        vector(finger.tip.position_m),
        vector(finger.commanded.cartesian_n),
        color,
    ));
    entity
}

/// The position and orientation of `pose` (origin and identity where left out).
#[cfg(test)]
pub(crate) fn pose_of(pose: Option<&Pose>) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let p = pose.and_then(|p| p.position).unwrap_or_default();
    let o = pose.and_then(|p| p.orientation).unwrap_or_default();
    (
        Vector3::new(p.x, p.y, p.z),
        orientation([o.x, o.y, o.z, o.w]),
    )
}

/// Whether every number in `message` is finite (its debug text has no NaN or inf; no
/// entity or frame name holds either).
#[cfg(test)]
pub(crate) fn all_finite(message: &impl std::fmt::Debug) -> bool {
    let text = format!("{message:?}");
    !text.contains("NaN") && !text.contains("inf")
}

/// Where the arrow of `arrow` has its head: tail plus the full length along its direction.
#[cfg(test)]
pub(crate) fn arrow_head(arrow: &ArrowPrimitive) -> nalgebra::Point3<f64> {
    let (tail, q) = pose_of(arrow.pose.as_ref());
    nalgebra::Point3::from(tail + q * Vector3::x() * (arrow.shaft_length + arrow.head_length))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::synthetic::rotating_bar;

    fn entity<'a>(update: &'a SceneUpdate, id: &str) -> &'a SceneEntity {
        update.entities.iter().find(|e| e.id == id).unwrap()
    }

    #[test]
    fn the_prism_has_two_caps_and_a_quad_per_face() {
        let frame = &rotating_bar(0.0, 1, 0)[0];
        let n = frame.bar.cross_section_m.len();
        let scene = scene_message(frame);
        let bar = entity(&scene, "bar");
        let points = &bar.triangles[0].points;
        // Caps: 2 (n - 2) triangles; sides: 2 n.
        assert_eq!(points.len(), 3 * (2 * (n - 2) + 2 * n));
        let half = frame.bar.length_m / 2.0;
        assert!(points.iter().all(|p| (p.z.abs() - half).abs() < 1e-12));
    }

    #[test]
    fn the_contact_force_arrow_ends_at_the_contact_point_pointing_with_the_force() {
        let frame = &rotating_bar(1.0, 5, 1_000_000_000)[2];
        let scene = scene_message(frame);
        for (i, finger) in frame.fingers.iter().enumerate() {
            let contact_entity = entity(&scene, &format!("contact {}", i + 1));
            let Some(contact) = finger.contact else {
                assert!(contact_entity.arrows.is_empty() && contact_entity.spheres.is_empty());
                continue;
            };
            let arrow = &contact_entity.arrows[0];
            let head = arrow_head(arrow);
            assert!((head.coords - Vector3::from(contact.point_m)).norm() < 1e-9);
            let length = arrow.shaft_length + arrow.head_length;
            let force = Vector3::from(contact.force_n);
            assert!((length - force.norm() * FORCE_ARROW_M_PER_N).abs() < 1e-12);
        }
    }

    #[test]
    fn the_friction_cone_has_its_apex_at_the_contact_and_opens_outward() {
        let frame = &rotating_bar(0.3, 3, 1_000_000_000)[1];
        let scene = scene_message(frame);
        let (i, contact) = frame
            .fingers
            .iter()
            .enumerate()
            .find_map(|(i, f)| f.contact.map(|c| (i, c)))
            .unwrap();
        let cone = entity(&scene, &format!("contact {}", i + 1)).cylinders[0];
        assert_eq!((cone.top_scale, cone.bottom_scale), (0.0, 1.0));
        let (c, q) = pose_of(cone.pose.as_ref());
        let z = q * Vector3::z();
        let size = cone.size.unwrap();
        let apex = c + z * (size.z / 2.0);
        assert!((apex - Vector3::from(contact.point_m)).norm() < 1e-9);
        assert!(
            (z - Vector3::from(contact.normal)).norm() < 1e-9,
            "apex side is inward"
        );
        let half_width = size.x / 2.0;
        assert!((half_width / size.z - contact.friction_angle_rad.tan()).abs() < 1e-9);
    }

    #[test]
    fn degenerate_frames_draw_without_nan() {
        let mut frame = rotating_bar(0.0, 1, 0).remove(0);
        frame.bar.orientation_xyzw = [0.0; 4];
        frame.bar.length_m = f64::NAN;
        frame.fingers[0].tip.axis = [0.0; 3];
        frame.fingers[0].commanded.cartesian_n = [f64::INFINITY, 0.0, 0.0];
        if let Some(c) = frame.fingers[1].contact.as_mut() {
            c.normal = [f64::NAN; 3];
            c.friction_angle_rad = f64::NAN;
        }
        let scene = scene_message(&frame);
        assert!(all_finite(&scene), "a non-finite number leaked: {scene:?}");
    }
}
