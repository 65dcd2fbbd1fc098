//! fmi2GetDirectionalDerivative through the `fmi` importer: exact derivatives of every
//! output and state derivative along every input and (Model Exchange) every state, equal
//! to central differences of fmi2GetReal to 1e-6 relative at 100 random points; in
//! Co-Simulation along every input; and every malformed call refused.
//!
//! The importer (fmi 0.8) asserts that the known and unknown lists have the same length, so
//! a call for n unknowns along one known pads the known list with that known at seed 0
//! (the FMU sums the seeds of a known listed twice).

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, ModelExchange};
use fmi::traits::FmiInstance;

use common::{fmu, vr};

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

/// Every output and every state derivative, by value reference.
fn unknowns() -> Vec<u32> {
    use batwing_fmi::variable::Causality;
    batwing_fmu::variables::variables()
        .iter()
        .filter(|v| {
            v.causality == Causality::Output || batwing_fmu::sim::DERIVATIVE_NAMES.contains(&v.name)
        })
        .map(|v| v.vr)
        .collect()
}

/// A small deterministic generator (xorshift), uniform in [a, b).
struct Rng(u64);
impl Rng {
    fn range(&mut self, a: f64, b: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        a + (b - a) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// The directional derivative of `list` along `known` with seed 1.
fn along(inst: &impl Common, list: &[u32], known: u32) -> Vec<f64> {
    let knowns = vec![known; list.len()];
    let mut seed = vec![0.0; list.len()];
    seed[0] = 1.0;
    let mut out = vec![f64::NAN; list.len()];
    Common::get_directional_derivative(inst, list, &knowns, &seed, &mut out).unwrap();
    out
}

fn read(inst: &mut impl Common, list: &[u32]) -> Vec<f64> {
    let mut v = vec![0.0; list.len()];
    inst.get_real(list, &mut v).unwrap();
    v
}

/// Compares one column with a Richardson-extrapolated central difference `c1`, `c2`
/// (steps h and h/2, h = 1e-4 `known_scale`) of values `base`; returns the worst relative
/// difference. A derivative that is zero in exact arithmetic is compared on the scale
/// max(|value|, 1) / `known_scale`, far above the rounding noise of the difference
/// quotient and far below every derivative the model has.
fn compare(
    list: &[u32],
    ad: &[f64],
    (c1, c2): (&[f64], &[f64]),
    (base, known_scale): (&[f64], f64),
    what: &str,
) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..list.len() {
        let fd = (4.0 * c2[i] - c1[i]) / 3.0;
        let floor = 1e-6 * base[i].abs().max(1.0) / known_scale;
        let scale = ad[i].abs().max(fd.abs()).max(floor);
        let rel = (ad[i] - fd).abs() / scale;
        let name = batwing_fmu::variables::variables()[list[i] as usize].name;
        assert!(
            rel <= 1e-6,
            "{what}: d {name}: exact {} vs central {fd}",
            ad[i]
        );
        worst = worst.max(rel);
    }
    worst
}

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu()).expect("import BatWing.fmu")
}

#[test]
#[allow(
    clippy::too_many_lines,
    reason = "one test: random points, inputs and states, two steps each"
)]
fn model_exchange_derivatives_equal_central_differences_at_100_random_points() {
    let imp = import();
    let list = unknowns();
    let mut inst = imp.instantiate_me("directional-me", false, false).unwrap();
    inst.set_real(&[vr("shoulder_x"), vr("body_drag_area")], &[0.012, 1e-3])
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut flags = fmi::EventFlags::default();
    ModelExchange::new_discrete_states(&mut inst, &mut flags).unwrap();
    ModelExchange::enter_continuous_time_mode(&mut inst).unwrap();
    let mut r = Rng(0x9e3779b97f4a7c15);
    let (mut points, mut worst) = (0, 0.0f64);
    while points < 100 {
        let inputs = [
            r.range(5.0, 14.0),
            r.range(-1.0, 1.0),
            r.range(-0.4, 0.4),
            r.range(0.5, 3.0),
            r.range(0.1, 1.5),
            r.range(-1.0, 1.0),
            r.range(-1.0, 1.0),
            r.range(-0.05, 0.05),
            r.range(-0.05, 0.05),
            r.range(-1e-3, 1e-3),
        ];
        let mut s = [0.0; 8];
        for (j, (a, b)) in [
            (-1.0, 1.0),
            (-1.0, 1.0),
            (-0.5, 0.5),
            (2.0, 8.0),
            (-1.0, 1.0),
            (-5.0, 5.0),
            (0.2, 6.0),
            (0.0, 1.0),
        ]
        .into_iter()
        .enumerate()
        {
            s[j] = r.range(a, b);
        }
        inst.set_real(&INPUTS.map(vr), &inputs).unwrap();
        ModelExchange::set_continuous_states(&mut inst, &s).unwrap();
        let base = read(&mut inst, &list);
        // P⁺ = max(P, 0) has no derivative at P = 0.
        if base[list.iter().position(|&v| v == vr("power")).unwrap()].abs() < 1e-4 {
            continue;
        }
        for (k, name) in INPUTS.iter().enumerate() {
            let ad = along(&inst, &list, vr(name));
            let h = 1e-4 * inputs[k].abs().max(1e-2);
            let mut c = [vec![], vec![]];
            for (m, step) in [h, 0.5 * h].into_iter().enumerate() {
                inst.set_real(&[vr(name)], &[inputs[k] + step]).unwrap();
                let up = read(&mut inst, &list);
                inst.set_real(&[vr(name)], &[inputs[k] - step]).unwrap();
                let down = read(&mut inst, &list);
                c[m] = up
                    .iter()
                    .zip(&down)
                    .map(|(a, b)| (a - b) / (2.0 * step))
                    .collect();
            }
            inst.set_real(&[vr(name)], &[inputs[k]]).unwrap();
            worst = worst.max(compare(
                &list,
                &ad,
                (&c[0], &c[1]),
                (&base, inputs[k].abs().max(1e-2)),
                &format!("point {points}, {name}"),
            ));
        }
        for (j, name) in batwing_fmu::sim::STATE_NAMES.iter().enumerate() {
            let ad = along(&inst, &list, vr(name));
            let h = 1e-4 * s[j].abs().max(1e-2);
            let mut c = [vec![], vec![]];
            for (m, step) in [h, 0.5 * h].into_iter().enumerate() {
                let (mut up, mut down) = (s, s);
                up[j] += step;
                down[j] -= step;
                ModelExchange::set_continuous_states(&mut inst, &up).unwrap();
                let u = read(&mut inst, &list);
                ModelExchange::set_continuous_states(&mut inst, &down).unwrap();
                let d = read(&mut inst, &list);
                c[m] = u
                    .iter()
                    .zip(&d)
                    .map(|(a, b)| (a - b) / (2.0 * step))
                    .collect();
            }
            ModelExchange::set_continuous_states(&mut inst, &s).unwrap();
            worst = worst.max(compare(
                &list,
                &ad,
                (&c[0], &c[1]),
                (&base, s[j].abs().max(1e-2)),
                &format!("point {points}, {name}"),
            ));
        }
        points += 1;
    }
    eprintln!(
        "worst relative difference {worst:.2e} over 100 points × 18 knowns × {} unknowns",
        list.len()
    );
}

