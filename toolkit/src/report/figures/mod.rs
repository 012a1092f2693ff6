//! The report's figures, drawn with plotters' SVG backend (text stays `<text>` elements, so
//! no font files are needed and the output does not depend on the machine's fonts).
//!
//! Shared here: the [`Figure`] type, sizes and fonts, a colour-blind-safe palette, and
//! [`line_chart`], which draws every x–y plot of the report (log axes are drawn as log₁₀ of
//! the data on a linear axis with power-of-ten tick labels).

pub mod graph;
pub mod sweep_map;
pub mod sweep_slice;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::error::ReportError;

/// Width and height of a full-width figure (px); the page scales it to the column width.
pub const SIZE: (u32, u32) = (960, 540);
/// Font of figure titles.
pub const TITLE_FONT: (&str, u32) = ("sans-serif", 26);
/// Font of axis descriptions.
pub const AXIS_FONT: (&str, u32) = ("sans-serif", 21);
/// Font of tick labels and legends.
pub const TICK_FONT: (&str, u32) = ("sans-serif", 18);

/// The Okabe–Ito palette (distinguishable with the common colour-vision deficiencies).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// The i-th palette colour (cycling).
#[must_use]
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// One figure of the page with the data behind it.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Element id in the page (`fig-…`).
    pub id: &'static str,
    /// Caption, plain text.
    pub caption: String,
    /// The inline SVG.
    pub svg: String,
    /// File name of the data beside `index.html`.
    pub data_file: String,
    /// The data (CSV or JSON).
    pub data: String,
}

/// The error type of a drawing closure.
pub type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Runs `draw` on a fresh white SVG canvas of `size` and returns the SVG text.
///
/// # Errors
/// [`ReportError::Figure`] with plotters' message.
pub fn render(
    id: &'static str,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> DrawResult,
) -> Result<String, ReportError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let result = root
            .fill(&WHITE)
            .map_err(Into::into)
            .and_then(|()| draw(&root))
            .and_then(|()| root.present().map_err(Into::into));
        result.map_err(|e| ReportError::Figure {
            figure: id,
            detail: e.to_string(),
        })?;
    }
    Ok(svg)
}

/// An axis: its description (quantity and unit), range in data units, and whether it is
/// logarithmic.
#[derive(Debug, Clone)]
pub struct Axis {
    /// Quantity and unit, e.g. "time t (s)".
    pub label: String,
    /// Range in data units (for a log axis: positive).
    pub range: (f64, f64),
    /// Logarithmic scale.
    pub log: bool,
}

impl Axis {
    /// A linear axis.
    #[must_use]
    pub fn linear(label: &str, range: (f64, f64)) -> Self {
        Axis {
            label: label.into(),
            range,
            log: false,
        }
    }

    /// A logarithmic axis over `range` widened to whole decades.
    #[must_use]
    pub fn log(label: &str, range: (f64, f64)) -> Self {
        Axis {
            label: label.into(),
            range: (
                10f64.powf(range.0.log10().floor()),
                10f64.powf(range.1.log10().ceil()),
            ),
            log: true,
        }
    }

    /// A logarithmic axis over exactly `range` (ticks only at the decades inside it).
    #[must_use]
    pub fn log_exact(label: &str, range: (f64, f64)) -> Self {
        Axis {
            label: label.into(),
            range,
            log: true,
        }
    }

    /// The drawn coordinate of a data value.
    #[must_use]
    pub fn map(&self, v: f64) -> f64 {
        if self.log {
            v.max(self.range.0).log10()
        } else {
            v
        }
    }

    pub(crate) fn drawn_range(&self) -> std::ops::Range<f64> {
        self.map(self.range.0)..self.map(self.range.1)
    }

    pub(crate) fn tick_label(&self, v: f64) -> String {
        if self.log {
            power_of_ten(v)
        } else {
            label_number(v)
        }
    }
}

/// "1e-3"-style labels at whole decades of a log axis, nothing between.
fn power_of_ten(v: f64) -> String {
    if (v - v.round()).abs() > 1e-9 {
        return String::new();
    }
    match v.round() as i32 {
        0 => "1".into(),
        1 => "10".into(),
        2 => "100".into(),
        -1 => "0.1".into(),
        e => format!("1e{e}"),
    }
}

