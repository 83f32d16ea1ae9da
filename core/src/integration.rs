//! Fixed-step integration (docs/model.md §5): the classical fourth-order
//! Runge-Kutta method, with the inputs held constant over the step.
//!
//! ```text
//! k1 = f(x),  k2 = f(x + dt/2 k1),  k3 = f(x + dt/2 k2),  k4 = f(x + dt k3)
//! x(t + dt) = x + dt/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! A step validates its arguments first and commits the new state only when
//! it is finite, so a failed step leaves the state exactly as it was.

use crate::body::{Inputs, State, StateRate};
use crate::model::{Fidelity, Model};
use crate::params::{ParamError, ParamField};
use crate::real::Real;
use crate::vocabulary::{MAX_INTERNAL_STEP_S, MAX_STEPS_PER_CALL, MIN_STEPS_PER_WINGBEAT};

/// Where in the step an RK4 stage evaluates the rates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// At `t` (k1).
    Start,
    /// At `t + dt/2` (k2 and k3).
    Middle,
    /// At `t + dt` (k4).
    End,
}

/// One classical RK4 step of `dt` for the rate function `rates`, which is
/// told the stage's time so that time-only work (wing kinematics) can be
/// shared between stages.
#[inline]
pub fn rk4<T: Real>(
    state: &State<T>,
    dt: T,
    mut rates: impl FnMut(Stage, &State<T>) -> StateRate<T>,
) -> State<T> {
    let half = dt * T::of(0.5);
    let k1 = rates(Stage::Start, state);
    let k2 = rates(Stage::Middle, &state.advanced(&k1, half));
    let k3 = rates(Stage::Middle, &state.advanced(&k2, half));
    let k4 = rates(Stage::End, &state.advanced(&k3, dt));
    let two = T::of(2.0);
    let slope = k1.sum(&k2.scaled(two)).sum(&k3.scaled(two)).sum(&k4);
    state.advanced(&slope, dt / T::of(6.0))
}

/// Why a step was refused; the state is unchanged in every case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepError {
    /// `dt` is NaN, infinite, zero or negative.
    InvalidTimeStep,
    /// The state holds NaN or infinity.
    NonFiniteState,
    /// An input is NaN or infinite, or a control is out of range.
    InvalidInput(ParamError),
    /// The step produced a non-finite state (e.g. a step far too large).
    Diverged,
    /// A [`crate::Simulation`] step longer than the work bounds allow: above
    /// `MAX_INTERNAL_STEP_S`, or, time-resolved, a wingbeat at the applied
    /// frequency in fewer than `MIN_STEPS_PER_WINGBEAT` steps.
    StepTooLong,
    /// A [`crate::Simulation`] advance that would take more than
    /// `MAX_STEPS_PER_CALL` internal steps (duration over internal step).
    TooManySteps,
}

impl core::fmt::Display for StepError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            StepError::InvalidTimeStep => write!(f, "time step must be finite and positive"),
            StepError::NonFiniteState => write!(f, "state holds NaN or infinity"),
            StepError::InvalidInput(e) => write!(f, "invalid input: {e}"),
            StepError::Diverged => write!(f, "step produced a non-finite state"),
            StepError::StepTooLong => write!(
                f,
                "step too long: at most {MAX_INTERNAL_STEP_S:e} s, and for the time-resolved \
                 model at least {MIN_STEPS_PER_WINGBEAT} steps per wingbeat"
            ),
            StepError::TooManySteps => write!(
                f,
                "duration needs more than {MAX_STEPS_PER_CALL} internal steps in one call; \
                 advance in shorter calls"
            ),
        }
    }
}

/// `angle` wrapped into `[0, 2 pi)` (rad).
#[inline]
pub fn wrap_phase<T: Real>(angle: T) -> T {
    let turns = (angle / T::two_pi()).floor();
    let wrapped = angle - turns * T::two_pi();
    // Rounding can land exactly on 2 pi.
    if wrapped >= T::two_pi() || wrapped < T::zero() {
        T::zero()
    } else {
        wrapped
    }
}

/// Checks that a step may be taken from `state` with `inputs` and `dt`
/// (behind [`Model::check_step`]).
pub(crate) fn check<T: Real>(state: &State<T>, inputs: &Inputs<T>, dt: T) -> Result<(), StepError> {
    if !(dt.is_finite() && dt > T::zero()) {
        return Err(StepError::InvalidTimeStep);
    }
    if !state.is_finite() {
        return Err(StepError::NonFiniteState);
    }
    if let Some(field) = first_non_finite_input(inputs) {
        return Err(StepError::InvalidInput(ParamError::NotFinite(field)));
    }
    inputs.controls.validate().map_err(StepError::InvalidInput)
}

/// Advances `state` by one RK4 step of `dt` (s) of `model` under
/// `fidelity`, with `inputs` held constant (behind [`Model::step`]). On error
/// the state is left untouched.
pub(crate) fn step<T: Real>(
    model: &Model<T>,
    fidelity: Fidelity,
    state: &mut State<T>,
    inputs: &Inputs<T>,
    dt: T,
) -> Result<(), StepError> {
    step_with(model, fidelity, state, inputs, dt, None)
}

