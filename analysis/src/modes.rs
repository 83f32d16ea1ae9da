//! Modes of a linear model: eigenvalues and eigenvectors of the 4×4 `A`,
//! classified (docs/model.md §6). Panic-free and allocation-free, for the C ABI
//! and firmware as well as for analysis.
//!
//! ## Method
//!
//! 1. The characteristic polynomial `det(s I - A)` from sums of principal
//!    minors (`c3 = -tr A`, `c2 = Σ 2×2`, `c1 = -Σ 3×3`, `c0 = det A`).
//! 2. Its roots by the Durand–Kerner (Weierstrass) simultaneous iteration in
//!    complex arithmetic, started on a circle of the Fujiwara root bound
//!    ([`Polynomial::roots`], the analysis' one root finder; its module says
//!    why it is used instead of nalgebra's eigenvalue solver), then polished
//!    by Newton's method on `det(A - λ I)` itself (evaluated from the matrix,
//!    with `d/dλ det(A - λ I) = -tr adj(A - λ I)`), so the result does not
//!    inherit the rounding of the polynomial's coefficients.
//! 3. Roots whose imaginary part is rounding (below `64 eps |λ|`) are made
//!    real; complex roots are paired into exact conjugates.
//! 4. Each eigenvector is the largest column of `adj(A - λ I)`: for a simple
//!    eigenvalue `A - λ I` has rank 3 and its adjugate is the rank-one
//!    `v w^T`, so every non-zero column is a multiple of `v`.
//!
//! ## Reading the eigenvectors
//!
//! Each eigenvector is normalized to its `theta` component (`theta = 1`,
//! other components per rad of `theta`) unless `theta` is negligible:
//! below [`THETA_NORMALIZATION_THRESHOLD`] (0.05 rad per m/s of the largest velocity
//! component; the default fly's heave mode has 3 mrad per m/s, the other modes
//! about 3 rad per m/s), then it is normalized to that
//! velocity component. [`Mode::normalized_to`] says which.

use crate::linearization::LinearModel;
use crate::polynomial::{
    c, cabs, cdiv, cfinite, czero, pair_conjugates, sort_roots, Polynomial, Roots, RootsError, C,
    MAX_DEGREE,
};
use dipteran_core::real::Real;
use nalgebra::Matrix4;

/// Normalize an eigenvector to `theta` only if `|theta|` is at least this
/// many rad per m/s of its largest velocity component (rad s/m).
pub const THETA_NORMALIZATION_THRESHOLD: f64 = 0.05;

/// Why modes (or roots) could not be computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModesError {
    /// The matrix or polynomial holds NaN or infinity.
    NotFinite,
    /// The polynomial's leading coefficient is zero or its degree exceeds
    /// [`MAX_DEGREE`].
    Degenerate,
    /// The root iteration did not converge to finite roots.
    NotConverged,
}

impl From<RootsError> for ModesError {
    fn from(e: RootsError) -> Self {
        match e {
            RootsError::NotFinite => ModesError::NotFinite,
            RootsError::Degenerate => ModesError::Degenerate,
            RootsError::NotConverged => ModesError::NotConverged,
        }
    }
}

impl core::error::Error for ModesError {}

impl core::fmt::Display for ModesError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ModesError::NotFinite => write!(f, "matrix or polynomial is not finite"),
            ModesError::Degenerate => write!(f, "degenerate polynomial"),
            ModesError::NotConverged => write!(f, "eigenvalue iteration did not converge"),
        }
    }
}

fn rows<T: Real>(a: &Matrix4<T>) -> [[T; 4]; 4] {
    crate::linearization::rows_of(a)
}

/// The characteristic polynomial `det(s I - A)` of a 4×4 matrix, from sums
/// of principal minors.
pub fn characteristic_polynomial<T: Real>(a: &Matrix4<T>) -> Polynomial<T> {
    let m = rows(a);
    let trace = m[0][0] + m[1][1] + m[2][2] + m[3][3];
    let mut sum2 = T::zero();
    let mut sum3 = T::zero();
    for i in 0..4 {
        for j in (i + 1)..4 {
            sum2 += minor_of(&m, &[i, j], &[i, j]);
            for k in (j + 1)..4 {
                sum3 += minor_of(&m, &[i, j, k], &[i, j, k]);
            }
        }
    }
    let det = det4(&m);
    let mut p = Polynomial::zero();
    p.coefficients[0] = det;
    p.coefficients[1] = -sum3;
    p.coefficients[2] = sum2;
    p.coefficients[3] = -trace;
    p.coefficients[4] = T::one();
    p.degree = 4;
    p
}

