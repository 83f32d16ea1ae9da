//! Gauss quadrature rules in `f64`: those of the presets at compile time,
//! any other once at model construction.
//!
//! A Gauss rule for a weight function `w(x)` on `[-1, 1]` has as nodes the
//! eigenvalues of the Jacobi matrix of the weight's orthonormal polynomials
//! (Golub & Welsch 1969). The Jacobi weight `w(x) = (1-x)^a (1+x)^b` has the
//! three-term recurrence (Abramowitz & Stegun 22.7; Gautschi 2004, Table 1.1)
//!
//! ```text
//! diag_k     = (b^2 - a^2) / ((2k+a+b)(2k+a+b+2))          (k = 0: (b-a)/(a+b+2))
//! offdiag_k^2 = 4k(k+a)(k+b)(k+a+b) / ((2k+a+b)^2 (2k+a+b+1)(2k+a+b-1))
//! ```
//!
//! The nodes are found by Sturm-sequence bisection (robust: exactly `n` roots,
//! no iteration that can fail), and the weights of the normalized weight
//! function (weights summing to 1) are the Christoffel numbers
//! `lambda_i = 1 / sum_k p_k(x_i)^2` of the orthonormal polynomials `p_k`.
//! `a = b = 0` gives Gauss-Legendre.
//!
//! The rules of the presets (the phase rules [`PhaseRule::FIRMWARE`] and
//! [`PhaseRule::ANALYSIS`], and the Gauss-Jacobi span rules of the
//! Drosophila preset with 3 and 8 stations in `f32` and `f64`) are
//! evaluated at compile time by the same method ([`TABULATED`]): a model of
//! the presets needs no quadrature arithmetic at run time, and a firmware
//! built with [`Model::new_tabulated`](crate::Model::new_tabulated) carries
//! none of it. In const evaluation the Christoffel numbers come from the
//! monic polynomials, `lambda_i = 1 / sum_k pi_k(x_i)^2 / h_k` with `h_k =
//! offdiag_1^2 ... offdiag_k^2` (no square root; the same numbers to
//! rounding, tested).
//!
//! [`PhaseRule::FIRMWARE`]: crate::params::PhaseRule::FIRMWARE
//! [`PhaseRule::ANALYSIS`]: crate::params::PhaseRule::ANALYSIS

/// The largest number of nodes a rule may have (the parameters allow 32
/// phase points per half-stroke and 16 span stations; a rule lives on the
/// stack while a model is built, so no larger).
pub const MAX_NODES: usize = 32;

/// A Gauss rule on `[-1, 1]` with weights summing to 1 (the weight function
/// normalized to unit mass).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussRule {
    nodes: [f64; MAX_NODES],
    weights: [f64; MAX_NODES],
    len: usize,
}

impl GaussRule {
    /// The `n`-point Gauss-Jacobi rule for `(1-x)^a (1+x)^b`, `a, b > -1`.
    /// Returns `None` for `n = 0`, `n > MAX_NODES` or exponents out of range.
    /// The presets' rules come from [`TABULATED`] (computed at compile time).
    pub fn jacobi(n: usize, a: f64, b: f64) -> Option<Self> {
        Self::tabulated(n, a, b).or_else(|| Self::computed(n, a, b))
    }

    /// The rule of [`Self::jacobi`] if it is one of [`TABULATED`] (the
    /// exponents equal to the bit), else `None`.
    pub fn tabulated(n: usize, a: f64, b: f64) -> Option<Self> {
        let table = TabulatedRule::find(n, a, b)?;
        let mut rule = GaussRule {
            nodes: [0.0; MAX_NODES],
            weights: [0.0; MAX_NODES],
            len: n,
        };
        for ((node, weight), (x, w)) in rule
            .nodes
            .iter_mut()
            .zip(rule.weights.iter_mut())
            .zip(table.nodes.iter().zip(table.weights))
        {
            *node = *x;
            *weight = *w;
        }
        Some(rule)
    }

