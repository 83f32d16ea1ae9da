//! Elementary functions for the hot path, with stated and tested error bounds.
//!
//! `libm`'s functions are exact to about an ulp but general: their argument
//! reduction handles any input, and `libm`'s single-precision `sinf`/`cosf`
//! compute in double precision, which a Cortex-M4F lacks (about 1,500
//! instructions a call there). The dynamics only need moderate arguments, so
//! these kernels use a short Cody-Waite reduction and polynomials:
//!
//! | function | method | bound, `f64` | bound, `f32` |
//! |---|---|---|---|
//! | [`sin_cos`] (`|x| <= 1e5`; beyond, `f64`: `libm`, `f32`: see [`Kernels::sin_cos_far`]) | quadrant reduction by `pi/2` (two-part constant), Taylor to `x^15`/`x^16` (`f32`: `x^9`/`x^8`) on `|r| <= pi/4` | 2e-16 absolute + reduction 1e-16 `|x|` | 3e-7 absolute |
//! | [`atan2_upper`] (`y >= 0`, result in `[0, pi]`) | octant reduction, `atan(t) = pi/4 + atan((t-1)/(t+1))` past `tan(pi/8)`, least-squares polynomial in `t^2` (degree 9; `f32`: 4) fitted here to relative 1e-15 (`f32`: 2e-8) | 2e-15 relative | 3e-7 relative |
//! | [`tanh`] | `expm1(2x) / (expm1(2x) + 2)`, `exp` by `2^k e^r`, `|r| <= ln2/2`, Taylor to `r^13` (`f32`: `r^7`) | 5e-16 absolute | 3e-7 absolute |
//!
//! The `f32` blade element interpolates its forces in a [`ForceTable`]
//! generated at build time (bounds tested in `aerodynamics`).
//!
//! The bounds are asserted against `libm` in this module's tests. The Taylor
//! coefficients are `1/n!` (Abramowitz & Stegun 4.2.1, 4.3.65, 4.3.66); the
//! reduction constants split `pi/2` as in Cody & Waite (1980).

use crate::real::Real;

/// Per-type coefficient tables and bit-level scaling for the kernels.
pub trait Kernels: Sized + Copy + 'static {
    /// `sin(x)/x` as a polynomial in `x^2`, lowest degree first.
    const SIN: &'static [Self];
    /// `cos(x)` as a polynomial in `x^2`, lowest degree first.
    const COS: &'static [Self];
    /// `atan(t)/t` as a polynomial in `t^2` on `|t| <= tan(pi/8)`.
    const ATAN: &'static [Self];
    /// `sin(x)/x` in `x^2`, truncated for `|x| <= 0.3` (the aerodynamic fits).
    const SIN_SHORT: &'static [Self];
    /// `cos(x)` in `x^2`, truncated for `|x| <= 0.3`.
    const COS_SHORT: &'static [Self];
    /// `(e^r - 1)/r` as a polynomial in `r`, lowest degree first.
    const EXPM1: &'static [Self];
    /// The blade element's force table (see [`ForceTable`]): `Some` where
    /// the element forces are interpolated (`f32`), `None` where they are
    /// evaluated exactly (`f64`).
    const FORCE_TABLE: Option<&'static ForceTable<Self>>;
    /// High part of `pi/2` (its product with a small integer is exact).
    const HALF_PI_HI: Self;
    /// `pi/2 - HALF_PI_HI`.
    const HALF_PI_LO: Self;
    /// Above this `|x|`, `tanh(x)` rounds to `±1`.
    const TANH_SATURATION: Self;
    /// Evaluate polynomials pairwise (shorter dependency chains, a few more
    /// instructions); see `horner`.
    const PAIRWISE: bool;
    /// `2^k` for `-100 <= k <= 100` (exact).
    fn exp2i(k: i32) -> Self;
    /// The integer nearest to `self` (halves away from zero), saturating at
    /// the `i32` range; a single float-to-integer conversion, where `round`
    /// would be a software routine on a single-precision FPU.
    fn nearest_int(self) -> i32;
    /// `value` as this type (exact for `|value| < 2^24`).
    fn from_int(value: i32) -> Self;
    /// `1 / sqrt(self)` for positive finite `self`: a correctly rounded
    /// square root and a division, so every target gets the same bits.
    /// `f64`: libm's `sqrt` (the SSE instruction on x86-64). `f32`:
    /// [`sqrt_f32`], one instruction on a Cortex-M4F.
    fn inverse_square_root(self) -> Self;
    /// `(sin x, cos x)` for `|x| > 1e5`, infinity or NaN (NaN for the last
    /// two). `f64`: `libm`'s exact reduction. `f32`: `x` in turns modulo 1
    /// by integer arithmetic on its 24-bit mantissa and 64 bits of `1 / (2
    /// pi)` (Payne-Hanek; no `f64` arithmetic), the remainder in `[-pi,
    /// pi)` rounded once to `f32`, then the kernel of [`sin_cos`]: absolute
    /// error below `5e-7` up to `f32::MAX` (tested); `libm`'s `sinf` would
    /// bring its `f64` reduction tables into a firmware (about 10 kB of
    /// flash). Smaller `|x|` go to [`sin_cos`].
    fn sin_cos_far(self) -> (Self, Self);
}

