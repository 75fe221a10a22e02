//! The Foxglove well-known messages the log uses, with our JSON Schemas for them.
//!
//! Field names and schema titles follow Foxglove's published schemas (`foxglove.SceneUpdate`,
//! `foxglove.FrameTransforms`, `foxglove.PoseInFrame` and their parts), so Foxglove draws the
//! channels in its 3D panel. Only the fields twirl fills are described; every array of a
//! `SceneEntity` is always written, empty or not.

use serde::Serialize;
use serde_json::Value;

use super::schema::{
    array, boolean, color, count, duration, number, object, point3, pose, primitive, quaternion,
    root, string, time, vector3,
};

/// Schema name of `/scene`.
pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";
/// Schema name of `/tf`.
pub const FRAME_TRANSFORMS: &str = "foxglove.FrameTransforms";
/// Schema name of `/bar/pose`.
pub const POSE_IN_FRAME: &str = "foxglove.PoseInFrame";

/// `time`: a timestamp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds past `sec`.
    pub nsec: u32,
}

impl Time {
    /// The timestamp `ns` nanoseconds after the start of the run.
    pub fn from_ns(ns: u64) -> Self {
        Self {
            sec: ns / 1_000_000_000,
            // The remainder is below 1e9, so it fits.
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// `duration`: used as the zero lifetime (entities live until replaced).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i64,
    /// Nanoseconds past `sec`.
    pub nsec: u32,
}

/// `foxglove.Vector3` and `foxglove.Point3`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Vector3 {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
}

impl From<[f64; 3]> for Vector3 {
    fn from([x, y, z]: [f64; 3]) -> Self {
        Self { x, y, z }
    }
}

impl From<nalgebra::Vector3<f64>> for Vector3 {
    fn from(v: nalgebra::Vector3<f64>) -> Self {
        Self {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

/// `foxglove.Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Quaternion {
    /// No rotation.
    pub const IDENTITY: Self = Self {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };
}

impl From<[f64; 4]> for Quaternion {
    fn from([x, y, z, w]: [f64; 4]) -> Self {
        Self { x, y, z, w }
    }
}

/// `foxglove.Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pose {
    /// Position, m.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

/// `foxglove.Color`, components 0 to 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Alpha.
    pub a: f64,
}

/// `foxglove.ArrowPrimitive`: identity orientation points along +x from the tail.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ArrowPrimitive {
    /// Tail position and direction.
    pub pose: Pose,
    /// Shaft length, m.
    pub shaft_length: f64,
    /// Shaft diameter, m.
    pub shaft_diameter: f64,
    /// Head length, m.
    pub head_length: f64,
    /// Head diameter, m.
    pub head_diameter: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.SpherePrimitive`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpherePrimitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Diameters along each axis, m.
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CylinderPrimitive`: flat faces perpendicular to local z; a `top_scale` of 0
/// makes a cone with its apex at +z.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CylinderPrimitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Bounding box size, m.
    pub size: Vector3,
    /// Bottom diameter as a fraction of the box.
    pub bottom_scale: f64,
    /// Top diameter as a fraction of the box.
    pub top_scale: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.LineType`: LINE_STRIP.
pub const LINE_STRIP: u8 = 0;
/// `foxglove.LineType`: LINE_LOOP.
pub const LINE_LOOP: u8 = 1;

/// `foxglove.LinePrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinePrimitive {
    /// `foxglove.LineType`.
    #[serde(rename = "type")]
    pub line_type: u8,
    /// Origin of the points.
    pub pose: Pose,
    /// Thickness, m (or pixels when `scale_invariant`).
    pub thickness: f64,
    /// Whether `thickness` is in pixels.
    pub scale_invariant: bool,
    /// The points.
    pub points: Vec<Vector3>,
    /// Colour of the whole line.
    pub color: Color,
    /// Per-point colours (unused: empty).
    pub colors: Vec<Color>,
    /// Indices into `points` (unused: empty).
    pub indices: Vec<u32>,
}

/// `foxglove.TriangleListPrimitive`: vertices taken three at a time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TriangleListPrimitive {
    /// Origin of the points.
    pub pose: Pose,
    /// Vertices.
    pub points: Vec<Vector3>,
    /// Colour of the whole surface.
    pub color: Color,
    /// Per-vertex colours (unused: empty).
    pub colors: Vec<Color>,
    /// Indices into `points` (unused: empty).
    pub indices: Vec<u32>,
}

/// A primitive kind twirl never fills (cubes, texts, models): always an empty array.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Unused {}

/// `foxglove.SceneEntity`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneEntity {
    /// Timestamp.
    pub timestamp: Time,
    /// Frame of reference.
    pub frame_id: String,
    /// Identifier: replaces the previous entity with the same id on the topic.
    pub id: String,
    /// Zero: lives until replaced.
    pub lifetime: Duration,
    /// Whether the entity follows `frame_id` as it moves.
    pub frame_locked: bool,
    /// Key-value metadata (unused: empty).
    pub metadata: Vec<KeyValuePair>,
    /// Arrows.
    pub arrows: Vec<ArrowPrimitive>,
    /// Cubes (unused).
    pub cubes: Vec<Unused>,
    /// Spheres.
    pub spheres: Vec<SpherePrimitive>,
    /// Cylinders and cones.
    pub cylinders: Vec<CylinderPrimitive>,
    /// Lines.
    pub lines: Vec<LinePrimitive>,
    /// Triangle lists.
    pub triangles: Vec<TriangleListPrimitive>,
    /// Texts (unused).
    pub texts: Vec<Unused>,
    /// Models (unused).
    pub models: Vec<Unused>,
}

