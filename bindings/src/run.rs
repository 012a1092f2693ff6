//! `elsync._elsync.Run`, behind `elsync.Simulation`: one finished run of the closed loop
//! ([`elsync::sim::run::Run`]), its summary as Python objects and every recorded quantity of
//! its time series as numpy arrays.

use elsync::sim::series::{FollowerSeries, TimeSeries, Vector};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// One vector quantity over time: shape (T, 2).
fn over_time(v: &Vector) -> Array2<f64> {
    Array2::from_shape_fn((v.values.len(), 2), |(k, c)| v.values[k][c])
}

/// Quantity `pick` of every follower: shape (T, N, 2).
fn per_follower<'a>(
    ts: &'a TimeSeries,
    pick: impl Fn(&'a FollowerSeries) -> &'a Vector,
) -> Array3<f64> {
    Array3::from_shape_fn((ts.len(), ts.followers.len(), 2), |(k, i, c)| {
        pick(&ts.followers[i]).values[k][c]
    })
}

/// Error norm `index` (of `ERROR_NAMES`) of every follower: shape (T, N).
fn error_norms(ts: &TimeSeries, index: usize) -> Array2<f64> {
    Array2::from_shape_fn((ts.len(), ts.followers.len()), |(k, i)| {
        ts.followers[i].errors[index].values[k]
    })
}

/// Every follower's two-component quantities, by name: the seven of both designs, then w
/// (the repaired design's correction) and σ, q̂₀ (the heterogeneous design's leader
/// observer) where the design has them (one design for all followers).
fn follower_vectors(ts: &TimeSeries) -> Vec<(&Vector, Array3<f64>)> {
    let Some(first) = ts.followers.first() else {
        return Vec::new();
    };
    let mut out: Vec<(&Vector, Array3<f64>)> = first
        .vectors()
        .iter()
        .enumerate()
        .map(|(index, v)| (*v, per_follower(ts, |f| f.vectors()[index])))
        .collect();
    if let Some(w) = &first.correction {
        out.push((w, per_follower(ts, |f| f.correction.as_ref().unwrap_or(w))));
    }
    for (index, v) in first.tracking.iter().flatten().enumerate() {
        let array = per_follower(ts, |f| f.tracking.as_ref().map_or(v, |t| &t[index]));
        out.push((v, array));
    }
    out
}

/// A finished run.
#[pyclass(frozen, module = "elsync._elsync")]
pub struct Run {
    inner: elsync::sim::run::Run,
}

impl Run {
    pub fn new(inner: elsync::sim::run::Run) -> Self {
        Self { inner }
    }
}

#[pymethods]
impl Run {
    /// The summary, the dict `elsync simulate --json` prints.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::values::serialize_to_python(py, &self.inner.summary)
    }

    /// {"ids": [...], "t": (T,), "leader": {"q", "qd", "x", "z": (T, 2)}, "followers":
    /// {name: (T, N, 2)}, "errors": {name: (T, N)}, "units": {name: unit or [unit, unit]}}.
    fn arrays<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let ts = &self.inner.series;
        let (out, units) = (PyDict::new(py), PyDict::new(py));
        let ids: Vec<&str> = ts.followers.iter().map(|f| f.id.as_str()).collect();
        out.set_item("ids", ids)?;
        out.set_item("t", Array1::from(ts.t.values.clone()).into_pyarray(py))?;
        units.set_item("t", ts.t.unit)?;
        let leader = PyDict::new(py);
        let l = &ts.leader;
        for v in [&l.q, &l.qd, &l.x, &l.z] {
            leader.set_item(v.name, over_time(v).into_pyarray(py))?;
        }
        out.set_item("leader", leader)?;
        let followers = PyDict::new(py);
        for (v, array) in follower_vectors(ts) {
            followers.set_item(v.name, array.into_pyarray(py))?;
            units.set_item(v.name, v.units)?;
        }
        out.set_item("followers", followers)?;
        let errors = PyDict::new(py);
        let first = ts.followers.first().map_or(&[][..], |f| &f.errors[..]);
        for (index, e) in first.iter().enumerate() {
            errors.set_item(e.name, error_norms(ts, index).into_pyarray(py))?;
            units.set_item(format!("error_{}", e.name), e.unit)?;
        }
        out.set_item("errors", errors)?;
        out.set_item("units", units)?;
        Ok(out)
    }

    /// The text of `elsync simulate`'s timeseries.csv.
    fn to_csv(&self) -> String {
        self.inner.series.to_csv()
    }
}