/// An `f64` series table converted to `$t` in const evaluation.
macro_rules! table {
    ($t:ty, $series:expr, $n:expr) => {{
        let series: [f64; $n] = $series;
        let mut out = [0.0 as $t; $n];
        let mut k = 0;
        while k < $n {
            out[k] = series[k] as $t;
            k += 1;
        }
        out
    }};
}

macro_rules! taylor_tables {
    ($t:ty, sin: $s:expr, cos: $c:expr, sin_short: $ss:expr, cos_short: $cs:expr, expm1: $e:expr) => {
        const SIN: &'static [$t] = &table!($t, sin_series::<$s>(), $s);
        const COS: &'static [$t] = &table!($t, cos_series::<$c>(), $c);
        const SIN_SHORT: &'static [$t] = &table!($t, sin_series::<$ss>(), $ss);
        const COS_SHORT: &'static [$t] = &table!($t, cos_series::<$cs>(), $cs);
        const EXPM1: &'static [$t] = &table!($t, expm1_series::<$e>(), $e);
    };
}

/// `1 / (k+1)!`, the Taylor coefficients of `(e^r - 1)/r`.
#[allow(clippy::indexing_slicing)] // const evaluation: an out-of-range index fails the build
const fn expm1_series<const N: usize>() -> [f64; N] {
    let mut out = [0.0; N];
    let mut k = 0;
    let mut factorial = 1.0f64;
    while k < N {
        factorial *= (k + 1) as f64;
        out[k] = 1.0 / factorial;
        k += 1;
    }
    out
}

/// `(-1)^k / (2k+1)!`, the Taylor coefficients of `sin(x)/x` in `x^2`.
#[allow(clippy::indexing_slicing)] // const evaluation: an out-of-range index fails the build
const fn sin_series<const N: usize>() -> [f64; N] {
    let mut out = [0.0; N];
    let mut k = 0;
    let mut factorial = 1.0f64;
    while k < N {
        let n = (2 * k + 1) as f64;
        if k > 0 {
            factorial *= (n - 1.0) * n;
        }
        out[k] = if k % 2 == 0 { 1.0 } else { -1.0 } / factorial;
        k += 1;
    }
    out
}

/// `(-1)^k / (2k)!`, the Taylor coefficients of `cos(x)` in `x^2`.
#[allow(clippy::indexing_slicing)] // const evaluation: an out-of-range index fails the build
const fn cos_series<const N: usize>() -> [f64; N] {
    let mut out = [0.0; N];
    let mut k = 0;
    let mut factorial = 1.0f64;
    while k < N {
        let n = (2 * k) as f64;
        if k > 0 {
            factorial *= (n - 1.0) * n;
        }
        out[k] = if k % 2 == 0 { 1.0 } else { -1.0 } / factorial;
        k += 1;
    }
    out
}

