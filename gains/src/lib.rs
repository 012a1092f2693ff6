//! Gain synthesis from a communication graph (graph and matrix math only, no robot code,
//! no I/O beyond (de)serialising its own types).
//!
//! Pipeline: [`GraphFile`] (our JSON or networkx node-link) → [`Topology`] →
//! [`Topology::validate`] (Assumption 2 and well-formedness) → [`Graph`] →
//! [`GraphAnalysis`] (L+B, H, P, Q, λ̄_P, λ_min(Q), σ̄(L+B), optionally the SDP's P) →
//! [`assess`] a [`Gains`] set against eq. (eq_r2_them) and the proof's α₁…α₄.
//!
//! In the workspace: `symbolic/` (the model, checked) → `elsync::model` (generated) →
//! this crate (the graph side, knows nothing of robots) and `elsync::sim` (the closed loop)
//! → `elsync::report` → the CLI and the Python bindings.
//!
//! # Modules
//!
//! - [`node`]: node ids (a leaf: shared by graphs, formats and errors).
//! - [`topology`]: graphs, edges and the checks of Assumption 2.
//! - [`format`](mod@format): the graph file formats.
//! - [`generate`]: graph families for tests and benchmarks.
//! - [`matrices`]: L+B and its products (sparse).
//! - [`spectra`]: eigenvalues and singular values (dense and Lanczos).
//! - [`analysis`]: Lemma 2's, the corrected and the SDP's P, with their constants.
//! - [`eigopt`]: the optimal diagonal P, certified (interior-point method for n ≤ 500, L-BFGS ascent with Noda's eigen-oracle above).
//! - [`sdp`]: the SDP for the optimal diagonal P (the dense reference for small n).
//! - [`repair`]: the repaired design's graph quantities and correction gain γ.
//! - [`bounds`]: [`Gains`] (the one gain type, the paper's values as its `Default`), the
//!   bound of eq. (eq_r2_them), α₁…α₄, κ*.
//! - [`error`]: what can go wrong, by kind (bad graph, bad gains, numerical failure).
//!
//! # Edge direction
//! An edge `from: j, to: i` means **i receives j's information**: a_ij = weight, and an
//! edge from the leader to i sets b_i = weight. In the paper's Fig. 1, the arrow 3 → 1
//! means follower 1 listens to follower 3, not the reverse. See [`topology`].
//!
//! # Which P the proof needs
//! The proof of Theorem 1 uses P in four places, and none of them needs Lemma 2's
//! particular P = diag(1/h_i):
//! 1. V_c = ½ sᵀ(P⊗I₂)s + ϖ/2 ‖x_r‖² (eq. (eq_r2_001)) must be positive definite: P ≻ 0.
//! 2. The identities from (eq_r2_03) to (eq_r2_07) —
//!    sᵀ(P(L+B)⊗I₂)((L+B)⊗I₂)⁻¹ = sᵀ(P⊗I₂) and
//!    sᵀ(P(L+B)⊗I₂)s = ½ sᵀ(Q⊗I₂)s — hold for every matrix P.
//! 3. The sign terms: with P = diag(p_i), p_i > 0,
//!    sᵀ(PL⊗I₂)sign(s) = Σ_i p_i Σ_j a_ij (‖s_i‖₁ − s_iᵀ sign(s_j)) ≥ 0 because
//!    s_iᵀ sign(s_j) ≤ ‖s_i‖₁; and the leader terms are Σ_i p_i b_i (−k_c3‖s_i‖₁ + s_iᵀż₀)
//!    ≤ Σ_i p_i b_i (z̄₀ − k_c3)‖s_i‖ ≤ 0 for k_c3 ≥ z̄₀, since p_i b_i ≥ 0. This step needs
//!    P *diagonal* with non-negative entries (a non-diagonal P would mix sign(s_j) into
//!    other rows).
//! 4. The bound (eq_r2_08) uses only ‖P‖ = λ̄_P, ‖P(L+B)‖ ≤ λ̄_P σ̄(L+B) and
//!    sᵀ(Q⊗I₂)s ≥ λ_min(Q)‖s‖², which is useful only if Q ≻ 0.
//!
//! So every positive diagonal P with Q = P(L+B) + (L+B)ᵀP ≻ 0 gives the theorem with its
//! own λ̄_P and λ_min(Q); Lemma 2 only supplies one such P. Since every term of the k_c2
//! bound carries one factor λ̄_P and the bound divides by λ_min(Q), the bound depends on P
//! only through λ_min(Q)/λ̄_P, which is invariant under P → cP. [`sdp`] maximises it.
//!
//! # Lemma 2 does not hold for every digraph
//! Lemma 2 claims Q ≻ 0 for P = diag(1/h_i). That is false in general. Counterexample
//! (unit weights): edges 0→1, 2→1, 3→1, 1→2, 3→2, 2→3 give h = (6, 8, 9) and
//! 72·Q = [[72, −21, −12], [−21, 36, −17], [−12, −17, 16]] with det(72·Q) = −144 < 0 (test
//! `lemma2_counterexample`). The construction that always works for a nonsingular
//! M-matrix A is P = diag(y_i/x_i) with x = A⁻¹1, y = A⁻ᵀ1: Q x = y/x + 1 > 0 with Q a
//! symmetric Z-matrix, so Q is a nonsingular M-matrix and positive definite. This crate
//! reports Lemma 2's P as the paper defines it, says when its Q is not positive definite
//! (it then gives no bound), and also reports this corrected P ([`PChoice::Corrected`]),
//! which gives a bound at any n; [`eigopt`] finds the best diagonal P from it (the SDP
//! of [`sdp`] is its dense reference for small n).

pub mod analysis;
pub mod bounds;
mod cholesky;
mod conic;
pub mod eigopt;
pub mod error;
pub mod format;
pub mod generate;
mod grouping;
mod incomplete;
mod lanczos;
pub mod matrices;
pub mod node;
pub mod number;
pub mod repair;
pub mod sdp;
pub mod spectra;
pub mod topology;

pub use analysis::{assess, Assessment, Extra, GraphAnalysis, PAnalysis, PChoice, RATE_NOTE};
pub use bounds::{optimal_kappa, Alphas, Constants, Gains};
pub use error::{ComputeError, GainError, TopologyError};
pub use format::GraphFile;
pub use topology::{Edge, Graph, NodeId, Topology};
