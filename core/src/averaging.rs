//! Stroke averaging over wing phase (docs/model.md §4).
//!
//! With the body state frozen over one wingbeat (the paper's timescale
//! separation), the mean force is `F_bar = (1/2pi) ∫_0^2pi F(psi) dpsi`.
//! The integrand has kinks at stroke reversal (`psi = 0, pi`, where the
//! element velocity reverses), so the default rule is Gauss-Legendre on each
//! half-stroke: it converges fast between the kinks, whereas the uniform rule
//! only converges algebraically across them. Tested errors against the
//! 4096-point uniform reference, scaled by `m g` (force) and `m g R` (moment):
//! [`PhaseRule::ANALYSIS`](crate::params::PhaseRule::ANALYSIS) below 1e-6 and
//! [`PhaseRule::FIRMWARE`](crate::params::PhaseRule::FIRMWARE) below 1e-4, in
//! hover and in perturbed states.

use crate::kinematics::{PhaseKinematics, PitchWave};
use crate::params::{PhaseRule, MAX_PHASE_POINTS_PER_HALF};
use crate::quadrature::{GaussRule, TabulatedRule};
use crate::real::Real;
use heapless::Vec;

/// Phase nodes `(psi (rad), weight)` of a rule, weights summing to 1.
#[derive(Clone, Debug, PartialEq)]
pub enum PhaseNodes<T> {
    /// Stored Gauss nodes over both half-strokes.
    Stored(Vec<(T, T), { 2 * MAX_PHASE_POINTS_PER_HALF }>),
    /// `n` uniform nodes `psi_k = 2 pi k / n`, generated on the fly.
    Uniform(u16),
}

impl<T: Real> PhaseNodes<T> {
    /// The nodes of `rule` (already validated).
    pub fn new(rule: PhaseRule) -> Option<Self> {
        Self::build::<true>(rule)
    }

    /// [`Self::new`] from the rules computed at compile time only
    /// ([`crate::quadrature::TABULATED`]): `None` for a Gauss rule not
    /// tabulated. The same nodes as [`Self::new`] where both succeed.
    pub fn new_tabulated(rule: PhaseRule) -> Option<Self> {
        Self::build::<false>(rule)
    }

    // Not inlined: its quadrature rule need not share the caller's frame.
    #[inline(never)]
    fn build<const COMPUTE: bool>(rule: PhaseRule) -> Option<Self> {
        match rule {
            PhaseRule::Uniform { points } => (points > 0).then_some(PhaseNodes::Uniform(points)),
            PhaseRule::HalfStrokeGauss { points_per_half } => {
                let n = usize::from(points_per_half);
                // The table read where it is kept (a GaussRule copy would be
                // half a kilobyte of stack).
                if COMPUTE {
                    both_half_strokes(GaussRule::legendre(n)?.iter())
                } else {
                    both_half_strokes(TabulatedRule::find(n, 0.0, 0.0)?.iter())
                }
            }
        }
    }

    /// Number of phase points.
    pub fn len(&self) -> usize {
        match self {
            PhaseNodes::Stored(nodes) => nodes.len(),
            PhaseNodes::Uniform(n) => usize::from(*n),
        }
    }

    /// Whether there are no nodes (never, for a constructed rule).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Calls `visit(psi, weight)` for every node.
    #[inline]
    pub fn for_each(&self, mut visit: impl FnMut(T, T)) {
        match self {
            PhaseNodes::Stored(nodes) => nodes.iter().for_each(|&(psi, w)| visit(psi, w)),
            PhaseNodes::Uniform(n) => {
                let count = T::of(f64::from(*n));
                let weight = T::one() / count;
                for k in 0..*n {
                    visit(T::two_pi() * T::of(f64::from(k)) / count, weight);
                }
            }
        }
    }
}

/// The nodes of a Gauss-Legendre rule `rule` on `[-1, 1]` mapped onto each
/// half-stroke, the first half-stroke's first.
fn both_half_strokes<T: Real>(
    rule: impl Iterator<Item = (f64, f64)> + Clone,
) -> Option<PhaseNodes<T>> {
    let mut nodes = Vec::new();
    for half in [0.0, core::f64::consts::PI] {
        for (x, weight) in rule.clone() {
            let psi = half + 0.5 * core::f64::consts::PI * (x + 1.0);
            nodes.push((T::of(psi), T::of(0.5 * weight))).ok()?;
        }
    }
    Some(PhaseNodes::Stored(nodes))
}

/// The most phase nodes a [`PhaseTable`] holds: the analysis rule's 32
/// (every copy of a model carries the table, and a firmware's stack the
/// copies). Longer rules evaluate the kinematics as they go.
pub const MAX_TABLED_PHASES: usize = 32;