    /// The rule computed at run time (Sturm bisection, Christoffel numbers).
    fn computed(n: usize, a: f64, b: f64) -> Option<Self> {
        if n == 0 || n > MAX_NODES || !(a > -1.0) || !(b > -1.0) || !a.is_finite() || !b.is_finite()
        {
            return None;
        }
        // Recurrence: diag[k], offdiag_sq[k] couples p_{k-1} and p_k (offdiag_sq[0] = 0).
        let mut diag = [0.0f64; MAX_NODES];
        let mut offdiag_sq = [0.0f64; MAX_NODES];
        let ab = a + b;
        for (k, (d, o)) in diag
            .iter_mut()
            .zip(offdiag_sq.iter_mut())
            .enumerate()
            .take(n)
        {
            let kf = k as f64;
            let s = 2.0 * kf + ab;
            *d = if k == 0 {
                (b - a) / (ab + 2.0)
            } else {
                (b * b - a * a) / (s * (s + 2.0))
            };
            *o = match k {
                0 => 0.0,
                // (k + a + b) cancels against (2k + a + b - 1) at k = 1.
                1 => 4.0 * (1.0 + a) * (1.0 + b) / ((2.0 + ab) * (2.0 + ab) * (3.0 + ab)),
                _ => 4.0 * kf * (kf + a) * (kf + b) * (kf + ab) / (s * s * (s + 1.0) * (s - 1.0)),
            };
        }
        let mut rule = GaussRule {
            nodes: [0.0; MAX_NODES],
            weights: [0.0; MAX_NODES],
            len: n,
        };
        for (i, (node, weight)) in rule
            .nodes
            .iter_mut()
            .zip(rule.weights.iter_mut())
            .enumerate()
            .take(n)
        {
            let x = bisect_eigenvalue(&diag, &offdiag_sq, n, i);
            *node = x;
            *weight = christoffel(&diag, &offdiag_sq, n, x);
        }
        // Renormalize against rounding so that constants integrate exactly.
        let total: f64 = rule.weights.iter().take(n).sum();
        if total > 0.0 && total.is_finite() {
            rule.weights.iter_mut().take(n).for_each(|w| *w /= total);
        }
        Some(rule)
    }

    /// The `n`-point Gauss-Legendre rule (`w = 1`).
    pub fn legendre(n: usize) -> Option<Self> {
        Self::jacobi(n, 0.0, 0.0)
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the rule has no nodes (never true for a constructed rule).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// `(node, weight)` pairs, nodes ascending in `[-1, 1]`, weights summing to 1.
    pub fn iter(&self) -> impl Iterator<Item = (f64, f64)> + Clone + '_ {
        self.nodes
            .iter()
            .copied()
            .zip(self.weights.iter().copied())
            .take(self.len)
    }
}

/// A Gauss-Jacobi rule evaluated at compile time: exponents `(a, b)` and
/// its nodes (ascending) and weights (summing to 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TabulatedRule {
    /// Exponent `a` of `(1-x)^a`.
    pub a: f64,
    /// Exponent `b` of `(1+x)^b`.
    pub b: f64,
    /// For a span rule, the beta chord's `(r1, r2)` (-) whose
    /// [`span_exponents`] are `(a, b)`; `None` for the others.
    pub span_r1_r2: Option<(f64, f64)>,
    /// Nodes in `[-1, 1]`, ascending.
    pub nodes: &'static [f64],
    /// Weights, summing to 1.
    pub weights: &'static [f64],
}

