//! The reference scenario shared by the firmware (Rust: `firmware/rust`, C:
//! `firmware/c/scenario.h`) and the host tests (`tests/ffi_reference.rs`,
//! `tests/c/ffi_host.c`): every implementation prints the same lines, each
//! number as the 16 hex digits of its value widened to `double`, so the
//! outputs can be compared to the bit.
//!
//! 1. Default fly with the firmware phase rule (10 Gauss points per
//!    half-stroke, 1e-4 of the weight): trim (heave by `Phi`).
//!    Linearize about it; eigenvalues of `A` and of the haltere loop `A - B K`.
//! 2. Averaged model, 1 kHz, haltere on (`delta phi_off = -0.02 s * q`),
//!    from `q = 1 rad/s`: 1000 steps, a line every 100.
//! 3. Time-resolved model, 40 steps per wingbeat, the same haltere, from the
//!    periodic hover state at phase 0 (6 passes) plus `q += 1 rad/s`: 400
//!    steps (10 wingbeats), a line every 40.
//!
//! Included with `#[path]`/`include!`; needs only `core`, the core crate and
//! the analysis crate.

use core::fmt::Write;
use dipteran_analysis::LinearModel;
use dipteran_core::{Fidelity, HaltereConfig, Model, Params, PhaseRule, Real, Simulation, State};

/// Haltere pitch-rate gain of the scenario (s).
pub const RATE_GAIN_S: f64 = 0.02;
/// Averaged steps and the print interval.
pub const AVERAGED_STEPS: u32 = 1000;
/// Averaged print interval (steps).
pub const AVERAGED_EVERY: u32 = 100;
/// Time-resolved steps per wingbeat.
pub const STEPS_PER_BEAT: u32 = 40;
/// Time-resolved steps and the print interval.
pub const TIME_RESOLVED_STEPS: u32 = 400;
/// Time-resolved print interval (steps).
pub const TIME_RESOLVED_EVERY: u32 = 40;

/// Writes `n` in decimal, as `{}` would, without `core::fmt` (whose
/// machinery is a tenth of the firmware's flash).
#[inline(never)]
pub fn decimal(out: &mut dyn Write, n: u32) -> core::fmt::Result {
    // Digits from the lowest: u32::MAX has ten.
    let mut digits = [0u8; 10];
    let mut count = 0;
    let mut rest = n;
    for slot in digits.iter_mut() {
        *slot = (rest % 10) as u8;
        rest /= 10;
        count += 1;
        if rest == 0 {
            break;
        }
    }
    for &digit in digits.iter().take(count).rev() {
        let at = usize::from(digit);
        out.write_str(DIGITS.get(at..=at).unwrap_or("?"))?;
    }
    Ok(())
}

/// The hex digits, lower case (the first ten are the decimal ones).
const DIGITS: &str = "0123456789abcdef";

/// Writes a space and the 16 lower-case hex digits of `v` widened to
/// `f64` (as `" {:016x}"` of its bits would).
#[inline(never)]
fn hex<T: Real>(out: &mut dyn Write, v: T) -> core::fmt::Result {
    let bits = v.to_f64().to_bits();
    out.write_str(" ")?;
    for k in (0..16).rev() {
        let nibble = ((bits >> (4 * k)) & 0xf) as usize;
        out.write_str(DIGITS.get(nibble..=nibble).unwrap_or("?"))?;
    }
    Ok(())
}

fn state_line<T: Real>(out: &mut dyn Write, tag: &str, k: u32, s: &State<T>) -> core::fmt::Result {
    out.write_str(tag)?;
    out.write_str(" ")?;
    decimal(out, k)?;
    for v in [
        s.u_m_s,
        s.w_m_s,
        s.q_rad_s,
        s.theta_rad,
        s.x_m,
        s.z_m,
        s.phase_rad,
    ] {
        hex(out, v)?;
    }
    out.write_str("\n")
}

