//! documentation/index.html of an FMI 2.0 FMU: the title and GUID, the model's own
//! paragraphs and sections, the platforms, the refusals and the variables.

use std::fmt::Write;

use super::common::interfaces_text;
use super::xml::guid;
use crate::doc::{esc, html_refusals, html_variables};
use crate::model::Model;
use crate::platform;

/// documentation/index.html of model `M`.
pub fn index_html<M: Model>() -> String {
    let name = M::INFO.name;
    let doc = M::documentation();
    let mut s = String::new();
    write!(s, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{name} FMU</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;font-size:90%}}</style></head><body>\n").unwrap();
    write!(
        s,
        "<h1>{name} FMU (FMI 2.0, {})</h1>\n<p>GUID {}</p>\n",
        interfaces_text::<M>(),
        guid::<M>()
    )
    .unwrap();
    s.push_str(&doc.intro_html);
    write!(
        s,
        "<h2>Platforms</h2>\n<p>{}</p>\n",
        esc(&platform::summary())
    )
    .unwrap();
    for (heading, body) in &doc.sections {
        write!(s, "<h2>{heading}</h2>\n{body}").unwrap();
    }
    s.push_str("<h2>Refusals</h2>\n<p>Each refusal returns fmi2Error (fmi2Discard or fmi2Fatal where noted) with a message through the host's logger under logStatusError; the instance is left as it was.</p>\n<table>\n<tr><th>message</th><th>meaning</th></tr>\n");
    s.push_str(&html_refusals(doc.refusals));
    s.push_str("</table>\n<h2>Variables</h2>\n");
    s.push_str(&html_variables::<M>());
    s.push_str("</body></html>\n");
    s
}
