//! The atlas trim: known lower orbits are reached and flyable, the lowest flyable minimum is
//! the one kept, the Floquet multipliers agree with a finite-difference monodromy, and the
//! trim is one answer whether it runs alone or in a sweep.

use batwing_model::atlas::atlas;
use batwing_model::floquet::{finite_difference_monodromy, multipliers};
use batwing_model::orbit::FlightCase;
use batwing_model::sweep::{solve_case, sweep, SweepGrid};
use batwing_model::trim::{choose, seeded_minima, trim_with, TrimOptions};
use batwing_model::{Params, WingBody};

fn model() -> WingBody {
    WingBody::new(Params::default())
}

/// Known orbits (each re-solved as a genuine turning point by an independent
/// implementation of the model): speed m/s, ξ, Σ degrees, f Hz.
const KNOWN: [(f64, f64, f64, f64); 4] = [
    (5.0, 3.0, 45.0, 9.5408),
    (8.0, 2.0, 45.0, 9.0901),
    (8.0, 1.5, 45.0, 9.4839),
    (8.0, 2.0, 0.0, 9.8352),
];

#[test]
fn the_trim_reaches_every_known_orbit_and_it_is_flyable() {
    let model = model();
    let opts = TrimOptions::default();
    for (u, xi, fold, known) in KNOWN {
        let r = trim_with(
            &model,
            &FlightCase::level(u, xi, fold.to_radians()),
            &opts,
            &[],
        )
        .unwrap();
        assert!(r.converged, "{u} m/s ξ {xi} Σ {fold}: {:?}", r.stop_reason);
        let o = r.orbit.as_ref().unwrap();
        let f = o.command.frequency_hz;
        assert!(
            f <= known * (1.0 + 1e-5),
            "{u} m/s ξ {xi} Σ {fold}: trim f {f} Hz above the known {known} Hz"
        );
        let pitch = r.profile.unwrap().max_abs_body_pitch().to_degrees();
        assert!(pitch < 90.0, "{u} m/s ξ {xi} Σ {fold}: body pitch {pitch}°");
        assert!(o.residual <= 1e-9, "residual {}", o.residual);
    }
}

#[test]
fn the_trim_is_the_lowest_flyable_minimum_not_the_highest() {
    // Cases at three speeds whose atlases hold two or more flyable minima of different f:
    // keeping the highest (or any but the lowest) fails here.
    let model = model();
    let opts = TrimOptions::default();
    let mut checked = std::collections::BTreeSet::new();
    for (u, xi, fold) in [
        (2.0, 1.0, 0.0),
        (5.0, 3.0, 45.0),
        (8.0, 2.0, 45.0),
        (8.0, 1.0, 0.0),
    ] {
        let case = FlightCase::level(u, xi, f64::to_radians(fold));
        let a = atlas(
            &model,
            &case,
            &opts.tolerances,
            &opts.atlas,
            opts.parallel,
            &[],
        )
        .unwrap();
        let flyable: Vec<f64> = a
            .minima
            .iter()
            .filter(|m| m.flyable && m.converged)
            .map(|m| m.orbit.command.frequency_hz)
            .collect();
        let lowest = flyable.iter().cloned().fold(f64::INFINITY, f64::min);
        let highest = flyable.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let t = choose(&a);
        let f = t.orbit.unwrap().command.frequency_hz;
        assert_eq!(f, lowest, "{u} m/s ξ {xi} Σ {fold}: minima {flyable:?}");
        if highest > lowest * (1.0 + 1e-6) {
            checked.insert(u as i64);
            let r = t.runner_up.expect("a runner-up");
            assert!(r.frequency_hz > f && r.flyable);
        }
    }
    assert!(
        checked.len() >= 2,
        "two flyable minima of different f at two speeds or more: {checked:?}"
    );
}

#[test]
fn floquet_multipliers_agree_with_a_finite_difference_monodromy() {
    let model = model();
    for (u, xi, fold) in [(5.0, 1.0, 0.0), (8.0, 2.0, 45.0), (2.0, 3.0, 90.0)] {
        let case = FlightCase::level(u, xi, f64::to_radians(fold));
        let r = trim_with(&model, &case, &TrimOptions::default(), &[]).unwrap();
        let o = r.orbit.unwrap();
        assert_eq!(o.multipliers.len(), 4);
        let fd = multipliers(&finite_difference_monodromy(
            &model,
            &o.command,
            &o.initial_reduced(),
            1e-6,
        ));
        for (a, b) in o.multipliers.iter().zip(&fd) {
            let (za, zb) = (
                nalgebra::Complex::from_polar(a.modulus, a.argument),
                nalgebra::Complex::from_polar(b.modulus, b.argument),
            );
            assert!(
                (za - zb).norm() <= 1e-4 * (1.0 + zb.norm()),
                "{u} m/s ξ {xi} Σ {fold}: shooting μ {za} vs finite-difference μ {zb}"
            );
        }
        // The body has no pitch stiffness: one mode grows.
        assert!(o.max_multiplier() > 1.0, "max |μ| {}", o.max_multiplier());
    }
}

