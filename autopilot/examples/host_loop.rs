//! Flies the nonlinear model with the autopilot as a co-simulation host runs the two FMUs:
//! fixed communication steps (1 ms), one RK4 step of the plant per step, the autopilot
//! sampling the plant's outputs at each communication point and its command reaching the
//! plant at the next one (the order of examples/fly_by_hand.py). For each trim, each M
//! given on the command line (default 1 6) and each disturbance start (`STARTS`, default
//! 0.5, 0.75, 1.0, 1.06 s) it flies a vertical gust of `GUST` m/s (default 1) for 0.1 s and
//! a pitch-moment pulse worth 5° (20 ms), and prints how many are rejected within 10
//! wingbeats; without `BRIEF`, also each one's worst wingbeat-start pitch error after it and
//! the wingbeats until every later start is back within the bands (2°, 1 cm, 1 %).
//! `SPEED` picks one trim; `HOST_STEP` and `DESIGN_STEP` (s) the host's step and the one
//! the design assumes; `QW`, `RW`, `SW` and `AUTH` scale the state, deviation and step
//! weights and the authority.

use std::f64::consts::TAU;

use batwing_autopilot::fmu::config::Config;
use batwing_autopilot::fmu::sim::{Plant, Sim};
use batwing_autopilot::periodic::periodic_design;
use batwing_autopilot::Weights;
use batwing_model::integrate::{PoseCache, Surroundings};
use batwing_model::trim::trim;
use batwing_model::{Disturbance, FlightCase, FlightState, Orbit, Params, WingBody, WingCommand};

/// Plant outputs the autopilot reads.
fn outputs(s: &FlightState) -> Plant {
    let b = s.body;
    Plant {
        pitch: b.pitch,
        vx: b.vx,
        vz: b.vz,
        pitch_rate: b.pitch_rate,
        z: b.z,
        wingbeat_phase: s.wrapped_phase(),
    }
}

/// Wingbeat starts as (t, pitch, z, x).
type Start = (f64, f64, f64, f64);

/// Flies `seconds` s at host step `h` with the law of `config` (none: open loop).
fn fly(
    model: &WingBody,
    orbit: &Orbit,
    config: Option<&Config>,
    h: f64,
    seconds: f64,
    disturbance: impl Fn(f64) -> Disturbance,
) -> Vec<Start> {
    let c = orbit.command;
    let mut state = orbit.initial_state();
    let mut sim = config.map(|cfg| Sim::new(cfg, outputs(&state), 0.0));
    let mut held = [c.frequency_hz, c.pitch_offset, c.pitch_phase];
    let mut cache = PoseCache::default();
    let mut starts = vec![(0.0, state.body.pitch, state.body.z, state.body.x)];
    let n = (seconds / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        if let Some(s) = sim.as_mut() {
            s.plant = outputs(&state);
            let to_plant = s.command;
            s.do_step(h);
            held = to_plant;
        }
        let cmd = WingCommand {
            frequency_hz: held[0],
            pitch_offset: held[1],
            pitch_phase: held[2],
            ..c
        };
        let d = disturbance(t);
        let around = Surroundings {
            held: None,
            disturbance: &d,
        };
        let next = model.integrate_disturbed(&cmd, around, &state, h, 1, &mut cache);
        if !next.is_finite() || next.body.pitch.abs() > 3.0 {
            starts.push((t, f64::NAN, f64::NAN, f64::NAN));
            return starts;
        }
        let (w0, w1) = (
            (state.wingbeat_phase / TAU).floor(),
            (next.wingbeat_phase / TAU).floor(),
        );
        if w1 > w0 {
            let f =
                (w1 * TAU - state.wingbeat_phase) / (next.wingbeat_phase - state.wingbeat_phase);
            let at = |a: f64, b: f64| a + f * (b - a);
            starts.push((
                t + f * h,
                at(state.body.pitch, next.body.pitch),
                at(state.body.z, next.body.z),
                at(state.body.x, next.body.x),
            ));
        }
        state = next;
    }
    starts
}

/// (worst |Δθ| ° after `after`, wingbeats to recover or none).
fn score(starts: &[Start], pitch: f64, speed: f64, after: f64) -> (f64, Option<usize>) {
    let ok = |k: usize| {
        let (t, p, z, x) = starts[k];
        let du = if k == 0 {
            0.0
        } else {
            let (t0, _, _, x0) = starts[k - 1];
            ((x - x0) / (t - t0) / speed - 1.0).abs()
        };
        (p - pitch).abs() <= 2f64.to_radians() && z.abs() <= 0.01 && du <= 0.01
    };
    if starts.last().is_some_and(|s| s.1.is_nan()) {
        return (f64::NAN, None);
    }
    let later: Vec<usize> = (0..starts.len())
        .filter(|&k| starts[k].0 >= after)
        .collect();
    let worst = later
        .iter()
        .map(|&k| (starts[k].1 - pitch).abs().to_degrees())
        .fold(0.0, |a: f64, b| if b.is_nan() { b } else { a.max(b) });
    let last_out = later.iter().rposition(|&k| !ok(k));
    let n = match last_out {
        None => Some(0),
        Some(i) if i + 1 < later.len() => Some(i + 1),
        Some(_) => None,
    };
    (worst, n)
}

/// A number from the environment variable `name`, else `default`.
fn env(name: &str, default: f64) -> f64 {
    std::env::var(name).map_or(default, |v| v.parse::<f64>().expect(name))
}

