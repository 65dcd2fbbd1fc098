//! BatWing.fmu through FMPy (the Python the test command sets up: $BATWING_PYTHON or
//! .venv/bin/python): `fmpy validate`, CS and ME simulations, the trimmed start, and the
//! README's script.

mod common;

use std::path::Path;
use std::process::Command;

use common::{fmu, python};

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| {
        panic!("cannot run {cmd:?}: {e} (run scripts/setup.sh for the venv with FMPy)")
    });
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{cmd:?} failed:\n{text}");
    text
}

#[test]
fn fmpy_validates_simulates_and_starts_on_the_trim() {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/python/fmu_check.py");
    let text = run(Command::new(python()).arg(&script).arg(fmu()));
    println!("{text}");
    assert!(text.contains("all FMPy checks passed"), "{text}");
}

#[test]
fn fmpy_command_line_validate_finds_no_problem() {
    let fmpy = python().with_file_name("fmpy");
    let text = run(Command::new(fmpy).arg("validate").arg(fmu()));
    assert!(text.contains("No problems found"), "{text}");
}

#[test]
fn the_readme_script_runs() {
    let page = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"))
        .unwrap();
    let section = &page[page
        .find("## Use the FMU")
        .expect("a \"## Use the FMU\" section")..];
    let start = section.find("```python\n").expect("a python block") + "```python\n".len();
    let end = start
        + section[start..]
            .find("```")
            .expect("end of the python block");
    let script = &section[start..end];
    let text = run(Command::new(python())
        .arg("-c")
        .arg(script)
        .env("BATWING_FMU", fmu()));
    println!("{text}");
    let speed: f64 = text
        .split("mean speed ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no mean speed in: {text}"));
    assert!(
        (speed - 5.0).abs() < 0.05,
        "the bat flies at about 5 m/s: {text}"
    );
}
