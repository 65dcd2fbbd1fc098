//! Replays the FMI API fuzzer's kept corpus (fmu/fuzz/corpus/fmi_calls) and its findings
//! (fmu/fuzz/regressions) through the same harness the fuzzer runs, so that every input it
//! ever found interesting is checked again on every test run.

use std::path::Path;

#[path = "../fuzz/harness.rs"]
mod harness;

fn replay(dir: &str) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.file_name().is_some_and(|n| n != "README.md"))
        .collect();
    files.sort();
    for f in &files {
        let data = std::fs::read(f).unwrap();
        let r = std::panic::catch_unwind(|| harness::run(&data));
        assert!(r.is_ok(), "fuzz input {} fails", f.display());
    }
    files.len()
}

#[test]
fn the_fuzz_corpus_replays_clean() {
    let n = replay("fuzz/corpus/fmi_calls");
    assert!(n > 0, "the corpus is empty");
}

#[test]
fn the_fuzz_findings_replay_clean() {
    let n = replay("fuzz/regressions");
    assert!(n > 0, "no findings kept");
}
