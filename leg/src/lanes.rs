//! The number types the model's kernel is written over: one `f64`, or four
//! `f64` lanes in an AVX2 register ([`avx2`]) that step four runs at once.
//!
//! Both implement [`Real`] with the same IEEE operations lane by lane (no fused
//! multiply-add, no reassociation), so a lane computes the very bits the scalar
//! run computes.
//!
//! There is no portable four-lane type: four `f64` in an array, left to the
//! auto-vectoriser, came out slower than four scalar runs (15.3 against 11.7
//! µs for one period of four plants, docs/performance.md). Without AVX2 the
//! batch steps its lanes one by one with the scalar code (`crate::batch`).

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2;

/// A number the kernel computes with: `f64` or lanes of it.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Per-lane truth values.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;

    /// The same value in every lane.
    fn splat(x: f64) -> Self;
    fn abs(self) -> Self;
    /// `self < other` in each lane; false where either is NaN.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self > other` in each lane; false where either is NaN.
    fn gt(self, other: Self) -> Self::Mask;
    /// Whether each lane is a number other than ±∞.
    #[inline(always)]
    fn finite(self) -> Self::Mask {
        self.abs().lt(Self::splat(f64::INFINITY))
    }
    /// Whether bit `k` of each lane's IEEE representation is set.
    fn bit(self, k: u32) -> Self::Mask;
    /// `yes` where `mask` holds, `no` elsewhere.
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// Whether `mask` holds in every lane.
    fn all(mask: Self::Mask) -> bool;
    /// Each lane where `mask` fails replaced, in both outputs, by `f` of that lane
    /// of `self`: a rare slow path taken lane by lane.
    fn patch2(self, mask: Self::Mask, a: Self, b: Self, f: fn(f64) -> (f64, f64)) -> (Self, Self);
}

impl Real for f64 {
    type Mask = bool;

    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn bit(self, k: u32) -> bool {
        self.to_bits() >> k & 1 == 1
    }
    #[inline(always)]
    fn select(mask: bool, yes: Self, no: Self) -> Self {
        if mask { yes } else { no }
    }
    #[inline(always)]
    fn all(mask: bool) -> bool {
        mask
    }
    #[inline(always)]
    fn patch2(self, mask: bool, a: Self, b: Self, f: fn(f64) -> (f64, f64)) -> (Self, Self) {
        if mask { (a, b) } else { f(self) }
    }
}

/// Four lanes that load from and store to plain arrays: what a batch steps.
pub trait Lanes4: Real {
    fn load(x: [f64; 4]) -> Self;
    fn store(self) -> [f64; 4];
    /// Whether each lane of `mask` holds.
    fn lanes(mask: Self::Mask) -> [bool; 4];
}
