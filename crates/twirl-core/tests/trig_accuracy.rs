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

/// atan2's bound, 2.2e-7 rad: near pi the final sum's rounding alone is half
/// an ulp of pi (1.2e-7); the ratio and the polynomial add the rest.
const ATAN2_MAX_ABS_ERROR: f64 = 2.2e-7;

fn atan2_error(y: f32, x: f32) -> f64 {
    let e = (f64::from(twirl_core::trig::atan2(y, x)) - f64::from(y).atan2(f64::from(x))).abs();
    if e.is_nan() { f64::INFINITY } else { e }
}

/// Points on circles of radius 1e-30 to 1e30 every 1e-5 rad or so, and
/// the points next to both axes and both diagonals, bit by bit.
#[test]
fn atan2_dense_round_the_circle() {
    let mut worst = (0.0_f64, 0.0_f32, 0.0_f32);
    for radius in [1e-30_f64, 1e-3, 0.05, 1.0, 7.0e3, 1e30] {
        for i in 0..=600_000 {
            let a = -core::f64::consts::PI + core::f64::consts::TAU * f64::from(i) / 600_000.0;
            let (y, x) = ((radius * a.sin()) as f32, (radius * a.cos()) as f32);
            let e = atan2_error(y, x);
            if e > worst.0 {
                worst = (e, y, x);
            }
        }
    }
    for d in -64..=64_i32 {
        for (y, x) in [
            (1.0_f32, 1.0_f32),
            (1.0, 0.0),
            (0.0, 1.0),
            (1.0, 0.414_213_57),
        ] {
            // Below zero's bits lie NaNs: nudge zero to the smallest
            // subnormals of either sign instead.
            let nudge = |v: f32| {
                let n = f32::from_bits(v.to_bits().wrapping_add_signed(d.abs()));
                if v == 0.0 && d < 0 {
                    -n
                } else if d < 0 {
                    f32::from_bits(v.to_bits() - d.unsigned_abs())
                } else {
                    n
                }
            };
            for (sy, sx) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                for (yy, xx) in [(nudge(y) * sy, x * sx), (y * sy, nudge(x) * sx)] {
                    let e = atan2_error(yy, xx);
                    if e > worst.0 {
                        worst = (e, yy, xx);
                    }
                }
            }
        }
    }
    println!("atan2: worst {:.3e} at ({}, {})", worst.0, worst.1, worst.2);
    assert!(
        worst.0 <= ATAN2_MAX_ABS_ERROR,
        "error {:e} at y = {}, x = {}",
        worst.0,
        worst.1,
        worst.2
    );
}

#[test]
fn atan2_special_values_as_libm() {
    let specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MIN_POSITIVE,
        f32::MAX,
    ];
    for &y in &specials {
        for &x in &specials {
            let (ours, libm) = (twirl_core::trig::atan2(y, x), libm::atan2f(y, x));
            assert!(
                (ours - libm).abs() <= 2.4e-7 && ours.is_sign_negative() == libm.is_sign_negative(),
                "atan2({y}, {x}) = {ours}, libm {libm}"
            );
        }
    }
    assert!(twirl_core::trig::atan2(f32::NAN, 1.0).is_nan());
    assert!(twirl_core::trig::atan2(1.0, f32::NAN).is_nan());
}

proptest! {
    #[test]
    fn atan2_any_finite_input_within_the_bound(
        y in proptest::num::f32::NORMAL | proptest::num::f32::SUBNORMAL | proptest::num::f32::ZERO,
        x in proptest::num::f32::NORMAL | proptest::num::f32::SUBNORMAL | proptest::num::f32::ZERO,
    ) {
        prop_assert!(atan2_error(y, x) <= ATAN2_MAX_ABS_ERROR, "atan2({}, {})", y, x);
    }

    #[test]
    fn bounded_sin_cos_within_the_bound(x in -REDUCTION_LIMIT..REDUCTION_LIMIT) {
        let (s, c) = twirl_core::trig::sin_cos_bounded(x);
        prop_assert!((f64::from(s) - libm::sin(f64::from(x))).abs() <= MAX_ABS_ERROR);
        prop_assert!((f64::from(c) - libm::cos(f64::from(x))).abs() <= MAX_ABS_ERROR);
    }
}

#[test]
fn bounded_sin_cos_dense_and_next_to_half_pi() {
    let (err, at) = max_error(
        grid(-10.0, 10.0, 2_000_000),
        twirl_core::trig::sin_cos_bounded,
    );
    assert!(err <= MAX_ABS_ERROR, "error {err:e} at x = {at}");
    let k_max = (f64::from(REDUCTION_LIMIT) / core::f64::consts::FRAC_PI_2) as i32;
    let xs = (-k_max..=k_max).flat_map(|k| {
        let centre = (f64::from(k) * core::f64::consts::FRAC_PI_2) as f32;
        (-4..=4).map(move |d: i32| f32::from_bits(centre.to_bits().wrapping_add_signed(d)))
    });
    let xs = xs.filter(|x| x.abs() <= REDUCTION_LIMIT);
    let (err, at) = max_error(xs, twirl_core::trig::sin_cos_bounded);
    assert!(err <= MAX_ABS_ERROR, "error {err:e} at x = {at}");
}

#[test]
fn bounded_sin_cos_is_sin_cos_at_tiny_and_limits() {
    assert_eq!(twirl_core::trig::sin_cos_bounded(-0.0), (0.0, 1.0));
    for x in [
        0.0,
        1e-30,
        -1e-30,
        -1e-6,
        2.4e-4,
        -2.5e-4,
        f32::MIN_POSITIVE,
        REDUCTION_LIMIT,
        -REDUCTION_LIMIT,
    ] {
        let (a, b) = (twirl_core::trig::sin_cos_bounded(x), sin_cos(x));
        assert_eq!(
            (a.0.to_bits(), a.1.to_bits()),
            (b.0.to_bits(), b.1.to_bits()),
            "x = {x}"
        );
    }
}
