//! Flies the nonlinear model with the autopilot as a co-simulation host runs the two FMUs:
//! fixed communication steps (1 ms), one RK4 step of the plant per step, the autopilot
//! sampling the plant's outputs at each communication point and its command reaching the
//! plant at the next one (the order of examples/fly_by_hand.py). For each trim, each M
//! given on the command line (default 1 4 8 12) and each disturbance start (0.5, 0.75,
//! 1.0, 1.06 s) it prints the worst wingbeat-start pitch error after a 1 m/s vertical gust
//! for 0.1 s and after a pitch-moment pulse worth 5° (20 ms), and the wingbeats until every
//! later start is back within the bands (2°, 1 cm, 1 %).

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
        if std::env::var("TRACE").is_ok() && sim.is_some() && seconds < 5.0 && k % 5 == 0 {
            eprintln!("{t:.3} θ {:.2}° θ̇ {:.1} vx {:.3} vz {:.3} z {:.4} ψ {:.2} u {:.3} {:.2}° {:.2}° finite {}", state.body.pitch.to_degrees(), state.body.pitch_rate, state.body.vx, state.body.vz, state.body.z, state.wrapped_phase(), held[0], held[1].to_degrees(), held[2].to_degrees(), next.is_finite());
        }
        if !next.is_finite() || next.body.pitch.abs() > 3.0 {
            starts.push((t, f64::NAN, f64::NAN, f64::NAN));
            return starts;
        }
        let (w0, w1) = (
            (state.wingbeat_phase / TAU).floor(),
            (next.wingbeat_phase / TAU).floor(),
        );
        if w1 > w0 {
            let f = (w1 * TAU - state.wingbeat_phase) / (next.wingbeat_phase - state.wingbeat_phase);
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
    let later: Vec<usize> = (0..starts.len()).filter(|&k| starts[k].0 >= after).collect();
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

fn main() {
    let params = Params::default();
    let model = WingBody::new(params.clone());
    let pulse = 0.02;
    let moment = 2.0 * params.body_pitch_inertia * 5f64.to_radians() / (pulse * pulse);
    let env = |n: &str, d: f64| std::env::var(n).map_or(d, |v| v.parse::<f64>().expect(n));
    let h = env("HOST_STEP", 1e-3);
    let design_step = env("DESIGN_STEP", h);
    let intervals: Vec<usize> = std::env::args().skip(1).map(|a| a.parse().expect("M")).collect();
    let intervals = if intervals.is_empty() { vec![1, 4, 8, 12] } else { intervals };
    let starts_at: Vec<f64> = std::env::var("STARTS")
        .map_or("0.5,0.75,1.0,1.06".into(), |v| v)
        .split(',')
        .map(|v| v.parse().expect("STARTS"))
        .collect();
    let brief = std::env::var("BRIEF").is_ok();
    let only: Option<f64> = std::env::var("SPEED").ok().map(|v| v.parse().unwrap());
    for (speed, twist) in [(5.0, 1.0), (8.0, 2.0), (2.0, 3.0)] {
        if only.is_some_and(|s| s != speed) {
            continue;
        }
        let case = FlightCase::level(speed, twist, 45f64.to_radians());
        let orbit = trim(&params, &case).expect("trim").orbit.expect("orbit");
        let pitch = orbit.initial_reduced()[0];
        let (open, _) = score(&fly(&model, &orbit, None, h, 10.0, |_| Disturbance::NONE), pitch, speed, 0.0);
        println!("{speed} m/s ξ{twist}: open loop worst {open:.2}°");
        for &m in &intervals {
            let mut w = Weights {
                intervals: m,
                host_step: design_step,
                ..Weights::default()
            };
            w.input.iter_mut().for_each(|a| *a *= env("RW", 1.0));
            w.input_step.iter_mut().for_each(|a| *a *= env("SW", 1.0));
            w.state.iter_mut().for_each(|a| *a *= env("QW", 1.0));
            w.authority.iter_mut().for_each(|a| *a *= env("AUTH", 1.0));
            w.input[0] *= env("RWF", 1.0);
            w.input[1] *= env("RWO", 1.0);
            w.input[2] *= env("RWP", 1.0);
            let (law, mu) = match periodic_design(&model, &orbit, &w) {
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
            let (held, _) = score(&fly(&model, &orbit, Some(&config), h, 10.0, |_| Disturbance::NONE), pitch, speed, 0.0);
            let mut line = format!("  M {m:>2} |μ| {:.3} hold {held:.3}° |", mu[0].modulus);
            for &t0 in &starts_at {
                let gust = |t: f64| Disturbance {
                    gust_vz: if (t0..t0 + 0.1).contains(&t) { env("GUST", 1.0) } else { 0.0 },
                    ..Disturbance::NONE
                };
                let kick = |t: f64| Disturbance {
                    external_pitch_moment: if (t0..t0 + pulse).contains(&t) { moment } else { 0.0 },
                    ..Disturbance::NONE
                };
                let (g, gn) = score(&fly(&model, &orbit, Some(&config), h, t0 + 2.0, gust), pitch, speed, t0 + 0.1);
                let (p, pn) = score(&fly(&model, &orbit, Some(&config), h, t0 + 2.0, kick), pitch, speed, t0 + pulse);
                let n = |x: Option<usize>| x.map_or("-".to_string(), |v| v.to_string());
                line += &format!(" {t0}: gust {g:.1}°/{} pulse {p:.1}°/{} |", n(gn), n(pn));
            }
            if brief {
                let ok = line.matches("°/").count() - line.matches("NaN°/-").count() - line.matches("°/-").count() + line.matches("NaN°/-").count();
                println!("  M {m:>2} |μ| {:.3}: {ok} of {} recovered", mu[0].modulus, 2 * starts_at.len());
            } else {
                println!("{line}");
            }
        }
    }
}
