//! Speed of the core's hot paths: one force evaluation and one RK4 step of
//! each fidelity, blade-element (8, 3 and 4 Gauss-Jacobi stations) and
//! lumped, in `f32` and `f64`, and the averaged step as a running
//! `Simulation` takes it (node frames kept between steps), with and without
//! the haltere loop.
//!
//! Run: `cargo bench -p dipteran-core --bench core` (criterion prints the
//! median estimate of each; see README "Performance").
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion};
use dipteran_core::haltere::DROSOPHILA_RATE_GAIN_S;
use dipteran_core::{
    Disturbances, Fidelity, HaltereConfig, Inputs, Model, Params, Real, Simulation, SpanModel,
    SpanRule, State,
};

fn setup<T: Real>(span: SpanModel) -> (Model<T>, Inputs<T>, State<T>) {
    let mut params = Params::<T>::drosophila();
    params.options.span = span;
    let model = Model::new(params).unwrap();
    let trim = model.trim().unwrap();
    let state = State {
        u_m_s: T::of(0.01),
        w_m_s: T::of(-0.005),
        q_rad_s: T::of(0.5),
        theta_rad: T::of(0.01),
        phase_rad: T::of(1.0),
        ..State::default()
    };
    (model, Inputs::with_controls(trim.controls), state)
}

fn bench_type<T: Real>(c: &mut Criterion, type_name: &str) {
    let spans = [
        (
            "blade8",
            SpanModel::BladeElement {
                stations: 8,
                rule: SpanRule::GaussJacobi,
            },
        ),
        // 3 stations (ModelOptions::FIRMWARE) against the lane-aligned 4.
        (
            "blade3",
            SpanModel::BladeElement {
                stations: 3,
                rule: SpanRule::GaussJacobi,
            },
        ),
        (
            "blade4",
            SpanModel::BladeElement {
                stations: 4,
                rule: SpanRule::GaussJacobi,
            },
        ),
        ("lumped", SpanModel::Lumped),
    ];
    for (span_name, span) in spans {
        let (model, inputs, state) = setup::<T>(span);
        let dt_flapping = T::one() / (T::of(40.0) * inputs.controls.frequency_hz);
        let mut group = c.benchmark_group(format!("{type_name}/{span_name}"));
        group.bench_function(BenchmarkId::new("forces", "time-resolved"), |b| {
            b.iter(|| {
                model.forces(
                    Fidelity::TimeResolved,
                    black_box(&state),
                    black_box(&inputs),
                )
            })
        });
        group.bench_function(BenchmarkId::new("rk4_step", "time-resolved"), |b| {
            b.iter(|| {
                let mut s = *black_box(&state);
                model
                    .step(
                        Fidelity::TimeResolved,
                        &mut s,
                        black_box(&inputs),
                        dt_flapping,
                    )
                    .unwrap();
                s
            })
        });
        group.bench_function(BenchmarkId::new("forces", "averaged"), |b| {
            b.iter(|| model.forces(Fidelity::Averaged, black_box(&state), black_box(&inputs)))
        });
        group.bench_function(BenchmarkId::new("rk4_step", "averaged"), |b| {
            b.iter(|| {
                let mut s = *black_box(&state);
                model
                    .step(Fidelity::Averaged, &mut s, black_box(&inputs), T::of(1e-3))
                    .unwrap();
                s
            })
        });
        // As a running simulation steps (the firmware's and the C ABI's
        // use): the node frames kept between steps while the controls
        // hold, and with the haltere loop commanding the stroke offset.
        for (name, haltere) in [
            ("simulation_no_haltere", HaltereConfig::off()),
            (
                "simulation_haltere",
                HaltereConfig::pitch_rate(T::of(DROSOPHILA_RATE_GAIN_S)),
            ),
        ] {
            let mut sim = Simulation::new(
                model.clone(),
                Fidelity::Averaged,
                haltere,
                state,
                T::of(1e-3),
            )
            .unwrap();
            sim.step(&Disturbances::default(), T::of(1e-3)).unwrap();
            group.bench_function(BenchmarkId::new("rk4_step_averaged", name), |b| {
                b.iter_batched_ref(
                    || sim.clone(),
                    |running| {
                        running
                            .step(black_box(&Disturbances::default()), T::of(1e-3))
                            .unwrap()
                    },
                    BatchSize::SmallInput,
                )
            });
        }
        group.finish();
    }
}

fn benches(c: &mut Criterion) {
    println!(
        "element lanes on this machine: {}",
        dipteran_core::lanes::element_lanes()
    );
    bench_type::<f64>(c, "f64");
    bench_type::<f32>(c, "f32");
}

criterion_group! {
    name = core;
    config = Criterion::default()
        .sample_size(30)
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_secs(1));
    targets = benches
}
criterion_main!(core);
