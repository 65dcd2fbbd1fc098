//! `batwing paper`: the paper's study. COT maps over ξ and Σ at each speed (Fig. 8),
//! the comparison figures at 5 m/s (Fig. 4–7), and `report.md`, which embeds them and
//! states each finding of the paper with a verdict, the numbers and why.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use batwing_model::cycle::CycleSample;
use batwing_model::findings::{self, Study, FLYABLE_BODY_PITCH_LIMIT};
use batwing_model::{Params, WingBody};
use clap::Args;

use crate::commands::cycle::{orbit_warning, write_cycle, write_cycle_csv};
use crate::commands::sweep::{grid, run_sweep_with, write_csv};
use crate::commands::trim::SearchArgs;
use crate::common::{prepare_out_dir, ModelArgs};
use crate::plots;
use batwing_model::trim::TrimMethod;

/// Arguments of `batwing paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Output folder for the maps, the figures and report.md.
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    /// Forward speeds, m/s ("start:stop:step" or a list). The figures of Fig. 4–7 need 5.
    #[arg(long, default_value = "2,5,8", allow_hyphen_values = true)]
    speeds: String,
    /// Twist ratios of the maps ("start:stop:step" or a list).
    #[arg(long, default_value = "1:3:0.5", allow_hyphen_values = true)]
    twist: String,
    /// Fold amplitudes of the maps in degrees ("start:stop:step" or a list).
    #[arg(long, default_value = "0:90:15", allow_hyphen_values = true)]
    fold: String,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    search: SearchArgs,
}

