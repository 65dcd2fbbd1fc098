//! BatWing3.fmu through the `fmi` crate's FMI 3.0 importer (the packed FMU, its library
//! loaded from the zip): CS and ME step it, and the arrays equal the per-element loads of
//! BatWing's own simulation run in this process on the same schedule.

mod common;

use batwing_fmi::Model;
use batwing_fmu::config::{default_inputs, Config};
use batwing_fmu::Sim;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet, ModelExchange};
use fmi::traits::FmiImport;

use common::{fmu3, vr};

const N: usize = 12;
const ARRAYS: [&str; 4] = [
    "segment_lift",
    "segment_thrust",
    "segment_aoa",
    "segment_station",
];

fn import() -> Fmi3Import {
    fmi::import::from_path(fmu3()).expect("import BatWing3.fmu")
}

/// The in-process simulation of the same settings, started as the FMU starts.
fn reference() -> Sim {
    let mut config = Config::default();
    config.params.segments = N;
    config.start_on_trim = true;
    <Sim as Model>::start(&config, default_inputs(), 0.0)
        .expect("start")
        .0
}

/// The model's per-element values of `sim`: lift, thrust, eAoA, station.
fn model_arrays(sim: &mut Sim) -> [Vec<f64>; 4] {
    let weight = sim.model.params().weight();
    let loads = sim.segment_loads().to_vec();
    [
        loads.iter().map(|l| l.force.z / weight).collect(),
        loads.iter().map(|l| l.force.x / weight).collect(),
        loads.iter().map(|l| l.alpha()).collect(),
        (0..N).map(|i| sim.model.params().station(i)).collect(),
    ]
}

fn fmu_arrays(inst: &mut impl GetSet) -> [Vec<f64>; 4] {
    ARRAYS.map(|name| {
        let mut v = vec![f64::NAN; N];
        inst.get_float64(&[vr(name)], &mut v).expect("get array");
        v
    })
}

fn configure(inst: &mut impl Common) {
    inst.set_uint64(&[vr("segments")], &[N as u64])
        .expect("set segments");
    inst.set_boolean(&[vr("start_on_trim")], &[true])
        .expect("set start_on_trim");
    inst.enter_initialization_mode(None, 0.0, None)
        .expect("enter init");
    inst.exit_initialization_mode().expect("exit init");
}

#[test]
fn the_importer_reads_the_model_description_with_its_arrays() {
    let imp = import();
    let md = imp.model_description();
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(md.model_name, "BatWing3");
    let names: Vec<String> = md
        .model_variables
        .iter_abstract()
        .map(|v| v.name().to_string())
        .collect();
    for a in ARRAYS {
        assert!(names.iter().any(|n| n == a), "{a} missing from {names:?}");
    }
}

#[test]
fn co_simulation_steps_and_the_arrays_equal_the_models_elements() {
    let imp = import();
    let mut inst = imp
        .instantiate_cs("cs", false, true, false, false, &[])
        .expect("instantiate CS");
    configure(&mut inst);
    let mut sim = reference();
    let (mut ev, mut term, mut early, mut last) = (false, false, false, 0.0);
    for k in 0..137 {
        let t = k as f64 * 1e-3;
        inst.do_step(t, 1e-3, true, &mut ev, &mut term, &mut early, &mut last)
            .expect("do_step");
        sim.do_step(1e-3).unwrap();
        assert!(!ev && !term && !early);
        assert!(
            (last - (t + 1e-3)).abs() < 1e-12,
            "last successful time {last}"
        );
        if k % 45 == 0 || k == 136 {
            assert_eq!(
                fmu_arrays(&mut inst),
                model_arrays(&mut sim),
                "after step {k}"
            );
        }
    }
    let mut x = [0.0];
    inst.get_float64(&[vr("x")], &mut x).unwrap();
    assert!(x[0] > 0.5, "flies forward: x = {}", x[0]);
    // A wrong element count is refused, not read past.
    let mut short = vec![0.0; N - 1];
    assert!(inst.get_float64(&[vr("segment_lift")], &mut short).is_err());
}

#[test]
fn model_exchange_integrates_and_the_arrays_follow_the_host_state() {
    let imp = import();
    let mut inst = imp
        .instantiate_me("me", false, true)
        .expect("instantiate ME");
    configure(&mut inst);
    let mut sim = reference();
    let mut flags = Default::default();
    inst.update_discrete_states(&mut flags)
        .expect("update discrete states");
    inst.enter_continuous_time_mode().expect("continuous time");
    assert_eq!(inst.get_number_of_continuous_states().unwrap(), 8);
    let (mut x, mut dx) = ([0.0; 8], [0.0; 8]);
    let h = 1e-4;
    for k in 0..200 {
        inst.get_continuous_states(&mut x).unwrap();
        inst.get_continuous_state_derivatives(&mut dx).unwrap();
        for i in 0..8 {
            x[i] += h * dx[i];
        }
        let t = (k + 1) as f64 * h;
        inst.set_time(t).unwrap();
        inst.set_continuous_states(&x).unwrap();
        let (mut enter, mut stop) = (false, false);
        inst.completed_integrator_step(true, &mut enter, &mut stop)
            .unwrap();
        assert!(!enter && !stop);
    }
    sim.time = 200.0 * h;
    <Sim as Model>::set_states(&mut sim, &x);
    assert_eq!(fmu_arrays(&mut inst), model_arrays(&mut sim));
    assert!(x.iter().all(|v| v.is_finite()));
}