/// Determinant of the submatrix of `m` on rows `r` and columns `k` (sizes 1–3).
fn minor_of<T: Real>(m: &[[T; 4]; 4], r: &[usize], k: &[usize]) -> T {
    let at = |i: usize, j: usize| -> T {
        match (r.get(i), k.get(j)) {
            (Some(&ri), Some(&kj)) => m
                .get(ri)
                .and_then(|row| row.get(kj))
                .copied()
                .unwrap_or_else(T::zero),
            _ => T::zero(),
        }
    };
    match r.len() {
        1 => at(0, 0),
        2 => at(0, 0) * at(1, 1) - at(0, 1) * at(1, 0),
        _ => {
            at(0, 0) * (at(1, 1) * at(2, 2) - at(1, 2) * at(2, 1))
                - at(0, 1) * (at(1, 0) * at(2, 2) - at(1, 2) * at(2, 0))
                + at(0, 2) * (at(1, 0) * at(2, 1) - at(1, 1) * at(2, 0))
        }
    }
}

fn det4<T: Real>(m: &[[T; 4]; 4]) -> T {
    let mut det = T::zero();
    let mut sign = T::one();
    for j in 0..4 {
        let others = complement3(j);
        let entry = m[0].get(j).copied().unwrap_or_else(T::zero);
        det += sign * entry * minor_of(m, &[1, 2, 3], &others);
        sign = -sign;
    }
    det
}

/// The three indices of `0..4` other than `skip`.
fn complement3(skip: usize) -> [usize; 3] {
    let mut out = [0; 3];
    let mut n = 0;
    for i in 0..4 {
        if i != skip {
            if let Some(o) = out.get_mut(n) {
                *o = i;
            }
            n += 1;
        }
    }
    out
}

/// Complex 3×3 determinant of `m` without row `skip_row` and column `skip_col`.
fn cminor3<T: Real>(m: &[[C<T>; 4]; 4], skip_row: usize, skip_col: usize) -> C<T> {
    let r = complement3(skip_row);
    let k = complement3(skip_col);
    let at = |i: usize, j: usize| -> C<T> {
        match (r.get(i), k.get(j)) {
            (Some(&ri), Some(&kj)) => m
                .get(ri)
                .and_then(|row| row.get(kj))
                .copied()
                .unwrap_or_else(czero),
            _ => czero(),
        }
    };
    at(0, 0) * (at(1, 1) * at(2, 2) - at(1, 2) * at(2, 1))
        - at(0, 1) * (at(1, 0) * at(2, 2) - at(1, 2) * at(2, 0))
        + at(0, 2) * (at(1, 0) * at(2, 1) - at(1, 1) * at(2, 0))
}

/// `adj(A - λ I)` and `det(A - λ I)` in complex arithmetic.
fn shifted_adjugate<T: Real>(a: &[[T; 4]; 4], lambda: C<T>) -> ([[C<T>; 4]; 4], C<T>) {
    let mut m = [[czero(); 4]; 4];
    for (i, (row, arow)) in m.iter_mut().zip(a.iter()).enumerate() {
        for (j, (v, x)) in row.iter_mut().zip(arow.iter()).enumerate() {
            *v = c(*x, T::zero()) - if i == j { lambda } else { czero() };
        }
    }
    let mut adj = [[czero(); 4]; 4];
    for (i, row) in adj.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            // adj_ij = (-1)^(i+j) det(minor without row j, column i).
            let sign = if (i + j) % 2 == 0 {
                T::one()
            } else {
                -T::one()
            };
            *v = cminor3(&m, j, i) * c(sign, T::zero());
        }
    }
    // det = Σ_j m_0j adj_j0.
    let mut det = czero();
    for (j, mj) in m[0].iter().enumerate() {
        det += *mj * entry(&adj, j, 0);
    }
    (adj, det)
}

/// Entry `(i, j)` of a complex 4×4 array (zero out of range).
fn entry<T: Real>(m: &[[C<T>; 4]; 4], i: usize, j: usize) -> C<T> {
    m.get(i)
        .and_then(|row| row.get(j))
        .copied()
        .unwrap_or_else(czero)
}

