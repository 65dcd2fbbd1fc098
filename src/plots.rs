//! PNG plots: COT maps over (ξ, Σ) (the paper's Fig. 8) and wingbeat time series (Fig. 4–7).

use std::path::Path;

use anyhow::{anyhow, Result};
use batwing_model::cycle::CycleSample;
use batwing_model::sweep::{CaseResult, SweepGrid};
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("plot: {e}")
}

/// Cell edges around sorted centre values (midpoints, extended half a step at the ends).
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    if n == 1 {
        return vec![centres[0] - 0.5, centres[0] + 0.5];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(centres[0] - 0.5 * (centres[1] - centres[0]));
    for w in centres.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    e
}

/// A COT map at one speed: ξ against Σ, colour = COT, the best case marked.
pub fn cot_map(path: &Path, speed: f64, grid: &SweepGrid, results: &[CaseResult]) -> Result<()> {
    let xs = &grid.twists;
    let ys: Vec<f64> = grid.folds.iter().map(|f| f.to_degrees()).collect();
    let cell = |xi: f64, fold: f64| {
        results.iter().find(|r| {
            let c = &r.trim.case;
            (c.speed - speed).abs() < 1e-9
                && (c.twist_ratio - xi).abs() < 1e-9
                && (c.fold_amplitude.to_degrees() - fold).abs() < 1e-6
        })
    };
    let cots: Vec<f64> = results
        .iter()
        .filter(|r| (r.trim.case.speed - speed).abs() < 1e-9)
        .filter_map(|r| r.cot())
        .collect();
    let lo = cots.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = cots.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let (xe, ye) = (edges(xs), edges(&ys));
    let root = BitMapBackend::new(path, (900, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (main, bar) = root.split_horizontally(760);
    let title = if cots.is_empty() {
        format!("COT at {speed} m/s (no case converged)")
    } else {
        format!("COT at {speed} m/s (min {lo:.3}, max {hi:.3})")
    };
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("twist ratio ξ")
        .y_desc("fold amplitude Σ (deg)")
        .draw()
        .map_err(err)?;
    let colour = |c: f64| {
        let t = if hi > lo { (c - lo) / (hi - lo) } else { 0.5 };
        ViridisRGB::get_color_normalized(t as f32, 0.0, 1.0)
    };
    let mut best: Option<(f64, f64, f64)> = None;
    for (i, &xi) in xs.iter().enumerate() {
        for (j, &fold) in ys.iter().enumerate() {
            let rect = [(xe[i], ye[j]), (xe[i + 1], ye[j + 1])];
            match cell(xi, fold).and_then(|r| r.cot()) {
                Some(c) => {
                    chart
                        .draw_series(std::iter::once(Rectangle::new(rect, colour(c).filled())))
                        .map_err(err)?;
                    chart
                        .draw_series(std::iter::once(Text::new(
                            format!("{c:.2}"),
                            ((xe[i] + xe[i + 1]) / 2.0, (ye[j] + ye[j + 1]) / 2.0),
                            ("sans-serif", 13).into_font().color(&WHITE),
                        )))
                        .map_err(err)?;
                    if best.is_none_or(|b| c < b.2) {
                        best = Some((xi, fold, c));
                    }
                }
                None => {
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            rect,
                            RGBColor(200, 200, 200).filled(),
                        )))
                        .map_err(err)?;
                }
            }
        }
    }
    if let Some((xi, fold, c)) = best {
        chart
            .draw_series(std::iter::once(Circle::new(
                (xi, fold),
                14,
                ShapeStyle::from(&RED).stroke_width(3),
            )))
            .map_err(err)?
            .label(format!("best: ξ = {xi}, Σ = {fold:.0}°, COT {c:.3}"))
            .legend(|(x, y)| Circle::new((x, y), 6, ShapeStyle::from(&RED).stroke_width(2)));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
    }
    // Colour bar.
    if hi > lo {
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(60)
            .margin_bottom(60)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc("COT")
            .draw()
            .map_err(err)?;
        let n = 100;
        for k in 0..n {
            let a = lo + (hi - lo) * k as f64 / n as f64;
            let b = lo + (hi - lo) * (k + 1) as f64 / n as f64;
            cb.draw_series(std::iter::once(Rectangle::new(
                [(0.0, a), (1.0, b)],
                colour(0.5 * (a + b)).filled(),
            )))
            .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Six panels of one wingbeat against t/T: segment lift and thrust (normalised by the
/// weight, at 1/4 and 3/4 semispan), their eAoA, P_tot, and the kinematics.
pub fn cycle_plots(path: &Path, title: &str, samples: &[CycleSample]) -> Result<()> {
    let root = BitMapBackend::new(path, (1400, 1100)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err)?;
    let panels = root.split_evenly((3, 2));
    type Getter = fn(&CycleSample) -> f64;
    type Panel = (
        &'static str,
        &'static str,
        Vec<(&'static str, Getter, RGBColor)>,
    );
    let series: [Panel; 6] = [
        (
            "lift / weight",
            "",
            vec![
                ("1/4 semispan", |s| s.quarter.lift, BLUE),
                ("3/4 semispan", |s| s.three_quarter.lift, RED),
            ],
        ),
        (
            "thrust / weight",
            "",
            vec![
                ("1/4 semispan", |s| s.quarter.thrust, BLUE),
                ("3/4 semispan", |s| s.three_quarter.thrust, RED),
            ],
        ),
        (
            "effective angle of attack",
            "deg",
            vec![
                ("1/4 semispan", |s| s.quarter.alpha.to_degrees(), BLUE),
                ("3/4 semispan", |s| s.three_quarter.alpha.to_degrees(), RED),
            ],
        ),
        (
            "power P_tot",
            "W",
            vec![
                ("P_tot", |s| s.power, BLACK),
                ("fold hinge", |s| s.fold_power, MAGENTA),
            ],
        ),
        (
            "total lift and thrust / weight",
            "",
            vec![("lift", |s| s.lift, BLUE), ("thrust", |s| s.thrust, RED)],
        ),
        (
            "kinematics",
            "deg",
            vec![
                ("flap φ_r", |s| s.flap.to_degrees(), BLUE),
                ("pitch θ_r", |s| s.pitch.to_degrees(), RED),
                ("fold σ", |s| s.fold.to_degrees(), GREEN),
                ("body pitch θ_b", |s| s.state.body.pitch.to_degrees(), BLACK),
            ],
        ),
    ];
    for (area, (name, unit, lines)) in panels.iter().zip(series.iter()) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, g, _) in lines {
            for s in samples {
                let v = g(s);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        // A flat (or empty, NaN) series still gets a range.
        if hi.is_nan() || lo.is_nan() || hi <= lo {
            hi = lo + 1.0;
        }
        let pad = 0.05 * (hi - lo);
        let mut chart = ChartBuilder::on(area)
            .caption(*name, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..1.0, (lo - pad)..(hi + pad))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t / T")
            .y_desc(*unit)
            .draw()
            .map_err(err)?;
        for (label, g, c) in lines {
            let c = *c;
            chart
                .draw_series(LineSeries::new(
                    samples.iter().map(|s| (s.t_over_period, g(s))),
                    ShapeStyle::from(&c).stroke_width(2),
                ))
                .map_err(err)?
                .label(*label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c));
        }
        chart
            .draw_series(LineSeries::new(
                [(0.5, lo - pad), (0.5, hi + pad)],
                BLACK.mix(0.3),
            ))
            .map_err(err)?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}
