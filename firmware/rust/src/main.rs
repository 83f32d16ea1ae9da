//! The dipteran core on an emulated Cortex-M4F (QEMU `mps2-an386` or
//! `netduinoplus2`), `f32`, no allocator, output over semihosting.
//!
//! 1. The reference scenario of `firmware/scenario.rs` (averaged model at
//!    1 kHz with haltere feedback, time-resolved model at 40 steps per
//!    wingbeat): the test suite compares these lines with the host `f32`
//!    run to the bit.
//! 2. The scenario's stack high-water mark, as a `# ` line (the stack is
//!    painted at start-up and scanned after the scenario).
//! 3. With the cargo feature `bench` only (a separate image, built by
//!    `firmware/bench.sh`; the firmware a user flashes carries none of it):
//!    measurements, as `# ` lines: SysTick ticks per RK4 step (with QEMU's
//!    `-icount shift=0` one instruction takes 1 ns of virtual time and the
//!    25 MHz SysTick of mps2-an386 ticks every 40 instructions; a
//!    calibration loop of known length checks it), a step's own stack, and
//!    the stack high-water mark of scenario and benchmark together.
//!
//! Exits through semihosting with status 0, or 1 if anything failed.
#![no_std]
#![no_main]

use core::fmt::Write;
#[cfg(feature = "bench")]
use cortex_m::peripheral::{syst::SystClkSource, SYST};
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
#[cfg(feature = "bench")]
use dipteran_core::{Fidelity, Inputs, Params, PhaseRule, SpanModel, State};
use dipteran_core::{HaltereConfig, Model};

// The firmware runs the scenario's parts itself (`run_scenario`), its
// set-up from the crate compiled for size.
use dipteran_firmware_setup::scenario;

/// A line-buffered semihosting writer (one host call per line). The
/// buffer is static: the scenario's deepest step runs below `main`'s frame.
struct Out {
    host: Option<hio::HostStream>,
    buffer: &'static mut [u8],
    len: usize,
}

impl Out {
    #[inline(never)]
    fn flush(&mut self) {
        if let (Some(host), Some(bytes)) = (self.host.as_mut(), self.buffer.get(..self.len)) {
            let _ = host.write_all(bytes);
        }
        self.len = 0;
    }
}

impl Out {
    /// Appends `text` (a line goes out at its `\n`).
    #[inline(never)]
    fn text(&mut self, text: &str) -> &mut Self {
        let _ = self.write_str(text);
        self
    }

    /// Appends `n` in decimal (as `{}` would, without `core::fmt`).
    #[inline(never)]
    fn number(&mut self, n: u32) -> &mut Self {
        let _ = scenario::decimal(self, n);
        self
    }

    /// Appends a `usize` in decimal (a stack depth: far below `u32::MAX`).
    fn size(&mut self, n: usize) -> &mut Self {
        self.number(u32::try_from(n).unwrap_or(u32::MAX))
    }
}

impl Write for Out {
    // One copy: the output is not on any measured path.
    #[inline(never)]
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for &b in s.as_bytes() {
            if let Some(slot) = self.buffer.get_mut(self.len) {
                *slot = b;
                self.len += 1;
            }
            if b == b'\n' || self.len == self.buffer.len() {
                self.flush();
            }
        }
        Ok(())
    }
}

const PAINT: u32 = 0x5AA5_C33C;

extern "C" {
    static mut __sheap: u32;
    static _stack_start: u32;
}

/// Paints the free stack with a pattern: from the end of .bss up to a few
/// words below this function's own frame.
#[inline(never)]
fn paint_stack() {
    let bottom = core::ptr::addr_of_mut!(__sheap);
    let here = cortex_m::register::msp::read() as usize;
    let mut p = bottom;
    while (p as usize) + 32 < here {
        // SAFETY: between the end of .bss and the live stack: unused RAM.
        unsafe {
            core::ptr::write_volatile(p, PAINT);
            p = p.add(1);
        }
    }
}

