//! The blade-element kernel written once over "lanes": a scalar (`f32`,
//! `f64`) or, on x86-64, a pair of `f64` in one SSE2 register, so that two
//! span stations are computed side by side with the very same operations.
//!
//! Each lane performs exactly the IEEE operations of the scalar code in the
//! same order (add, multiply, divide and square root are correctly rounded in
//! both), so the paired result is bit-identical to two scalar evaluations;
//! branches become selects, which compute both sides and keep one.

use crate::real::Real;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// Arithmetic on one or more values at once, with lane-wise selects.
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The scalar type of one lane.
    type Scalar: Real;
    /// A lane-wise condition.
    type Mask: Copy;
    /// Every lane `value`.
    fn splat(value: Self::Scalar) -> Self;
    /// Lane-wise `|self|`.
    fn magnitude(self) -> Self;
    /// Lane-wise `self > other`.
    fn greater(self, other: Self) -> Self::Mask;
    /// Lane-wise `self < other`.
    fn less(self, other: Self) -> Self::Mask;
    /// Lane-wise `mask ? if_true : if_false`.
    fn select(mask: Self::Mask, if_true: Self, if_false: Self) -> Self;
    /// Lane-wise `1 / sqrt(self)` (as [`Kernels::inverse_square_root`](crate::fastmath::Kernels::inverse_square_root)).
    fn rsqrt(self) -> Self;
    /// Lane-wise lookup of one row of `rows` (`N` a power of two, so
    /// that the index is a mask): row `floor(position)`, plus `N / 2` where
    /// `mirror` has its sign bit set, modulo `N`; and `position -
    /// floor(position)`. The row is the one meant for `position` in `[0,
    /// N/2)`; any input is memory-safe (NaN selects row 0 or `N / 2`).
    fn table_row<const N: usize>(
        position: Self,
        mirror: Self,
        rows: &[[Self::Scalar; 8]; N],
    ) -> (Self, [Self; 8]);
}

macro_rules! scalar_lane {
    ($t:ty) => {
        impl Lane for $t {
            type Scalar = $t;
            type Mask = bool;
            #[inline(always)]
            fn splat(value: $t) -> $t {
                value
            }
            #[inline(always)]
            fn magnitude(self) -> $t {
                <$t as nalgebra::ComplexField>::abs(self)
            }
            #[inline(always)]
            fn greater(self, other: $t) -> bool {
                self > other
            }
            #[inline(always)]
            fn less(self, other: $t) -> bool {
                self < other
            }
            #[inline(always)]
            fn select(mask: bool, if_true: $t, if_false: $t) -> $t {
                if mask {
                    if_true
                } else {
                    if_false
                }
            }
            #[inline(always)]
            fn rsqrt(self) -> $t {
                crate::fastmath::Kernels::inverse_square_root(self)
            }
            #[inline(always)]
            fn table_row<const N: usize>(
                position: $t,
                mirror: $t,
                rows: &[[$t; 8]; N],
            ) -> ($t, [$t; 8]) {
                // Truncation toward zero, saturating (NaN gives 0): one
                // float-to-integer conversion on the targets of interest.
                let whole = position as u32;
                let half = usize::from(mirror.is_sign_negative()) * (N / 2);
                let index = (whole as usize).wrapping_add(half) % N;
                let row = rows.get(index).copied().unwrap_or([0.0; 8]);
                (position - whole as $t, row)
            }
        }
    };
}
scalar_lane!(f32);
scalar_lane!(f64);

/// Evaluation of `sum c_k x^k`, the one polynomial evaluator of the hot
/// path. Where [`Kernels::PAIRWISE`](crate::fastmath::Kernels::PAIRWISE) is
/// set (`f64`, for superscalar hosts) by Horner's rule in `x^2` over
/// coefficient pairs, `(c_0 + c_1 x) + x^2 (c_2 + c_3 x) + ...`: about 10 %
/// more instructions but half the chain of dependent operations, which is
/// what limits the element loop there. Otherwise (`f32`, for in-order
/// microcontrollers where instructions count) plain Horner.
#[inline(always)]
pub fn horner<L: Lane>(coefficients: &[L::Scalar], x: L) -> L {
    let c = |v: &L::Scalar| L::splat(*v);
    if !<L::Scalar as crate::fastmath::Kernels>::PAIRWISE {
        return coefficients
            .iter()
            .rev()
            .fold(L::splat(L::Scalar::of(0.0)), |acc, v| acc * x + c(v));
    }
    let x2 = x * x;
    coefficients
        .chunks(2)
        .rev()
        .fold(L::splat(L::Scalar::of(0.0)), |acc, pair| {
            let term = match pair {
                [even, odd] => c(even) + c(odd) * x,
                [even] => c(even),
                _ => L::splat(L::Scalar::of(0.0)),
            };
            acc * x2 + term
        })
}

