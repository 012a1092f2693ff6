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
//!
//! The heterogeneous design adds σ_i (rp-10) and η_i (hd-02) per follower. ẇ_i reads σ_i and,
//! through the feed-forward ẇ_ff (hd-03), η_i; so the message's ẑ'_i does, and the rows
//! that read an in-neighbour's message also read its σ_j and η_j; v_i adds ẅ_ff(η_i) (hd-04).
//! Hence:
//! - q̈ᵢ and the observer's rates: also σ_i, η_i and every in-neighbour's σ_j, η_j;
//! - ẇ_i: also σ_i and η_i; σ̇_i = β d_i: q_i and the in-neighbours' q_j;
//! - η̇_i = S η_i + μ [Σ a_ij (η_j − η_i) + b_i (η₀ − η_i)]: η_i and the in-neighbours' η_j
//!   (η₀ depends on t only).

use crate::integrate::jacobian::Pattern;
use crate::sim::layout::{self, Blocks, PATH, Q, QD, STRIDE, XHAT, ZHAT};
use crate::sim::network::Network;

/// The pattern of the closed loop of `network`'s followers with the design's `blocks`: the
/// correction block (the repaired and heterogeneous designs) and the tracking block (the
/// heterogeneous design).
#[must_use]
pub fn pattern(network: &Network, blocks: Blocks) -> Pattern {
    let n = network.len();
    let corrected = blocks.corrected;
    let dim = layout::dim(n, blocks);
    let p0 = layout::leader_path_index(n);
    let w = |i: usize| n * STRIDE + 1 + 2 * i..n * STRIDE + 3 + 2 * i;
    let tracking = |i: usize| {
        let k = layout::tracking_index(n, i, blocks);
        k..k + blocks.tracking
    };
    let angles = |i: usize| [i * STRIDE + Q, i * STRIDE + Q + 1];
    let mut rows: Vec<Vec<usize>> = vec![Vec::new(); dim];
    for i in 0..n {
        let b = i * STRIDE;
        let mut full: Vec<usize> = (b..b + STRIDE).collect();
        if corrected {
            full.extend(w(i));
        }
        full.extend(tracking(i));
        for &(j, _) in network.in_edges(i) {
            let bj = j * STRIDE;
            full.extend([bj + Q, bj + Q + 1, bj + PATH, bj + ZHAT, bj + ZHAT + 1]);
            if corrected {
                full.extend(w(j));
                for &(k, _) in network.in_edges(j) {
                    full.extend(angles(k));
                }
            }
            full.extend(tracking(j));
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
                rows[r].extend(tracking(i));
            }
            tracking_rows(network, blocks, i, &own, &mut rows);
        }
    }
    compress(rows)
}

/// Follower i's rows of σ̇_i (the columns `angles`, those of ẇ_i's disagreements) and of η̇_i
/// (its own η_i and its in-neighbours' η_j), when `blocks` has the tracking block.
fn tracking_rows(
    network: &Network,
    blocks: Blocks,
    i: usize,
    angles: &[usize],
    rows: &mut [Vec<usize>],
) {
    if blocks.tracking == 0 {
        return;
    }
    let n = network.len();
    let sigma = layout::tracking_index(n, i, blocks);
    let eta = |j: usize| {
        let k = layout::tracking_index(n, j, blocks) + 2;
        k..k + blocks.eta_len()
    };
    for row in &mut rows[sigma..sigma + 2] {
        *row = angles.to_vec();
    }
    let mut observer: Vec<usize> = eta(i).collect();
    for &(j, _) in network.in_edges(i) {
        observer.extend(eta(j));
    }
    for r in eta(i) {
        rows[r].clone_from(&observer);
    }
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
