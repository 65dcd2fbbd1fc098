//! BatWingAutopilot's table of variables: the plant's outputs as inputs, the plant's
//! inputs as outputs, the law as parameters. A variable's value reference is its position
//! in [`variables`].

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::LazyLock;

use crate::law::MAX_INTERVALS;
use crate::map::{INPUT_NAMES, STATE_NAMES};
use batwing_fmi::variable::{table, Row};

use crate::fmu::config::Config;
use crate::fmu::sim::{Plant, Sim};

/// A variable of BatWingAutopilot.fmu.
pub type Variable = batwing_fmi::Var<Sim>;

/// A row of the table under construction.
type R = Row<Config, Plant, Sim>;

/// What each output depends on at an instant: nothing. The outputs change only where the
/// autopilot samples (a Co-Simulation step, a completed integrator step in Model Exchange),
/// so an input set now reaches them only through the next sample: no direct feedthrough,
/// no algebraic loop with a plant whose outputs feed its inputs.
const NO_FEEDTHROUGH: &[&[batwing_fmi::variable::Dependency]] = &[];

/// SI unit of each reduced-state component.
const STATE_UNITS: [&str; 5] = ["rad", "m/s", "m/s", "rad/s", "m"];
/// SI unit of each held input.
const INPUT_UNITS: [&str; 3] = ["Hz", "rad", "rad"];
/// Unit of the orbit's rate of each reduced-state component.
const RATE_UNITS: [&str; 5] = ["rad/s", "m/s2", "m/s2", "rad/s2", "m/s"];

/// An output of the autopilot: no direct feedthrough ([`NO_FEEDTHROUGH`]).
fn output(name: &'static str, d: &'static str, f: fn(&mut Sim) -> f64) -> R {
    R::output(name, d, f).depends(NO_FEEDTHROUGH)
}

fn gain_get<const K: usize, const J: usize, const I: usize>(c: &Config) -> f64 {
    c.law.gain[K][J][I]
}
fn gain_set<const K: usize, const J: usize, const I: usize>(c: &mut Config, v: f64) {
    c.law.gain[K][J][I] = v;
}
fn held_get<const K: usize, const J: usize, const I: usize>(c: &Config) -> f64 {
    c.law.held_gain[K][J][I]
}
fn held_set<const K: usize, const J: usize, const I: usize>(c: &mut Config, v: f64) {
    c.law.held_gain[K][J][I] = v;
}
fn state_get<const K: usize, const I: usize>(c: &Config) -> f64 {
    c.law.trim_state[K][I]
}
fn state_set<const K: usize, const I: usize>(c: &mut Config, v: f64) {
    c.law.trim_state[K][I] = v;
}
fn rate_get<const K: usize, const I: usize>(c: &Config) -> f64 {
    c.law.trim_rate[K][I]
}
fn rate_set<const K: usize, const I: usize>(c: &mut Config, v: f64) {
    c.law.trim_rate[K][I] = v;
}
fn input_get<const J: usize>(c: &Config) -> f64 {
    c.law.trim_input[J]
}
fn input_set<const J: usize>(c: &mut Config, v: f64) {
    c.law.trim_input[J] = v;
}
fn authority_get<const J: usize>(c: &Config) -> f64 {
    c.law.authority[J]
}
fn authority_set<const J: usize>(c: &mut Config, v: f64) {
    c.law.authority[J] = v;
}
fn command<const J: usize>(s: &mut Sim) -> f64 {
    s.command[J]
}

/// The suffix of interval `k`'s names: none for k = 0 (the names a law with one interval
/// has), else k.
fn suffix(k: usize) -> String {
    if k == 0 {
        String::new()
    } else {
        k.to_string()
    }
}

/// The gain of interval `K` from state component `I` to input `J`:
/// `gain<k>_<input>_<state>` (no k for K = 0).
fn gain<const K: usize, const J: usize, const I: usize>() -> R {
    let name: &'static str =
        format!("gain{}_{}_{}", suffix(K), INPUT_NAMES[J], STATE_NAMES[I]).leak();
    let d: &'static str = format!(
        "Gain K_{K} from {} at ψ_{K} = 2π·{K}/M to {} (u = u* − K_k (s − s*_k)), {} per {}",
        STATE_NAMES[I], INPUT_NAMES[J], INPUT_UNITS[J], STATE_UNITS[I]
    )
    .leak();
    R::param(name, d, gain_get::<K, J, I>, gain_set::<K, J, I>)
}