/// `(sin x, cos x)` for `|x| <= 0.3` (short series).
#[inline(always)]
pub fn sin_cos_short<L: Lane>(x: L) -> (L, L) {
    let x2 = x * x;
    (
        x * horner(<L::Scalar as crate::fastmath::Kernels>::SIN_SHORT, x2),
        horner(<L::Scalar as crate::fastmath::Kernels>::COS_SHORT, x2),
    )
}

/// `atan2(y, x)` for `y >= 0`, in `[0, pi]`; 0 when both are zero.
#[inline(always)]
pub fn atan2_upper<L: Lane>(y: L, x: L) -> L {
    let k = |v: f64| L::splat(L::Scalar::of(v));
    let zero = k(0.0);
    let ax = x.magnitude();
    let swapped = y.greater(ax);
    let small = L::select(swapped, ax, y);
    let large = L::select(swapped, y, ax);
    let positive = large.greater(zero);
    // Past tan(pi/8), atan(a) = pi/4 + atan((a - 1)/(a + 1)): decided
    // before dividing, so one division.
    let reduced = small.greater(k(0.414_213_562_373_095_05) * large);
    let numerator = L::select(reduced, small - large, small);
    let denominator = L::select(reduced, small + large, L::select(positive, large, k(1.0)));
    let t = numerator / denominator;
    let base = L::select(reduced, k(core::f64::consts::FRAC_PI_4), zero);
    let octant = base + t * horner(<L::Scalar as crate::fastmath::Kernels>::ATAN, t * t);
    let quadrant = L::select(swapped, k(core::f64::consts::FRAC_PI_2) - octant, octant);
    // Both zero: small = 0 and the denominator is 1, so t = 0 and the angle
    // comes out 0 without a further select.
    L::select(x.less(zero), k(core::f64::consts::PI) - quadrant, quadrant)
}

#[cfg(target_arch = "x86_64")]
pub use pair::{F32Quad, F64Pair};

/// Which lanes the element kernel runs in on this target, for benchmark
/// reports. (AVX2 quadruples of `f64` were measured on the project's Xeon:
/// 29 % fewer instructions but 30 % more time, the kernel being bound by
/// its division and square roots; not used.)
pub fn element_lanes() -> &'static str {
    if cfg!(target_arch = "x86_64") {
        "SSE2: f64 stations in pairs, f32 in fours (a last partial group padded)"
    } else {
        "scalar: one station at a time"
    }
}

#[cfg(target_arch = "x86_64")]
mod pair {
    use super::Lane;
    use core::arch::x86_64::{
        __m128, __m128d, _mm_add_epi32, _mm_add_pd, _mm_add_ps, _mm_and_pd, _mm_and_ps,
        _mm_and_si128, _mm_andnot_pd, _mm_andnot_ps, _mm_castps_si128, _mm_cmpgt_pd, _mm_cmpgt_ps,
        _mm_cmplt_pd, _mm_cmplt_ps, _mm_cvtepi32_ps, _mm_cvttps_epi32, _mm_div_pd, _mm_div_ps,
        _mm_loadu_ps, _mm_movehl_ps, _mm_movelh_ps, _mm_mul_pd, _mm_mul_ps, _mm_or_pd, _mm_or_ps,
        _mm_set1_epi32, _mm_set1_pd, _mm_set1_ps, _mm_set_pd, _mm_set_ps, _mm_sqrt_pd, _mm_sqrt_ps,
        _mm_srai_epi32, _mm_storeu_pd, _mm_storeu_ps, _mm_storeu_si128, _mm_sub_pd, _mm_sub_ps,
        _mm_unpackhi_ps, _mm_unpacklo_ps, _mm_xor_pd, _mm_xor_ps,
    };
    use core::ops::{Add, Div, Mul, Neg, Sub};

    /// Two `f64` in one SSE2 register (SSE2 is part of every x86-64 CPU).
    #[derive(Clone, Copy, Debug)]
    pub struct F64Pair(__m128d);

    impl F64Pair {
        /// The pair `(first, second)`.
        #[inline(always)]
        pub fn new(first: f64, second: f64) -> Self {
            // SAFETY: SSE2 is always available on x86-64.
            F64Pair(unsafe { _mm_set_pd(second, first) })
        }
        /// `(first, second)`.
        #[inline(always)]
        pub fn get(self) -> (f64, f64) {
            let mut out = [0.0f64; 2];
            // SAFETY: SSE2 is always available; `out` holds two f64.
            unsafe { _mm_storeu_pd(out.as_mut_ptr(), self.0) };
            let [first, second] = out;
            (first, second)
        }
    }

