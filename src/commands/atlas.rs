//! `batwing atlas`: every periodic-orbit branch of one case, its minima and the trim's choice,
//! as atlas.csv, atlas.json and atlas.png.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{anyhow, Context, Result};
use batwing_model::atlas::{atlas, Atlas};
use batwing_model::trim::{choose, TrimResult};
use batwing_model::WingBody;
use clap::Args;
use plotters::prelude::*;
use serde::Serialize;

use crate::commands::trim::SearchArgs;
use crate::common::{prepare_out_dir, CaseArgs, ModelArgs, NoOrbit};

/// Arguments of `batwing atlas`.
#[derive(Debug, Args)]
pub struct AtlasArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Output folder for atlas.csv, atlas.json and atlas.png.
    #[arg(long, default_value = "out/atlas")]
    out: PathBuf,
    #[command(flatten)]
    search: SearchArgs,
    #[command(flatten)]
    model: ModelArgs,
}

/// One traced point as a CSV row (degrees at the edge).
#[derive(Debug, Serialize)]
struct PointRow {
    branch: usize,
    pitch_phase_deg: f64,
    frequency_hz: f64,
    pitch_offset_deg: f64,
    body_pitch_min_deg: f64,
    body_pitch_mean_deg: f64,
    body_pitch_max_deg: f64,
    cot: f64,
    flyable: bool,
}

/// atlas.json: the atlas (SI units) and the trim chosen from it.
#[derive(Debug, Serialize)]
struct AtlasFile<'a> {
    atlas: &'a Atlas,
    trim: &'a TrimResult,
}