fn grid_27() -> SweepGrid {
    SweepGrid {
        speeds: vec![2.0, 5.0, 8.0],
        twists: vec![1.0, 2.0, 3.0],
        folds: [0.0f64, 45.0, 90.0]
            .iter()
            .map(|d| d.to_radians())
            .collect(),
    }
}

#[test]
fn sweep_and_trim_give_the_same_orbit_on_the_27_case_grid() {
    let model = model();
    let opts = TrimOptions::default();
    let swept = sweep(&model, &grid_27(), &opts, &|_| {}).unwrap();
    assert_eq!(swept.len(), 27);
    for s in &swept {
        let c = s.trim.case;
        let alone = solve_case(&model, &c, &opts, &[]).unwrap();
        assert!(
            alone.trim.converged && s.trim.converged,
            "{} m/s ξ {} Σ {:.0}°: {:?} / {:?}",
            c.speed,
            c.twist_ratio,
            c.fold_amplitude.to_degrees(),
            alone.trim.stop_reason,
            s.trim.stop_reason
        );
        let (fa, fs) = (
            alone.trim.orbit.as_ref().unwrap().command.frequency_hz,
            s.trim.orbit.as_ref().unwrap().command.frequency_hz,
        );
        assert!(
            (fa - fs).abs() <= 1e-9 * fa,
            "{} m/s ξ {} Σ {:.0}°: trim {fa} Hz, sweep {fs} Hz",
            c.speed,
            c.twist_ratio,
            c.fold_amplitude.to_degrees()
        );
    }
}

#[test]
fn the_flat_wing_converges_at_every_speed_and_f_jumps_only_at_a_branch_change() {
    let model = model();
    let opts = TrimOptions::default();
    let speeds: Vec<f64> = (0..23).map(|k| 1.0 + 0.5 * k as f64).collect();
    let atlases: Vec<_> = speeds
        .iter()
        .map(|&u| {
            atlas(
                &model,
                &FlightCase::level(u, 1.0, 0.0),
                &opts.tolerances,
                &opts.atlas,
                opts.parallel,
                &[],
            )
            .unwrap()
        })
        .collect();
    let chosen: Vec<_> = atlases
        .iter()
        .zip(&speeds)
        .map(|(a, u)| {
            a.lowest_flyable()
                .unwrap_or_else(|| panic!("{u} m/s: no flyable minimum"))
                .orbit
                .command
        })
        .collect();
    // A minimum of `a` that continues the command `c` of a neighbouring speed: Θ_p within
    // 25° and f within 12 %.
    let continues = |a: &batwing_model::atlas::Atlas, c: &batwing_model::WingCommand| {
        a.minima.iter().any(|m| {
            let d = &m.orbit.command;
            batwing_model::orbit::wrap_phase(d.pitch_phase - c.pitch_phase).abs()
                < 25f64.to_radians()
                && (d.frequency_hz - c.frequency_hz).abs() < 0.12 * c.frequency_hz
        })
    };
    for i in 0..speeds.len() - 1 {
        let (c0, c1) = (&chosen[i], &chosen[i + 1]);
        let jump = (c1.frequency_hz - c0.frequency_hz).abs() > 0.08 * c0.frequency_hz
            || batwing_model::orbit::wrap_phase(c1.pitch_phase - c0.pitch_phase).abs()
                > 25f64.to_radians();
        if jump {
            // A real branch change: both minima are in both neighbours' atlases.
            assert!(
                continues(&atlases[i], c1) && continues(&atlases[i + 1], c0),
                "f jumps from {} Hz (Θp {:.1}°) at {} m/s to {} Hz (Θp {:.1}°) at {} m/s \
                 without the atlas showing both minima at both speeds",
                c0.frequency_hz,
                c0.pitch_phase.to_degrees(),
                speeds[i],
                c1.frequency_hz,
                c1.pitch_phase.to_degrees(),
                speeds[i + 1]
            );
        }
    }
}

