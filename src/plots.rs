//! Plots with plotters: the COT maps over (ξ, Σ) (the paper's Fig. 8, PNG and SVG), the
//! comparison figures of Fig. 4–7 and one wingbeat's six panels. Every time series shades
//! the upstroke and says whether a load is one wing's or both wings'; legends sit in
//! their own strip, never on the data.

use std::path::Path;

use anyhow::{anyhow, Result};
use batwing_model::cycle::CycleSample;
use batwing_model::findings::{CaseStatus, Study};
use batwing_model::sweep::SweepGrid;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("plot: {e}")
}

/// Font family of every text.
const FONT: &str = "sans-serif";
/// Colour of the upstroke shading.
const UPSTROKE: RGBColor = RGBColor(225, 225, 225);
/// Colours of the curves, in order.
pub const PALETTE: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];
/// Colour of warnings.
const WARN: RGBColor = RGBColor(200, 0, 0);

/// One curve of a time-series panel.
#[derive(Debug, Clone)]
pub struct Line {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub colour: RGBColor,
    /// Dashed (the 3/4-semispan segment) or solid.
    pub dashed: bool,
    /// (t/T, value) points.
    pub points: Vec<(f64, f64)>,
}

impl Line {
    /// A curve of `g` over a wingbeat.
    pub fn of(
        label: impl Into<String>,
        colour: RGBColor,
        dashed: bool,
        samples: &[CycleSample],
        g: impl Fn(&CycleSample) -> f64,
    ) -> Self {
        Self {
            label: label.into(),
            colour,
            dashed,
            points: samples.iter().map(|s| (s.t_over_period, g(s))).collect(),
        }
    }
}

/// The legend entries of a set of lines (first of each label), drawn in a row.
fn legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor, bool)],
    font_size: u32,
) -> Result<()> {
    let (w, h) = area.dim_in_pixel();
    let style = (FONT, font_size).into_font().color(&BLACK);
    // Lay entries out left to right, wrapping to a second row where needed.
    let mut x = 10i32;
    let mut y = (h as i32) / 2 - (font_size as i32) / 2;
    let row_h = font_size as i32 + 8;
    if entries.len() > 3 {
        y = 4;
    }
    for (label, colour, dashed) in entries {
        let (tw, _) = area.estimate_text_size(label, &style).map_err(err)?;
        let need = 40 + tw as i32 + 24;
        if x + need > w as i32 && x > 10 {
            x = 10;
            y += row_h;
        }
        let cy = y + font_size as i32 / 2;
        let stroke = ShapeStyle::from(colour).stroke_width(3);
        if *dashed {
            for k in 0..3 {
                area.draw(&PathElement::new(
                    vec![(x + 12 * k, cy), (x + 12 * k + 7, cy)],
                    stroke,
                ))
                .map_err(err)?;
            }
        } else {
            area.draw(&PathElement::new(vec![(x, cy), (x + 32, cy)], stroke))
                .map_err(err)?;
        }
        area.draw(&Text::new(label.clone(), (x + 40, y), style.clone()))
            .map_err(err)?;
        x += need;
    }
    Ok(())
}

/// Legend entries of `lines`, one per distinct label.
fn entries_of(lines: &[Line]) -> Vec<(String, RGBColor, bool)> {
    let mut v: Vec<(String, RGBColor, bool)> = Vec::new();
    for l in lines {
        if !v.iter().any(|e| e.0 == l.label) {
            v.push((l.label.clone(), l.colour, l.dashed));
        }
    }
    v
}

