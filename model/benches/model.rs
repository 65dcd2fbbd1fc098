//! Benchmarks of the model: one right-hand side, one wingbeat, one trim at 5 m/s
//! (ξ = 1, Σ = 0) and the 27-case grid {2, 5, 8} m/s × ξ {1, 2, 3} × Σ {0, 45, 90}°.
//! Targets on the 2-core machine: one trim ≤ 100 ms, the grid ≤ 5 s.

use std::hint::black_box;
use std::time::Duration;

use batwing_model::sweep::{sweep, SweepGrid};
use batwing_model::trim::{trim_with, TrimCase, TrimOptions};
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
    let opts = TrimOptions::default();
    g.bench_function("trim_5ms_flat", |b| {
        b.iter(|| trim_with(&model, &TrimCase::level(5.0, 1.0, 0.0), &opts, &[]).unwrap())
    });
    let grid = SweepGrid {
        speeds: vec![2.0, 5.0, 8.0],
        twists: vec![1.0, 2.0, 3.0],
        folds: [0.0f64, 45.0, 90.0]
            .iter()
            .map(|d| d.to_radians())
            .collect(),
    };
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("grid_27", |b| {
        b.iter(|| sweep(&model, &grid, &opts, &|_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(model_benches, benches);
criterion_main!(model_benches);
