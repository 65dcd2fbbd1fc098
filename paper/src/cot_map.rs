//! The COT map at one speed (the paper's Fig. 8): filled contours of COT over (ξ, Σ) that
//! never interpolate across a trim-branch jump, PNG and SVG.

use std::path::Path;

use batwing_model::sweep::SweepGrid;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::plots::{err, Result, FONT};
use crate::study::{CaseStatus, Study};

/// Hatching of the cells whose trim did not converge.
const NOT_CONVERGED_HATCH: RGBColor = RGBColor(70, 70, 70);
/// Hatching of the cells whose orbit is unflyable.
const UNFLYABLE_HATCH: RGBColor = RGBColor(150, 40, 40);
/// Background of a hatched cell.
const HATCH_BACKGROUND: RGBColor = RGBColor(235, 235, 235);
/// Ring of the best case.
const BEST_RING: RGBColor = RGBColor(200, 0, 0);

/// What the map draws at one grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    /// A flyable trim: its COT, the map's branch (0 = A, 1 = B, …; [`branch_ids`]) and
    /// the trim's (Θ_p degrees, f Hz).
    Cot {
        cot: f64,
        branch: usize,
        trim: (f64, f64),
    },
    /// A trim whose body pitch passes the flyable limit.
    Unflyable,
    /// No periodic orbit (the trim did not converge).
    NotConverged,
}

/// Two trims lie on one branch when their pitch phases differ by less than this, degrees…
const SAME_BRANCH_PHASE_DEG: f64 = 30.0;
/// …and their frequencies by less than this fraction.
const SAME_BRANCH_FREQUENCY: f64 = 0.15;

/// True when two trims (Θ_p degrees, f Hz) lie on one branch: Θ_p within
/// [`SAME_BRANCH_PHASE_DEG`] and f within [`SAME_BRANCH_FREQUENCY`].
pub(crate) fn same_branch(a: (f64, f64), b: (f64, f64)) -> bool {
    let d = (b.0 - a.0 + 540.0).rem_euclid(360.0) - 180.0;
    d.abs() < SAME_BRANCH_PHASE_DEG && (b.1 - a.1).abs() < SAME_BRANCH_FREQUENCY * a.1
}

/// A flyable trim of a map: its grid position (i, j) and (Θ_p degrees, f Hz).
type GridTrim = ((usize, usize), (f64, f64));

/// Branch ids of trims: grid neighbours (one step in ξ or Σ) that are [`same_branch`]
/// share an id, and so does every chain of them; ids count up in the order of the first
/// member.
fn branch_ids(trims: &[GridTrim]) -> Vec<usize> {
    let same = |a: &GridTrim, b: &GridTrim| {
        a.0 .0.abs_diff(b.0 .0) + a.0 .1.abs_diff(b.0 .1) == 1 && same_branch(a.1, b.1)
    };
    chained_ids(trims.len(), |k, m| same(&trims[k], &trims[m]))
}

/// Ids of `n` items where `linked(k, m)` items share an id, and so does every chain of
/// them; ids count up in the order of the first member.
pub(crate) fn chained_ids(n: usize, linked: impl Fn(usize, usize) -> bool) -> Vec<usize> {
    let mut id: Vec<Option<usize>> = vec![None; n];
    let mut next = 0;
    for start in 0..n {
        if id[start].is_some() {
            continue;
        }
        id[start] = Some(next);
        let mut stack = vec![start];
        while let Some(k) = stack.pop() {
            for (m, slot) in id.iter_mut().enumerate() {
                if slot.is_none() && linked(k, m) {
                    *slot = Some(next);
                    stack.push(m);
                }
            }
        }
        next += 1;
    }
    id.into_iter().map(|i| i.unwrap_or(0)).collect()
}

/// The letter of branch `k`: A, B, …, Z, then A1, B1, ….
pub(crate) fn branch_letter(k: usize) -> String {
    let c = char::from(b'A' + (k % 26) as u8);
    if k < 26 {
        c.to_string()
    } else {
        format!("{c}{}", k / 26)
    }
}

