//! Quasi-steady translational aerodynamics with perturbation states
//! (docs/model.md §3; paper §2.3).
//!
//! A blade element at radius `r` sits at `r_e = r_h + r e_s` and moves through
//! the air at
//!
//! ```text
//! v_e = (u, 0, w) + (q z_e, 0, -q x_e) + r dphi/dt e_t - v_wind
//! ```
//!
//! Only the chordwise part `v_p = v_e - (v_e . e_s) e_s` counts. Since `e_c`,
//! `e_t` and `n` all lie in the chordwise plane, everything is computed in the
//! 2-D coordinates `(t, n)` of that plane: `v_p = (v_t, v_n)`, chord
//! `(cos eta, sin eta)`. The angle of attack is the unsigned angle between the
//! chord and `v_p`, `alpha = atan2(|v_t sin eta - v_n cos eta|, v_t cos eta + v_n sin eta)`;
//! lift acts along the part of the chord normal to `v_p`, drag along `-v_p`:
//!
//! ```text
//! dF = 1/2 rho c(r) |v_p|^2 ( C_L(alpha) e_L - C_D(alpha) v_p/|v_p| ) dr
//! C_L = 0.225 + 1.58 sin(2.13 alpha - 7.20 deg)      (Dickinson, Lehmann & Sane 1999,
//! C_D = 1.92  - 1.55 cos(2.04 alpha - 9.82 deg)       alpha in degrees in the fit)
//! dM  = z_e dF_x - x_e dF_z                            (pitch moment about the CG)
//! ```
//!
//! An element with `|v_p| = 0` carries no force; one with `v_p` along the
//! chord carries no lift. Both wings give the same `X`, `Z`, `M` in
//! longitudinal motion: one is computed and doubled.
//!
//! The span integral `∫_0^R c(r) (...) dr = S_w ∫_0^1 c_hat(r_hat) (...) dr_hat`
//! is a weighted sum over [`Span`] stations, each carrying an area.

use crate::kinematics::{PhaseKinematics, StrokeKinematics, StrokePlane, WingState};
use crate::lanes::Lane;
use crate::params::{Morphology, SpanModel, SpanRule, MAX_SPAN_STATIONS};
use crate::quadrature::{GaussRule, TabulatedRule};
use crate::real::Real;
use heapless::Vec;

/// Force and pitch moment on the body, in stability axes S.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces<T> {
    /// Forward force `X` (N).
    pub x_n: T,
    /// Downward force `Z` (N).
    pub z_n: T,
    /// Nose-up pitch moment about the CG `M` (N m).
    pub m_n_m: T,
}

impl<T: Real> Forces<T> {
    /// `self + weight * other`, component-wise.
    #[inline(always)]
    pub fn add_scaled(&self, other: &Forces<T>, weight: T) -> Forces<T> {
        Forces {
            x_n: self.x_n + weight * other.x_n,
            z_n: self.z_n + weight * other.z_n,
            m_n_m: self.m_n_m + weight * other.m_n_m,
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.x_n.is_finite() && self.z_n.is_finite() && self.m_n_m.is_finite()
    }
}

/// Lift and drag coefficients `(C_L, C_D)` at the angle of attack
/// `alpha` (rad), from the Dickinson-Lehmann-Sane fits used over `0..180` deg.
#[inline]
pub fn force_coefficients<T: Real>(alpha_rad: T) -> (T, T) {
    let (sin_alpha, cos_alpha) = crate::fastmath::sin_cos(alpha_rad);
    force_coefficients_from(cos_alpha, sin_alpha, alpha_rad)
}

/// Whether `T`'s blade element interpolates its forces in a
/// [`ForceTable`](crate::fastmath::ForceTable) (`f32`) rather than
/// evaluating the fits exactly (`f64`).
#[inline(always)]
pub fn uses_force_table<T: crate::fastmath::Kernels>() -> bool {
    T::FORCE_TABLE.is_some()
}

/// The exact fits from `cos(alpha)`, `sin(alpha)` and `alpha` (rad).
#[inline(always)]
pub fn force_coefficients_from<T: Real>(cos_alpha: T, sin_alpha: T, alpha_rad: T) -> (T, T) {
    scaled_force_coefficients(cos_alpha, sin_alpha, T::one(), alpha_rad)
}

/// `(|v|^2 C_L, |v|^2 C_D)` from the chordwise velocity components
/// `(along, |across|) = |v| (cos alpha, sin alpha)`, `|v|^2` and `alpha`, as
/// the hot path has them: `2.13 alpha - 7.20 deg = 2 alpha + (0.13 alpha -
/// 7.20 deg)`, so `|v|^2 sin(2 alpha) = 2 along |across|` and `|v|^2 cos(2
/// alpha) = along^2 - across^2` are exact products and only a small angle
/// (`|.| < 0.3 rad`) needs a series; no division by `|v|` is needed. Written
/// over [`Lane`]s (one value or a pair of stations).
#[inline(always)]
pub fn scaled_force_coefficients<L: Lane>(
    along: L,
    across_abs: L,
    speed_sq: L,
    alpha_rad: L,
) -> (L, L) {
    let k = |v: f64| L::splat(L::Scalar::of(v));
    let cos_2a = along * along - across_abs * across_abs;
    let sin_2a = k(2.0) * along * across_abs;
    // For alpha in [0, pi]: 0.13 alpha - 7.20 deg in [-0.126, 0.283] rad and
    // 0.04 alpha - 9.82 deg in [-0.172, -0.046] rad.
    let (sin_l, cos_l) =
        crate::lanes::sin_cos_short(k(0.13) * alpha_rad - k(7.20_f64.to_radians()));
    let (sin_d, cos_d) =
        crate::lanes::sin_cos_short(k(0.04) * alpha_rad - k(9.82_f64.to_radians()));
    let lift = k(0.225) * speed_sq + k(1.58) * (sin_2a * cos_l + cos_2a * sin_l);
    let drag = k(1.92) * speed_sq - k(1.55) * (cos_2a * cos_d - sin_2a * sin_d);
    (lift, drag)
}

/// One span station: a radius and the wing area it represents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Station<T> {
    /// Distance from the hinge along the span `r` (m).
    pub radius_m: T,
    /// Area carried by this station (m^2); the areas sum to `S_w` for the
    /// Gauss-Jacobi and lumped rules.
    pub area_m2: T,
}

/// The span stations of one wing.
#[derive(Clone, Debug, PartialEq)]
pub struct Span<T> {
    stations: Vec<Station<T>, MAX_SPAN_STATIONS>,
}

/// Exponents `(p, q)` of Ellington's beta chord
/// `c_hat ∝ r^(p-1) (1-r)^(q-1)` fitted to `(r1, r2)`:
/// `k = r1 (1 - r1) / (r2^2 - r1^2) - 1`, `p = r1 k`, `q = (1 - r1) k`.
pub const fn beta_chord_exponents(r1: f64, r2: f64) -> (f64, f64) {
    let k = r1 * (1.0 - r1) / (r2 * r2 - r1 * r1) - 1.0;
    (r1 * k, (1.0 - r1) * k)
}

