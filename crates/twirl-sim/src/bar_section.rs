//! The bar's cross-section: a convex polygon in the twirling plane.
//!
//! Faces are numbered counter-clockwise: face `i` runs from vertex `i` to
//! vertex `i + 1`. The polygon is shifted so that its centroid (the bar's
//! centre of mass) is the origin, the nominal bar centre of the world frame.
//! The regular shapes put a face at the bottom (inward normal +y) and, for
//! the hexagon and rectangle, its parallel partner at the top: the pair the
//! hand pinches.

use serde::{Deserialize, Serialize};

use crate::config_error::{ConfigError, positive};

/// Shape and size of the bar's cross-section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BarShape {
    /// A regular hexagon (60 degrees per regrasp is its symmetry).
    Hexagon {
        /// Distance between parallel faces, m.
        across_flats_m: f32,
    },
    /// A rectangle, faces at y = +-height/2.
    Rectangle {
        /// Extent along x, m.
        width_m: f32,
        /// Extent along y (across the pinched faces), m.
        height_m: f32,
    },
    /// An equilateral triangle, one face at the bottom.
    Triangle {
        /// Side length, m.
        side_m: f32,
    },
    /// Any convex polygon, vertices in either winding order, m.
    Polygon {
        /// The vertices (x, y), at least three.
        vertices_m: Vec<[f32; 2]>,
    },
}

impl Default for BarShape {
    /// The 4 cm hexagon: with 5 mm fingertips a 60-degree roll moves the
    /// contact r_f pi/3 = 5.2 mm, well inside the 11.5 mm half face
    /// (a 2.5 cm bar, tried, ran the contacts off its faces).
    fn default() -> Self {
        Self::Hexagon {
            across_flats_m: 0.04,
        }
    }
}

/// One face of the cross-section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Face {
    /// Midpoint, m.
    pub midpoint: [f32; 2],
    /// Unit inward normal (pointing into the bar).
    pub inward_normal: [f32; 2],
    /// Unit direction from the face's first vertex to its second
    /// (counter-clockwise about the bar).
    pub direction: [f32; 2],
    /// Length, m.
    pub length: f32,
}

/// A validated convex cross-section, counter-clockwise, centroid at the
/// origin.
#[derive(Debug, Clone, PartialEq)]
pub struct BarSection {
    vertices: Vec<[f32; 2]>,
}

fn cross(a: [f32; 2], b: [f32; 2]) -> f32 {
    a[0] * b[1] - a[1] * b[0]
}