/// The lowest address ever written below the painted stack.
fn lowest_written() -> usize {
    let bottom = core::ptr::addr_of_mut!(__sheap);
    let top = core::ptr::addr_of!(_stack_start) as usize;
    let mut p = bottom;
    // SAFETY: reads of RAM between the end of .bss and the stack top.
    unsafe {
        while (p as usize) < top && core::ptr::read_volatile(p) == PAINT {
            p = p.add(1);
        }
    }
    p as usize
}

/// Bytes of stack ever used since the last painting: from the top down to
/// the lowest overwritten word.
fn stack_high_water() -> usize {
    core::ptr::addr_of!(_stack_start) as usize - lowest_written()
}

#[cfg(feature = "bench")]
/// Stack bytes of one `Simulation::step` on its own: the free stack below
/// this frame is painted, one step taken, and the depth of the lowest
/// overwritten word below this frame's stack pointer returned (an upper
/// bound by the painter's margin, under 64 bytes).
#[inline(never)]
fn step_stack_bytes(sim: &mut dipteran_core::Simulation<f32>) -> Option<usize> {
    let here = cortex_m::register::msp::read() as usize;
    paint_stack();
    step_once(sim)?;
    Some(here.saturating_sub(lowest_written()))
}

#[cfg(feature = "bench")]
#[inline(never)]
fn step_once(sim: &mut dipteran_core::Simulation<f32>) -> Option<()> {
    let dt = sim.internal_step_s();
    sim.step(&Default::default(), dt).ok()
}

#[cfg(feature = "bench")]
fn ticks_since(start: u32) -> u32 {
    start.wrapping_sub(SYST::get_current()) & 0x00FF_FFFF
}

#[cfg(feature = "bench")]
/// A loop of exactly `2 * n + 3` instructions (SysTick calibration).
#[inline(never)]
fn known_loop(n: u32) {
    // SAFETY: a pure register loop.
    unsafe {
        core::arch::asm!(
            "2:",
            "subs {n}, {n}, #1",
            "bne 2b",
            n = inout(reg) n => _,
            options(nomem, nostack),
        );
    }
}

#[cfg(feature = "bench")]
/// Mean SysTick ticks per step of `steps` steps of `fidelity`.
fn measure(
    model: &Model<f32>,
    fidelity: Fidelity,
    inputs: &Inputs<f32>,
    start: State<f32>,
    dt: f32,
    steps: u32,
) -> Option<u32> {
    let mut state = start;
    let t0 = SYST::get_current();
    // An opaque count: the loop stays a loop (not 20 or 200 inlined steps).
    for _ in 0..core::hint::black_box(steps) {
        model.step(fidelity, &mut state, inputs, dt).ok()?;
    }
    Some(ticks_since(t0) / steps)
}

#[cfg(feature = "bench")]
/// `Simulation::step` averaged with the haltere off: the controls hold
/// still, so the node frames are computed once (cached) for all steps.
#[inline(never)]
fn simulation_without_haltere(out: &mut Out, model: &Model<f32>) -> Option<()> {
    let mut sim = dipteran_core::Simulation::new(
        dipteran_firmware_setup::model(*model.params()).ok()?,
        Fidelity::Averaged,
        HaltereConfig::off(),
        State {
            q_rad_s: 1.0,
            u_m_s: 0.05,
            ..State::default()
        },
        1e-3,
    )
    .ok()?;
    let none = Default::default();
    sim.step(&none, 1e-3).ok()?;
    // An opaque count: the loop is not unrolled into 20 calls (flash).
    let steps = core::hint::black_box(20u32);
    let t0 = SYST::get_current();
    for _ in 0..steps {
        sim.step(&none, 1e-3).ok()?;
    }
    let ticks = ticks_since(t0);
    out.text("# ticks_per_step simulation_averaged_no_haltere be3 ")
        .number(ticks / steps)
        .text("\n");
    Some(())
}

