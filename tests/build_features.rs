//! The main job's build and the test suite's share every compiled dependency: each package
//! that `cargo build --bin batwing` compiles, with its features, is also a unit of
//! `cargo test --workspace`, so the README's second command compiles nothing of the first
//! again. What a dev-dependency would otherwise add (a feature of libc, log, zip, …) is
//! turned on for every build by `workspace-hack/`.

use std::collections::BTreeSet;
use std::process::Command;

/// `cargo tree` of `args`: one `package version|features` line per package instance.
fn tree(args: &[&str]) -> BTreeSet<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["tree", "--offline", "--prefix", "none", "-f", "{p}|{f}"])
        .args(args)
        .output()
        .expect("running cargo tree");
    assert!(
        out.status.success(),
        "cargo tree {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| l.trim_end_matches(" (*)").to_string())
        .filter(|l| !l.is_empty())
        .collect()
}

#[test]
fn the_test_build_compiles_no_dependency_of_the_main_build_again() {
    let main_job = tree(&["-p", "batwing", "-e", "normal,build"]);
    let tests = tree(&["--workspace", "-e", "normal,build,dev"]);
    let rebuilt: Vec<&String> = main_job.difference(&tests).collect();
    assert!(
        rebuilt.is_empty(),
        "the test build gives these packages other features than the main build, so it would \
         compile them (and everything above them) again; add the test build's features to \
         workspace-hack/Cargo.toml:\n{}",
        rebuilt
            .iter()
            .map(|l| format!("  {l}"))
            .collect::<Vec<_>>()
            .join("\n")
    );
}
