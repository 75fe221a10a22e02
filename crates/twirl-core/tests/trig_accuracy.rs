//! Accuracy of `trig::sin_cos` against f64 libm on the same f32 input.
//!
//! The bound, 1.5e-7, is about 2 ulp of 1: the servo needs torques within
//! 1e-5 N m of an f64 evaluation, and speed is not bought with accuracy.

use proptest::prelude::*;
use twirl_core::trig::{REDUCTION_LIMIT, sin_cos};

const MAX_ABS_ERROR: f64 = 1.5e-7;

/// Largest absolute error of `f` over `xs`, sine and cosine together.
fn max_error(xs: impl Iterator<Item = f32>, f: impl Fn(f32) -> (f32, f32)) -> (f64, f32) {
    let mut worst = (0.0_f64, 0.0_f32);
    for x in xs {
        let (s, c) = f(x);
        let x64 = f64::from(x);
        let e = (f64::from(s) - libm::sin(x64))
            .abs()
            .max((f64::from(c) - libm::cos(x64)).abs());
        // NaN must not hide: treat it as the worst error.
        if e.is_nan() || e > worst.0 {
            worst = (e, x);
        }
    }
    worst
}

fn grid(lo: f32, hi: f32, n: u32) -> impl Iterator<Item = f32> {
    let (lo, hi) = (f64::from(lo), f64::from(hi));
    (0..=n).map(move |i| (lo + (hi - lo) * f64::from(i) / f64::from(n)) as f32)
}

#[test]
fn dense_on_minus_ten_to_ten() {
    let (ours, at) = max_error(grid(-10.0, 10.0, 2_000_000), sin_cos);
    let (libm_err, _) = max_error(grid(-10.0, 10.0, 2_000_000), libm::sincosf);
    println!("[-10, 10]: ours {ours:.3e} at {at}, libm::sincosf {libm_err:.3e}");
    assert!(ours <= MAX_ABS_ERROR, "error {ours:e} at x = {at}");
}

#[test]
fn sparse_up_to_the_reduction_limit() {
    let (ours, at) = max_error(grid(-REDUCTION_LIMIT, REDUCTION_LIMIT, 2_000_000), sin_cos);
    let (libm_err, _) = max_error(
        grid(-REDUCTION_LIMIT, REDUCTION_LIMIT, 2_000_000),
        libm::sincosf,
    );
    println!("[-1e4, 1e4]: ours {ours:.3e} at {at}, libm::sincosf {libm_err:.3e}");
    assert!(ours <= MAX_ABS_ERROR, "error {ours:e} at x = {at}");
}

/// Next to multiples of pi/2 the reduced argument is all cancellation: the
/// hardest inputs for the reduction.
#[test]
fn next_to_multiples_of_half_pi() {
    let k_max = (f64::from(REDUCTION_LIMIT) / core::f64::consts::FRAC_PI_2) as i32;
    let xs = (-k_max..=k_max).flat_map(|k| {
        let centre = (f64::from(k) * core::f64::consts::FRAC_PI_2) as f32;
        (-4..=4).map(move |d: i32| f32::from_bits(centre.to_bits().wrapping_add_signed(d)))
    });
    let (ours, at) = max_error(xs.filter(|x| x.abs() <= REDUCTION_LIMIT), sin_cos);
    println!("near k pi/2: ours {ours:.3e} at {at}");
    assert!(ours <= MAX_ABS_ERROR, "error {ours:e} at x = {at}");
}

#[test]
fn fallback_beyond_the_limit_matches_libm() {
    for x in [
        REDUCTION_LIMIT.next_up(),
        1.0e5,
        -3.0e7,
        1.0e30,
        f32::MAX,
        f32::MIN,
    ] {
        assert_eq!(sin_cos(x), libm::sincosf(x), "x = {x}");
    }
}

#[test]
fn non_finite_gives_nan_like_libm() {
    for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "x = {x}");
    }
}

#[test]
fn exact_at_zero_and_odd_in_sine() {
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    assert!(sin_cos(-0.0).0.is_sign_negative());
    assert_eq!(sin_cos(f32::MIN_POSITIVE), (f32::MIN_POSITIVE, 1.0));
}

proptest! {
    #[test]
    fn symmetric_and_on_the_unit_circle(x in -REDUCTION_LIMIT..REDUCTION_LIMIT) {
        let (s, c) = sin_cos(x);
        let (sn, cn) = sin_cos(-x);
        prop_assert_eq!(sn, -s);
        prop_assert_eq!(cn, c);
        prop_assert!((f64::from(s).powi(2) + f64::from(c).powi(2) - 1.0).abs() < 4e-7);
    }

    #[test]
    fn any_finite_input_within_the_bound(x in proptest::num::f32::NORMAL | proptest::num::f32::SUBNORMAL | proptest::num::f32::ZERO) {
        let (s, c) = sin_cos(x);
        prop_assert!((f64::from(s) - libm::sin(f64::from(x))).abs() <= MAX_ABS_ERROR);
        prop_assert!((f64::from(c) - libm::cos(f64::from(x))).abs() <= MAX_ABS_ERROR);
    }
}