#[cfg(feature = "bench")]
#[inline(never)]
fn bench(out: &mut Out) -> Option<()> {
    // One SysTick tick per 40 instructions under -icount shift=0 on
    // mps2-an386 (25 MHz): check with a loop of known length.
    let n = 100_000;
    let t0 = SYST::get_current();
    known_loop(n);
    let ticks = ticks_since(t0);
    out.text("# calibration ")
        .number(2 * n + 3)
        .text(" instructions ")
        .number(ticks)
        .text(" ticks\n");
    for (name, span) in [
        (
            "be8",
            SpanModel::BladeElement {
                stations: 8,
                rule: dipteran_core::SpanRule::GaussJacobi,
            },
        ),
        // ModelOptions::FIRMWARE's span: 3 Gauss-Jacobi stations.
        (
            "be3",
            SpanModel::BladeElement {
                stations: 3,
                rule: dipteran_core::SpanRule::GaussJacobi,
            },
        ),
        ("lumped", SpanModel::Lumped),
    ] {
        let mut params = Params::<f32>::drosophila();
        params.options.phase = PhaseRule::FIRMWARE;
        params.options.span = span;
        let model = dipteran_firmware_setup::model(params).ok()?;
        let trim = model.trim().ok()?;
        let inputs = Inputs::with_controls(trim.controls);
        let perturbed = State {
            q_rad_s: 1.0,
            u_m_s: 0.05,
            ..State::default()
        };
        let averaged = measure(&model, Fidelity::Averaged, &inputs, perturbed, 1e-3, 20)?;
        out.text("# ticks_per_step averaged ")
            .text(name)
            .text(" ")
            .number(averaged)
            .text("\n");
        let dt = 1.0 / (40.0 * trim.controls.frequency_hz);
        let flapping = measure(&model, Fidelity::TimeResolved, &inputs, perturbed, dt, 200)?;
        out.text("# ticks_per_step time_resolved ")
            .text(name)
            .text(" ")
            .number(flapping)
            .text("\n");
    }
    // Where a step's instructions go: the pieces, per call.
    {
        use core::hint::black_box;
        let mut params = Params::<f32>::drosophila();
        params.options.phase = PhaseRule::FIRMWARE;
        let model = dipteran_firmware_setup::model(params).ok()?;
        let trim = model.trim().ok()?;
        let inputs = Inputs::with_controls(trim.controls);
        let state = State {
            q_rad_s: 1.0,
            u_m_s: 0.05,
            ..State::default()
        };
        // Not inlined: one copy of the loop and the line, each piece a call
        // through `f`.
        #[inline(never)]
        fn per_call(out: &mut Out, name: &str, f: &mut dyn FnMut(f32)) -> Option<()> {
            let n = 100u32;
            let t0 = SYST::get_current();
            for k in 0..n {
                f(black_box(0.0613 * k as f32 + 0.01));
            }
            let ticks_x100 = ticks_since(t0) * 100 / n;
            out.text("# ticks_per_call ")
                .text(name)
                .text(" ")
                .number(ticks_x100)
                .text("\n");
            Some(())
        }
        per_call(out, "averaged_forces_be8_x100", &mut |_| {
            black_box(model.averaged_forces(black_box(&state), &inputs));
        })?;
        per_call(out, "forces_at_phase_be8_x100", &mut |psi| {
            black_box(model.forces_at_phase(black_box(&state), &inputs, psi));
        })?;
        per_call(out, "wing_state_x100", &mut |psi| {
            black_box(model.wing_state(&inputs.controls, psi));
        })?;
        per_call(out, "force_coefficients_x100", &mut |a| {
            black_box(dipteran_core::aerodynamics::force_coefficients(a));
        })?;
        per_call(out, "fastmath_sin_cos_x100", &mut |x| {
            black_box(dipteran_core::fastmath::sin_cos(x));
        })?;
        per_call(out, "fastmath_atan2_upper_x100", &mut |x| {
            black_box(dipteran_core::fastmath::atan2_upper(x, 0.3));
        })?;
        per_call(out, "fastmath_sqrt_f32_x100", &mut |x| {
            black_box(dipteran_core::fastmath::sqrt_f32(x + 1.0));
        })?;
        per_call(out, "loop_overhead_x100", &mut |x| {
            black_box(x);
        })?;
        // One time-resolved Model::step with ModelOptions::FIRMWARE (3
        // stations), to the instruction (the per-step lines are to 40).
        let mut firmware_params = Params::<f32>::drosophila();
        firmware_params.options = dipteran_core::ModelOptions::FIRMWARE;
        let firmware_model = dipteran_firmware_setup::model(firmware_params).ok()?;
        let firmware_trim = firmware_model.trim().ok()?;
        let firmware_inputs = Inputs::with_controls(firmware_trim.controls);
        let dt = 1.0 / (40.0 * firmware_trim.controls.frequency_hz);
        let mut stepped = state;
        per_call(out, "model_step_time_resolved_be3_x100", &mut |_| {
            let result =
                firmware_model.step(Fidelity::TimeResolved, &mut stepped, &firmware_inputs, dt);
            black_box(result).ok();
        })?;
    }
    // The haltere loop adds a negligible command per step; the simulation
    // wrapper (what the C ABI calls) adds the bookkeeping.
    let mut params = Params::<f32>::drosophila();
    params.options = dipteran_core::ModelOptions::FIRMWARE;
    let model = dipteran_firmware_setup::model(params).ok()?;
    let mut sim = dipteran_core::Simulation::new(
        model,
        Fidelity::Averaged,
        HaltereConfig::pitch_rate(0.02),
        State::default(),
        1e-3,
    )
    .ok()?;
    let t0 = SYST::get_current();
    for _ in 0..core::hint::black_box(20) {
        sim.step(&Default::default(), 1e-3).ok()?;
    }
    let ticks = ticks_since(t0);
    out.text("# ticks_per_step simulation_averaged_haltere be3 ")
        .number(ticks / 20)
        .text("\n");
    simulation_without_haltere(out, sim.model())?;
    // The step's own stack, averaged and time-resolved (FIRMWARE options).
    let step_stack = step_stack_bytes(&mut sim)?;
    out.text("# step_stack_bytes averaged ")
        .size(step_stack)
        .text("\n");
    // A second model of the same parameters (cheaper in flash than a clone).
    let model = dipteran_firmware_setup::model(*sim.model().params()).ok()?;
    let dt = 1.0 / (40.0 * sim.trim().controls.frequency_hz);
    let mut flapping = dipteran_core::Simulation::new(
        model,
        Fidelity::TimeResolved,
        HaltereConfig::pitch_rate(0.02),
        State::default(),
        dt,
    )
    .ok()?;
    let step_stack = step_stack_bytes(&mut flapping)?;
    out.text("# step_stack_bytes time_resolved ")
        .size(step_stack)
        .text("\n");
    // The time-resolved step as the simulation takes it (with its memos).
    let t0 = SYST::get_current();
    for _ in 0..200 {
        flapping.step(&Default::default(), dt).ok()?;
    }
    let ticks = ticks_since(t0);
    out.text("# ticks_per_step simulation_time_resolved_haltere be3 ")
        .number(ticks / 200)
        .text("\n");
    Some(())
}