// Table construction indexes fixed arrays in const evaluation, where an
// out-of-range index fails the build instead of panicking.
#[allow(clippy::indexing_slicing)]
// The fitted coefficients keep the digits the fit produced.
#[allow(clippy::excessive_precision)]
impl Kernels for f64 {
    // Truncation errors (first omitted term): |x| <= pi/4: sin 4.5e-17,
    // cos 2e-18; |x| <= 0.3: sin 2.6e-17, cos 5.5e-19; exp on |r| <= ln2/2: 4e-18.
    taylor_tables!(f64, sin: 8, cos: 9, sin_short: 6, cos_short: 7, expm1: 13);
    // Fitted by relative least squares on 200 Chebyshev nodes of
    // [0, tan(pi/8)^2] in 40-digit arithmetic; max relative error 9.5e-16.
    const ATAN: &'static [f64] = &[
        0.999_999_999_999_999_05,
        -0.333_333_333_332_222_67,
        0.199_999_999_785_209_18,
        -0.142_857_126_693_027_35,
        0.111_110_490_806_981_09,
        -0.090_895_337_580_792_858,
        0.076_735_728_617_138_097,
        -0.065_061_979_245_927_435,
        0.050_254_280_858_259_154,
        -0.025_325_079_894_271_448,
    ];
    // Exact: angle of attack by atan2 and the shifted sines.
    const FORCE_TABLE: Option<&'static ForceTable<f64>> = None;
    const HALF_PI_HI: f64 = 1.570_796_326_734_125_6;
    const HALF_PI_LO: f64 = 6.077_100_506_506_192e-11;
    const TANH_SATURATION: f64 = 19.5;
    const PAIRWISE: bool = true;
    #[inline(always)]
    fn exp2i(k: i32) -> f64 {
        let k = k.clamp(-100, 100);
        f64::from_bits(((k + 1023) as u64) << 52)
    }
    #[inline(always)]
    fn nearest_int(self) -> i32 {
        (self + 0.5f64.copysign(self)) as i32
    }
    #[inline(always)]
    fn from_int(value: i32) -> f64 {
        f64::from(value)
    }
    #[inline(always)]
    fn inverse_square_root(self) -> f64 {
        1.0 / libm::sqrt(self)
    }
    #[inline(never)]
    fn sin_cos_far(self) -> (f64, f64) {
        (libm::sin(self), libm::cos(self))
    }
}

#[allow(clippy::indexing_slicing, clippy::excessive_precision)]
impl Kernels for f32 {
    // Truncation errors: |x| <= pi/4: sin 2.7e-9, cos 2.5e-8; |x| <= 0.3:
    // sin 4.3e-8, cos 1.6e-9; exp: 5e-9 (all below f32 rounding).
    taylor_tables!(f32, sin: 5, cos: 5, sin_short: 3, cos_short: 4, expm1: 8);
    // Fitted as for f64 with degree 4; max relative error 1.9e-8.
    const ATAN: &'static [f32] = &[
        0.999_999_98,
        -0.333_327_88,
        0.199_741_49,
        -0.138_491_02,
        0.079_780_634,
    ];
    const FORCE_TABLE: Option<&'static ForceTable<f32>> = Some(&FORCE_TABLE_F32);
    const HALF_PI_HI: f32 = 1.570_312_5;
    const HALF_PI_LO: f32 = 4.838_267_9e-4;
    const TANH_SATURATION: f32 = 9.0;
    const PAIRWISE: bool = false;
    #[inline(always)]
    fn exp2i(k: i32) -> f32 {
        let k = k.clamp(-100, 100);
        f32::from_bits(((k + 127) as u32) << 23)
    }
    #[inline(always)]
    fn nearest_int(self) -> i32 {
        (self + 0.5f32.copysign(self)) as i32
    }
    #[inline(always)]
    fn from_int(value: i32) -> f32 {
        value as f32
    }
    #[inline(always)]
    fn inverse_square_root(self) -> f32 {
        1.0 / sqrt_f32(self)
    }
    #[inline(never)]
    fn sin_cos_far(self) -> (f32, f32) {
        let bits = self.to_bits();
        let biased_exponent = (bits >> 23) & 0xFF;
        if biased_exponent == 0xFF {
            return (f32::NAN, f32::NAN);
        }
        // One inlined copy of the kernel, for both.
        let r = if self.abs() <= 1e5 {
            self
        } else {
            reduced_far(bits)
        };
        sin_cos(r)
    }
}

