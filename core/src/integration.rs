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
use crate::kinematics::{
    sin_cos_mostly_small, sin_cos_near, sin_cos_outlined, PhaseKinematics, PitchWave,
    SeededPhaseKinematics, StrokeKinematics,
};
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
    let turns = floor_of(angle / T::two_pi());
    let wrapped = angle - turns * T::two_pi();
    // Rounding can land exactly on 2 pi.
    if wrapped >= T::two_pi() || wrapped < T::zero() {
        T::zero()
    } else {
        wrapped
    }
}

/// `floor(x)`, bit for bit: for `0 < x < 2^22` by one conversion to the
/// nearest integer (exact there; `floor` is a software routine on a
/// single-precision FPU), otherwise by `floor`.
#[inline(always)]
fn floor_of<T: Real>(x: T) -> T {
    if !(x > T::zero() && x < T::of(4_194_304.0)) {
        return x.floor();
    }
    let nearest = T::from_int(x.nearest_int());
    if nearest > x {
        nearest - T::one()
    } else {
        nearest
    }
}

/// Checks that a step may be taken from `state` with `inputs` and `dt`
/// (behind [`Model::check_step`]). This runs every step, so the common
/// case of admissible arguments is decided by one sum and a few
/// comparisons; only a refusal looks for the first offending value.
#[inline(always)]
pub(crate) fn check<T: Real>(state: &State<T>, inputs: &Inputs<T>, dt: T) -> Result<(), StepError> {
    if admissible(state, inputs, dt) {
        Ok(())
    } else {
        first_refusal(state, inputs, dt)
    }
}

/// Whether `check` accepts: every value finite, `dt > 0`, the controls
/// in range (see [`crate::kinematics::Controls::validate`]).
#[inline(always)]
fn admissible<T: Real>(state: &State<T>, inputs: &Inputs<T>, dt: T) -> bool {
    let c = &inputs.controls;
    let (g, e) = (&inputs.gust, &inputs.external);
    let finite = all_finite(&[
        dt,
        state.u_m_s,
        state.w_m_s,
        state.q_rad_s,
        state.theta_rad,
        state.x_m,
        state.z_m,
        state.phase_rad,
        c.frequency_hz,
        c.stroke_amplitude_rad,
        c.stroke_plane_angle_rad,
        c.stroke_offset_rad,
        g.horizontal_m_s,
        g.vertical_m_s,
        e.force_x_n,
        e.force_z_n,
        e.moment_n_m,
    ]);
    let half_pi = T::frac_pi_2();
    // Non-short-circuit `&`: a few comparisons, no branch each.
    finite
        & (dt > T::zero())
        & (c.frequency_hz > T::zero())
        & (c.stroke_amplitude_rad >= T::zero())
        & (c.stroke_amplitude_rad <= half_pi)
        & (c.stroke_plane_angle_rad.abs() <= half_pi)
        & (c.stroke_offset_rad.abs() <= half_pi)
}

/// Whether every value is finite: `v * 0` is a zero for finite `v` and NaN
/// for an infinite or NaN one, and NaN survives the sum (so one comparison
/// decides for all).
#[inline(always)]
pub(crate) fn all_finite<T: Real>(values: &[T]) -> bool {
    let mut probe = T::zero();
    for &value in values {
        probe += value * T::zero();
    }
    probe == T::zero()
}

