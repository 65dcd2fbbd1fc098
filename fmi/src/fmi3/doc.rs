//! documentation/index.html of an FMI 3.0 FMU: the FMI 2.0 page's parts (the model's
//! paragraphs and sections, the platforms, the refusals, the scalars) plus the arrays.

use std::fmt::Write;

use super::model::{array_vr, Fmi3Model};
use super::xml::instantiation_token;
use crate::doc::{esc, html_refusals, html_variables};
use crate::platform;

/// documentation/index.html of model `M` as an FMI 3.0 FMU.
pub fn index_html<M: Fmi3Model>() -> String {
    let name = M::INFO3.name;
    let doc = M::documentation();
    let mut s = String::new();
    write!(s, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{name} FMU</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;font-size:90%}}</style></head><body>\n").unwrap();
    write!(
        s,
        "<h1>{name} FMU (FMI 3.0, Co-Simulation and Model Exchange)</h1>\n<p>Instantiation token {}</p>\n",
        instantiation_token::<M>()
    )
    .unwrap();
    s.push_str(&doc.intro_html);
    let platforms = platform::summary().replace("binaries/linux64", "binaries/x86_64-linux");
    write!(s, "<h2>Platforms</h2>\n<p>{}</p>\n", esc(&platforms)).unwrap();
    for (heading, body) in &doc.sections {
        write!(s, "<h2>{heading}</h2>\n{body}").unwrap();
    }
    s.push_str("<h2>Refusals</h2>\n<p>The FMI 2.0 function names in the messages below have FMI 3.0 counterparts of the same meaning. Each refusal returns fmi3Error (fmi3Discard or fmi3Fatal where noted) with a message through the host's logMessage under logStatusError; the instance is left as it was.</p>\n<table>\n<tr><th>message</th><th>meaning</th></tr>\n");
    s.push_str(&html_refusals(doc.refusals));
    write!(s, "</table>\n<h2>Arrays</h2>\n<p>Float64 outputs with one dimension, whose length is the structural parameter <code>{}</code> (UInt64).</p>\n<table>\n<tr><th>vr</th><th>name</th><th>unit</th><th>description</th></tr>\n", M::SIZE_PARAMETER).unwrap();
    for (k, a) in M::arrays().iter().enumerate() {
        writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            array_vr::<M>(k),
            esc(a.name),
            esc(a.unit.unwrap_or("1")),
            esc(a.description)
        )
        .unwrap();
    }
    s.push_str("</table>\n<h2>Scalars</h2>\n<p>As in the FMI 2.0 FMU: Real is Float64, Integer Int32 (the structural parameter UInt64), Boolean Boolean.</p>\n");
    s.push_str(&html_variables::<M>());
    s.push_str("</body></html>\n");
    s
}