/// [`step`], with the averaged node frames from `cache` when given
/// (behind [`Model::step_cached`]; the same result either way).
pub(crate) fn step_with<T: Real>(
    model: &Model<T>,
    fidelity: Fidelity,
    state: &mut State<T>,
    inputs: &Inputs<T>,
    dt: T,
    cache: Option<&mut crate::model::NodeFrameCache<T>>,
) -> Result<(), StepError> {
    check(state, inputs, dt)?;
    // Controls are constant over the step and the phase advances at the
    // constant rate 2 pi f, so the wing kinematics of each stage are known
    // in advance: three phases for the time-resolved model, and the phase
    // nodes (once for all four stages) for the averaged one.
    let geometry = model.geometry(&inputs.controls);
    let mut next = match (fidelity, cache) {
        (Fidelity::TimeResolved, _) => time_resolved_rk4(model, state, inputs, &geometry, dt),
        (Fidelity::Averaged, None) => averaged_rk4(model, state, inputs, &geometry, dt),
        (Fidelity::Averaged, Some(cache)) => {
            averaged_rk4_cached(model, state, inputs, &geometry, dt, cache)
        }
    };
    next.phase_rad = wrap_phase(next.phase_rad);
    if !next.is_finite() {
        return Err(StepError::Diverged);
    }
    *state = next;
    Ok(())
}

/// The time-resolved model's RK4 step, in a frame of its own.
#[inline(never)]
fn time_resolved_rk4<T: Real>(
    model: &Model<T>,
    state: &State<T>,
    inputs: &Inputs<T>,
    geometry: &crate::aerodynamics::WingGeometry<T>,
    dt: T,
) -> State<T> {
    let advance = T::two_pi() * inputs.controls.frequency_hz * dt;
    let wing_at =
        |fraction: T| model.wing_state(&inputs.controls, state.phase_rad + fraction * advance);
    let wings = [wing_at(T::zero()), wing_at(T::of(0.5)), wing_at(T::one())];
    rk4(state, dt, |stage, s| {
        let [start, middle, end] = &wings;
        let wing = match stage {
            Stage::Start => start,
            Stage::Middle => middle,
            Stage::End => end,
        };
        // The attitude's sine and cosine, once for the wind and the body.
        let sin_cos_theta = crate::fastmath::sin_cos(s.theta_rad);
        let aero = model.forces_for_wing(s, inputs, geometry, wing, sin_cos_theta);
        model.rates_with_forces_at(s, inputs, &aero, sin_cos_theta)
    })
}

/// The averaged model's RK4 step with the node frames computed for it, in
/// a frame of its own (the frames need not burden the time-resolved step's
/// stack).
#[inline(never)]
fn averaged_rk4<T: Real>(
    model: &Model<T>,
    state: &State<T>,
    inputs: &Inputs<T>,
    geometry: &crate::aerodynamics::WingGeometry<T>,
    dt: T,
) -> State<T> {
    let mut frames = crate::model::FramesAtNodes::new();
    let stroke = model.frames_at_nodes(&inputs.controls, &mut frames);
    averaged_rk4_with(
        model,
        state,
        inputs,
        geometry,
        dt,
        stroke.map(|stroke| (stroke, frames.as_slice())),
    )
}

/// [`averaged_rk4`] with the stroke angles at the nodes from `cache`.
#[inline(never)]
fn averaged_rk4_cached<T: Real>(
    model: &Model<T>,
    state: &State<T>,
    inputs: &Inputs<T>,
    geometry: &crate::aerodynamics::WingGeometry<T>,
    dt: T,
    cache: &mut crate::model::NodeFrameCache<T>,
) -> State<T> {
    let mut frames = crate::model::FramesAtNodes::new();
    let stroke = model.frames_at_nodes_cached(&inputs.controls, cache, &mut frames);
    averaged_rk4_with(
        model,
        state,
        inputs,
        geometry,
        dt,
        stroke.map(|stroke| (stroke, frames.as_slice())),
    )
}

/// The averaged model's RK4 step with given node frames (`None`: rules too
/// long to table, which evaluate as they go).
#[inline(never)]
fn averaged_rk4_with<T: Real>(
    model: &Model<T>,
    state: &State<T>,
    inputs: &Inputs<T>,
    geometry: &crate::aerodynamics::WingGeometry<T>,
    dt: T,
    frames: Option<(
        crate::kinematics::StrokeKinematics<T>,
        &[crate::aerodynamics::NodeFrame<T>],
    )>,
) -> State<T> {
    match frames {
        Some((stroke, frames)) => rk4(state, dt, |_, s| {
            let sin_cos_theta = crate::fastmath::sin_cos(s.theta_rad);
            let aero = model.averaged_forces_for_frames(
                s,
                inputs,
                geometry,
                &stroke,
                frames,
                sin_cos_theta,
            );
            model.rates_with_forces_at(s, inputs, &aero, sin_cos_theta)
        }),
        None => rk4(state, dt, |_, s| model.rates(Fidelity::Averaged, s, inputs)),
    }
}

/// The first input that is NaN or infinite, if any.
fn first_non_finite_input<T: Real>(inputs: &Inputs<T>) -> Option<ParamField> {
    use crate::params::ParamField as F;
    let c = &inputs.controls;
    [
        (c.frequency_hz, F::Frequency),
        (c.stroke_amplitude_rad, F::StrokeAmplitude),
        (c.stroke_plane_angle_rad, F::StrokePlaneAngle),
        (c.stroke_offset_rad, F::StrokeOffset),
        (inputs.gust.horizontal_m_s, F::GustHorizontal),
        (inputs.gust.vertical_m_s, F::GustVertical),
        (inputs.external.force_x_n, F::ExternalForceX),
        (inputs.external.force_z_n, F::ExternalForceZ),
        (inputs.external.moment_n_m, F::ExternalMoment),
    ]
    .into_iter()
    .find(|(value, _)| !value.is_finite())
    .map(|(_, field)| field)
}
