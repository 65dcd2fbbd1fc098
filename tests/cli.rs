//! The `batwing` command line: JSON output, the exit-code contract (0 success, 1 refused
//! value or I/O, 2 usage, 3 no flyable orbit), output folders checked before computing,
//! refusal of bad input, and the outputs of `sweep`, `wingbeat` and `paper` with their values.

#![allow(
    clippy::too_many_lines,
    reason = "each test (or bench) reads as one scenario from start to end"
)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod scratch;
use scratch::TestDir;

fn batwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_batwing"))
}

fn run(args: &[&str]) -> Output {
    batwing().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The rows of a CSV file as maps from column name to text.
fn csv_rows(path: &Path) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key].parse().unwrap()
}

fn trim_json(args: &[&str]) -> (Option<i32>, serde_json::Value) {
    let mut a = vec!["trim"];
    a.extend_from_slice(args);
    a.push("--json");
    let o = run(&a);
    let v = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!("{a:?}: {e}: {}", stderr(&o));
    });
    (o.status.code(), v)
}

#[test]
fn trim_json_has_exactly_the_documented_keys() {
    let out = batwing()
        .args([
            "trim", "--speed", "5", "--twist", "1", "--fold", "0", "--json",
        ])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort();
    let mut want = vec![
        "speed",
        "twist",
        "fold_deg",
        "converged",
        "frequency_hz",
        "pitch_phase_deg",
        "pitch_offset_deg",
        "body_pitch_mean_deg",
        "body_pitch_range_deg",
        "cot",
        "mean_power_w",
        "mean_power_unclamped_w",
        "peak_power_w",
        "fold_power_w",
        "residual",
        "starts",
        "starts_converged",
        "wall_s",
        "method",
        "pitch_phase_rad",
        "pitch_offset_rad",
        "initial_body_pitch_rad",
        "initial_vx_m_s",
        "initial_vz_m_s",
        "initial_pitch_rate_rad_s",
        "body_pitch_min_deg",
        "body_pitch_max_deg",
        "branches",
        "minima",
        "runner_up_frequency_hz",
        "runner_up_pitch_phase_deg",
        "lowest_unflyable_frequency_hz",
        "lowest_unflyable_pitch_phase_deg",
        "lowest_unflyable_max_abs_body_pitch_deg",
        "mu1_modulus",
        "mu1_argument_deg",
        "mu2_modulus",
        "mu2_argument_deg",
        "mu3_modulus",
        "mu3_argument_deg",
        "mu4_modulus",
        "mu4_argument_deg",
        "max_multiplier",
        "wingbeats",
    ];
    want.sort();
    assert_eq!(keys, want);
    assert_eq!(v["converged"], true);
    assert!(v["residual"].as_f64().unwrap() <= 1e-9);
    let f = v["frequency_hz"].as_f64().unwrap();
    assert!(f > 1.0 && f < 40.0, "f = {f}");
}

