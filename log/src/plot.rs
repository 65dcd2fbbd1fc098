//! `batwing log plot FILE --out DIR`: the balance forces and the crank rate over rig time
//! as PNG (`balance.png`, `crank_rate.png`).

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::read::{scan, Decoder, FileInfo};
use crate::schema::{TelemetryJson, TELEMETRY_TOPIC};
use crate::LogError;

fn err<E: std::fmt::Display>(e: E) -> LogError {
    LogError::Format(format!("plot: {e}"))
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-6);
    (lo - pad, hi + pad)
}

fn chart(
    path: &Path,
    title: &str,
    y_label: &str,
    t: &[f64],
    series: &[(&str, Vec<f64>, RGBColor)],
) -> Result<(), LogError> {
    let root = BitMapBackend::new(path, (1100, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (x0, x1) = range(t.iter().copied());
    let (y0, y1) = range(series.iter().flat_map(|s| s.1.iter().copied()));
    let mut c = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    c.configure_mesh()
        .x_desc("rig time, s")
        .y_desc(y_label)
        .draw()
        .map_err(err)?;
    for (name, ys, color) in series {
        let color = *color;
        c.draw_series(LineSeries::new(
            t.iter().copied().zip(ys.iter().copied()),
            color,
        ))
        .map_err(err)?
        .label(*name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Draws the plots into `dir`; returns their paths and the file summary. Fails when the
/// file has no telemetry.
pub fn plot(file: &Path, dir: &Path) -> Result<(Vec<PathBuf>, FileInfo), LogError> {
    std::fs::create_dir_all(dir).map_err(|e| LogError::Io(dir.display().to_string(), e))?;
    let mut samples: Vec<TelemetryJson> = Vec::new();
    let mut decoder = Decoder::default();
    let info = scan(file, |m| {
        if m.channel.topic == TELEMETRY_TOPIC {
            let t = decoder.value(m).and_then(|v| {
                serde_json::from_value::<TelemetryJson>(v)
                    .map_err(|e| LogError::Format(e.to_string()))
            });
            if let Ok(t) = t {
                samples.push(t);
            }
        }
    })?;
    if samples.is_empty() {
        return Err(LogError::Format(format!(
            "{}: no telemetry to plot",
            file.display()
        )));
    }
    let t: Vec<f64> = samples.iter().map(|s| s.rig_time_s).collect();
    let f = |g: fn(&TelemetryJson) -> f32| samples.iter().map(|s| g(s) as f64).collect::<Vec<_>>();
    let balance = dir.join("balance.png");
    chart(
        &balance,
        "Balance forces",
        "force, N",
        &t,
        &[
            ("Fx (thrust)", f(|s| s.balance.fx), RED),
            ("Fy", f(|s| s.balance.fy), GREEN),
            ("Fz (lift)", f(|s| s.balance.fz), BLUE),
        ],
    )?;
    let crank = dir.join("crank_rate.png");
    chart(
        &crank,
        "Crank rate",
        "crank rate, rad/s",
        &t,
        &[("crank rate", f(|s| s.crank_rate), BLUE)],
    )?;
    Ok((vec![balance, crank], info))
}