/// One comparison figure of the paper at 5 m/s: file, title and its cases (name, ξ, Σ°).
struct Figure {
    file: &'static str,
    paper: &'static str,
    title: &'static str,
    cases: Vec<(&'static str, f64, f64)>,
}

/// The case name with its ξ and Σ: "flat (ξ = 1, Σ = 0°)", or "ξ = 3, Σ = 45°" unnamed.
fn case_name(name: &str, xi: f64, fold: f64) -> String {
    if name.is_empty() {
        format!("ξ = {xi}, Σ = {fold:.0}°")
    } else {
        format!("{name} (ξ = {xi}, Σ = {fold:.0}°)")
    }
}

/// The curves a figure can draw and the warnings it must carry.
fn figure_cases<'s>(
    study: &'s Study<'_>,
    cases: &[(String, f64, f64)],
) -> (Vec<(String, &'s [CycleSample])>, Vec<String>) {
    let mut curves = Vec::new();
    let mut warnings = Vec::new();
    for (name, xi, fold) in cases {
        let label = case_name(name, *xi, *fold);
        match study.case(5.0, *xi, *fold) {
            None => warnings.push(format!("{label} is not in this grid; not drawn")),
            Some(c) => match c.samples.as_deref() {
                None => warnings.push(format!("{label}: {}; not drawn", c.failure())),
                Some(s) => {
                    if let Some(w) = orbit_warning(c.result, c.status, s) {
                        warnings.push(format!("{label}: {w}"));
                    }
                    curves.push((label, s));
                }
            },
        }
    }
    (curves, warnings)
}

impl PaperArgs {
    /// Runs the study and writes its outputs. Exit 0 once report.md is written: the cases
    /// without a flyable orbit are results of the study, listed in the report.
    pub fn run(self) -> Result<ExitCode> {
        let started = Instant::now();
        let params = self.search.params(self.model.params()?)?;
        let opts = self.search.options()?;
        let grid = grid(&self.speeds, &self.twist, &self.fold)?;
        prepare_out_dir(&self.out)?;
        let model = WingBody::new(params.clone());
        eprintln!("paper: trimming {} cases", grid.len());
        let results = run_sweep_with(&model, &grid, &opts)?;
        write_csv(&self.out.join("sweep.csv"), &results)?;
        let study = Study::new(&model, &results);

        let mut maps = Vec::new();
        for &u in &grid.speeds {
            let file = format!("cot_map_{u}ms.png");
            plots::cot_map(&self.out.join(&file), u, &grid, &study)?;
            maps.push((u, file));
        }

        let best5 = study.best(5.0).map(|b| (b.key().1, b.key().2));
        let mut figures = vec![
            Figure {
                file: "fig4_twist.png",
                paper: "Fig. 4",
                title: "Twist at 5 m/s: flat wing against ξ = 3",
                cases: vec![("flat", 1.0, 0.0), ("twist", 3.0, 0.0)],
            },
            Figure {
                file: "fig5_fold.png",
                paper: "Fig. 5",
                title: "Fold at 5 m/s: flat wing against Σ = 45°",
                cases: vec![("flat", 1.0, 0.0), ("fold", 1.0, 45.0)],
            },
            Figure {
                file: "fig6_power.png",
                paper: "Fig. 6",
                title: "P_tot over the wingbeat at 5 m/s",
                cases: vec![("flat", 1.0, 0.0), ("twist", 3.0, 0.0), ("fold", 1.0, 45.0)],
            },
            Figure {
                file: "fig7_fold_twist.png",
                paper: "Fig. 7",
                title: "Fold with twist at 5 m/s: ξ = 3 with Σ = 45° against Σ = 90°",
                cases: vec![("", 3.0, 45.0), ("", 3.0, 90.0)],
            },
        ];
        if let Some((xi, s)) = best5 {
            figures[2].cases.push(("best", xi, s));
        }
        let mut drawn = Vec::new();
        for f in &figures {
            let cases: Vec<(String, f64, f64)> = f
                .cases
                .iter()
                .map(|(n, xi, s)| (n.to_string(), *xi, *s))
                .collect();
            let (curves, warnings) = figure_cases(&study, &cases);
            if curves.is_empty() {
                eprintln!("paper: {} has no case with an orbit; not drawn", f.file);
                drawn.push((f, false, warnings));
                continue;
            }
            let path = self.out.join(f.file);
            if f.file == "fig6_power.png" {
                plots::compare_power(&path, f.title, &curves, &warnings)?;
            } else {
                plots::compare_segments(&path, f.title, &curves, &warnings)?;
            }
            for (name, samples) in &curves {
                let stem = stem_of(name);
                write_cycle_csv(&self.out.join(format!("{stem}.csv")), samples)?;
            }
            drawn.push((f, true, warnings));
        }

        // The best case of every speed as a six-panel wingbeat.
        let mut best_files = Vec::new();
        for &u in &grid.speeds {
            if let Some(b) = study.best(u) {
                let o = b.result.trim.orbit.as_ref().unwrap();
                let stem = format!("cycle_{u}ms_best");
                let title = format!(
                    "best at {u} m/s: {}, f = {:.3} Hz, Θp = {:.1}°, COT {:.3}",
                    b.label(),
                    o.command.frequency_hz,
                    o.command.pitch_phase.to_degrees(),
                    b.cot().unwrap()
                );
                write_cycle(
                    &self.out,
                    &stem,
                    &title,
                    b.samples.as_deref().unwrap(),
                    None,
                )?;
                best_files.push(format!("{stem}.png"));
            }
        }

        let found = findings::evaluate(&study);
        let md = report(
            &self,
            &params,
            &study,
            &found,
            &maps,
            &drawn,
            &best_files,
            started.elapsed().as_secs_f64(),
        )?;
        let path = self.out.join("report.md");
        std::fs::write(&path, md).with_context(|| format!("cannot write {}", path.display()))?;
        println!(
            "wrote {} ({} findings, {} of {} cases flyable)",
            path.display(),
            found.len(),
            results.len() - study.failures().len(),
            results.len()
        );
        Ok(ExitCode::SUCCESS)
    }
}

/// File stem of a figure case's CSV: "flat (ξ = 1, Σ = 0°)" → "cycle_5ms_xi1_fold0".
fn stem_of(name: &str) -> String {
    let num = |key: &str| -> String {
        name.split(key)
            .nth(1)
            .map(|t| {
                t.chars()
                    .take_while(|c| c.is_ascii_digit() || *c == '.')
                    .collect::<String>()
            })
            .unwrap_or_default()
    };
    format!("cycle_5ms_xi{}_fold{}", num("ξ = "), num("Σ = "))
}

fn verdict(r: Option<bool>) -> &'static str {
    match r {
        Some(true) => "yes",
        Some(false) => "**no**",
        None => "n/a",
    }
}

