//! The ModelStructure's `dependencies` are exact, checked by perturbation through the `fmi`
//! importer: for every output and state derivative and every known (each input, in Model
//! Exchange each continuous state too), reading the unknown after the known is moved gives
//! a different value when the model description declares the dependency and the same value,
//! bit for bit, when it does not. Perturbed at several states, in Co-Simulation and Model
//! Exchange. `fmpy validate` of the same description runs in fmu_python.rs.

mod common;

use std::collections::BTreeSet;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, ModelExchange};
use fmi::traits::FmiInstance;

use common::{fmu, vr};

/// The wingbeat averages change only when a move of the state crosses a wingbeat boundary
/// (they are taken over whole wingbeats), so a small perturbation of a state they depend on
/// leaves them unchanged: only their independence is checked by perturbation.
const AVERAGES: [&str; 2] = ["mean_positive_power", "cost_of_transport"];

/// The inputs, all perturbed.
const INPUTS: [&str; 10] = [
    "frequency",
    "pitch_phase",
    "pitch_offset",
    "twist_ratio",
    "fold_amplitude",
    "gust_vx",
    "gust_vz",
    "external_force_x",
    "external_force_z",
    "external_pitch_moment",
];

/// Input values away from every special point (no zero fold, no flat wing, some gust and
/// load).
const BASE: [f64; 10] = [9.5, 0.3, 0.15, 1.7, 0.7, 0.4, -0.3, 0.01, -0.02, 2e-4];

/// Parameters away from the special geometry of the defaults: with the shoulder on the
/// body's pitch axis (shoulder_x = 0) the wing's flap column of the mass matrix is
/// orthogonal to the body's pitch response, so a pitch moment moves the body but not the
/// joint torque, exactly. The dependency exists for every other shoulder.
const PARAMS: [(&str, f64); 2] = [("shoulder_x", 0.012), ("body_drag_area", 1e-3)];

fn set_params(inst: &mut impl Common) {
    for (n, v) in PARAMS {
        inst.set_real(&[vr(n)], &[v]).unwrap();
    }
}

/// The `<Unknown>`s of one ModelStructure list: (value reference of the unknown, value
/// references of its declared knowns), read from the model description the FMU ships.
fn unknowns(xml: &str, tag: &str) -> Vec<(u32, BTreeSet<u32>)> {
    let start = xml.find(&format!("<{tag}>")).expect("the list");
    let end = start + xml[start..].find(&format!("</{tag}>")).unwrap();
    let attr = |s: &str, a: &str| {
        let key = format!(" {a}=\"");
        s.find(&key).map(|k| {
            let rest = &s[k + key.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
    };
    xml[start..end]
        .split("<Unknown")
        .skip(1)
        .map(|u| {
            let index: u32 = attr(u, "index").unwrap().parse().unwrap();
            let deps = attr(u, "dependencies").expect("declared dependencies");
            let known = deps
                .split_whitespace()
                .map(|i| i.parse::<u32>().unwrap() - 1)
                .collect();
            (index - 1, known)
        })
        .collect()
}

fn name(vr: u32) -> &'static str {
    batwing_fmu::variables::variables()[vr as usize].name
}

/// Reads every unknown.
fn read(inst: &mut impl Common, list: &[(u32, BTreeSet<u32>)]) -> Vec<f64> {
    let vrs: Vec<u32> = list.iter().map(|(u, _)| *u).collect();
    let mut v = vec![0.0; vrs.len()];
    inst.get_real(&vrs, &mut v).unwrap();
    v
}

/// A perturbation of `v` that no rounding swallows.
fn nudge(v: f64) -> f64 {
    v + 1e-3 * v.abs().max(1.0)
}

/// Checks one known's perturbation: `moved` against `base` for every unknown of `list`.
fn check(
    list: &[(u32, BTreeSet<u32>)],
    known: u32,
    base: &[f64],
    moved: &[f64],
    what: &str,
) -> usize {
    let mut pairs = 0;
    for (k, (u, deps)) in list.iter().enumerate() {
        let declared = deps.contains(&known);
        let changed = base[k].to_bits() != moved[k].to_bits();
        let (u, kn) = (name(*u), name(known));
        if declared && !changed && AVERAGES.contains(&u) {
            continue;
        }
        assert_eq!(
            declared,
            changed,
            "{what}: {u} {} on {kn} but {} when it moves ({} → {})",
            if declared {
                "is declared to depend"
            } else {
                "is declared independent"
            },
            if changed {
                "changes"
            } else {
                "does not change"
            },
            base[k],
            moved[k]
        );
        pairs += 1;
    }
    pairs
}

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu()).expect("import BatWing.fmu")
}