/// Normalized chord `c_hat(r_hat)` (-), `∫_0^1 c_hat = 1`, of the beta
/// distribution with exponents `(p, q)`.
pub fn beta_chord(r_hat: f64, p: f64, q: f64) -> f64 {
    // With exp and log only: libm's pow and lgamma would add about 7 kB to
    // a firmware that builds its span at start-up.
    let ln_beta_function = ln_gamma(p) + ln_gamma(q) - ln_gamma(p + q);
    libm::exp((p - 1.0) * libm::log(r_hat) + (q - 1.0) * libm::log(1.0 - r_hat) - ln_beta_function)
}

/// `ln Gamma(x)` for `x > 0` (NaN otherwise), within 1e-14 of `max(1, |ln Gamma|)`:
/// shifted up to `z >= 10` by `Gamma(x) = Gamma(x + n) / (x (x+1) ...
/// (x+n-1))`, then Stirling's series to the `z^-11` term (Abramowitz &
/// Stegun 6.1.40; the first omitted term is below 7e-16 at `z = 10`).
pub fn ln_gamma(x: f64) -> f64 {
    if !(x > 0.0) || !x.is_finite() {
        return f64::NAN;
    }
    let mut z = x;
    let mut product = 1.0;
    while z < 10.0 {
        product *= z;
        z += 1.0;
    }
    let inverse = 1.0 / z;
    let inverse_sq = inverse * inverse;
    // Bernoulli terms B_2k / (2k (2k - 1) z^(2k-1)), k = 1..6.
    let series = inverse
        * (1.0 / 12.0
            + inverse_sq
                * (-1.0 / 360.0
                    + inverse_sq
                        * (1.0 / 1260.0
                            + inverse_sq
                                * (-1.0 / 1680.0
                                    + inverse_sq
                                        * (1.0 / 1188.0 + inverse_sq * (-691.0 / 360_360.0))))));
    let half_ln_two_pi = 0.918_938_533_204_672_8;
    (z - 0.5) * libm::log(z) - z + half_ln_two_pi + series - libm::log(product)
}

impl<T: Real> Span<T> {
    /// Builds the stations for `model` (already validated parameters).
    pub fn new(morphology: &Morphology<T>, model: SpanModel) -> Option<Self> {
        Self::build::<true>(morphology, model)
    }

    /// [`Self::new`] from the rules computed at compile time only
    /// ([`crate::quadrature::TABULATED`]): `None` for a Gauss-Jacobi rule
    /// not tabulated and for [`SpanRule::GaussLegendre`] (whose chord weights
    /// need `exp` and `ln Gamma` at run time). The same stations as
    /// [`Self::new`] where both succeed.
    pub fn new_tabulated(morphology: &Morphology<T>, model: SpanModel) -> Option<Self> {
        Self::build::<false>(morphology, model)
    }

    // Not inlined: its quadrature rule need not share the caller's frame.
    #[inline(never)]
    fn build<const COMPUTE: bool>(morphology: &Morphology<T>, model: SpanModel) -> Option<Self> {
        let length = morphology.wing_length_m.to_f64();
        let area = morphology.wing_area_m2.to_f64();
        let (r1, r2) = (morphology.r1.to_f64(), morphology.r2.to_f64());
        let mut stations = Vec::new();
        match model {
            SpanModel::Lumped => {
                stations
                    .push(Station {
                        radius_m: T::of(r2 * length),
                        area_m2: T::of(area),
                    })
                    .ok()?;
            }
            SpanModel::BladeElement { stations: n, rule } => {
                // On x in [-1, 1], r_hat = (x + 1)/2: the weight r^(p-1) (1-r)^(q-1)
                // is the Jacobi weight (1-x)^(q-1) (1+x)^(p-1).
                let n = usize::from(n);
                let mut push = |x: f64, share: f64| {
                    stations
                        .push(Station {
                            radius_m: T::of(0.5 * (x + 1.0) * length),
                            area_m2: T::of(share * area),
                        })
                        .ok()
                };
                // Each rule straight from where it is kept: a copy of a
                // table into a GaussRule would be half a kilobyte of stack.
                // The tabulated rule is found by (r1, r2) itself: no f64
                // division for the exponents.
                match rule {
                    SpanRule::GaussJacobi if !COMPUTE => {
                        for (x, weight) in TabulatedRule::find_span(n, r1, r2)?.iter() {
                            push(x, weight)?;
                        }
                    }
                    SpanRule::GaussJacobi => {
                        let (p, q) = beta_chord_exponents(r1, r2);
                        for (x, weight) in GaussRule::jacobi(n, q - 1.0, p - 1.0)?.iter() {
                            push(x, weight)?;
                        }
                    }
                    SpanRule::GaussLegendre if COMPUTE => {
                        let (p, q) = beta_chord_exponents(r1, r2);
                        for (x, weight) in GaussRule::legendre(n)?.iter() {
                            push(x, weight * beta_chord(0.5 * (x + 1.0), p, q))?;
                        }
                    }
                    SpanRule::GaussLegendre => return None,
                }
            }
        }
        Some(Span { stations })
    }

    /// The stations, hinge to tip.
    pub fn stations(&self) -> &[Station<T>] {
        &self.stations
    }

    /// Stations taken from an earlier [`Span::stations`] (`None` when more
    /// than [`crate::params::MAX_SPAN_STATIONS`]).
    pub(crate) fn from_stations(stations: &[Station<T>]) -> Option<Self> {
        Vec::from_slice(stations)
            .ok()
            .map(|stations| Span { stations })
    }
}

/// Velocity of the CG relative to the air, and pitch rate, in S.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AirRelativeMotion<T> {
    /// Forward airspeed component `u - u_wind` (m/s).
    pub u_m_s: T,
    /// Downward airspeed component `w - w_wind` (m/s).
    pub w_m_s: T,
    /// Pitch rate `q` (rad/s).
    pub q_rad_s: T,
}

/// Geometry shared by every station at one phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WingGeometry<T> {
    /// Hinge position `(x_h, z_h)` in S (m).
    pub hinge_m: (T, T),
    /// Stroke-plane orientation.
    pub plane: StrokePlane<T>,
    /// Air density `rho` (kg/m^3).
    pub air_density_kg_m3: T,
}

/// Chordwise velocity of the element at radius `r`, in the chord frame:
/// `along(r) = along_0 + r along_r` on the chord, `across(r) = across_0 +
/// r across_r` normal to it (toward the wing's upper surface, `n` at mid
/// downstroke).
///
/// With `x_e = x_h + r sin(phi) cos b`, `z_e = z_h + r sin(phi) sin b`, the
/// stroke-plane components of the element velocity are linear in `r`:
/// `v_t = cos(phi) [(u + q z_h) cos b + (w - q x_h) sin b] + r dphi/dt` and
/// `v_n = (u + q z_h) sin b - (w - q x_h) cos b + r q sin(phi)` (the `q` terms
/// of `v_t` cancel); the chord frame rotates them by `eta`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChordwiseVelocity<T> {
    along_0: T,
    along_r: T,
    across_0: T,
    across_r: T,
}

