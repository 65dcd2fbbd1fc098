//! `batwing study shoulder`: every set-up's trims agree with `batwing trim` given the same
//! shoulder and masses, the verdict counts and the chosen set-up follow from setups.csv,
//! the progress lines on a non-terminal stderr carry no colour codes, and bad set-ups are
//! refused before any computing.

use std::collections::HashMap;
use std::process::{Command, Output};

mod scratch;
use scratch::TestDir;

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_batwing"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The rows of setups.csv (its one quoted field holds commas) as maps.
fn rows(text: &str) -> Vec<HashMap<String, String>> {
    let split = |l: &str| -> Vec<String> {
        let mut out = vec![String::new()];
        let mut quoted = false;
        for ch in l.chars() {
            match ch {
                '"' => quoted = !quoted,
                ',' if !quoted => out.push(String::new()),
                c => out.last_mut().unwrap().push(c),
            }
        }
        out
    };
    let mut lines = text.lines();
    let head = split(lines.next().unwrap());
    lines
        .map(|l| head.iter().cloned().zip(split(l)).collect())
        .collect()
}

/// COT of `batwing trim --speed 5` (flat wing) with `extra` arguments.
fn trim_cot(extra: &[&str]) -> f64 {
    let mut a = vec!["trim", "--speed", "5", "--json"];
    a.extend_from_slice(extra);
    let o = run(&a);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    v["cot"].as_f64().unwrap()
}

#[test]
#[allow(
    clippy::too_many_lines,
    reason = "the test reads as one scenario from start to end"
)]
fn study_shoulder_trims_grades_and_reports_every_setup() {
    let dir = TestDir::new("study");
    let o = run(&[
        "study",
        "shoulder",
        "--dx",
        "-1,0",
        "--dz",
        "0",
        "--wing-mass",
        "6,12",
        "--speeds",
        "5",
        "--twist",
        "1",
        "--fold",
        "0,45",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("set-up 4/4"), "{err}");
    assert!(
        !err.contains('\u{1b}'),
        "colour codes on a non-terminal stderr: {err:?}"
    );
    for png in ["setup_map.png", "verdicts.png"] {
        assert_eq!(
            &std::fs::read(dir.join(png)).unwrap()[1..4],
            b"PNG",
            "{png}"
        );
    }
    let csv = std::fs::read_to_string(dir.join("setups.csv")).unwrap();
    let rs = rows(&csv);
    assert_eq!(rs.len(), 4, "{csv}");
    // Each set-up's flat wing is the trim `batwing trim` finds with that shoulder and mass.
    let params = dir.join("heavy.toml");
    std::fs::write(&params, "wing_mass = 0.012\n").unwrap();
    for r in &rs {
        let shoulder = format!("{},0", r["dx_cm"].parse::<f64>().unwrap() / 100.0);
        let mut extra = vec!["--shoulder", shoulder.as_str()];
        if r["wing_mass_g"] == "12.00" {
            extra.extend(["--params", params.to_str().unwrap()]);
        }
        let cot: f64 = r["flat5_cot"].parse().unwrap();
        let direct = trim_cot(&extra);
        assert!(
            (cot - direct).abs() <= 1e-4 * direct,
            "{r:?}: trim gives {direct}"
        );
    }
    // The counts are the verdict letters of the row, and the chosen set-up has the most.
    let letters = |r: &HashMap<String, String>, l: &str| {
        r.iter()
            .filter(|(k, v)| k.starts_with('F') && v.as_str() == l)
            .count()
    };
    for r in &rs {
        assert_eq!(r["yes"].parse::<usize>().unwrap(), letters(r, "Y"), "{r:?}");
        assert_eq!(r["no"].parse::<usize>().unwrap(), letters(r, "N"), "{r:?}");
    }
    let key = |r: &HashMap<String, String>| (letters(r, "Y"), letters(r, "P"), letters(r, "D"));
    let top = rs.iter().map(key).max().unwrap();
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let chosen = report
        .lines()
        .skip_while(|l| !l.starts_with("## The set-up that reproduces the most findings"))
        .nth(2)
        .unwrap();
    let best = rs
        .iter()
        .find(|r| {
            let name = format!(
                "Δx {:+.1} cm, Δz {:+.1} cm, armwing {:.1} g",
                r["dx_cm"].parse::<f64>().unwrap(),
                r["dz_cm"].parse::<f64>().unwrap(),
                r["wing_mass_g"].parse::<f64>().unwrap()
            );
            chosen.starts_with(&name)
        })
        .unwrap_or_else(|| panic!("no set-up named in {chosen:?}"));
    assert_eq!(key(best), top, "{chosen}");
    assert!(report.contains("![set-up map](setup_map.png)"), "{report}");
    assert!(
        report.contains("## Each finding over the set-ups"),
        "{report}"
    );
}

#[test]
fn bad_setups_are_refused_before_computing() {
    let dir = TestDir::new("study-bad");
    for (args, says) in [
        (vec!["--wing-mass", "40"], "wing_mass"),
        (vec!["--dx", "1,x"], "--dx"),
        (vec!["--dz", ""], "--dz"),
    ] {
        let mut a = vec!["study", "shoulder", "--out", dir.to_str().unwrap()];
        a.extend(args.iter());
        let o = run(&a);
        assert_eq!(o.status.code(), Some(1), "{a:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{a:?}: {}", stderr(&o));
        assert!(
            !stderr(&o).contains("set-up 1/"),
            "{a:?} computed: {}",
            stderr(&o)
        );
    }
}
