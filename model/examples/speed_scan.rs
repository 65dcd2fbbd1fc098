//! The speed scan of the atlas trim against its seeded check: at each speed of
//! "start:stop:step" (default 1:12:0.25 m/s) and each case "ξ,Σdeg" (default 1,0 and 2,45),
//! the atlas trim's f beside the lowest flyable minimum that local descents from a dense
//! start lattice reach ([`batwing_model::trim::seeded_minima`]), and the COT of both.
//! Prints a Markdown table; "agree" is "yes" when the two f agree to 1e-6 relative,
//! "lower" when the trim lies below the seeded check (the check missed a family the atlas
//! found), "NO" when the seeded check found a lower flyable minimum. `--level-only` trims
//! without the atlas's nose-up starts (`AtlasOptions::nose_up_starts`), to show what they
//! add.
//!
//! `cargo run --release -p batwing-model --example speed_scan -- [--level-only] [1:12:0.25] [1,0 2,45]`

use batwing_model::orbit::{FlightCase, StartGuess};
use batwing_model::trim::{seeded_minima, trim_with, TrimOptions};
use batwing_model::{Params, WingBody};

/// The seeded check's starts: 24 phases × f ∈ {6, 8, 10, 12, 16, 22} Hz × Θ_o ∈ {−10°, 10°, 30°}.
fn seeds() -> Vec<StartGuess> {
    let mut out = Vec::new();
    for i in 0..24 {
        for f in [6.0, 8.0, 10.0, 12.0, 16.0, 22.0] {
            for o in [-10.0f64, 10.0, 30.0] {
                out.push(StartGuess {
                    pitch_phase: std::f64::consts::TAU * f64::from(i) / 24.0,
                    pitch_offset: o.to_radians(),
                    frequency_hz: f,
                    body_pitch: 0.0,
                });
            }
        }
    }
    out
}

fn main() {
    let mut range = (1.0, 12.0, 0.25);
    let mut cases: Vec<(f64, f64)> = Vec::new();
    let mut opts = TrimOptions::default();
    for a in std::env::args().skip(1) {
        if a == "--level-only" {
            opts.atlas.nose_up_starts.clear();
        } else if a.contains(':') {
            let v: Vec<f64> = a.split(':').map(|x| x.parse().expect("a number")).collect();
            range = (v[0], v[1], v[2]);
        } else {
            let v: Vec<f64> = a.split(',').map(|x| x.parse().expect("a number")).collect();
            cases.push((v[0], v[1]));
        }
    }
    if cases.is_empty() {
        cases = vec![(1.0, 0.0), (2.0, 45.0)];
    }
    let model = WingBody::new(Params::default());
    let seeds = seeds();
    println!("| U m/s | ξ | Σ ° | trim f Hz | trim Θp ° | trim COT | seeded lowest flyable f Hz | seeded Θp ° | seeded COT | minima seeded | agree |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let n = ((range.1 - range.0) / range.2).round() as usize + 1;
    for &(xi, fold) in &cases {
        for k in 0..n {
            let u = range.0 + range.2 * k as f64;
            let case = FlightCase::level(u, xi, fold.to_radians());
            let t = trim_with(&model, &case, &opts, &[]).expect("a valid case");
            let s = seeded_minima(&model, &case, &opts, &seeds).expect("a valid case");
            let best = s.iter().find(|m| m.flyable);
            let tf = t.orbit.as_ref().map(|o| o.command.frequency_hz);
            let sf = best.map(|m| m.orbit.command.frequency_hz);
            let agree = match (tf, sf) {
                (Some(a), Some(b)) if (a - b).abs() <= 1e-6 * b => "yes",
                (Some(a), Some(b)) if a < b => "lower",
                (None, None) => "yes",
                _ => "NO",
            };
            let cell =
                |v: Option<f64>, d: usize| v.map_or("—".to_string(), |x| format!("{x:.d$}"));
            println!(
                "| {u:.2} | {xi} | {fold} | {} | {} | {} | {} | {} | {} | {} | {agree} |",
                cell(tf, 5),
                cell(
                    t.orbit.as_ref().map(|o| o.command.pitch_phase.to_degrees()),
                    1
                ),
                cell(t.profile.map(|p| p.cost_of_transport), 4),
                cell(sf, 5),
                cell(best.map(|m| m.orbit.command.pitch_phase.to_degrees()), 1),
                cell(best.map(|m| m.profile.cost_of_transport), 4),
                s.len(),
            );
        }
    }
}