/// Why the scenario stopped (the line says where).
#[derive(Debug)]
pub enum ScenarioError {
    /// Writing failed.
    Write,
    /// The core refused (a bug: the scenario is valid).
    Core(&'static str),
}

impl ScenarioError {
    /// What failed.
    pub fn message(&self) -> &'static str {
        match self {
            ScenarioError::Write => "write",
            ScenarioError::Core(what) => what,
        }
    }
}

impl From<core::fmt::Error> for ScenarioError {
    fn from(_: core::fmt::Error) -> Self {
        ScenarioError::Write
    }
}

/// The scenario's parameters: the default fly with the firmware phase rule.
pub fn scenario_params<T: Real>() -> Params<T> {
    let mut params = Params::<T>::drosophila();
    params.options.phase = PhaseRule::FIRMWARE;
    params
}

/// The scenario's model, of [`scenario_params`]. The preset's quadratures
/// come from the tables computed at compile time (the same model as
/// `Model::new`), so the firmware carries no quadrature arithmetic.
pub fn scenario_model<T: Real>() -> Result<Model<T>, ScenarioError> {
    Model::new_tabulated(scenario_params()).map_err(|_| ScenarioError::Core("model"))
}

/// The scenario's haltere loop: pitch-rate feedback of [`RATE_GAIN_S`].
pub fn haltere<T: Real>() -> HaltereConfig<T> {
    HaltereConfig::pitch_rate(T::of(RATE_GAIN_S))
}

/// Runs the scenario in `T`, printing to `out`.
#[inline(never)]
pub fn run<T: Real>(out: &mut dyn Write) -> Result<(), ScenarioError> {
    let haltere = haltere::<T>();
    // Each part in its own frame, each building its own model: a model is
    // most of a microcontroller's stack, and it need not hold two at once.
    let trim = trim_and_modes(out, haltere)?;
    averaged_run(out, &trim, haltere)?;
    time_resolved_run(out, &trim, haltere)?;
    end(out)
}

/// The scenario's last line.
pub fn end(out: &mut dyn Write) -> Result<(), ScenarioError> {
    out.write_str("end\n")?;
    Ok(())
}

/// Part 1 of the scenario: trim, and the eigenvalues of the linear model
/// about it, open loop and with the (undelayed) haltere loop.
#[inline(never)]
pub fn trim_and_modes<T: Real>(
    out: &mut dyn Write,
    haltere: HaltereConfig<T>,
) -> Result<dipteran_core::Trim<T>, ScenarioError> {
    let model = scenario_model::<T>()?;
    let trim = trim_line(out, &model)?;
    modes_lines(out, &LinearModel::of(&model, &trim), haltere)?;
    Ok(trim)
}

/// The trim of `model`, printed as the `trim` line.
pub fn trim_line<T: Real>(
    out: &mut dyn Write,
    model: &Model<T>,
) -> Result<dipteran_core::Trim<T>, ScenarioError> {
    let trim = model.trim().map_err(|_| ScenarioError::Core("trim"))?;
    let c = &trim.controls;
    out.write_str("trim")?;
    for v in [
        c.frequency_hz,
        c.stroke_amplitude_rad,
        c.stroke_plane_angle_rad,
        c.stroke_offset_rad,
        trim.relative_residual,
    ] {
        hex(out, v)?;
    }
    out.write_str("\n")?;
    Ok(trim)
}

/// The `eig` and `eigh` lines: the eigenvalues of `linear`, open loop and
/// with `haltere`.
#[inline(never)]
pub fn modes_lines<T: Real>(
    out: &mut dyn Write,
    linear: &LinearModel<T>,
    haltere: HaltereConfig<T>,
) -> Result<(), ScenarioError> {
    for (tag, config) in [("eig", HaltereConfig::off()), ("eigh", haltere)] {
        // The eigenvalues of `closed_loop_modes`, without its eigenvectors
        // and classification (which the lines do not print).
        let eigenvalues = dipteran_analysis::modes::eigenvalues(&linear.closed_loop(&config).a)
            .map_err(|_| ScenarioError::Core("modes"))?;
        out.write_str(tag)?;
        for z in eigenvalues.iter() {
            hex(out, z.re)?;
            hex(out, z.im)?;
        }
        out.write_str("\n")?;
    }
    Ok(())
}

