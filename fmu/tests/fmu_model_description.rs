//! The checked-in modelDescription/modelDescription.xml is what the variable table writes.
//! Regenerate with `BATWING_BLESS=1 cargo test -p batwing-fmu --test fmu_model_description`.

use std::path::Path;

#[test]
fn checked_in_model_description_is_current() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/modelDescription.xml");
    let xml = batwing_fmu::model_description();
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
    let xml = batwing_fmu::model_description();
    // Every unit a variable uses is defined.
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

/// The `name` and the `derivative` attribute of every ScalarVariable, in order.
fn scalar_variables(xml: &str) -> Vec<(String, Option<usize>)> {
    let attr = |s: &str, a: &str| {
        let key = format!(" {a}=\"");
        s.find(&key).map(|k| {
            let rest = &s[k + key.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
    };
    xml.split("<ScalarVariable ")
        .skip(1)
        .map(|chunk| {
            let body = &chunk[..chunk.find("</ScalarVariable>").unwrap()];
            (
                attr(&format!(" {body}"), "name").unwrap(),
                attr(body, "derivative").map(|d| d.parse().unwrap()),
            )
        })
        .collect()
}

#[test]
fn derivative_indices_point_at_the_states_in_order() {
    use batwing_fmu::sim::{DERIVATIVE_NAMES, STATE_NAMES};
    let xml = batwing_fmu::model_description();
    let vars = scalar_variables(&xml);
    // 1-based positions in ModelVariables.
    let position = |name: &str| vars.iter().position(|(n, _)| n == name).unwrap() + 1;
    // Each derivative variable's derivative="k" names the state it is the derivative of.
    for (state, der) in STATE_NAMES.iter().zip(DERIVATIVE_NAMES) {
        let (_, d) = &vars[position(der) - 1];
        assert_eq!(
            *d,
            Some(position(state)),
            "{der} is the derivative of {state}"
        );
    }
    let with_derivative = vars.iter().filter(|(_, d)| d.is_some()).count();
    assert_eq!(with_derivative, STATE_NAMES.len());
    // <Derivatives> lists the derivative variables by position, in state order.
    let block = &xml[xml.find("<Derivatives>").unwrap()..xml.find("</Derivatives>").unwrap()];
    let listed: Vec<usize> = block
        .split("index=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].parse().unwrap())
        .collect();
    let want: Vec<usize> = DERIVATIVE_NAMES.iter().map(|d| position(d)).collect();
    assert_eq!(listed, want, "the Derivatives list");
}

/// `text` with the part between `<!-- NAME: generated -->` and `<!-- /NAME -->` replaced.
fn fill(text: &str, name: &str, content: &str) -> String {
    let open = format!("<!-- {name}: generated -->\n");
    let close = format!("<!-- /{name} -->");
    let start = text
        .find(&open)
        .unwrap_or_else(|| panic!("the {name} marker"))
        + open.len();
    let end = start + text[start..].find(&close).expect("the end marker");
    format!("{}{}{}", &text[..start], content, &text[end..])
}

#[test]
fn docs_page_has_the_current_tables() {
    // docs/fmu.md holds the tables generated from the variable table and the refusals
    // (fmu/src/doc.rs) between markers; BATWING_BLESS=1 rewrites them.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/fmu.md");
    let text = std::fs::read_to_string(&path).expect("docs/fmu.md");
    let want = fill(
        &fill(&text, "variables", &batwing_fmu::doc::markdown_table()),
        "refusals",
        &batwing_fmu::doc::markdown_refusals_table(),
    );
    if std::env::var_os("BATWING_BLESS").is_some() {
        std::fs::write(&path, &want).unwrap();
    }
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text == want,
        "docs/fmu.md's generated tables are stale; regenerate with BATWING_BLESS=1"
    );
}