impl<T: Real> ChordwiseVelocity<T> {
    /// The velocity field of one wing at one phase.
    #[inline(always)]
    pub fn new(
        geometry: &WingGeometry<T>,
        wing: &WingState<T>,
        motion: &AirRelativeMotion<T>,
    ) -> Self {
        let (sin_b, cos_b) = (geometry.plane.sin, geometry.plane.cos);
        let (x_h, z_h) = geometry.hinge_m;
        let hinge_u = motion.u_m_s + motion.q_rad_s * z_h;
        let hinge_w = motion.w_m_s - motion.q_rad_s * x_h;
        let tangential_0 = wing.cos_stroke * (hinge_u * cos_b + hinge_w * sin_b);
        let normal_0 = hinge_u * sin_b - hinge_w * cos_b;
        let tangential_r = wing.stroke_rate_rad_s;
        let normal_r = motion.q_rad_s * wing.sin_stroke;
        let (s, c) = (wing.sin_pitch, wing.cos_pitch);
        ChordwiseVelocity {
            along_0: tangential_0 * c + normal_0 * s,
            along_r: tangential_r * c + normal_r * s,
            across_0: tangential_0 * s - normal_0 * c,
            across_r: tangential_r * s - normal_r * c,
        }
    }

    /// `(along, across)` (m/s) at radius `r` (m).
    #[inline(always)]
    pub fn at(&self, radius_m: T) -> (T, T) {
        (
            self.along_0 + radius_m * self.along_r,
            self.across_0 + radius_m * self.across_r,
        )
    }
}

/// Angle of attack (rad) of the element at `radius_m`, or `None` where the
/// element does not move through the air.
pub fn angle_of_attack<T: Real>(
    geometry: &WingGeometry<T>,
    wing: &WingState<T>,
    motion: &AirRelativeMotion<T>,
    radius_m: T,
) -> Option<T> {
    let (along, across) = ChordwiseVelocity::new(geometry, wing, motion).at(radius_m);
    if along == T::zero() && across == T::zero() {
        return None;
    }
    Some(crate::fastmath::atan2_upper(
        nalgebra::ComplexField::abs(across),
        along,
    ))
}

/// Chord-frame force components `(F_c, F_p)` of stations with chordwise
/// velocity `(along, across)` and area `area_m2`, divided by `1/2 rho`
/// (N per (kg/m^3)), over [`Lane`]s: an element at rest carries no force, one
/// with `v` along the chord no lift.
#[inline(always)]
fn station_force<L: Lane>(along: L, across: L, area_m2: L) -> (L, L) {
    match <L::Scalar as crate::fastmath::Kernels>::FORCE_TABLE {
        Some(table) => station_force_tabulated(along, across, area_m2, table),
        None => station_force_exact(along, across, area_m2),
    }
}

/// [`station_force`] with the angle of attack by `atan2` and the exact fits.
#[inline(always)]
fn station_force_exact<L: Lane>(along: L, across: L, area_m2: L) -> (L, L) {
    let zero = L::splat(L::Scalar::of(0.0));
    let speed_sq = along * along + across * across;
    let across_abs = across.magnitude();
    let alpha = crate::lanes::atan2_upper(across_abs, along);
    // |v|^2 C_L and |v|^2 C_D; the force |v| C (...) is their product with
    // 1/|v|, which is needed only here at the end (its latency overlaps).
    let (lift, drag) = scaled_force_coefficients(along, across_abs, speed_sq, alpha);
    let signed_lift = L::select(
        across.greater(zero),
        lift,
        L::select(across.less(zero), -lift, zero),
    );
    let scale = L::select(speed_sq.greater(zero), area_m2 * speed_sq.rsqrt(), zero);
    (
        scale * (signed_lift * across - drag * along),
        scale * (signed_lift * along + drag * across),
    )
}

/// [`station_force`] interpolated in `table` (see
/// [`ForceTable`](crate::fastmath::ForceTable)): with `s = |along| +
/// |across|` and `q = |across| / s`, `(F_c, F_p) = A s^2 (H_c(q), sign(across)
/// H_p(q))`; one division, no square root, and one table row of two cubics.
#[inline(always)]
fn station_force_tabulated<L: Lane>(
    along: L,
    across: L,
    area_m2: L,
    table: &crate::fastmath::ForceTable<L::Scalar>,
) -> (L, L) {
    let zero = L::splat(L::Scalar::of(0.0));
    let across_abs = across.magnitude();
    let sum = along.magnitude() + across_abs;
    // At rest q = 0 (finite) and the force A s^2 H is zero.
    let pseudo_angle = across_abs / (sum + L::splat(table.denominator_floor_m_s));
    // The sign bit of `along` picks the half alpha > pi/2.
    let (x, [c0, c1, c2, c3, p0, p1, p2, p3]) = L::table_row(
        pseudo_angle * L::splat(table.position_scale),
        along,
        &table.segments,
    );
    let chord = c0 + x * (c1 + x * (c2 + x * c3));
    let normal = p0 + x * (p1 + x * (p2 + x * p3));
    let dynamic = area_m2 * sum * sum;
    // The sign of `across` on the factor, not on the product: measured 40
    // instructions fewer per time-resolved step on the Cortex-M4F.
    let dynamic_signed = L::select(
        across.greater(zero),
        dynamic,
        L::select(across.less(zero), -dynamic, zero),
    );
    (dynamic * chord, dynamic_signed * normal)
}

/// The per-phase sums over stations `(Σ F_c, Σ F_p, Σ r F_c, Σ r F_p)`
/// (divided by `1/2 rho`), in station order. On x86-64, `f64` evaluates the
/// stations in SSE2 pairs and `f32` in SSE quadruples, a last partial group
/// padded with lanes that are dropped (bit-identical to one at a time);
/// elsewhere (the Cortex-M) one at a time.
pub trait ElementLoop: Sized {
    /// The sums for `velocity` over `stations`.
    fn station_sums(velocity: &ChordwiseVelocity<Self>, stations: &[Station<Self>]) -> [Self; 4];
}

#[inline(always)]
fn accumulate<T: Real>(sums: &mut [T; 4], radius_m: T, (c, p): (T, T)) {
    let [chord, normal, chord_r, normal_r] = sums;
    *chord += c;
    *normal += p;
    *chord_r += radius_m * c;
    *normal_r += radius_m * p;
}

/// Adds the stations' forces to `sums` one at a time, in order.
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
fn accumulate_stations<T: Real>(
    sums: &mut [T; 4],
    velocity: &ChordwiseVelocity<T>,
    stations: &[Station<T>],
) {
    for station in stations {
        let (along, across) = velocity.at(station.radius_m);
        accumulate(
            sums,
            station.radius_m,
            station_force(along, across, station.area_m2),
        );
    }
}

/// The sums computed one station at a time (the Cortex-M path, and the
/// reference the grouped paths are tested against).
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
fn station_sums_one_by_one<T: Real>(
    velocity: &ChordwiseVelocity<T>,
    stations: &[Station<T>],
) -> [T; 4] {
    let mut sums = [T::zero(); 4];
    accumulate_stations(&mut sums, velocity, stations);
    sums
}

