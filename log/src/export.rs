//! `batwing log export FILE --csv DIR`: one CSV per channel (`telemetry.csv`, ...), with
//! `log_time_ns`, `publish_time_ns`, `sequence`, then the message's JSON fields flattened
//! (`balance.fz`), from JSON or CDR channels alike.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::read::{scan, Decoder, FileInfo};
use crate::LogError;

fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, String)>) {
    match v {
        Value::Object(m) => {
            for (k, v) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, v, out);
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                flatten(&format!("{prefix}.{i}"), v, out);
            }
        }
        Value::String(s) => out.push((prefix.into(), s.clone())),
        Value::Null => out.push((prefix.into(), String::new())),
        other => out.push((prefix.into(), other.to_string())),
    }
}

struct Sheet {
    writer: csv::Writer<std::fs::File>,
    columns: Vec<String>,
    rows: u64,
}

/// Writes one CSV per channel into `dir`; returns the files with their row counts and the
/// file summary (a truncated file is exported up to its damage).
pub fn export_csv(file: &Path, dir: &Path) -> Result<(Vec<(PathBuf, u64)>, FileInfo), LogError> {
    std::fs::create_dir_all(dir).map_err(|e| LogError::Io(dir.display().to_string(), e))?;
    let mut sheets: BTreeMap<String, Sheet> = BTreeMap::new();
    let mut err: Option<LogError> = None;
    let mut decoder = Decoder::default();
    let info = scan(file, |m| {
        if err.is_some() {
            return;
        }
        let v: Value = match decoder.value(m) {
            Ok(v) => v,
            Err(e) => {
                tracing::warn!(%e, "message not decoded; skipped");
                return;
            }
        };
        let mut fields = Vec::new();
        flatten("", &v, &mut fields);
        let name = m.channel.topic.trim_start_matches('/').replace('/', "_");
        if !sheets.contains_key(&name) {
            let path = dir.join(format!("{name}.csv"));
            let mut w = match csv::Writer::from_path(&path) {
                Ok(w) => w,
                Err(e) => {
                    err = Some(LogError::Format(format!("{}: {e}", path.display())));
                    return;
                }
            };
            let mut columns: Vec<String> = vec![
                "log_time_ns".into(),
                "publish_time_ns".into(),
                "sequence".into(),
            ];
            columns.extend(fields.iter().map(|(k, _)| k.clone()));
            if let Err(e) = w.write_record(&columns) {
                err = Some(LogError::Format(e.to_string()));
                return;
            }
            sheets.insert(
                name.clone(),
                Sheet {
                    writer: w,
                    columns,
                    rows: 0,
                },
            );
        }
        let sheet = sheets.get_mut(&name).expect("inserted above");
        let map: BTreeMap<&str, &str> = fields
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        let mut row = vec![
            m.log_time.to_string(),
            m.publish_time.to_string(),
            m.sequence.to_string(),
        ];
        row.extend(
            sheet.columns[3..]
                .iter()
                .map(|c| map.get(c.as_str()).copied().unwrap_or("").to_string()),
        );
        if let Err(e) = sheet.writer.write_record(&row) {
            err = Some(LogError::Format(e.to_string()));
            return;
        }
        sheet.rows += 1;
    })?;
    if let Some(e) = err {
        return Err(e);
    }
    let mut files = Vec::new();
    for (name, mut s) in sheets {
        s.writer
            .flush()
            .map_err(|e| LogError::Io(name.clone(), e))?;
        files.push((dir.join(format!("{name}.csv")), s.rows));
    }
    Ok((files, info))
}
