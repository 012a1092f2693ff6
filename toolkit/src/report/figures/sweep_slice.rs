//! The figures of `elsync report --sweep` (the page of a sweep): a map of the
//! fraction of cells meeting a verdict over two axes (the report's convergence map's
//! colours, [`super::sweep_map`], graded), with the theorem's k_c2 bound where an axis is
//! k_c2, and one marginal plot per axis, stacked in one figure.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::sweep_map::{bound_style, ALL, NONE, SOME};
use super::{
    colour, label_number, line_chart, render, Axis, DrawResult, Figure, LineChart, Series, Stroke,
    AXIS_FONT, SIZE, TICK_FONT, TITLE_FONT,
};
use crate::report::error::ReportError;

/// The verdicts, in the order of the figures.
pub const VERDICTS: [Verdict; 3] = [Verdict::Converges, Verdict::Position, Verdict::Guaranteed];

/// What a cell's colour counts (the page of a sweep defines each in words).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Every follower's x and z errors converged.
    Converges,
    /// Every follower's position error converged.
    Position,
    /// The theorem's sufficient condition holds.
    Guaranteed,
}

impl Verdict {
    /// The legend's words.
    #[must_use]
    pub fn words(self) -> &'static str {
        match self {
            Verdict::Converges => "converge (x, z)",
            Verdict::Position => "converge in q",
            Verdict::Guaranteed => "the theorem guarantees",
        }
    }

    /// The id of its map.
    #[must_use]
    pub fn id(self) -> &'static str {
        match self {
            Verdict::Converges => "fig-sweep-slice",
            Verdict::Position => "fig-sweep-slice-position",
            Verdict::Guaranteed => "fig-sweep-slice-theorem",
        }
    }

    /// Its column in the figures' data.
    fn column(self) -> &'static str {
        match self {
            Verdict::Converges => "converges",
            Verdict::Position => "position",
            Verdict::Guaranteed => "guaranteed",
        }
    }
}

/// One cell's verdicts and the theorem's k_c2 bound at it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellVerdicts {
    /// In [`VERDICTS`]' order.
    pub met: [bool; 3],
    /// `theorem.assessment.kc2_bound` (absent if no P gives one).
    pub kc2_bound: Option<f64>,
}

/// The k_c2 field, where the theorem's bound is drawn.
pub const KC2: &str = "gains.kc2";
/// Width of the legend panel (px).
const LEGEND_WIDTH: i32 = 260;
/// Height of one marginal panel (px).
const PANEL_HEIGHT: u32 = 380;

/// One level of an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Its value (a bin's centre; a text value's index).
    pub value: f64,
    /// Its square's edges in drawn coordinates (log₁₀ on a log axis).
    pub edges: (f64, f64),
}

/// An axis's levels and the level of every cell.
#[derive(Debug, Clone)]
pub struct Levels {
    /// The axis's field (dotted).
    pub name: String,
    /// Drawn on a log scale.
    pub log: bool,
    /// The levels, in drawn order.
    pub levels: Vec<Level>,
    /// The text of each level of a text axis (`None` for numbers).
    pub texts: Option<Vec<String>>,
    /// Each cell's level.
    pub of_row: Vec<usize>,
}

impl Levels {
    /// A numeric axis.
    #[must_use]
    pub fn numeric(name: String, log: bool, levels: Vec<Level>, of_row: Vec<usize>) -> Self {
        Self {
            name,
            log,
            levels,
            texts: None,
            of_row,
        }
    }

    /// A text axis: level i at i.
    #[must_use]
    pub fn categorical(name: String, texts: Vec<String>, of_row: Vec<usize>) -> Self {
        let levels = (0..texts.len())
            .map(|i| Level {
                value: i as f64,
                edges: (i as f64 - 0.5, i as f64 + 0.5),
            })
            .collect();
        Self {
            name,
            log: false,
            levels,
            texts: Some(texts),
            of_row,
        }
    }

    /// The levels in words, for the page's table of axes.
    #[must_use]
    pub fn describe(&self) -> String {
        let words: Vec<String> = match &self.texts {
            Some(t) => t
                .iter()
                .enumerate()
                .map(|(i, s)| format!("{i}: {s}"))
                .collect(),
            None => self.levels.iter().map(|l| label_number(l.value)).collect(),
        };
        match words.len() {
            n if n > 8 => format!("{}, …, {} ({n} levels)", words[0], words[n - 1]),
            _ => words.join(", "),
        }
    }