impl ElementLoop for f32 {
    #[cfg(not(target_arch = "x86_64"))]
    #[inline(always)]
    fn station_sums(velocity: &ChordwiseVelocity<f32>, stations: &[Station<f32>]) -> [f32; 4] {
        station_sums_one_by_one(velocity, stations)
    }

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn station_sums(velocity: &ChordwiseVelocity<f32>, stations: &[Station<f32>]) -> [f32; 4] {
        use crate::lanes::F32Quad;
        let mut sums = [0.0f32; 4];
        let mut quads = stations.chunks_exact(4);
        for quad in &mut quads {
            if let [s0, s1, s2, s3] = quad {
                let group = [s0, s1, s2, s3];
                let velocities = group.map(|s| velocity.at(s.radius_m));
                let (c, p) = station_force(
                    F32Quad::new(velocities.map(|(a, _)| a)),
                    F32Quad::new(velocities.map(|(_, c)| c)),
                    F32Quad::new(group.map(|s| s.area_m2)),
                );
                for ((station, c), p) in group.iter().zip(c.get()).zip(p.get()) {
                    accumulate(&mut sums, station.radius_m, (c, p));
                }
            }
        }
        // The last one to three stations in one more quadruple, padded with
        // stations of no area at the hinge, whose lanes are dropped (the
        // scalar remainder would cost about three times as much per station).
        // Each lane is set from a register (a quadruple loaded from four
        // scalar stores in memory stalls store forwarding: measured 2.3 us
        // more per averaged f32 step at 3 stations than at 4).
        let hinge = Station {
            radius_m: 0.0,
            area_m2: 0.0,
        };
        let padded = match quads.remainder() {
            [] => None,
            [s0] => Some([*s0, hinge, hinge, hinge]),
            [s0, s1] => Some([*s0, *s1, hinge, hinge]),
            [s0, s1, s2, ..] => Some([*s0, *s1, *s2, hinge]),
        };
        if let Some(padded) = padded {
            let rest = quads.remainder();
            let velocities = padded.map(|s| velocity.at(s.radius_m));
            let (c, p) = station_force(
                F32Quad::new(velocities.map(|(a, _)| a)),
                F32Quad::new(velocities.map(|(_, c)| c)),
                F32Quad::new(padded.map(|s| s.area_m2)),
            );
            for ((station, c), p) in rest.iter().zip(c.get()).zip(p.get()) {
                accumulate(&mut sums, station.radius_m, (c, p));
            }
        }
        sums
    }
}

impl ElementLoop for f64 {
    #[cfg(not(target_arch = "x86_64"))]
    #[inline(always)]
    fn station_sums(velocity: &ChordwiseVelocity<f64>, stations: &[Station<f64>]) -> [f64; 4] {
        station_sums_one_by_one(velocity, stations)
    }

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn station_sums(velocity: &ChordwiseVelocity<f64>, stations: &[Station<f64>]) -> [f64; 4] {
        use crate::lanes::F64Pair;
        let mut sums = [0.0f64; 4];
        // Two pairs at a time: independent chains side by side.
        let mut quads = stations.chunks_exact(4);
        for quad in &mut quads {
            if let [s0, s1, s2, s3] = quad {
                let (a0, c0) = velocity.at(s0.radius_m);
                let (a1, c1) = velocity.at(s1.radius_m);
                let (a2, c2) = velocity.at(s2.radius_m);
                let (a3, c3) = velocity.at(s3.radius_m);
                let (ca, pa) = station_force(
                    F64Pair::new(a0, a1),
                    F64Pair::new(c0, c1),
                    F64Pair::new(s0.area_m2, s1.area_m2),
                );
                let (cb, pb) = station_force(
                    F64Pair::new(a2, a3),
                    F64Pair::new(c2, c3),
                    F64Pair::new(s2.area_m2, s3.area_m2),
                );
                let ((ca0, ca1), (pa0, pa1)) = (ca.get(), pa.get());
                let ((cb0, cb1), (pb0, pb1)) = (cb.get(), pb.get());
                accumulate(&mut sums, s0.radius_m, (ca0, pa0));
                accumulate(&mut sums, s1.radius_m, (ca1, pa1));
                accumulate(&mut sums, s2.radius_m, (cb0, pb0));
                accumulate(&mut sums, s3.radius_m, (cb1, pb1));
            }
        }
        let mut pairs = quads.remainder().chunks_exact(2);
        for pair in &mut pairs {
            if let [first, second] = pair {
                let (a0, c0) = velocity.at(first.radius_m);
                let (a1, c1) = velocity.at(second.radius_m);
                let (c, p) = station_force(
                    F64Pair::new(a0, a1),
                    F64Pair::new(c0, c1),
                    F64Pair::new(first.area_m2, second.area_m2),
                );
                let ((c_first, c_second), (p_first, p_second)) = (c.get(), p.get());
                accumulate(&mut sums, first.radius_m, (c_first, p_first));
                accumulate(&mut sums, second.radius_m, (c_second, p_second));
            }
        }
        // A last single station in a pair with a padding lane (dropped).
        if let [last] = pairs.remainder() {
            let (a0, c0) = velocity.at(last.radius_m);
            let (c, p) = station_force(
                F64Pair::new(a0, 0.0),
                F64Pair::new(c0, 0.0),
                F64Pair::new(last.area_m2, 0.0),
            );
            let ((c_last, _), (p_last, _)) = (c.get(), p.get());
            accumulate(&mut sums, last.radius_m, (c_last, p_last));
        }
        sums
    }
}

/// Force and moment of both wings at one wing phase (N, N m).
///
/// Per station, in the chord frame (`e_c` along the chord, `e_p` normal to
/// it, `v = along e_c - across e_p`): drag `-C_D |v| v` and lift
/// `C_L |v| sign(across) (across e_c + along e_p)`. The sums over stations
/// of these components, and of their first moments in `r`, are rotated once
/// into S: with `F_n` the stroke-plane-normal component, the moment about the
/// CG reduces to `M = z_h X - x_h Z + sin(phi) Σ r F_n`.
#[inline]
pub fn wing_forces<T: Real>(
    span: &Span<T>,
    geometry: &WingGeometry<T>,
    wing: &WingState<T>,
    motion: &AirRelativeMotion<T>,
) -> Forces<T> {
    let velocity = ChordwiseVelocity::new(geometry, wing, motion);
    let [chord, normal, chord_r, normal_r] = T::station_sums(&velocity, span.stations());
    let (s_eta, c_eta) = (wing.sin_pitch, wing.cos_pitch);
    let (sin_b, cos_b) = (geometry.plane.sin, geometry.plane.cos);
    // Chord frame to (t, n): e_c = (cos eta, sin eta), e_p = (-sin eta, cos eta).
    let force_t = chord * c_eta - normal * s_eta;
    let force_n = chord * s_eta + normal * c_eta;
    let moment_n = chord_r * s_eta + normal_r * c_eta;
    // (t, n) to S: e_t -> cos(phi) (cos b, sin b), n -> (sin b, -cos b).
    let force_x = force_t * wing.cos_stroke * cos_b + force_n * sin_b;
    let force_z = force_t * wing.cos_stroke * sin_b - force_n * cos_b;
    let (x_h, z_h) = geometry.hinge_m;
    let moment = z_h * force_x - x_h * force_z + wing.sin_stroke * moment_n;
    // 1/2 rho, times two wings.
    let k = geometry.air_density_kg_m3;
    Forces {
        x_n: k * force_x,
        z_n: k * force_z,
        m_n_m: k * moment,
    }
}