/// The reference scenario, as `scenario::run` prints it: its set-up from
/// the crate compiled for size, and the averaged run's simulation in static
/// memory (built in a frame of its own that returns before the steps, it
/// then takes no stack while they run).
fn run_scenario(out: &mut Out) -> Result<(), scenario::ScenarioError> {
    let haltere = scenario::haltere::<f32>();
    let trim = trim_and_modes(out, haltere)?;
    scenario::averaged_steps(out, static_averaged_simulation(&trim, haltere)?)?;
    time_resolved_run(out, &trim, haltere)?;
    scenario::end(out)
}

/// Part 1 (`scenario::trim_and_modes`).
#[inline(never)]
fn trim_and_modes(
    out: &mut Out,
    haltere: HaltereConfig<f32>,
) -> Result<dipteran_core::Trim<f32>, scenario::ScenarioError> {
    let model = scenario_model()?;
    let trim = scenario::trim_line(out, &model)?;
    let linear = dipteran_analysis::LinearModel::of(&model, &trim);
    dipteran_firmware_setup::modes_lines(out, &linear, haltere)?;
    Ok(trim)
}

#[inline(never)]
fn static_averaged_simulation(
    trim: &dipteran_core::Trim<f32>,
    haltere: HaltereConfig<f32>,
) -> Result<&'static mut dipteran_core::Simulation<f32>, scenario::ScenarioError> {
    let model = scenario_model()?;
    static_simulation_of(model, trim, haltere)
}