#[allow(clippy::too_many_arguments)]
fn report(
    args: &PaperArgs,
    params: &Params,
    study: &Study<'_>,
    found: &[findings::Finding],
    maps: &[(f64, String)],
    figures: &[(&Figure, bool, Vec<String>)],
    best_files: &[String],
    wall_s: f64,
) -> Result<String> {
    let opts = args.search.options()?;
    let n = study.cases.len();
    let failures = study.failures();
    let mut md = String::new();
    writeln!(md, "# BatWing: the paper's study with this model\n")?;
    writeln!(
        md,
        "Grid: speeds {} m/s × ξ {} × Σ {}° ({n} cases; {} with a flyable orbit, {} without). Wall time {wall_s:.1} s.\n",
        args.speeds,
        args.twist,
        args.fold,
        n - failures.len(),
        failures.len()
    )?;
    writeln!(md, "Set-up of this run:\n")?;
    writeln!(
        md,
        "- shoulder (wing root hinge) at x = {} m, z = {} m in the body frame (x forward, z dorsal, from the centre of mass); the paper does not state it, and the body pitch depends strongly on it;",
        params.shoulder_x, params.shoulder_z
    )?;
    writeln!(
        md,
        "- discretisation: {} blade elements per wing (wrist after element {}), RK4 with {} steps per wingbeat, {} shooting intervals, periodic residual ≤ {:.0e};",
        params.segments,
        params.armwing_segments(),
        params.steps_per_wingbeat,
        params.shooting_intervals,
        opts.tolerance
    )?;
    writeln!(
        md,
        "- trim: {}; the branches and minima of each case are in sweep.csv (`branches`, `minima`, `runner_up_*`), and `batwing atlas` draws them;",
        match opts.method {
            TrimMethod::Atlas => "the lowest flyable frequency minimum over an atlas of periodic-orbit branches traced from seeds over the whole Θp circle (global over the branches found)",
            TrimMethod::Local => "the local search from six fixed starts (`--local`: a local minimum, not the global one)",
        }
    )?;
    writeln!(
        md,
        "- masses: total {} kg, wings {} kg (Table I); COT = P̄ / (m g U) with P̄ the mean of max(P_tot, 0) of both wings;",
        params.total_mass, params.wing_mass
    )?;
    writeln!(
        md,
        "- a case counts only if its trim converged and its orbit is flyable: |θ_b(t)| < {:.0}° over the whole wingbeat. Verdicts use flyable orbits only.\n",
        FLYABLE_BODY_PITCH_LIMIT.to_degrees()
    )?;

    writeln!(md, "## Findings of the paper\n")?;
    writeln!(md, "| # | finding (paper) | reproduced |")?;
    writeln!(md, "|---|---|---|")?;
    for (i, f) in found.iter().enumerate() {
        writeln!(
            md,
            "| {} | {} | {} |",
            i + 1,
            f.statement,
            verdict(f.reproduced)
        )?;
    }
    writeln!(md)?;
    for (i, f) in found.iter().enumerate() {
        writeln!(md, "### {}. {}\n", i + 1, f.statement)?;
        let plain = match f.reproduced {
            Some(true) => "yes",
            Some(false) => "no",
            None => "n/a (no flyable cases for it)",
        };
        writeln!(md, "**Reproduced: {plain}.** {}.\n", f.evidence)?;
        writeln!(md, "*Why:* {}.\n", f.why)?;
    }
    writeln!(md, "Magnitudes are not checks: with the Table I masses the power level is lower than the paper's. Where a trend is not reproduced, the numbers above say by how much.\n")?;

    writeln!(md, "## Cases without a flyable orbit\n")?;
    if failures.is_empty() {
        writeln!(md, "None: every case converged to a flyable orbit.\n")?;
    } else {
        writeln!(
            md,
            "{} of {n} cases; they are hatched in the maps and left out of every verdict.\n",
            failures.len()
        )?;
        writeln!(md, "| speed (m/s) | ξ | Σ (deg) | why |")?;
        writeln!(md, "|---|---|---|---|")?;
        for c in &failures {
            let (u, xi, s) = c.key();
            // A pipe inside a cell would end it.
            let why = c.failure().replace('|', "\\|");
            writeln!(md, "| {u} | {xi} | {s:.0} | {why} |")?;
        }
        writeln!(md)?;
    }

    writeln!(md, "## COT maps (the paper's Fig. 8)\n")?;
    for (u, file) in maps {
        let svg = Path::new(file).with_extension("svg");
        writeln!(
            md,
            "![COT over twist and fold at {u} m/s]({file})\n\n(`{file}`, also as `{}`.)\n",
            svg.display()
        )?;
    }
    writeln!(md, "## Wingbeats at 5 m/s (the paper's Fig. 4–7)\n")?;
    writeln!(md, "Segment loads are one wing's (the elements at 1/4 and 3/4 semispan, normalised by the weight m g); P_tot is both wings'. The upstroke (ψ from π to 2π, t/T from 0.5 to 1) is shaded.\n")?;
    for (f, ok, warnings) in figures {
        if *ok {
            writeln!(
                md,
                "![{}: {}]({})\n\n({}: `{}`.)\n",
                f.paper, f.title, f.file, f.paper, f.file
            )?;
        } else {
            writeln!(
                md,
                "{} (`{}`) is not drawn: no case of it has an orbit.\n",
                f.paper, f.file
            )?;
        }
        for w in warnings {
            writeln!(md, "- Warning: {w}.")?;
        }
        if !warnings.is_empty() {
            writeln!(md)?;
        }
    }

    writeln!(md, "## Best case per speed\n")?;
    writeln!(md, "| speed (m/s) | ξ | Σ (deg) | f (Hz) | Θp (deg) | COT | P̄ (W) | peak P_tot (W) | body pitch mean (deg) | max abs body pitch (deg) |")?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|")?;
    for u in study.speeds() {
        if let Some(b) = study.best(u) {
            let m = b.result.metrics.unwrap();
            let (_, xi, s) = b.key();
            writeln!(
                md,
                "| {u} | {xi} | {s:.0} | {:.3} | {:.1} | {:.3} | {:.3} | {:.3} | {:.1} | {:.1} |",
                b.frequency(),
                b.pitch_phase_deg(),
                m.cost_of_transport,
                m.mean_positive_power,
                m.peak_power,
                m.body_pitch_mean.to_degrees(),
                findings::max_body_pitch(b.samples.as_deref().unwrap()).to_degrees()
            )?;
        } else {
            writeln!(
                md,
                "| {u} | – | – | – | – | no flyable case | – | – | – | – |"
            )?;
        }
    }
    writeln!(md, "\n## Files\n")?;
    writeln!(
        md,
        "- `sweep.csv`: every case (the fields of `batwing trim --json`)."
    )?;
    for (_, m) in maps {
        writeln!(md, "- `{m}` and its SVG: the COT map at one speed.")?;
    }
    for (f, ok, _) in figures {
        if *ok {
            writeln!(md, "- `{}`: {} ({}).", f.file, f.title, f.paper)?;
        }
    }
    writeln!(md, "- `cycle_5ms_xi*_fold*.csv`: the wingbeats of those figures (the columns of `batwing cycle`).")?;
    for b in best_files {
        writeln!(md, "- `{b}` and its CSV: the best case's wingbeat, six panels (segment loads, eAoA, P_tot, total forces, kinematics).")?;
    }
    Ok(md)
}