    /// The drawn coordinate of a value.
    fn drawn(&self, v: f64) -> f64 {
        if self.log {
            v.log10()
        } else {
            v
        }
    }

    fn range(&self) -> (f64, f64) {
        let first = self.levels.first().map_or((0.0, 1.0), |l| l.edges);
        let last = self.levels.last().map_or((0.0, 1.0), |l| l.edges);
        (first.0, last.1)
    }

    fn label(&self) -> String {
        match (self.log, &self.texts) {
            (true, _) => format!("{}, log scale", self.name),
            (false, Some(_)) => format!("{} (level, see the table)", self.name),
            (false, None) => self.name.clone(),
        }
    }

    fn tick(&self, v: f64) -> String {
        match (self.log, &self.texts) {
            (true, _) if (v - v.round()).abs() < 1e-9 => label_number(10f64.powf(v.round())),
            (true, _) => String::new(),
            (false, Some(_)) if (v - v.round()).abs() < 1e-9 && v >= 0.0 => {
                format!("{}", v.round() as i64)
            }
            (false, Some(_)) => String::new(),
            (false, None) => label_number(v),
        }
    }
}

/// What a map draws: two axes and every cell's verdicts at its pair of levels.
#[derive(Debug, Clone)]
pub struct MapData<'a> {
    /// Horizontal axis.
    pub x: &'a Levels,
    /// Vertical axis.
    pub y: &'a Levels,
    /// Each cell's verdicts.
    pub cells: Vec<CellVerdicts>,
    /// Each cell's (x level, y level).
    pub at: Vec<(usize, usize)>,
}

/// Counts of one square: cells, and cells meeting each verdict.
type Counts = (usize, [usize; 3]);

fn squares(d: &MapData) -> Vec<Counts> {
    let (nx, ny) = (d.x.levels.len(), d.y.levels.len());
    let mut out = vec![(0, [0; 3]); nx * ny];
    for (c, &(i, j)) in d.cells.iter().zip(&d.at) {
        let s = &mut out[j * nx + i];
        s.0 += 1;
        for k in 0..3 {
            s.1[k] += usize::from(c.met[k]);
        }
    }
    out
}

/// The colour of a fraction: [`NONE`] at 0, [`SOME`] at ½, [`ALL`] at 1, linear between.
fn graded(f: f64) -> RGBColor {
    let mix = |a: RGBColor, b: RGBColor, t: f64| {
        let c = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * t).round() as u8;
        RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
    };
    match f {
        f if f <= 0.5 => mix(NONE, SOME, 2.0 * f.max(0.0)),
        f => mix(SOME, ALL, 2.0 * f.min(1.0) - 1.0),
    }
}

/// The theorem's bound on the k_c2 axis at each level of the other axis where all its cells
/// (that have one) share one bound, as (level, bound); and the number of levels skipped.
fn bound_points(d: &MapData, kc2_is_x: bool) -> (Vec<(usize, f64)>, usize) {
    let other = if kc2_is_x { d.y } else { d.x };
    let mut points = Vec::new();
    let mut skipped = 0;
    for j in 0..other.levels.len() {
        let mut bounds = d
            .cells
            .iter()
            .zip(&d.at)
            .filter(|(_, at)| (if kc2_is_x { at.1 } else { at.0 }) == j)
            .filter_map(|(c, _)| c.kc2_bound);
        match bounds.next() {
            Some(b) if bounds.all(|o| o == b) => points.push((j, b)),
            Some(_) => skipped += 1,
            None => {}
        }
    }
    (points, skipped)
}