#[test]
fn every_declared_dependency_is_exact_in_model_exchange() {
    let xml = batwing_fmu::model_description();
    let mut list = unknowns(&xml, "Outputs");
    list.extend(unknowns(&xml, "Derivatives"));
    let imp = import();
    let mut inst = imp.instantiate_me("dependencies-me", false, false).unwrap();
    set_params(&mut inst);
    inst.set_real(&INPUTS.map(vr), &BASE).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut flags = fmi::EventFlags::default();
    ModelExchange::new_discrete_states(&mut inst, &mut flags).unwrap();
    ModelExchange::enter_continuous_time_mode(&mut inst).unwrap();
    let mut pairs = 0;
    // States over the wingbeat at which the wing power is positive (so P⁺ moves with it).
    let mut bases = 0;
    for k in 0..40 {
        let s = [0.1, -0.05, 0.2, 4.5, 0.3, 1.5, 0.41 + 0.29 * k as f64, 0.02];
        ModelExchange::set_continuous_states(&mut inst, &s).unwrap();
        let mut p = [0.0];
        inst.get_real(&[vr("power")], &mut p).unwrap();
        if p[0] <= 0.0 {
            continue;
        }
        let base = read(&mut inst, &list);
        for (i, input) in INPUTS.iter().enumerate() {
            inst.set_real(&[vr(input)], &[nudge(BASE[i])]).unwrap();
            let moved = read(&mut inst, &list);
            inst.set_real(&[vr(input)], &[BASE[i]]).unwrap();
            pairs += check(&list, vr(input), &base, &moved, &format!("ME state {k}"));
        }
        for (j, state) in batwing_fmu::sim::STATE_NAMES.iter().enumerate() {
            let mut t = s;
            t[j] = nudge(t[j]);
            ModelExchange::set_continuous_states(&mut inst, &t).unwrap();
            let moved = read(&mut inst, &list);
            ModelExchange::set_continuous_states(&mut inst, &s).unwrap();
            pairs += check(&list, vr(state), &base, &moved, &format!("ME state {k}"));
        }
        // Back at the base, every unknown reads as before.
        assert_eq!(read(&mut inst, &list), base);
        bases += 1;
        if bases == 4 {
            break;
        }
    }
    assert_eq!(bases, 4, "four states with positive power");
    assert!(
        pairs > 4 * 18 * (list.len() - AVERAGES.len()),
        "{pairs} pairs"
    );
}

#[test]
fn every_declared_input_dependency_is_exact_in_co_simulation() {
    let xml = batwing_fmu::model_description();
    let list = unknowns(&xml, "Outputs");
    let imp = import();
    let mut inst = imp.instantiate_cs("dependencies-cs", false, false).unwrap();
    set_params(&mut inst);
    inst.set_real(&INPUTS.map(vr), &BASE).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut t = 0.0;
    let mut pairs = 0;
    for step in 0..200 {
        inst.do_step(t, 1e-3, true).unwrap();
        t += 1e-3;
        let mut p = [0.0];
        inst.get_real(&[vr("power")], &mut p).unwrap();
        if step % 20 != 19 || p[0] <= 0.0 {
            continue;
        }
        let base = read(&mut inst, &list);
        for (i, input) in INPUTS.iter().enumerate() {
            inst.set_real(&[vr(input)], &[nudge(BASE[i])]).unwrap();
            let moved = read(&mut inst, &list);
            inst.set_real(&[vr(input)], &[BASE[i]]).unwrap();
            pairs += check(&list, vr(input), &base, &moved, &format!("CS step {step}"));
        }
        assert_eq!(read(&mut inst, &list), base);
    }
    assert!(pairs >= 3 * 10 * list.len(), "{pairs} pairs");
}

#[test]
fn the_table_declares_only_inputs_and_states_as_knowns() {
    batwing_fmi::fmi2::structure::check::<batwing_fmu::Sim>().unwrap();
    let s = batwing_fmi::fmi2::structure::model_structure::<batwing_fmu::Sim>();
    assert!(s.outputs.iter().all(|u| u.dependencies.is_some()));
    assert!(s.derivatives.iter().all(|u| u.dependencies.is_some()));
    // The body states and the phase have no direct feedthrough from any input.
    let inputs: BTreeSet<usize> = INPUTS.iter().map(|n| vr(n) as usize + 1).collect();
    for n in [
        "x",
        "z",
        "pitch",
        "vx",
        "vz",
        "pitch_rate",
        "flap_angle",
        "wingbeat_phase",
    ] {
        let u = s
            .outputs
            .iter()
            .find(|u| u.index == vr(n) as usize + 1)
            .unwrap();
        let deps = u.dependencies.as_ref().unwrap();
        assert!(deps.iter().all(|(i, _)| !inputs.contains(i)), "{n}");
    }
}

/// The initial unknowns list every parameter (initialisation may run the trim, which reads
/// them all) and exactly the inputs each depends on: checked by perturbing each input in
/// initialisation mode. The states start from the settings alone.
#[test]
fn initial_unknowns_depend_on_exactly_their_inputs() {
    let xml = batwing_fmu::model_description();
    let list = unknowns(&xml, "InitialUnknowns");
    let imp = import();
    let mut inst = imp
        .instantiate_me("dependencies-init", false, false)
        .unwrap();
    set_params(&mut inst);
    inst.set_real(&[vr("phase0")], &[1.3]).unwrap();
    inst.set_real(&INPUTS.map(vr), &BASE).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    let base = read(&mut inst, &list);
    let mut pairs = 0;
    for (i, input) in INPUTS.iter().enumerate() {
        inst.set_real(&[vr(input)], &[nudge(BASE[i])]).unwrap();
        let moved = read(&mut inst, &list);
        inst.set_real(&[vr(input)], &[BASE[i]]).unwrap();
        pairs += check(&list, vr(input), &base, &moved, "initialisation");
    }
    assert!(pairs >= 10 * (list.len() - AVERAGES.len()), "{pairs} pairs");
    for (_, deps) in &list {
        for v in batwing_fmu::variables::variables() {
            if v.causality == batwing_fmi::variable::Causality::Parameter {
                assert!(deps.contains(&v.vr), "{}", v.name);
            }
        }
    }
}
