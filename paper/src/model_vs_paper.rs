//! The model-vs-paper section of report.md: what the paper leaves unstated or states
//! inconsistently, measured on this model. The shoulder position (the flat wing at 5 m/s
//! trimmed with the shoulder moved 1 cm each way), the mass layout, the body-pitch limit,
//! the fold-hinge power (COT with and without it), the stability of the orbits (Floquet
//! multipliers) and the paper's 80 W peak against its own COT.

use std::fmt::Write as _;

use batwing_model::orbit::FlightCase;
use batwing_model::sweep::solve_case;
use batwing_model::trim::TrimOptions;
use batwing_model::{Params, WingBody};

use crate::error::PaperError;
use crate::study::{max_body_pitch, Flyable, Study};

/// Shoulder offsets of the probe (Δx, Δz), m: the set-up and 1 cm each way.
const SHOULDER_OFFSETS: [(f64, f64); 5] = [
    (0.0, 0.0),
    (0.01, 0.0),
    (-0.01, 0.0),
    (0.0, 0.01),
    (0.0, -0.01),
];

/// The flat wing at 5 m/s with the shoulder moved by (Δx, Δz).
#[derive(Debug, Clone, PartialEq)]
pub struct ShoulderPoint {
    /// Shoulder offset forward from the set-up's, m.
    pub dx: f64,
    /// Shoulder offset dorsal from the set-up's, m.
    pub dz: f64,
    /// (f Hz, Θ_p degrees, COT, largest |θ_b| degrees) of the trim when it is flyable.
    pub trim: Option<(f64, f64, f64, f64)>,
    /// Why there is no flyable trim ("" when there is).
    pub failure: String,
}

/// Trims the flat wing (ξ = 1, Σ = 0) at 5 m/s with the shoulder of `params` moved by
/// each of [`SHOULDER_OFFSETS`], with `options`.
pub fn shoulder_probe(params: &Params, options: &TrimOptions) -> Vec<ShoulderPoint> {
    SHOULDER_OFFSETS
        .iter()
        .map(|&(dx, dz)| {
            let p = Params {
                shoulder_x: params.shoulder_x + dx,
                shoulder_z: params.shoulder_z + dz,
                ..params.clone()
            };
            let model = WingBody::new(p);
            let case = FlightCase::level(5.0, 1.0, 0.0);
            let mut point = ShoulderPoint {
                dx,
                dz,
                trim: None,
                failure: String::new(),
            };
            match solve_case(&model, &case, options, &[]) {
                Err(e) => point.failure = e.to_string(),
                Ok(r) => match (&r.trim.orbit, r.metrics, r.trim.profile) {
                    (Some(o), Some(m), Some(pr)) if r.trim.converged => {
                        point.trim = Some((
                            o.command.frequency_hz,
                            o.command.pitch_phase.to_degrees(),
                            m.cost_of_transport,
                            pr.max_abs_body_pitch().to_degrees(),
                        ));
                    }
                    _ => point.failure = r.trim.stop_reason.describe().to_string(),
                },
            }
            point
        })
        .collect()
}

/// COT with the fold-hinge power counted: (P̄ + P̄_fold) / (m g U).
fn cot_with_fold(c: &Flyable<'_>) -> f64 {
    c.cot * (1.0 + c.metrics.fold_power / c.metrics.mean_positive_power)
}

/// The model-vs-paper section.
pub(crate) fn model_vs_paper_section(
    md: &mut String,
    study: &Study<'_>,
    params: &Params,
    shoulder: &[ShoulderPoint],
) -> Result<(), PaperError> {
    writeln!(
        md,
        "## Model against paper: what the paper does not state\n"
    )?;
    shoulder_part(md, params, shoulder)?;
    writeln!(
        md,
        "**Mass layout.** The paper gives the total mass ({} kg) and the wing mass ({} kg) but not how the wing mass is spread or where the body's centre of mass sits against the shoulder; this model puts the wing mass in point masses along the armwing and none on the handwing. This run does not vary the split; `batwing study shoulder` trims a grid of set-ups (shoulder ±2 cm in x and z, armwing 3, 6 and 12 g) and grades every claim on each, with its own report.\n",
        params.total_mass, params.wing_mass
    )?;
    pitch_part(md, study)?;
    fold_power_part(md, study)?;
    stability_part(md, study)?;
    eighty_watt_part(md, study, params)?;
    Ok(())
}

fn shoulder_part(
    md: &mut String,
    params: &Params,
    shoulder: &[ShoulderPoint],
) -> Result<(), PaperError> {
    writeln!(
        md,
        "**Shoulder.** The paper does not say where the wing root sits against the centre of mass. The flat wing at 5 m/s with the shoulder of this run (x = {} m, z = {} m) moved 1 cm each way:\n",
        params.shoulder_x, params.shoulder_z
    )?;
    writeln!(
        md,
        "| Δx (cm) | Δz (cm) | f (Hz) | Θp (deg) | COT | max abs body pitch (deg) |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|")?;
    for p in shoulder {
        let (dx, dz) = (100.0 * p.dx, 100.0 * p.dz);
        match p.trim {
            Some((f, ph, cot, pitch)) => writeln!(
                md,
                "| {dx:+.0} | {dz:+.0} | {f:.3} | {ph:.1} | {cot:.3} | {pitch:.1} |"
            )?,
            None => writeln!(md, "| {dx:+.0} | {dz:+.0} | – | – | {} | – |", p.failure)?,
        }
    }
    let cots: Vec<f64> = shoulder
        .iter()
        .filter_map(|p| p.trim.map(|t| t.2))
        .collect();
    if let (Some(lo), Some(hi)) = (
        cots.iter().cloned().reduce(f64::min),
        cots.iter().cloned().reduce(f64::max),
    ) {
        writeln!(
            md,
            "\nA centimetre of shoulder moves this one case's COT between {lo:.3} and {hi:.3} ({:.1}×): the verdicts that compare cases or read magnitudes rest on a set-up the paper leaves open.\n",
            hi / lo
        )?;
    } else {
        writeln!(md)?;
    }
    Ok(())
}

