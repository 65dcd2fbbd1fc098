//! Exact (forward-mode AD) against forward-difference interval Jacobians in the trim's
//! multiple shooting: criterion times one interval Jacobian (the map of one shooting
//! interval and its 7 columns: 4 node states, Θ_o, f, Θ_p) both ways, then the bench
//! prints the process CPU time (user + system, all threads, from /proc/self/stat) of one
//! atlas trim per case with each. Report with `cat /proc/loadavg` beside.

use std::hint::black_box;

use batwing_model::shooting::{interval_jacobian, set_exact_interval_jacobians};
use batwing_model::trim::{trim_with, TrimOptions};
use batwing_model::{FlightCase, Params, WingBody, WingCommand};
use criterion::{criterion_group, Criterion};

/// The trim cases: (U m/s, ξ, Σ °).
const CASES: [(f64, f64, f64); 2] = [(5.0, 1.0, 45.0), (8.0, 2.0, 45.0)];

/// Process CPU time so far (user + system, every thread), s.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").expect("/proc/self/stat");
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = &stat[stat.rfind(')').expect("stat format") + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f[11].parse::<f64>().expect("utime") + f[12].parse::<f64>().expect("stime");
    ticks / 100.0
}

fn interval(c: &mut Criterion) {
    let model = WingBody::new(Params::default());
    let case = FlightCase::level(5.0, 1.0, 45f64.to_radians());
    let cmd = WingCommand {
        frequency_hz: 9.0,
        pitch_phase: 0.5,
        pitch_offset: 0.2,
        twist_ratio: case.twist_ratio,
        fold_amplitude: case.fold_amplitude,
    };
    let node = (1, [0.1, 5.0, 0.1, 0.2]);
    c.bench_function("interval_jacobian_forward_differences", |b| {
        b.iter(|| interval_jacobian(&model, case, black_box(node), black_box(&cmd), false))
    });
    c.bench_function("interval_jacobian_exact_ad", |b| {
        b.iter(|| interval_jacobian(&model, case, black_box(node), black_box(&cmd), true))
    });
}

fn trims() {
    let model = WingBody::new(Params::default());
    println!("| case | Jacobians | CPU s | f Hz | wingbeats |");
    println!("|---|---|---|---|---|");
    for (u, xi, fold) in CASES {
        let case = FlightCase::level(u, xi, fold.to_radians());
        for exact in [false, true] {
            set_exact_interval_jacobians(exact);
            let t0 = cpu_seconds();
            let r = trim_with(&model, &case, &TrimOptions::default(), &[]).expect("trim");
            let cpu = cpu_seconds() - t0;
            let f = r
                .orbit
                .as_ref()
                .map_or(f64::NAN, |o| o.command.frequency_hz);
            println!(
                "| {u} m/s ξ {xi} Σ {fold}° | {} | {cpu:.2} | {f:.6} | {:.0} |",
                if exact {
                    "exact AD"
                } else {
                    "forward differences"
                },
                r.wingbeats.total()
            );
        }
    }
    set_exact_interval_jacobians(false);
}

criterion_group!(jacobian, interval);

fn main() {
    jacobian();
    Criterion::default().configure_from_args().final_summary();
    if std::env::var_os("TRIM_JACOBIAN_SKIP_TRIMS").is_none() {
        trims();
    }
}