/// A COT map at one speed (the paper's Fig. 8): filled contours of COT over (ξ, Σ)
/// interpolated between flyable grid points of one trim branch only (points alone where
/// there are too few to contour), each grid point marked with its branch letter and
/// value, ticks at the grid values, a linear colour scale over the flyable cases, cells
/// rejected for body pitch and cells without an orbit hatched apart and named in the
/// legend, the best case ringed. Writes `path` (PNG) and the same map as SVG beside it.
pub fn cot_map(path: &Path, speed: f64, grid: &SweepGrid, study: &Study<'_>) -> Result<()> {
    let xs = grid.twists.clone();
    let ys: Vec<f64> = grid.folds.iter().map(|f| f.to_degrees()).collect();
    // The flyable trims as (i, j, COT, Θp, f), then their branches.
    let mut flyable = Vec::new();
    let mut cells = vec![vec![Cell::NotConverged; ys.len()]; xs.len()];
    for (i, &xi) in xs.iter().enumerate() {
        for (j, &s) in ys.iter().enumerate() {
            if let Some(c) = study.case(speed, xi, s) {
                match (c.status, c.cot()) {
                    (CaseStatus::Flyable, Some(v)) => {
                        flyable.push((i, j, v, c.pitch_phase_deg(), c.frequency()));
                    }
                    (CaseStatus::Unflyable { .. }, _) => cells[i][j] = Cell::Unflyable,
                    _ => {}
                }
            }
        }
    }
    let ids = branch_ids(
        &flyable
            .iter()
            .map(|t| ((t.0, t.1), (t.3, t.4)))
            .collect::<Vec<_>>(),
    );
    for ((i, j, cot, phase, f), branch) in flyable.into_iter().zip(ids) {
        cells[i][j] = Cell::Cot {
            cot,
            branch,
            trim: (phase, f),
        };
    }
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
                Cell::Cot { cot, .. } => Some(*cot),
                _ => None,
            })
            .collect()
    }

    /// True when there are enough flyable points to contour: two grid values on each
    /// axis and four flyable points; otherwise the map shows the points alone.
    fn contourable(&self) -> bool {
        self.xs.len() >= 2 && self.ys.len() >= 2 && self.cots().len() >= 4
    }

    /// Bilinear interpolation of COT at (x, y) between the flyable corners of its cell
    /// that lie on one branch with the nearest flyable corner ([`same_branch`], pairwise;
    /// weights of the other corners dropped and the rest renormalised): never across a
    /// branch jump.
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
        let corners = [
            (i0, j0, (1.0 - tx) * (1.0 - ty), tx * tx + ty * ty),
            (i1, j0, tx * (1.0 - ty), (1.0 - tx).powi(2) + ty * ty),
            (i0, j1, (1.0 - tx) * ty, tx * tx + (1.0 - ty).powi(2)),
            (i1, j1, tx * ty, (1.0 - tx).powi(2) + (1.0 - ty).powi(2)),
        ];
        // The nearest flyable corner (in cell-normalised distance) sets the branch.
        let anchor = corners
            .iter()
            .filter_map(|&(i, j, _, d)| match self.cells[i][j] {
                Cell::Cot { trim, .. } => Some((trim, d)),
                _ => None,
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(b, _)| b)?;
        let mut sum = 0.0;
        let mut wsum = 0.0;
        for (i, j, w, _) in corners {
            if let Cell::Cot { cot, trim, .. } = self.cells[i][j] {
                if same_branch(anchor, trim) {
                    sum += w * cot;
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

/// The band (0-based) of the levels `lv` that holds `v`.
fn band_of(lv: &[f64], v: f64) -> usize {
    let nb = lv.len() - 1;
    lv[1..nb]
        .iter()
        .take_while(|&&l| v >= l)
        .count()
        .min(nb - 1)
}

/// The plotted extent of a map: the grid's ends (widened where the grid has one value).
#[derive(Debug, Clone, Copy)]
struct Extent {
    x_lo: f64,
    x_hi: f64,
    y_lo: f64,
    y_hi: f64,
}

impl Extent {
    fn of(map: &MapData) -> Self {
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
        Self {
            x_lo,
            x_hi,
            y_lo,
            y_hi,
        }
    }
}

/// The map's chart: axes ticked at the grid values.
type MapChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<TickedAxis, TickedAxis>>;

/// The contour levels of the flyable COTs: ten equal steps from the lowest to the highest
/// (a linear colour scale; [0, 1] without any).
fn contour_levels(cots: &[f64]) -> Vec<f64> {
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
    if cots.is_empty() {
        vec![lo, hi]
    } else {
        (0..=10).map(|k| lo + (hi - lo) * k as f64 / 10.0).collect()
    }
}

/// The colour of band `k` of `bands`.
fn band_colour(k: usize, bands: usize) -> RGBColor {
    ViridisRGB::get_color_normalized(((k as f64 + 0.5) / bands as f64) as f32, 0.0, 1.0)
}

fn draw_map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, map: &MapData) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let cots = map.cots();
    let lv = contour_levels(&cots);
    let ext = Extent::of(map);
    let (main, side) = root.split_horizontally(800);
    let (plot_area, legend_area) = main.split_vertically(640);
    let mut chart = map_chart(&plot_area, map, &ext, cots.len())?;
    if map.contourable() {
        fill_contours(&mut chart, map, &ext, &lv)?;
    }
    let has = hatch_cells(&mut chart, map, &ext)?;
    let best = label_points(root, &mut chart, map)?;
    map_legend(&legend_area, best.is_some(), has, map.contourable())?;
    if !cots.is_empty() {
        colour_bar(&side, &lv)?;
    }
    Ok(())
}

/// The chart of the map with its caption and axes.
fn map_chart<'a, DB: DrawingBackend>(
    plot_area: &'a DrawingArea<DB, Shift>,
    map: &MapData,
    ext: &Extent,
    flyable: usize,
) -> Result<MapChart<'a, DB>>
where
    DB::ErrorType: 'static,
{
    let (xs, ys) = (&map.xs, &map.ys);
    let (px, py) = (0.07 * (ext.x_hi - ext.x_lo), 0.07 * (ext.y_hi - ext.y_lo));
    let status = if flyable == 0 {
        "no flyable case".to_string()
    } else {
        format!("{} of {} cases flyable", flyable, xs.len() * ys.len())
    };
    let mut chart = ChartBuilder::on(plot_area)
        .caption(
            format!("COT at {} m/s over twist and fold ({status})", map.speed),
            (FONT, 24),
        )
        .margin(12)
        .margin_right(20)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(
            TickedAxis::new(ext.x_lo - px, ext.x_hi + px, xs),
            TickedAxis::new(ext.y_lo - py, ext.y_hi + py, ys),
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
    Ok(chart)
}

/// Filled contours: a fine raster of bands, runs of equal band merged into one rectangle.
fn fill_contours<DB: DrawingBackend>(
    chart: &mut MapChart<'_, DB>,
    map: &MapData,
    ext: &Extent,
    lv: &[f64],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let bands = lv.len() - 1;
    let Extent {
        x_lo,
        x_hi,
        y_lo,
        y_hi,
    } = *ext;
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
                    band_colour(k, bands).filled(),
                ));
            }
        };
        for i in 0..nx {
            let x = x_lo + (i as f64 + 0.5) * dx;
            let band = map.value_at(x, y).map(|v| band_of(lv, v));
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
    Ok(())
}