/// `x` (as its bits, `1e5 < |x| <= f32::MAX`) modulo `2 pi`, in `[-pi, pi]`
/// (see [`Kernels::sin_cos_far`]).
#[inline(always)]
fn reduced_far(bits: u32) -> f32 {
    let biased_exponent = (bits >> 23) & 0xFF;
    // |x| = m 2^e, m the 24-bit mantissa, e = biased - 150 in [-7, 104].
    // The bits of 1/(2 pi) from position e + 1 on are frac(2^e / (2 pi)),
    // in the padded table from index e + 32 (the pad is position <= 0).
    let mantissa = u64::from((bits & 0x007F_FFFF) | 0x0080_0000);
    let start = biased_exponent.saturating_sub(118);
    let word = (start / 32) as usize;
    let shift = start % 32;
    let (Some(&w0), Some(&w1), Some(&w2)) = (
        FRAC_1_TWO_PI_WORDS.get(word),
        FRAC_1_TWO_PI_WORDS.get(word + 1),
        FRAC_1_TWO_PI_WORDS.get(word + 2),
    ) else {
        return f32::NAN;
    };
    // 64 bits of the window (what shifts out above is whole turns).
    let high = (u64::from(w0) << 32) | u64::from(w1);
    let window = (high << shift) | (u64::from(w2) >> (32 - shift));
    // m * window modulo 2^64: |x| in turns modulo 1, in units of 2^-64
    // (the bits beyond the window add under m 2^-64 < 2^-40 turns).
    let low_product = (window & 0xFFFF_FFFF) * mantissa;
    let high_product = (window >> 32) * mantissa;
    let turns = low_product.wrapping_add(high_product << 32);
    // As a signed fraction in [-1/2, 1/2), 2^-32 turns (1.5e-9 rad) a
    // unit; times 2 pi 2^29 it is the angle in units of 2^-61 rad, which
    // the conversion rounds once (by at most 1.2e-7 for |r| <= pi).
    let turns_q32 = ((turns as i64) >> 32) as i32;
    let angle_q61 = i64::from(turns_q32) * TWO_PI_Q29;
    let magnitude = angle_q61 as f32 * f32::from_bits((127 - 61) << 23);
    if bits >> 31 == 1 {
        -magnitude
    } else {
        magnitude
    }
}

/// The binary digits of `1 / (2 pi)` = 0.28BE60DB... (hexadecimal), 32
/// to a word, most significant first, after one word of zeros (positions
/// -31..0, so a window may start before the binary point): 192 bits, enough
/// for a window of 64 bits starting at any position up to 137. Checked
/// against the hexadecimal digits of `pi` in the tests.
const FRAC_1_TWO_PI_WORDS: [u32; 7] = [
    0,
    0x28BE_60DB,
    0x9391_054A,
    0x7F09_D5F4,
    0x7D4D_3770,
    0x36D8_A566,
    0x4F10_E410,
];

/// `2 pi 2^29` rounded to the nearest integer.
const TWO_PI_Q29: i64 = 0xC90F_DAA2;

mod generated {
    // Written by build.rs from the exact fits in f64.
    include!(concat!(env!("OUT_DIR"), "/force_table.rs"));
}

/// Rows of a [`ForceTable`]: two halves (`along >= 0`, `along < 0`) of
/// equally many segments, a power of two in all (a lane's row index is then
/// reduced by a mask).
pub const FORCE_TABLE_SEGMENTS: usize = 2 * generated::SEGMENTS_PER_HALF;
const _: () = assert!(FORCE_TABLE_SEGMENTS.is_power_of_two());