fn sub(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn regular(n: usize, circumradius: f32) -> Vec<[f32; 2]> {
    // Start half a sector below -y so that face (n-1)..0 ... face 0 is
    // centred on -y: vertex k at angle -pi/2 - pi/n + 2 pi k / n.
    (0..n)
        .map(|k| {
            let a = -core::f32::consts::FRAC_PI_2 - core::f32::consts::PI / n as f32
                + core::f32::consts::TAU * k as f32 / n as f32;
            [circumradius * a.cos(), circumradius * a.sin()]
        })
        .collect()
}

impl BarSection {
    /// Builds and checks the section of `shape`; `field` names the shape in
    /// errors (`bar.shape`).
    pub fn new(shape: &BarShape, field: &str) -> Result<Self, ConfigError> {
        let vertices = match shape {
            BarShape::Hexagon { across_flats_m } => {
                positive(&format!("{field}.across_flats_m"), *across_flats_m)?;
                regular(6, across_flats_m / 3f32.sqrt())
            }
            BarShape::Rectangle { width_m, height_m } => {
                positive(&format!("{field}.width_m"), *width_m)?;
                positive(&format!("{field}.height_m"), *height_m)?;
                let (w, h) = (0.5 * width_m, 0.5 * height_m);
                vec![[-w, -h], [w, -h], [w, h], [-w, h]]
            }
            BarShape::Triangle { side_m } => {
                positive(&format!("{field}.side_m"), *side_m)?;
                regular(3, side_m / 3f32.sqrt())
            }
            BarShape::Polygon { vertices_m } => {
                Self::check_polygon(vertices_m, &format!("{field}.vertices_m"))?
            }
        };
        Ok(Self::centred(vertices))
    }

    /// Checks that `vertices` form a strictly convex simple polygon and
    /// returns them counter-clockwise.
    fn check_polygon(vertices: &[[f32; 2]], field: &str) -> Result<Vec<[f32; 2]>, ConfigError> {
        let n = vertices.len();
        if n < 3 {
            return Err(ConfigError::new(
                field,
                format!("{n} vertices"),
                "need at least 3",
            ));
        }
        for (i, v) in vertices.iter().enumerate() {
            for (c, value) in v.iter().enumerate() {
                if !value.is_finite() {
                    return Err(ConfigError::new(
                        format!("{field}[{i}][{c}]"),
                        value,
                        "must be finite",
                    ));
                }
            }
        }
        let edge = |i: usize| sub(vertices[(i + 1) % n], vertices[i]);
        let area2: f32 = (0..n)
            .map(|i| cross(vertices[i], vertices[(i + 1) % n]))
            .sum();
        let sign = area2.signum();
        let mut turning = 0.0f32;
        for i in 0..n {
            let (a, b) = (edge(i), edge((i + 1) % n));
            let c = cross(a, b);
            let scale = (a[0].hypot(a[1]) * b[0].hypot(b[1])).max(f32::MIN_POSITIVE);
            let vertex = (i + 1) % n;
            if c.abs() <= 1e-6 * scale {
                return Err(ConfigError::new(
                    format!("{field}[{vertex}]"),
                    format!("{:?}", vertices[vertex]),
                    "repeated or collinear vertex: the polygon must be strictly convex",
                ));
            }
            if c.signum() != sign {
                return Err(ConfigError::new(
                    format!("{field}[{vertex}]"),
                    format!("{:?}", vertices[vertex]),
                    "the polygon is not convex here",
                ));
            }
            turning += c.atan2(a[0] * b[0] + a[1] * b[1]);
        }
        // A star polygon turns the same way at every vertex but winds more
        // than once.
        if (turning.abs() - core::f32::consts::TAU).abs() > 1e-3 {
            return Err(ConfigError::new(
                field,
                format!("{vertices:?}"),
                "the polygon crosses itself (it winds more than once)",
            ));
        }
        let mut ccw = vertices.to_vec();
        if sign < 0.0 {
            ccw.reverse();
        }
        Ok(ccw)
    }

    fn centred(vertices: Vec<[f32; 2]>) -> Self {
        let n = vertices.len();
        let (mut area2, mut cx, mut cy) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..n {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            let c = f64::from(cross(a, b));
            area2 += c;
            cx += (f64::from(a[0]) + f64::from(b[0])) * c;
            cy += (f64::from(a[1]) + f64::from(b[1])) * c;
        }
        let (cx, cy) = ((cx / (3.0 * area2)) as f32, (cy / (3.0 * area2)) as f32);
        Self {
            vertices: vertices.iter().map(|v| [v[0] - cx, v[1] - cy]).collect(),
        }
    }

    /// Vertices, counter-clockwise, m.
    pub fn vertices(&self) -> &[[f32; 2]] {
        &self.vertices
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.vertices.len()
    }

    /// Face `i` (modulo the face count).
    pub fn face(&self, i: usize) -> Face {
        let n = self.vertices.len();
        let (a, b) = (self.vertices[i % n], self.vertices[(i + 1) % n]);
        let d = sub(b, a);
        let length = d[0].hypot(d[1]);
        let direction = [d[0] / length, d[1] / length];
        Face {
            midpoint: [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])],
            // Counter-clockwise winding: the interior is to the left.
            inward_normal: [-direction[1], direction[0]],
            direction,
            length,
        }
    }

    /// The face whose inward normal is closest to `normal` (a unit vector).
    pub fn face_facing(&self, normal: [f32; 2]) -> usize {
        (0..self.face_count())
            .max_by(|&i, &j| {
                let dot = |k: usize| {
                    let n = self.face(k).inward_normal;
                    n[0] * normal[0] + n[1] * normal[1]
                };
                dot(i).total_cmp(&dot(j))
            })
            .unwrap_or(0)
    }

    /// Area, m^2.
    pub fn area(&self) -> f32 {
        let n = self.vertices.len();
        0.5 * (0..n)
            .map(|i| cross(self.vertices[i], self.vertices[(i + 1) % n]))
            .sum::<f32>()
    }

    /// Largest distance of a vertex from the centroid, m.
    pub fn circumradius(&self) -> f32 {
        self.vertices
            .iter()
            .map(|v| v[0].hypot(v[1]))
            .fold(0.0, f32::max)
    }

    /// Signed distance of point `p` (m) outside the section: positive
    /// outside, negative inside (the largest face-plane distance, exact
    /// inside and a lower bound outside).
    pub fn distance_outside(&self, p: [f32; 2]) -> f32 {
        (0..self.face_count())
            .map(|i| {
                let f = self.face(i);
                let d = sub(p, f.midpoint);
                -(d[0] * f.inward_normal[0] + d[1] * f.inward_normal[1])
            })
            .fold(f32::NEG_INFINITY, f32::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn hexagon_has_parallel_faces_at_plus_minus_half_across_flats() {
        let s = BarSection::new(&BarShape::default(), "bar.shape").unwrap();
        assert_eq!(s.face_count(), 6);
        let bottom = s.face(s.face_facing([0.0, 1.0]));
        let top = s.face(s.face_facing([0.0, -1.0]));
        assert!((bottom.midpoint[1] + 0.02).abs() < 1e-6);
        assert!((top.midpoint[1] - 0.02).abs() < 1e-6);
        assert!((bottom.inward_normal[1] - 1.0).abs() < 1e-6);
        assert!((bottom.length - 0.04 / 3f32.sqrt()).abs() < 1e-6);
        assert!((s.area() - 3f32.sqrt() / 2.0 * 0.04 * 0.04).abs() < 1e-8);
    }

    #[test]
    fn triangle_is_centred_with_a_bottom_face() {
        let s = BarSection::new(&BarShape::Triangle { side_m: 0.03 }, "bar.shape").unwrap();
        let f = s.face(s.face_facing([0.0, 1.0]));
        assert!((f.inward_normal[1] - 1.0).abs() < 1e-6);
        // Inradius of an equilateral triangle: side / (2 sqrt 3).
        assert!((f.midpoint[1] + 0.03 / (2.0 * 3f32.sqrt())).abs() < 1e-6);
    }

    #[test]
    fn rejects_bad_shapes_naming_the_field() {
        let e = BarSection::new(
            &BarShape::Hexagon {
                across_flats_m: -0.01,
            },
            "bar.shape",
        )
        .unwrap_err();
        assert_eq!(e.field, "bar.shape.across_flats_m");
        let dart = BarShape::Polygon {
            vertices_m: vec![[0.0, 0.0], [0.02, 0.01], [0.04, 0.0], [0.02, 0.03]],
        };
        let e = BarSection::new(&dart, "bar.shape").unwrap_err();
        assert_eq!(e.field, "bar.shape.vertices_m[1]");
        assert!(e.to_string().contains("not convex"), "{e}");
        let star: Vec<[f32; 2]> = (0..5)
            .map(|k| {
                let a = core::f32::consts::TAU * (2 * k) as f32 / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        let e = BarSection::new(&BarShape::Polygon { vertices_m: star }, "bar.shape").unwrap_err();
        assert!(e.reason.contains("crosses itself"), "{e}");
        let two = BarShape::Polygon {
            vertices_m: vec![[0.0, 0.0], [1.0, 0.0]],
        };
        assert!(BarSection::new(&two, "bar.shape").is_err());
        let dup = BarShape::Polygon {
            vertices_m: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        };
        assert!(BarSection::new(&dup, "bar.shape").is_err());
    }

    proptest! {
        /// Any convex polygon (points on a circle at sorted angles), in
        /// either winding, is accepted, turned counter-clockwise and
        /// centred; every inward normal points at the centroid.
        #[test]
        fn convex_polygons_are_accepted_and_centred(
            mut angles in proptest::collection::vec(0.0f32..core::f32::consts::TAU, 3..10),
            reverse: bool,
            ox in -0.05f32..0.05, oy in -0.05f32..0.05,
        ) {
            angles.sort_by(f32::total_cmp);
            angles.dedup_by(|a, b| (*a - *b).abs() < 0.2);
            prop_assume!(angles.len() >= 3);
            prop_assume!(core::f32::consts::TAU - (angles[angles.len() - 1] - angles[0]) > 0.2);
            let mut v: Vec<[f32; 2]> = angles.iter().map(|a| [ox + 0.02 * a.cos(), oy + 0.02 * a.sin()]).collect();
            if reverse { v.reverse(); }
            let s = BarSection::new(&BarShape::Polygon { vertices_m: v }, "bar.shape").unwrap();
            prop_assert!(s.area() > 0.0);
            for i in 0..s.face_count() {
                let f = s.face(i);
                let to_centre = [-f.midpoint[0], -f.midpoint[1]];
                prop_assert!(to_centre[0] * f.inward_normal[0] + to_centre[1] * f.inward_normal[1] > 0.0);
            }
            prop_assert!(s.distance_outside([0.0, 0.0]) < 0.0);
        }
    }
}