impl TabulatedRule {
    /// The `n`-point rule of [`TABULATED`] for the exponents `(a, b)` (equal
    /// to the bit), if there is one.
    pub fn find(n: usize, a: f64, b: f64) -> Option<&'static TabulatedRule> {
        TABULATED.iter().find(|rule| {
            rule.nodes.len() == n
                && rule.a.to_bits() == a.to_bits()
                && rule.b.to_bits() == b.to_bits()
        })
    }

    /// The `n`-point span rule of [`TABULATED`] for the beta chord of `(r1,
    /// r2)` (equal to the bit), if there is one: the rule [`Self::find`]
    /// gives for their [`span_exponents`], found without computing them
    /// (a firmware then needs no `f64` division).
    pub fn find_span(n: usize, r1: f64, r2: f64) -> Option<&'static TabulatedRule> {
        TABULATED.iter().find(|rule| {
            rule.nodes.len() == n
                && rule.span_r1_r2.is_some_and(|(rule_r1, rule_r2)| {
                    rule_r1.to_bits() == r1.to_bits() && rule_r2.to_bits() == r2.to_bits()
                })
        })
    }

    /// `(node, weight)` pairs, nodes ascending.
    pub fn iter(&self) -> impl Iterator<Item = (f64, f64)> + Clone + '_ {
        self.nodes.iter().copied().zip(self.weights.iter().copied())
    }
}

/// The Jacobi exponents `(a, b) = (q - 1, p - 1)` of the beta chord fitted
/// to `(r1, r2)` (see [`beta_chord_exponents`](crate::aerodynamics::beta_chord_exponents)).
pub const fn span_exponents(r1: f64, r2: f64) -> (f64, f64) {
    let (p, q) = crate::aerodynamics::beta_chord_exponents(r1, r2);
    (q - 1.0, p - 1.0)
}

/// The Drosophila preset's `(r1, r2)` as a model in `f32` holds them.
const R1_R2_F32: (f64, f64) = (
    crate::params::DROSOPHILA_R1 as f32 as f64,
    crate::params::DROSOPHILA_R2 as f32 as f64,
);
const R1_R2_F64: (f64, f64) = (crate::params::DROSOPHILA_R1, crate::params::DROSOPHILA_R2);
const SPAN_F64: (f64, f64) = span_exponents(R1_R2_F64.0, R1_R2_F64.1);
const SPAN_F32: (f64, f64) = span_exponents(R1_R2_F32.0, R1_R2_F32.1);
const LEGENDRE_10: ([f64; 10], [f64; 10]) = const_jacobi(0.0, 0.0);
const LEGENDRE_16: ([f64; 16], [f64; 16]) = const_jacobi(0.0, 0.0);
const SPAN_3_F64: ([f64; 3], [f64; 3]) = const_jacobi(SPAN_F64.0, SPAN_F64.1);
const SPAN_8_F64: ([f64; 8], [f64; 8]) = const_jacobi(SPAN_F64.0, SPAN_F64.1);
const SPAN_3_F32: ([f64; 3], [f64; 3]) = const_jacobi(SPAN_F32.0, SPAN_F32.1);
const SPAN_8_F32: ([f64; 8], [f64; 8]) = const_jacobi(SPAN_F32.0, SPAN_F32.1);

/// The rules computed at compile time: Gauss-Legendre with 10 and 16
/// points (the firmware and analysis phase rules), and Gauss-Jacobi for the
/// Drosophila preset's span with 3 and 8 stations, for its `(r1, r2)` in
/// `f64` and rounded to `f32`.
pub static TABULATED: [TabulatedRule; 6] = [
    TabulatedRule {
        a: 0.0,
        b: 0.0,
        span_r1_r2: None,
        nodes: &LEGENDRE_10.0,
        weights: &LEGENDRE_10.1,
    },
    TabulatedRule {
        a: 0.0,
        b: 0.0,
        span_r1_r2: None,
        nodes: &LEGENDRE_16.0,
        weights: &LEGENDRE_16.1,
    },
    TabulatedRule {
        a: SPAN_F64.0,
        b: SPAN_F64.1,
        span_r1_r2: Some(R1_R2_F64),
        nodes: &SPAN_3_F64.0,
        weights: &SPAN_3_F64.1,
    },
    TabulatedRule {
        a: SPAN_F64.0,
        b: SPAN_F64.1,
        span_r1_r2: Some(R1_R2_F64),
        nodes: &SPAN_8_F64.0,
        weights: &SPAN_8_F64.1,
    },
    TabulatedRule {
        a: SPAN_F32.0,
        b: SPAN_F32.1,
        span_r1_r2: Some(R1_R2_F32),
        nodes: &SPAN_3_F32.0,
        weights: &SPAN_3_F32.1,
    },
    TabulatedRule {
        a: SPAN_F32.0,
        b: SPAN_F32.1,
        span_r1_r2: Some(R1_R2_F32),
        nodes: &SPAN_8_F32.0,
        weights: &SPAN_8_F32.1,
    },
];