/// The blade element's scaled forces as piecewise cubics in a pseudo-angle,
/// generated at build time from the exact Dickinson-Lehmann-Sane fits (in
/// `f64`, by `core/build.rs`).
///
/// With `s = |along| + |across|` (m/s) and the pseudo-angle `q = |across| /
/// s` in `[0, 1]`, an element's chord-frame force per `1/2 rho` is `(F_c,
/// F_p) = A s^2 (H_c(q), sign(across) H_p(q))`, where `H = G(alpha) (q^2 +
/// (1-q)^2)` (as `|v|^2 = s^2 (q^2 + (1-q)^2)`), `G_c = C_L sin(alpha) - C_D
/// cos(alpha)`, `G_p = C_L cos(alpha) + C_D sin(alpha)`, and `alpha =
/// atan2(q, 1-q)` for `along >= 0`, `pi - atan2(q, 1-q)` for `along < 0`
/// (sign bit set). `H` is far smoother in `q` than `G` is, so few segments
/// suffice, and `q` needs one division and no square root.
///
/// Each half has [`FORCE_TABLE_SEGMENTS`]` / 2` segments of equal width in
/// `q`; at `u = q position_scale`, segment `floor(u)` holds `H_c` and `H_p`
/// as cubics in `x = u - floor(u)`: cubic Hermite interpolants of the exact
/// values and slopes at the knots, so `H` is continuous with a continuous
/// derivative (finite-difference linearizations stay smooth). The two halves
/// meet at `alpha = pi/2`. Interpolation error (tested): `H` within `4e-7`
/// of the exact form in `f64`; the `f32` kernel's `F / (A |v|^2)` within
/// `1.5e-6` of the exact `G`, rounding included.
#[derive(Debug)]
pub struct ForceTable<T: 'static> {
    /// `u = q position_scale`: just below the segments per half, so that `q = 1`
    /// (`along = 0`) falls in the last segment.
    pub position_scale: T,
    /// Added to `s` before dividing, so that an element at rest has `q = 0`
    /// (the smallest normal number: lost in rounding for any `s` above about
    /// `1e-31` m/s in `f32`).
    pub denominator_floor_m_s: T,
    /// Per segment `[H_c; 4]` then `[H_p; 4]`, each lowest degree first (-).
    pub segments: [[T; 8]; FORCE_TABLE_SEGMENTS],
}

/// The generated `f64` table rounded to `f32` (to nearest, in const evaluation).
#[allow(clippy::indexing_slicing)] // const evaluation: an out-of-range index fails the build
const fn force_segments_f32() -> [[f32; 8]; FORCE_TABLE_SEGMENTS] {
    let mut out = [[0.0f32; 8]; FORCE_TABLE_SEGMENTS];
    let mut row = 0;
    while row < FORCE_TABLE_SEGMENTS {
        let mut k = 0;
        while k < 8 {
            out[row][k] = generated::FORCE_TABLE_F64[row][k] as f32;
            k += 1;
        }
        row += 1;
    }
    out
}

/// The `f32` element's [`ForceTable`] (2 KiB of read-only data).
pub static FORCE_TABLE_F32: ForceTable<f32> = ForceTable {
    position_scale: generated::FORCE_TABLE_SCALE as f32,
    denominator_floor_m_s: f32::MIN_POSITIVE,
    segments: force_segments_f32(),
};

/// The generated table in `f64`, the reference its `f32` rounding is tested against.
#[cfg(test)]
pub(crate) static FORCE_TABLE_F64: ForceTable<f64> = ForceTable {
    position_scale: generated::FORCE_TABLE_SCALE,
    denominator_floor_m_s: f64::MIN_POSITIVE,
    segments: generated::FORCE_TABLE_F64,
};

use crate::lanes::horner;

/// The correctly rounded square root of `x` (IEEE 754 requires it of every
/// implementation): on a hard-float Arm the FPU's `vsqrt.f32`, where
/// `libm::sqrtf` would be a software routine of about 70 instructions;
/// elsewhere `libm::sqrtf` (the SSE instruction on x86-64).
#[inline(always)]
pub fn sqrt_f32(x: f32) -> f32 {
    #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
    {
        hard_float::sqrt(x)
    }
    #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
    {
        libm::sqrtf(x)
    }
}

