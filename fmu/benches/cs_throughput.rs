//! Co-Simulation throughput of BatWing.fmu through the `fmi` importer at a 1 ms communication
//! step, against the model's own `WingBody::advance_cached` of the same run. Prints a table.
//! Run: `cargo bench -p batwing-fmu --bench cs_throughput` (needs the built cdylib:
//! `cargo build --release -p batwing-fmu`).

use std::time::Instant;

use batwing_fmu::variables::by_name;
use batwing_model::integrate::PoseCache;
use batwing_model::{BodyState, FlightState, Params, WingBody};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiInstance;

const H: f64 = 1e-3;
const SIM_SECONDS: f64 = 5.0;

fn vr(n: &str) -> u32 {
    by_name(n).unwrap().vr
}

fn main() {
    let lib = batwing_fmu::package::find_library().expect("build the cdylib first");
    let out = std::env::temp_dir().join(format!("BatWing-bench-{}.fmu", std::process::id()));
    let fmu = batwing_fmu::package::pack(&lib, &out).expect("pack");
    let imp: Fmi2Import = fmi::import::from_path(&fmu).expect("import");
    let steps = (SIM_SECONDS / H).round() as usize;
    let cmd = batwing_fmu::sim::default_command();
    println!("BatWing CS benchmark: {SIM_SECONDS} s simulated, communication step {H} s, internal step {H} s");
    println!(
        "{:<44} {:>12} {:>14} {:>10}",
        "run", "wall [ms]", "× real time", "overhead"
    );
    let mut best_model = f64::INFINITY;
    for _ in 0..3 {
        let model = WingBody::new(Params::default());
        let mut s = FlightState {
            body: BodyState {
                vx: 5.0,
                ..BodyState::default()
            },
            phase: 0.0,
            positive_work: 0.0,
        };
        // The model's own fastest stepping of the same run: one advance per 1 ms, with
        // the pose-only terms carried from step to step (as the FMU's DoStep does).
        let mut cache = PoseCache::default();
        let t0 = Instant::now();
        for _ in 0..steps {
            s = model.advance_cached(&cmd, &s, H, H, &mut cache);
        }
        best_model = best_model.min(t0.elapsed().as_secs_f64());
        std::hint::black_box(s);
    }
    println!(
        "{:<44} {:>12.2} {:>14.0} {:>10}",
        "model advance (reference)",
        best_model * 1e3,
        SIM_SECONDS / best_model,
        "-"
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
    for (name, outputs) in cases {
        let vrs: Vec<u32> = outputs.iter().map(|n| vr(n)).collect();
        let mut vals = vec![0.0; vrs.len()];
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let mut inst = imp.instantiate_cs("bench", false, false).unwrap();
            FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
            FmiInstance::exit_initialization_mode(&mut inst).unwrap();
            let t0 = Instant::now();
            let mut t = 0.0;
            for _ in 0..steps {
                inst.do_step(t, H, true).unwrap();
                if !vrs.is_empty() {
                    inst.get_real(&vrs, &mut vals).unwrap();
                }
                t += H;
            }
            best = best.min(t0.elapsed().as_secs_f64());
            std::hint::black_box(&vals);
        }
        println!(
            "{:<44} {:>12.2} {:>14.0} {:>9.1}%",
            name,
            best * 1e3,
            SIM_SECONDS / best,
            (best / best_model - 1.0) * 100.0
        );
    }
    let _ = std::fs::remove_file(&fmu);
}
