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

/// The trims to run: every case both ways, or the one case (index into [`CASES`]) and
/// way named by `TRIM_JACOBIAN_CASE` and `TRIM_JACOBIAN_EXACT` (0 or 1), for a run under
/// callgrind (`TRIM_JACOBIAN_REPEATS` sets the runs per trim, 3 by default).
fn selection() -> Vec<(usize, bool)> {
    let pick = |name: &str| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
    };
    match (pick("TRIM_JACOBIAN_CASE"), pick("TRIM_JACOBIAN_EXACT")) {
        (Some(c), Some(e)) => vec![(c, e == 1)],
        _ => (0..CASES.len())
            .flat_map(|c| [(c, false), (c, true)])
            .collect(),
    }
}

fn trims() {
    let model = WingBody::new(Params::default());
    let repeats = std::env::var("TRIM_JACOBIAN_REPEATS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .unwrap_or(3);
    println!("| case | Jacobians | CPU s (each of {repeats} runs) | f Hz | Θ_p rad | residual |");
    println!("|---|---|---|---|---|---|");
    for (c, exact) in selection() {
        let (u, xi, fold) = CASES[c];
        let case = FlightCase::level(u, xi, fold.to_radians());
        set_exact_interval_jacobians(exact);
        let mut cpu = Vec::new();
        let mut last = None;
        for _ in 0..repeats {
            let t0 = cpu_seconds();
            let r = trim_with(&model, &case, &TrimOptions::default(), &[]).expect("trim");
            cpu.push(format!("{:.2}", cpu_seconds() - t0));
            last = r.orbit;
        }
        let o = last.expect("the trim converges");
        println!(
            "| {u} m/s ξ {xi} Σ {fold}° | {} | {} | {:.9} | {:.9} | {:.1e} |",
            if exact {
                "exact AD"
            } else {
                "forward differences"
            },
            cpu.join(", "),
            o.command.frequency_hz,
            o.command.pitch_phase,
            o.residual
        );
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
