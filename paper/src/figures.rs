//! The wingbeat figures: the comparison figures of the paper's Fig. 4–7 and one
//! wingbeat's six panels. Each says whether a load is one wing's or both wings'.

use std::path::Path;

use batwing_model::wingbeat::WingbeatSample;
use plotters::prelude::*;

use crate::plots::{
    entries_of, err, legend_rows, legend_strip, panel, Line, Result, FONT, PALETTE, WARN,
};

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
    let entries = entries_of(&lift);
    let rows = legend_rows(entries.iter().map(|e| e.0.as_str()), 16, 1200) as u32;
    let root = BitMapBackend::new(path, (1200, 1300 + 24 * rows)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (head, body) = root.split_vertically(70 + 28 * warnings.len() as u32 + 24 * rows + 12);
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
    legend_strip(&legend, &entries, 16)?;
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
    let entries = entries_of(&lines);
    let rows = legend_rows(entries.iter().map(|e| e.0.as_str()), 16, 1200) as u32;
    let root = BitMapBackend::new(path, (1200, 640 + 24 * rows)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let warn_h = 28 * warnings.len() as u32;
    let (head, body) = root.split_vertically(50 + warn_h + 24 * rows + 12);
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
    legend_strip(&legend, &entries, 16)?;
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

/// The range of `g` over every curve's samples, widened by 6 % (and to ±1 when flat).
fn span_of(
    curves: &[(String, RGBColor, &[WingbeatSample])],
    g: impl Fn(&WingbeatSample) -> f64,
) -> std::ops::Range<f64> {
    let (lo, hi) = curves
        .iter()
        .flat_map(|(_, _, s)| s.iter().map(&g))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo.is_nan() || hi.is_nan() || hi <= lo {
        return (lo - 1.0)..(hi + 1.0);
    }
    let pad = 0.06 * (hi - lo);
    (lo - pad)..(hi + pad)
}

/// The paper's Fig. 3, the body's limit cycle: for each case (legend name, colour,
/// samples of one periodic wingbeat) the closed curve of body pitch θ_b against its rate
/// θ̇_b (degrees, degrees/s) and of the body's vertical against forward velocity (m/s),
/// the top of the stroke (t = 0) marked with a dot and mid-stroke (t = T/2) with a
/// square. `warnings` are printed in red under the title. Writes `path` (PNG).
pub fn limit_cycle(
    path: &Path,
    title: &str,
    cases: &[(String, RGBColor, &[WingbeatSample])],
    warnings: &[String],
) -> Result<()> {
    let root = BitMapBackend::new(path, (1400, 780)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let rows = legend_rows(cases.iter().map(|c| c.0.as_str()), 16, 1400);
    let warn_h = 28 * warnings.len() as u32;
    let (head, body) = root.split_vertically(80 + warn_h + 26 * rows as u32 + 10);
    let (titles, legend) = head.split_vertically(80 + warn_h);
    titles
        .draw(&Text::new(title.to_string(), (20, 12), (FONT, 26)))
        .map_err(err)?;
    titles
        .draw(&Text::new(
            "one periodic wingbeat per case; dot: top of the stroke (t = 0), square: mid-stroke (t = T/2)",
            (20, 46),
            (FONT, 17).into_font().color(&BLACK.mix(0.75)),
        ))
        .map_err(err)?;
    for (i, w) in warnings.iter().enumerate() {
        titles
            .draw(&Text::new(
                format!("WARNING: {w}"),
                (20, 76 + 28 * i as i32),
                (FONT, 19).into_font().color(&WARN),
            ))
            .map_err(err)?;
    }
    let entries: Vec<(String, RGBColor, bool)> = cases
        .iter()
        .map(|(n, c, _)| (n.clone(), *c, false))
        .collect();
    legend_strip(&legend, &entries, 16)?;
    let halves = body.split_evenly((1, 2));
    let pitch = |s: &WingbeatSample| s.state.body.pitch.to_degrees();
    let rate = |s: &WingbeatSample| s.state.body.pitch_rate.to_degrees();
    let vx = |s: &WingbeatSample| s.state.body.vx;
    let vz = |s: &WingbeatSample| s.state.body.vz;
    phase_panel(
        &halves[0],
        cases,
        ("body pitch θb (deg)", "pitch rate dθb/dt (deg/s)"),
        (&pitch, &rate),
    )?;
    phase_panel(
        &halves[1],
        cases,
        (
            "forward velocity dXb/dt (m/s)",
            "vertical velocity dZb/dt (m/s)",
        ),
        (&vx, &vz),
    )?;
    root.present().map_err(err)?;
    Ok(())
}

/// A phase-plane panel of [`limit_cycle`]: `axes` = (x, y) descriptions, `of` = (x, y)
/// of a sample.
type Of<'g> = &'g dyn Fn(&WingbeatSample) -> f64;
fn phase_panel<DB: DrawingBackend>(
    area: &plotters::drawing::DrawingArea<DB, plotters::coord::Shift>,
    cases: &[(String, RGBColor, &[WingbeatSample])],
    axes: (&str, &str),
    of: (Of<'_>, Of<'_>),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (fx, fy) = of;
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(span_of(cases, fx), span_of(cases, fy))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(axes.0)
        .y_desc(axes.1)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .light_line_style(BLACK.mix(0.06))
        .draw()
        .map_err(err)?;
    for (_, c, s) in cases {
        let pts: Vec<(f64, f64)> = s.iter().map(|x| (fx(x), fy(x))).collect();
        chart
            .draw_series(LineSeries::new(pts, ShapeStyle::from(c).stroke_width(2)))
            .map_err(err)?;
        if let Some(first) = s.first() {
            chart
                .draw_series(std::iter::once(Circle::new(
                    (fx(first), fy(first)),
                    6,
                    c.filled(),
                )))
                .map_err(err)?;
        }
        if let Some(mid) = s.iter().find(|x| x.t_over_period >= 0.5) {
            let (x, y) = (fx(mid), fy(mid));
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((x, y)) + Rectangle::new([(-5, -5), (5, 5)], c.filled()),
                ))
                .map_err(err)?;
        }
    }
    Ok(())
}
