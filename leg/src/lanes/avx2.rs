//! Four lanes in one AVX2 register, written with `std::arch`'s intrinsics
//! rather than left to the auto-vectoriser, which split the kernel into
//! 128-bit and scalar pieces (slower than four scalar runs).
//!
//! Every operation is the IEEE operation [`F64x4`](super::F64x4) does lane by
//! lane, so the two types compute the same bits.
//!
//! **The invariant**: an [`Avx4`] exists only inside a function compiled with
//! AVX2 (`#[target_feature(enable = "avx2")]`, crate::batch), which runs only
//! after `is_x86_feature_detected!("avx2")`. The type is private to the crate,
//! and every `unsafe` block below relies on this.

use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use super::{Lanes4, Real};

#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx4(__m256d);

/// All ones or all zeros per lane, as a compare leaves them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AvxMask(__m256d);

macro_rules! binary {
    ($ty:ident, $trait:ident, $fn:ident, $intrinsic:ident) => {
        impl $trait for $ty {
            type Output = Self;
            #[inline(always)]
            fn $fn(self, o: Self) -> Self {
                // SAFETY: the module's invariant: this CPU has AVX2.
                Self(unsafe { $intrinsic(self.0, o.0) })
            }
        }
    };
}

binary!(Avx4, Add, add, _mm256_add_pd);
binary!(Avx4, Sub, sub, _mm256_sub_pd);
binary!(Avx4, Mul, mul, _mm256_mul_pd);
binary!(Avx4, Div, div, _mm256_div_pd);
binary!(AvxMask, BitAnd, bitand, _mm256_and_pd);
binary!(AvxMask, BitOr, bitor, _mm256_or_pd);

impl Neg for Avx4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // SAFETY: the module's invariant: this CPU has AVX2.
        Self(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

impl Not for AvxMask {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        // SAFETY: the module's invariant: this CPU has AVX2.
        unsafe {
            let ones = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
            Self(_mm256_xor_pd(self.0, ones))
        }
    }
}

impl Real for Avx4 {
    type Mask = AvxMask;

    #[inline(always)]
    fn splat(x: f64) -> Self {
        // SAFETY: the module's invariant: this CPU has AVX2.
        Self(unsafe { _mm256_set1_pd(x) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: the module's invariant: this CPU has AVX2.
        Self(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    #[inline(always)]
    fn lt(self, o: Self) -> AvxMask {
        // SAFETY: the module's invariant: this CPU has AVX2.
        AvxMask(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn gt(self, o: Self) -> AvxMask {
        // SAFETY: the module's invariant: this CPU has AVX2.
        AvxMask(unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn bit(self, k: u32) -> AvxMask {
        // SAFETY: the module's invariant: this CPU has AVX2.
        unsafe {
            let one = _mm256_set1_epi64x(1 << k);
            let set = _mm256_and_si256(_mm256_castpd_si256(self.0), one);
            AvxMask(_mm256_castsi256_pd(_mm256_cmpeq_epi64(set, one)))
        }
    }
    #[inline(always)]
    fn select(m: AvxMask, yes: Self, no: Self) -> Self {
        // SAFETY: the module's invariant: this CPU has AVX2.
        Self(unsafe { _mm256_blendv_pd(no.0, yes.0, m.0) })
    }
    #[inline(always)]
    fn all(m: AvxMask) -> bool {
        // SAFETY: the module's invariant: this CPU has AVX2.
        unsafe { _mm256_movemask_pd(m.0) == 0b1111 }
    }
    #[inline(always)]
    fn patch2(self, m: AvxMask, a: Self, b: Self, f: fn(f64) -> (f64, f64)) -> (Self, Self) {
        if Self::all(m) {
            return (a, b);
        }
        let (x, mut a, mut b, keep) = (self.store(), a.store(), b.store(), Self::lanes(m));
        for i in 0..4 {
            if !keep[i] {
                (a[i], b[i]) = f(x[i]);
            }
        }
        (Self::load(a), Self::load(b))
    }
}

impl Lanes4 for Avx4 {
    #[inline(always)]
    fn load(x: [f64; 4]) -> Self {
        // SAFETY: the module's invariant; `x` is four readable f64, and the
        // load allows any alignment.
        Self(unsafe { _mm256_loadu_pd(x.as_ptr()) })
    }
    #[inline(always)]
    fn store(self) -> [f64; 4] {
        let mut x = [0.0; 4];
        // SAFETY: the module's invariant; `x` is four writable f64.
        unsafe { _mm256_storeu_pd(x.as_mut_ptr(), self.0) };
        x
    }
    #[inline(always)]
    fn lanes(m: AvxMask) -> [bool; 4] {
        // SAFETY: the module's invariant: this CPU has AVX2.
        let bits = unsafe { _mm256_movemask_pd(m.0) };
        [0, 1, 2, 3].map(|i| bits >> i & 1 == 1)
    }
}
