//! The model's transcendental functions, from the `libm` crate (a pure-Rust
//! port of musl's) and its constants, compiled into every product. The C library's own differ by
//! platform and CPU (Windows' CRT rounds otherwise than glibc, and glibc picks an
//! FMA variant by CPU at run time), so with them the same FMU gave other bits
//! on another machine. With these, the study, the map, both FMUs and the plant
//! process compute the same bits on x86-64 (with or without FMA), aarch64 and
//! Windows. `leg/tests/math_accuracy.rs` holds each to the exact value over
//! the ranges the model reaches and beyond: sin, cos and acos within 1 ulp,
//! atan2 and tanh within the 1.07 and 1.21 ulps musl's algorithms reach.
//!
//! sin and cos are one function, [`sin_cos_of`], written over [`Real`] for the
//! batched kernel; the rest call `libm` directly.
//!
//! The model calls nothing else that rounds: `sqrt` and the arithmetic are
//! IEEE-exact everywhere, and Rust never fuses a multiply and an add unasked.

/// sin x and cos x.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    sin_cos_of(x)
}

#[inline]
pub fn sin(x: f64) -> f64 {
    sin_cos(x).0
}

#[inline]
pub fn cos(x: f64) -> f64 {
    sin_cos(x).1
}

/// sin x and cos x in every lane of `x`: the model's one sine and cosine,
/// written over [`Real`] so that four runs in lock-step get the bits one run gets.
///
/// One Cody–Waite step takes x to y0 + y1 = x − nπ/2 with |y0| ≤ π/4, and musl's
/// kernel polynomials (`__sin`, `__cos`, the `libm` crate's constants) give
/// the sine and cosine of y0 + y1; n mod 4 picks which, and their signs. This is
/// musl's own reduction for |x| > 9π/4, without its branches for smaller |x|,
/// so that every lane does the same work. Where one step is not enough (|x| ≥
/// 2¹⁹, NaN and ±∞, or more than 16 bits cancelled next to a multiple of π/2),
/// that lane alone takes `libm::sincos`, which reduces further.
#[inline(always)]
pub fn sin_cos_of<T: Real>(x: T) -> (T, T) {
    // 1.5·2⁵²: adding it rounds to an integer, kept in the low mantissa bits.
    const TO_INT: f64 = 6755399441055744.0;
    const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    // π/2 = PIO2_1 + PIO2_1T; PIO2_1 has 33 bits, so n·PIO2_1 is exact for n < 2²⁰.
    const PIO2_1: f64 = f64::from_bits(0x3FF921FB54400000);
    const PIO2_1T: f64 = f64::from_bits(0x3DD0B4611A626331);
    const LIMIT: f64 = 524288.0;
    let c = T::splat;
    let shifted = x * c(INV_PIO2) + c(TO_INT);
    let n = shifted - c(TO_INT);
    let r = x - n * c(PIO2_1);
    let w = n * c(PIO2_1T);
    let y0 = r - w;
    let y1 = (r - y0) - w;
    let (ks, kc) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    // shifted = 1.5·2⁵² + n exactly, so its lowest mantissa bits are n mod 4.
    let odd = shifted.bit(0);
    let (a, b) = (T::select(odd, kc, ks), T::select(odd, ks, kc));
    let sin = T::select(shifted.bit(1), -a, a);
    let cos = T::select((shifted + c(1.0)).bit(1), -b, b);
    let ax = x.abs();
    let reduced = ax.lt(c(LIMIT)) & !y0.abs().lt(ax * c(1.0 / 65536.0));
    x.patch2(reduced, sin, cos, libm::sincos)
}

// musl's kernel coefficients (the `libm` crate's k_sin.rs and k_cos.rs), by their bits.
const S1: f64 = f64::from_bits(0xBFC5555555555549);
const S2: f64 = f64::from_bits(0x3F8111111110F8A6);
const S3: f64 = f64::from_bits(0xBF2A01A019C161D5);
const S4: f64 = f64::from_bits(0x3EC71DE357B1FE7D);
const S5: f64 = f64::from_bits(0xBE5AE5E68A2B9CEB);
const S6: f64 = f64::from_bits(0x3DE5D93A5ACFD57C);
const C1: f64 = f64::from_bits(0x3FA555555555554C);
const C2: f64 = f64::from_bits(0xBF56C16C16C15177);
const C3: f64 = f64::from_bits(0x3EFA01A019CB1590);
const C4: f64 = f64::from_bits(0xBE927E4F809C52AD);
const C5: f64 = f64::from_bits(0x3E21EE9EBDB4B1C4);
const C6: f64 = f64::from_bits(0xBDA8FAE9BE8838D4);

/// sin(x + y) for |x + y| ≤ π/4, y the tail of x (musl's `__sin`).
#[inline(always)]
fn kernel_sin<T: Real>(x: T, y: T) -> T {
    let c = T::splat;
    let z = x * x;
    let w = z * z;
    let r = c(S2) + z * (c(S3) + z * c(S4)) + z * w * (c(S5) + z * c(S6));
    let v = z * x;
    x - ((z * (c(0.5) * y - v * r) - y) - v * c(S1))
}

/// cos(x + y) for |x + y| ≤ π/4, y the tail of x (musl's `__cos`).
#[inline(always)]
fn kernel_cos<T: Real>(x: T, y: T) -> T {
    let c = T::splat;
    let z = x * x;
    let w = z * z;
    let r = z * (c(C1) + z * (c(C2) + z * c(C3))) + w * w * (c(C4) + z * (c(C5) + z * c(C6)));
    let hz = c(0.5) * z;
    let w = c(1.0) - hz;
    w + (((c(1.0) - w) - hz) + (z * r - x * y))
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

use crate::lanes::Real;

// No `exp`: the reference model's matrix exponential (quadleg-core) is a
// Taylor series of plain arithmetic, and nothing else in the model needs one.
