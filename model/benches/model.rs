//! Benchmarks of the model: one right-hand side, one wingbeat, the atlas trim at 5 m/s
//! (ξ = 1, Σ = 0) on one core and the local trim, the 27-case grid
//! {2, 5, 8} m/s × ξ {1, 2, 3} × Σ {0, 45, 90}° and the paper's 105-case study
//! ({2, 5, 8} m/s × ξ 1:3:0.5 × Σ 0:90:15°) on all cores.
//! Targets on the 2-core machine: one atlas trim ≤ 0.5 s on one core, the paper ≤ 30 s.

use std::hint::black_box;
use std::time::Duration;

use batwing_model::orbit::FlightCase;
use batwing_model::sweep::{sweep, SweepGrid};
use batwing_model::trim::{trim_with, TrimMethod, TrimOptions};
use batwing_model::{FlightState, Params, WingBody, WingCommand};
use criterion::{criterion_group, criterion_main, Criterion};

fn benches(c: &mut Criterion) {
    let model = WingBody::new(Params::default());
    let cmd = WingCommand {
        frequency_hz: 9.0,
        pitch_phase: 0.1,
        pitch_offset: 0.25,
        twist_ratio: 1.0,
        fold_amplitude: 0.0,
    };
    let mut state = FlightState::default();
    state.body.vx = 5.0;
    state.body.pitch = 0.1;
    c.bench_function("rhs", |b| {
        b.iter(|| model.derivative(black_box(&cmd), black_box(&state)))
    });
    let steps = model.params().steps_per_wingbeat;
    let h = 1.0 / (cmd.frequency_hz * steps as f64);
    c.bench_function("wingbeat", |b| {
        b.iter(|| model.integrate_steps(black_box(&cmd), black_box(&state), h, steps))
    });

    let mut g = c.benchmark_group("trim");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    let one_core = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let serial = TrimOptions {
        parallel: false,
        ..TrimOptions::default()
    };
    let case = FlightCase::level(5.0, 1.0, 0.0);
    g.bench_function("atlas_trim_5ms_flat_one_core", |b| {
        b.iter(|| one_core.install(|| trim_with(&model, &case, &serial, &[]).unwrap()))
    });
    let local = TrimOptions {
        method: TrimMethod::Local,
        ..TrimOptions::default()
    };
    g.bench_function("local_trim_5ms_flat", |b| {
        b.iter(|| trim_with(&model, &case, &local, &[]).unwrap())
    });
    let opts = TrimOptions::default();
    let degrees = |v: &[f64]| v.iter().map(|d: &f64| d.to_radians()).collect::<Vec<_>>();
    let grid = SweepGrid {
        speeds: vec![2.0, 5.0, 8.0],
        twists: vec![1.0, 2.0, 3.0],
        folds: degrees(&[0.0, 45.0, 90.0]),
    };
    g.measurement_time(Duration::from_secs(60));
    g.bench_function("grid_27", |b| {
        b.iter(|| sweep(&model, &grid, &opts, &|_| {}).unwrap())
    });
    let paper = SweepGrid {
        speeds: vec![2.0, 5.0, 8.0],
        twists: vec![1.0, 1.5, 2.0, 2.5, 3.0],
        folds: degrees(&[0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0]),
    };
    g.measurement_time(Duration::from_secs(200));
    g.bench_function("paper_105", |b| {
        b.iter(|| sweep(&model, &paper, &opts, &|_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(model_benches, benches);
criterion_main!(model_benches);