/// The averaged simulation of `model` in static memory. Not inlined: its
/// temporaries are not on the stack while the model is built.
#[inline(never)]
fn static_simulation_of(
    model: Model<f32>,
    trim: &dipteran_core::Trim<f32>,
    haltere: HaltereConfig<f32>,
) -> Result<&'static mut dipteran_core::Simulation<f32>, scenario::ScenarioError> {
    let sim = scenario::averaged_simulation_of(model, trim, haltere)?;
    cortex_m::singleton!(: dipteran_core::Simulation<f32> = sim)
        .ok_or(scenario::ScenarioError::Core("averaged init"))
}

/// The scenario's model (`scenario::scenario_model`), built by the crate
/// compiled for size.
fn scenario_model() -> Result<Model<f32>, scenario::ScenarioError> {
    dipteran_firmware_setup::model(scenario::scenario_params())
        .map_err(|_| scenario::ScenarioError::Core("model"))
}

/// Part 3 (`scenario::time_resolved_run`).
#[inline(never)]
fn time_resolved_run(
    out: &mut Out,
    trim: &dipteran_core::Trim<f32>,
    haltere: HaltereConfig<f32>,
) -> Result<(), scenario::ScenarioError> {
    let model = scenario_model()?;
    scenario::time_resolved_flight(out, model, trim, haltere)
}

#[entry]
fn main() -> ! {
    paint_stack();
    let buffer = cortex_m::singleton!(: [u8; 256] = [0; 256]);
    let mut ok = buffer.is_some();
    let mut out = Out {
        host: hio::hstdout().ok(),
        buffer: match buffer {
            Some(buffer) => buffer,
            None => &mut [],
        },
        len: 0,
    };
    ok &= out.host.is_some();
    #[cfg(feature = "bench")]
    if let Some(mut peripherals) = cortex_m::Peripherals::take() {
        let syst = &mut peripherals.SYST;
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(0x00FF_FFFF);
        syst.clear_current();
        syst.enable_counter();
    } else {
        ok = false;
    }
    out.text("# f32\n");
    if let Err(e) = run_scenario(&mut out) {
        out.text("# scenario failed: ").text(e.message()).text("\n");
        ok = false;
    }
    // Before the benchmark, which repaints the stack to measure one step.
    out.text("# stack_high_water_scenario_bytes ")
        .size(stack_high_water())
        .text("\n");
    #[cfg(feature = "bench")]
    {
        if bench(&mut out).is_none() {
            out.text("# benchmark failed\n");
            ok = false;
        }
        out.text("# stack_high_water_bytes ")
            .size(stack_high_water())
            .text("\n");
    }
    out.flush();
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::bkpt();
    }
}

extern "C" {
    fn DefaultHandler();
}

/// The device interrupt vectors. The firmware enables no device interrupt
/// (SysTick is a core exception), so it needs none; cortex-m-rt asks for at
/// least one entry. Instead of its default of 240 entries (960 B of flash),
/// one: the default handler.
#[link_section = ".vector_table.interrupts"]
#[no_mangle]
static __INTERRUPTS: [unsafe extern "C" fn(); 1] = [DefaultHandler];

#[panic_handler]
fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::bkpt();
    }
}
