//! The checked-in modelDescription/BatWing3.xml is what the variable table writes for FMI
//! 3.0, and its arrays are sized by the structural parameter. Regenerate with
//! `BATWING_BLESS=1 cargo test -p batwing-fmu3 --test fmu3_model_description`.

use std::path::Path;

#[test]
fn checked_in_model_description_is_current() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/BatWing3.xml");
    let xml = batwing_fmu::model_description_3();
    if std::env::var_os("BATWING_BLESS").is_some() {
        std::fs::write(&path, &xml).unwrap();
    }
    let on_disk = std::fs::read_to_string(&path).expect("modelDescription/BatWing3.xml");
    let line = on_disk
        .lines()
        .zip(xml.lines())
        .position(|(a, b)| a != b)
        .map(|k| k + 1);
    assert!(
        on_disk == xml,
        "modelDescription/BatWing3.xml differs from the variable table at line {line:?}; \
         regenerate with BATWING_BLESS=1 cargo test -p batwing-fmu3 --test fmu3_model_description"
    );
}

#[test]
fn the_arrays_are_sized_by_the_structural_parameter_segments() {
    let xml = batwing_fmu::model_description_3();
    let segments = batwing_fmu::variables::by_name("segments").unwrap().vr;
    assert!(xml.contains(&format!(
        "<UInt64 name=\"segments\" valueReference=\"{segments}\""
    )));
    assert!(xml.contains("causality=\"structuralParameter\""));
    let dims = format!("<Dimension valueReference=\"{segments}\"/>");
    assert_eq!(xml.matches(&dims).count(), 4);
    assert_eq!(xml.matches("<Dimension ").count(), 4);
    // Every scalar of BatWing.fmu is there by name and value reference.
    for v in batwing_fmu::variables::variables() {
        let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        assert!(xml.contains(&needle), "{}", v.name);
    }
}