/// The hatching lines of cell (i, j) of kind `kind`: rising for not converged, falling
/// for unflyable, spaced evenly in coordinates normalised to the whole grid.
fn hatch(
    map: &MapData,
    ext: &Extent,
    i: usize,
    j: usize,
    kind: Cell,
) -> Vec<PathElement<(f64, f64)>> {
    let Extent {
        x_lo,
        x_hi,
        y_lo,
        y_hi,
    } = *ext;
    let (x0, x1) = cell_span(&map.xs, i, 0.5);
    let (y0, y1) = cell_span(&map.ys, j, 7.5);
    // Lines in coordinates normalised to the whole grid, so spacing is the same everywhere.
    let (u0, u1) = ((x0 - x_lo) / (x_hi - x_lo), (x1 - x_lo) / (x_hi - x_lo));
    let (v0, v1) = ((y0 - y_lo) / (y_hi - y_lo), (y1 - y_lo) / (y_hi - y_lo));
    let step = 0.025;
    let colour = match kind {
        Cell::Unflyable => UNFLYABLE_HATCH,
        _ => NOT_CONVERGED_HATCH,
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
}

/// Hatches the cells without a flyable orbit; returns (any not converged, any unflyable).
fn hatch_cells<DB: DrawingBackend>(
    chart: &mut MapChart<'_, DB>,
    map: &MapData,
    ext: &Extent,
) -> Result<(bool, bool)>
where
    DB::ErrorType: 'static,
{
    let mut has = (false, false);
    for (i, col) in map.cells.iter().enumerate() {
        for (j, &cell) in col.iter().enumerate() {
            if matches!(cell, Cell::Cot { .. }) {
                continue;
            }
            let (x0, x1) = cell_span(&map.xs, i, 0.5);
            let (y0, y1) = cell_span(&map.ys, j, 7.5);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    HATCH_BACKGROUND.filled(),
                )))
                .map_err(err)?;
            chart
                .draw_series(hatch(map, ext, i, j, cell))
                .map_err(err)?;
            if cell == Cell::Unflyable {
                has.1 = true;
            } else {
                has.0 = true;
            }
        }
    }
    Ok(has)
}

