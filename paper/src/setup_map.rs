//! The figures of the set-up study: the set-up map (one panel per armwing mass over the
//! shoulder offsets Δx, Δz: the flat wing's COT at 5 m/s on a linear colour scale, its
//! branch letter, body pitch and the number of "yes" verdicts in each cell) and the verdict
//! matrix (every finding's verdict for every set-up).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::cot_map::{branch_letter, chained_ids, same_branch};
use crate::findings::Verdict;
use crate::plots::{err, Result, FONT};
use crate::setups::{SetupGrid, SetupResult};

/// Background of a cell without a flyable flat wing.
const NO_TRIM: RGBColor = RGBColor(225, 225, 225);
/// Ring of the set-up that reproduces the most findings.
const BEST_RING: RGBColor = RGBColor(200, 0, 0);

/// Position (i along Δx, j along Δz, k along m_w) of each result in `grid`.
fn positions(grid: &SetupGrid, results: &[SetupResult]) -> Vec<(usize, usize, usize)> {
    let at = |v: &[f64], x: f64| v.iter().position(|a| (a - x).abs() < 1e-12).unwrap_or(0);
    results
        .iter()
        .map(|r| {
            (
                at(&grid.dx, r.dx),
                at(&grid.dz, r.dz),
                at(&grid.wing_mass, r.wing_mass),
            )
        })
        .collect()
}

/// Branch letter of each set-up's flat wing at 5 m/s (None without a flyable one):
/// neighbouring set-ups (one step in Δx, Δz or m_w) whose trims are on one branch (Θ_p
/// within 30°, f within 15 %) share a letter, and so does every chain of them.
pub fn flat5_branches(grid: &SetupGrid, results: &[SetupResult]) -> Vec<Option<String>> {
    let pos = positions(grid, results);
    let fly: Vec<usize> = (0..results.len())
        .filter(|&k| results[k].flat5.is_some())
        .collect();
    let trim = |k: usize| {
        let t = results[fly[k]].flat5.expect("filtered on flat5");
        (t.pitch_phase_deg, t.frequency_hz)
    };
    let ids = chained_ids(fly.len(), |a, b| {
        let (p, q) = (pos[fly[a]], pos[fly[b]]);
        p.0.abs_diff(q.0) + p.1.abs_diff(q.1) + p.2.abs_diff(q.2) == 1
            && same_branch(trim(a), trim(b))
    });
    let mut out = vec![None; results.len()];
    for (k, id) in fly.into_iter().zip(ids) {
        out[k] = Some(branch_letter(id));
    }
    out
}