/// The control-independent wing kinematics and the weight of every phase
/// node, computed once at model construction (empty for rules longer than
/// [`MAX_TABLED_PHASES`], which evaluate as they go).
///
/// The rules' nodes come in mirrored pairs `psi` and `2 pi - psi` (the
/// Gauss rule on both half-strokes, and the uniform rule), whose stroke
/// angles `phi_off - Phi cos(psi)` are equal: the later node of a pair takes
/// `(sin psi, cos psi) = (-sin psi', cos psi')` from the earlier one `psi'`
/// (the same values to rounding: within 16 eps of its own, tested) and is
/// marked as its twin, so a step evaluates the stroke angle's sine and
/// cosine once per pair.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseTable<T> {
    entries: Vec<(PhaseKinematics<T>, T), MAX_TABLED_PHASES>,
    stroke_twins: Vec<u8, MAX_TABLED_PHASES>,
}

impl<T: Real> PhaseTable<T> {
    /// The table of `nodes` for the pitch waveform `wave`.
    pub fn new(nodes: &PhaseNodes<T>, wave: &PitchWave<T>) -> Self {
        let mut table: PhaseTable<T> = PhaseTable {
            entries: Vec::new(),
            stroke_twins: Vec::new(),
        };
        if nodes.len() <= MAX_TABLED_PHASES {
            // Nodes closer to a mirror image than this are the rule's pairs
            // (their phases rounded apart), not distinct nodes.
            let tolerance = T::of(16.0) * T::eps();
            nodes.for_each(|psi, weight| {
                let (sin_phase, cos_phase) = crate::fastmath::sin_cos(psi);
                let index = table.entries.len();
                let mirror = table.entries.iter().position(|(earlier, _)| {
                    nalgebra::ComplexField::abs(earlier.sin_phase + sin_phase) <= tolerance
                        && nalgebra::ComplexField::abs(earlier.cos_phase - cos_phase) <= tolerance
                });
                let (kinematics, twin) = match mirror.and_then(|j| Some((j, table.entries.get(j)?)))
                {
                    Some((j, (earlier, _))) => (
                        PhaseKinematics::from_sin_cos(wave, -earlier.sin_phase, earlier.cos_phase),
                        j,
                    ),
                    None => (
                        PhaseKinematics::from_sin_cos(wave, sin_phase, cos_phase),
                        index,
                    ),
                };
                // Cannot fail: the length was checked, and indices are
                // below MAX_TABLED_PHASES.
                let _ = table.entries.push((kinematics, weight));
                let _ = table
                    .stroke_twins
                    .push(u8::try_from(twin).unwrap_or(u8::MAX));
            });
        }
        table
    }

    /// `(kinematics, weight)` per node in rule order; empty if not tabled.
    #[inline]
    pub fn entries(&self) -> &[(PhaseKinematics<T>, T)] {
        &self.entries
    }

    /// Per node, the index of the earlier node with the same stroke angle
    /// (the same `cos psi`, to the bit), or the node's own index.
    #[inline]
    pub fn stroke_twins(&self) -> &[u8] {
        &self.stroke_twins
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Params, PhaseRule};
    extern crate std;

    fn twins_and_their_accuracy<T: Real>(rule: PhaseRule) -> (usize, f64) {
        let wave = PitchWave::new(&Params::<T>::drosophila().wing_pitch);
        let nodes = PhaseNodes::<T>::new(rule).unwrap();
        let table = PhaseTable::new(&nodes, &wave);
        let mut psis = std::vec::Vec::new();
        nodes.for_each(|psi, _| psis.push(psi));
        let mut twins = 0;
        let mut worst = 0.0f64;
        for (k, (&twin, (kinematics, _))) in
            table.stroke_twins().iter().zip(table.entries()).enumerate()
        {
            let twin = usize::from(twin);
            assert!(twin <= k);
            if twin < k {
                twins += 1;
                let earlier = &table.entries()[twin].0;
                assert_eq!(
                    kinematics.cos_phase.to_f64().to_bits(),
                    earlier.cos_phase.to_f64().to_bits()
                );
            }
            // Against the node's own kinematics, in units of eps (both
            // carry the fast sine's few units of error).
            let direct = PhaseKinematics::new(&wave, psis[k]);
            for (a, b) in [
                (kinematics.sin_phase, direct.sin_phase),
                (kinematics.cos_phase, direct.cos_phase),
                (kinematics.sin_pitch, direct.sin_pitch),
                (kinematics.cos_pitch, direct.cos_pitch),
            ] {
                worst = worst.max((a - b).to_f64().abs() / T::eps().to_f64());
            }
        }
        (twins, worst)
    }

    #[test]
    fn mirrored_nodes_share_their_stroke_angle_within_rounding() {
        for (rule, pairs) in [
            (PhaseRule::FIRMWARE, 10),
            (PhaseRule::ANALYSIS, 16),
            (PhaseRule::Uniform { points: 24 }, 11),
            (PhaseRule::Uniform { points: 7 }, 3),
        ] {
            let (twins, worst) = twins_and_their_accuracy::<f32>(rule);
            assert_eq!(twins, pairs, "f32 {rule:?}");
            assert!(worst <= 16.0, "f32 {rule:?}: {worst} eps");
            let (twins, worst) = twins_and_their_accuracy::<f64>(rule);
            assert_eq!(twins, pairs, "f64 {rule:?}");
            assert!(worst <= 16.0, "f64 {rule:?}: {worst} eps");
        }
    }
}