/// The lowest-COT grid point (i, j, COT), if any is flyable.
fn best_cell(map: &MapData) -> Option<(usize, usize, f64)> {
    map.cells
        .iter()
        .enumerate()
        .flat_map(|(i, col)| col.iter().enumerate().map(move |(j, c)| (i, j, *c)))
        .filter_map(|(i, j, c)| match c {
            Cell::Cot { cot, .. } => Some((i, j, cot)),
            _ => None,
        })
        .min_by(|a, b| a.2.total_cmp(&b.2))
}

/// Grid points with their values in a box beside them; the best case ringed. Returns
/// the best case.
fn label_points<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut MapChart<'_, DB>,
    map: &MapData,
) -> Result<Option<(usize, usize, f64)>>
where
    DB::ErrorType: 'static,
{
    let (xs, ys) = (&map.xs, &map.ys);
    let best = best_cell(map);
    let label_style = (FONT, 15).into_font().color(&BLACK);
    for (i, col) in map.cells.iter().enumerate() {
        for (j, &cell) in col.iter().enumerate() {
            let at = (xs[i], ys[j]);
            let is_best = best.is_some_and(|b| b.0 == i && b.1 == j);
            let text = match cell {
                Cell::Cot { cot, branch, .. } if is_best => {
                    format!("{} best {cot:.3}", branch_letter(branch))
                }
                Cell::Cot { cot, branch, .. } => {
                    format!("{} {cot:.3}", branch_letter(branch))
                }
                Cell::Unflyable => "rejected: body pitch".into(),
                Cell::NotConverged => "no orbit".into(),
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
                        ShapeStyle::from(&BEST_RING).stroke_width(3),
                    )))
                    .map_err(err)?;
            }
        }
    }
    Ok(best)
}

