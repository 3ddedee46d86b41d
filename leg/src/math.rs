//! The model's transcendental functions, each from the `libm` crate: a pure-Rust
//! port of musl's, compiled into every product. The C library's own differ by
//! platform and CPU (Windows' CRT rounds otherwise than glibc, and glibc picks an
//! FMA variant by CPU at run time), so with them the same FMU gave other bits
//! on another machine. With these, the study, the map, both FMUs and the plant
//! process compute the same bits on x86-64 (with or without FMA), aarch64 and
//! Windows. `leg/tests/math_accuracy.rs` holds each to the exact value over
//! the ranges the model reaches and beyond: sin, cos and acos within 1 ulp,
//! atan2 and tanh within the 1.07 and 1.21 ulps musl's algorithms reach.
//!
//! The model calls nothing else that rounds: `sqrt` and the arithmetic are
//! IEEE-exact everywhere, and Rust never fuses a multiply and an add unasked.

/// sin x and cos x.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// The angle of (x, y), in (−π, π].
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

#[inline]
pub fn tanh(x: f64) -> f64 {
    libm::tanh(x)
}

// No `exp`: the reference model's matrix exponential (quadleg-core) is a
// Taylor series of plain arithmetic, and nothing else in the model needs one.
