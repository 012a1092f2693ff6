//! Which entries of the continuous closed loop's Jacobian ∂f/∂y can be nonzero, from the graph
//! alone (state layout: [`crate::sim::layout`]).
//!
//! Follower i's rates read, besides its own block:
//! - its in-neighbours' messages (x'_j, ẑ'_j) of (rp-01), (rp-04): x_j from q_j and P_j,
//!   ẑ_j, w_j; with the repaired design ẑ'_j = ẑ_j − ẇ_j, and ẇ_j (rp-02), (rp-03) reads q_j
//!   and the angles q_k of j's own in-neighbours k: a **two-hop** coupling;
//! - the leader's message when b_i > 0: x₀ reads P₀ (q₀, z₀ depend on t only);
//! - its own ẇ_i: its q_i and its in-neighbours' q_j.
//!
//! Row by row (the diagonal always included):
//! - q̇ᵢ = q̇ᵢ: the q̇ columns; Ṗᵢ = M₁₁(qᵢ₂) q̇ᵢ₁: q and q̇;
//! - q̈ᵢ, the observer's rates (ob-03)/(ob-08): the torque and the observer read everything
//!   above: the own block and w_i, every in-neighbour's message columns (q, P, ẑ, w) and, with
//!   the correction, the two-hop q_k; P₀ when b_i > 0;
//! - ẇ_i (rp-02): q_i, w_i and the in-neighbours' q_j;
//! - Ṗ₀ (the leader's path rate): t only, the diagonal.

use crate::integrate::jacobian::Pattern;
use crate::sim::layout::{self, PATH, Q, QD, STRIDE, XHAT, ZHAT};
use crate::sim::network::Network;

/// The pattern of the closed loop of `network`'s followers, with the correction block when
/// `corrected` (the repaired design).
#[must_use]
pub fn pattern(network: &Network, corrected: bool) -> Pattern {
    let n = network.len();
    let dim = layout::dim(
        n,
        layout::Blocks {
            corrected,
            ..layout::Blocks::default()
        },
    );
    let p0 = layout::leader_path_index(n);
    let w = |i: usize| n * STRIDE + 1 + 2 * i..n * STRIDE + 3 + 2 * i;
    let angles = |i: usize| [i * STRIDE + Q, i * STRIDE + Q + 1];
    let mut rows: Vec<Vec<usize>> = vec![Vec::new(); dim];
    for i in 0..n {
        let b = i * STRIDE;
        let mut full: Vec<usize> = (b..b + STRIDE).collect();
        if corrected {
            full.extend(w(i));
        }
        for &(j, _) in network.in_edges(i) {
            let bj = j * STRIDE;
            full.extend([bj + Q, bj + Q + 1, bj + PATH, bj + ZHAT, bj + ZHAT + 1]);
            if corrected {
                full.extend(w(j));
                for &(k, _) in network.in_edges(j) {
                    full.extend(angles(k));
                }
            }
        }
        if network.leader_weight(i) > 0.0 {
            full.push(p0);
        }
        for k in [QD, QD + 1, XHAT, XHAT + 1, ZHAT, ZHAT + 1] {
            rows[b + k].clone_from(&full);
        }
        for k in [Q, Q + 1] {
            rows[b + k] = vec![b + QD, b + QD + 1];
        }
        rows[b + PATH] = vec![b + Q, b + Q + 1, b + QD, b + QD + 1];
        if corrected {
            let mut own: Vec<usize> = angles(i).into();
            for &(j, _) in network.in_edges(i) {
                own.extend(angles(j));
            }
            for r in w(i) {
                rows[r].clone_from(&own);
            }
        }
    }
    compress(rows)
}

/// Rows of column lists (any order, repeats allowed) → a CSR pattern with the diagonal.
fn compress(rows: Vec<Vec<usize>>) -> Pattern {
    let mut row_starts = Vec::with_capacity(rows.len() + 1);
    row_starts.push(0);
    let mut columns = Vec::new();
    for (r, mut row) in rows.into_iter().enumerate() {
        row.push(r);
        row.sort_unstable();
        row.dedup();
        columns.extend(row);
        row_starts.push(columns.len());
    }
    Pattern {
        row_starts,
        columns,
    }
}