/// Part 2 of the scenario: the averaged model at 1 kHz, about the trim of
/// part 1 (what `Simulation::new` would compute again).
#[inline(never)]
pub fn averaged_run<T: Real>(
    out: &mut dyn Write,
    trim: &dipteran_core::Trim<T>,
    haltere: HaltereConfig<T>,
) -> Result<(), ScenarioError> {
    let mut sim = averaged_simulation(trim, haltere)?;
    averaged_steps(out, &mut sim)
}

/// The simulation part 2 flies, from `q = 1 rad/s` (firmware may keep it
/// in static memory: building it takes a second model's worth of stack).
pub fn averaged_simulation<T: Real>(
    trim: &dipteran_core::Trim<T>,
    haltere: HaltereConfig<T>,
) -> Result<Simulation<T>, ScenarioError> {
    averaged_simulation_of(scenario_model::<T>()?, trim, haltere)
}

/// [`averaged_simulation`] of a model built by the caller.
pub fn averaged_simulation_of<T: Real>(
    model: Model<T>,
    trim: &dipteran_core::Trim<T>,
    haltere: HaltereConfig<T>,
) -> Result<Simulation<T>, ScenarioError> {
    let initial = State {
        q_rad_s: T::one(),
        ..State::default()
    };
    Simulation::with_trim(
        model,
        *trim,
        Fidelity::Averaged,
        haltere,
        initial,
        T::of(1e-3),
    )
    .map_err(|_| ScenarioError::Core("averaged init"))
}

/// The steps and lines of part 2, on the simulation of
/// [`averaged_simulation`].
pub fn averaged_steps<T: Real>(
    out: &mut dyn Write,
    sim: &mut Simulation<T>,
) -> Result<(), ScenarioError> {
    let none = Default::default();
    for k in 1..=AVERAGED_STEPS {
        sim.step(&none, sim.internal_step_s())
            .map_err(|_| ScenarioError::Core("averaged step"))?;
        if k % AVERAGED_EVERY == 0 {
            state_line(out, "avg", k, sim.state())?;
        }
    }
    Ok(())
}

/// Part 3 of the scenario: the time-resolved model, 40 steps per wingbeat.
#[inline(never)]
pub fn time_resolved_run<T: Real>(
    out: &mut dyn Write,
    trim: &dipteran_core::Trim<T>,
    haltere: HaltereConfig<T>,
) -> Result<(), ScenarioError> {
    time_resolved_flight(out, scenario_model::<T>()?, trim, haltere)
}

/// Part 3 with a model built by the caller. Not inlined: the simulation is
/// not yet on the stack while the model is built.
#[inline(never)]
pub fn time_resolved_flight<T: Real>(
    out: &mut dyn Write,
    model: Model<T>,
    trim: &dipteran_core::Trim<T>,
    haltere: HaltereConfig<T>,
) -> Result<(), ScenarioError> {
    let none = Default::default();
    let dt = T::one() / (T::of(f64::from(STEPS_PER_BEAT)) * trim.controls.frequency_hz);
    let mut sim = Simulation::with_trim(
        model,
        *trim,
        Fidelity::TimeResolved,
        haltere,
        State::default(),
        dt,
    )
    .map_err(|_| ScenarioError::Core("time-resolved init"))?;
    let inputs = dipteran_core::Inputs::with_controls(sim.trim().controls);
    let mut start = sim
        .model()
        .periodic_hover_state(&inputs, T::zero(), STEPS_PER_BEAT, 6)
        .map_err(|_| ScenarioError::Core("periodic hover"))?;
    state_line(out, "orbit", 0, &start)?;
    start.q_rad_s += T::one();
    sim.set_state(start)
        .map_err(|_| ScenarioError::Core("set state"))?;
    for k in 1..=TIME_RESOLVED_STEPS {
        sim.step(&none, sim.internal_step_s())
            .map_err(|_| ScenarioError::Core("time-resolved step"))?;
        if k % TIME_RESOLVED_EVERY == 0 {
            state_line(out, "tr", k, sim.state())?;
        }
    }
    Ok(())
}