#[test]
fn co_simulation_derivatives_along_the_inputs_equal_central_differences() {
    let imp = import();
    let list: Vec<u32> = unknowns()
        .into_iter()
        .filter(|&v| {
            batwing_fmu::variables::variables()[v as usize].causality
                == batwing_fmi::variable::Causality::Output
        })
        .collect();
    let mut inst = imp.instantiate_cs("directional-cs", false, false).unwrap();
    let base_inputs = [9.5, 0.3, 0.15, 1.7, 0.7, 0.4, -0.3, 0.01, -0.02, 2e-4];
    inst.set_real(&INPUTS.map(vr), &base_inputs).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut t = 0.0;
    let mut points = 0;
    for step in 0..120 {
        inst.do_step(t, 1e-3, true).unwrap();
        t += 1e-3;
        let base = read(&mut inst, &list);
        if step % 10 != 9 || base[list.iter().position(|&v| v == vr("power")).unwrap()].abs() < 1e-4
        {
            continue;
        }
        for (k, name) in INPUTS.iter().enumerate() {
            let ad = along(&inst, &list, vr(name));
            let h = 1e-4 * base_inputs[k].abs().max(1e-2);
            let mut c = [vec![], vec![]];
            for (m, s) in [h, 0.5 * h].into_iter().enumerate() {
                inst.set_real(&[vr(name)], &[base_inputs[k] + s]).unwrap();
                let up = read(&mut inst, &list);
                inst.set_real(&[vr(name)], &[base_inputs[k] - s]).unwrap();
                let down = read(&mut inst, &list);
                c[m] = up
                    .iter()
                    .zip(&down)
                    .map(|(a, b)| (a - b) / (2.0 * s))
                    .collect();
            }
            inst.set_real(&[vr(name)], &[base_inputs[k]]).unwrap();
            compare(
                &list,
                &ad,
                (&c[0], &c[1]),
                (&base, base_inputs[k].abs().max(1e-2)),
                &format!("CS step {step}, {name}"),
            );
        }
        points += 1;
    }
    assert!(points >= 5, "{points} points");
}

#[test]
fn malformed_calls_are_refused_and_nothing_is_written() {
    let imp = import();
    let mut inst = imp.instantiate_me("directional-bad", false, false).unwrap();
    // Before initialisation: the call sequence refuses it.
    let mut out = [7.0];
    assert!(
        Common::get_directional_derivative(&inst, &[vr("az")], &[vr("vz")], &[1.0], &mut out)
            .is_err()
    );
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    for (unknown, known, seed) in [
        (12345, vr("vz"), 1.0),
        (vr("az"), 12345, 1.0),
        (vr("span"), vr("vz"), 1.0),
        (vr("frequency"), vr("vz"), 1.0),
        (vr("az"), vr("lift"), 1.0),
        (vr("az"), vr("span"), 1.0),
        (vr("az"), vr("vz"), f64::NAN),
        (vr("segments"), vr("vz"), 1.0),
    ] {
        let mut out = [7.0];
        let r = Common::get_directional_derivative(&inst, &[unknown], &[known], &[seed], &mut out);
        assert!(r.is_err(), "{unknown} along {known} seed {seed}");
        assert_eq!(out, [7.0], "a refused call writes nothing");
    }
    // Still usable, and empty lists are fine.
    Common::get_directional_derivative(&inst, &[], &[], &[], &mut []).unwrap();
    let mut out = [0.0];
    Common::get_directional_derivative(&inst, &[vr("x")], &[vr("x")], &[2.0], &mut out).unwrap();
    assert_eq!(out, [2.0]);
}