fn draw_map(area: &DrawingArea<SVGBackend, Shift>, d: &MapData, k: usize) -> DrawResult {
    let (xr, yr) = (d.x.range(), d.y.range());
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .x_label_area_size(62)
        .y_label_area_size(80)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    let (xf, yf) = (|v: &f64| d.x.tick(*v), |v: &f64| d.y.tick(*v));
    let (xl, yl) = (d.x.label(), d.y.label());
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(40)
        .x_desc(xl.as_str())
        .y_desc(yl.as_str())
        .axis_desc_style(AXIS_FONT)
        .label_style(TICK_FONT)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .draw()?;
    let nx = d.x.levels.len();
    chart.draw_series(
        squares(d)
            .into_iter()
            .enumerate()
            .filter(|(_, s)| s.0 > 0)
            .map(|(q, s)| {
                let (xe, ye) = (d.x.levels[q % nx].edges, d.y.levels[q / nx].edges);
                let fill = graded(s.1[k] as f64 / s.0 as f64);
                Rectangle::new([(xe.0, ye.0), (xe.1, ye.1)], fill.filled())
            }),
    )?;
    for kc2_is_x in [true, false] {
        let axis = if kc2_is_x { d.x } else { d.y };
        if axis.name != KC2 || axis.texts.is_some() {
            continue;
        }
        let other = if kc2_is_x { d.y } else { d.x };
        let (lo, hi) = axis.range();
        let pts: Vec<(f64, f64)> = bound_points(d, kc2_is_x)
            .0
            .into_iter()
            .map(|(j, b)| (axis.drawn(b), other.drawn(other.levels[j].value)))
            .filter(|&(b, _)| b.is_finite() && (lo..=hi).contains(&b))
            .map(|(b, o)| if kc2_is_x { (b, o) } else { (o, b) })
            .collect();
        chart.draw_series(LineSeries::new(pts.clone(), bound_style(1)))?;
        chart.draw_series(
            pts.into_iter()
                .map(|p| Circle::new(p, 5, colour(6).filled())),
        )?;
    }
    Ok(())
}

fn draw_legend(area: &DrawingArea<SVGBackend, Shift>, words: &str, bound: bool) -> DrawResult {
    area.draw(&Text::new(
        format!("fraction that {words}"),
        (10, 60),
        TICK_FONT,
    ))?;
    let mut y = 100;
    for f in [1.0, 0.75, 0.5, 0.25, 0.0] {
        area.draw(&Rectangle::new(
            [(10, y - 10), (40, y + 10)],
            graded(f).filled(),
        ))?;
        area.draw(&Text::new(label_number(f), (48, y - 9), TICK_FONT))?;
        y += 30;
    }
    if bound {
        y += 16;
        area.draw(&PathElement::new(vec![(10, y), (40, y)], bound_style(1)))?;
        area.draw(&Text::new("k_c2 bound (theorem)", (48, y - 9), TICK_FONT))?;
    }
    Ok(())
}

/// The map of verdict number `k` of [`VERDICTS`]; its data (`sweep_slice.csv`) has
/// one line per square: both levels, cells, and cells meeting each verdict.
///
/// # Errors
/// [`ReportError::Figure`].
pub fn map(d: &MapData, k: usize) -> Result<Figure, ReportError> {
    let (id, words) = (VERDICTS[k].id(), VERDICTS[k].words());
    let has_bound = [d.x, d.y]
        .iter()
        .any(|a| a.name == KC2 && a.texts.is_none());
    let title = format!(
        "Fraction of cells that {words}: {} × {}",
        d.x.name, d.y.name
    );
    let svg = render(id, SIZE, |root| {
        let root = root.titled(&title, TITLE_FONT)?;
        let (chart, legend) = root.split_horizontally(SIZE.0 as i32 - LEGEND_WIDTH);
        draw_map(&chart, d, k)?;
        draw_legend(&legend, words, has_bound)
    })?;
    let nx = d.x.levels.len();
    let sq = squares(d);
    let mut data = format!("{},{},cells", d.x.name, d.y.name);
    for v in VERDICTS {
        data.push(',');
        data.push_str(v.column());
    }
    data.push('\n');
    for (q, s) in sq.iter().enumerate().filter(|(_, s)| s.0 > 0) {
        let (x, y) = (d.x.levels[q % nx].value, d.y.levels[q / nx].value);
        data.push_str(&format!(
            "{x:e},{y:e},{},{},{},{}\n",
            s.0, s.1[0], s.1[1], s.1[2]
        ));
    }
    let squares_shown = sq.iter().filter(|s| s.0 > 0).count();
    let bound_note = match (has_bound, d.x.name == KC2) {
        (false, _) => String::new(),
        (true, kc2_is_x) => match bound_points(d, kc2_is_x) {
            (p, 0) => format!(
                " The k_c2 bound is drawn at {} levels of the other axis.",
                p.len()
            ),
            (p, s) => format!(
                " The k_c2 bound is drawn at {} levels of the other axis; at {s} more its cells \
                 have different bounds (another axis changes it), so none is drawn there.",
                p.len()
            ),
        },
    };
    Ok(Figure {
        id,
        caption: format!(
            "{squares_shown} squares with cells ({nx} × {} levels), {} cells in all; colour: the \
             fraction of a square's cells that {words}.{bound_note}",
            d.y.levels.len(),
            d.cells.len(),
        ),
        svg,
        data_file: "sweep_slice.csv".into(),
        data,
    })
}

