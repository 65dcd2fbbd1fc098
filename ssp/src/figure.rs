//! The figure of docs/closed_loop.md: body pitch, height and mean speed per wingbeat over a
//! flight, open loop against closed loop, from two flight CSVs (plotters, PNG).

use std::path::Path;

use plotters::prelude::*;

use crate::error::SspError;
use crate::flight::{Bands, Flight};

const FONT: &str = "sans-serif";
const OPEN: RGBColor = RGBColor(200, 60, 40);
const CLOSED: RGBColor = RGBColor(30, 90, 180);

fn err<E: std::fmt::Display>(e: E) -> SspError {
    SspError::Io {
        path: "figure".into(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// One panel's series: (time s, value) of the open and the closed loop.
struct Panel<'a> {
    title: &'a str,
    unit: &'a str,
    open: Vec<(f64, f64)>,
    closed: Vec<(f64, f64)>,
    band: (f64, f64),
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    p: &Panel,
) -> Result<(), SspError> {
    let all = p.open.iter().chain(&p.closed).map(|q| q.1);
    let (lo, hi) = all.fold((p.band.0, p.band.1), |(a, b), v| (a.min(v), b.max(v)));
    let pad = 0.05 * (hi - lo).max(1e-9);
    let t_end = p
        .open
        .iter()
        .chain(&p.closed)
        .map(|q| q.0)
        .fold(0.0, f64::max);
    let mut chart = ChartBuilder::on(area)
        .caption(p.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(p.unit)
        .label_style((FONT, 14))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(0.0, p.band.0), (t_end, p.band.1)],
            CLOSED.mix(0.08).filled(),
        )))
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            p.open.iter().copied(),
            OPEN.stroke_width(2),
        ))
        .map_err(err)?
        .label("open loop (trim inputs held)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], OPEN.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(
            p.closed.iter().copied(),
            CLOSED.stroke_width(2),
        ))
        .map_err(err)?
        .label("closed loop (BatWingAutopilot.fmu)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], CLOSED.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 14))
        .draw()
        .map_err(err)?;
    Ok(())
}

/// Writes the three panels of `open` against `closed` about the trim of `bands` to `path`
/// (PNG): body pitch at each wingbeat start (deg), height at each wingbeat start (cm), mean
/// speed of each wingbeat (m/s), each with its band shaded.
pub fn open_closed_figure(
    path: &Path,
    title: &str,
    bands: &Bands,
    open: &Flight,
    closed: &Flight,
) -> Result<(), SspError> {
    let series = |f: &Flight, pick: &dyn Fn(&crate::flight::WingbeatStart) -> Option<f64>| {
        f.wingbeat_starts()
            .iter()
            .filter_map(|w| pick(w).map(|v| (w.time, v)))
            .collect::<Vec<_>>()
    };
    let pitch = |w: &crate::flight::WingbeatStart| Some(w.pitch.to_degrees());
    let z = |w: &crate::flight::WingbeatStart| Some(w.z * 100.0);
    let u = |w: &crate::flight::WingbeatStart| w.mean_speed;
    let th = bands.trim_pitch.to_degrees();
    let dp = bands.pitch.to_degrees();
    let panels = [
        Panel {
            title: "body pitch at each wingbeat start",
            unit: "θb (deg)",
            open: series(open, &pitch),
            closed: series(closed, &pitch),
            band: (th - dp, th + dp),
        },
        Panel {
            title: "height at each wingbeat start",
            unit: "Z (cm)",
            open: series(open, &z),
            closed: series(closed, &z),
            band: (-bands.height * 100.0, bands.height * 100.0),
        },
        Panel {
            title: "mean forward speed of each wingbeat",
            unit: "U (m/s)",
            open: series(open, &u),
            closed: series(closed, &u),
            band: (
                bands.speed * (1.0 - bands.speed_fraction),
                bands.speed * (1.0 + bands.speed_fraction),
            ),
        },
    ];
    let root = BitMapBackend::new(path, (1100, 1200)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (head, body) = root.split_vertically(50);
    head.draw(&Text::new(title.to_string(), (20, 14), (FONT, 24)))
        .map_err(err)?;
    for (area, p) in body.split_evenly((3, 1)).iter().zip(&panels) {
        draw_panel(area, p)?;
    }
    root.present().map_err(err)?;
    Ok(())
}
