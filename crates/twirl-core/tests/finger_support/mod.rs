//! Shared by the finger and contact tests: an independent f64 forward
//! kinematics (the strategies are `twirl_core::proptest_strategies`).
#![allow(dead_code)]

use nalgebra::{Matrix3, Vector3};
use twirl_core::finger::FingerGeometry;

pub type V64 = Vector3<f64>;
pub type M64 = Matrix3<f64>;

pub fn v64(v: &Vector3<f32>) -> V64 {
    v.map(f64::from)
}

fn rot64(axis: &V64, angle: f64) -> M64 {
    let a = axis.normalize();
    let k = a.cross_matrix();
    M64::identity() + k * angle.sin() + k * k * (1.0 - angle.cos())
}

/// World poses of the chain in f64: joint positions, world axes, the tip
/// (nominal contact) and the distal link's rotation (world from link 3).
pub struct Fk64 {
    pub joints: [V64; 3],
    pub axes: [V64; 3],
    pub tip: V64,
    pub distal_rotation: M64,
}

pub fn fk64(g: &FingerGeometry, q: &[f64; 3]) -> Fk64 {
    let mut r = g.base_rotation.matrix().map(f64::from);
    let mut p = v64(&g.base_position);
    let mut joints = [V64::zeros(); 3];
    let mut axes = [V64::zeros(); 3];
    for i in 0..3 {
        joints[i] = p;
        axes[i] = r * v64(&g.joints[i].axis);
        r *= rot64(&v64(&g.joints[i].axis), q[i]);
        p += r * v64(&g.joints[i].link);
    }
    Fk64 {
        joints,
        axes,
        tip: p,
        distal_rotation: r,
    }
}

/// A point of the distal link in f64: `length` along its centre line and
/// `radius` out at `angle` from the pad (link-3 frame built like the
/// library's, but independently from the zero-angle data).
pub fn contact64(g: &FingerGeometry, q: &[f64; 3], length: f64, angle: f64, radius: f64) -> V64 {
    let fk = fk64(g, q);
    let d0 = v64(&g.joints[2].link).normalize();
    let pad0 = v64(&g.joints[2].axis).cross(&d0).normalize();
    let side0 = d0.cross(&pad0);
    let j3 = fk.joints[2];
    j3 + fk.distal_rotation * (d0 * length + (pad0 * angle.cos() + side0 * angle.sin()) * radius)
}

pub fn q64(q: &[f32; 3]) -> [f64; 3] {
    q.map(f64::from)
}

/// Central difference of `f` along joint `i`.
pub fn d_dq(f: impl Fn(&[f64; 3]) -> V64, q: &[f64; 3], i: usize) -> V64 {
    let h = 1e-6;
    let mut a = *q;
    let mut b = *q;
    a[i] += h;
    b[i] -= h;
    (f(&a) - f(&b)) / (2.0 * h)
}
