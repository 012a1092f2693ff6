//! The scenario's closed-loop run as figures: the paper's Figs. 2–4 (position and velocity
//! tracking errors, velocity observation errors, per follower, log scale), the tracking
//! errors in the transformed coordinates x and z that the theorem is about, and the torques.

use super::error::ReportError;
use super::figures::{self, colour, Axis, Figure, LineChart, Series, Stroke};
use crate::sim::series::{FollowerSeries, TimeSeries};

/// At most this many points per plotted curve.
pub const MAX_POINTS: usize = 1000;
/// Errors are plotted down to this floor on log axes (below it they are rounding noise).
const LOG_FLOOR: f64 = 1e-12;

/// (t, value) pairs of one column, thinned to at most [`MAX_POINTS`].
pub(super) fn thinned(t: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    let stride = t.len().div_ceil(MAX_POINTS).max(1);
    t.iter()
        .zip(values)
        .step_by(stride)
        .map(|(&t, &v)| (t, v))
        .collect()
}

/// One plotted quantity of a follower.
type Column = fn(&FollowerSeries) -> Vec<f64>;

/// One figure: a column per follower (and optionally per joint) on one chart.
struct Spec {
    id: &'static str,
    title: &'static str,
    y_label: &'static str,
    /// (column, legend suffix, stroke).
    columns: &'static [(Column, &'static str, Stroke)],
    log: bool,
    caption: &'static str,
}

const SPECS: [Spec; 6] = [
    Spec {
        id: "fig-position",
        title: "Position tracking errors (paper's Fig. 2)",
        y_label: "‖q_i − q_0‖ (rad)",
        columns: &[(|f| f.errors[0].values.clone(), "", Stroke::Solid)],
        log: true,
        caption: "‖q_i(t) − q_0(t)‖ from the true plant states.",
    },
    Spec {
        id: "fig-velocity",
        title: "Velocity tracking errors (paper's Fig. 3)",
        y_label: "‖q̇_i − q̇_0‖ (rad/s)",
        columns: &[(|f| f.errors[1].values.clone(), "", Stroke::Solid)],
        log: true,
        caption: "‖q̇_i(t) − q̇_0(t)‖ from the true plant states.",
    },
    Spec {
        id: "fig-observer",
        title: "Velocity observation errors (paper's Fig. 4)",
        y_label: "‖ẑ_i − z_i‖ (model units)",
        columns: &[(|f| f.errors[5].values.clone(), "", Stroke::Solid)],
        log: true,
        caption: "‖ẑ_i − z_i‖: the observer's error in the velocity coordinates z = T(q)q̇ (eq. (equ02)); z₁ in kg·m²/s, z₂ in √kg·m/s.",
    },
    Spec {
        id: "fig-x",
        title: "Tracking errors in the transformed positions x",
        y_label: "‖x_i − x_0‖ (model units)",
        columns: &[(|f| f.errors[2].values.clone(), "", Stroke::Solid)],
        log: true,
        caption: "‖x_i − x_0‖, x of the errata's eq. (15): what Theorem 1 is about, with ‖z_i − z_0‖ below; x₁ in kg·m², x₂ in √kg·m.",
    },
    Spec {
        id: "fig-z",
        title: "Tracking errors in the transformed velocities z",
        y_label: "‖z_i − z_0‖ (model units)",
        columns: &[(|f| f.errors[3].values.clone(), "", Stroke::Solid)],
        log: true,
        caption: "‖z_i − z_0‖, z = T(q)q̇; z₁ in kg·m²/s, z₂ in √kg·m/s.",
    },
    Spec {
        id: "fig-torque",
        title: "Joint torques",
        y_label: "τ_i (N·m)",
        columns: &[
            (|f| f.tau.component(0), ", joint 1", Stroke::Solid),
            (|f| f.tau.component(1), ", joint 2", Stroke::Dashed),
        ],
        log: false,
        caption: "τ_i = u_i + G_i(q_i): joint 1 solid, joint 2 dashed.",
    },
];

/// The six time-series figures; the data of all of them is `timeseries.csv` (`csv`, the
/// series' [`TimeSeries::to_csv`]).
///
/// # Errors
/// [`ReportError::Figure`].
pub fn figures(ts: &TimeSeries, csv: &str) -> Result<Vec<Figure>, ReportError> {
    SPECS.iter().map(|spec| figure(ts, spec, csv)).collect()
}

fn figure(ts: &TimeSeries, spec: &Spec, csv: &str) -> Result<Figure, ReportError> {
    let mut series = Vec::new();
    for (i, f) in ts.followers.iter().enumerate() {
        for (column, legend, stroke) in spec.columns {
            series.push(Series {
                label: format!("follower {}{legend}", f.id),
                points: thinned(&ts.t.values, &column(f)),
                colour: colour(i),
                stroke: *stroke,
            });
        }
    }
    let text = Text {
        id: spec.id,
        title: spec.title.into(),
        y_label: spec.y_label,
        caption: spec.caption.into(),
    };
    let t_end = ts.t.values.last().copied().unwrap_or(1.0);
    time_figure(&text, spec.log, series, t_end, ("timeseries.csv", csv))
}

/// A time figure's words.
pub(super) struct Text {
    /// Element id.
    pub id: &'static str,
    /// Title.
    pub title: String,
    /// Vertical axis label.
    pub y_label: &'static str,
    /// Caption.
    pub caption: String,
}

/// A chart of `series` over [0, `t_end`] s (log or linear y fitted to the data), with its
/// data file (name, contents).
pub(super) fn time_figure(
    text: &Text,
    log: bool,
    series: Vec<Series>,
    t_end: f64,
    (data_file, data): (&str, &str),
) -> Result<Figure, ReportError> {
    let values = series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let y = if log {
        Axis::log(text.y_label, (lo.max(LOG_FLOOR), hi.max(LOG_FLOOR * 10.0)))
    } else {
        let pad = 0.05 * (hi - lo).max(1e-9);
        Axis::linear(text.y_label, (lo - pad, hi + pad))
    };
    let chart = LineChart {
        title: text.title.clone(),
        x: Axis::linear("time t (s)", (0.0, t_end)),
        y,
        bands: vec![],
        series,
        markers: vec![],
    };
    Ok(Figure {
        id: text.id,
        caption: text.caption.clone(),
        svg: figures::render(text.id, figures::SIZE, |a| figures::line_chart(a, &chart))?,
        data_file: data_file.into(),
        data: data.into(),
    })
}