/// The set-up map: one panel per armwing mass, cells at the shoulder offsets (each set-up
/// its own cell, nothing interpolated), coloured by the flat wing's COT at 5 m/s on one
/// linear scale over all panels, with its branch letter and COT, its largest body pitch
/// and the set-up's "yes" count; the set-up that reproduces the most findings ringed.
/// Writes `path` (PNG).
pub fn setup_map(
    path: &Path,
    grid: &SetupGrid,
    results: &[SetupResult],
    best: Option<&SetupResult>,
) -> Result<()> {
    let panels = grid.wing_mass.len().max(1);
    let width = (420 * panels as u32 + 40).max(1000);
    let root = BitMapBackend::new(path, (width, 580)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (title, body) = root.split_vertically(50);
    title
        .titled(
            "Flat wing at 5 m/s over the shoulder offset and the armwing mass",
            (FONT, 22),
        )
        .map_err(err)?;
    let (body, footer) = body.split_vertically(450);
    let cots: Vec<f64> = results
        .iter()
        .filter_map(|r| r.flat5.map(|t| t.cot))
        .collect();
    let lo = cots.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = cots.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let colour = |v: f64| {
        let u = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
        ViridisRGB::get_color_normalized(u as f32, 0.0, 1.0)
    };
    let letters = flat5_branches(grid, results);
    let areas = body.split_evenly((1, panels));
    for (k, area) in areas.iter().enumerate() {
        let m = grid.wing_mass[k];
        let cells: Vec<(&SetupResult, Option<&String>)> = results
            .iter()
            .zip(&letters)
            .filter(|(r, _)| (r.wing_mass - m).abs() < 1e-12)
            .map(|(r, l)| (r, l.as_ref()))
            .collect();
        panel(area, grid, m, &cells, &colour, best)?;
    }
    for (n, line) in [
        "Each cell one set-up (nothing interpolated): the flat wing's branch letter and COT, its largest |θb|, and how many findings are graded yes.".to_string(),
        format!("Colour: the flat wing's COT at 5 m/s, linear from {lo:.3} to {hi:.3}. Grey: no flyable flat wing. Red ring: the set-up that reproduces the most findings."),
    ]
    .into_iter()
    .enumerate()
    {
        footer
            .draw(&Text::new(line, (20, 12 + 24 * n as i32), (FONT, 15)))
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// One panel of [`setup_map`]: the set-ups of armwing mass `m` (kg).
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    grid: &SetupGrid,
    m: f64,
    cells: &[(&SetupResult, Option<&String>)],
    colour: &dyn Fn(f64) -> RGBColor,
    best: Option<&SetupResult>,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let cm = |v: &[f64]| v.iter().map(|x| 100.0 * x).collect::<Vec<f64>>();
    let (xs, zs) = (cm(&grid.dx), cm(&grid.dz));
    let half = |v: &[f64]| {
        if v.len() < 2 {
            0.5
        } else {
            0.5 * (v[1] - v[0]).abs()
        }
    };
    let (hx, hz) = (half(&xs), half(&zs));
    let span = |v: &[f64], h: f64| {
        let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        (lo - h)..(hi + h)
    };
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .margin_top(30)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(span(&xs, hx), span(&zs, hz))
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("shoulder Δx forward (cm)")
        .y_desc("shoulder Δz dorsal (cm)")
        .x_labels(xs.len().max(2))
        .y_labels(zs.len().max(2))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(err)?;
    area.draw(&Text::new(
        format!("armwing mass {:.1} g (both wings)", 1e3 * m),
        (70, 2),
        (FONT, 17),
    ))
    .map_err(err)?;
    for (r, letter) in cells {
        let (x, z) = (100.0 * r.dx, 100.0 * r.dz);
        let fill = r.flat5.map_or(NO_TRIM, |t| colour(t.cot));
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x - hx, z - hz), (x + hx, z + hz)],
                fill.filled(),
            )))
            .map_err(err)?;
        let is_best = best.is_some_and(|b| std::ptr::eq(b, *r));
        if is_best {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [
                        (x - 0.92 * hx, z - 0.92 * hz),
                        (x + 0.92 * hx, z + 0.92 * hz),
                    ],
                    ShapeStyle::from(&BEST_RING).stroke_width(4),
                )))
                .map_err(err)?;
        }
        let text_colour = match r.flat5 {
            Some(t) if colour(t.cot).1 < 140 => WHITE,
            _ => BLACK,
        };
        let lines = match (r.flat5, letter) {
            (Some(t), Some(l)) => vec![
                format!("{l} · {:.2}", t.cot),
                format!("|θb| ≤ {:.0}°", t.max_body_pitch_deg),
            ],
            _ => vec!["no flyable".into(), "flat wing".into()],
        };
        let mut lines = lines;
        lines.push(format!(
            "yes {}/{}",
            r.count(Verdict::Yes),
            r.findings.len()
        ));
        for (n, line) in lines.iter().enumerate() {
            let y = z + hz * (0.45 - 0.4 * n as f64);
            chart
                .draw_series(std::iter::once(Text::new(
                    line.clone(),
                    (x - 0.8 * hx, y),
                    (FONT, 15).into_font().color(&text_colour),
                )))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// The colour of a verdict in the matrix.
fn verdict_colour(v: Option<Verdict>) -> RGBColor {
    match v {
        Some(Verdict::Yes) => RGBColor(60, 160, 70),
        Some(Verdict::Partly) => RGBColor(170, 215, 120),
        Some(Verdict::DirectionOnly) => RGBColor(245, 215, 110),
        Some(Verdict::No) => RGBColor(215, 90, 80),
        None => RGBColor(210, 210, 210),
    }
}

/// The letter of a verdict in the matrix: Y, P, D, N or – (no verdict).
pub fn verdict_letter(v: Option<Verdict>) -> &'static str {
    match v {
        Some(Verdict::Yes) => "Y",
        Some(Verdict::Partly) => "P",
        Some(Verdict::DirectionOnly) => "D",
        Some(Verdict::No) => "N",
        None => "–",
    }
}

