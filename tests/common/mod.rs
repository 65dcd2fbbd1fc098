//! Helpers shared by the deployment tests: the Python with eclipse-zenoh, and the Python
//! client example of docs/deployment.md.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The Python with eclipse-zenoh: $BATWING_PYTHON, else the workspace's .venv.
pub fn python() -> PathBuf {
    let p = std::env::var_os("BATWING_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"));
    let ok = Command::new(&p)
        .args(["-c", "import zenoh"])
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        ok,
        "{} has no eclipse-zenoh: run scripts/setup.sh or set BATWING_PYTHON",
        p.display()
    );
    p
}

/// The one ```python block of docs/deployment.md, written to `dir/telemetry_count.py`.
pub fn write_doc_example(dir: &Path) -> PathBuf {
    let doc = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/deployment.md");
    let text = std::fs::read_to_string(&doc).expect("reading docs/deployment.md");
    let blocks: Vec<&str> = text
        .split("```python\n")
        .skip(1)
        .map(|b| b.split("\n```").next().unwrap_or(""))
        .collect();
    assert_eq!(
        blocks.len(),
        1,
        "docs/deployment.md should hold exactly one ```python block"
    );
    let path = dir.join("telemetry_count.py");
    std::fs::write(&path, format!("{}\n", blocks[0])).unwrap();
    path
}

/// The JSON summary the example prints last.
pub fn example_summary(stdout: &[u8]) -> serde_json::Value {
    let text = String::from_utf8_lossy(stdout);
    text.lines()
        .last()
        .and_then(|l| serde_json::from_str(l).ok())
        .unwrap_or_else(|| panic!("no JSON summary from the Python example: {text}"))
}
