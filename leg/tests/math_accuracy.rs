//! quadleg_leg::math against exact values: `tests/data/math_reference.txt`
//! (mpmath at 200 bits, written by tests/python/math_reference.py) gives, for
//! every case, the correctly rounded double r and where the exact value lies
//! from it in ulps of r. The error of a result y is then |(y − r)/ulp(r) −
//! offset| ulps (in the smaller spacing where r is a power of two), and each
//! function is held to its bound.
//!
//! sin, cos and acos are within 1 ulp everywhere in the table (faithfully
//! rounded). libm's atan2 and tanh are not quite: musl's algorithms reach 1.07
//! and 1.21 ulps at a few points (atan2 where x < 0 subtracts from π; tanh
//! near |x| = 0.55 divides by 1 + e^{2x}), so their bounds are what they
//! reach, and the test fails if they reach further.

use std::collections::BTreeMap;

use quadleg_leg::math;

fn value(hex: &str) -> f64 {
    f64::from_bits(u64::from_str_radix(hex, 16).expect("16 hex digits"))
}

/// The spacing of doubles at r's magnitude, upwards.
fn ulp(r: f64) -> f64 {
    r.abs().next_up() - r.abs()
}

/// The spacing below |r|: half the upward one at a power of two. Errors are
/// measured in it, so that a result or an exact value just under a power of
/// two is not judged in ulps twice their size.
fn ulp_below(r: f64) -> f64 {
    r.abs() - r.abs().next_down()
}

/// Each function's largest error, in ulps, that the test accepts.
const BOUNDS: [(&str, f64); 5] = [
    ("sin", 1.0),
    ("cos", 1.0),
    ("acos", 1.0),
    ("atan2", 1.1),
    ("tanh", 1.25),
];

#[test]
fn every_function_is_within_its_bound_of_the_exact_value() {
    let table = include_str!("data/math_reference.txt");
    let mut worst: BTreeMap<&str, (f64, String)> = BTreeMap::new();
    let mut cases = 0;
    for line in table.lines().filter(|l| !l.starts_with('#')) {
        let f: Vec<&str> = line.split(' ').collect();
        let (name, got, arity) = match f[0] {
            "sin" => ("sin", math::sin_cos(value(f[1])).0, 1),
            "cos" => ("cos", math::sin_cos(value(f[1])).1, 1),
            "atan2" => ("atan2", math::atan2(value(f[1]), value(f[2])), 2),
            "acos" => ("acos", math::acos(value(f[1])), 1),
            "tanh" => ("tanh", math::tanh(value(f[1])), 1),
            other => panic!("unknown function {other}"),
        };
        let r = value(f[1 + arity]);
        let offset: f64 = f[2 + arity].parse().expect("an offset in ulps");
        // y − r is exact for neighbours, and both spacings powers of two.
        let error = ((got - r) - offset * ulp(r)).abs() / ulp_below(r).min(ulp(r));
        assert!(!error.is_nan(), "{name}({:?}) = {got}", &f[1..1 + arity]);
        cases += 1;
        let entry = worst.entry(name).or_insert((0.0, String::new()));
        if error > entry.0 {
            *entry = (error, format!("{name}({:?}) = {got:e}", &f[1..1 + arity]));
        }
    }
    assert!(cases > 8000, "{cases} cases");
    for (name, bound) in BOUNDS {
        let (error, case) = &worst[name];
        println!("{name}: at most {error:.3} ulp ({case})");
        assert!(
            error < &bound,
            "{name}: {error:.3} ulp at {case}, beyond {bound}"
        );
    }
}

#[test]
fn sin_and_cos_alone_are_sin_cos() {
    for x in [-3.0, -0.1, 0.0, 0.7, 2.5, 1e6] {
        assert_eq!(math::sin_cos(x), (math::sin(x), math::cos(x)));
    }
}