/// The gains of interval `K` and input `J`, one per state component.
fn gains<const K: usize, const J: usize>() -> [R; 5] {
    [
        gain::<K, J, 0>(),
        gain::<K, J, 1>(),
        gain::<K, J, 2>(),
        gain::<K, J, 3>(),
        gain::<K, J, 4>(),
    ]
}

/// The gain of interval `K` from the previous command's input `I` to input `J`:
/// `held_gain<k>_<input>_<input>` (no k for K = 0).
fn held_gain<const K: usize, const J: usize, const I: usize>() -> R {
    let name: &'static str = format!(
        "held_gain{}_{}_{}",
        suffix(K),
        INPUT_NAMES[J],
        INPUT_NAMES[I]
    )
    .leak();
    let d: &'static str = format!(
        "Gain H_{K} from the command still in force at ψ_{K} ({}) to {} (u = u* − K_k (s − s*_k) − H_k (u_prev − u*)), {} per {}",
        INPUT_NAMES[I], INPUT_NAMES[J], INPUT_UNITS[J], INPUT_UNITS[I]
    )
    .leak();
    R::param(name, d, held_get::<K, J, I>, held_set::<K, J, I>)
}

/// The held gains of interval `K` and input `J`, one per input.
fn held_gains<const K: usize, const J: usize>() -> [R; 3] {
    [
        held_gain::<K, J, 0>(),
        held_gain::<K, J, 1>(),
        held_gain::<K, J, 2>(),
    ]
}

/// The orbit's state component `I` at ψ_K and its rate there: `trim<k>_<state>`,
/// `trim_rate<k>_<state>`.
fn trim_state<const K: usize, const I: usize>() -> [R; 2] {
    let n = STATE_NAMES[I];
    let k = suffix(K);
    let name: &'static str = format!("trim{k}_{n}").leak();
    let rate: &'static str = format!("trim_rate{k}_{n}").leak();
    let d: &'static str = format!("Trim: {n} at ψ_{K} = 2π·{K}/M (s*_{K})").leak();
    let dr: &'static str =
        format!("Trim: d{n}/dt at ψ_{K} (takes a late sample back to the crossing)").leak();
    [
        R::param(name, d, state_get::<K, I>, state_set::<K, I>).unit(STATE_UNITS[I]),
        R::param(rate, dr, rate_get::<K, I>, rate_set::<K, I>).unit(RATE_UNITS[I]),
    ]
}

/// Every parameter of interval `K`: its 15 state gains, 9 held gains, its orbit state
/// and rates.
fn interval<const K: usize>() -> Vec<R> {
    let mut rows = Vec::new();
    rows.extend(gains::<K, 0>());
    rows.extend(gains::<K, 1>());
    rows.extend(gains::<K, 2>());
    rows.extend(held_gains::<K, 0>());
    rows.extend(held_gains::<K, 1>());
    rows.extend(held_gains::<K, 2>());
    rows.extend(trim_state::<K, 0>());
    rows.extend(trim_state::<K, 1>());
    rows.extend(trim_state::<K, 2>());
    rows.extend(trim_state::<K, 3>());
    rows.extend(trim_state::<K, 4>());
    rows
}

/// The trim's input `J` and the autopilot's authority over it.
fn trim_input<const J: usize>(low: f64, high: f64) -> [R; 2] {
    let n = INPUT_NAMES[J];
    let name: &'static str = format!("trim_{n}").leak();
    let auth: &'static str = format!("authority_{n}").leak();
    let d: &'static str = format!("Trim: {n} held over the wingbeat (u*)").leak();
    let da: &'static str =
        format!("Largest change of {n} from its trim the autopilot commands").leak();
    [
        R::param(name, d, input_get::<J>, input_set::<J>)
            .unit(INPUT_UNITS[J])
            .min(low)
            .max(high),
        R::param(auth, da, authority_get::<J>, authority_set::<J>)
            .unit(INPUT_UNITS[J])
            .min(0.0),
    ]
}

