//! `nm -D` of the built library shows all 44 FMI 2.0 functions, and nothing else named fmi2*.

mod common;

use std::process::Command;

#[test]
fn all_44_fmi2_functions_are_exported() {
    let lib = common::library();
    let out = Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&lib)
        .output()
        .expect("run nm");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let exported: std::collections::BTreeSet<&str> = text
        .lines()
        .filter_map(|l| {
            let mut f = l.split_whitespace();
            let (_, kind, name) = (f.next()?, f.next()?, f.next()?);
            (kind == "T" && name.starts_with("fmi2")).then_some(name)
        })
        .collect();
    for name in batwing_fmi::fmi2::EXPORTED {
        assert!(
            exported.contains(name),
            "{name} is not exported by {}",
            lib.display()
        );
    }
    assert_eq!(exported.len(), 44, "{exported:?}");
}