/// A number for a table: 6 significant decimals, or scientific when tiny or huge.
pub(crate) fn num(v: f64) -> String {
    match v.abs() {
        a if a != 0.0 && !(1e-3..1e6).contains(&a) => format!("{v:.3e}"),
        _ => label_number(v),
    }
}

/// A figure's label: at most 6 decimals, without trailing zeros (plotters' default prints
/// e.g. "2.0000000000000004"); messages and tables use [`elsync_gains::number::shortest`].
#[must_use]
pub fn label_number(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" => "0".into(),
        _ => s.into(),
    }
}

/// How a series is stroked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stroke {
    /// Solid line.
    Solid,
    /// Dashed line.
    Dashed,
}

/// One curve of a line chart, in data units.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub colour: RGBColor,
    /// Solid or dashed.
    pub stroke: Stroke,
}

/// A labelled point (e.g. the chosen gains).
#[derive(Debug, Clone)]
pub struct Marker {
    /// Text beside the point.
    pub label: String,
    /// Where (data units).
    pub at: (f64, f64),
}

/// A shaded region between two curves sampled at the same x (data units).
#[derive(Debug, Clone)]
pub struct Band {
    /// Legend text.
    pub label: String,
    /// (x, lower, upper).
    pub points: Vec<(f64, f64, f64)>,
    /// Colour (drawn translucent).
    pub colour: RGBColor,
}

/// Everything [`line_chart`] draws.
#[derive(Debug, Clone)]
pub struct LineChart {
    /// Title above the plot.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Shaded bands, drawn first.
    pub bands: Vec<Band>,
    /// Curves.
    pub series: Vec<Series>,
    /// Marked points, drawn last.
    pub markers: Vec<Marker>,
}

/// Draws a line chart into `area`: axes with descriptions, light grid, legend.
///
/// # Errors
/// plotters' drawing errors.
pub fn line_chart(area: &DrawingArea<SVGBackend, Shift>, c: &LineChart) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .caption(&c.title, TITLE_FONT)
        .margin(14)
        .x_label_area_size(62)
        .y_label_area_size(92)
        .build_cartesian_2d(c.x.drawn_range(), c.y.drawn_range())?;
    let (xf, yf) = (|v: &f64| c.x.tick_label(*v), |v: &f64| c.y.tick_label(*v));
    chart
        .configure_mesh()
        .x_desc(c.x.label.as_str())
        .y_desc(c.y.label.as_str())
        .axis_desc_style(AXIS_FONT)
        .label_style(TICK_FONT)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()?;
    let mapped = |p: &(f64, f64)| (c.x.map(p.0), c.y.map(p.1));
    for b in &c.bands {
        let mut outline: Vec<(f64, f64)> = b
            .points
            .iter()
            .map(|&(x, lo, _)| mapped(&(x, lo)))
            .collect();
        outline.extend(b.points.iter().rev().map(|&(x, _, hi)| mapped(&(x, hi))));
        let colour = b.colour;
        chart
            .draw_series(std::iter::once(Polygon::new(
                outline,
                colour.mix(0.25).filled(),
            )))?
            .label(&b.label)
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 7), (x + 24, y + 7)], colour.mix(0.25).filled())
            });
    }
    for s in &c.series {
        let points: Vec<(f64, f64)> = s.points.iter().map(mapped).collect();
        let style = ShapeStyle::from(s.colour).stroke_width(3);
        let drawn = match s.stroke {
            Stroke::Solid => chart.draw_series(LineSeries::new(points, style))?,
            Stroke::Dashed => chart.draw_series(DashedLineSeries::new(points, 10, 6, style))?,
        };
        let colour = s.colour;
        drawn.label(&s.label).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3))
        });
    }
    for m in &c.markers {
        let at = mapped(&m.at);
        chart.draw_series(std::iter::once(
            EmptyElement::at(at)
                + Circle::new((0, 0), 7, BLACK.filled())
                + Text::new(m.label.clone(), (10, -26), TICK_FONT),
        ))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(TICK_FONT)
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(120, 120, 120))
        .draw()?;
    Ok(())
}

/// Formats a table of columns as CSV with a header (values in Rust's shortest round-trip
/// form; a non-finite value, e.g. an empty interval's end, is an empty cell).
#[must_use]
pub fn csv(header: &[&str], rows: &[Vec<f64>]) -> String {
    let mut out = header.join(",");
    out.push('\n');
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .map(|v| match v.is_finite() {
                true => format!("{v:e}"),
                false => String::new(),
            })
            .collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}
