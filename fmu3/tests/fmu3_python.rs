//! BatWing3.fmu through FMPy: `fmpy validate`; CS and ME for 1 s from the trimmed start;
//! the same outputs as BatWing.fmu on the same schedule; the arrays read by FMPy.

mod common;

use std::path::Path;
use std::process::Command;

use common::{fmu2, fmu3, python};

fn run(cmd: &mut Command) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e} (the venv with FMPy)"));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{cmd:?} failed:\n{text}");
    text
}

#[test]
fn fmpy_command_line_validate_finds_no_problem() {
    let fmpy = python().with_file_name("fmpy");
    let text = run(Command::new(fmpy).arg("validate").arg(fmu3()));
    assert!(text.contains("No problems found"), "{text}");
}

#[test]
fn fmpy_simulates_both_interfaces_and_matches_batwing_fmu() {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fmu3_check.py");
    let text = run(Command::new(python()).arg(&script).arg(fmu3()).arg(fmu2()));
    println!("{text}");
    assert!(text.contains("all FMI 3.0 checks passed"), "{text}");
}
