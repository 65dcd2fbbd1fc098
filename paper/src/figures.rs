//! The wingbeat figures: the comparison figures of the paper's Fig. 4–7 and one
//! wingbeat's six panels. Each says whether a load is one wing's or both wings'.

use std::path::Path;

use batwing_model::wingbeat::WingbeatSample;
use plotters::prelude::*;

use crate::plots::{entries_of, err, legend_strip, panel, Line, Result, FONT, PALETTE, WARN};

/// A comparison figure (the paper's Fig. 4, 5, 7): segment lift and thrust of one wing
/// (normalised by the weight) and eAoA at 1/4 (solid) and 3/4 semispan (dashed), for
/// each case on shared axes. `cases` = (legend name, colour, samples); `warnings` are
/// printed in red under the title.
pub fn compare_segments(
    path: &Path,
    title: &str,
    cases: &[(String, RGBColor, &[WingbeatSample])],
    warnings: &[String],
) -> Result<()> {
    let mut lift = Vec::new();
    let mut thrust = Vec::new();
    let mut alpha = Vec::new();
    for (name, c, s) in cases {
        let c = *c;
        for (seg, dashed) in [("1/4", false), ("3/4", true)] {
            let label = format!("{name}, {seg} semispan");
            let pick = move |x: &WingbeatSample| {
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

/// The paper's Fig. 6: P_tot (both wings) over the wingbeat for several cases
/// (legend name, colour, samples), each labelled with its P̄ and peak.
pub fn compare_power(
    path: &Path,
    title: &str,
    cases: &[(String, RGBColor, &[WingbeatSample])],
    warnings: &[String],
) -> Result<()> {
    let lines: Vec<Line> = cases
        .iter()
        .map(|(name, c, s)| {
            let peak = s.iter().map(|x| x.power).fold(f64::NEG_INFINITY, f64::max);
            // The samples are periodic (the last repeats the first): mean of max(P, 0).
            let body = &s[..s.len().saturating_sub(1)];
            let mean =
                body.iter().map(|x| x.power.max(0.0)).sum::<f64>() / body.len().max(1) as f64;
            Line::of(
                format!("{name} (mean P+ {mean:.2} W, peak {peak:.2} W)"),
                *c,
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
pub fn wingbeat_plots(
    path: &Path,
    title: &str,
    samples: &[WingbeatSample],
    warning: Option<&str>,
) -> Result<()> {
    let panels = wingbeat_panels(samples);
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

/// The six panels of [`wingbeat_plots`]: (caption, unit, curves).
fn wingbeat_panels(samples: &[WingbeatSample]) -> Vec<(&'static str, &'static str, Vec<Line>)> {
    let seg = |dashed: bool, g: fn(&WingbeatSample) -> f64| {
        let (label, c) = if dashed {
            ("3/4 semispan", PALETTE[1])
        } else {
            ("1/4 semispan", PALETTE[0])
        };
        Line::of(label, c, dashed, samples, g)
    };
    vec![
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
    ]
}
