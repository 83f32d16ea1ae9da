//! The dipteran core on an emulated Cortex-M4F (QEMU `mps2-an386` or
//! `netduinoplus2`), `f32`, no allocator, output over semihosting.
//!
//! 1. The reference scenario of `firmware/scenario.rs` (averaged model at
//!    1 kHz with haltere feedback, time-resolved model at 40 steps per
//!    wingbeat): the test suite compares these lines with the host `f32`
//!    run to the bit.
//! 2. Measurements, as `# ` lines: SysTick ticks per RK4 step (with QEMU's
//!    `-icount shift=0` one instruction takes 1 ns of virtual time and the
//!    25 MHz SysTick of mps2-an386 ticks every 40 instructions; a
//!    calibration loop of known length checks it), and the stack high-water
//!    mark (the stack is painted at start-up and scanned at the end).
//!
//! Exits through semihosting with status 0, or 1 if anything failed.
#![no_std]
#![no_main]

use core::fmt::Write;
use cortex_m::peripheral::{syst::SystClkSource, SYST};
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
use dipteran_core::{Fidelity, HaltereConfig, Inputs, Model, Params, PhaseRule, SpanModel, State};

#[path = "../../scenario.rs"]
mod scenario;

/// A line-buffered semihosting writer (one host call per line).
struct Out {
    host: Option<hio::HostStream>,
    buffer: [u8; 256],
    len: usize,
}

impl Out {
    fn flush(&mut self) {
        if let (Some(host), Some(bytes)) = (self.host.as_mut(), self.buffer.get(..self.len)) {
            let _ = host.write_all(bytes);
        }
        self.len = 0;
    }
}

impl Write for Out {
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

#[inline(never)]
fn step_once(sim: &mut dipteran_core::Simulation<f32>) -> Option<()> {
    let dt = sim.internal_step_s();
    sim.step(&Default::default(), dt).ok()
}

fn ticks_since(start: u32) -> u32 {
    start.wrapping_sub(SYST::get_current()) & 0x00FF_FFFF
}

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
    for _ in 0..steps {
        model.step(fidelity, &mut state, inputs, dt).ok()?;
    }
    Some(ticks_since(t0) / steps)
}

/// `Simulation::step` averaged with the haltere off: the controls hold
/// still, so the node frames are computed once (cached) for all steps.
#[inline(never)]
fn simulation_without_haltere(out: &mut Out, model: &Model<f32>) -> Option<()> {
    let mut sim = dipteran_core::Simulation::new(
        model.clone(),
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
    writeln!(
        out,
        "# ticks_per_step simulation_averaged_no_haltere be3 {}",
        ticks_since(t0) / steps
    )
    .ok()
}

#[inline(never)]
fn bench(out: &mut Out) -> Option<()> {
    // One SysTick tick per 40 instructions under -icount shift=0 on
    // mps2-an386 (25 MHz): check with a loop of known length.
    let n = 100_000;
    let t0 = SYST::get_current();
    known_loop(n);
    let ticks = ticks_since(t0);
    writeln!(
        out,
        "# calibration {} instructions {ticks} ticks",
        2 * n + 3
    )
    .ok()?;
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
        let model = Model::new_tabulated(params).ok()?;
        let trim = model.trim().ok()?;
        let inputs = Inputs::with_controls(trim.controls);
        let perturbed = State {
            q_rad_s: 1.0,
            u_m_s: 0.05,
            ..State::default()
        };
        let averaged = measure(&model, Fidelity::Averaged, &inputs, perturbed, 1e-3, 20)?;
        writeln!(out, "# ticks_per_step averaged {name} {averaged}").ok()?;
        let dt = 1.0 / (40.0 * trim.controls.frequency_hz);
        let flapping = measure(&model, Fidelity::TimeResolved, &inputs, perturbed, dt, 200)?;
        writeln!(out, "# ticks_per_step time_resolved {name} {flapping}").ok()?;
    }
    // Where a step's instructions go: the pieces, per call.
    {
        use core::hint::black_box;
        let mut params = Params::<f32>::drosophila();
        params.options.phase = PhaseRule::FIRMWARE;
        let model = Model::new_tabulated(params).ok()?;
        let trim = model.trim().ok()?;
        let inputs = Inputs::with_controls(trim.controls);
        let state = State {
            q_rad_s: 1.0,
            u_m_s: 0.05,
            ..State::default()
        };
        let n = 100u32;
        let per_call = |out: &mut Out, name: &str, f: &mut dyn FnMut(f32)| -> Option<()> {
            let t0 = SYST::get_current();
            for k in 0..n {
                f(black_box(0.0613 * k as f32 + 0.01));
            }
            writeln!(out, "# ticks_per_call {name} {}", ticks_since(t0) * 100 / n).ok()
        };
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
    }
    // The haltere loop adds a negligible command per step; the simulation
    // wrapper (what the C ABI calls) adds the bookkeeping.
    let mut params = Params::<f32>::drosophila();
    params.options = dipteran_core::ModelOptions::FIRMWARE;
    let model = Model::new_tabulated(params).ok()?;
    let mut sim = dipteran_core::Simulation::new(
        model,
        Fidelity::Averaged,
        HaltereConfig::pitch_rate(0.02),
        State::default(),
        1e-3,
    )
    .ok()?;
    let t0 = SYST::get_current();
    for _ in 0..20 {
        sim.step(&Default::default(), 1e-3).ok()?;
    }
    writeln!(
        out,
        "# ticks_per_step simulation_averaged_haltere be3 {}",
        ticks_since(t0) / 20
    )
    .ok()?;
    simulation_without_haltere(out, sim.model())?;
    // The step's own stack, averaged and time-resolved (FIRMWARE options).
    let step_stack = step_stack_bytes(&mut sim)?;
    writeln!(out, "# step_stack_bytes averaged {step_stack}").ok()?;
    let model = sim.model().clone();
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
    writeln!(out, "# step_stack_bytes time_resolved {step_stack}").ok()?;
    Some(())
}

#[entry]
fn main() -> ! {
    paint_stack();
    let mut out = Out {
        host: hio::hstdout().ok(),
        buffer: [0; 256],
        len: 0,
    };
    let mut ok = out.host.is_some();
    if let Some(mut peripherals) = cortex_m::Peripherals::take() {
        let syst = &mut peripherals.SYST;
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(0x00FF_FFFF);
        syst.clear_current();
        syst.enable_counter();
    } else {
        ok = false;
    }
    let _ = writeln!(out, "# f32");
    if let Err(e) = scenario::run::<f32>(&mut out) {
        let _ = writeln!(out, "# scenario failed: {}", e.message());
        ok = false;
    }
    // Before the benchmark, which repaints the stack to measure one step.
    let _ = writeln!(
        out,
        "# stack_high_water_scenario_bytes {}",
        stack_high_water()
    );
    if bench(&mut out).is_none() {
        let _ = writeln!(out, "# benchmark failed");
        ok = false;
    }
    let _ = writeln!(out, "# stack_high_water_bytes {}", stack_high_water());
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

#[panic_handler]
fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::bkpt();
    }
}