#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
mod hard_float {
    /// `vsqrt.f32` as a function of the hard-float ABI (argument and result
    /// in `s0`): stable Rust offers neither the intrinsic nor `asm!`
    /// operands in FPU registers without the `vfp2` feature flag, which
    /// these targets have but do not declare.
    #[unsafe(naked)]
    pub extern "C" fn sqrt(x: f32) -> f32 {
        core::arch::naked_asm!(".fpu fpv4-sp-d16", "vsqrt.f32 s0, s0", "bx lr")
    }
}

/// `(sin x, cos x)` for `|x| <= pi/4` (no reduction).
#[inline(always)]
pub fn sin_cos_small<T: Real>(x: T) -> (T, T) {
    let x2 = x * x;
    (x * horner(T::SIN, x2), horner(T::COS, x2))
}

/// `(sin x, cos x)` for `|x| <= 0.3` (no reduction, short series).
#[inline(always)]
pub fn sin_cos_short<T: Real>(x: T) -> (T, T) {
    crate::lanes::sin_cos_short(x)
}

/// `(sin x, cos x)`; see the module table for the error bound.
#[inline(always)]
pub fn sin_cos<T: Real>(x: T) -> (T, T) {
    if !(x.abs() <= T::of(1e5)) {
        // Huge, infinite or NaN (NaN propagates).
        return x.sin_cos_far();
    }
    // |x| <= 1e5: k fits an i32 and k * HALF_PI_HI is exact.
    let k_int = (x * T::frac_2_pi()).nearest_int();
    let k = T::from_int(k_int);
    let r = (x - k * T::HALF_PI_HI) - k * T::HALF_PI_LO;
    let (s, c) = sin_cos_small(r);
    let quadrant = k_int & 3;
    match quadrant {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `atan2(y, x)` for `y >= 0` (the upper half plane), in `[0, pi]`; 0 when
/// both are zero.
#[inline(always)]
pub fn atan2_upper<T: Real>(y: T, x: T) -> T {
    crate::lanes::atan2_upper(y, x)
}

/// `e^x - 1` for moderate `x` (`|x| <= 60`).
#[inline(always)]
fn expm1<T: Real>(x: T) -> T {
    let half_ln2 = T::of(core::f64::consts::LN_2 * 0.5);
    if x.abs() <= half_ln2 {
        return x * horner(T::EXPM1, x);
    }
    // |k| <= 60 / ln 2 < 100.
    let k_int = (x * T::of(core::f64::consts::LOG2_E)).nearest_int();
    let k = T::from_int(k_int);
    let r = x - k * T::ln_2();
    let exp_r = T::one() + r * horner(T::EXPM1, r);
    exp_r * T::exp2i(k_int) - T::one()
}

/// `tanh(x)`; see the module table for the error bound.
#[inline(always)]
pub fn tanh<T: Real>(x: T) -> T {
    let ax = x.abs();
    if !(ax < T::TANH_SATURATION) {
        // Saturated (ax >= TANH_SATURATION > 0), or NaN, which fails the
        // comparison and is returned as it came.
        return if ax > T::zero() { x.signum() } else { x };
    }
    let e = expm1(ax + ax);
    let t = e / (e + T::of(2.0));
    if x < T::zero() {
        -t
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
        (0..=n).map(move |i| lo + (hi - lo) * i as f64 / n as f64)
    }

    #[test]
    fn sin_cos_matches_libm() {
        let mut worst64 = 0.0f64;
        let mut worst32 = 0.0f64;
        for x in grid(-40.0, 40.0, 200_001) {
            let (s, c) = sin_cos(x);
            // The bound is 2e-16 plus the reduction's 1e-16 |x|.
            worst64 = worst64
                .max((s - libm::sin(x)).abs() - 1e-16 * x.abs())
                .max((c - libm::cos(x)).abs() - 1e-16 * x.abs());
            let (s, c) = sin_cos(x as f32);
            let xf = f64::from(x as f32);
            worst32 = worst32
                .max((f64::from(s) - xf.sin()).abs())
                .max((f64::from(c) - xf.cos()).abs());
        }
        assert!(worst64 < 2e-16, "f64 {worst64:e}");
        assert!(worst32 < 3e-7, "f32 {worst32:e}");
        assert!(sin_cos(f64::NAN).0.is_nan());
        let (s, _) = sin_cos(1e7f64);
        assert!((s - libm::sin(1e7)).abs() < 1e-15);
    }

    #[test]
    fn sin_cos_far_arguments_in_f32() {
        // Logarithmically spaced above 1e5 up to f32::MAX, both signs:
        // against libm in f64 at the f32 input, within 5e-7.
        let mut worst = 0.0f64;
        for i in 1..=20_000 {
            let magnitude = 1e5f64 * (3.4e38f64 / 1e5).powf(f64::from(i) / 20_000.0);
            for x in [magnitude as f32, -(magnitude as f32)] {
                let (s, c) = sin_cos(x);
                let xd = f64::from(x);
                let excess = (f64::from(s) - libm::sin(xd))
                    .abs()
                    .max((f64::from(c) - libm::cos(xd)).abs());
                if excess > worst {
                    worst = excess;
                    extern crate std;
                    std::eprintln!("{x:e} {excess:e} {s} {c}");
                }
            }
        }
        assert!(worst < 5e-7, "{worst:e}");
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
        // Every binary exponent above 1e5 (each table window), the largest
        // and smallest mantissa, and arguments that a small angle separates
        // from a multiple of 2 pi (the reduction's cancellation).
        let mut checked = 0;
        for biased in 143u32..=254 {
            for mantissa in [0, 1, 0x2A_AAAA, 0x7F_FFFF] {
                let x = f32::from_bits((biased << 23) | mantissa);
                if x <= 1e5 {
                    continue;
                }
                for x in [x, -x] {
                    let (s, c) = sin_cos(x);
                    let xd = f64::from(x);
                    assert!((f64::from(s) - libm::sin(xd)).abs() < 5e-7, "sin {x:e}");
                    assert!((f64::from(c) - libm::cos(xd)).abs() < 5e-7, "cos {x:e}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 800, "{checked}");
        for k in [20_000.0f64, 1e6, 3e7, 1e12] {
            let near = (k * core::f64::consts::TAU) as f32;
            let (s, _) = sin_cos(near);
            let exact = libm::sin(f64::from(near));
            assert!(
                (f64::from(s) - exact).abs() < 5e-7 * exact.abs().max(1e-3),
                "{near:e}"
            );
        }
        // Below 1e5 it is sin_cos itself.
        assert_eq!(1234.5f32.sin_cos_far(), sin_cos(1234.5f32));
    }

    #[test]
    fn the_bits_of_one_over_two_pi_are_those_of_pi() {
        // pi 2^576, rounded down: 3 and the first 576 fraction bits of pi
        // (0x243F6A88 ..., as in Blowfish's P-array), most significant first.
        const PI: [u32; 19] = [
            3,
            0x243F_6A88,
            0x85A3_08D3,
            0x1319_8A2E,
            0x0370_7344,
            0xA409_3822,
            0x299F_31D0,
            0x082E_FA98,
            0xEC4E_6C89,
            0x4528_21E6,
            0x38D0_1377,
            0xBE54_66CF,
            0x34E9_0C6C,
            0xC0AC_29B7,
            0xC97C_50DD,
            0x3F84_D5B5,
            0xB547_0917,
            0x9216_D5D9,
            0x8979_FB1B,
        ];
        assert_eq!(FRAC_1_TWO_PI_WORDS[0], 0);
        let table = &FRAC_1_TWO_PI_WORDS[1..];
        // T = floor(2^192 / (2 pi)) holds exactly when 2^767 - T PI lies in
        // [0, 4 2^576): T pi is in (2^191 - pi, 2^191] and PI is below
        // pi 2^576 by less than 1. Schoolbook product, least significant
        // 32-bit limb first.
        let mut product = [0u64; 26];
        for (i, &t) in table.iter().rev().enumerate() {
            for (j, &p) in PI.iter().rev().enumerate() {
                let partial = u64::from(t) * u64::from(p);
                product[i + j] += partial & 0xFFFF_FFFF;
                product[i + j + 1] += partial >> 32;
            }
            for k in 0..25 {
                product[k + 1] += product[k] >> 32;
                product[k] &= 0xFFFF_FFFF;
            }
        }
        // 2^767 - 4 2^576 <= T PI < 2^767, limb by limb.
        assert_eq!(product[24], 0);
        assert_eq!(product[23], 0x7FFF_FFFF);
        assert!(product[19..23].iter().all(|&limb| limb == 0xFFFF_FFFF));
        assert!(product[18] >= 0xFFFF_FFFC, "{:x}", product[18]);
        assert_eq!(TWO_PI_Q29, 3_373_259_426);
        assert!((TWO_PI_Q29 as f64 / (1u64 << 29) as f64 - core::f64::consts::TAU).abs() < 1e-9);
    }

    #[test]
    fn atan2_matches_libm_in_the_upper_half_plane() {
        let mut worst64 = 0.0f64;
        let mut worst32 = 0.0f64;
        for angle in grid(0.0, core::f64::consts::PI, 100_003) {
            for radius in [1e-6, 1.0, 37.0] {
                let (y, x) = (radius * angle.sin().abs(), radius * angle.cos());
                let exact = libm::atan2(y, x);
                worst64 = worst64.max((atan2_upper(y, x) - exact).abs() / exact.max(1e-300));
                let e32 = f64::from(atan2_upper(y as f32, x as f32));
                let exact32 = f64::from(y as f32).atan2(f64::from(x as f32));
                worst32 = worst32.max((e32 - exact32).abs() / exact32.max(1e-30));
            }
        }
        assert!(worst64 < 2e-15, "f64 {worst64:e}");
        assert!(worst32 < 3e-7, "f32 {worst32:e}");
        assert_eq!(atan2_upper(0.0f64, 0.0), 0.0);
        assert_eq!(atan2_upper(0.0f64, -1.0), core::f64::consts::PI);
    }

    #[test]
    fn inverse_square_root_is_accurate() {
        let mut worst32 = 0.0f64;
        let mut worst64 = 0.0f64;
        for i in 0..200_000 {
            let x = 10f64.powf(-12.0 + 24.0 * i as f64 / 200_000.0);
            let exact = 1.0 / x.sqrt();
            worst64 = worst64.max((x.inverse_square_root() - exact).abs() / exact);
            let xf = x as f32;
            let exact32 = 1.0 / f64::from(xf).sqrt();
            worst32 = worst32.max((f64::from(xf.inverse_square_root()) - exact32).abs() / exact32);
        }
        assert!(worst64 < 3e-16, "f64 {worst64:e}");
        assert!(worst32 < 2e-7, "f32 {worst32:e}");
        // Correctly rounded: the square root is exact where it can be.
        for k in 1..2000u32 {
            let root = k as f32;
            assert_eq!(sqrt_f32(root * root), root);
        }
    }

    #[test]
    fn tanh_matches_libm() {
        let mut worst64 = 0.0f64;
        let mut worst32 = 0.0f64;
        for x in grid(-30.0, 30.0, 300_001) {
            worst64 = worst64.max((tanh(x) - libm::tanh(x)).abs());
            let xf = f64::from(x as f32);
            worst32 = worst32.max((f64::from(tanh(x as f32)) - xf.tanh()).abs());
        }
        assert!(worst64 < 5e-16, "f64 {worst64:e}");
        assert!(worst32 < 3e-7, "f32 {worst32:e}");
        assert_eq!(tanh(1e4f64), 1.0);
        assert_eq!(tanh(-1e4f32), -1.0);
        assert!(tanh(f64::NAN).is_nan());
        // Small arguments keep their relative precision.
        assert!((tanh(1e-10f64) - 1e-10).abs() < 1e-25);
    }
}
