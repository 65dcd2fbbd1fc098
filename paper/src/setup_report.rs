//! The outputs of the set-up study (`batwing study shoulder`): setups.csv (one row per
//! set-up with every verdict), the set-up map and the verdict matrix, and report.md (the
//! set-up that reproduces the most findings with the paper's claims beside the model's
//! numbers, and for each finding the best verdict any set-up reaches and why).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use batwing_model::sweep::SweepGrid;
use batwing_model::Params;

use crate::error::PaperError;
use crate::findings::Verdict;
use crate::setup_map::{flat5_branches, setup_map, verdict_letter, verdict_matrix};
use crate::setups::{best_for_finding, best_setup, SetupGrid, SetupResult};

/// How the set-up study was run, for the report's first section.
#[derive(Debug, Clone)]
pub struct SetupStudyRun<'a> {
    /// The base parameters (the set-ups move their shoulder and armwing mass).
    pub params: &'a Params,
    /// The flight cases every set-up trims.
    pub cases: &'a SweepGrid,
    /// The set-ups.
    pub setups: &'a SetupGrid,
    /// Wall time of the whole study, s.
    pub wall_s: f64,
    /// `/proc/loadavg` at the end of the study (empty where there is none).
    pub load: String,
}

/// Writes setups.csv, setup_map.png, verdicts.png and report.md into `out`; returns the
/// report's path.
pub fn write_setup_study(
    out: &Path,
    run: &SetupStudyRun<'_>,
    results: &[SetupResult],
) -> Result<PathBuf, PaperError> {
    let best = best_setup(results, run.params.wing_mass);
    write_csv(&out.join("setups.csv"), run.setups, results)?;
    setup_map(&out.join("setup_map.png"), run.setups, results, best)?;
    verdict_matrix(&out.join("verdicts.png"), results, best)?;
    let md = setup_markdown(run, results, best)?;
    let path = out.join("report.md");
    std::fs::write(&path, md).map_err(|source| PaperError::Write {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

/// setups.csv: Δx and Δz in cm, m_w in g, the flat wing at 5 m/s, the best case at 5 m/s,
/// the verdict counts and each finding's verdict letter (F1…).
fn write_csv(path: &Path, grid: &SetupGrid, results: &[SetupResult]) -> Result<(), PaperError> {
    let letters = flat5_branches(grid, results);
    let mut text = String::from(
        "dx_cm,dz_cm,wing_mass_g,flat5_branch,flat5_f_hz,flat5_pitch_phase_deg,flat5_cot,flat5_max_body_pitch_deg,best5_case,best5_cot,flyable,cases,yes,partly,direction_only,no,wall_s",
    );
    let n = results.first().map_or(0, |r| r.findings.len());
    for k in 0..n {
        write!(text, ",F{}", k + 1)?;
    }
    text.push('\n');
    for (r, l) in results.iter().zip(&letters) {
        let flat = r.flat5.map_or(",,,".to_string(), |t| {
            format!(
                "{:.5},{:.3},{:.5},{:.2}",
                t.frequency_hz, t.pitch_phase_deg, t.cot, t.max_body_pitch_deg
            )
        });
        let best = r
            .best5
            .as_ref()
            .map_or(",".to_string(), |(c, t)| format!("\"{c}\",{:.5}", t.cot));
        write!(
            text,
            "{:.2},{:.2},{:.2},{},{flat},{best},{},{},{},{},{},{},{:.1}",
            100.0 * r.dx,
            100.0 * r.dz,
            1e3 * r.wing_mass,
            l.clone().unwrap_or_default(),
            r.flyable,
            r.cases,
            r.count(Verdict::Yes),
            r.count(Verdict::Partly),
            r.count(Verdict::DirectionOnly),
            r.count(Verdict::No),
            r.wall_s
        )?;
        for f in &r.findings {
            write!(text, ",{}", verdict_letter(f.verdict))?;
        }
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|source| PaperError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// "Δx +1.0 cm, Δz −2.0 cm, armwing 6.0 g".
fn setup_name(r: &SetupResult) -> String {
    format!(
        "Δx {:+.1} cm, Δz {:+.1} cm, armwing {:.1} g",
        100.0 * r.dx,
        100.0 * r.dz,
        1e3 * r.wing_mass
    )
}

/// The verdict label, "n/a" without one.
fn label(v: Option<Verdict>) -> &'static str {
    v.map_or("n/a", |v| v.label())
}

/// report.md of the set-up study.
fn setup_markdown(
    run: &SetupStudyRun<'_>,
    results: &[SetupResult],
    best: Option<&SetupResult>,
) -> Result<String, PaperError> {
    let mut md = String::new();
    intro(&mut md, run, results)?;
    setups_table(&mut md, run.setups, results)?;
    writeln!(md, "![set-up map](setup_map.png)\n")?;
    writeln!(md, "![verdicts](verdicts.png)\n")?;
    let base = results
        .iter()
        .find(|r| r.dx == 0.0 && r.dz == 0.0 && (r.wing_mass - run.params.wing_mass).abs() < 1e-12);
    if let Some(b) = best {
        best_part(&mut md, b, base)?;
    }
    per_finding(&mut md, results)?;
    Ok(md)
}

fn intro(
    md: &mut String,
    run: &SetupStudyRun<'_>,
    results: &[SetupResult],
) -> Result<(), PaperError> {
    let p = run.params;
    let g = run.cases;
    let list = |v: &[f64], s: f64| {
        v.iter()
            .map(|x| format!("{}", (x * s * 1e6).round() / 1e6))
            .collect::<Vec<_>>()
            .join(", ")
    };
    writeln!(md, "# The paper's unstated set-up, measured\n")?;
    writeln!(
        md,
        "The paper gives the total mass ({} kg) and the wing mass ({} kg) but neither where the shoulder sits against the body's centre of mass nor how the mass divides between the armwing and the body (the model's handwing is massless). Each set-up below moves the shoulder of the base parameters (x = {} m, z = {} m) by Δx, Δz and gives the armwing a mass m_w (both wings), the body the rest of the total. Every set-up trims the same {} flight cases (speeds {} m/s, ξ {}, Σ {}°) with the atlas trim and grades every finding of `batwing paper` on them, with the same tolerance table.\n",
        p.total_mass, p.wing_mass, p.shoulder_x, p.shoulder_z, g.len(),
        list(&g.speeds, 1.0), list(&g.twists, 1.0), list(&g.folds, 180.0 / std::f64::consts::PI)
    )?;
    writeln!(
        md,
        "Set-ups: Δx {} cm × Δz {} cm × m_w {} g = {} set-ups, {} trims. Cost: {:.0} s wall in all, {:.1} s per set-up (load average at the end: {}).\n",
        list(&run.setups.dx, 100.0),
        list(&run.setups.dz, 100.0),
        list(&run.setups.wing_mass, 1e3),
        results.len(),
        results.len() * g.len(),
        run.wall_s,
        run.wall_s / results.len().max(1) as f64,
        if run.load.is_empty() { "n/a" } else { run.load.trim() }
    )?;
    if let Some(r) = results.first() {
        writeln!(md, "The findings (numbered as in the matrix):\n")?;
        for (k, f) in r.findings.iter().enumerate() {
            writeln!(md, "- F{}: {}", k + 1, f.statement)?;
        }
        writeln!(md)?;
    }
    Ok(())
}

fn setups_table(
    md: &mut String,
    grid: &SetupGrid,
    results: &[SetupResult],
) -> Result<(), PaperError> {
    let letters = flat5_branches(grid, results);
    writeln!(md, "## Every set-up\n")?;
    writeln!(md, "The flat wing at 5 m/s (ξ 1, Σ 0°): its branch letter (neighbouring set-ups on one branch share one: Θp within 30°, f within 15 %), f, Θp, COT and largest body pitch; the best case at 5 m/s; and the verdict counts.\n")?;
    writeln!(md, "| Δx cm | Δz cm | m_w g | flat 5 m/s: branch, f Hz, Θp °, COT, max abs θb ° | best at 5 m/s (COT) | flyable | yes / partly / dir. / no |")?;
    writeln!(md, "|---|---|---|---|---|---|---|")?;
    for (r, l) in results.iter().zip(&letters) {
        let flat = match (r.flat5, l) {
            (Some(t), Some(l)) => format!(
                "{l}, {:.3}, {:.1}, {:.3}, {:.0}",
                t.frequency_hz, t.pitch_phase_deg, t.cot, t.max_body_pitch_deg
            ),
            _ if !r.flat5_failure.is_empty() => r.flat5_failure.clone(),
            _ => "–".into(),
        };
        let best = r
            .best5
            .as_ref()
            .map_or("–".into(), |(c, t)| format!("{c} ({:.3})", t.cot));
        writeln!(
            md,
            "| {:+.1} | {:+.1} | {:.1} | {flat} | {best} | {}/{} | {} / {} / {} / {} |",
            100.0 * r.dx,
            100.0 * r.dz,
            1e3 * r.wing_mass,
            r.flyable,
            r.cases,
            r.count(Verdict::Yes),
            r.count(Verdict::Partly),
            r.count(Verdict::DirectionOnly),
            r.count(Verdict::No)
        )?;
    }
    writeln!(md)?;
    Ok(())
}

fn best_part(
    md: &mut String,
    b: &SetupResult,
    base: Option<&SetupResult>,
) -> Result<(), PaperError> {
    writeln!(md, "## The set-up that reproduces the most findings\n")?;
    writeln!(
        md,
        "{} (most \"yes\", then \"partly\", then \"direction only\"; ties go to the set-up nearest the base): {} yes, {} partly, {} direction only, {} no{}.\n",
        setup_name(b),
        b.count(Verdict::Yes),
        b.count(Verdict::Partly),
        b.count(Verdict::DirectionOnly),
        b.count(Verdict::No),
        base.map_or(String::new(), |s| format!(
            "; the base set-up has {} yes, {} partly, {} direction only, {} no",
            s.count(Verdict::Yes),
            s.count(Verdict::Partly),
            s.count(Verdict::DirectionOnly),
            s.count(Verdict::No)
        ))
    )?;
    writeln!(
        md,
        "| # | the paper | base set-up | this set-up | the model's numbers here |"
    )?;
    writeln!(md, "|---|---|---|---|---|")?;
    for (k, f) in b.findings.iter().enumerate() {
        let at_base = base.and_then(|s| s.findings.get(k)).and_then(|f| f.verdict);
        writeln!(
            md,
            "| F{} | {} | {} | {} | {} |",
            k + 1,
            f.statement,
            label(at_base),
            label(f.verdict),
            f.evidence.replace('|', "/")
        )?;
    }
    writeln!(md)?;
    Ok(())
}

fn per_finding(md: &mut String, results: &[SetupResult]) -> Result<(), PaperError> {
    let Some(first) = results.first() else {
        return Ok(());
    };
    writeln!(md, "## Each finding over the set-ups\n")?;
    writeln!(md, "For each finding: the best verdict any set-up reaches and the first set-up that reaches it; where no set-up gives \"yes\", the model's numbers and its reason there, which name the mechanism that keeps it from the paper's claim.\n")?;
    for (k, f) in first.findings.iter().enumerate() {
        let yes = results
            .iter()
            .filter(|r| r.findings.get(k).and_then(|f| f.verdict) == Some(Verdict::Yes))
            .count();
        match best_for_finding(results, k) {
            None => writeln!(
                md,
                "- **F{}** ({}): no set-up gives it a verdict.",
                k + 1,
                f.statement
            )?,
            Some((Verdict::Yes, r)) => writeln!(
                md,
                "- **F{}** ({}): yes in {yes} of {} set-ups, first at {}.",
                k + 1,
                f.statement,
                results.len(),
                setup_name(r)
            )?,
            Some((v, r)) => {
                let g = &r.findings[k];
                writeln!(
                    md,
                    "- **F{}** ({}): no set-up reproduces it; at best {} ({}): {}. *Why:* {}.",
                    k + 1,
                    f.statement,
                    v.label(),
                    setup_name(r),
                    g.evidence,
                    g.why
                )?
            }
        }
    }
    writeln!(md)?;
    Ok(())
}
