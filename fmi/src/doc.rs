//! The tables of a model's documentation: its variables and its refusals, as Markdown (for
//! the repository's docs) and as HTML (for the FMU's documentation/index.html).

use std::fmt::Write;

use crate::model::{start_value, Model, Var};

/// The variable table's columns.
pub const HEAD: [&str; 9] = [
    "name",
    "vr",
    "causality",
    "variability",
    "unit",
    "start",
    "min",
    "max",
    "description",
];

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x:?}")).unwrap_or_default()
}

/// The cells of `v`'s row, in [`HEAD`] order.
pub fn row<M: Model>(v: &Var<M>) -> [String; 9] {
    [
        v.name.to_string(),
        v.vr.to_string(),
        v.causality.name().to_string(),
        v.variability.name().to_string(),
        v.unit.unwrap_or("1").to_string(),
        cell(start_value::<M>(v)),
        cell(v.min),
        cell(v.max),
        v.description.to_string(),
    ]
}

/// The cells of the rows of the String parameters, in [`HEAD`] order (the start quoted).
pub fn string_rows<M: Model>() -> Vec<[String; 9]> {
    let defaults = M::Config::default();
    let first = M::variables().len();
    M::string_parameters()
        .iter()
        .enumerate()
        .map(|(k, p)| {
            [
                p.name.to_string(),
                (first + k).to_string(),
                "parameter".into(),
                "fixed".into(),
                "text".into(),
                format!("{:?}", (p.get)(&defaults)),
                String::new(),
                String::new(),
                p.description.to_string(),
            ]
        })
        .collect()
}

/// Every row of `M`'s tables: the variables, then the String parameters.
fn all_rows<M: Model>() -> impl Iterator<Item = [String; 9]> {
    M::variables()
        .iter()
        .map(row::<M>)
        .chain(string_rows::<M>())
}

/// The variable table of `M` as Markdown.
pub fn markdown_variables<M: Model>() -> String {
    let mut s = format!("| {} |\n|{}\n", HEAD.join(" | "), "---|".repeat(HEAD.len()));
    for r in all_rows::<M>() {
        writeln!(s, "| {} |", r.map(|c| c.replace('|', "\\|")).join(" | ")).unwrap();
    }
    s
}

/// The refusals (message, meaning) as a Markdown table.
pub fn markdown_refusals(refusals: &[(&str, &str)]) -> String {
    let mut s = String::from("| message (shortened) | meaning |\n|---|---|\n");
    for (m, meaning) in refusals {
        writeln!(s, "| {m} | {meaning} |").unwrap();
    }
    s
}

/// `s` with the HTML special characters of text escaped.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Markdown `code` and **bold** as HTML, the rest escaped.
pub fn inline_html(s: &str) -> String {
    let mut out = String::new();
    for (k, part) in esc(s).split('`').enumerate() {
        if k % 2 == 1 {
            write!(out, "<code>{part}</code>").unwrap();
        } else {
            let mut bold = false;
            for (j, p) in part.split("**").enumerate() {
                if j > 0 {
                    out.push_str(if bold { "</b>" } else { "<b>" });
                    bold = !bold;
                }
                out.push_str(p);
            }
        }
    }
    out
}

/// The refusals as HTML table rows.
pub fn html_refusals(refusals: &[(&str, &str)]) -> String {
    let mut s = String::new();
    for (m, meaning) in refusals {
        writeln!(
            s,
            "<tr><td>{}</td><td>{}</td></tr>",
            inline_html(m),
            inline_html(meaning)
        )
        .unwrap();
    }
    s
}

/// The variable table of `M` as an HTML table.
pub fn html_variables<M: Model>() -> String {
    let mut s = String::from("<table>\n<tr>");
    for h in HEAD {
        write!(s, "<th>{h}</th>").unwrap();
    }
    s.push_str("</tr>\n");
    for r in all_rows::<M>() {
        s.push_str("<tr>");
        for c in r {
            write!(s, "<td>{}</td>", esc(&c)).unwrap();
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table>\n");
    s
}
