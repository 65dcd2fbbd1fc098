//! Co-Simulation throughput of BatWing.fmu through the `fmi` importer at a 1 ms communication
//! step, against the model's own `WingBody::advance_cached` of the same run. Prints a table.
//! Run: `cargo bench -p batwing-fmu --bench cs_throughput` (needs the built cdylib:
//! `cargo build --release -p batwing-fmu`).

use std::time::Instant;

use batwing_fmu::config::{default_command, Config};
use batwing_fmu::variables::by_name;
use batwing_model::integrate::PoseCache;
use batwing_model::{Params, WingBody, WingCommand};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiInstance;

const H: f64 = 1e-3;
const SIM_SECONDS: f64 = 5.0;
/// Repeats of every run, interleaved.
const REPEATS: usize = 25;

fn vr(n: &str) -> u32 {
    by_name(n).unwrap().vr
}

fn main() {
    let lib = batwing_fmu_pack::locate::find_library().expect("build the cdylib first");
    let out = std::env::temp_dir().join(format!("BatWing-bench-{}.fmu", std::process::id()));
    let fmu = batwing_fmu_pack::pack(&lib, &out).expect("pack");
    let imp: Fmi2Import = fmi::import::from_path(&fmu).expect("import");
    let steps = (SIM_SECONDS / H).round() as usize;
    let cmd = default_command();
    println!(
        "BatWing CS benchmark: {SIM_SECONDS} s simulated, communication step {H} s, internal step {H} s,"
    );
    println!("{REPEATS} interleaved repeats of every run (each sees the same machine load)");
    println!(
        "{:<44} {:>10} {:>10} {:>13} {:>13} {:>9} {:>9}",
        "run", "best [ms]", "median", "× real (best)", "× real (med)", "overhead", "(median)"
    );
    let cases: [(&str, &[&str]); 3] = [
        ("FMU: DoStep only", &[]),
        (
            "FMU: DoStep + GetReal 6 body states",
            &["x", "z", "pitch", "vx", "vz", "pitch_rate"],
        ),
        (
            "FMU: DoStep + GetReal states, lift, power",
            &[
                "x",
                "z",
                "pitch",
                "vx",
                "vz",
                "pitch_rate",
                "lift",
                "thrust",
                "power",
            ],
        ),
    ];
    let model = WingBody::new(Params::default());
    let mut model_times = Vec::with_capacity(REPEATS);
    let mut fmu_times = vec![Vec::with_capacity(REPEATS); cases.len()];
    for _ in 0..REPEATS {
        model_times.push(model_run(&model, &cmd, steps));
        for (k, (_, outputs)) in cases.iter().enumerate() {
            let vrs: Vec<u32> = outputs.iter().map(|n| vr(n)).collect();
            fmu_times[k].push(fmu_run(&imp, &vrs, steps));
        }
    }
    let (model_best, model_median) = best_and_median(&mut model_times);
    println!(
        "{:<44} {:>10.2} {:>10.2} {:>13.0} {:>13.0} {:>9} {:>9}",
        "model advance (reference)",
        model_best * 1e3,
        model_median * 1e3,
        SIM_SECONDS / model_best,
        SIM_SECONDS / model_median,
        "-",
        "-"
    );
    for ((name, _), times) in cases.iter().zip(&mut fmu_times) {
        let (best, median) = best_and_median(times);
        println!(
            "{:<44} {:>10.2} {:>10.2} {:>13.0} {:>13.0} {:>8.1}% {:>8.1}%",
            name,
            best * 1e3,
            median * 1e3,
            SIM_SECONDS / best,
            SIM_SECONDS / median,
            (best / model_best - 1.0) * 100.0,
            (median / model_median - 1.0) * 100.0
        );
    }
    let _ = std::fs::remove_file(&fmu);
}

/// The model's own fastest stepping of the same run, s of wall time: one advance per
/// 1 ms, with the pose-only terms carried from step to step (as the FMU's DoStep does).
fn model_run(model: &WingBody, cmd: &WingCommand, steps: usize) -> f64 {
    // The FMU's default start (5 m/s, ψ = 0), as the FMU runs it.
    let mut s = Config::default().initial_state();
    let mut cache = PoseCache::default();
    let t0 = Instant::now();
    for _ in 0..steps {
        s = model.advance_cached(cmd, &s, H, H, &mut cache);
    }
    let wall = t0.elapsed().as_secs_f64();
    std::hint::black_box(s);
    wall
}

/// One FMU run of `steps` DoSteps, reading `vrs` after each, s of wall time.
fn fmu_run(imp: &Fmi2Import, vrs: &[u32], steps: usize) -> f64 {
    let mut vals = vec![0.0; vrs.len()];
    let mut inst = imp.instantiate_cs("bench", false, false).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let t0 = Instant::now();
    let mut t = 0.0;
    for _ in 0..steps {
        inst.do_step(t, H, true).unwrap();
        if !vrs.is_empty() {
            inst.get_real(vrs, &mut vals).unwrap();
        }
        t += H;
    }
    let wall = t0.elapsed().as_secs_f64();
    std::hint::black_box(&vals);
    wall
}

/// The smallest and the median of `times`.
fn best_and_median(times: &mut [f64]) -> (f64, f64) {
    times.sort_by(f64::total_cmp);
    (times[0], times[times.len() / 2])
}