/// What a mode does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeKind {
    /// A real negative eigenvalue: exponential decay.
    Subsidence,
    /// A real positive eigenvalue: exponential growth.
    Divergence,
    /// A complex pair: an oscillation (stable or not, see [`Mode::is_stable`]).
    Oscillatory,
    /// A zero eigenvalue (neutral).
    Neutral,
}

impl ModeKind {
    /// Lower-case name: "subsidence", "divergence", "oscillatory", "neutral".
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::Subsidence => "subsidence",
            ModeKind::Divergence => "divergence",
            ModeKind::Oscillatory => "oscillatory",
            ModeKind::Neutral => "neutral",
        }
    }
}

/// A time in seconds and in wingbeats.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Duration<T> {
    /// Seconds (s).
    pub seconds: T,
    /// Wingbeats (-): seconds times the trimmed frequency.
    pub wingbeats: T,
}

/// One mode: a real eigenvalue, or a complex-conjugate pair (given by its
/// member with positive imaginary part).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode<T> {
    /// Eigenvalue `λ` (1/s); for a pair, the one with `im > 0`.
    pub eigenvalue: C<T>,
    /// Classification.
    pub kind: ModeKind,
    /// Eigenvector over `(u, w, q, theta)`, normalized so that component
    /// [`Mode::normalized_to`] is 1 (units: m/s, m/s, rad/s, rad per unit of
    /// that component).
    pub eigenvector: [C<T>; 4],
    /// Index of the component the eigenvector is normalized to (3 = `theta`).
    pub normalized_to: usize,
    /// Natural frequency `|λ|` (rad/s).
    pub natural_frequency_rad_s: T,
    /// Damping ratio `-Re λ / |λ|` (-).
    pub damping_ratio: T,
    /// Period `2 pi / Im λ` of an oscillatory mode.
    pub period: Option<Duration<T>>,
    /// Time to half amplitude `ln 2 / |Re λ|` of a stable mode.
    pub time_to_half: Option<Duration<T>>,
    /// Time to double amplitude `ln 2 / Re λ` of an unstable mode.
    pub time_to_double: Option<Duration<T>>,
}

impl<T: Real> Mode<T> {
    /// Whether the mode decays (`Re λ < 0`).
    pub fn is_stable(&self) -> bool {
        self.eigenvalue.re < T::zero()
    }
}

/// All modes of a 4×4 linear model.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes<T> {
    /// The four eigenvalues (1/s), sorted by real part, pairs adjacent
    /// (positive imaginary part first).
    pub eigenvalues: [C<T>; 4],
    /// The modes, one per real eigenvalue or conjugate pair, in the order of
    /// `eigenvalues`.
    pub modes: heapless::Vec<Mode<T>, 4>,
    /// Wingbeat period `1/f` used for the times in wingbeats (s).
    pub wingbeat_s: T,
}

impl<T: Real> Modes<T> {
    /// Whether every mode decays.
    pub fn all_stable(&self) -> bool {
        self.eigenvalues.iter().all(|z| z.re < T::zero())
    }

    /// The mode whose eigenvalue is nearest `target` (1/s).
    pub fn nearest(&self, target: C<T>) -> Option<&Mode<T>> {
        let mut best: Option<(&Mode<T>, T)> = None;
        for m in self.modes.iter() {
            let d = cabs(m.eigenvalue - target).min(cabs(m.eigenvalue.conj() - target));
            if best.is_none_or(|(_, b)| d < b) {
                best = Some((m, d));
            }
        }
        best.map(|(m, _)| m)
    }
}

/// The eigenvalues of a 4×4 matrix, Newton-polished on `det(A - λ I)`.
pub fn eigenvalues<T: Real>(a: &Matrix4<T>) -> Result<[C<T>; 4], ModesError> {
    if !a.iter().all(|v| v.is_finite()) {
        return Err(ModesError::NotFinite);
    }
    let roots = characteristic_polynomial(a).roots()?;
    let m = rows(a);
    let mut out = [czero(); 4];
    for (z, r) in out.iter_mut().zip(roots.values.iter()) {
        let mut lambda = *r;
        for _ in 0..3 {
            let (adj, det) = shifted_adjugate(&m, lambda);
            // d/dλ det(A - λ I) = -tr adj(A - λ I).
            let trace = adj[0][0] + adj[1][1] + adj[2][2] + adj[3][3];
            let candidate = lambda + cdiv(det, trace);
            let (_, det_candidate) = shifted_adjugate(&m, candidate);
            if cfinite(candidate) && cabs(det_candidate) < cabs(det) {
                lambda = candidate;
            } else {
                break;
            }
        }
        *z = lambda;
    }
    let mut roots = Roots {
        values: [czero(); MAX_DEGREE],
        count: 4,
    };
    for (v, z) in roots.values.iter_mut().zip(out.iter()) {
        *v = *z;
    }
    pair_conjugates(&mut roots);
    sort_roots(&mut roots);
    for (z, v) in out.iter_mut().zip(roots.values.iter()) {
        *z = *v;
    }
    Ok(out)
}