#[allow(
    clippy::too_many_lines,
    reason = "the variable table, one row per variable"
)]
fn build() -> Vec<Variable> {
    let mut rows: Vec<R> = vec![
        // Inputs: the plant's outputs.
        R::input(
            "pitch",
            "Plant body pitch θ_b",
            |p| p.pitch,
            |p, v| p.pitch = v,
        )
        .unit("rad"),
        R::input("vx", "Plant forward velocity Ẋ", |p| p.vx, |p, v| p.vx = v).unit("m/s"),
        R::input("vz", "Plant vertical velocity Ż", |p| p.vz, |p, v| p.vz = v).unit("m/s"),
        R::input(
            "pitch_rate",
            "Plant pitch rate θ̇_b",
            |p| p.pitch_rate,
            |p, v| p.pitch_rate = v,
        )
        .unit("rad/s"),
        R::input("z", "Plant height Z", |p| p.z, |p, v| p.z = v).unit("m"),
        R::input(
            "wingbeat_phase",
            "Plant wingbeat phase ψ (wrapped or not; a wingbeat starts where it wraps past 0)",
            |p| p.wingbeat_phase,
            |p, v| p.wingbeat_phase = v,
        )
        .unit("rad"),
        // Outputs: the plant's inputs, held over each wingbeat.
        output(
            "frequency",
            "Flapping frequency f for the plant, held from one interval start to the next",
            command::<0>,
        )
        .unit("Hz"),
        output(
            "pitch_offset",
            "Pitch offset Θo for the plant, held from one interval start to the next",
            command::<1>,
        )
        .unit("rad"),
        output(
            "pitch_phase",
            "Pitch phase Θp for the plant, held from one interval start to the next",
            command::<2>,
        )
        .unit("rad"),
        output(
            "twist_ratio",
            "Twist ratio ξ for the plant (the trim's)",
            |s| s.twist_ratio,
        ),
        output(
            "fold_amplitude",
            "Fold amplitude Σ for the plant (the trim's)",
            |s| s.fold_amplitude,
        )
        .unit("rad"),
        output(
            "updates",
            "Wingbeat starts the autopilot has acted on",
            |s| s.updates as f64,
        ),
    ];
    rows.push(
        R::param(
            "intervals",
            "M: phase intervals per wingbeat, the law updating at each ψ_k = 2πk/M (an integer, 1 = once per wingbeat)",
            |c| c.law.intervals as f64,
            |c, v| c.law.intervals = if v.fract() == 0.0 && v >= 1.0 { v as usize } else { 0 },
        )
        .min(1.0)
        .max(MAX_INTERVALS as f64),
    );
    rows.extend(trim_input::<0>(f64::MIN_POSITIVE, 100.0));
    rows.extend(trim_input::<1>(-FRAC_PI_2, FRAC_PI_2));
    rows.extend(trim_input::<2>(-TAU, TAU));
    rows.push(
        R::param(
            "trim_twist_ratio",
            "Twist ratio ξ passed on to the plant",
            |c| c.twist_ratio,
            |c, v| c.twist_ratio = v,
        )
        .min(0.0)
        .max(10.0),
    );
    rows.push(
        R::param(
            "trim_fold_amplitude",
            "Fold amplitude Σ passed on to the plant",
            |c| c.fold_amplitude,
            |c, v| c.fold_amplitude = v,
        )
        .unit("rad")
        .min(0.0)
        .max(PI),
    );
    // One block per interval k < MAX_INTERVALS (the test below checks the count).
    rows.extend(interval::<0>());
    rows.extend(interval::<1>());
    rows.extend(interval::<2>());
    rows.extend(interval::<3>());
    rows.extend(interval::<4>());
    rows.extend(interval::<5>());
    table(rows)
}

static TABLE: LazyLock<Vec<Variable>> = LazyLock::new(build);

/// Every variable, in value-reference order.
pub fn variables() -> &'static [Variable] {
    &TABLE
}

/// The variable named `name`.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

/// The parameters of a law and its twist and fold, as (name, value) in table order: what a
/// host or an SSP parameter set sets.
pub fn parameters(config: &Config) -> Vec<(&'static str, f64)> {
    variables()
        .iter()
        .filter_map(|v| match v.access {
            batwing_fmi::variable::Access::Param { get, .. } => Some((v.name, get(config))),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_the_model_structure_is_consistent() {
        let vars = variables();
        for (k, v) in vars.iter().enumerate() {
            assert_eq!(v.vr as usize, k);
            assert_eq!(
                vars.iter().filter(|w| w.name == v.name).count(),
                1,
                "{}",
                v.name
            );
        }
        batwing_fmi::fmi2::structure::check::<Sim>().unwrap();
        let s = batwing_fmi::fmi2::structure::model_structure::<Sim>();
        assert_eq!(s.outputs.len(), 6);
        assert!(s.outputs.iter().all(|u| u.dependencies == Some(Vec::new())));
        assert!(s.derivatives.is_empty());
        let last = MAX_INTERVALS - 1;
        assert!(by_name(&format!("gain{last}_frequency_pitch")).is_some());
        assert!(by_name(&format!("held_gain{last}_pitch_phase_frequency")).is_some());
        assert!(by_name(&format!("trim_rate{last}_z")).is_some());
        assert!(by_name(&format!("gain{MAX_INTERVALS}_frequency_pitch")).is_none());
    }
}
