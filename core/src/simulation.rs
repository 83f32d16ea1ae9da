//! A running simulation: model, fidelity, trim, haltere loop, state and
//! time, advanced by fixed internal steps. This is the piece the C ABI, the
//! FMU and the command-line tool drive.
//!
//! The controls applied in a step are
//! `trim controls + caller's increments + haltere command`, held constant
//! over the step. [`Simulation::advance`] integrates any duration exactly:
//! whole internal steps, then one partial step for the remainder.
//!
//! The work is bounded (constants in [`crate::vocabulary`], shared by every
//! face): the internal step lies in
//! [`MIN_INTERNAL_STEP_S`]`..=`[`MAX_INTERNAL_STEP_S`] and, for the
//! time-resolved model, resolves a wingbeat in at least
//! [`MIN_STEPS_PER_WINGBEAT`] steps; one advance takes at most
//! [`MAX_STEPS_PER_CALL`] internal steps. Anything beyond is refused with a
//! typed error before any work, and the simulation is unchanged.

use crate::body::{ExternalLoads, Gust, Inputs, State};
use crate::haltere::{Haltere, HaltereConfig};
use crate::integration::{same_value, StepError};
use crate::kinematics::Controls;
use crate::model::{Fidelity, Model, NodeFrameCache};
use crate::real::Real;
use crate::trim::{Trim, TrimError};
use crate::vocabulary::{
    MAX_INTERNAL_STEP_S, MAX_STEPS_PER_CALL, MIN_INTERNAL_STEP_S, MIN_STEPS_PER_WINGBEAT,
};

/// What the caller applies on top of trim.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Disturbances<T> {
    /// Control increments about trim (`d_f` in Hz, angles in rad).
    pub control_increments: Controls<T>,
    /// Wind in Earth axes.
    pub gust: Gust<T>,
    /// External loads in S.
    pub external: ExternalLoads<T>,
}

/// Why a simulation could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SimulationError {
    /// The trim failed.
    Trim(TrimError),
    /// The haltere configuration is invalid (non-finite gain, delay too long).
    InvalidHaltere,
    /// The internal step is not finite and positive, or the initial state is
    /// not finite.
    InvalidSetup,
    /// The internal step lies outside
    /// [`MIN_INTERNAL_STEP_S`]`..=`[`MAX_INTERNAL_STEP_S`].
    InternalStepOutOfRange,
    /// Time-resolved: the internal step resolves a wingbeat at the trim
    /// frequency in fewer than [`MIN_STEPS_PER_WINGBEAT`] steps.
    TooFewStepsPerWingbeat,
    /// The time-resolved model's hover orbit, which the haltere senses
    /// against, could not be flown (its steps failed).
    HoverOrbit(StepError),
}

impl core::fmt::Display for SimulationError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SimulationError::Trim(e) => write!(f, "{e}"),
            SimulationError::InvalidHaltere => write!(f, "invalid haltere gains or delay"),
            SimulationError::InvalidSetup => {
                write!(
                    f,
                    "internal step must be positive and the initial state finite"
                )
            }
            SimulationError::InternalStepOutOfRange => write!(
                f,
                "internal step must lie in [{MIN_INTERNAL_STEP_S:e}, {MAX_INTERNAL_STEP_S:e}] s"
            ),
            SimulationError::TooFewStepsPerWingbeat => write!(
                f,
                "the time-resolved model needs at least {MIN_STEPS_PER_WINGBEAT} internal steps \
                 per wingbeat"
            ),
            SimulationError::HoverOrbit(e) => {
                write!(f, "the hover's periodic orbit could not be flown: {e}")
            }
        }
    }
}

/// A model in motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation<T> {
    model: Model<T>,
    fidelity: Fidelity,
    trim: Trim<T>,
    haltere: Haltere<T>,
    state: State<T>,
    time_s: T,
    internal_step_s: T,
    /// The averaged model's node frames for the last step's controls.
    frames: NodeFrameCache<T>,
    /// What a step leaves for the next.
    memo: StepMemo<T>,
}

/// What a step leaves for the next: memos of pure functions of their keys,
/// so a simulation steps to the same bits with or without them (and they
/// are no part of its value: any two compare equal).
#[derive(Clone, Copy, Debug)]
struct StepMemo<T> {
    /// The step's stroke plane and phase advance.
    kinematics: crate::integration::KinematicsMemo<T>,
    /// `(dt, f)` (s, Hz) of the last step found within the work bounds
    /// (their comparisons are in `f64`, a software routine on a
    /// single-precision FPU).
    within_bounds: Option<(T, T)>,
}