/// The `N`-point Gauss-Jacobi rule in const evaluation (`0 < N <=
/// MAX_NODES`, exponents above -1; a violation fails the build): the
/// recurrence, Sturm bisection and Christoffel numbers of
/// [`GaussRule::jacobi`] in `while` loops, with the Christoffel numbers of
/// the monic polynomials (no square root in const evaluation).
// Const evaluation only: an out-of-range index fails the build.
#[allow(clippy::indexing_slicing)]
const fn const_jacobi<const N: usize>(a: f64, b: f64) -> ([f64; N], [f64; N]) {
    assert!(N > 0 && N <= MAX_NODES && a > -1.0 && b > -1.0);
    let ab = a + b;
    let mut diag = [0.0f64; N];
    let mut offdiag_sq = [0.0f64; N];
    let mut k = 0;
    while k < N {
        let kf = k as f64;
        let s = 2.0 * kf + ab;
        diag[k] = if k == 0 {
            (b - a) / (ab + 2.0)
        } else {
            (b * b - a * a) / (s * (s + 2.0))
        };
        offdiag_sq[k] = match k {
            0 => 0.0,
            1 => 4.0 * (1.0 + a) * (1.0 + b) / ((2.0 + ab) * (2.0 + ab) * (3.0 + ab)),
            _ => 4.0 * kf * (kf + a) * (kf + b) * (kf + ab) / (s * s * (s + 1.0) * (s - 1.0)),
        };
        k += 1;
    }
    let mut nodes = [0.0f64; N];
    let mut weights = [0.0f64; N];
    let mut i = 0;
    while i < N {
        // Bisection for the i-th smallest eigenvalue, as bisect_eigenvalue.
        let (mut lo, mut hi) = (-1.0f64, 1.0f64);
        let mut iteration = 0;
        while iteration < 64 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            // Sturm count, as eigenvalues_below.
            let mut count = 0;
            let mut pivot = 1.0f64;
            let mut j = 0;
            while j < N {
                pivot = (diag[j] - mid) - offdiag_sq[j] / pivot;
                if pivot == 0.0 {
                    let magnitude = if mid < 0.0 { -mid } else { mid };
                    pivot = -f64::EPSILON * (1.0 + magnitude);
                }
                if pivot < 0.0 {
                    count += 1;
                }
                j += 1;
            }
            if count <= i {
                lo = mid;
            } else {
                hi = mid;
            }
            iteration += 1;
        }
        let x = 0.5 * (lo + hi);
        // Monic pi_k and norms h_k = beta_1 ... beta_k (h_0 = 1, unit mass).
        let (mut previous, mut current) = (0.0f64, 1.0f64);
        let mut norm = 1.0f64;
        let mut sum = 0.0f64;
        let mut k = 0;
        while k < N {
            sum += current * current / norm;
            if k + 1 < N {
                let next = (x - diag[k]) * current - offdiag_sq[k] * previous;
                previous = current;
                current = next;
                norm *= offdiag_sq[k + 1];
            }
            k += 1;
        }
        nodes[i] = x;
        weights[i] = 1.0 / sum;
        i += 1;
    }
    // Renormalize against rounding, as at run time.
    let mut total = 0.0f64;
    let mut k = 0;
    while k < N {
        total += weights[k];
        k += 1;
    }
    let mut k = 0;
    while k < N {
        weights[k] /= total;
        k += 1;
    }
    (nodes, weights)
}