/// The verdict matrix: a row per set-up (Δx, Δz in cm, m_w in g), a column per finding
/// (F1…, numbered as in the report), each cell coloured and lettered by its verdict.
/// Writes `path` (PNG).
pub fn verdict_matrix(
    path: &Path,
    results: &[SetupResult],
    best: Option<&SetupResult>,
) -> Result<()> {
    let cols = results.first().map_or(0, |r| r.findings.len());
    let rows = results.len();
    let (cell_w, cell_h, left, top) = (46i32, 22i32, 190i32, 70i32);
    let w = (left + cell_w * cols as i32 + 20).max(600) as u32;
    let h = (top + cell_h * rows as i32 + 60) as u32;
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let text = |s: String, x: i32, y: i32, size: u32| Text::new(s, (x, y), (FONT, size));
    root.draw(&text(
        "Every finding's verdict over the set-ups (Y yes, P partly, D direction only, N no, – none)"
            .into(),
        10,
        8,
        17,
    ))
    .map_err(err)?;
    root.draw(&text("Δx cm, Δz cm, armwing g".into(), 10, top - 24, 14))
        .map_err(err)?;
    for c in 0..cols {
        root.draw(&text(
            format!("F{}", c + 1),
            left + cell_w * c as i32 + 10,
            top - 24,
            14,
        ))
        .map_err(err)?;
    }
    for (k, r) in results.iter().enumerate() {
        let y = top + cell_h * k as i32;
        let mark = if best.is_some_and(|b| std::ptr::eq(b, r)) {
            "▶ "
        } else {
            ""
        };
        root.draw(&text(
            format!(
                "{mark}{:+.1}, {:+.1}, {:.1}  (yes {})",
                100.0 * r.dx,
                100.0 * r.dz,
                1e3 * r.wing_mass,
                r.count(Verdict::Yes)
            ),
            10,
            y + 4,
            13,
        ))
        .map_err(err)?;
        for (c, f) in r.findings.iter().enumerate() {
            let x = left + cell_w * c as i32;
            root.draw(&Rectangle::new(
                [(x, y), (x + cell_w - 2, y + cell_h - 2)],
                verdict_colour(f.verdict).filled(),
            ))
            .map_err(err)?;
            root.draw(&text(verdict_letter(f.verdict).into(), x + 18, y + 3, 14))
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::findings::Finding;
    use crate::setups::{best_setup, SetupTrim};

    fn result(dx: f64, trim: Option<(f64, f64)>, verdicts: &[Option<Verdict>]) -> SetupResult {
        SetupResult {
            dx,
            dz: 0.0,
            wing_mass: 0.006,
            findings: verdicts
                .iter()
                .map(|v| Finding {
                    statement: String::new(),
                    verdict: *v,
                    evidence: String::new(),
                    why: String::new(),
                })
                .collect(),
            flat5: trim.map(|(phase, f)| SetupTrim {
                frequency_hz: f,
                pitch_phase_deg: phase,
                cot: 1.0,
                max_body_pitch_deg: 10.0,
            }),
            flat5_failure: String::new(),
            best5: None,
            flyable: 1,
            cases: 1,
            wall_s: 0.0,
        }
    }

    #[test]
    fn branch_letters_chain_neighbours_on_one_branch_only() {
        let grid = SetupGrid {
            dx: vec![-0.02, -0.01, 0.0, 0.01, 0.02],
            dz: vec![0.0],
            wing_mass: vec![0.006],
        };
        // Two on one branch, a jump in Θp, a gap without a trim, then the first branch again.
        let rs = vec![
            result(-0.02, Some((10.0, 9.0)), &[]),
            result(-0.01, Some((25.0, 9.8)), &[]),
            result(0.0, Some((80.0, 9.0)), &[]),
            result(0.01, None, &[]),
            result(0.02, Some((12.0, 9.1)), &[]),
        ];
        let l = flat5_branches(&grid, &rs);
        assert_eq!(
            l,
            vec![
                Some("A".into()),
                Some("A".into()),
                Some("B".into()),
                None,
                Some("C".into())
            ]
        );
    }

    #[test]
    fn the_chosen_setup_has_most_yes_then_partly_then_lies_nearest_the_base() {
        let (y, p, n) = (Some(Verdict::Yes), Some(Verdict::Partly), Some(Verdict::No));
        let rs = vec![
            result(-0.02, None, &[y, p, n]),
            result(-0.01, None, &[y, n, n]),
            result(0.01, None, &[y, p, n]),
            result(0.02, None, &[n, p, p]),
        ];
        let best = best_setup(&rs, 0.006).unwrap();
        assert_eq!(best.dx, 0.01, "ties go to the set-up nearest the base");
        let rs = vec![
            result(0.02, None, &[y, y, n]),
            result(0.0, None, &[y, p, p]),
        ];
        assert_eq!(best_setup(&rs, 0.006).unwrap().dx, 0.02, "yes counts first");
    }
}