impl<T: Real> Default for StepMemo<T> {
    fn default() -> Self {
        StepMemo {
            kinematics: Default::default(),
            within_bounds: None,
        }
    }
}

impl<T> PartialEq for StepMemo<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl<T: Real> Simulation<T> {
    /// Trims `model` and starts from `initial` (perturbations from hover) at
    /// time 0, with fixed internal steps of `internal_step_s` (s).
    pub fn new(
        model: Model<T>,
        fidelity: Fidelity,
        haltere: HaltereConfig<T>,
        initial: State<T>,
        internal_step_s: T,
    ) -> Result<Self, SimulationError> {
        let trim = model.trim().map_err(SimulationError::Trim)?;
        Self::with_trim(model, trim, fidelity, haltere, initial, internal_step_s)
    }

    /// As [`Simulation::new`], with a trim already computed for `model`.
    pub fn with_trim(
        model: Model<T>,
        trim: Trim<T>,
        fidelity: Fidelity,
        haltere: HaltereConfig<T>,
        initial: State<T>,
        internal_step_s: T,
    ) -> Result<Self, SimulationError> {
        let haltere =
            Self::checked_haltere(&model, &trim, fidelity, haltere, &initial, internal_step_s)?;
        Ok(Simulation {
            model,
            fidelity,
            trim,
            haltere,
            state: initial,
            time_s: T::zero(),
            internal_step_s,
            frames: NodeFrameCache::new(),
            memo: StepMemo::default(),
        })
    }

    /// The checks of [`Self::with_trim`] and its haltere loop, started (on
    /// the hover orbit for the time-resolved model). Not inlined: the orbit's
    /// steps then run below a small frame.
    #[inline(never)]
    fn checked_haltere(
        model: &Model<T>,
        trim: &Trim<T>,
        fidelity: Fidelity,
        haltere: HaltereConfig<T>,
        initial: &State<T>,
        internal_step_s: T,
    ) -> Result<Haltere<T>, SimulationError> {
        if !(internal_step_s.is_finite() && internal_step_s > T::zero() && initial.is_finite()) {
            return Err(SimulationError::InvalidSetup);
        }
        let step = internal_step_s.to_f64();
        if !(MIN_INTERNAL_STEP_S..=MAX_INTERNAL_STEP_S).contains(&step) {
            return Err(SimulationError::InternalStepOutOfRange);
        }
        if fidelity == Fidelity::TimeResolved
            && !resolves_wingbeat(trim.controls.frequency_hz, internal_step_s)
        {
            return Err(SimulationError::TooFewStepsPerWingbeat);
        }
        let mut haltere = Haltere::new(haltere, initial).ok_or(SimulationError::InvalidHaltere)?;
        if fidelity == Fidelity::TimeResolved {
            haltere
                .reset_on_orbit(
                    model,
                    &trim.controls,
                    steps_per_wingbeat(trim.controls.frequency_hz, internal_step_s),
                    initial,
                )
                .map_err(SimulationError::HoverOrbit)?;
        }
        Ok(haltere)
    }

    /// The default internal step of a fidelity (s): 40 steps per wingbeat of
    /// `frequency_hz` for the time-resolved model, 1 ms for the averaged one
    /// (inside the bounds for wingbeats of 5 to 25,000 Hz).
    pub fn default_step_s(fidelity: Fidelity, frequency_hz: T) -> T {
        match fidelity {
            Fidelity::TimeResolved => T::one() / (T::of(40.0) * frequency_hz),
            Fidelity::Averaged => T::of(1e-3),
        }
    }

    /// The model.
    pub fn model(&self) -> &Model<T> {
        &self.model
    }
    /// The fidelity.
    pub fn fidelity(&self) -> Fidelity {
        self.fidelity
    }
    /// The trim the simulation flies about.
    pub fn trim(&self) -> &Trim<T> {
        &self.trim
    }
    /// The haltere loop.
    pub fn haltere(&self) -> &Haltere<T> {
        &self.haltere
    }
    /// The current state.
    pub fn state(&self) -> &State<T> {
        &self.state
    }
    /// Simulated time (s).
    pub fn time_s(&self) -> T {
        self.time_s
    }
    /// Internal step (s).
    pub fn internal_step_s(&self) -> T {
        self.internal_step_s
    }

