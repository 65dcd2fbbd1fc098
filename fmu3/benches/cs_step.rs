//! Co-Simulation step cost of BatWing3.fmu (FMI 3.0) next to BatWing.fmu (FMI 2.0), both
//! through the `fmi` crate's importers, 1 ms communication steps, interleaved repeats.
//! Prints a table. Run: `cargo build --release -p batwing-fmu -p batwing-fmu3` then
//! `cargo bench -p batwing-fmu3 --bench cs_step`.

use std::time::Instant;

use batwing_fmi::fmi3::model::array_vr;
use batwing_fmu::variables::by_name;
use batwing_fmu::Sim;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common as Common3, Fmi3Model, GetSet};
use fmi::traits::FmiInstance;

const H: f64 = 1e-3;
const STEPS: usize = 2000;
const REPEATS: usize = 15;
const STATES: [&str; 6] = ["x", "z", "pitch", "vx", "vz", "pitch_rate"];

fn vr(n: &str) -> u32 {
    by_name(n).unwrap().vr
}

/// One FMI 2.0 run, reading `vrs` after each step; wall time per step, s.
fn run2(imp: &Fmi2Import, vrs: &[u32]) -> f64 {
    use fmi::fmi2::instance::{CoSimulation, Common};
    let mut inst = imp.instantiate_cs("bench", false, false).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut vals = vec![0.0; vrs.len()];
    let t0 = Instant::now();
    for k in 0..STEPS {
        inst.do_step(k as f64 * H, H, true).unwrap();
        if !vrs.is_empty() {
            inst.get_real(vrs, &mut vals).unwrap();
        }
    }
    std::hint::black_box(&vals);
    t0.elapsed().as_secs_f64() / STEPS as f64
}

/// One FMI 3.0 run, reading `vrs` (`n` values) after each step; wall time per step, s.
fn run3(imp: &Fmi3Import, vrs: &[u32], n: usize) -> f64 {
    let mut inst = imp
        .instantiate_cs("bench", false, false, false, false, &[])
        .unwrap();
    Common3::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    Common3::exit_initialization_mode(&mut inst).unwrap();
    let mut vals = vec![0.0; n];
    let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
    let t0 = Instant::now();
    for k in 0..STEPS {
        inst.do_step(k as f64 * H, H, true, &mut a, &mut b, &mut c, &mut last)
            .unwrap();
        if !vrs.is_empty() {
            inst.get_float64(vrs, &mut vals).unwrap();
        }
    }
    std::hint::black_box(&vals);
    t0.elapsed().as_secs_f64() / STEPS as f64
}

fn best_and_median(times: &mut [f64]) -> (f64, f64) {
    times.sort_by(f64::total_cmp);
    (times[0], times[times.len() / 2])
}

fn main() {
    let dir = std::env::temp_dir();
    let pid = std::process::id();
    let lib2 = batwing_fmu_pack::locate::find_library().expect("build batwing-fmu first");
    let lib3 = batwing_fmu_pack::locate::find_library3().expect("build batwing-fmu3 first");
    let f2 = batwing_fmu_pack::pack(&lib2, &dir.join(format!("BatWing-b{pid}.fmu"))).unwrap();
    let f3 = batwing_fmu_pack::pack3(&lib3, &dir.join(format!("BatWing3-b{pid}.fmu"))).unwrap();
    let imp2: Fmi2Import = fmi::import::from_path(&f2).unwrap();
    let imp3: Fmi3Import = fmi::import::from_path(&f3).unwrap();
    let states: Vec<u32> = STATES.map(vr).to_vec();
    let arrays: Vec<u32> = (0..4).map(array_vr::<Sim>).collect();
    let n = batwing_fmu::config::Config::default().params.segments;
    let mut t: Vec<Vec<f64>> = vec![Vec::new(); 5];
    for _ in 0..REPEATS {
        t[0].push(run2(&imp2, &[]));
        t[1].push(run3(&imp3, &[], 0));
        t[2].push(run2(&imp2, &states));
        t[3].push(run3(&imp3, &states, states.len()));
        t[4].push(run3(&imp3, &arrays, 4 * n));
    }
    println!("CS step cost, {STEPS} steps of {H} s from the default start, {REPEATS} interleaved repeats");
    println!("{:<52} {:>10} {:>10}", "run", "best [µs]", "median");
    let names = [
        "BatWing.fmu (FMI 2.0): fmi2DoStep".to_string(),
        "BatWing3.fmu (FMI 3.0): fmi3DoStep".to_string(),
        "BatWing.fmu: DoStep + GetReal 6 states".to_string(),
        "BatWing3.fmu: DoStep + GetFloat64 6 states".to_string(),
        format!("BatWing3.fmu: DoStep + GetFloat64 4 arrays × {n}"),
    ];
    for (name, times) in names.iter().zip(&mut t) {
        let (best, median) = best_and_median(times);
        println!("{name:<52} {:>10.2} {:>10.2}", best * 1e6, median * 1e6);
    }
    let _ = (std::fs::remove_file(&f2), std::fs::remove_file(&f3));
}
