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

/// FMPy as the host of fmi2GetDirectionalDerivative: the ME Jacobian of the accelerations
/// along the body velocities and the pitch offset, and the CS derivative of the lift along
/// the vertical gust, against central differences of what FMPy reads.
#[test]
fn fmpy_reads_exact_directional_derivatives() {
    let script = r#"
import atexit, shutil, sys
from ctypes import c_double
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Model, FMU2Slave
fmu = sys.argv[1]
md = read_model_description(fmu)
assert md.modelExchange.providesDirectionalDerivative and md.coSimulation.providesDirectionalDerivative
vr = {v.name: v.valueReference for v in md.modelVariables}
d = extract(fmu)
atexit.register(shutil.rmtree, d, True)
worst = 0.0
def check(exact, fd, what):
    global worst
    rel = abs(exact - fd) / max(abs(exact), abs(fd), 1e-9)
    worst = max(worst, rel)
    assert rel < 1e-6, f"{what}: exact {exact} vs central {fd}"
me = FMU2Model(guid=md.guid, unzipDirectory=d, modelIdentifier=md.modelExchange.modelIdentifier, instanceName="me")
me.instantiate(); me.setupExperiment(startTime=0.0); me.enterInitializationMode(); me.exitInitializationMode()
me.newDiscreteStates(); me.enterContinuousTimeMode()
x = [0.1, -0.05, 0.2, 4.5, 0.3, 1.5, 1.1, 0.0]
def setx(v):
    me.setContinuousStates((c_double * 8)(*v), 8)
setx(x)
for known in ["vx", "vz"]:
    j = ["x", "z", "pitch", "vx", "vz", "pitch_rate", "phase", "positive_work"].index(known)
    exact = me.getDirectionalDerivative([vr["ax"], vr["az"]], [vr[known]], [1.0])
    h = 1e-5
    up = list(x); up[j] += h; setx(up); a = me.getReal([vr["ax"], vr["az"]])
    dn = list(x); dn[j] -= h; setx(dn); b = me.getReal([vr["ax"], vr["az"]])
    setx(x)
    for k in range(2):
        check(exact[k], (a[k] - b[k]) / (2 * h), f"ME d a{k} / d {known}")
exact = me.getDirectionalDerivative([vr["az"]], [vr["pitch_offset"]], [1.0])[0]
me.setReal([vr["pitch_offset"]], [0.1 + 1e-5]); a = me.getReal([vr["az"]])[0]
me.setReal([vr["pitch_offset"]], [0.1 - 1e-5]); b = me.getReal([vr["az"]])[0]
check(exact, (a - b) / 2e-5, "ME d az / d pitch_offset")
me.terminate(); me.freeInstance()
cs = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="cs")
cs.instantiate(); cs.setupExperiment(startTime=0.0); cs.enterInitializationMode(); cs.exitInitializationMode()
for k in range(30):
    cs.doStep(k * 1e-3, 1e-3)
exact = cs.getDirectionalDerivative([vr["lift"]], [vr["gust_vz"]], [1.0])[0]
cs.setReal([vr["gust_vz"]], [1e-5]); a = cs.getReal([vr["lift"]])[0]
cs.setReal([vr["gust_vz"]], [-1e-5]); b = cs.getReal([vr["lift"]])[0]
check(exact, (a - b) / 2e-5, "CS d lift / d gust_vz")
cs.terminate(); cs.freeInstance()
print(f"FMPy directional derivatives agree (worst {worst:.1e})")
"#;
    let text = run(Command::new(python()).arg("-c").arg(script).arg(fmu()));
    assert!(
        text.contains("FMPy directional derivatives agree"),
        "{text}"
    );
}
