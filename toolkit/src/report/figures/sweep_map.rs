//! The empirical convergence map: one rectangle per (k_c2, κ) cell, coloured by how many of
//! its initial conditions converged (by a [`Criterion`]: x and z, or the positions q), with
//! the theorem's sufficient region (k_c2 above the bound) drawn on top for both P's, and the
//! legend in a panel to the right.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{colour, render, Axis, DrawResult, Figure, AXIS_FONT, SIZE, TICK_FONT, TITLE_FONT};
use crate::report::convergence_map::{kc2_range, Criterion, SweepResult};
use crate::report::error::ReportError;
use crate::report::region::{Region, KAPPA_RANGE};
use crate::sim::correction::Design;

/// Fill of a cell where every run converges.
pub const ALL: RGBColor = RGBColor(120, 200, 160);
/// Fill of a cell where some runs converge.
pub const SOME: RGBColor = RGBColor(240, 200, 110);
/// Fill of a cell where no run converges.
pub const NONE: RGBColor = RGBColor(225, 120, 100);
/// Width of the legend panel (px).
const LEGEND_WIDTH: i32 = 300;

/// Edges of `n` equal cells tiling `range` (in drawn coordinates).
pub fn edges(range: (f64, f64), n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| range.0 + (range.1 - range.0) * i as f64 / n as f64)
        .collect()
}

/// The stroke of the k_c2 bound of P number `k` (0: Lemma 2's, 1: the optimal).
pub fn bound_style(k: usize) -> ShapeStyle {
    ShapeStyle::from(colour(if k == 0 { 0 } else { 6 })).stroke_width(4)
}

fn map(
    area: &DrawingArea<SVGBackend, Shift>,
    sweep: &SweepResult,
    region: &Region,
    criterion: Criterion,
) -> DrawResult {
    let (lo, hi) = kc2_range(region);
    let x = Axis::log_exact("k_c2 (1/s), log scale", (lo, hi));
    let y = Axis::linear("κ (dimensionless)", KAPPA_RANGE);
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .x_label_area_size(62)
        .y_label_area_size(80)
        .build_cartesian_2d(x.drawn_range(), y.drawn_range())?;
    let (xf, yf) = (|v: &f64| x.tick_label(*v), |v: &f64| y.tick_label(*v));
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(40)
        .x_desc(x.label.as_str())
        .y_desc(y.label.as_str())
        .axis_desc_style(AXIS_FONT)
        .label_style(TICK_FONT)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .draw()?;
    let (nk, nc) = (sweep.kc2.len(), sweep.kappa.len());
    let (xe, ye) = (edges((x.map(lo), x.map(hi)), nk), edges(KAPPA_RANGE, nc));
    let n = sweep.config.initial_conditions as usize;
    chart.draw_series(sweep.cells.iter().enumerate().map(|(k, cell)| {
        let (i, j) = (k % nk, k / nk);
        let fill = match cell.count(criterion) {
            c if c == n => ALL,
            0 => NONE,
            _ => SOME,
        };
        Rectangle::new([(xe[i], ye[j]), (xe[i + 1], ye[j + 1])], fill.filled())
    }))?;
    for k in 0..2 {
        let pts: Vec<(f64, f64)> = (0..=400)
            .map(|s| KAPPA_RANGE.0 + (KAPPA_RANGE.1 - KAPPA_RANGE.0) * f64::from(s) / 400.0)
            .map(|kappa| (x.map(region.bound(k, kappa)), kappa))
            .filter(|p| p.0 <= x.map(hi))
            .collect();
        match k {
            0 => chart.draw_series(LineSeries::new(pts, bound_style(k)))?,
            _ => chart.draw_series(DashedLineSeries::new(pts, 12, 6, bound_style(k)))?,
        };
    }
    let g = region.gains;
    chart.draw_series(std::iter::once(
        EmptyElement::at((x.map(g.kc2), g.kappa))
            + Circle::new((0, 0), 8, BLACK.filled())
            + Text::new("chosen gains", (10, -26), TICK_FONT),
    ))?;
    Ok(())
}

fn legend(
    area: &DrawingArea<SVGBackend, Shift>,
    sweep: &SweepResult,
    region: &Region,
    criterion: Criterion,
) -> DrawResult {
    let n = sweep.config.initial_conditions;
    let what = match criterion {
        Criterion::Theorem => "",
        Criterion::Position => " in q",
    };
    let cells = [
        (ALL, format!("all {n} initial conditions converge{what}")),
        (SOME, format!("some converge{what}")),
        (NONE, format!("none converge{what}")),
    ];
    let mut y = 80;
    for (fill, text) in &cells {
        area.draw(&Rectangle::new([(10, y - 10), (40, y + 10)], fill.filled()))?;
        area.draw(&Text::new(text.clone(), (48, y - 9), TICK_FONT))?;
        y += 34;
    }
    y += 16;
    for k in 0..2 {
        area.draw(&PathElement::new(vec![(10, y), (40, y)], bound_style(k)))?;
        area.draw(&Text::new(
            format!("k_c2 bound, {}", region.p[k].0),
            (48, y - 9),
            TICK_FONT,
        ))?;
        y += 34;
    }
    area.draw(&Text::new(
        "theorem's region: right of a bound",
        (10, y),
        TICK_FONT,
    ))?;
    area.draw(&Circle::new((25, y + 44), 8, BLACK.filled()))?;
    area.draw(&Text::new("the scenario's gains", (48, y + 35), TICK_FONT))?;
    Ok(())
}

/// The map of `sweep` by `criterion` and its data (JSON of every run): `fig-sweep`
/// (`sweep.json`) for the paper's design by the theorem's criterion, `fig-sweep-position` for
/// the same runs by position, `fig-sweep-repaired` (`sweep_repaired.json`) for the repaired
/// design.
///
/// # Errors
/// [`ReportError::Figure`].
pub fn figure(
    sweep: &SweepResult,
    region: &Region,
    criterion: Criterion,
) -> Result<Figure, ReportError> {
    let (id, title, data_file) = match (sweep.design, criterion) {
        (Design::Paper, Criterion::Theorem) => (
            "fig-sweep",
            "Empirical convergence map and the theorem's sufficient region",
            "sweep.json",
        ),
        (Design::Paper, Criterion::Position) => (
            "fig-sweep-position",
            "Position convergence q_i → q_0, the paper's design",
            "sweep.json",
        ),
        (Design::Repaired { .. }, _) => (
            "fig-sweep-repaired",
            "Position convergence q_i → q_0, the repaired design (coarser grid)",
            "sweep_repaired.json",
        ),
        (Design::Heterogeneous { .. }, _) => (
            "fig-sweep-heterogeneous",
            "Position convergence q_i → q_0, the heterogeneous design, arms that differ (coarser grid)",
            "sweep_heterogeneous.json",
        ),
    };
    let svg = render(id, SIZE, |root| {
        let root = root.titled(title, TITLE_FONT)?;
        let (chart_area, legend_area) = root.split_horizontally(SIZE.0 as i32 - LEGEND_WIDTH);
        map(&chart_area, sweep, region, criterion)?;
        legend(&legend_area, sweep, region, criterion)
    })?;
    let data = serde_json::to_string_pretty(sweep).map_err(|e| ReportError::Figure {
        figure: id,
        detail: e.to_string(),
    })?;
    Ok(Figure {
        id,
        caption: String::new(),
        svg,
        data_file: data_file.into(),
        data: data + "\n",
    })
}