impl SceneEntity {
    /// An empty entity in `frame_id`.
    pub fn new(time_ns: u64, frame_id: &str, id: String) -> Self {
        Self {
            timestamp: Time::from_ns(time_ns),
            frame_id: frame_id.to_owned(),
            id,
            lifetime: Duration::default(),
            frame_locked: false,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: Vec::new(),
            texts: Vec::new(),
            models: Vec::new(),
        }
    }
}

/// `foxglove.KeyValuePair`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyValuePair {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// `foxglove.SceneUpdate`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneUpdate {
    /// Deletions (unused: entities are replaced by id).
    pub deletions: Vec<Unused>,
    /// Entities to add or replace.
    pub entities: Vec<SceneEntity>,
}

/// `foxglove.FrameTransform`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameTransform {
    /// Timestamp.
    pub timestamp: Time,
    /// Parent frame.
    pub parent_frame_id: String,
    /// Child frame.
    pub child_frame_id: String,
    /// Child origin in the parent, m.
    pub translation: Vector3,
    /// Child orientation in the parent.
    pub rotation: Quaternion,
}

/// `foxglove.FrameTransforms`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameTransforms {
    /// The transforms.
    pub transforms: Vec<FrameTransform>,
}

/// `foxglove.PoseInFrame`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseInFrame {
    /// Timestamp.
    pub timestamp: Time,
    /// Frame of reference.
    pub frame_id: String,
    /// The pose.
    pub pose: Pose,
}

/// Schema of `/scene`.
pub fn scene_update_schema() -> Value {
    let entity = object(
        "foxglove.SceneEntity",
        "a visual element of the 3D scene",
        &[
            ("timestamp", time("timestamp of the entity")),
            ("frame_id", string("frame of reference")),
            ("id", string("replaces the previous entity with this id")),
            ("lifetime", duration("zero: lives until replaced")),
            ("frame_locked", boolean("follows frame_id as it moves")),
            (
                "metadata",
                array(
                    object(
                        "foxglove.KeyValuePair",
                        "a key and its value",
                        &[("key", string("key")), ("value", string("value"))],
                    ),
                    "metadata",
                ),
            ),
            ("arrows", array(arrow_schema(), "arrows")),
            ("cubes", unused("foxglove.CubePrimitive")),
            ("spheres", array(sphere_schema(), "spheres")),
            ("cylinders", array(cylinder_schema(), "cylinders and cones")),
            ("lines", array(line_schema(), "lines")),
            ("triangles", array(triangles_schema(), "triangle lists")),
            ("texts", unused("foxglove.TextPrimitive")),
            ("models", unused("foxglove.ModelPrimitive")),
        ],
    );
    root(
        SCENE_UPDATE,
        "entities of the 3D scene: bar, fingers, contacts, forces",
        &[
            ("deletions", unused("foxglove.SceneEntityDeletion")),
            ("entities", array(entity, "entities to add or replace")),
        ],
    )
}

fn unused(title: &str) -> Value {
    array(object(title, "not used by twirl", &[]), "always empty")
}

fn arrow_schema() -> Value {
    primitive(
        "foxglove.ArrowPrimitive",
        "an arrow; identity orientation points along +x",
        "tail position and direction",
        &[
            ("shaft_length", number("shaft length, m")),
            ("shaft_diameter", number("shaft diameter, m")),
            ("head_length", number("head length, m")),
            ("head_diameter", number("head diameter, m")),
        ],
    )
}

fn sphere_schema() -> Value {
    primitive(
        "foxglove.SpherePrimitive",
        "a sphere",
        "centre",
        &[("size", vector3("diameters, m"))],
    )
}

fn cylinder_schema() -> Value {
    primitive(
        "foxglove.CylinderPrimitive",
        "a cylinder or cone, flat faces perpendicular to local z",
        "centre",
        &[
            ("size", vector3("bounding box size, m")),
            ("bottom_scale", number("bottom diameter fraction, 0 to 1")),
            ("top_scale", number("top diameter fraction, 0 to 1")),
        ],
    )
}

fn line_schema() -> Value {
    primitive(
        "foxglove.LinePrimitive",
        "points joined by lines",
        "origin of the points",
        &[
            (
                "type",
                count("foxglove.LineType: 0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"),
            ),
            ("thickness", number("thickness, m")),
            ("scale_invariant", boolean("thickness in pixels")),
            ("points", array(point3("a point"), "points")),
            ("colors", array(color("a colour"), "per-point colours")),
            ("indices", array(count("an index"), "indices into points")),
        ],
    )
}

fn triangles_schema() -> Value {
    primitive(
        "foxglove.TriangleListPrimitive",
        "triangles, vertices taken three at a time",
        "origin of the points",
        &[
            ("points", array(point3("a vertex"), "vertices")),
            ("colors", array(color("a colour"), "per-vertex colours")),
            ("indices", array(count("an index"), "indices into points")),
        ],
    )
}

/// Schema of `/tf`.
pub fn frame_transforms_schema() -> Value {
    let transform = object(
        "foxglove.FrameTransform",
        "a transform from a parent frame to a child frame",
        &[
            ("timestamp", time("timestamp of the transform")),
            ("parent_frame_id", string("parent frame")),
            ("child_frame_id", string("child frame")),
            ("translation", vector3("child origin in the parent, m")),
            ("rotation", quaternion("child orientation in the parent")),
        ],
    );
    root(
        FRAME_TRANSFORMS,
        "transforms of the bar and the fingertips",
        &[("transforms", array(transform, "the transforms"))],
    )
}

/// Schema of `/bar/pose`.
pub fn pose_in_frame_schema() -> Value {
    root(
        POSE_IN_FRAME,
        "ground-truth pose of the bar",
        &[
            ("timestamp", time("timestamp of the pose")),
            ("frame_id", string("frame of reference")),
            ("pose", pose("the bar's pose")),
        ],
    )
}
