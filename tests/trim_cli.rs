//! `batwing trim` and `batwing atlas` through the command line: independent numbers pinned
//! through the JSON, the atlas's files, the exit code of a case with no flyable orbit.

use std::process::Command;

mod scratch;
use scratch::TestDir;

fn batwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_batwing"))
}

fn trim_json(args: &[&str]) -> (Option<i32>, serde_json::Value) {
    let out = batwing()
        .arg("trim")
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    let v = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    (out.status.code(), v)
}

/// f and COT from an independent implementation of the same model (shoulder at the centre
/// of mass, Table I defaults), RK4 at 400 steps per wingbeat for the orbit and DOP853 for
/// the power: (speed m/s, ξ, Σ deg, f Hz, its last stated digit in Hz, COT).
const INDEPENDENT: [(&str, &str, &str, f64, f64, f64); 4] = [
    ("5", "1", "0", 9.119347172079, 1e-12, 1.16722),
    ("5", "2", "90", 8.831960424604, 1e-12, 0.75766),
    ("2", "3", "45", 11.657096, 1e-6, 3.25658),
    ("8", "3", "90", 13.724139398592, 1e-12, 1.49530),
];

#[test]
fn trim_json_matches_an_independent_implementation_at_400_steps() {
    for (u, xi, fold, f_ref, digit, cot_ref) in INDEPENDENT {
        let (code, v) = trim_json(&[
            "--speed",
            u,
            "--twist",
            xi,
            "--fold",
            fold,
            "--steps-per-wingbeat",
            "400",
        ]);
        assert_eq!(code, Some(0), "{u} m/s ξ {xi} Σ {fold}: {v}");
        let f = v["frequency_hz"].as_f64().unwrap();
        let cot = v["cot"].as_f64().unwrap();
        // 1e-9 relative, or half the last digit the reference states where that is coarser.
        let f_tol = (1e-9 * f_ref).max(0.5 * digit);
        assert!(
            (f - f_ref).abs() <= f_tol,
            "{u} m/s ξ {xi} Σ {fold}: f {f} Hz vs independent {f_ref} Hz (rel {:e})",
            (f - f_ref).abs() / f_ref
        );
        assert!(
            (cot - cot_ref).abs() <= 2e-5 * cot_ref,
            "{u} m/s ξ {xi} Σ {fold}: COT {cot} vs independent {cot_ref} (rel {:e})",
            (cot - cot_ref).abs() / cot_ref
        );
        assert!(v["body_pitch_max_deg"].as_f64().unwrap().abs() < 90.0);
        assert!(v["body_pitch_min_deg"].as_f64().unwrap().abs() < 90.0);
    }
}

#[test]
fn trim_json_reports_the_atlas_and_the_multipliers() {
    let (code, v) = trim_json(&["--speed", "8", "--twist", "2", "--fold", "45"]);
    assert_eq!(code, Some(0), "{v}");
    assert_eq!(v["method"], "atlas");
    assert!(v["branches"].as_u64().unwrap() >= 2, "{v}");
    assert!(v["minima"].as_u64().unwrap() >= 2, "{v}");
    let f = v["frequency_hz"].as_f64().unwrap();
    let runner_up = v["runner_up_frequency_hz"].as_f64().unwrap();
    assert!(runner_up > f, "runner-up {runner_up} above the trim {f}");
    let moduli: Vec<f64> = (1..=4)
        .map(|k| v[format!("mu{k}_modulus")].as_f64().unwrap())
        .collect();
    assert!(moduli.windows(2).all(|w| w[0] >= w[1]), "{moduli:?}");
    assert_eq!(v["max_multiplier"].as_f64().unwrap(), moduli[0]);
    // The reduced state at ψ = 0 re-integrates: Ẋ(0) near the mean speed.
    let vx = v["initial_vx_m_s"].as_f64().unwrap();
    assert!((vx - 8.0).abs() < 3.0, "Ẋ(0) = {vx}");
    assert!(v["pitch_phase_rad"].as_f64().unwrap().is_finite());
}

#[test]
fn a_case_without_a_flyable_minimum_exits_3_and_says_so() {
    // With a 1° limit on the body pitch no orbit of this case is flyable.
    let out = batwing()
        .args([
            "trim",
            "--speed",
            "5",
            "--twist",
            "3",
            "--fold",
            "45",
            "--max-body-pitch",
            "1",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no flyable"), "{err}");
}

#[test]
fn atlas_writes_its_csv_json_and_plot() {
    let dir = TestDir::new("atlas");
    let out = batwing()
        .args([
            "atlas", "--speed", "8", "--twist", "2", "--fold", "0", "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("atlas.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "branch,pitch_phase_deg,frequency_hz,pitch_offset_deg,body_pitch_min_deg,\
         body_pitch_mean_deg,body_pitch_max_deg,cot,flyable"
    );
    assert!(csv.lines().count() > 50);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("atlas.json")).unwrap()).unwrap();
    let f = v["trim"]["orbit"]["command"]["frequency_hz"]
        .as_f64()
        .unwrap();
    assert!(f <= 9.8352 * (1.0 + 1e-5), "f {f}");
    assert!(v["atlas"]["branches"].as_array().unwrap().len() >= 2);
    let png = std::fs::read(dir.join("atlas.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
}