fn plot_err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("plot: {e}")
}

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
/// triangles (hollow when unflyable), the chosen trim circled.
fn plot(path: &Path, atlas: &Atlas, trim: &TrimResult) -> Result<()> {
    let fs: Vec<f64> = atlas
        .branches
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.frequency_hz))
        .collect();
    let f_hi = fs.iter().cloned().fold(1.0, f64::max) * 1.05;
    let f_lo = fs.iter().cloned().fold(f_hi, f64::min) * 0.95;
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let c = &atlas.case;
    let title = match &trim.orbit {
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
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(-180f64..180f64, f_lo..f_hi)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("pitch phase Θp (deg)")
        .y_desc("flapping frequency f (Hz)")
        .draw()
        .map_err(plot_err)?;
    let grey = RGBColor(170, 170, 170);
    for b in &atlas.branches {
        let colour = BRANCH_COLOURS[b.id % BRANCH_COLOURS.len()];
        for w in b.points.windows(2) {
            let (p, q) = (&w[0], &w[1]);
            let (x0, x1) = (p.pitch_phase.to_degrees(), q.pitch_phase.to_degrees());
            // No line across the ±180° seam or between pieces traced apart.
            if (x1 - x0).abs() > 40.0 || (q.frequency_hz - p.frequency_hz).abs() > 3.0 {
                continue;
            }
            let seg = vec![(x0, p.frequency_hz), (x1, q.frequency_hz)];
            if p.flyable && q.flyable {
                chart
                    .draw_series(LineSeries::new(seg, colour.stroke_width(2)))
                    .map_err(plot_err)?;
            } else {
                chart
                    .draw_series(DashedLineSeries::new(seg, 4, 4, grey.stroke_width(2)))
                    .map_err(plot_err)?;
            }
        }
        let label = format!(
            "branch {} ({}, {} seeds)",
            b.id,
            if b.closed() { "closed" } else { "open" },
            b.seeds
        );
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(plot_err)?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    for m in &atlas.minima {
        let colour = BRANCH_COLOURS[m.branch % BRANCH_COLOURS.len()];
        let at = (
            m.orbit.command.pitch_phase.to_degrees(),
            m.orbit.command.frequency_hz,
        );
        let style = if m.flyable {
            colour.filled()
        } else {
            grey.stroke_width(2)
        };
        chart
            .draw_series(std::iter::once(TriangleMarker::new(at, 8, style)))
            .map_err(plot_err)?;
    }
    if let Some(o) = &trim.orbit {
        let at = (o.command.pitch_phase.to_degrees(), o.command.frequency_hz);
        chart
            .draw_series(std::iter::once(Circle::new(at, 14, BLACK.stroke_width(3))))
            .map_err(plot_err)?
            .label("trim: lowest flyable minimum")
            .legend(|(x, y)| Circle::new((x + 10, y), 6, BLACK.stroke_width(2)));
    }
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(plot_err)?
        .label("unflyable (|body pitch| beyond the limit)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(plot_err)?;
    root.present().map_err(plot_err)?;
    Ok(())
}

/// Writes atlas.csv, atlas.json and atlas.png of `atlas` and its trim into `out`.
pub fn write_atlas(out: &Path, atlas: &Atlas, trim: &TrimResult) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let csv_path = out.join("atlas.csv");
    let mut w = csv::Writer::from_path(&csv_path)
        .with_context(|| format!("cannot write {}", csv_path.display()))?;
    for b in &atlas.branches {
        for p in &b.points {
            w.serialize(PointRow {
                branch: b.id,
                pitch_phase_deg: p.pitch_phase.to_degrees(),
                frequency_hz: p.frequency_hz,
                pitch_offset_deg: p.pitch_offset.to_degrees(),
                body_pitch_min_deg: p.profile.body_pitch_min.to_degrees(),
                body_pitch_mean_deg: p.profile.body_pitch_mean.to_degrees(),
                body_pitch_max_deg: p.profile.body_pitch_max.to_degrees(),
                cot: p.profile.cost_of_transport,
                flyable: p.flyable,
            })?;
        }
    }
    w.flush()?;
    let json_path = out.join("atlas.json");
    let json = serde_json::to_string_pretty(&AtlasFile { atlas, trim })?;
    std::fs::write(&json_path, json)
        .with_context(|| format!("cannot write {}", json_path.display()))?;
    plot(&out.join("atlas.png"), atlas, trim)
}

impl AtlasArgs {
    /// Builds the atlas, writes its files and prints a summary; a [`NoOrbit`] error (exit 3)
    /// when no minimum is flyable.
    pub fn run(self) -> Result<ExitCode> {
        let case = self.case.case()?;
        prepare_out_dir(&self.out)?;
        let params = self.search.params(self.model.params()?)?;
        let opts = self.search.options()?;
        let model = WingBody::new(params);
        let a = atlas(&model, &case, &opts, &[])?;
        let trim = choose(&a);
        write_atlas(&self.out, &a, &trim)?;
        println!(
            "{} seeds ({} converged), {} branches, {} minima, {:.0} wingbeats; wrote {}",
            a.seeds,
            a.seeds_converged,
            a.branches.len(),
            a.minima.len(),
            a.wingbeats.total(),
            self.out.display()
        );
        for b in &a.branches {
            println!(
                "  branch {}: {} points, {} seeds, ends: {}{}",
                b.id,
                b.points.len(),
                b.seeds,
                b.forward_end.describe(),
                b.backward_end
                    .map(|e| format!(" / {}", e.describe()))
                    .unwrap_or_default()
            );
        }
        for m in &a.minima {
            let chosen = trim
                .orbit
                .as_ref()
                .is_some_and(|o| o.command.frequency_hz == m.orbit.command.frequency_hz);
            println!(
                "  minimum on branch {}: f {:.6} Hz, Θp {:.2}°, Θo {:.2}°, |body pitch| ≤ {:.1}°, {}{}",
                m.branch,
                m.orbit.command.frequency_hz,
                m.orbit.command.pitch_phase.to_degrees(),
                m.orbit.command.pitch_offset.to_degrees(),
                m.profile.max_abs_body_pitch().to_degrees(),
                if m.flyable { "flyable" } else { "unflyable" },
                if chosen { "  <- trim" } else { "" }
            );
        }
        if trim.converged {
            Ok(ExitCode::SUCCESS)
        } else {
            Err(NoOrbit(format!(
                "no flyable periodic orbit: {}",
                trim.stop_reason.describe()
            ))
            .into())
        }
    }
}
