//! The atlas figure: f against Θ_p, one colour per branch, every minimum labelled with its
//! f, and an inset around the chosen trim.

use std::path::Path;

use batwing_model::atlas::Atlas;
use batwing_model::trim::TrimResult;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::plots::{err, Result};

/// Colour of the unflyable parts and minima.
const GREY: RGBColor = RGBColor(170, 170, 170);

/// The atlas chart: Θ_p in degrees against f in Hz.
type AtlasChart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Colours of the branches, in turn.
const BRANCH_COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// f against Θ_p, one colour per branch; unflyable parts grey and dashed; minima as
/// triangles (hollow when unflyable) labelled with their f, the chosen trim circled; an
/// inset (upper left) shows Θ_p ± 45° and f from 3 % below to 12 % above the trim, where
/// the choice between near minima is made.
pub fn atlas_plot(path: &Path, atlas: &Atlas, trim: &TrimResult) -> Result<()> {
    let fs: Vec<f64> = atlas
        .branches
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.frequency_hz))
        .collect();
    let f_hi = fs.iter().cloned().fold(1.0, f64::max) * 1.05;
    let f_lo = fs.iter().cloned().fold(f_hi, f64::min) * 0.95;
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let title = atlas_title(atlas, trim);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(-180f64..180f64, f_lo..f_hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("pitch phase Θp (deg)")
        .y_desc("flapping frequency f (Hz)")
        .draw()
        .map_err(err)?;
    draw_branches(&mut chart, atlas)?;
    draw_minima(&mut chart, atlas, trim, true)?;
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(err)?
        .label("unflyable (|body pitch| beyond the limit)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREY.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    if let Some(o) = &trim.orbit {
        inset(
            &root,
            atlas,
            trim,
            o.command.pitch_phase.to_degrees(),
            o.command.frequency_hz,
        )?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// The inset around the trim at (`phase` degrees, `f` Hz), in the upper left of `root`.
fn inset(
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    atlas: &Atlas,
    trim: &TrimResult,
    phase: f64,
    f: f64,
) -> Result<()> {
    let area = root.clone().shrink((90, 60), (360, 260));
    area.fill(&WHITE.mix(0.95)).map_err(err)?;
    let mut chart = ChartBuilder::on(&area)
        .caption("around the trim", ("sans-serif", 14))
        .margin(6)
        .x_label_area_size(24)
        .y_label_area_size(44)
        .build_cartesian_2d((phase - 45.0)..(phase + 45.0), (0.97 * f)..(1.12 * f))
        .map_err(err)?;
    chart
        .configure_mesh()
        .label_style(("sans-serif", 11))
        .x_labels(5)
        .y_labels(5)
        .draw()
        .map_err(err)?;
    draw_branches(&mut chart, atlas)?;
    draw_minima(&mut chart, atlas, trim, true)?;
    area.draw(&Rectangle::new([(0, 0), (359, 259)], BLACK.stroke_width(1)))
        .map_err(err)?;
    Ok(())
}

/// The caption: the case, the number of branches and the trim (or that none is flyable).
fn atlas_title(atlas: &Atlas, trim: &TrimResult) -> String {
    let c = &atlas.case;
    match &trim.orbit {
        Some(o) => format!(
            "U = {} m/s, ξ = {}, Σ = {:.0}°: {} branches, trim {:.4} Hz at Θp {:.1}°",
            c.speed,
            c.twist_ratio,
            c.fold_amplitude.to_degrees(),
            atlas.branches.len(),
            o.command.frequency_hz,
            o.command.pitch_phase.to_degrees()
        ),
        None => format!(
            "U = {} m/s, ξ = {}, Σ = {:.0}°: {} branches, no flyable minimum",
            c.speed,
            c.twist_ratio,
            c.fold_amplitude.to_degrees(),
            atlas.branches.len()
        ),
    }
}

/// Each branch: flyable segments in its colour, unflyable ones grey and dashed, and its
/// legend entry.
fn draw_branches(chart: &mut AtlasChart<'_, '_>, atlas: &Atlas) -> Result<()> {
    // Only segments inside the chart (the inset's range is a window of the whole).
    let (x_range, y_range) = (chart.x_range(), chart.y_range());
    let inside = |x: f64, f: f64| x_range.contains(&x) && y_range.contains(&f);
    for b in &atlas.branches {
        let colour = BRANCH_COLOURS[b.id % BRANCH_COLOURS.len()];
        for w in b.points.windows(2) {
            let (p, q) = (&w[0], &w[1]);
            let (x0, x1) = (p.pitch_phase.to_degrees(), q.pitch_phase.to_degrees());
            // No line across the ±180° seam or between pieces traced apart.
            if (x1 - x0).abs() > 40.0
                || (q.frequency_hz - p.frequency_hz).abs() > 3.0
                || !inside(x0, p.frequency_hz)
                || !inside(x1, q.frequency_hz)
            {
                continue;
            }
            let seg = vec![(x0, p.frequency_hz), (x1, q.frequency_hz)];
            if p.flyable && q.flyable {
                chart
                    .draw_series(LineSeries::new(seg, colour.stroke_width(2)))
                    .map_err(err)?;
            } else {
                chart
                    .draw_series(DashedLineSeries::new(seg, 4, 4, GREY.stroke_width(2)))
                    .map_err(err)?;
            }
        }
        let label = format!(
            "branch {} ({}, {} starts)",
            b.id,
            if b.closed() { "closed" } else { "open" },
            b.starts
        );
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    Ok(())
}

/// The minima as triangles (hollow when unflyable), each labelled with its f when
/// `labels`, and the chosen trim circled.
fn draw_minima(
    chart: &mut AtlasChart<'_, '_>,
    atlas: &Atlas,
    trim: &TrimResult,
    labels: bool,
) -> Result<()> {
    let (x_range, y_range) = (chart.x_range(), chart.y_range());
    for m in &atlas.minima {
        let colour = BRANCH_COLOURS[m.branch % BRANCH_COLOURS.len()];
        let at = (
            m.orbit.command.pitch_phase.to_degrees(),
            m.orbit.command.frequency_hz,
        );
        if !(x_range.contains(&at.0) && y_range.contains(&at.1)) {
            continue;
        }
        let style = if m.flyable {
            colour.filled()
        } else {
            GREY.stroke_width(2)
        };
        chart
            .draw_series(std::iter::once(TriangleMarker::new(at, 8, style)))
            .map_err(err)?;
        if labels {
            let text = format!("{:.3} Hz", at.1);
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(at)
                        + Text::new(text, (8, 6), ("sans-serif", 13).into_font().color(&BLACK)),
                ))
                .map_err(err)?;
        }
    }
    if let Some(o) = &trim.orbit {
        let at = (o.command.pitch_phase.to_degrees(), o.command.frequency_hz);
        chart
            .draw_series(std::iter::once(Circle::new(at, 14, BLACK.stroke_width(3))))
            .map_err(err)?
            .label("trim: lowest flyable minimum")
            .legend(|(x, y)| Circle::new((x + 10, y), 6, BLACK.stroke_width(2)));
    }
    Ok(())
}