/// The seeded check's starts: 24 phases × f ∈ {6, 8, 10, 12, 16, 22} Hz × Θ_o ∈ {−10°,
/// 10°, 30°}, each descended to its nearest minimum by the local trim's one-way walk.
fn dense_starts() -> Vec<batwing_model::orbit::StartGuess> {
    let mut out = Vec::new();
    for i in 0..24 {
        for f in [6.0, 8.0, 10.0, 12.0, 16.0, 22.0] {
            for o in [-10.0f64, 10.0, 30.0] {
                out.push(batwing_model::orbit::StartGuess {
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

#[test]
fn the_atlas_steps_over_no_family_at_8_5_ms_twist_2_fold_45() {
    // Between two traced families here lies a third whose flyable minimum is about 5 %
    // lower in f than the next one. A continuation step whose corrector slid far along its
    // hyperplane (0.55 in the weighted metric against the 0.2 step limit) jumped over it,
    // and the trim kept the higher minimum. The seeded check reaches it from a dense start
    // lattice by one-way descents, without the atlas's walk.
    let model = model();
    let opts = TrimOptions::default();
    let case = FlightCase::level(8.5, 2.0, 45f64.to_radians());
    let seeded = seeded_minima(&model, &case, &opts, &dense_starts()).unwrap();
    let lowest = seeded
        .iter()
        .find(|m| m.flyable)
        .expect("the seeded check finds a flyable minimum");
    let f_seeded = lowest.orbit.command.frequency_hz;
    let a = atlas(
        &model,
        &case,
        &opts.tolerances,
        &opts.atlas,
        opts.parallel,
        &[],
    )
    .unwrap();
    let t = choose(&a);
    let f = t.orbit.expect("a trim").command.frequency_hz;
    assert!(
        f <= f_seeded * (1.0 + 1e-6),
        "atlas trim {f} Hz above the seeded check's lowest flyable minimum {f_seeded} Hz \
         (Θp {:.1}°): the atlas skipped a family; its minima {:?}",
        lowest.orbit.command.pitch_phase.to_degrees(),
        a.minima
            .iter()
            .map(|m| (m.orbit.command.frequency_hz, m.flyable))
            .collect::<Vec<_>>()
    );
    // Every located minimum of the seeded check at or below the trim is in the atlas.
    for m in seeded.iter().filter(|m| m.orbit.command.frequency_hz <= f) {
        let g = m.orbit.command.frequency_hz;
        assert!(
            a.minima
                .iter()
                .any(|x| (x.orbit.command.frequency_hz - g).abs() <= 1e-6 * g),
            "seeded minimum {g} Hz missing from the atlas"
        );
    }
}

#[test]
fn the_trim_reaches_the_nose_up_family_at_6_5_and_6_75_ms_twist_2_fold_45() {
    // Here a family flown with the body 17°–59° nose-up (Θp ≈ 67°, Θo ≈ −18°) holds a
    // flyable minimum 1.6 % (6.5 m/s) and 3.6 % (6.75 m/s) below the level family's.
    // Starts with the body level converge onto it only in narrow windows of Θp that the
    // 12-phase lattice misses, and the trim kept the level family's minimum. The seeded
    // check reaches it by one-way descents from its dense lattice's Θo = −10° starts at
    // Θp 15°, 45° and 75° (at 6.5 m/s only 2 of its 432 starts do).
    let model = model();
    let opts = TrimOptions::default();
    let column: Vec<_> = dense_starts()
        .into_iter()
        .filter(|s| {
            let deg = s.pitch_phase.to_degrees();
            [15.0, 45.0, 75.0].iter().any(|c| (deg - c).abs() < 1e-9)
                && (s.pitch_offset.to_degrees() + 10.0).abs() < 1e-9
        })
        .collect();
    assert_eq!(column.len(), 18);
    for (u, level_family_hz) in [(6.5, 9.4918), (6.75, 9.6347)] {
        let case = FlightCase::level(u, 2.0, 45f64.to_radians());
        let seeded = seeded_minima(&model, &case, &opts, &column).unwrap();
        let f_seeded = seeded
            .iter()
            .find(|m| m.flyable)
            .expect("the seeded check finds a flyable minimum")
            .orbit
            .command
            .frequency_hz;
        assert!(
            f_seeded < 0.99 * level_family_hz,
            "{u} m/s: the seeded check's {f_seeded} Hz is not below the level family"
        );
        let t = trim_with(&model, &case, &opts, &[]).unwrap();
        let o = t.orbit.expect("a trim");
        let f = o.command.frequency_hz;
        assert!(
            (f - f_seeded).abs() <= 1e-6 * f_seeded,
            "{u} m/s: trim {f} Hz (Θp {:.1}°) against the seeded check's lowest flyable \
             minimum {f_seeded} Hz",
            o.command.pitch_phase.to_degrees()
        );
        assert!(t.profile.unwrap().flyable(opts.atlas.max_body_pitch));
    }
}