/// The error `check` reports for arguments it does not accept, each
/// condition in its documented order (out of line: only refusals get here).
#[cold]
#[inline(never)]
fn first_refusal<T: Real>(state: &State<T>, inputs: &Inputs<T>, dt: T) -> Result<(), StepError> {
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
/// the state is left untouched. Out of line, so that its callers stay
/// small (and are not inlined and unrolled around it).
#[inline(never)]
pub(crate) fn step<T: Real>(
    model: &Model<T>,
    fidelity: Fidelity,
    state: &mut State<T>,
    inputs: &Inputs<T>,
    dt: T,
) -> Result<(), StepError> {
    step_with_memo(
        model,
        fidelity,
        state,
        inputs,
        dt,
        &mut KinematicsMemo::default(),
        None,
    )
}

/// [`step`] with the caller's memos: the time-resolved wing kinematics
/// memo, and the averaged node frames from `cache` when given (the same
/// result, to the bit, either way). Out of line: one copy for every caller.
#[inline(never)]
pub(crate) fn step_with_memo<T: Real>(
    model: &Model<T>,
    fidelity: Fidelity,
    state: &mut State<T>,
    inputs: &Inputs<T>,
    dt: T,
    memo: &mut KinematicsMemo<T>,
    cache: Option<&mut crate::model::NodeFrameCache<T>>,
) -> Result<(), StepError> {
    check(state, inputs, dt)?;
    // Controls are constant over the step and the phase advances at the
    // constant rate 2 pi f, so the wing kinematics of each stage are known
    // in advance: three phases for the time-resolved model, and the phase
    // nodes (once for all four stages) for the averaged one.
    let stroke_plane_angle_rad = inputs.controls.stroke_plane_angle_rad;
    if !same_value(memo.stroke_plane_angle_rad, stroke_plane_angle_rad) {
        memo.stroke_plane_angle_rad = stroke_plane_angle_rad;
        memo.plane = crate::kinematics::StrokePlane::new(stroke_plane_angle_rad);
    }
    let geometry = model.geometry_in(memo.plane);
    let mut next = match (fidelity, cache) {
        (Fidelity::TimeResolved, _) => time_resolved_rk4(model, state, inputs, &geometry, dt, memo),
        (Fidelity::Averaged, cache) => averaged_rk4(model, state, inputs, &geometry, dt, cache),
    };
    next.phase_rad = wrap_phase(next.phase_rad);
    if !all_finite(&next.to_array()) {
        return Err(StepError::Diverged);
    }
    *state = next;
    Ok(())
}

/// What a step leaves for the next: the stroke plane's sine and cosine,
/// the same while its angle is, and (time-resolved) those of half the phase
/// advance, the same while the frequency and the step are. A pure memo (a
/// step gives the same bits with it as without), so it compares equal to
/// any other.
#[derive(Clone, Copy, Debug)]
pub(crate) struct KinematicsMemo<T> {
    /// Stroke-plane angle (rad) of `plane`; NaN when empty.
    stroke_plane_angle_rad: T,
    plane: crate::kinematics::StrokePlane<T>,
    /// Half the phase advance of a step (rad); NaN when empty.
    half_advance_rad: T,
    sin_cos_half_advance: (T, T),
}

impl<T: Real> Default for KinematicsMemo<T> {
    fn default() -> Self {
        let empty = T::of(f64::NAN);
        KinematicsMemo {
            stroke_plane_angle_rad: empty,
            plane: crate::kinematics::StrokePlane {
                sin: empty,
                cos: empty,
            },
            half_advance_rad: empty,
            sin_cos_half_advance: (empty, empty),
        }
    }
}

impl<T> PartialEq for KinematicsMemo<T> {
    /// Always equal: a memo changes no result, so it is no part of the
    /// value of what holds it.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// Whether `a` and `b` are the same finite value, sign of zero included
/// (for memo keys: NaN matches nothing).
#[inline(always)]
pub(crate) fn same_value<T: Real>(a: T, b: T) -> bool {
    a == b && a.is_sign_negative() == b.is_sign_negative()
}

/// [`PhaseKinematics::seeded`] out of line.
#[inline(never)]
fn seeded_kinematics<T: Real>(
    wave: &PitchWave<T>,
    sin_phase: T,
    cos_phase: T,
) -> SeededPhaseKinematics<T> {
    PhaseKinematics::seeded(wave, sin_phase, cos_phase)
}

/// [`PhaseKinematics::near`] out of line (one copy for the middle and end).
#[inline(never)]
fn nearby_kinematics<T: Real>(
    wave: &PitchWave<T>,
    base: &SeededPhaseKinematics<T>,
    sin_phase: T,
    cos_phase: T,
) -> SeededPhaseKinematics<T> {
    PhaseKinematics::near(wave, base, sin_phase, cos_phase)
}

/// The time-resolved model's RK4 step, in a frame of its own. The wing
/// kinematics are evaluated at the start; those at the middle and the end
/// are derived, each from the one before: the phase rotated by half the
/// advance, the pitch and stroke angles' sines and cosines by addition
/// formulas (within a few roundings of evaluating them afresh).
#[inline(never)]
fn time_resolved_rk4<T: Real>(
    model: &Model<T>,
    state: &State<T>,
    inputs: &Inputs<T>,
    geometry: &crate::aerodynamics::WingGeometry<T>,
    dt: T,
    memo: &mut KinematicsMemo<T>,
) -> State<T> {
    let controls = &inputs.controls;
    let wave = model.pitch_wave();
    let stroke = StrokeKinematics::new(controls);
    let half_advance_rad = T::two_pi() * controls.frequency_hz * dt * T::of(0.5);
    let (sin_half, cos_half) = if same_value(memo.half_advance_rad, half_advance_rad) {
        memo.sin_cos_half_advance
    } else {
        let sin_cos = sin_cos_mostly_small(half_advance_rad);
        memo.half_advance_rad = half_advance_rad;
        memo.sin_cos_half_advance = sin_cos;
        sin_cos
    };
    let advanced = |(sin_phase, cos_phase): (T, T)| {
        (
            sin_phase * cos_half + cos_phase * sin_half,
            cos_phase * cos_half - sin_phase * sin_half,
        )
    };
    let start_phase = sin_cos_outlined(state.phase_rad);
    let middle_phase = advanced(start_phase);
    let end_phase = advanced(middle_phase);
    let start = seeded_kinematics(wave, start_phase.0, start_phase.1);
    let middle = nearby_kinematics(wave, &start, middle_phase.0, middle_phase.1);
    let end = nearby_kinematics(wave, &middle, end_phase.0, end_phase.1);
    let start_stroke_rad = stroke.angle_rad(start_phase.1);
    let middle_stroke_rad = stroke.angle_rad(middle_phase.1);
    let start_stroke = sin_cos_mostly_small(start_stroke_rad);
    let middle_stroke = sin_cos_near(start_stroke_rad, start_stroke, middle_stroke_rad);
    let end_stroke = sin_cos_near(
        middle_stroke_rad,
        middle_stroke,
        stroke.angle_rad(end_phase.1),
    );
    let wings = [
        start.kinematics.wing_state(&stroke, start_stroke),
        middle.kinematics.wing_state(&stroke, middle_stroke),
        end.kinematics.wing_state(&stroke, end_stroke),
    ];
    // The attitude's sine and cosine, once for the wind and the body: the
    // later stages' attitudes differ from the start's by a small increment.
    let theta_start = state.theta_rad;
    let sin_cos_theta_start = sin_cos_mostly_small(theta_start);
    rk4(state, dt, |stage, s| {
        let [start, middle, end] = &wings;
        let (wing, sin_cos_theta) = match stage {
            Stage::Start => (start, sin_cos_theta_start),
            later => (
                if later == Stage::Middle { middle } else { end },
                sin_cos_near(theta_start, sin_cos_theta_start, s.theta_rad),
            ),
        };
        let aero = model.forces_for_wing(s, inputs, geometry, wing, sin_cos_theta);
        model.rates_with_forces_at(s, inputs, &aero, sin_cos_theta)
    })
}

/// The averaged model's RK4 step with the node frames computed for it
/// (their stroke angles from `cache` when given: the same frames, to the
/// bit), in a frame of its own (the frames need not burden the
/// time-resolved step's stack).
#[inline(never)]
fn averaged_rk4<T: Real>(
    model: &Model<T>,
    state: &State<T>,
    inputs: &Inputs<T>,
    geometry: &crate::aerodynamics::WingGeometry<T>,
    dt: T,
    cache: Option<&mut crate::model::NodeFrameCache<T>>,
) -> State<T> {
    let mut frames = crate::model::FramesAtNodes::new();
    let stroke = match cache {
        Some(cache) => model.frames_at_nodes_cached(&inputs.controls, cache, &mut frames),
        None => model.frames_at_nodes(&inputs.controls, &mut frames),
    };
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

/// The first input that is NaN or infinite, if any (tested one by one,
/// without building a table of them: this runs every step).
#[inline(always)]
fn first_non_finite_input<T: Real>(inputs: &Inputs<T>) -> Option<ParamField> {
    use crate::params::ParamField as F;
    let c = &inputs.controls;
    let checks = || {
        finite(c.frequency_hz, F::Frequency)?;
        finite(c.stroke_amplitude_rad, F::StrokeAmplitude)?;
        finite(c.stroke_plane_angle_rad, F::StrokePlaneAngle)?;
        finite(c.stroke_offset_rad, F::StrokeOffset)?;
        finite(inputs.gust.horizontal_m_s, F::GustHorizontal)?;
        finite(inputs.gust.vertical_m_s, F::GustVertical)?;
        finite(inputs.external.force_x_n, F::ExternalForceX)?;
        finite(inputs.external.force_z_n, F::ExternalForceZ)?;
        finite(inputs.external.moment_n_m, F::ExternalMoment)
    };
    checks().err()
}

/// `Err(field)` when `value` is NaN or infinite.
#[inline(always)]
fn finite<T: Real>(value: T, field: ParamField) -> Result<(), ParamField> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(field)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{ModelOptions, Params};

    fn hover<T: Real>() -> (Model<T>, Inputs<T>) {
        let mut params = Params::<T>::drosophila();
        params.options = ModelOptions::FIRMWARE;
        let model = Model::new(params).unwrap();
        let trim = model.trim().unwrap();
        (model, Inputs::with_controls(trim.controls))
    }

    fn memo_changes_nothing<T: Real>() {
        let (model, mut inputs) = hover::<T>();
        let dt = T::one() / (T::of(40.0) * inputs.controls.frequency_hz);
        let mut with_memo = State {
            q_rad_s: T::of(1.0),
            u_m_s: T::of(0.05),
            phase_rad: T::of(6.2),
            ..State::default()
        };
        let mut without = with_memo;
        let mut memo = KinematicsMemo::default();
        for k in 0..300 {
            // A control change part-way and a shorter step now and then.
            if k == 150 {
                inputs.controls.stroke_offset_rad += T::of(0.01);
            }
            let h = if k % 37 == 0 { dt * T::of(0.5) } else { dt };
            step_with_memo(
                &model,
                Fidelity::TimeResolved,
                &mut with_memo,
                &inputs,
                h,
                &mut memo,
                None,
            )
            .unwrap();
            model
                .step(Fidelity::TimeResolved, &mut without, &inputs, h)
                .unwrap();
            assert_eq!(with_memo.to_array(), without.to_array(), "step {k}");
        }
    }

    /// The arguments of a check as one list `(dt, state, controls, gust,
    /// external loads)`.
    fn arguments_from(v: &[f64; 17]) -> (State<f64>, Inputs<f64>, f64) {
        let state = State {
            u_m_s: v[1],
            w_m_s: v[2],
            q_rad_s: v[3],
            theta_rad: v[4],
            x_m: v[5],
            z_m: v[6],
            phase_rad: v[7],
        };
        let mut inputs = Inputs::with_controls(crate::kinematics::Controls::from_array([
            v[8], v[9], v[10], v[11],
        ]));
        inputs.gust.horizontal_m_s = v[12];
        inputs.gust.vertical_m_s = v[13];
        inputs.external.force_x_n = v[14];
        inputs.external.force_z_n = v[15];
        inputs.external.moment_n_m = v[16];
        (state, inputs, v[0])
    }

    #[test]
    fn the_fast_check_accepts_exactly_what_the_full_one_does() {
        let (_, hover) = hover::<f64>();
        let c = hover.controls.to_array();
        let good = [
            1e-4, 0.1, -0.2, 1.0, 0.3, 2.0, -1.0, 6.0, c[0], c[1], c[2], c[3], 0.5, -0.5, 1e-6,
            -1e-6, 1e-9,
        ];
        let (state, inputs, dt) = arguments_from(&good);
        assert!(admissible(&state, &inputs, dt));
        assert_eq!(check(&state, &inputs, dt), Ok(()));
        let half_pi = core::f64::consts::FRAC_PI_2;
        let odd = [
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            0.0,
            -0.0,
            -1e-12,
            half_pi,
            -half_pi,
            half_pi + 1e-12,
            -half_pi - 1e-12,
            1e300,
        ];
        for field in 0..good.len() {
            for value in odd {
                let mut v = good;
                v[field] = value;
                let (state, inputs, dt) = arguments_from(&v);
                let full = first_refusal(&state, &inputs, dt);
                assert_eq!(
                    admissible(&state, &inputs, dt),
                    full.is_ok(),
                    "{field} {value}"
                );
                assert_eq!(check(&state, &inputs, dt), full, "{field} {value}");
            }
        }
        assert!(!all_finite(&[0.0, f64::NAN]) && !all_finite(&[f64::INFINITY, 1.0]));
        assert!(all_finite(&[-0.0, f64::MAX, -f64::MAX, f64::MIN_POSITIVE]));
    }

    #[test]
    fn the_time_resolved_memo_changes_no_bit() {
        memo_changes_nothing::<f32>();
        memo_changes_nothing::<f64>();
    }

    #[test]
    fn sin_cos_near_is_within_a_few_roundings() {
        let mut worst64 = 0.0f64;
        let mut worst32 = 0.0f64;
        for i in 0..=600 {
            let base = -3.0 + 0.01 * f64::from(i);
            let (base32, near32) = (base as f32, crate::fastmath::sin_cos(base as f32));
            let near64 = crate::fastmath::sin_cos(base);
            for j in -40..=40 {
                let x = base + 0.3 * f64::from(j) / 40.0 + 1e-9;
                let (s, c) = sin_cos_near(base, near64, x);
                worst64 = worst64
                    .max((s - libm::sin(x)).abs())
                    .max((c - libm::cos(x)).abs());
                let x32 = x as f32;
                let (s, c) = sin_cos_near(base32, near32, x32);
                let exact = f64::from(x32);
                worst32 = worst32
                    .max((f64::from(s) - libm::sin(exact)).abs())
                    .max((f64::from(c) - libm::cos(exact)).abs());
            }
        }
        assert!(worst64 < 4e-16, "f64 {worst64:e}");
        assert!(worst32 < 4e-7, "f32 {worst32:e}");
        // Farther than 0.3 rad: sin_cos itself.
        assert_eq!(
            sin_cos_near(0.0, (0.0, 1.0), 1.0f64),
            crate::fastmath::sin_cos(1.0)
        );
    }

    #[test]
    fn floor_of_is_floor() {
        let mut x = 1e-30f64;
        while x < 1e10 {
            for v in [x, -x, x + 0.5, x.next_up(), (x as f32).into()] {
                assert_eq!(floor_of(v).to_bits(), v.floor().to_bits(), "{v:e}");
                let v32 = v as f32;
                assert_eq!(floor_of(v32).to_bits(), v32.floor().to_bits(), "{v32:e}");
            }
            x *= 1.07;
        }
        for v in [
            0.0f64,
            -0.0,
            0.999_999_999_999_999_9,
            4_194_303.5,
            4_194_304.0,
        ] {
            assert_eq!(floor_of(v).to_bits(), v.floor().to_bits(), "{v:e}");
        }
        assert!(floor_of(f64::NAN).is_nan());
    }
}
