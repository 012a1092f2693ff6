//! A sparse Jacobian by coloured finite differences (Curtis, Powell and Reid 1974): the
//! columns of a [`Pattern`] are grouped so that no two columns of a group share a row
//! (greedy colouring, columns in order, each taking the smallest colour none of its rows has
//! used yet), and one right-hand-side evaluation per group perturbs all its columns at once.
//! A Jacobian then costs 1 + (number of groups) evaluations instead of 1 + n; for a graph of
//! bounded degree the number of groups does not grow with the number of agents.
//!
//! The forward difference of column j uses δⱼ = √ε·max(|yⱼ|, 1), the same step as a dense
//! difference of that column, so both give the same values up to rounding when the pattern
//! is complete.

use super::jacobian::{by_columns, Pattern};
use super::ode::OdeSystem;

/// The column groups of a pattern and the scratch space of one coloured difference.
#[derive(Debug, Clone)]
pub struct ColouredDifference {
    /// The columns of each group.
    groups: Vec<Vec<usize>>,
    /// Column j's entries as (row, position in `Pattern::columns`):
    /// `by_column[column_starts[j]..column_starts[j + 1]]`.
    column_starts: Vec<usize>,
    by_column: Vec<(usize, usize)>,
    f0: Vec<f64>,
    f1: Vec<f64>,
    shifted: Vec<f64>,
}

impl ColouredDifference {
    /// The groups of `pattern` (a square pattern of dimension `row_starts.len() − 1`).
    #[must_use]
    pub fn new(pattern: &Pattern) -> Self {
        let n = pattern.row_starts.len() - 1;
        let (column_starts, by_column) = by_columns(pattern);
        let colour = greedy_colouring(pattern, &column_starts, &by_column);
        let count = colour.iter().max().map_or(0, |c| c + 1);
        let mut groups = vec![Vec::new(); count];
        for (j, &c) in colour.iter().enumerate() {
            groups[c].push(j);
        }
        Self {
            groups,
            column_starts,
            by_column,
            f0: vec![0.0; n],
            f1: vec![0.0; n],
            shifted: vec![0.0; n],
        }
    }

    /// The number of column groups (right-hand-side evaluations per Jacobian, besides f(y)).
    #[must_use]
    pub fn groups(&self) -> usize {
        self.groups.len()
    }

    /// Writes ∂f/∂y at (t, y) into `values` (one value per entry of the pattern this was built
    /// from, in its order): 1 + [`Self::groups`] evaluations of `sys`.
    pub fn jacobian<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        values: &mut [f64],
    ) {
        sys.rhs(t, y, &mut self.f0);
        self.shifted.copy_from_slice(y);
        for group in &self.groups {
            for &j in group {
                self.shifted[j] = y[j] + step(y[j]);
            }
            sys.rhs(t, &self.shifted, &mut self.f1);
            for &j in group {
                // The step actually taken, after rounding of y + δ.
                let delta = self.shifted[j] - y[j];
                for &(row, k) in &self.by_column[self.column_starts[j]..self.column_starts[j + 1]] {
                    values[k] = (self.f1[row] - self.f0[row]) / delta;
                }
                self.shifted[j] = y[j];
            }
        }
    }
}

/// The forward-difference step of an entry of value `v`.
fn step(v: f64) -> f64 {
    f64::EPSILON.sqrt() * v.abs().max(1.0)
}

/// A colour per column such that two columns with an entry in the same row differ.
fn greedy_colouring(
    pattern: &Pattern,
    column_starts: &[usize],
    by_column: &[(usize, usize)],
) -> Vec<usize> {
    let n = column_starts.len() - 1;
    let mut colour = vec![usize::MAX; n];
    // forbidden[c] == j marks colour c as taken by a neighbour of column j.
    let mut forbidden: Vec<usize> = Vec::new();
    for j in 0..n {
        for &(row, _) in &by_column[column_starts[j]..column_starts[j + 1]] {
            for &other in &pattern.columns[pattern.row_starts[row]..pattern.row_starts[row + 1]] {
                let c = colour[other];
                if c != usize::MAX {
                    forbidden[c] = j;
                }
            }
        }
        let c = (0..forbidden.len())
            .find(|&c| forbidden[c] != j)
            .unwrap_or_else(|| {
                forbidden.push(usize::MAX);
                forbidden.len() - 1
            });
        colour[j] = c;
    }
    colour
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tridiagonal pattern of size 7 needs 3 groups, and no two columns of a group share
    /// a row.
    #[test]
    fn tridiagonal_needs_three_groups() {
        let n: usize = 7;
        let mut row_starts = vec![0];
        let mut columns = Vec::new();
        for r in 0..n {
            columns.extend((r.saturating_sub(1)..(r + 2).min(n)).collect::<Vec<_>>());
            row_starts.push(columns.len());
        }
        let pattern = Pattern {
            row_starts,
            columns,
        };
        let d = ColouredDifference::new(&pattern);
        assert_eq!(d.groups(), 3);
        for group in &d.groups {
            for a in group {
                for b in group {
                    assert!(a == b || a.abs_diff(*b) > 2, "{group:?}");
                }
            }
        }
    }
}