/// What one phase node of a stroke average needs from the wing kinematics
/// for a whole step (the controls are held over it): the stroke angle's
/// sine and cosine for the element velocities, and both times the node's
/// quadrature weight `w` for the node's share of the sums
/// `Σ w cos(phi) F_t`, `Σ w F_n` and `Σ w sin(phi) Σ r F_n` (the stroke
/// plane's rotation into S is applied once to those sums, not per node).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeFrame<T> {
    /// `sin(phi)`.
    pub sin_stroke: T,
    /// `cos(phi)`.
    pub cos_stroke: T,
    /// `w sin(phi)`.
    weighted_sin_stroke: T,
    /// `w cos(phi)`.
    weighted_cos_stroke: T,
}

impl<T: Real> NodeFrame<T> {
    /// The frame of a node with quadrature weight `weight` (-) and stroke
    /// angle `(sin phi, cos phi)`.
    #[inline(always)]
    pub fn new(weight: T, sin_cos_stroke: (T, T)) -> Self {
        let (sin_stroke, cos_stroke) = sin_cos_stroke;
        NodeFrame {
            sin_stroke,
            cos_stroke,
            weighted_sin_stroke: weight * sin_stroke,
            weighted_cos_stroke: weight * cos_stroke,
        }
    }
}

/// Four values of one phase node passed to and from the outlined element
/// loop in FPU registers: `#[repr(C)]` makes it a homogeneous
/// floating-point aggregate, which the hard-float ARM calling convention
/// passes and returns in `s0..s3` (or `d0..d3`) instead of through memory.
#[repr(C)]
#[derive(Clone, Copy)]
struct NodeQuad<T> {
    first: T,
    second: T,
    third: T,
    fourth: T,
}

/// [`ElementLoop::station_sums`] for one node's chordwise velocity
/// `[along_0, along_r, across_0, across_r]`, returning `(Σ F_c, Σ F_p,
/// Σ r F_c, Σ r F_p)`, as a function of its own: the element kernel then
/// has every FPU register to itself instead of sharing them with the loop
/// over phase nodes (inlined, the Cortex-M4F spills: measured 25-40 % more
/// instructions per averaged step). On 32-bit ARM `extern "C"`, for the
/// register passing of [`NodeQuad`] (only Rust calls it).
#[cfg(target_arch = "arm")]
#[allow(improper_ctypes_definitions)]
#[inline(never)]
extern "C" fn station_sums_outlined<T: Real>(
    velocity: NodeQuad<T>,
    stations: &[Station<T>],
) -> NodeQuad<T> {
    let [first, second, third, fourth] = T::station_sums(&velocity.into(), stations);
    NodeQuad {
        first,
        second,
        third,
        fourth,
    }
}

/// Elsewhere by reference and by return slot (on x86-64 the register
/// passing measured slower: four `f64` go through memory either way, and
/// four `f32` would be split into pairs).
#[cfg(not(target_arch = "arm"))]
#[inline(never)]
fn station_sums_by_reference<T: Real>(
    velocity: &ChordwiseVelocity<T>,
    stations: &[Station<T>],
) -> [T; 4] {
    T::station_sums(velocity, stations)
}

/// The station sums of one node through the outlined kernel.
#[inline(always)]
fn station_sums_outlined_at<T: Real>(velocity: NodeQuad<T>, stations: &[Station<T>]) -> [T; 4] {
    #[cfg(target_arch = "arm")]
    {
        let sums = station_sums_outlined(velocity, stations);
        [sums.first, sums.second, sums.third, sums.fourth]
    }
    #[cfg(not(target_arch = "arm"))]
    {
        station_sums_by_reference(&velocity.into(), stations)
    }
}

impl<T> From<NodeQuad<T>> for ChordwiseVelocity<T> {
    #[inline(always)]
    fn from(velocity: NodeQuad<T>) -> Self {
        ChordwiseVelocity {
            along_0: velocity.first,
            along_r: velocity.second,
            across_0: velocity.third,
            across_r: velocity.fourth,
        }
    }
}