    /// Replaces the state and restarts haltere sensing from it (for the
    /// time-resolved model relative to the hover's periodic orbit, see
    /// [`Haltere::reset_on_orbit`]). On error nothing changes.
    pub fn set_state(&mut self, state: State<T>) -> Result<(), StepError> {
        if !state.is_finite() {
            return Err(StepError::NonFiniteState);
        }
        match self.fidelity {
            Fidelity::TimeResolved => self.haltere.reset_on_orbit(
                &self.model,
                &self.trim.controls,
                steps_per_wingbeat(self.trim.controls.frequency_hz, self.internal_step_s),
                &state,
            )?,
            Fidelity::Averaged => self.haltere.reset(&state),
        }
        self.state = state;
        Ok(())
    }

    /// The inputs a step applies now: trim + increments + haltere command.
    pub fn inputs(&self, disturbances: &Disturbances<T>) -> Inputs<T> {
        Inputs {
            controls: self
                .trim
                .controls
                .plus(&disturbances.control_increments)
                .plus(&self.haltere.command()),
            gust: disturbances.gust,
            external: disturbances.external,
        }
    }

    /// One step of `dt` (s). Refused with [`StepError::StepTooLong`] above
    /// [`MAX_INTERNAL_STEP_S`] or, time-resolved, above
    /// `1/`[`MIN_STEPS_PER_WINGBEAT`] of a wingbeat at the applied frequency;
    /// shorter steps than the internal one are allowed (the remainder of an
    /// advance). On error nothing changes.
    pub fn step(&mut self, disturbances: &Disturbances<T>, dt: T) -> Result<(), StepError> {
        let inputs = self.inputs(disturbances);
        // Non-finite values are left to the model's own checks below.
        let frequency_hz = inputs.controls.frequency_hz;
        let checked = self
            .memo
            .within_bounds
            .is_some_and(|(step_s, f)| same_value(step_s, dt) && same_value(f, frequency_hz));
        if !checked {
            if dt.is_finite()
                && (dt.to_f64() > MAX_INTERNAL_STEP_S
                    || (self.fidelity == Fidelity::TimeResolved
                        && frequency_hz.is_finite()
                        && !resolves_wingbeat(frequency_hz, dt)))
            {
                return Err(StepError::StepTooLong);
            }
            // Non-finite values fail the model's checks below, every time.
            if dt.is_finite() && frequency_hz.is_finite() {
                self.memo.within_bounds = Some((dt, frequency_hz));
            }
        }
        let before = self.state;
        let mut after = before;
        crate::integration::step_with_memo(
            &self.model,
            self.fidelity,
            &mut after,
            &inputs,
            dt,
            &mut self.memo.kinematics,
            Some(&mut self.frames),
        )?;
        self.haltere.observe(self.fidelity, &before, &after, dt);
        self.state = after;
        self.time_s += dt;
        Ok(())
    }

    /// Integrates `duration_s` (s) in internal steps, the last one partial.
    /// Refused with [`StepError::TooManySteps`], before any work, when that
    /// takes more than [`MAX_STEPS_PER_CALL`] internal steps. On error the
    /// simulation is bit for bit as it was before the call.
    pub fn advance(
        &mut self,
        disturbances: &Disturbances<T>,
        duration_s: T,
    ) -> Result<(), StepError> {
        if !(duration_s.is_finite() && duration_s > T::zero()) {
            return Err(StepError::InvalidTimeStep);
        }
        // The loop below takes ceil(duration / step) steps, less one when the
        // remainder is rounding; in f64 so that no T overflows.
        let needed = duration_s.to_f64() / self.internal_step_s.to_f64();
        if !(needed <= f64::from(MAX_STEPS_PER_CALL)) {
            return Err(StepError::TooManySteps);
        }
        // Only the state, the time and the haltere's sensing change in a
        // step; saving those (not the whole simulation with its model) keeps
        // the stack cost small, and restoring them field by field writes no
        // other byte.
        let saved_state = self.state;
        let saved_time_s = self.time_s;
        let saved_sensing = self.haltere.progress();
        let start = self.time_s;
        let end = start + duration_s;
        // Count steps from the start so rounding does not accumulate.
        let mut taken = T::zero();
        // Remainders below this are rounding, not a step.
        let slack = self.internal_step_s * T::of(1e-9);
        loop {
            let next = start + (taken + T::one()) * self.internal_step_s;
            let dt = if next <= end - slack {
                next - self.time_s
            } else {
                end - self.time_s
            };
            if dt <= slack {
                break;
            }
            if let Err(e) = self.step(disturbances, dt) {
                self.state = saved_state;
                self.time_s = saved_time_s;
                self.haltere.restore_progress(&saved_sensing);
                return Err(e);
            }
            taken += T::one();
        }
        self.time_s = end;
        Ok(())
    }
}

