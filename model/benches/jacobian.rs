//! The cost of exact derivatives: one right-hand side (the fast path, and the generic form
//! with f64) against one full Model Exchange Jacobian (the 8 state derivatives and every
//! output along the 10 inputs and 8 states: 18 passes of `num-dual`'s Dual64 through the
//! generic right-hand side). Criterion; report with `cat /proc/loadavg` beside.

use std::hint::black_box;

use batwing_model::tangent::{evaluate, Knowns};
use batwing_model::{Disturbance, FlightState, Params, WingBody, WingCommand};
use criterion::{criterion_group, criterion_main, Criterion};
use num_dual::Dual64;

fn benches(c: &mut Criterion) {
    let model = WingBody::new(Params::default());
    let cmd = WingCommand {
        frequency_hz: 9.0,
        pitch_phase: 0.1,
        pitch_offset: 0.25,
        twist_ratio: 1.5,
        fold_amplitude: 0.7,
    };
    let d = Disturbance::NONE;
    let mut state = FlightState::default();
    state.body.vx = 5.0;
    state.body.pitch = 0.1;
    state.wingbeat_phase = 1.1;
    c.bench_function("rhs", |b| {
        b.iter(|| model.derivative_disturbed(black_box(&cmd), black_box(&d), black_box(&state)))
    });
    let k = Knowns {
        command: [
            cmd.frequency_hz,
            cmd.pitch_phase,
            cmd.pitch_offset,
            cmd.twist_ratio,
            cmd.fold_amplitude,
        ],
        disturbance: [0.0; 5],
        state: state.to_array(),
    };
    c.bench_function("rhs_generic_f64", |b| {
        b.iter(|| evaluate(&model, None, black_box(&k)).derivative)
    });
    c.bench_function("jacobian_me_18_directions", |b| {
        b.iter(|| {
            let mut jac = [[0.0; 18]; 8];
            for j in 0..18 {
                let mut n = 0;
                let mut seed = |v: f64| {
                    let x = Dual64::new(v, if n == j { 1.0 } else { 0.0 });
                    n += 1;
                    x
                };
                let kd = Knowns {
                    command: k.command.map(&mut seed),
                    disturbance: k.disturbance.map(&mut seed),
                    state: k.state.map(&mut seed),
                };
                let e = evaluate(&model, None, black_box(&kd));
                for (i, row) in jac.iter_mut().enumerate() {
                    row[j] = e.derivative[i].eps;
                }
            }
            jac
        })
    });
}

criterion_group!(jacobian, benches);
criterion_main!(jacobian);
