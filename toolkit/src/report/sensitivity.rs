//! Which parameter of a sweep moves the tail error most: per numeric axis, Spearman's rank
//! correlation ρ between the axis's value and the cell's tail error, ranked by |ρ|. The tail
//! error of a cell is the largest, over its followers, of ‖q_i − q₀‖ over the last tenth of
//! the horizon (`agents.<id>.errors.position.tail_max`); a cell that did not finish (diverged,
//! failed, over budget, no spanning tree) counts as the worst tail of all (+∞, tied with the
//! others that did not finish). A rank correlation needs no model of how the error depends on
//! the parameter, only that it is monotone; it says nothing of interactions between axes,
//! and it is measured on the cells of the sweep, not proven.

use crate::sweep::row::Datum;
use crate::sweep::table::Table;

/// One axis's sensitivity.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// The axis's field, as the page names it.
    pub axis: String,
    /// Spearman's ρ of (value, tail error) over the cells; `None` when the axis or the tail
    /// is constant over them (no ranking possible).
    pub rho: Option<f64>,
}

/// Ranks of `v` (1-based), ties at their mean rank.
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && v[order[end]] == v[order[start]] {
            end += 1;
        }
        let mean = (start + end + 1) as f64 / 2.0;
        for &k in &order[start..end] {
            r[k] = mean;
        }
        start = end;
    }
    r
}

/// Spearman's ρ: Pearson's correlation of the ranks; `None` when either is constant.
#[must_use]
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    let (rx, ry) = (ranks(x), ranks(y));
    let mean = (x.len() + 1) as f64 / 2.0;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mean) * (b - mean);
        sxx += (a - mean) * (a - mean);
        syy += (b - mean) * (b - mean);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// Each row's tail error (see the module doc).
fn tails(table: &Table) -> Vec<f64> {
    let status = table.columns.iter().position(|c| c == "status");
    let tail_columns: Vec<usize> = (0..table.columns.len())
        .filter(|&c| {
            let name = &table.columns[c];
            name.starts_with("agents.") && name.ends_with(".errors.position.tail_max")
        })
        .collect();
    let ok = Datum::Text("ok".into());
    table
        .rows
        .iter()
        .map(|row| match status.is_some_and(|s| row[s] == ok) {
            true => tail_columns
                .iter()
                .filter_map(|&c| match row[c] {
                    Datum::Float(v) => Some(v),
                    _ => None,
                })
                .fold(0.0, f64::max),
            false => f64::INFINITY,
        })
        .collect()
}

/// The numeric axes `(field, column)` ranked by |ρ|, largest first (an axis without ρ last);
/// text axes are left out.
#[must_use]
pub fn ranking(table: &Table, axes: &[(String, usize)]) -> Vec<Sensitivity> {
    let tail = tails(table);
    let mut out: Vec<Sensitivity> = axes
        .iter()
        .filter_map(|(axis, column)| {
            let values: Option<Vec<f64>> = table
                .rows
                .iter()
                .map(|r| match r[*column] {
                    Datum::Float(v) => Some(v),
                    Datum::Int(i) => Some(i as f64),
                    _ => None,
                })
                .collect();
            values.map(|v| Sensitivity {
                axis: axis.clone(),
                rho: spearman(&v, &tail),
            })
        })
        .collect();
    out.sort_by(|a, b| {
        let key = |s: &Sensitivity| s.rho.map_or(-1.0, f64::abs);
        key(b).total_cmp(&key(a))
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spearman_is_one_for_monotone_and_none_for_constant() {
        let x = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(spearman(&x, &[1.0, 4.0, 9.0, 1e9]), Some(1.0));
        assert_eq!(spearman(&x, &[4.0, 3.0, 2.0, 1.0]), Some(-1.0));
        // +∞ (an unfinished cell) ranks last: the worst tail at the largest x gives ρ = 1/5.
        assert_eq!(spearman(&x, &[4.0, 3.0, 2.0, f64::INFINITY]), Some(0.2));
        assert_eq!(spearman(&x, &[2.0; 4]), None);
        assert_eq!(ranks(&[3.0, 1.0, 3.0]), vec![2.5, 1.0, 2.5]);
    }

    /// Axis `b` drives the tail (and an unfinished cell is the worst); `a` is noise: `b`
    /// ranks first with ρ = 1, a text axis is left out.
    #[test]
    fn the_axis_that_drives_the_tail_ranks_first() {
        let row = |a: f64, b: f64, status: &str, tail: f64| {
            vec![
                Datum::Float(a),
                Datum::Float(b),
                Datum::Text(status.into()),
                Datum::Float(tail),
                Datum::Text("g".into()),
            ]
        };
        let table = Table {
            columns: [
                "param.a",
                "param.b",
                "status",
                "agents.1.errors.position.tail_max",
                "param.graph",
            ]
            .map(String::from)
            .to_vec(),
            rows: vec![
                row(0.3, 1.0, "ok", 0.1),
                row(0.1, 2.0, "ok", 0.2),
                row(0.4, 3.0, "ok", 0.5),
                row(0.2, 4.0, "diverged", 0.0),
            ],
        };
        let axes = [("a", 0), ("b", 1), ("graph", 4)].map(|(n, c)| (n.to_string(), c));
        let r = ranking(&table, &axes);
        assert_eq!(r.len(), 2);
        assert_eq!((r[0].axis.as_str(), r[0].rho), ("b", Some(1.0)));
        assert!(r[1].rho.unwrap().abs() < 1.0);
    }
}
