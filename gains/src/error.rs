//! Errors of the gains crate: bad graphs and bad gains (the user's fault, exit code 2) and
//! numerical failures (ours, exit code 1).

use crate::node::NodeId;
use crate::number::shortest;

/// The largest ratio of two edge weights of one graph (10⁸): weights over eight orders of
/// magnitude are accepted; beyond, the extreme entries of H, Q and λ_min(Q) leave f64's
/// useful range (a ratio of 10²⁰⁰ made them infinite, an internal failure).
pub const WEIGHT_RATIO_LIMIT: f64 = 1e8;

/// Joins ids for messages: `1, 2, 3`.
fn list(ids: &[NodeId]) -> String {
    ids.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A communication graph that cannot be used. Nothing is computed from such a graph.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TopologyError {
    /// The graph has a leader but no followers.
    #[error("the graph has no followers")]
    NoFollowers,
    /// The graph has followers but no edges (an empty Laplacian is not a network).
    #[error("the graph has {followers} followers but no edges")]
    NoEdges {
        /// How many followers were listed.
        followers: usize,
    },
    /// A node id is listed twice (among the followers, or as leader and follower).
    #[error("node {id} is listed twice")]
    DuplicateNode {
        /// The repeated id.
        id: NodeId,
    },
    /// An edge names a node that is neither the leader nor a follower.
    #[error("edge {from} -> {to} names unknown node {unknown}")]
    UnknownNode {
        /// The edge's source.
        from: NodeId,
        /// The edge's target.
        to: NodeId,
        /// The id that is not in the graph.
        unknown: NodeId,
    },
    /// An edge from a node to itself.
    #[error("self-loop at node {node}")]
    SelfLoop {
        /// The node.
        node: NodeId,
    },
    /// The same (from, to) pair appears more than once.
    #[error("duplicate edge {from} -> {to}")]
    DuplicateEdge {
        /// The edge's source.
        from: NodeId,
        /// The edge's target.
        to: NodeId,
    },
    /// An edge whose weight is zero, negative, infinite or NaN.
    #[error("edge {from} -> {to} has weight {weight}; weights must be positive and finite")]
    BadWeight {
        /// The edge's source.
        from: NodeId,
        /// The edge's target.
        to: NodeId,
        /// The offending weight.
        weight: f64,
    },
    /// The weights into one follower (its in-degree plus pinning, the diagonal of L+B) sum
    /// beyond the largest finite number; named at the edge where the sum overflows.
    #[error("edge {from} -> {to}: the weights into {to} sum beyond the largest finite number")]
    WeightSumOverflow {
        /// The edge's source.
        from: NodeId,
        /// The receiving follower.
        to: NodeId,
    },
    /// The largest weight is more than [`WEIGHT_RATIO_LIMIT`] times the
    /// smallest: L+B is then too ill-conditioned for its verdicts to mean anything (scaling
    /// every weight by one factor changes nothing, so only the ratio is limited).
    #[error(
        "edge weights span a ratio of {ratio:e} (smallest {smallest}, largest {largest}), more than the limit {limit:e}",
        limit = WEIGHT_RATIO_LIMIT
    )]
    WeightRange {
        /// The edge with the smallest weight, as `from -> to`.
        smallest: String,
        /// The edge with the largest weight, as `from -> to`.
        largest: String,
        /// Largest weight / smallest weight.
        ratio: f64,
    },
    /// An edge into the leader: the leader receives no information from followers.
    #[error("edge {from} -> {leader} goes into the leader; the leader listens to no one")]
    EdgeIntoLeader {
        /// The follower the edge comes from.
        from: NodeId,
        /// The leader.
        leader: NodeId,
    },
    /// Assumption 2 fails: no directed spanning tree rooted at the leader.
    #[error(
        "Assumption 2 fails: the leader {leader} cannot reach follower(s) {}",
        list(ids)
    )]
    UnreachableFollowers {
        /// The leader.
        leader: NodeId,
        /// Every follower that no directed path from the leader reaches, in input order.
        ids: Vec<NodeId>,
    },
    /// A networkx node-link graph that does not say which node is the leader.
    #[error("node-link graph names no leader: set \"graph\": {{\"leader\": ID}} or use node id 0")]
    MissingLeader,
    /// The leader of a node-link graph is not among its nodes.
    #[error("the leader {leader} is not among the nodes")]
    LeaderNotANode {
        /// The leader named in `graph.leader`.
        leader: NodeId,
    },
    /// A file that mixes our format's keys with networkx's, or has neither.
    #[error("unrecognised graph format: {reason}")]
    UnknownFormat {
        /// What was found.
        reason: String,
    },
}

/// Gains or constants that the bounds cannot use (values in Rust's shortest round-trip form:
/// -1.7e308, not its 309 digits).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GainError {
    /// κ must be a finite number greater than 1 (eq. (cd-02)).
    #[error("kappa must be finite and > 1, got {}", shortest(*kappa))]
    KappaNotAboveOne {
        /// The value given.
        kappa: f64,
    },
    /// A gain or constant that must be positive and finite is not.
    #[error("{name} must be positive and finite, got {}", shortest(*value))]
    NotPositive {
        /// Which gain (`k_c1`, `k_o2`, ...).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// z̄₀ must be a finite non-negative number (Assumption 1).
    #[error("zbar0 must be finite and >= 0, got {}", shortest(*value))]
    NegativeZbar0 {
        /// The value given.
        value: f64,
    },
}

/// A numerical step failed on a valid graph. This is a bug or an ill-conditioned graph.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ComputeError {
    /// L+B could not be factorised.
    #[error("L+B is numerically singular: {detail}")]
    Singular {
        /// What the factorisation reported.
        detail: String,
    },
    /// Some h_i = ((L+B)^{-1} 1)_i is not positive: L+B is not a nonsingular M-matrix numerically.
    #[error("h_{index} = {} is not positive; L+B is not numerically a nonsingular M-matrix", shortest(*value))]
    NotMMatrix {
        /// 1-based follower number (row of L+B).
        index: usize,
        /// The computed h_i.
        value: f64,
    },
    /// A matrix that the theory says is positive definite is not, numerically.
    #[error("{matrix} is not positive definite: {detail}")]
    NotPositiveDefinite {
        /// Which matrix.
        matrix: &'static str,
        /// The evidence (smallest eigenvalue, or the failed factorisation).
        detail: String,
    },
    /// An eigenvalue or singular value computation did not converge.
    #[error("{what} did not converge: {detail}")]
    NoConvergence {
        /// Which computation.
        what: &'static str,
        /// Details.
        detail: String,
    },
    /// A computed quantity, once the weight scaling is undone, is not a finite number (or
    /// underflows to zero where it must be positive): the graph's weights put it beyond
    /// the range of f64. The verdicts do not depend on this (they are computed scaled).
    #[error("{quantity} = {} is outside the range of f64 numbers (extreme edge weights)", shortest(*value))]
    OutOfRange {
        /// Which quantity (`h_3`, `λ_min(Q) for lemma2's P`, ...).
        quantity: String,
        /// The value as computed (infinite, NaN or zero).
        value: f64,
    },
    /// The SDP solver failed or returned something unusable.
    #[error("SDP for the optimal P failed: {detail}")]
    Sdp {
        /// What went wrong.
        detail: String,
    },
}
