//! `batwing autopilot design` and `batwing ssp build` as a user runs them: the design
//! printed and written, a refused case, and an SSP built from the written design.

use std::process::Command;

mod scratch;
use scratch::TestDir;

fn batwing() -> Command {
    Command::new(env!("CARGO_BIN_EXE_batwing"))
}

#[test]
fn design_prints_gains_and_multipliers_and_writes_the_file() {
    let dir = TestDir::new("design");
    let out = dir.join("design.json");
    let run = batwing()
        .args([
            "autopilot",
            "design",
            "--speed",
            "5",
            "--twist",
            "1",
            "--fold",
            "45",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for line in [
        "gains K",
        "orbit multipliers",
        "open loop",
        "closed loop (s and u_prev):",
        "M = 6 phase intervals per wingbeat",
        "gains H_0",
        "largest closed-loop |μ| = 0.4719 < 1",
    ] {
        assert!(text.contains(line), "no {line:?} in:\n{text}");
    }
    let d = batwing_autopilot::Design::read(&out).unwrap();
    assert!(
        d.orbit_multipliers[0].modulus > 1.2 && d.max_closed_loop() < 0.5,
        "{d:?}"
    );

    // An SSP from it: refused while the FMUs are missing, with the way to make them.
    let ssp = batwing()
        .args(["ssp", "build", "--design"])
        .arg(&out)
        .arg("--plant")
        .arg(dir.join("missing/BatWing.fmu"))
        .arg("--out")
        .arg(dir.join("s.ssp"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&ssp.stderr);
    assert_eq!(ssp.status.code(), Some(1), "{err}");
    assert!(err.contains("batwing fmu build"), "{err}");
}

#[test]
fn a_case_the_model_refuses_exits_1_with_the_reason() {
    let dir = TestDir::new("refused");
    let run = batwing()
        .args(["autopilot", "design", "--speed", "0", "--out"])
        .arg(dir.join("d.json"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{err}");
    assert!(err.contains("speed"), "{err}");
    assert!(!dir.join("d.json").exists());
}
