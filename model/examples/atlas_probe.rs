//! Prints the atlas of cases given as "U,ξ,Σdeg" arguments: branches, their ends, the
//! minima, the trim and the cost. `--lattice P,f1/f2/..,o1/o2/..` sets the seed lattice
//! (phases count, frequencies Hz, offsets deg) to measure how dense it must be;
//! `--level-only` drops the nose-up starts (`AtlasOptions::nose_up_starts`), and
//! `--nose-up N,f,o,b` replaces them by N phases at f Hz, Θ_o o° and body pitch b°. The
//! last line sums the wingbeats over the cases.

use std::time::Instant;

use batwing_model::atlas::{atlas, AtlasOptions};
use batwing_model::orbit::{FlightCase, StartGuess};
use batwing_model::trim::{choose, TrimOptions};
use batwing_model::{Params, WingBody};

fn main() {
    let mut opts = TrimOptions::default();
    let mut cases = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--lattice" {
            let spec = args.next().expect("lattice spec");
            let parts: Vec<&str> = spec.split(',').collect();
            let list = |s: &str| {
                s.split('/')
                    .map(|v| v.parse::<f64>().unwrap())
                    .collect::<Vec<_>>()
            };
            opts.atlas = AtlasOptions {
                phases: parts[0].parse().unwrap(),
                frequencies_hz: list(parts[1]),
                pitch_offsets: list(parts[2]).iter().map(|d| d.to_radians()).collect(),
                ..AtlasOptions::default()
            };
        } else if a == "--level-only" {
            opts.atlas.nose_up_starts.clear();
        } else if a == "--nose-up" {
            let v: Vec<f64> = args
                .next()
                .expect("nose-up spec")
                .split(',')
                .map(|x| x.parse().unwrap())
                .collect();
            let n = v[0] as usize;
            opts.atlas.nose_up_starts = (0..n)
                .map(|i| StartGuess {
                    pitch_phase: std::f64::consts::TAU * i as f64 / n as f64,
                    frequency_hz: v[1],
                    pitch_offset: v[2].to_radians(),
                    body_pitch: v[3].to_radians(),
                })
                .collect();
        } else if a == "--serial" {
            opts.parallel = false;
        } else {
            let v: Vec<f64> = a.split(',').map(|x| x.parse().unwrap()).collect();
            cases.push(FlightCase::level(v[0], v[1], v[2].to_radians()));
        }
    }
    let model = WingBody::new(Params::default());
    let mut total = 0.0;
    for c in cases {
        let t0 = Instant::now();
        let a = atlas(
            &model,
            &c,
            &opts.tolerances,
            &opts.atlas,
            opts.parallel,
            &[],
        )
        .unwrap();
        let wall = t0.elapsed().as_secs_f64();
        let t = choose(&a);
        total += a.wingbeats.total();
        println!(
            "case {} m/s xi {} fold {:.0}: starts {} conv {} branches {} minima {} wall {:.3} s wingbeats starts {:.0} tracing {:.0} profiles {:.0}",
            c.speed, c.twist_ratio, c.fold_amplitude.to_degrees(), a.starts, a.starts_converged,
            a.branches.len(), a.minima.len(), wall, a.wingbeats.starts, a.wingbeats.tracing, a.wingbeats.profiles
        );
        for b in &a.branches {
            let fmin = b
                .points
                .iter()
                .map(|p| p.frequency_hz)
                .fold(f64::INFINITY, f64::min);
            let fmax = b.points.iter().map(|p| p.frequency_hz).fold(0.0, f64::max);
            println!(
                "  branch {} points {} starts {} ends {:?}/{:?} f {:.3}..{:.3}",
                b.id,
                b.points.len(),
                b.starts,
                b.forward_end,
                b.backward_end,
                fmin,
                fmax
            );
        }
        for m in &a.minima {
            println!(
                "  min br {} f {:.6} phase {:.2} offset {:.2} pitch {:.1}..{:.1} flyable {} conv {} cot {:.4} maxmu {:.3}",
                m.branch, m.orbit.command.frequency_hz, m.orbit.command.pitch_phase.to_degrees(),
                m.orbit.command.pitch_offset.to_degrees(), m.profile.body_pitch_min.to_degrees(),
                m.profile.body_pitch_max.to_degrees(), m.flyable, m.converged, m.profile.cost_of_transport,
                m.orbit.max_multiplier()
            );
        }
        match t.orbit {
            Some(o) => println!(
                "  TRIM f {:.9} phase {:.3}",
                o.command.frequency_hz,
                o.command.pitch_phase.to_degrees()
            ),
            None => println!("  TRIM none: {:?}", t.stop_reason),
        }
    }
    println!("total wingbeats {total:.0}");
}