/// The default weights with M = `m`, the design's host step `design_step` and the
/// environment's scales applied.
fn weights(m: usize, design_step: f64) -> Weights {
    let mut w = Weights {
        intervals: m,
        host_step: design_step,
        ..Weights::default()
    };
    w.input.iter_mut().for_each(|a| *a *= env("RW", 1.0));
    w.input_step.iter_mut().for_each(|a| *a *= env("SW", 1.0));
    w.state.iter_mut().for_each(|a| *a *= env("QW", 1.0));
    w.authority.iter_mut().for_each(|a| *a *= env("AUTH", 1.0));
    w
}

/// The experiment's settings.
struct Setup {
    model: WingBody,
    h: f64,
    moment: f64,
    pulse: f64,
    starts: Vec<f64>,
}

/// Flies a gust and a pulse from each start under `config`; returns one
/// (peak °, wingbeats to recover) per flight, gust then pulse.
fn disturbed(
    setup: &Setup,
    orbit: &Orbit,
    config: &Config,
    speed: f64,
) -> Vec<(f64, Option<usize>)> {
    let pitch = orbit.initial_reduced()[0];
    let mut out = Vec::new();
    for &t0 in &setup.starts {
        let gust_vz = env("GUST", 1.0);
        let gust = |t: f64| Disturbance {
            gust_vz: if (t0..t0 + 0.1).contains(&t) {
                gust_vz
            } else {
                0.0
            },
            ..Disturbance::NONE
        };
        let (moment, pulse) = (setup.moment, setup.pulse);
        let kick = |t: f64| Disturbance {
            external_pitch_moment: if (t0..t0 + pulse).contains(&t) {
                moment
            } else {
                0.0
            },
            ..Disturbance::NONE
        };
        let g = fly(&setup.model, orbit, Some(config), setup.h, t0 + 2.0, gust);
        out.push(score(&g, pitch, speed, t0 + 0.1));
        let p = fly(&setup.model, orbit, Some(config), setup.h, t0 + 2.0, kick);
        out.push(score(&p, pitch, speed, t0 + pulse));
    }
    out
}

/// The disturbance start times of `STARTS` (s, comma-separated), default 0.5, 0.75, 1.0,
/// 1.06.
fn starts() -> Vec<f64> {
    std::env::var("STARTS")
        .map_or("0.5,0.75,1.0,1.06".into(), |v| v)
        .split(',')
        .map(|v| v.parse().expect("STARTS"))
        .collect()
}

fn main() {
    let params = Params::default();
    let pulse = 0.02;
    let h = env("HOST_STEP", 1e-3);
    let design_step = env("DESIGN_STEP", h);
    let mut intervals: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("M"))
        .collect();
    if intervals.is_empty() {
        intervals = vec![1, 6];
    }
    let setup = Setup {
        model: WingBody::new(params.clone()),
        h,
        moment: 2.0 * params.body_pitch_inertia * 5f64.to_radians() / (pulse * pulse),
        pulse,
        starts: starts(),
    };
    let brief = std::env::var("BRIEF").is_ok();
    let only: Option<f64> = std::env::var("SPEED")
        .ok()
        .map(|v| v.parse().expect("SPEED"));
    for (speed, twist) in [(5.0, 1.0), (8.0, 2.0), (2.0, 3.0)] {
        if only.is_some_and(|s| s != speed) {
            continue;
        }
        let case = FlightCase::level(speed, twist, 45f64.to_radians());
        let orbit = trim(&params, &case).expect("trim").orbit.expect("orbit");
        let pitch = orbit.initial_reduced()[0];
        let calm = |_| Disturbance::NONE;
        let (open, _) = score(
            &fly(&setup.model, &orbit, None, h, 10.0, calm),
            pitch,
            speed,
            0.0,
        );
        println!("{speed} m/s ξ{twist}: open loop worst {open:.2}°");
        for &m in &intervals {
            let (law, mu) = match periodic_design(&setup.model, &orbit, &weights(m, design_step)) {
                Ok(l) => l,
                Err(e) => {
                    println!("  M {m}: refused: {e}");
                    continue;
                }
            };
            let config = Config {
                law,
                twist_ratio: orbit.command.twist_ratio,
                fold_amplitude: orbit.command.fold_amplitude,
            };
            let flight = fly(&setup.model, &orbit, Some(&config), h, 10.0, calm);
            let (held, _) = score(&flight, pitch, speed, 0.0);
            let results = disturbed(&setup, &orbit, &config, speed);
            let ok = results
                .iter()
                .filter(|(_, n)| n.is_some_and(|n| n <= 10))
                .count();
            let mut line = format!(
                "  M {m:>2} |μ| {:.3} hold {held:.3}°: {ok} of {} rejected within 10 wingbeats",
                mu[0].modulus,
                results.len()
            );
            if !brief {
                let n = |x: Option<usize>| x.map_or("-".to_string(), |v| v.to_string());
                for (t0, r) in setup.starts.iter().zip(results.chunks(2)) {
                    line += &format!(
                        " | {t0}: gust {:.1}°/{} pulse {:.1}°/{}",
                        r[0].0,
                        n(r[0].1),
                        r[1].0,
                        n(r[1].1)
                    );
                }
            }
            println!("{line}");
        }
    }
}