/// A time-series panel over one wingbeat (t/T from 0 to 1) with the upstroke shaded.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    y_desc: &str,
    lines: &[Line],
) -> Result<()> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for l in lines {
        for &(_, v) in &l.points {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (0.0, 1.0);
    }
    if hi <= lo {
        (lo, hi) = (lo - 0.5, hi + 0.5);
    }
    // Zero always in view: lift and thrust change sign over the cycle.
    lo = lo.min(0.0);
    hi = hi.max(0.0);
    let pad = 0.06 * (hi - lo);
    let (y0, y1) = (lo - pad, hi + pad);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 20))
        .margin(8)
        .margin_right(28)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, y0..y1)
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(0.5, y0), (1.0, y1)],
            UPSTROKE.filled(),
        )))
        .map_err(err)?;
    chart
        .configure_mesh()
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.08))
        .x_desc("t / T (shaded: upstroke)")
        .y_desc(y_desc)
        .x_label_formatter(&|v| tick(*v, 1.0))
        .y_label_formatter(&|v| tick(*v, y1 - y0))
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), (1.0, 0.0)],
            BLACK.mix(0.4),
        )))
        .map_err(err)?;
    for l in lines {
        let style = ShapeStyle::from(&l.colour).stroke_width(2);
        if l.dashed {
            chart
                .draw_series(DashedLineSeries::new(l.points.clone(), 8, 5, style))
                .map_err(err)?;
        } else {
            chart
                .draw_series(LineSeries::new(l.points.clone(), style))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// A comparison figure (the paper's Fig. 4, 5, 7): segment lift and thrust of one wing
/// (normalised by the weight) and eAoA at 1/4 (solid) and 3/4 semispan (dashed), for
/// each case on shared axes. `cases` = (legend name, samples); `warnings` are printed in
/// red under the title.
pub fn compare_segments(
    path: &Path,
    title: &str,
    cases: &[(String, &[CycleSample])],
    warnings: &[String],
) -> Result<()> {
    let mut lift = Vec::new();
    let mut thrust = Vec::new();
    let mut alpha = Vec::new();
    for (k, (name, s)) in cases.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        for (seg, dashed) in [("1/4", false), ("3/4", true)] {
            let label = format!("{name}, {seg} semispan");
            let pick = move |x: &CycleSample| {
                if dashed {
                    x.three_quarter
                } else {
                    x.quarter
                }
            };
            lift.push(Line::of(&label, c, dashed, s, move |x| pick(x).lift));
            thrust.push(Line::of(&label, c, dashed, s, move |x| pick(x).thrust));
            alpha.push(Line::of(&label, c, dashed, s, move |x| {
                pick(x).alpha.to_degrees()
            }));
        }
    }
    let root = BitMapBackend::new(path, (1200, 1350)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (head, body) = root.split_vertically(70 + 28 * warnings.len() as u32 + 60);
    let (titles, legend) = head.split_vertically(70 + 28 * warnings.len() as u32);
    titles
        .draw(&Text::new(title.to_string(), (20, 12), (FONT, 26)))
        .map_err(err)?;
    titles
        .draw(&Text::new(
            "segment loads of one wing, normalised by the weight m g; shaded: upstroke",
            (20, 44),
            (FONT, 17).into_font().color(&BLACK.mix(0.75)),
        ))
        .map_err(err)?;
    for (i, w) in warnings.iter().enumerate() {
        titles
            .draw(&Text::new(
                format!("WARNING: {w}"),
                (20, 70 + 28 * i as i32),
                (FONT, 19).into_font().color(&WARN),
            ))
            .map_err(err)?;
    }
    legend_strip(&legend, &entries_of(&lift), 16)?;
    let panels = body.split_evenly((3, 1));
    panel(
        &panels[0],
        "segment lift (one wing)",
        "lift / weight",
        &lift,
    )?;
    panel(
        &panels[1],
        "segment thrust (one wing)",
        "thrust / weight",
        &thrust,
    )?;
    panel(
        &panels[2],
        "segment effective angle of attack",
        "eAoA (deg)",
        &alpha,
    )?;
    root.present().map_err(err)?;
    Ok(())
}

/// The paper's Fig. 6: P_tot (both wings) over the wingbeat for several cases.
pub fn compare_power(
    path: &Path,
    title: &str,
    cases: &[(String, &[CycleSample])],
    warnings: &[String],
) -> Result<()> {
    let lines: Vec<Line> = cases
        .iter()
        .enumerate()
        .map(|(k, (name, s))| {
            let peak = s.iter().map(|x| x.power).fold(f64::NEG_INFINITY, f64::max);
            Line::of(
                format!("{name} (peak {peak:.2} W)"),
                PALETTE[k % PALETTE.len()],
                false,
                s,
                |x| x.power,
            )
        })
        .collect();
    let root = BitMapBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let warn_h = 28 * warnings.len() as u32;
    let (head, body) = root.split_vertically(50 + warn_h + 70);
    let (titles, legend) = head.split_vertically(50 + warn_h);
    titles
        .draw(&Text::new(title.to_string(), (20, 12), (FONT, 26)))
        .map_err(err)?;
    for (i, w) in warnings.iter().enumerate() {
        titles
            .draw(&Text::new(
                format!("WARNING: {w}"),
                (20, 48 + 28 * i as i32),
                (FONT, 19).into_font().color(&WARN),
            ))
            .map_err(err)?;
    }
    legend_strip(&legend, &entries_of(&lines), 16)?;
    panel(&body, "P_tot of both wings", "P_tot (W)", &lines)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Six panels of one wingbeat against t/T: segment lift and thrust of one wing
/// (normalised by the weight, at 1/4 and 3/4 semispan), their eAoA, P_tot (both wings),
/// total lift and thrust (both wings) and the kinematics. `warning` (an orbit that did
/// not converge or is not flyable) is printed in red under the title.
pub fn cycle_plots(
    path: &Path,
    title: &str,
    samples: &[CycleSample],
    warning: Option<&str>,
) -> Result<()> {
    let seg = |dashed: bool, g: fn(&CycleSample) -> f64| {
        let (label, c) = if dashed {
            ("3/4 semispan", PALETTE[1])
        } else {
            ("1/4 semispan", PALETTE[0])
        };
        Line::of(label, c, dashed, samples, g)
    };
    let panels: Vec<(&str, &str, Vec<Line>)> = vec![
        (
            "segment lift (one wing)",
            "lift / weight",
            vec![
                seg(false, |s| s.quarter.lift),
                seg(true, |s| s.three_quarter.lift),
            ],
        ),
        (
            "segment thrust (one wing)",
            "thrust / weight",
            vec![
                seg(false, |s| s.quarter.thrust),
                seg(true, |s| s.three_quarter.thrust),
            ],
        ),
        (
            "segment effective angle of attack",
            "eAoA (deg)",
            vec![
                seg(false, |s| s.quarter.alpha.to_degrees()),
                seg(true, |s| s.three_quarter.alpha.to_degrees()),
            ],
        ),
        (
            "power (both wings)",
            "W",
            vec![
                Line::of("P_tot", BLACK, false, samples, |s| s.power),
                Line::of("fold hinges", PALETTE[3], false, samples, |s| s.fold_power),
            ],
        ),
        (
            "total lift and thrust (both wings)",
            "force / weight",
            vec![
                Line::of("lift", PALETTE[0], false, samples, |s| s.lift),
                Line::of("thrust", PALETTE[1], false, samples, |s| s.thrust),
            ],
        ),
        (
            "kinematics and body pitch",
            "deg",
            vec![
                Line::of("flap φ_r", PALETTE[0], false, samples, |s| {
                    s.flap.to_degrees()
                }),
                Line::of("pitch θ_r", PALETTE[1], false, samples, |s| {
                    s.pitch.to_degrees()
                }),
                Line::of("fold σ", PALETTE[2], false, samples, |s| {
                    s.fold.to_degrees()
                }),
                Line::of("body θ_b", BLACK, false, samples, |s| {
                    s.state.body.pitch.to_degrees()
                }),
            ],
        ),
    ];
    let root = BitMapBackend::new(path, (1400, 1250)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let head_h = if warning.is_some() { 90 } else { 55 };
    let (head, body) = root.split_vertically(head_h);
    head.draw(&Text::new(title.to_string(), (20, 12), (FONT, 26)))
        .map_err(err)?;
    if let Some(w) = warning {
        head.draw(&Text::new(
            format!("WARNING: {w}"),
            (20, 50),
            (FONT, 21).into_font().color(&WARN),
        ))
        .map_err(err)?;
        head.draw(&Rectangle::new(
            [(2, 2), (1397, head_h - 2)],
            ShapeStyle::from(&WARN).stroke_width(3),
        ))
        .map_err(err)?;
    }
    for (area, (caption, unit, lines)) in body.split_evenly((3, 2)).iter().zip(panels.iter()) {
        let (legend, chart) = area.split_vertically(30);
        legend_strip(&legend, &entries_of(lines), 15)?;
        panel(&chart, caption, unit, lines)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// What the map draws at one grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    Cot(f64),
    Unflyable,
    NotConverged,
}

/// A COT map at one speed (the paper's Fig. 8): filled contours of COT over (ξ, Σ)
/// interpolated between the flyable grid points, the grid points marked with their
/// values, ticks at the grid values, the colour scale set by the flyable cases,
/// unflyable and non-converged cells hatched and named in the legend, the best case
/// ringed. Writes `path` (PNG) and the same map as SVG beside it.
pub fn cot_map(path: &Path, speed: f64, grid: &SweepGrid, study: &Study<'_>) -> Result<()> {
    let xs = grid.twists.clone();
    let ys: Vec<f64> = grid.folds.iter().map(|f| f.to_degrees()).collect();
    let cells: Vec<Vec<Cell>> = xs
        .iter()
        .map(|&xi| {
            ys.iter()
                .map(|&s| match study.case(speed, xi, s) {
                    Some(c) => match (c.status, c.cot()) {
                        (CaseStatus::Flyable, Some(v)) => Cell::Cot(v),
                        (CaseStatus::Unflyable { .. }, _) => Cell::Unflyable,
                        _ => Cell::NotConverged,
                    },
                    None => Cell::NotConverged,
                })
                .collect()
        })
        .collect();
    let map = MapData {
        speed,
        xs,
        ys,
        cells,
    };
    {
        let root = BitMapBackend::new(path, (1000, 760)).into_drawing_area();
        draw_map(&root, &map)?;
        root.present().map_err(err)?;
    }
    let svg = path.with_extension("svg");
    let root = SVGBackend::new(&svg, (1000, 760)).into_drawing_area();
    draw_map(&root, &map)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The values of one map: grid (ξ, Σ in degrees) and what lies at each point.
struct MapData {
    speed: f64,
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// cells[i][j] at (xs[i], ys[j]).
    cells: Vec<Vec<Cell>>,
}

impl MapData {
    fn cots(&self) -> Vec<f64> {
        self.cells
            .iter()
            .flatten()
            .filter_map(|c| match c {
                Cell::Cot(v) => Some(*v),
                _ => None,
            })
            .collect()
    }

    /// Bilinear interpolation of COT at (x, y) between the flyable corners of its cell
    /// (weights of the missing corners dropped and the rest renormalised).
    fn value_at(&self, x: f64, y: f64) -> Option<f64> {
        let locate = |v: &[f64], p: f64| -> (usize, usize, f64) {
            if v.len() == 1 {
                return (0, 0, 0.0);
            }
            let mut i = 0;
            while i + 2 < v.len() && p > v[i + 1] {
                i += 1;
            }
            let t = ((p - v[i]) / (v[i + 1] - v[i])).clamp(0.0, 1.0);
            (i, i + 1, t)
        };
        let (i0, i1, tx) = locate(&self.xs, x);
        let (j0, j1, ty) = locate(&self.ys, y);
        let mut sum = 0.0;
        let mut wsum = 0.0;
        for (i, wx) in [(i0, 1.0 - tx), (i1, tx)] {
            for (j, wy) in [(j0, 1.0 - ty), (j1, ty)] {
                if let Cell::Cot(v) = self.cells[i][j] {
                    let w = wx * wy;
                    sum += w * v;
                    wsum += w;
                }
            }
        }
        (wsum > 1e-12).then(|| sum / wsum)
    }
}

/// Rectangle around grid point `i` of `v` (midpoints to the neighbours, the grid's own
/// ends at the border), clamped to the grid.
fn cell_span(v: &[f64], i: usize, half_single: f64) -> (f64, f64) {
    let n = v.len();
    if n == 1 {
        return (v[0] - half_single, v[0] + half_single);
    }
    let a = if i == 0 {
        v[0]
    } else {
        0.5 * (v[i - 1] + v[i])
    };
    let b = if i + 1 == n {
        v[n - 1]
    } else {
        0.5 * (v[i] + v[i + 1])
    };
    (a, b)
}

/// A linear axis whose ticks are given values (the grid's ξ or Σ, the contour levels).
#[derive(Debug, Clone)]
struct TickedAxis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl TickedAxis {
    fn new(lo: f64, hi: f64, ticks: &[f64]) -> Self {
        Self {
            lo,
            hi,
            ticks: ticks.to_vec(),
        }
    }
}

impl Ranged for TickedAxis {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = (v - self.lo) / (self.hi - self.lo);
        limit.0 + (t * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// Contour levels at the quantiles k/n of `values` (strictly rising, at least two), so
/// that every band holds about as many grid points and a few outliers cannot flatten
/// the colour of all the others.
fn quantile_levels(values: &[f64], n: usize) -> Vec<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return vec![0.0, 1.0];
    }
    let q = |p: f64| {
        let t = p * (v.len() - 1) as f64;
        let i = (t.floor() as usize).min(v.len() - 1);
        let j = (i + 1).min(v.len() - 1);
        v[i] + (v[j] - v[i]) * (t - i as f64)
    };
    let mut lv: Vec<f64> = Vec::new();
    for k in 0..=n {
        let x = q(k as f64 / n as f64);
        if lv.last().is_none_or(|&l| x > l + 1e-9 * (1.0 + l.abs())) {
            lv.push(x);
        }
    }
    if lv.len() < 2 {
        let x = lv[0];
        return vec![x - 0.05, x + 0.05];
    }
    lv
}

/// The band (0-based) of the levels `lv` that holds `v`.
fn band_of(lv: &[f64], v: f64) -> usize {
    let nb = lv.len() - 1;
    lv[1..nb]
        .iter()
        .take_while(|&&l| v >= l)
        .count()
        .min(nb - 1)
}

/// Tick text: at most four significant digits of the axis span, no "-0".
fn tick(v: f64, span: f64) -> String {
    let mag = span.abs().max(1e-12).log10().floor() as i32;
    let decimals = (2 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

fn draw_map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, map: &MapData) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let cots = map.cots();
    let (lo, hi) = if cots.is_empty() {
        (0.0, 1.0)
    } else {
        let lo = cots.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = cots.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.05, hi + 0.05)
        }
    };
    let lv = if cots.is_empty() {
        vec![lo, hi]
    } else {
        quantile_levels(&cots, 10)
    };
    let bands = lv.len() - 1;
    let colour_of_band = |k: usize| {
        ViridisRGB::get_color_normalized(((k as f64 + 0.5) / bands as f64) as f32, 0.0, 1.0)
    };
    let (xs, ys) = (&map.xs, &map.ys);
    let (x_lo, x_hi) = (xs[0], xs[xs.len() - 1]);
    let (y_lo, y_hi) = (ys[0], ys[ys.len() - 1]);
    let (x_lo, x_hi) = if xs.len() == 1 {
        (x_lo - 0.5, x_hi + 0.5)
    } else {
        (x_lo, x_hi)
    };
    let (y_lo, y_hi) = if ys.len() == 1 {
        (y_lo - 7.5, y_hi + 7.5)
    } else {
        (y_lo, y_hi)
    };
    let (px, py) = (0.07 * (x_hi - x_lo), 0.07 * (y_hi - y_lo));

    let (main, side) = root.split_horizontally(800);
    let (plot_area, legend_area) = main.split_vertically(640);
    let status = if cots.is_empty() {
        "no flyable case".to_string()
    } else {
        format!("{} of {} cases flyable", cots.len(), xs.len() * ys.len())
    };
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(
            format!("COT at {} m/s over twist and fold ({status})", map.speed),
            (FONT, 24),
        )
        .margin(12)
        .margin_right(20)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(
            TickedAxis::new(x_lo - px, x_hi + px, xs),
            TickedAxis::new(y_lo - py, y_hi + py, ys),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("twist ratio ξ (ticks at the grid)")
        .y_desc("fold amplitude Σ (deg)")
        .x_label_formatter(&|v| format!("{v}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 17))
        .draw()
        .map_err(err)?;

    // Filled contours: a fine raster of bands, runs of equal band merged into one rectangle.
    let (nx, ny) = (240usize, 200usize);
    let dx = (x_hi - x_lo) / nx as f64;
    let dy = (y_hi - y_lo) / ny as f64;
    let mut rects = Vec::new();
    for j in 0..ny {
        let y = y_lo + (j as f64 + 0.5) * dy;
        let mut run: Option<(usize, usize)> = None; // (start column, band)
        let flush = |run: Option<(usize, usize)>, end: usize, rects: &mut Vec<_>| {
            if let Some((s, k)) = run {
                rects.push(Rectangle::new(
                    [
                        (x_lo + s as f64 * dx, y_lo + j as f64 * dy),
                        (x_lo + end as f64 * dx, y_lo + (j + 1) as f64 * dy),
                    ],
                    colour_of_band(k).filled(),
                ));
            }
        };
        for i in 0..nx {
            let x = x_lo + (i as f64 + 0.5) * dx;
            let band = map.value_at(x, y).map(|v| band_of(&lv, v));
            match (run, band) {
                (Some((_, k)), Some(b)) if k == b => {}
                (_, b) => {
                    flush(run, i, &mut rects);
                    run = b.map(|b| (i, b));
                }
            }
        }
        flush(run, nx, &mut rects);
    }
    chart.draw_series(rects).map_err(err)?;

    // Hatching of the cells without a flyable orbit.
    let hatch = |i: usize, j: usize, kind: Cell| -> Vec<PathElement<(f64, f64)>> {
        let (x0, x1) = cell_span(xs, i, 0.5);
        let (y0, y1) = cell_span(ys, j, 7.5);
        // Lines in coordinates normalised to the whole grid, so spacing is the same everywhere.
        let (u0, u1) = ((x0 - x_lo) / (x_hi - x_lo), (x1 - x_lo) / (x_hi - x_lo));
        let (v0, v1) = ((y0 - y_lo) / (y_hi - y_lo), (y1 - y_lo) / (y_hi - y_lo));
        let step = 0.025;
        let colour = match kind {
            Cell::Unflyable => RGBColor(150, 40, 40),
            _ => RGBColor(70, 70, 70),
        };
        let rising = kind != Cell::Unflyable;
        let mut out = Vec::new();
        let mut c = -2.0;
        while c < 2.0 {
            // rising: v = u + c; falling: v = −u + c.
            let (ua, ub) = if rising {
                (u0.max(v0 - c), u1.min(v1 - c))
            } else {
                (u0.max(c - v1), u1.min(c - v0))
            };
            if ub > ua {
                let v = |u: f64| if rising { u + c } else { -u + c };
                let p = |u: f64| (x_lo + u * (x_hi - x_lo), y_lo + v(u) * (y_hi - y_lo));
                out.push(PathElement::new(
                    vec![p(ua), p(ub)],
                    ShapeStyle::from(&colour).stroke_width(2),
                ));
            }
            c += step;
        }
        out
    };
    let mut has = (false, false);
    for (i, col) in map.cells.iter().enumerate() {
        for (j, &cell) in col.iter().enumerate() {
            if matches!(cell, Cell::Cot(_)) {
                continue;
            }
            let (x0, x1) = cell_span(xs, i, 0.5);
            let (y0, y1) = cell_span(ys, j, 7.5);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    RGBColor(235, 235, 235).filled(),
                )))
                .map_err(err)?;
            chart.draw_series(hatch(i, j, cell)).map_err(err)?;
            if cell == Cell::Unflyable {
                has.1 = true;
            } else {
                has.0 = true;
            }
        }
    }

    // Grid points with their values in a box beside them; the best case ringed.
    let best = map
        .cells
        .iter()
        .enumerate()
        .flat_map(|(i, col)| col.iter().enumerate().map(move |(j, c)| (i, j, *c)))
        .filter_map(|(i, j, c)| match c {
            Cell::Cot(v) => Some((i, j, v)),
            _ => None,
        })
        .min_by(|a, b| a.2.total_cmp(&b.2));
    let label_style = (FONT, 15).into_font().color(&BLACK);
    for (i, col) in map.cells.iter().enumerate() {
        for (j, &cell) in col.iter().enumerate() {
            let at = (xs[i], ys[j]);
            let is_best = best.is_some_and(|b| b.0 == i && b.1 == j);
            let text = match cell {
                Cell::Cot(v) if is_best => format!("best {v:.3}"),
                Cell::Cot(v) => format!("{v:.3}"),
                Cell::Unflyable => "unflyable".into(),
                Cell::NotConverged => "not conv.".into(),
            };
            let (tw, th) = root.estimate_text_size(&text, &label_style).map_err(err)?;
            let (tw, th) = (tw as i32, th as i32);
            // Right of the point, or left of it in the last column; above it in the top row.
            let dx = if i + 1 == xs.len() && xs.len() > 1 {
                -tw - 12
            } else {
                10
            };
            let dy = if j + 1 == ys.len() && ys.len() > 1 {
                6
            } else {
                -th - 8
            };
            let text_colour = if is_best { RGBColor(170, 0, 0) } else { BLACK };
            let marker = EmptyElement::at(at)
                + Rectangle::new(
                    [(dx - 3, dy - 2), (dx + tw + 3, dy + th + 2)],
                    WHITE.mix(0.85).filled(),
                )
                + Text::new(text, (dx, dy), (FONT, 15).into_font().color(&text_colour));
            chart.draw_series(std::iter::once(marker)).map_err(err)?;
            let dot = EmptyElement::at(at)
                + Circle::new((0, 0), 4, BLACK.filled())
                + Circle::new((0, 0), 4, WHITE.stroke_width(1));
            chart.draw_series(std::iter::once(dot)).map_err(err)?;
            if is_best {
                chart
                    .draw_series(std::iter::once(Circle::new(
                        at,
                        11,
                        ShapeStyle::from(&RGBColor(200, 0, 0)).stroke_width(3),
                    )))
                    .map_err(err)?;
            }
        }
    }

    // Legend below the map, outside the data.
    let legend_style = (FONT, 16).into_font().color(&BLACK);
    let mut x = 20;
    let y = 40;
    legend_area
        .draw(&Circle::new((x + 8, y + 8), 4, BLACK.filled()))
        .map_err(err)?;
    legend_area
        .draw(&Text::new(
            "grid point (COT)",
            (x + 22, y),
            legend_style.clone(),
        ))
        .map_err(err)?;
    x += 175;
    if best.is_some() {
        legend_area
            .draw(&Circle::new(
                (x + 8, y + 8),
                9,
                ShapeStyle::from(&RGBColor(200, 0, 0)).stroke_width(3),
            ))
            .map_err(err)?;
        legend_area
            .draw(&Text::new(
                "best flyable case",
                (x + 24, y),
                legend_style.clone(),
            ))
            .map_err(err)?;
        x += 180;
    }
    let swatch = |x: i32, rising: bool, colour: RGBColor| -> Result<()> {
        legend_area
            .draw(&Rectangle::new(
                [(x, y - 2), (x + 26, y + 18)],
                RGBColor(235, 235, 235).filled(),
            ))
            .map_err(err)?;
        for k in 0..4 {
            let a = x + 7 * k;
            let pts = if rising {
                vec![(a, y + 18), (a + 6, y - 2)]
            } else {
                vec![(a, y - 2), (a + 6, y + 18)]
            };
            legend_area
                .draw(&PathElement::new(
                    pts,
                    ShapeStyle::from(&colour).stroke_width(2),
                ))
                .map_err(err)?;
        }
        Ok(())
    };
    if has.0 {
        swatch(x, true, RGBColor(70, 70, 70))?;
        legend_area
            .draw(&Text::new(
                "trim not converged",
                (x + 34, y),
                legend_style.clone(),
            ))
            .map_err(err)?;
        x += 200;
    }
    if has.1 {
        swatch(x, false, RGBColor(150, 40, 40))?;
        legend_area
            .draw(&Text::new(
                "unflyable (|θ_b| ≥ 90°)",
                (x + 34, y),
                legend_style.clone(),
            ))
            .map_err(err)?;
    }
    legend_area
        .draw(&Text::new(
            "COT = mean of max(P_tot, 0) / (m g U), P_tot of both wings; contours interpolated between the flyable grid points",
            (20, 80),
            (FONT, 14).into_font().color(&BLACK.mix(0.7)),
        ))
        .map_err(err)?;

    // Colour bar: one equal-height band per contour level, ticked with the level values.
    if !cots.is_empty() {
        let ticks: Vec<f64> = (0..=bands).map(|k| k as f64).collect();
        let mut cb = ChartBuilder::on(&side)
            .margin_top(60)
            .margin_bottom(170)
            .margin_left(10)
            .margin_right(10)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..1.0, TickedAxis::new(0.0, bands as f64, &ticks))
            .map_err(err)?;
        let level_text = |k: &f64| format!("{:.3}", lv[(k.round() as usize).min(bands)]);
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc("COT (levels: deciles of the flyable cases)")
            .y_label_formatter(&level_text)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .draw()
            .map_err(err)?;
        for k in 0..bands {
            cb.draw_series(std::iter::once(Rectangle::new(
                [(0.0, k as f64), (1.0, (k + 1) as f64)],
                colour_of_band(k).filled(),
            )))
            .map_err(err)?;
        }
    }
    Ok(())
}