fn pitch_part(md: &mut String, study: &Study<'_>) -> Result<(), PaperError> {
    let limit = 45f64.to_radians();
    let fly: Vec<Flyable<'_>> = study.cases.iter().filter_map(|c| c.flyable()).collect();
    let steep: Vec<String> = fly
        .iter()
        .filter(|c| max_body_pitch(c.samples) >= limit)
        .map(|c| {
            format!(
                "{} m/s {} ({:.0}°)",
                c.key().0,
                c.label(),
                max_body_pitch(c.samples).to_degrees()
            )
        })
        .collect();
    let worst = fly
        .iter()
        .map(|c| max_body_pitch(c.samples).to_degrees())
        .fold(0.0, f64::max);
    writeln!(
        md,
        "**Body-pitch limit.** A trim counts as flyable while |θ_b| stays below the limit of the run over the whole wingbeat; the paper states no limit. The steepest flyable orbit of this run reaches {worst:.0}°. {} of the {} flyable cases pass 45°{}: with `--max-body-pitch 45` each of them must take a higher minimum of f on a flatter branch, or have none, and the verdicts that read them can change.\n",
        steep.len(),
        fly.len(),
        if steep.is_empty() {
            String::new()
        } else {
            format!(" ({})", steep.join(", "))
        }
    )?;
    Ok(())
}

fn fold_power_part(md: &mut String, study: &Study<'_>) -> Result<(), PaperError> {
    writeln!(md, "**Fold-hinge power.** The paper's P_tot leaves out the power the fold hinges need, (1/T)∫max(−M_σ σ̇, 0) dt; counted, COT = (P̄ + P̄_fold)/(m g U):\n")?;
    writeln!(md, "| speed (m/s) | best without (case, COT) | its P̄_fold / P̄ | its COT with | best with (case, COT with) |")?;
    writeln!(md, "|---|---|---|---|---|")?;
    let mut share_max: (f64, String) = (0.0, String::new());
    for u in study.speeds() {
        let fly = study.flyable_at(u);
        for c in &fly {
            let s = c.metrics.fold_power / c.metrics.mean_positive_power;
            if s > share_max.0 {
                share_max = (s, format!("{u} m/s {}", c.label()));
            }
        }
        let (Some(b), Some(bw)) = (
            fly.iter().min_by(|a, b| a.cot.total_cmp(&b.cot)),
            fly.iter()
                .min_by(|a, b| cot_with_fold(a).total_cmp(&cot_with_fold(b))),
        ) else {
            writeln!(md, "| {u} | no flyable case | – | – | – |")?;
            continue;
        };
        writeln!(
            md,
            "| {u} | {} {:.3} | {:.0} % | {:.3} | {} {:.3} |",
            b.label(),
            b.cot,
            100.0 * b.metrics.fold_power / b.metrics.mean_positive_power,
            cot_with_fold(b),
            bw.label(),
            cot_with_fold(bw)
        )?;
    }
    writeln!(
        md,
        "\nThe largest share is {:.0} % of P̄ ({}). Where the two best cases differ, counting the hinge moves the optimum.\n",
        100.0 * share_max.0,
        share_max.1
    )?;
    Ok(())
}

fn stability_part(md: &mut String, study: &Study<'_>) -> Result<(), PaperError> {
    let fly: Vec<Flyable<'_>> = study.cases.iter().filter_map(|c| c.flyable()).collect();
    let stable = fly
        .iter()
        .filter(|c| c.orbit.max_multiplier() < 1.0)
        .count();
    let best: Vec<String> = study
        .speeds()
        .into_iter()
        .filter_map(|u| study.best(u))
        .map(|b| {
            format!(
                "{} m/s {}: max |μ| {:.2}",
                b.key().0,
                b.label(),
                b.orbit.max_multiplier()
            )
        })
        .collect();
    writeln!(
        md,
        "**Stability.** The paper trims periodic orbits and does not discuss their stability. Here {stable} of the {} flyable orbits have every Floquet multiplier inside the unit circle; the body has no pitch stiffness, so one mode grows on the others. Best cases: {}. Flying them needs feedback on body pitch.\n",
        fly.len(),
        if best.is_empty() {
            "none".to_string()
        } else {
            best.join("; ")
        }
    )?;
    Ok(())
}

fn eighty_watt_part(md: &mut String, study: &Study<'_>, params: &Params) -> Result<(), PaperError> {
    let implied = 1.3 * params.weight() * 5.0;
    let ratio = study.flyable(5.0, 1.0, 0.0).map(|c| {
        (
            c.metrics.peak_power / c.metrics.mean_positive_power,
            c.metrics.peak_power,
            c.metrics.mean_positive_power,
        )
    });
    writeln!(
        md,
        "**The paper's 80 W.** Its COT of 1.3 at 5 m/s for a {} kg robot means P̄ = 1.3 × m g × U = {implied:.2} W; a peak of 80 W is {:.0}× that mean. {}\n",
        params.total_mass,
        80.0 / implied,
        match ratio {
            Some((r, pk, pm)) => format!("In this model the flat wing at 5 m/s peaks at {pk:.2} W on a P̄ of {pm:.3} W, {r:.1}× its mean; a stroke this smooth cannot give both of the paper's numbers, so at least one of them is not for the flat wing at 5 m/s as stated."),
            None => "This run has no flyable flat wing at 5 m/s to compare with.".to_string(),
        }
    )?;
    Ok(())
}
