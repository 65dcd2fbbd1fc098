//! Replays the FMI 3.0 fuzzer's kept corpus (fmu/fuzz/corpus/fmi3_calls) and its findings
//! (fmu/fuzz/regressions3) through the same
//! harness the fuzzer runs (fmu/fuzz/harness3.rs), so that every input it found interesting
//! is checked again on every test run.

use std::path::Path;

#[path = "../../fmu/fuzz/harness3.rs"]
mod harness3;

fn replay(dir: &str) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    for f in &files {
        let data = std::fs::read(f).unwrap();
        let r = std::panic::catch_unwind(|| harness3::run(&data));
        assert!(r.is_ok(), "fuzz input {} fails", f.display());
    }
    files.len()
}

#[test]
fn the_fmi3_fuzz_corpus_replays_clean() {
    assert!(
        replay("../fmu/fuzz/corpus/fmi3_calls") > 0,
        "the corpus is empty"
    );
}

#[test]
fn the_fmi3_fuzz_findings_replay_clean() {
    assert!(replay("../fmu/fuzz/regressions3") > 0, "no findings kept");
}