/// The stroke-averaged force and moment of both wings (N, N m): the
/// weighted sum of [`wing_forces`] over the phase nodes `nodes` (kinematics
/// and weight) with their `frames` for this step, in one loop. The moment arm of the hinge is applied once to the sums
/// (`M = z_h X - x_h Z + Σ w sin(phi) Σ r F_n`), and `1/2 rho` twice (two
/// wings) at the end.
#[inline]
pub fn averaged_wing_forces<T: Real>(
    span: &Span<T>,
    geometry: &WingGeometry<T>,
    stroke: &StrokeKinematics<T>,
    nodes: &[(PhaseKinematics<T>, T)],
    frames: &[NodeFrame<T>],
    motion: &AirRelativeMotion<T>,
) -> Forces<T> {
    let (sin_b, cos_b) = (geometry.plane.sin, geometry.plane.cos);
    let (x_h, z_h) = geometry.hinge_m;
    let hinge_u = motion.u_m_s + motion.q_rad_s * z_h;
    let hinge_w = motion.w_m_s - motion.q_rad_s * x_h;
    // As ChordwiseVelocity::new, with the node-independent parts hoisted.
    let in_plane = hinge_u * cos_b + hinge_w * sin_b;
    let normal_0 = hinge_u * sin_b - hinge_w * cos_b;
    // Per node, the chord-frame sums in (t, n) (as in wing_forces), weighted;
    // the stroke plane's rotation into S is the same for every node.
    let (mut tangential, mut normal_sum, mut moment_r) = (T::zero(), T::zero(), T::zero());
    for ((phase, weight), frame) in nodes.iter().zip(frames) {
        let tangential_0 = frame.cos_stroke * in_plane;
        let tangential_r = stroke.rate_amplitude_rad_s * phase.sin_phase;
        let normal_r = motion.q_rad_s * frame.sin_stroke;
        let (s, c) = (phase.sin_pitch, phase.cos_pitch);
        let velocity = NodeQuad {
            first: tangential_0 * c + normal_0 * s,
            second: tangential_r * c + normal_r * s,
            third: tangential_0 * s - normal_0 * c,
            fourth: tangential_r * s - normal_r * c,
        };
        let [chord, normal, chord_r, normal_r] =
            station_sums_outlined_at(velocity, span.stations());
        // e_c = (cos eta, sin eta) and e_p = (-sin eta, cos eta) in (t, n).
        tangential += frame.weighted_cos_stroke * (chord * c - normal * s);
        normal_sum += *weight * (chord * s + normal * c);
        moment_r += frame.weighted_sin_stroke * (chord_r * s + normal_r * c);
    }
    // (t, n) to S: e_t -> cos(phi) (cos b, sin b), n -> (sin b, -cos b).
    let force_x = tangential * cos_b + normal_sum * sin_b;
    let force_z = tangential * sin_b - normal_sum * cos_b;
    let k = geometry.air_density_kg_m3;
    Forces {
        x_n: k * force_x,
        z_n: k * force_z,
        m_n_m: k * (z_h * force_x - x_h * force_z + moment_r),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{wing_state, Controls, PitchWave, StrokePlane};
    extern crate std;
    use crate::params::{Params, SpanRule};

    /// docs/model.md §3 written out directly with 3-D vectors and libm, station by
    /// station: the reference the fast chord-frame form is checked against.
    fn reference_forces(
        span: &Span<f64>,
        geometry: &WingGeometry<f64>,
        wing: &WingState<f64>,
        motion: &AirRelativeMotion<f64>,
    ) -> Forces<f64> {
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let scale = |a: [f64; 3], k: f64| [a[0] * k, a[1] * k, a[2] * k];
        let add = |a: [f64; 3], b: [f64; 3]| [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        let (sb, cb) = (geometry.plane.sin, geometry.plane.cos);
        let x_p = [cb, 0.0, sb];
        let y_p = [0.0, 1.0, 0.0];
        let n = [sb, 0.0, -cb];
        let (sp, cp) = (wing.stroke_angle_rad.sin(), wing.stroke_angle_rad.cos());
        let e_s = add(scale(x_p, sp), scale(y_p, cp));
        let e_t = add(scale(x_p, cp), scale(y_p, -sp));
        let e_c = add(
            scale(e_t, wing.pitch_rad.cos()),
            scale(n, wing.pitch_rad.sin()),
        );
        let mut total = [0.0; 3];
        let mut moment = 0.0;
        for st in span.stations() {
            let r_e = add(
                [geometry.hinge_m.0, 0.0, geometry.hinge_m.1],
                scale(e_s, st.radius_m),
            );
            let omega_cross = [motion.q_rad_s * r_e[2], 0.0, -motion.q_rad_s * r_e[0]];
            let v_e = add(
                add([motion.u_m_s, 0.0, motion.w_m_s], omega_cross),
                scale(e_t, st.radius_m * wing.stroke_rate_rad_s),
            );
            let v_p = add(v_e, scale(e_s, -dot(v_e, e_s)));
            let speed = dot(v_p, v_p).sqrt();
            if speed == 0.0 {
                continue;
            }
            let v_hat = scale(v_p, 1.0 / speed);
            let alpha = dot(e_c, v_hat).clamp(-1.0, 1.0).acos();
            let deg = alpha.to_degrees();
            let cl = 0.225 + 1.58 * (2.13 * deg - 7.20).to_radians().sin();
            let cd = 1.92 - 1.55 * (2.04 * deg - 9.82).to_radians().cos();
            let lift_raw = add(e_c, scale(v_hat, -dot(e_c, v_hat)));
            let lift_norm = dot(lift_raw, lift_raw).sqrt();
            let e_l = if lift_norm > 1e-300 {
                scale(lift_raw, 1.0 / lift_norm)
            } else {
                [0.0; 3]
            };
            let q = 0.5 * geometry.air_density_kg_m3 * st.area_m2 * speed * speed;
            let df = add(scale(e_l, q * cl), scale(v_hat, -q * cd));
            total = add(total, df);
            moment += r_e[2] * df[0] - r_e[0] * df[2];
        }
        Forces {
            x_n: 2.0 * total[0],
            z_n: 2.0 * total[2],
            m_n_m: 2.0 * moment,
        }
    }

    #[test]
    fn chord_frame_forces_match_the_direct_vector_form() {
        let p = Params::<f64>::drosophila();
        let wave = PitchWave::new(&p.wing_pitch);
        let mut worst = 0.0f64;
        for (k, (beta, offset)) in [(0.0, 0.0), (0.3, -0.15), (-0.2, 0.4)]
            .into_iter()
            .enumerate()
        {
            let controls = Controls {
                stroke_plane_angle_rad: beta,
                stroke_offset_rad: offset,
                ..p.nominal_controls
            };
            let geometry = WingGeometry {
                hinge_m: p.morphology.hinge.position_m(),
                plane: StrokePlane::new(beta),
                air_density_kg_m3: p.environment.air_density_kg_m3,
            };
            for rule in [SpanRule::GaussJacobi, SpanRule::GaussLegendre] {
                let span = Span::new(
                    &p.morphology,
                    crate::params::SpanModel::BladeElement { stations: 8, rule },
                )
                .unwrap();
                for i in 0..97 {
                    let psi = 0.065 * i as f64 + 0.01 * k as f64;
                    let wing = wing_state(&controls, &wave, psi);
                    for motion in [
                        AirRelativeMotion {
                            u_m_s: 0.0,
                            w_m_s: 0.0,
                            q_rad_s: 0.0,
                        },
                        AirRelativeMotion {
                            u_m_s: 0.3,
                            w_m_s: -0.2,
                            q_rad_s: 40.0,
                        },
                        AirRelativeMotion {
                            u_m_s: -1.0,
                            w_m_s: 0.7,
                            q_rad_s: -200.0,
                        },
                    ] {
                        let fast = wing_forces(&span, &geometry, &wing, &motion);
                        let reference = reference_forces(&span, &geometry, &wing, &motion);
                        let weight = 9.81e-6;
                        worst = worst
                            .max((fast.x_n - reference.x_n).abs() / weight)
                            .max((fast.z_n - reference.z_n).abs() / weight)
                            .max((fast.m_n_m - reference.m_n_m).abs() / (weight * 2.41e-3));
                    }
                }
            }
        }
        assert!(worst < 1e-12, "largest scaled difference {worst:e}");
    }

    #[test]
    fn averaged_node_loop_matches_the_weighted_wing_forces() {
        // The one-loop average against the weighted sum of wing_forces:
        // the same physics with the rotations composed, so equal to rounding.
        let p = Params::<f64>::drosophila();
        let wave = PitchWave::new(&p.wing_pitch);
        let span = Span::new(&p.morphology, p.options.span).unwrap();
        let controls = Controls {
            stroke_plane_angle_rad: 0.2,
            stroke_offset_rad: -0.1,
            ..p.nominal_controls
        };
        let geometry = WingGeometry {
            hinge_m: p.morphology.hinge.position_m(),
            plane: StrokePlane::new(0.2),
            air_density_kg_m3: p.environment.air_density_kg_m3,
        };
        let stroke = StrokeKinematics::new(&controls);
        let nodes: std::vec::Vec<_> = (0..20)
            .map(|i| (PhaseKinematics::new(&wave, 0.3 * i as f64 + 0.05), 0.05))
            .collect();
        let frames: std::vec::Vec<_> = nodes
            .iter()
            .map(|(phase, weight)| NodeFrame::new(*weight, stroke.sin_cos(phase.cos_phase)))
            .collect();
        let motion = AirRelativeMotion {
            u_m_s: 0.3,
            w_m_s: -0.2,
            q_rad_s: 40.0,
        };
        let fast = averaged_wing_forces(&span, &geometry, &stroke, &nodes, &frames, &motion);
        let reference = nodes
            .iter()
            .fold(Forces::default(), |mean, (phase, weight)| {
                let wing = phase.wing_state(&stroke, stroke.sin_cos(phase.cos_phase));
                mean.add_scaled(&wing_forces(&span, &geometry, &wing, &motion), *weight)
            });
        let weight = 9.81e-6;
        assert!((fast.x_n - reference.x_n).abs() < 1e-14 * weight);
        assert!((fast.z_n - reference.z_n).abs() < 1e-14 * weight);
        assert!((fast.m_n_m - reference.m_n_m).abs() < 1e-14 * weight * 2.41e-3);
    }

    #[test]
    fn paired_stations_are_bit_identical_to_one_at_a_time() {
        let p = Params::<f64>::drosophila();
        let wave = PitchWave::new(&p.wing_pitch);
        let geometry = WingGeometry {
            hinge_m: p.morphology.hinge.position_m(),
            plane: StrokePlane::new(0.1),
            air_density_kg_m3: p.environment.air_density_kg_m3,
        };
        for stations in [1u8, 2, 3, 5, 7, 8, 13] {
            let span = Span::new(
                &p.morphology,
                crate::params::SpanModel::BladeElement {
                    stations,
                    rule: SpanRule::GaussJacobi,
                },
            )
            .unwrap();
            for i in 0..64 {
                let wing = wing_state(&p.nominal_controls, &wave, 0.1 * i as f64);
                let motion = AirRelativeMotion {
                    u_m_s: 0.3 * (i as f64 * 0.7).sin(),
                    w_m_s: -0.2 * (i as f64 * 1.3).cos(),
                    q_rad_s: 40.0 * (i as f64 * 0.3).sin(),
                };
                let velocity = ChordwiseVelocity::new(&geometry, &wing, &motion);
                let paired = f64::station_sums(&velocity, span.stations());
                let single = station_sums_one_by_one(&velocity, span.stations());
                for (a, b) in paired.iter().zip(single.iter()) {
                    assert_eq!(a.to_bits(), b.to_bits(), "{stations} stations, phase {i}");
                }
            }
        }
        // f32 in quadruples, likewise.
        let p32 = Params::<f32>::drosophila();
        let wave32 = PitchWave::new(&p32.wing_pitch);
        let geometry32 = WingGeometry {
            hinge_m: p32.morphology.hinge.position_m(),
            plane: StrokePlane::new(0.1f32),
            air_density_kg_m3: p32.environment.air_density_kg_m3,
        };
        for stations in [1u8, 2, 3, 4, 5, 6, 7, 8, 13] {
            let span = Span::new(
                &p32.morphology,
                crate::params::SpanModel::BladeElement {
                    stations,
                    rule: SpanRule::GaussJacobi,
                },
            )
            .unwrap();
            for i in 0..64 {
                let wing = wing_state(&p32.nominal_controls, &wave32, 0.1 * i as f32);
                let motion = AirRelativeMotion {
                    u_m_s: 0.3 * (i as f32 * 0.7).sin(),
                    w_m_s: -0.2 * (i as f32 * 1.3).cos(),
                    q_rad_s: 40.0 * (i as f32 * 0.3).sin(),
                };
                let velocity = ChordwiseVelocity::new(&geometry32, &wing, &motion);
                let grouped = f32::station_sums(&velocity, span.stations());
                let single = station_sums_one_by_one(&velocity, span.stations());
                for (a, b) in grouped.iter().zip(single.iter()) {
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "f32, {stations} stations, phase {i}"
                    );
                }
            }
        }
        // An element at rest carries nothing, paired or not.
        let still = ChordwiseVelocity {
            along_0: 0.0,
            along_r: 0.0,
            across_0: 0.0,
            across_r: 0.0,
        };
        let span = Span::new(
            &p.morphology,
            crate::params::SpanModel::BladeElement {
                stations: 4,
                rule: SpanRule::GaussJacobi,
            },
        )
        .unwrap();
        assert_eq!(f64::station_sums(&still, span.stations()), [0.0; 4]);
    }

    #[test]
    fn ln_gamma_matches_libm() {
        let mut worst = 0.0f64;
        for i in 1..4000 {
            let x = 0.005 * i as f64;
            let exact = libm::lgamma(x);
            worst = worst.max((ln_gamma(x) - exact).abs() / exact.abs().max(1.0));
        }
        assert!(worst < 1e-14, "largest error {worst:e}");
        assert!(ln_gamma(0.0).is_nan() && ln_gamma(-1.0).is_nan() && ln_gamma(f64::NAN).is_nan());
        // The chord still integrates to one (Gauss-Legendre, many points).
        let (p, q) = beta_chord_exponents(0.5, 0.55);
        let rule = GaussRule::legendre(32).unwrap();
        let total: f64 = rule
            .iter()
            .map(|(x, w)| w * beta_chord(0.5 * (x + 1.0), p, q))
            .sum();
        assert!((total - 1.0).abs() < 1e-3, "{total}");
    }

    #[test]
    fn coefficients_match_the_fits_in_degrees() {
        for i in 0..=180 {
            let deg = i as f64;
            let (cl, cd) = force_coefficients(deg.to_radians());
            let cl_ref = 0.225 + 1.58 * (2.13 * deg - 7.20).to_radians().sin();
            let cd_ref = 1.92 - 1.55 * (2.04 * deg - 9.82).to_radians().cos();
            assert!(
                (cl - cl_ref).abs() < 1e-14 && (cd - cd_ref).abs() < 1e-14,
                "{deg}"
            );
        }
    }

    /// The exact `(G_c, G_p)` of docs/model.md §3 at `alpha` (rad), with the
    /// fits in degrees: the chord-frame force per `A |v|^2` for `across > 0`.
    fn exact_scaled_forces(alpha: f64) -> (f64, f64) {
        let deg = alpha.to_degrees();
        let cl = 0.225 + 1.58 * (2.13 * deg - 7.20).to_radians().sin();
        let cd = 1.92 - 1.55 * (2.04 * deg - 9.82).to_radians().cos();
        (
            cl * alpha.sin() - cd * alpha.cos(),
            cl * alpha.cos() + cd * alpha.sin(),
        )
    }

    /// Angles of attack over `[0, pi]`: a dense grid, and the ends, the
    /// seam at `pi/2` and their neighbourhoods.
    fn test_angles() -> impl Iterator<Item = f64> {
        let pi = core::f64::consts::PI;
        let special = [0.0, pi / 2.0, pi].into_iter().flat_map(move |centre| {
            [-1e-3, -1e-5, -1e-7, 0.0, 1e-7, 1e-5, 1e-3]
                .into_iter()
                .map(move |offset| (centre + offset).clamp(0.0, pi))
        });
        (0..=40_000)
            .map(move |i| pi * i as f64 / 40_000.0)
            .chain(special)
    }

    #[test]
    fn force_table_interpolates_the_exact_forces() {
        // The generated table evaluated in f64: the interpolation error
        // alone, as F / (A |v|^2) against the exact form (bound 8e-7;
        // measured 6.7e-7, where H's error of 3.6e-7 is divided by
        // q^2 + (1-q)^2 >= 1/2).
        let table = &crate::fastmath::FORCE_TABLE_F64;
        let mut worst = 0.0f64;
        for alpha in test_angles() {
            let (along, across) = (alpha.cos(), alpha.sin());
            let speed_sq = along * along + across * across;
            let (chord, normal) = station_force_tabulated(along, across, 1.0, table);
            let (g_c, g_p) = exact_scaled_forces(alpha);
            let normal_exact = if across > 0.0 { g_p } else { 0.0 };
            worst = worst
                .max((chord / speed_sq - g_c).abs())
                .max((normal / speed_sq - normal_exact).abs());
        }
        assert!(worst < 8e-7, "largest error {worst:e}");
        // Continuous with a continuous slope where segments meet, the seam
        // at pi/2 excepted (there the halves meet end to end).
        let half = crate::fastmath::FORCE_TABLE_SEGMENTS / 2;
        for (j, pair) in table.segments.windows(2).enumerate() {
            if j + 1 == half {
                continue;
            }
            if let [left, right] = pair {
                for component in [0, 4] {
                    let end: f64 = left[component..component + 4].iter().sum();
                    let end_slope =
                        left[component + 1] + 2.0 * left[component + 2] + 3.0 * left[component + 3];
                    assert!((end - right[component]).abs() < 1e-14, "segment {j}");
                    assert!(
                        (end_slope - right[component + 1]).abs() < 1e-12,
                        "segment {j}"
                    );
                }
            }
        }
    }

    #[test]
    fn f32_element_forces_stay_within_their_bound_of_the_exact_fits() {
        // The f32 kernel as it runs (table in f32, f32 arithmetic) against
        // the exact form at the angle of its own f32 inputs: F / (A |v|^2)
        // within 1.5e-6, over speeds from 1e-3 to 1e3 m/s and both signs of
        // `across` (F_p changes sign, F_c does not).
        let mut worst = 0.0f64;
        for speed in [1e-3, 0.37, 1.0, 2.9, 1e3] {
            for alpha in test_angles() {
                for sign in [1.0f64, -1.0] {
                    let along = (speed * alpha.cos()) as f32;
                    let across = (sign * speed * alpha.sin()) as f32;
                    let area = 0.37f32;
                    let (chord, normal) = station_force(along, across, area);
                    let (a, c) = (f64::from(along), f64::from(across));
                    let scale = f64::from(area) * (a * a + c * c);
                    let (g_c, g_p) = exact_scaled_forces(c.abs().atan2(a));
                    let normal_exact = if c == 0.0 { 0.0 } else { g_p * c.signum() };
                    worst = worst
                        .max((f64::from(chord) / scale - g_c).abs())
                        .max((f64::from(normal) / scale - normal_exact).abs());
                }
            }
        }
        assert!(worst < 1.5e-6, "largest error {worst:e}");
        assert!(uses_force_table::<f32>() && !uses_force_table::<f64>());
        // At rest: exactly no force, and finite.
        assert_eq!(station_force(0.0f32, 0.0, 1.0), (0.0, 0.0));
        assert_eq!(station_force(-0.0f32, -0.0, 1.0), (0.0, 0.0));
        // Along the chord: no lift; drag against the motion.
        let (chord, normal) = station_force(2.0f32, 0.0, 1.0);
        assert_eq!(normal, 0.0);
        assert!(
            (f64::from(chord) / 4.0 + (1.92 - 1.55 * (-9.82f64).to_radians().cos())).abs() < 1.5e-6
        );
        // Any input stays memory-safe and gives no finite garbage.
        for (along, across) in [
            (f32::NAN, 1.0),
            (1.0, f32::NAN),
            (f32::INFINITY, 1.0),
            (1.0, f32::INFINITY),
        ] {
            let (chord, normal) = station_force(along, across, 1.0);
            assert!(!chord.is_finite() || !normal.is_finite() || (chord, normal) == (0.0, 0.0));
        }
    }

    #[test]
    fn f32_coefficients_follow_the_fits_in_degrees() {
        // force_coefficients in f32 evaluates the exact form in f32.
        let mut worst = 0.0f64;
        for i in 0..=18_000 {
            let deg = 0.01 * i as f64;
            let cl_ref = 0.225 + 1.58 * (2.13 * deg - 7.20).to_radians().sin();
            let cd_ref = 1.92 - 1.55 * (2.04 * deg - 9.82).to_radians().cos();
            let (cl, cd) = force_coefficients(deg.to_radians() as f32);
            worst = worst
                .max((f64::from(cl) - cl_ref).abs())
                .max((f64::from(cd) - cd_ref).abs());
        }
        assert!(worst < 1.5e-6, "largest error {worst:e}");
    }

    #[test]
    fn fitted_f32_forces_follow_the_exact_f64_forces() {
        // The element forces of f32 (fitted coefficients) against f64
        // (exact), over phases and perturbed motions up to 1 m/s and
        // 200 rad/s: within 5e-6 of the weight (measured 3.3e-6: the
        // coefficient bound times |v|^2, a few times the hover speed's at
        // these motions, plus f32 rounding).
        let p64 = Params::<f64>::drosophila();
        let p32 = Params::<f32>::drosophila();
        let (wave64, wave32) = (
            PitchWave::new(&p64.wing_pitch),
            PitchWave::new(&p32.wing_pitch),
        );
        let model = crate::params::SpanModel::BladeElement {
            stations: 8,
            rule: SpanRule::GaussJacobi,
        };
        let span64 = Span::new(&p64.morphology, model).unwrap();
        let span32 = Span::new(&p32.morphology, model).unwrap();
        let geometry64 = WingGeometry {
            hinge_m: p64.morphology.hinge.position_m(),
            plane: StrokePlane::new(0.1),
            air_density_kg_m3: p64.environment.air_density_kg_m3,
        };
        let geometry32 = WingGeometry {
            hinge_m: p32.morphology.hinge.position_m(),
            plane: StrokePlane::new(0.1f32),
            air_density_kg_m3: p32.environment.air_density_kg_m3,
        };
        let mut worst = 0.0f64;
        for i in 0..200 {
            let psi = 0.0314 * i as f64;
            let wing64 = wing_state(&p64.nominal_controls, &wave64, psi);
            let wing32 = wing_state(&p32.nominal_controls, &wave32, psi as f32);
            for (u, w, q) in [(0.0, 0.0, 0.0), (0.3, -0.2, 40.0), (-1.0, 0.7, -200.0)] {
                let m64 = AirRelativeMotion {
                    u_m_s: u,
                    w_m_s: w,
                    q_rad_s: q,
                };
                let m32 = AirRelativeMotion {
                    u_m_s: u as f32,
                    w_m_s: w as f32,
                    q_rad_s: q as f32,
                };
                let a = wing_forces(&span64, &geometry64, &wing64, &m64);
                let b = wing_forces(&span32, &geometry32, &wing32, &m32);
                let weight = 9.81e-6;
                worst = worst
                    .max((f64::from(b.x_n) - a.x_n).abs() / weight)
                    .max((f64::from(b.z_n) - a.z_n).abs() / weight)
                    .max((f64::from(b.m_n_m) - a.m_n_m).abs() / (weight * 2.41e-3));
            }
        }
        assert!(worst < 5e-6, "largest scaled difference {worst:e}");
    }
}