impl<T: Real> Simulation<T> {
    /// Puts the simulation back where a saved run was: `state` at time
    /// `time_s` (s) with the haltere loop's `memory` (from
    /// [`crate::haltere::Haltere::memory`]). With the same model, trim and
    /// configuration the run then continues bit for bit as the saved one
    /// would have. Refused, with nothing changed, for a non-finite state or
    /// time or an invalid memory.
    pub fn resume(
        &mut self,
        state: State<T>,
        time_s: T,
        memory: &crate::haltere::HaltereMemory<T>,
    ) -> Result<(), StepError> {
        if !(state.is_finite() && time_s.is_finite()) {
            return Err(StepError::NonFiniteState);
        }
        let mut haltere = self.haltere.clone();
        if !haltere.restore_memory(memory) {
            return Err(StepError::NonFiniteState);
        }
        self.haltere = haltere;
        self.state = state;
        self.time_s = time_s;
        Ok(())
    }
}

/// Whether steps of `step_s` (s) resolve a wingbeat of `frequency_hz` in at
/// least [`MIN_STEPS_PER_WINGBEAT`] steps: the comparison of
/// [`crate::vocabulary::check_internal_step`], so that the core and every
/// face draw the line at the same bit.
fn resolves_wingbeat<T: Real>(frequency_hz: T, step_s: T) -> bool {
    step_s.to_f64() * frequency_hz.to_f64() * f64::from(MIN_STEPS_PER_WINGBEAT) <= 1.0
}

/// Whole internal steps of `internal_step_s` (s) in one wingbeat of
/// `frequency_hz`, rounded to the nearest and at least 1.
fn steps_per_wingbeat<T: Real>(frequency_hz: T, internal_step_s: T) -> u32 {
    let steps = libm::round((T::one() / (frequency_hz * internal_step_s)).to_f64());
    // Saturates: the step bounds keep it far below u32::MAX.
    if steps >= 1.0 {
        steps.min(f64::from(u32::MAX)) as u32
    } else {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{ModelOptions, Params};

    fn memos_change_no_bit<T: Real>(fidelity: Fidelity) {
        let mut params = Params::<T>::drosophila();
        params.options = ModelOptions::FIRMWARE;
        let model = Model::new(params).unwrap();
        let trim = model.trim().unwrap();
        let dt = Simulation::default_step_s(fidelity, trim.controls.frequency_hz);
        let start = State {
            q_rad_s: T::of(1.0),
            u_m_s: T::of(0.05),
            ..State::default()
        };
        let haltere = HaltereConfig::pitch_rate(T::of(0.02));
        let mut sim = Simulation::new(model.clone(), fidelity, haltere, start, dt).unwrap();
        let calm = Disturbances::default();
        for k in 0..300 {
            let inputs = sim.inputs(&calm);
            let mut expected = *sim.state();
            model.step(fidelity, &mut expected, &inputs, dt).unwrap();
            sim.step(&calm, dt).unwrap();
            assert_eq!(sim.state().to_array(), expected.to_array(), "step {k}");
        }
        // The bounds are still checked once a step has passed them.
        let before = sim.clone();
        assert_eq!(sim.step(&calm, T::of(1.0)), Err(StepError::StepTooLong));
        assert_eq!(
            sim.step(&calm, T::of(f64::NAN)),
            Err(StepError::InvalidTimeStep)
        );
        assert_eq!(sim, before);
        sim.step(&calm, dt).unwrap();
    }

    #[test]
    fn simulation_memos_change_no_bit() {
        for fidelity in [Fidelity::TimeResolved, Fidelity::Averaged] {
            memos_change_no_bit::<f32>(fidelity);
            memos_change_no_bit::<f64>(fidelity);
        }
    }
}