/// A hatched legend swatch at `x`, `y`: rising or falling lines of `colour`.
fn swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x: i32,
    y: i32,
    rising: bool,
    colour: RGBColor,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    area.draw(&Rectangle::new(
        [(x, y - 2), (x + 26, y + 18)],
        HATCH_BACKGROUND.filled(),
    ))
    .map_err(err)?;
    for k in 0..4 {
        let a = x + 7 * k;
        let pts = if rising {
            vec![(a, y + 18), (a + 6, y - 2)]
        } else {
            vec![(a, y - 2), (a + 6, y + 18)]
        };
        area.draw(&PathElement::new(
            pts,
            ShapeStyle::from(&colour).stroke_width(2),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// The legend below the map, outside the data: grid point, best case, the hatchings
/// present (`has` = (not converged, unflyable)) and how COT is computed.
fn map_legend<DB: DrawingBackend>(
    legend_area: &DrawingArea<DB, Shift>,
    has_best: bool,
    has: (bool, bool),
    contoured: bool,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let legend_style = (FONT, 16).into_font().color(&BLACK);
    let mut x = 20;
    let y = 40;
    legend_area
        .draw(&Circle::new((x + 8, y + 8), 4, BLACK.filled()))
        .map_err(err)?;
    legend_area
        .draw(&Text::new(
            "grid point (branch letter, COT)",
            (x + 22, y),
            legend_style.clone(),
        ))
        .map_err(err)?;
    x += 265;
    if has_best {
        legend_area
            .draw(&Circle::new(
                (x + 8, y + 8),
                9,
                ShapeStyle::from(&BEST_RING).stroke_width(3),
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
    if has.0 {
        swatch(legend_area, x, y, true, NOT_CONVERGED_HATCH)?;
        legend_area
            .draw(&Text::new(
                "no orbit (trim not converged)",
                (x + 34, y),
                legend_style.clone(),
            ))
            .map_err(err)?;
        x += 265;
    }
    if has.1 {
        swatch(legend_area, x, y, false, UNFLYABLE_HATCH)?;
        legend_area
            .draw(&Text::new(
                "rejected: body pitch",
                (x + 34, y),
                legend_style.clone(),
            ))
            .map_err(err)?;
    }
    legend_area
        .draw(&Text::new(
            if contoured {
                "COT = mean of max(P_tot, 0) / (m g U), both wings; filled only within one branch (letters: Θp within 30°, f within 15 %)"
            } else {
                "COT = mean of max(P_tot, 0) / (m g U), P_tot of both wings; too few flyable points to contour: points only (letters: branches)"
            },
            (20, 80),
            (FONT, 14).into_font().color(&BLACK.mix(0.7)),
        ))
        .map_err(err)?;
    Ok(())
}

/// Colour bar: one equal-height band per contour level of `lv`, ticked with the level values.
fn colour_bar<DB: DrawingBackend>(side: &DrawingArea<DB, Shift>, lv: &[f64]) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let bands = lv.len() - 1;
    let ticks: Vec<f64> = (0..=bands).map(|k| k as f64).collect();
    let mut cb = ChartBuilder::on(side)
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
        .y_desc("COT (linear, ten equal steps)")
        .y_label_formatter(&level_text)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(err)?;
    for k in 0..bands {
        cb.draw_series(std::iter::once(Rectangle::new(
            [(0.0, k as f64), (1.0, (k + 1) as f64)],
            band_colour(k, bands).filled(),
        )))
        .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3 × 3 grid whose ξ = 3 column lies on another branch (COT 2) than the rest (COT 1,
    /// rising slightly with Σ on branch A).
    fn jump() -> MapData {
        let a = |cot| Cell::Cot {
            cot,
            branch: 0,
            trim: (5.0, 9.0),
        };
        let b = Cell::Cot {
            cot: 2.0,
            branch: 1,
            trim: (95.0, 9.0),
        };
        MapData {
            speed: 8.0,
            xs: vec![1.0, 2.0, 3.0],
            ys: vec![0.0, 45.0, 90.0],
            cells: vec![
                vec![a(1.0), a(1.1), a(1.2)],
                vec![a(1.0), a(1.1), a(1.2)],
                vec![b, b, b],
            ],
        }
    }

    #[test]
    fn the_map_never_interpolates_across_a_branch_jump() {
        let map = jump();
        // Across the jump (ξ between 2 and 3) every value is one branch's own.
        for k in 0..=40 {
            let x = 2.0 + k as f64 / 40.0;
            for y in [0.0, 10.0, 30.0, 45.0, 70.0, 90.0] {
                let v = map.value_at(x, y).unwrap();
                let on_a = (1.0 - 1e-12..=1.2 + 1e-12).contains(&v);
                let on_b = (v - 2.0).abs() < 1e-12;
                assert!(on_a || on_b, "({x}, {y}): {v} mixes the branches");
                // The nearer column's branch.
                if x < 2.45 {
                    assert!(on_a, "({x}, {y}): {v}");
                } else if x > 2.55 {
                    assert!(on_b, "({x}, {y}): {v}");
                }
            }
        }
        // Within a branch it still interpolates.
        let v = map.value_at(1.5, 22.5).unwrap();
        assert!((v - 1.05).abs() < 1e-12, "{v}");
    }

    #[test]
    fn branches_chain_by_phase_and_frequency() {
        // Grid neighbours with Θp within 30° and f within 15 %: one branch; a 90° phase
        // jump or a 50 % f jump starts another; a chain of small steps stays on one; points
        // that are not neighbours do not join.
        let ids = branch_ids(&[
            ((0, 0), (0.0, 9.0)),
            ((1, 0), (20.0, 9.5)),
            ((2, 0), (110.0, 9.0)),
            ((1, 1), (40.0, 9.8)),
            ((0, 1), (0.0, 14.0)),
            ((2, 2), (40.0, 9.8)),
        ]);
        assert_eq!(ids, vec![0, 0, 1, 0, 2, 3]);
        assert_eq!(
            branch_ids(&[((0, 0), (175.0, 9.0)), ((0, 1), (-175.0, 9.0))]),
            vec![0, 0]
        );
        assert!(!same_branch((6.0, 9.1), (56.0, 9.4)));
        assert_eq!(branch_letter(0), "A");
        assert_eq!(branch_letter(27), "B1");
    }

    #[test]
    fn the_colour_scale_is_linear_and_few_points_are_not_contoured() {
        let lv = contour_levels(&[0.774, 1.0, 1.278, 1.5]);
        assert_eq!(lv.len(), 11);
        let step = lv[1] - lv[0];
        for w in lv.windows(2) {
            assert!((w[1] - w[0] - step).abs() < 1e-12, "{lv:?}");
        }
        assert!((lv[0] - 0.774).abs() < 1e-12 && (lv[10] - 1.5).abs() < 1e-12);
        assert!(jump().contourable());
        let mut sparse = jump();
        for col in &mut sparse.cells {
            col[1] = Cell::Unflyable;
            col[2] = Cell::NotConverged;
        }
        assert!(!sparse.contourable(), "three flyable points");
    }
}
