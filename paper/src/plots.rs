//! What every plot shares: fonts, colours, a curve over one wingbeat, the legend strip
//! and the time-series panel. Every time series shades the upstroke; legends sit in their
//! own strip, never on the data.

use batwing_model::wingbeat::WingbeatSample;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::PaperError;

/// The result of a plot.
pub(crate) type Result<T> = std::result::Result<T, PaperError>;

/// A plotting backend's error as a [`PaperError`].
pub(crate) fn err<E: std::fmt::Display>(e: E) -> PaperError {
    PaperError::plot(e)
}

/// Font family of every text.
pub(crate) const FONT: &str = "sans-serif";
/// Colour of the upstroke shading.
pub(crate) const UPSTROKE: RGBColor = RGBColor(225, 225, 225);
/// Colours of the curves, in order.
pub const PALETTE: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];
/// The colour of a case (ξ, Σ in degrees), the same in every figure: the paper's cases
/// have their own, any other case grey.
pub fn case_colour(twist: f64, fold_deg: f64) -> RGBColor {
    const CASES: [((f64, f64), RGBColor); 9] = [
        ((1.0, 0.0), RGBColor(31, 119, 180)),
        ((2.0, 0.0), RGBColor(255, 127, 14)),
        ((3.0, 0.0), RGBColor(44, 160, 44)),
        ((1.0, 45.0), RGBColor(148, 103, 189)),
        ((1.0, 90.0), RGBColor(140, 86, 75)),
        ((2.0, 45.0), RGBColor(23, 190, 207)),
        ((3.0, 45.0), RGBColor(214, 39, 40)),
        ((3.0, 90.0), RGBColor(227, 119, 194)),
        ((2.0, 90.0), RGBColor(188, 189, 34)),
    ];
    CASES
        .iter()
        .find(|((x, f), _)| (x - twist).abs() < 1e-9 && (f - fold_deg).abs() < 1e-6)
        .map_or(RGBColor(90, 90, 90), |(_, c)| *c)
}

/// Colour of warnings.
pub(crate) const WARN: RGBColor = RGBColor(200, 0, 0);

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
        samples: &[WingbeatSample],
        g: impl Fn(&WingbeatSample) -> f64,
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
pub(crate) fn legend_strip<DB: DrawingBackend>(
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
    if entries.len() > 3 || h as i32 > 2 * row_h {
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

/// Rows [`legend_strip`] needs for `labels` at `font_size` in an area `width` pixels wide
/// (text width estimated at 0.56 × the font size per character).
pub(crate) fn legend_rows<'l>(
    labels: impl Iterator<Item = &'l str>,
    font_size: u32,
    width: u32,
) -> usize {
    let mut rows = 1;
    let mut x = 10.0;
    for l in labels {
        let need = 64.0 + 0.56 * font_size as f64 * l.chars().count() as f64;
        if x + need > width as f64 && x > 10.0 {
            rows += 1;
            x = 10.0;
        }
        x += need;
    }
    rows
}

/// Legend entries of `lines`, one per distinct label.
pub(crate) fn entries_of(lines: &[Line]) -> Vec<(String, RGBColor, bool)> {
    let mut v: Vec<(String, RGBColor, bool)> = Vec::new();
    for l in lines {
        if !v.iter().any(|e| e.0 == l.label) {
            v.push((l.label.clone(), l.colour, l.dashed));
        }
    }
    v
}

/// A time-series panel over one wingbeat (t/T from 0 to 1) with the upstroke shaded.
pub(crate) fn panel<DB: DrawingBackend>(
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
    // Zero always in view: lift and thrust change sign over the wingbeat.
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

/// Tick text: at most four significant digits of the axis span, no "-0".
pub(crate) fn tick(v: f64, span: f64) -> String {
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