/// Number of eigenvalues of the Jacobi matrix below `x` (Sturm count).
fn eigenvalues_below(diag: &[f64], offdiag_sq: &[f64], n: usize, x: f64) -> usize {
    let mut count = 0;
    let mut pivot = 1.0f64;
    for (d, o) in diag.iter().zip(offdiag_sq.iter()).take(n) {
        pivot = (d - x) - o / pivot;
        if pivot == 0.0 {
            // Perturb an exact zero pivot by a relative epsilon (standard trick).
            pivot = -f64::EPSILON * (1.0 + x.abs());
        }
        if pivot < 0.0 {
            count += 1;
        }
    }
    count
}

/// The `index`-th smallest eigenvalue by bisection on `[-1, 1]` (all Jacobi
/// nodes lie inside it).
fn bisect_eigenvalue(diag: &[f64], offdiag_sq: &[f64], n: usize, index: usize) -> f64 {
    let (mut lo, mut hi) = (-1.0f64, 1.0f64);
    // 2^-64 < eps: bisection reaches the rounding floor.
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if eigenvalues_below(diag, offdiag_sq, n, mid) <= index {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Christoffel number `1 / sum_k p_k(x)^2` with orthonormal `p_k`, `p_0 = 1`.
fn christoffel(diag: &[f64], offdiag_sq: &[f64], n: usize, x: f64) -> f64 {
    let mut previous = 0.0f64; // p_{k-1}
    let mut current = 1.0f64; // p_k
    let mut sum = 0.0f64;
    let mut offdiag_prev = 0.0f64; // sqrt(offdiag_sq[k])
    for k in 0..n {
        sum += current * current;
        let d = diag.get(k).copied().unwrap_or(0.0);
        let next_offdiag = libm::sqrt(offdiag_sq.get(k + 1).copied().unwrap_or(0.0));
        if k + 1 < n && next_offdiag > 0.0 {
            let next = ((x - d) * current - offdiag_prev * previous) / next_offdiag;
            previous = current;
            current = next;
            offdiag_prev = next_offdiag;
        }
    }
    if sum > 0.0 {
        1.0 / sum
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legendre_integrates_polynomials_exactly() {
        let rule = GaussRule::legendre(5).unwrap();
        // Degree 9 is exact for 5 points: mean of x^8 over [-1,1] = 1/9.
        let m8: f64 = rule.iter().map(|(x, w)| w * x.powi(8)).sum();
        assert!((m8 - 1.0 / 9.0).abs() < 1e-15, "{m8}");
        let known = 0.906_179_845_938_664; // largest 5-point Legendre node (A&S 25.4)
        let largest = rule.iter().last().unwrap().0;
        assert!((largest - known).abs() < 1e-14);
    }

    #[test]
    fn jacobi_integrates_beta_moments_exactly() {
        // Weight (1-x)^a (1+x)^b normalized; moments of t = (x+1)/2 are those
        // of a Beta(b+1, a+1) distribution: E[t] = (b+1)/(a+b+2).
        let (a, b) = (0.512, 0.518);
        let rule = GaussRule::jacobi(3, a, b).unwrap();
        let mean: f64 = rule.iter().map(|(x, w)| w * 0.5 * (x + 1.0)).sum();
        assert!((mean - (b + 1.0) / (a + b + 2.0)).abs() < 1e-14);
        let p = b + 1.0;
        let q = a + 1.0;
        let second: f64 = rule
            .iter()
            .map(|(x, w)| w * (0.25 * (x + 1.0) * (x + 1.0)))
            .sum();
        let expected = p * (p + 1.0) / ((p + q) * (p + q + 1.0));
        assert!((second - expected).abs() < 1e-14);
    }

    #[test]
    fn span_rules_found_by_r1_r2_are_those_of_their_exponents() {
        let mut span_rules = 0;
        for table in TABULATED.iter() {
            let n = table.nodes.len();
            let Some((r1, r2)) = table.span_r1_r2 else {
                assert_eq!((table.a, table.b), (0.0, 0.0));
                continue;
            };
            span_rules += 1;
            // The exponents as run-time arithmetic gives them, to the bit.
            let (a, b) = span_exponents(core::hint::black_box(r1), core::hint::black_box(r2));
            assert_eq!(
                (a.to_bits(), b.to_bits()),
                (table.a.to_bits(), table.b.to_bits())
            );
            let by_exponents = TabulatedRule::find(n, a, b).unwrap();
            assert_eq!(TabulatedRule::find_span(n, r1, r2), Some(by_exponents));
            assert!(TabulatedRule::find_span(n + 1, r1, r2).is_none());
            assert!(TabulatedRule::find_span(n, r1, f64::from_bits(r2.to_bits() + 1)).is_none());
        }
        assert_eq!(span_rules, 4);
    }

    #[test]
    fn tabulated_rules_equal_the_computed_ones() {
        for table in TABULATED.iter() {
            let n = table.nodes.len();
            let computed = GaussRule::computed(n, table.a, table.b).unwrap();
            let tabulated = GaussRule::jacobi(n, table.a, table.b).unwrap();
            assert_eq!(
                tabulated,
                GaussRule::tabulated(n, table.a, table.b).unwrap()
            );
            for ((x, w), (xt, wt)) in computed.iter().zip(tabulated.iter()) {
                assert!((x - xt).abs() <= 4.0 * f64::EPSILON, "n {n}: node {x} {xt}");
                // The Christoffel numbers of the two forms differ by a few ulp.
                assert!((w - wt).abs() <= 1e-14 * w, "n {n}: weight {w} {wt}");
            }
        }
        // What the presets ask for is tabulated, in both precisions.
        use crate::params::{ModelOptions, Params, PhaseRule, SpanModel};
        let stations = |options: ModelOptions| match options.span {
            SpanModel::BladeElement { stations, .. } => usize::from(stations),
            SpanModel::Lumped => 0,
        };
        for options in [ModelOptions::FIRMWARE, ModelOptions::default()] {
            let n = stations(options);
            let p64 = Params::<f64>::drosophila().morphology;
            let (a, b) = span_exponents(p64.r1, p64.r2);
            assert!(GaussRule::tabulated(n, a, b).is_some(), "f64 span {n}");
            let p32 = Params::<f32>::drosophila().morphology;
            let (a, b) = span_exponents(f64::from(p32.r1), f64::from(p32.r2));
            assert!(GaussRule::tabulated(n, a, b).is_some(), "f32 span {n}");
        }
        for rule in [PhaseRule::FIRMWARE, PhaseRule::ANALYSIS] {
            if let PhaseRule::HalfStrokeGauss { points_per_half } = rule {
                assert!(GaussRule::tabulated(usize::from(points_per_half), 0.0, 0.0).is_some());
            }
        }
        assert!(GaussRule::tabulated(5, 0.0, 0.0).is_none());
        // Against the literature: the 10-point Gauss-Legendre rule's
        // outermost node and weight (A&S Table 25.4, halved for unit mass).
        let legendre_10 = GaussRule::tabulated(10, 0.0, 0.0).unwrap();
        let (x, w) = legendre_10.iter().last().unwrap();
        assert!((x - 0.973_906_528_517_171_7).abs() < 2e-16, "{x}");
        assert!((w - 0.5 * 0.066_671_344_308_688_14).abs() < 1e-16, "{w}");
    }

    #[test]
    fn rejects_bad_sizes() {
        assert!(GaussRule::legendre(0).is_none());
        assert!(GaussRule::legendre(MAX_NODES + 1).is_none());
        assert!(GaussRule::jacobi(4, -1.0, 0.0).is_none());
        assert!(GaussRule::jacobi(4, f64::NAN, 0.0).is_none());
    }
}
