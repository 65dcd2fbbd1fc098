//! The `batwing` command line: JSON output, exit codes, refusal of bad input, sweep outputs.

use std::process::Command;

fn batwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_batwing"))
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
    let dir = std::env::temp_dir().join(format!("batwing-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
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
    let dir = std::env::temp_dir().join(format!("batwing-sweep-{}", std::process::id()));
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
        matches!(out.status.code(), Some(0) | Some(2)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(csv.starts_with("speed,twist,fold_deg,converged,frequency_hz"));
    let png = std::fs::read(dir.join("cot_map_5ms.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}