/// The fraction of cells at each level of `axis` meeting each verdict.
fn fractions(axis: &Levels, cells: &[CellVerdicts]) -> Vec<Counts> {
    let mut out = vec![(0, [0; 3]); axis.levels.len()];
    for (c, &l) in cells.iter().zip(&axis.of_row) {
        out[l].0 += 1;
        for k in 0..3 {
            out[l].1[k] += usize::from(c.met[k]);
        }
    }
    out
}

fn marginal_chart(axis: &Levels, cells: &[CellVerdicts]) -> (LineChart, Option<f64>) {
    let counts = fractions(axis, cells);
    let mut series: Vec<Series> = VERDICTS
        .iter()
        .enumerate()
        .map(|(k, v)| Series {
            label: v.words().into(),
            points: axis
                .levels
                .iter()
                .zip(&counts)
                .filter(|(_, c)| c.0 > 0)
                .map(|(l, c)| (l.value, c.1[k] as f64 / c.0 as f64))
                .collect(),
            colour: colour(k),
            stroke: Stroke::Solid,
        })
        .collect();
    let mut bounds = cells.iter().filter_map(|c| c.kc2_bound);
    let first = bounds.next();
    let bound = match first {
        Some(b) if axis.name == KC2 && axis.texts.is_none() && bounds.all(|o| o == b) => Some(b),
        _ => None,
    };
    let (lo, hi) = axis.range();
    let unscale = |v: f64| if axis.log { 10f64.powf(v) } else { v };
    let range = (unscale(lo), unscale(hi));
    if let Some(b) = bound.filter(|b| (range.0..=range.1).contains(b)) {
        series.push(Series {
            label: "k_c2 bound (theorem)".into(),
            points: vec![(b, 0.0), (b, 1.0)],
            colour: colour(6),
            stroke: Stroke::Dashed,
        });
    }
    let x = match axis.log {
        true => Axis::log_exact(&axis.label(), range),
        false => Axis::linear(&axis.label(), range),
    };
    let chart = LineChart {
        title: format!("Marginal over {}", axis.name),
        x,
        y: Axis::linear("fraction of cells", (0.0, 1.05)),
        bands: Vec::new(),
        series,
        markers: Vec::new(),
    };
    (chart, bound)
}

/// One marginal plot per axis (`fig-sweep-marginals`), stacked: the fraction of cells at
/// each level meeting each verdict, all other axes aggregated; where the axis is k_c2 and
/// every cell has the same bound, the bound as a dashed vertical line. Data
/// (`sweep_marginals.csv`): axis, level, cells, cells meeting each verdict.
///
/// # Errors
/// [`ReportError::Figure`].
pub fn marginals(axes: &[Levels], cells: &[CellVerdicts]) -> Result<Figure, ReportError> {
    let id = "fig-sweep-marginals";
    let charts: Vec<(LineChart, Option<f64>)> =
        axes.iter().map(|a| marginal_chart(a, cells)).collect();
    let height = PANEL_HEIGHT * axes.len().max(1) as u32;
    let svg = render(id, (SIZE.0, height), |root| {
        for (area, (chart, _)) in root
            .split_evenly((axes.len().max(1), 1))
            .iter()
            .zip(&charts)
        {
            line_chart(area, chart)?;
        }
        Ok(())
    })?;
    let mut data = String::from("axis,level,cells,converges,position,guaranteed\n");
    for a in axes {
        for (l, c) in a.levels.iter().zip(fractions(a, cells)) {
            if c.0 > 0 {
                data.push_str(&format!(
                    "{},{:e},{},{},{},{}\n",
                    a.name, l.value, c.0, c.1[0], c.1[1], c.1[2]
                ));
            }
        }
    }
    let bounds: Vec<String> = axes
        .iter()
        .zip(&charts)
        .filter_map(|(a, (_, b))| b.map(|b| format!("{}: {}", a.name, label_number(b))))
        .collect();
    let caption = format!(
        "One panel per axis ({}), all other axes aggregated: the fraction of the cells at each level that \
         converge (x, z), converge in q, and that the theorem guarantees.{}",
        axes.iter().map(|a| a.name.as_str()).collect::<Vec<_>>().join(", "),
        match bounds.is_empty() {
            true => String::new(),
            false => format!(" Dashed: the theorem's k_c2 bound ({}).", bounds.join("; ")),
        }
    );
    Ok(Figure {
        id,
        caption,
        svg,
        data_file: "sweep_marginals.csv".into(),
        data,
    })
}
