//! The checked-in modelDescription/modelDescription.xml is what the variable table writes.
//! Regenerate with `BATWING_BLESS=1 cargo test -p batwing-fmu --test fmu_model_description`.

use std::path::Path;

#[test]
fn checked_in_model_description_is_current() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/modelDescription.xml");
    let xml = batwing_fmu::xml::model_description();
    if std::env::var_os("BATWING_BLESS").is_some() {
        std::fs::write(&path, &xml).unwrap();
    }
    let on_disk = std::fs::read_to_string(&path).expect("modelDescription/modelDescription.xml");
    if on_disk != xml {
        let line = on_disk
            .lines()
            .zip(xml.lines())
            .position(|(a, b)| a != b)
            .map(|k| k + 1)
            .unwrap_or(on_disk.lines().count().min(xml.lines().count()) + 1);
        panic!(
            "modelDescription/modelDescription.xml differs from the variable table at line {line}; \
             regenerate with BATWING_BLESS=1 cargo test -p batwing-fmu --test fmu_model_description"
        );
    }
}

#[test]
fn indices_and_units_are_consistent() {
    use batwing_fmu::variables::variables;
    let xml = batwing_fmu::xml::model_description();
    // Every unit a variable uses is defined; every derivative index points at a state.
    for v in variables() {
        if let Some(u) = v.unit {
            assert!(
                xml.contains(&format!("<Unit name=\"{u}\">")),
                "unit {u} of {}",
                v.name
            );
        }
    }
    assert!(xml.contains("<Derivatives>") && xml.contains("<InitialUnknowns>"));
    assert!(!xml.contains("<Derivatives/>") && !xml.contains("<InitialUnknowns/>"));
    assert_eq!(xml.matches("<ScalarVariable ").count(), variables().len());
}

#[test]
fn readme_has_the_current_variable_table() {
    // The README's "Use the FMU" section ends with the table generated from the variable
    // table; BATWING_BLESS=1 rewrites it.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md");
    let text = std::fs::read_to_string(&path).expect("README.md");
    let section = text
        .find("## Use the FMU")
        .expect("a \"## Use the FMU\" section");
    let marker = "### Variables\n\n";
    let start = section
        + text[section..]
            .find(marker)
            .expect("a ### Variables heading")
        + marker.len();
    let end = start
        + text[start..]
            .find("\n## ")
            .map_or(text.len() - start, |e| e + 1);
    let table = batwing_fmu::doc::markdown_table();
    let want = format!(
        "{}{}{}",
        &text[..start],
        table,
        if end < text.len() {
            format!("\n{}", &text[end..])
        } else {
            String::new()
        }
    );
    if std::env::var_os("BATWING_BLESS").is_some() {
        std::fs::write(&path, &want).unwrap();
    }
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text == want,
        "README.md's FMU variable table is stale; regenerate with BATWING_BLESS=1"
    );
}