    macro_rules! binary {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for F64Pair {
                type Output = F64Pair;
                #[inline(always)]
                fn $method(self, other: F64Pair) -> F64Pair {
                    // SAFETY: SSE2 is always available on x86-64.
                    F64Pair(unsafe { $intrinsic(self.0, other.0) })
                }
            }
        };
    }
    binary!(Add, add, _mm_add_pd);
    binary!(Sub, sub, _mm_sub_pd);
    binary!(Mul, mul, _mm_mul_pd);
    binary!(Div, div, _mm_div_pd);

    impl Neg for F64Pair {
        type Output = F64Pair;
        #[inline(always)]
        fn neg(self) -> F64Pair {
            // SAFETY: SSE2 is always available on x86-64.
            F64Pair(unsafe { _mm_xor_pd(self.0, _mm_set1_pd(-0.0)) })
        }
    }

    impl Lane for F64Pair {
        type Scalar = f64;
        type Mask = __m128d;
        #[inline(always)]
        fn splat(value: f64) -> Self {
            // SAFETY: SSE2 is always available on x86-64.
            F64Pair(unsafe { _mm_set1_pd(value) })
        }
        #[inline(always)]
        fn magnitude(self) -> Self {
            // SAFETY: SSE2 is always available on x86-64.
            F64Pair(unsafe { _mm_andnot_pd(_mm_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn greater(self, other: Self) -> __m128d {
            // SAFETY: SSE2 is always available on x86-64.
            unsafe { _mm_cmpgt_pd(self.0, other.0) }
        }
        #[inline(always)]
        fn less(self, other: Self) -> __m128d {
            // SAFETY: SSE2 is always available on x86-64.
            unsafe { _mm_cmplt_pd(self.0, other.0) }
        }
        #[inline(always)]
        fn select(mask: __m128d, if_true: Self, if_false: Self) -> Self {
            // SAFETY: SSE2 is always available on x86-64.
            F64Pair(unsafe {
                _mm_or_pd(_mm_and_pd(mask, if_true.0), _mm_andnot_pd(mask, if_false.0))
            })
        }
        #[inline(always)]
        fn rsqrt(self) -> Self {
            // As the f64 scalar: 1 / sqrt(x), both correctly rounded.
            // SAFETY: SSE2 is always available on x86-64.
            F64Pair(unsafe { _mm_div_pd(_mm_set1_pd(1.0), _mm_sqrt_pd(self.0)) })
        }
        #[inline(always)]
        fn table_row<const N: usize>(
            position: Self,
            mirror: Self,
            rows: &[[f64; 8]; N],
        ) -> (Self, [Self; 8]) {
            // Lane by lane as the scalar (no f64 kernel uses a table).
            let ((p0, p1), (m0, m1)) = (position.get(), mirror.get());
            let (f0, r0) = f64::table_row(p0, m0, rows);
            let (f1, r1) = f64::table_row(p1, m1, rows);
            let mut out = [F64Pair::splat(0.0); 8];
            for ((slot, a), b) in out.iter_mut().zip(r0).zip(r1) {
                *slot = F64Pair::new(a, b);
            }
            (F64Pair::new(f0, f1), out)
        }
    }

    /// Four `f32` in one SSE register.
    #[derive(Clone, Copy, Debug)]
    pub struct F32Quad(__m128);

    impl F32Quad {
        /// The lanes `values[0..4]`.
        #[inline(always)]
        pub fn new(values: [f32; 4]) -> Self {
            let [a, b, c, d] = values;
            // SAFETY: SSE is always available on x86-64.
            F32Quad(unsafe { _mm_set_ps(d, c, b, a) })
        }
        /// The four lanes, first to last.
        #[inline(always)]
        pub fn get(self) -> [f32; 4] {
            let mut out = [0.0f32; 4];
            // SAFETY: SSE is always available; `out` holds four f32.
            unsafe { _mm_storeu_ps(out.as_mut_ptr(), self.0) };
            out
        }
    }

    macro_rules! binary_ps {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for F32Quad {
                type Output = F32Quad;
                #[inline(always)]
                fn $method(self, other: F32Quad) -> F32Quad {
                    // SAFETY: SSE is always available on x86-64.
                    F32Quad(unsafe { $intrinsic(self.0, other.0) })
                }
            }
        };
    }
    binary_ps!(Add, add, _mm_add_ps);
    binary_ps!(Sub, sub, _mm_sub_ps);
    binary_ps!(Mul, mul, _mm_mul_ps);
    binary_ps!(Div, div, _mm_div_ps);

    impl Neg for F32Quad {
        type Output = F32Quad;
        #[inline(always)]
        fn neg(self) -> F32Quad {
            // SAFETY: SSE is always available on x86-64.
            F32Quad(unsafe { _mm_xor_ps(self.0, _mm_set1_ps(-0.0)) })
        }
    }

    impl Lane for F32Quad {
        type Scalar = f32;
        type Mask = __m128;
        #[inline(always)]
        fn splat(value: f32) -> Self {
            // SAFETY: SSE is always available on x86-64.
            F32Quad(unsafe { _mm_set1_ps(value) })
        }
        #[inline(always)]
        fn magnitude(self) -> Self {
            // SAFETY: SSE is always available on x86-64.
            F32Quad(unsafe { _mm_andnot_ps(_mm_set1_ps(-0.0), self.0) })
        }
        #[inline(always)]
        fn greater(self, other: Self) -> __m128 {
            // SAFETY: SSE is always available on x86-64.
            unsafe { _mm_cmpgt_ps(self.0, other.0) }
        }
        #[inline(always)]
        fn less(self, other: Self) -> __m128 {
            // SAFETY: SSE is always available on x86-64.
            unsafe { _mm_cmplt_ps(self.0, other.0) }
        }
        #[inline(always)]
        fn select(mask: __m128, if_true: Self, if_false: Self) -> Self {
            // SAFETY: SSE is always available on x86-64.
            F32Quad(unsafe {
                _mm_or_ps(_mm_and_ps(mask, if_true.0), _mm_andnot_ps(mask, if_false.0))
            })
        }
        #[inline(always)]
        fn rsqrt(self) -> Self {
            // As the f32 scalar: 1 / sqrt(x), both correctly rounded.
            // SAFETY: SSE is always available on x86-64.
            F32Quad(unsafe { _mm_div_ps(_mm_set1_ps(1.0), _mm_sqrt_ps(self.0)) })
        }
        #[inline(always)]
        fn table_row<const N: usize>(
            position: Self,
            mirror: Self,
            rows: &[[f32; 8]; N],
        ) -> (Self, [Self; 8]) {
            // As the scalar: truncation (equal to the scalar's for positions
            // in [0, 2^31); NaN gives i32::MIN, whose row is 0 or N / 2),
            // the exact difference, and the sign bit of `mirror`.
            // SAFETY: SSE2 is always available on x86-64.
            let (fraction, index) = unsafe {
                let whole = _mm_cvttps_epi32(position.0);
                let fraction = _mm_sub_ps(position.0, _mm_cvtepi32_ps(whole));
                let sign = _mm_srai_epi32(_mm_castps_si128(mirror.0), 31);
                let half = _mm_and_si128(sign, _mm_set1_epi32((N / 2) as i32));
                (fraction, _mm_add_epi32(whole, half))
            };
            let mut indices = [0i32; 4];
            // SAFETY: SSE2 is always available; `indices` holds four i32.
            unsafe { _mm_storeu_si128(indices.as_mut_ptr().cast(), index) };
            let [a, b, c, d] =
                indices.map(|i| rows.get(i as usize % N).unwrap_or(&[0.0; 8]).as_ptr());
            // Four rows of eight to eight quadruples: two 4x4 transposes.
            // SAFETY: SSE is always available; each pointer is to eight f32.
            let transpose = |offset: usize| unsafe {
                let (ra, rb, rc, rd) = (
                    _mm_loadu_ps(a.add(offset)),
                    _mm_loadu_ps(b.add(offset)),
                    _mm_loadu_ps(c.add(offset)),
                    _mm_loadu_ps(d.add(offset)),
                );
                let (ab_low, cd_low) = (_mm_unpacklo_ps(ra, rb), _mm_unpacklo_ps(rc, rd));
                let (ab_high, cd_high) = (_mm_unpackhi_ps(ra, rb), _mm_unpackhi_ps(rc, rd));
                [
                    F32Quad(_mm_movelh_ps(ab_low, cd_low)),
                    F32Quad(_mm_movehl_ps(cd_low, ab_low)),
                    F32Quad(_mm_movelh_ps(ab_high, cd_high)),
                    F32Quad(_mm_movehl_ps(cd_high, ab_high)),
                ]
            };
            let [c0, c1, c2, c3] = transpose(0);
            let [c4, c5, c6, c7] = transpose(4);
            (F32Quad(fraction), [c0, c1, c2, c3, c4, c5, c6, c7])
        }
    }
}