#[test]
fn bad_input_is_refused_with_a_reason() {
    for (args, needle) in [
        (vec!["trim", "--speed", "0"], "speed"),
        (vec!["trim", "--speed", "-3"], "speed"),
        (vec!["trim", "--speed", "NaN"], "speed"),
        (vec!["trim", "--speed", "5", "--twist", "-1"], "twist"),
        (vec!["trim", "--speed", "5", "--fold", "181"], "fold"),
        (
            vec!["sweep", "--speeds", "2,x", "--out", "/tmp/never"],
            "speeds",
        ),
    ] {
        let out = batwing().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn params_file_with_unknown_key_is_refused() {
    let dir = TestDir::new("cli-params");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "span = 0.36\nwingspan = 0.4\n").unwrap();
    let out = batwing()
        .args(["trim", "--speed", "5", "--params", bad.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("wingspan"));
    let nan = dir.join("nan.toml");
    std::fs::write(&nan, "span = nan\n").unwrap();
    let out = batwing()
        .args(["trim", "--speed", "5", "--params", nan.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("span"));
}

#[test]
fn sweep_writes_csv_and_maps() {
    let dir = TestDir::new("sweep");
    let out = batwing()
        .args([
            "sweep",
            "--speeds",
            "5",
            "--twist",
            "1,2",
            "--fold",
            "0,45",
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.code() == Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(csv.starts_with("speed,twist,fold_deg,converged,frequency_hz"));
    let png = std::fs::read(dir.join("cot_map_5ms.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn help_states_the_exit_codes() {
    let o = run(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let help = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "Exit codes",
        "0  success",
        "1  a value was refused",
        "2  usage error",
        "3  no (flyable) periodic orbit",
    ] {
        assert!(help.contains(needle), "--help lacks {needle:?}:\n{help}");
    }
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        vec!["trim", "--speed", "abc"],
        vec!["trim"],
        vec!["trim", "--speed", "5", "--bogus"],
        vec!["frobnicate"],
        vec!["wingbeat", "--speed"],
        // The hidden alias of `wingbeat` parses the same.
        vec!["cycle", "--speed"],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains("error:") && !err.contains("batwing: error"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn negative_numbers_in_lists_are_values_and_refused() {
    let dir = TestDir::new("negative");
    let never = dir.join("never");
    for (args, needle) in [
        (vec!["sweep", "--speeds", "-1,5"], "--speed -1"),
        (vec!["sweep", "--speeds", "-1:5:1"], "--speed -1"),
        (
            vec!["sweep", "--speeds", "5", "--twist", "-1,2"],
            "--twist -1",
        ),
        (
            vec!["paper", "--speeds", "5", "--fold", "-15,0"],
            "--fold -15",
        ),
    ] {
        let mut a = args.clone();
        a.extend(["--out", never.to_str().unwrap()]);
        let o = run(&a);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{a:?}: {err}");
        assert!(err.contains(needle), "{a:?}: {err}");
        assert!(!err.contains("unexpected argument"), "{a:?}: {err}");
        assert!(!never.exists(), "{a:?} created its output before refusing");
    }
}

#[test]
fn no_flyable_orbit_exits_3_and_still_reports() {
    // 8 m/s, ξ = 3 with the local search: it stops at its iteration limit with the body
    // upside down (the atlas finds a flyable orbit there).
    let (code, v) = trim_json(&["--speed", "8", "--twist", "3", "--local"]);
    assert_eq!(code, Some(3), "{v}");
    assert_eq!(v["converged"], false);
    let dir = TestDir::new("wingbeat-fail");
    let o = run(&[
        "wingbeat",
        "--speed",
        "8",
        "--twist",
        "3",
        "--local",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("no periodic orbit at 8 m/s"), "{err}");
    // The files are still written; the body pitch shows why the plot carries a warning.
    let rows = csv_rows(&dir.join("cycle.csv"));
    let pitch = rows
        .iter()
        .map(|r| num(r, "body_pitch_deg").abs())
        .fold(0.0, f64::max);
    assert!(pitch > 90.0, "max |θ_b| = {pitch}°");
    assert_eq!(&std::fs::read(dir.join("cycle.png")).unwrap()[1..4], b"PNG");
}

#[test]
fn output_folders_are_checked_before_computing() {
    let dir = TestDir::new("out-check");
    let file = dir.join("a-file");
    std::fs::write(&file, "keep me").unwrap();
    let below = file.join("sub");
    let read_only = dir.join("read-only");
    std::fs::create_dir(&read_only).unwrap();
    let mut perms = std::fs::metadata(&read_only).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o555);
    std::fs::set_permissions(&read_only, perms).unwrap();
    // root writes into a 0o555 folder; sysfs refuses everyone.
    let read_only = if std::fs::write(read_only.join("probe"), "").is_ok() {
        PathBuf::from("/sys/kernel")
    } else {
        read_only
    };
    let cases = [
        (file.clone(), "a file is in the way"),
        (below, "is a file, not a folder"),
        (read_only, "not writable"),
    ];
    for (out, needle) in &cases {
        for cmd in [
            vec!["paper"],
            vec!["sweep", "--speeds", "5", "--twist", "1", "--fold", "0"],
            vec!["wingbeat", "--speed", "5"],
        ] {
            let mut a = cmd.clone();
            a.extend(["--out", out.to_str().unwrap()]);
            let o = run(&a);
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(1), "{a:?}: {err}");
            assert!(err.contains(needle), "{a:?}: {err}");
            // Refused before the study started: no trimming, no output.
            assert!(
                !err.contains("trimming") && o.stdout.is_empty(),
                "{a:?}: {err}"
            );
        }
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
}

#[test]
fn wingbeat_writes_the_trimmed_wingbeat() {
    let (code, t) = trim_json(&["--speed", "5", "--twist", "1", "--fold", "45"]);
    assert_eq!(code, Some(0), "{t}");
    let f = t["frequency_hz"].as_f64().unwrap();
    let (phase, offset) = (
        t["pitch_phase_deg"].as_f64().unwrap().to_radians(),
        t["pitch_offset_deg"].as_f64().unwrap(),
    );
    let dir = TestDir::new("wingbeat");
    let o = run(&[
        "wingbeat",
        "--speed",
        "5",
        "--twist",
        "1",
        "--fold",
        "45",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(&std::fs::read(dir.join("cycle.png")).unwrap()[1..4], b"PNG");
    let rows = csv_rows(&dir.join("cycle.csv"));
    let (first, last) = (&rows[0], &rows[rows.len() - 1]);
    assert_eq!(num(first, "t_over_period"), 0.0);
    assert_eq!(num(last, "t_over_period"), 1.0);
    // The prescribed kinematics (1), (2), (4) with the trim's Θp and Θo.
    for r in &rows {
        let psi = std::f64::consts::TAU * num(r, "t_over_period");
        let flap = -45.0 * psi.cos();
        let pitch = -15.0 * (psi + phase).sin() + offset;
        let fold = -22.5 * psi.sin() + 22.5;
        assert!((num(r, "flap_deg") - flap).abs() < 1e-9, "{r:?}");
        assert!((num(r, "pitch_deg") - pitch).abs() < 1e-9, "{r:?}");
        assert!((num(r, "fold_deg") - fold).abs() < 1e-9, "{r:?}");
    }
    // A level trim: X advances U T, Z returns, the body state is periodic.
    assert!(
        (num(last, "x_m") * f - 5.0).abs() < 1e-8,
        "X(T) f = {}",
        num(last, "x_m") * f
    );
    assert!(num(last, "z_m").abs() < 1e-9);
    for k in ["body_pitch_deg", "vx_mps", "vz_mps", "body_pitch_rate_dps"] {
        assert!(
            (num(first, k) - num(last, k)).abs() < 1e-7,
            "{k} not periodic"
        );
    }
    // Over a period the momentum returns, so the mean aerodynamic force balances the
    // weight (lift / weight = 1) and has no mean X part (no body drag by default). The
    // sampled means are spectrally accurate; what is left is the RK4 error (~1e-8 here).
    let body = &rows[..rows.len() - 1];
    let mean = |k: &str| body.iter().map(|r| num(r, k)).sum::<f64>() / body.len() as f64;
    assert!(
        (mean("lift_total") - 1.0).abs() < 1e-6,
        "mean lift/weight {}",
        mean("lift_total")
    );
    assert!(
        mean("thrust_total").abs() < 1e-6,
        "mean thrust/weight {}",
        mean("thrust_total")
    );
    // The sampled mean of max(P, 0) agrees with the trim's integrated P̄ (the kink of the
    // clamp limits the sampled mean to ~1e-4 at 120 steps).
    let p_plus = body.iter().map(|r| num(r, "power_w").max(0.0)).sum::<f64>() / body.len() as f64;
    let p_bar = t["mean_power_w"].as_f64().unwrap();
    assert!(
        (p_plus / p_bar - 1.0).abs() < 1e-3,
        "{p_plus} against {p_bar}"
    );
}

#[test]
fn paper_on_a_small_grid_writes_figures_and_true_verdicts() {
    let dir = TestDir::new("paper");
    let o = run(&[
        "paper",
        "--speeds",
        "5",
        "--twist",
        "1,3",
        "--fold",
        "0,45,90",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for png in [
        "cot_map_5ms.png",
        "fig3_limit_cycle.png",
        "fig4_twist.png",
        "fig5_fold.png",
        "fig6_power.png",
        "fig7_fold_twist.png",
        "wingbeat_5ms_best.png",
    ] {
        assert_eq!(
            &std::fs::read(dir.join(png)).unwrap()[1..4],
            b"PNG",
            "{png}"
        );
        if png != "wingbeat_5ms_best.png" {
            assert!(
                report.contains(&format!("]({png})")),
                "report does not embed {png}"
            );
        }
    }
    let svg = std::fs::read_to_string(dir.join("cot_map_5ms.svg")).unwrap();
    assert!(svg.contains("<svg"), "not an SVG");
    assert!(
        report.contains("shoulder (wing root hinge) at x = 0 m, z = 0 m"),
        "{report}"
    );
    assert!(report.contains("10 blade elements per wing"), "{report}");

    // The verdicts, recomputed from sweep.csv.
    let rows = csv_rows(&dir.join("sweep.csv"));
    assert_eq!(rows.len(), 6);
    let case = |xi: f64, fold: f64| {
        rows.iter()
            .find(|r| num(r, "twist") == xi && (num(r, "fold_deg") - fold).abs() < 1e-6)
            .unwrap()
    };
    assert!(rows.iter().all(|r| r["converged"] == "true"), "{rows:?}");
    assert!(
        report.contains("None: every case converged to a flyable orbit"),
        "{report}"
    );
    let (flat, fold) = (case(1.0, 0.0), case(1.0, 45.0));
    let (c0, c45) = (num(flat, "cot"), num(fold, "cot"));
    let verdict = |statement: &str| -> String {
        let line = report
            .lines()
            .find(|l| l.starts_with("| ") && l.contains(statement))
            .unwrap_or_else(|| panic!("no row for {statement:?}"));
        line.rsplit('|').nth(1).unwrap().trim().to_string()
    };
    // The tolerance table of the report: a trend's part counts from 10 %; a magnitude is
    // "yes" within ±25 % of the paper's, "partly" within a factor 2.
    assert!(report.contains("| kind of claim | yes | partly | direction only | no |"));
    let trend = |pct: f64| {
        if pct >= 10.0 {
            "yes"
        } else if pct > 0.0 {
            "direction only"
        } else {
            "**no**"
        }
    };
    assert_eq!(
        verdict("Fold at Σ = 45° lowers COT at every speed"),
        trend(100.0 * (1.0 - c45 / c0))
    );
    assert!(report.contains(&format!("5 m/s: Σ = 0° {c0:.3} → Σ = 45° {c45:.3}")));
    // Peak power: fold alone, with the ratio against the paper's 8×.
    let (p0, p45) = (num(flat, "peak_power_w"), num(fold, "peak_power_w"));
    assert!(
        report.contains(&format!(
            "{p0:.2} W → {p45:.2} W, a cut of {:.2}× against the paper's 8×",
            p0 / p45
        )),
        "{report}"
    );
    let ratio = p0 / p45 / 8.0;
    let magnitude = if (ratio - 1.0).abs() <= 0.25 {
        "yes"
    } else if (0.5..=2.0).contains(&ratio) {
        "partly"
    } else if p0 > p45 {
        "direction only"
    } else {
        "**no**"
    };
    assert_eq!(verdict("Fold cuts the peak power"), magnitude);
    // The best case at 5 m/s is the lowest COT of the grid.
    let best = rows
        .iter()
        .min_by(|a, b| num(a, "cot").total_cmp(&num(b, "cot")))
        .unwrap();
    let (bx, bs, bc) = (num(best, "twist"), num(best, "fold_deg"), num(best, "cot"));
    assert!(
        report.contains(&format!(
            "best of the 6 flyable cases (of 6) at 5 m/s: ξ = {bx}, Σ = {bs:.0}°: COT {bc:.3}"
        )),
        "{report}"
    );
    // The paper's ξ = 2 is not in this grid: "yes" only within one grid step of it.
    assert_eq!(
        verdict("At 5 m/s the best is Σ ≈ 45° with ξ ≈ 2"),
        if (bx - 2.0).abs() <= 0.5 && (bs - 45.0).abs() <= 15.0 {
            "yes"
        } else {
            "**no**"
        }
    );
    // Speeds not in the grid give no verdict, and the report says the speed is missing.
    assert_eq!(verdict("At 8 m/s the best is"), "n/a");
    assert_eq!(verdict("The range of COT at 8 m/s"), "n/a");
    assert!(report.contains("8 m/s is not in this grid"), "{report}");
    assert!(!report.contains("no case at 8 m/s has no flyable orbit"));
    // Every claim explains itself; the model-vs-paper section is there.
    let details = report.matches("*Why:*").count();
    assert_eq!(details, 14, "{report}");
    assert!(report.contains("## Model against paper"), "{report}");
}

/// Flyability as far as sweep.csv can tell: Some(true) when converged with
/// |mean θ_b| + range < 90° (so |θ_b| < 90° throughout), Some(false) when not converged
/// or |mean θ_b| ≥ 90°, None when only the whole wingbeat can tell.
fn flyable_from_csv(r: &HashMap<String, String>) -> Option<bool> {
    if r["converged"] != "true" {
        return Some(false);
    }
    let (mean, range) = (
        num(r, "body_pitch_mean_deg").abs(),
        num(r, "body_pitch_range_deg"),
    );
    if mean >= 90.0 {
        Some(false)
    } else if mean + range < 90.0 {
        Some(true)
    } else {
        None
    }
}

#[test]
fn unflyable_orbits_are_named_and_left_out() {
    // At 12 m/s the local search's warm-started ξ = 2.5 fold row lands on fast orbits; the
    // Σ = 30° one flies with the body upside down (the atlas finds flyable orbits there).
    let grid = [
        "--speeds", "12", "--twist", "2,2.5", "--fold", "0,30,60", "--local",
    ];
    let dir = TestDir::new("unflyable");
    let mut a = vec!["sweep"];
    a.extend(grid);
    a.extend(["--out", dir.to_str().unwrap()]);
    let o = run(&a);
    let rows = csv_rows(&dir.join("sweep.csv"));
    let verdicts: Vec<Option<bool>> = rows.iter().map(flyable_from_csv).collect();
    let bad = verdicts.iter().filter(|v| **v == Some(false)).count();
    assert!(
        bad > 0,
        "no case without a flyable orbit left in this grid: {rows:?}"
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("have no flyable periodic orbit"),
        "{}",
        stderr(&o)
    );

    let pdir = TestDir::new("unflyable-paper");
    let mut a = vec!["paper"];
    a.extend(grid);
    a.extend(["--out", pdir.to_str().unwrap()]);
    let o = run(&a);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let report = std::fs::read_to_string(pdir.join("report.md")).unwrap();
    let listed = report
        .split("## Cases without a flyable orbit")
        .nth(1)
        .and_then(|t| t.split("\n## ").next())
        .unwrap();
    for (r, v) in rows.iter().zip(&verdicts) {
        let row = format!("| 12 | {} | {:.0} | ", num(r, "twist"), num(r, "fold_deg"));
        match v {
            Some(false) => {
                let line = listed
                    .lines()
                    .find(|l| l.starts_with(&row))
                    .unwrap_or_else(|| panic!("{row} not listed:\n{listed}"));
                let want = if r["converged"] == "true" {
                    "unflyable: \\|θ_b\\| reaches"
                } else {
                    "not converged"
                };
                assert!(line.contains(want), "{line}");
            }
            Some(true) => assert!(!listed.contains(&row), "{row} listed:\n{listed}"),
            None => {}
        }
    }
    // The best case is a flyable one.
    let best = rows
        .iter()
        .zip(&verdicts)
        .filter(|(_, v)| **v == Some(true))
        .min_by(|a, b| num(a.0, "cot").total_cmp(&num(b.0, "cot")))
        .unwrap()
        .0;
    let best_row = format!(
        "| 12 | {} | {:.0} | {:.3} | ",
        num(best, "twist"),
        num(best, "fold_deg"),
        num(best, "frequency_hz")
    );
    assert!(
        report.contains(&best_row),
        "{best_row} not the best:\n{report}"
    );
}
