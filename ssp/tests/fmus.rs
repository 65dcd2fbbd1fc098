//! Both FMUs as a host meets them: `fmpy validate` clean for each, BatWingAutopilot.fmu's
//! refusals and its once-per-wingbeat update through FMPy's C calls (CS and ME), and the
//! SSP's SystemStructure.ssd and parameter set valid against the SSP 1.0 schemas FMPy
//! bundles.

use std::path::{Path, PathBuf};
use std::process::Command;

use batwing_autopilot::{design, Weights};
use batwing_model::{FlightCase, Params};

fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    exe.parent()
        .and_then(Path::parent)
        .expect("target/<profile>")
        .to_path_buf()
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn python() -> PathBuf {
    std::env::var_os("BATWING_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join(".venv/bin/python"))
}

fn newest(name: &str) -> PathBuf {
    let dir = profile_dir();
    [dir.join("deps").join(name), dir.join(name)]
        .into_iter()
        .filter(|p| p.is_file())
        .max_by_key(|p| p.metadata().and_then(|m| m.modified()).ok())
        .unwrap_or_else(|| panic!("{name} not built"))
}

/// Both FMUs packed from this build (the autopilot's cdylib built here, a no-op when fresh).
fn fmus(tag: &str) -> (PathBuf, PathBuf) {
    let dir = profile_dir();
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    cmd.args(["build", "-p", "batwing-autopilot-fmu", "--lib"])
        .env("CARGO_TARGET_DIR", dir.parent().expect("target"))
        .current_dir(workspace());
    if dir.file_name().is_some_and(|n| n == "release") {
        cmd.arg("--release");
    }
    assert!(cmd.status().expect("run cargo").success());
    let out = dir
        .parent()
        .unwrap()
        .join("ssp-test")
        .join(format!("{tag}-{}", std::process::id()));
    let plant = newest(&batwing_fmu_pack::locate::library_file_name());
    let pilot = newest(&batwing_fmu_pack::locate::autopilot_library_file_name());
    (
        batwing_fmu_pack::pack(&plant, &out.join("BatWing.fmu")).unwrap(),
        batwing_fmu_pack::pack_autopilot(&pilot, &out.join("BatWingAutopilot.fmu")).unwrap(),
    )
}

fn run(cmd: &mut Command) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{cmd:?} failed:\n{text}");
    text
}

#[test]
fn fmpy_validate_is_clean_for_both_fmus() {
    let (plant, pilot) = fmus("validate");
    for fmu in [plant, pilot] {
        let text = run(Command::new(python().with_file_name("fmpy"))
            .arg("validate")
            .arg(&fmu));
        assert!(
            text.contains("No problems found"),
            "{}: {text}",
            fmu.display()
        );
    }
}

#[test]
fn the_autopilot_refuses_bad_values_and_acts_once_per_wingbeat() {
    let (_, pilot) = fmus("check");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/autopilot_check.py");
    let text = run(Command::new(python()).arg(script).arg(pilot));
    println!("{text}");
    assert!(text.contains("all autopilot checks passed"), "{text}");
}

#[test]
fn the_ssp_is_valid_against_the_ssp_schemas() {
    let (plant, pilot) = fmus("schema");
    let case = FlightCase::level(5.0, 1.0, 45f64.to_radians());
    let d = design(&Params::default(), &case, &Weights::default()).unwrap();
    let ssp =
        batwing_ssp::write_ssp(&d, &plant, &pilot, 10.0, &plant.with_file_name("s.ssp")).unwrap();
    let check = "import sys\nfrom fmpy.ssp.ssd import read_ssd, read_ssv\nssd = read_ssd(sys.argv[1])\nps = read_ssv(sys.argv[1], 'resources/trim.ssv')\nprint(len(ssd.system.elements), 'elements', len(ssd.system.connections), 'connections', len(ps.parameters), 'parameters')\n";
    let text = run(Command::new(python()).arg("-c").arg(check).arg(&ssp));
    println!("{text}");
    assert!(
        text.contains("2 elements 16 connections 217 parameters"),
        "{text}"
    );
}