/// The eigenvector of `a` for eigenvalue `lambda`: the largest column of
/// `adj(A - λ I)`, normalized as the module docs say. Returns the vector and
/// the index of the component it is normalized to.
pub fn eigenvector<T: Real>(a: &Matrix4<T>, lambda: C<T>) -> ([C<T>; 4], usize) {
    let m = rows(a);
    let (adj, _) = shifted_adjugate(&m, lambda);
    let mut best = [czero(); 4];
    let mut best_norm = T::zero();
    for j in 0..4 {
        let col: [C<T>; 4] = core::array::from_fn(|i| entry(&adj, i, j));
        let norm = col.iter().fold(T::zero(), |s, z| s + z.norm_sqr());
        if norm > best_norm {
            best_norm = norm;
            best = col;
        }
    }
    let velocity = cabs(best[0]).max(cabs(best[1]));
    let theta = cabs(best[3]);
    let index = if theta > T::zero() && theta >= T::of(THETA_NORMALIZATION_THRESHOLD) * velocity {
        3
    } else if cabs(best[0]) >= cabs(best[1]) {
        0
    } else {
        1
    };
    let pivot = best.get(index).copied().unwrap_or_else(czero);
    if cabs(pivot) > T::zero() {
        for z in best.iter_mut() {
            *z = cdiv(*z, pivot);
        }
    }
    (best, index)
}

impl<T: Real> LinearModel<T> {
    /// Eigenvalues, eigenvectors and classification of `A`.
    pub fn modes(&self) -> Result<Modes<T>, ModesError> {
        modes_of(&self.a, T::one() / self.trim.controls.frequency_hz)
    }
}

/// The modes of any 4×4 `a`, with times in wingbeats of `wingbeat_s` (s).
// Cold analysis code: one out-of-line copy (an inlined, unrolled copy per
// caller costs a microcontroller kilobytes of flash).
#[inline(never)]
pub fn modes_of<T: Real>(a: &Matrix4<T>, wingbeat_s: T) -> Result<Modes<T>, ModesError> {
    let eigenvalues = eigenvalues(a)?;
    let mut modes = heapless::Vec::new();
    let duration = |seconds: T| Duration {
        seconds,
        wingbeats: seconds / wingbeat_s,
    };
    let ln2 = T::ln_2();
    for lambda in eigenvalues.iter() {
        // A pair is represented by its upper member only.
        if lambda.im < T::zero() {
            continue;
        }
        let (eigenvector, normalized_to) = eigenvector(a, *lambda);
        let magnitude = cabs(*lambda);
        let kind = if lambda.im > T::zero() {
            ModeKind::Oscillatory
        } else if lambda.re < T::zero() {
            ModeKind::Subsidence
        } else if lambda.re > T::zero() {
            ModeKind::Divergence
        } else {
            ModeKind::Neutral
        };
        let damping_ratio = if magnitude > T::zero() {
            -lambda.re / magnitude
        } else {
            T::zero()
        };
        let mode = Mode {
            eigenvalue: *lambda,
            kind,
            eigenvector,
            normalized_to,
            natural_frequency_rad_s: magnitude,
            damping_ratio,
            period: (lambda.im > T::zero()).then(|| duration(T::two_pi() / lambda.im)),
            time_to_half: (lambda.re < T::zero()).then(|| duration(ln2 / -lambda.re)),
            time_to_double: (lambda.re > T::zero()).then(|| duration(ln2 / lambda.re)),
        };
        // At most four modes from four eigenvalues: cannot fail.
        let _ = modes.push(mode);
    }
    Ok(Modes {
        eigenvalues,
        modes,
        wingbeat_s,
    })
}
