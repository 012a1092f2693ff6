//! The scenario file: everything a simulation needs, as JSON (schema:
//! `schemas/scenario.schema.json`, example: `examples/paper_scenario.json`).
//! Every field has a default, and the defaults are the paper's Section V example, so `{}` is
//! that example.
//!
//! Choices the paper leaves open, documented here:
//! - gains: [`elsync_gains::Gains::default`], the paper's k_o1 = 3, k_o2 = 5, k_c1 = 5,
//!   k_c2 = 6, k_c3 = 3, and for κ (the paper gives none) the gains crate's κ* ≈ 1.287 that
//!   minimises the theorem's k_{c,2} bound (it is the same for every graph and every P).
//! - switching: tanh(s/ε) with ε = 0.01 (k_{c,3}/ε = 300: a stiff loop).
//! - initial state, paper style ([`Initial::RandomX`]): x_i(0) = scale·U[−1, 1]² (MATLAB's
//!   `rands`) drawn per follower in graph order from a ChaCha8 generator seeded by `seed`;
//!   q̇_i(0) = 0, so z_i(0) = 0; q_i(0) solves x(q) = x_i(0) for the errata's maps at rest with
//!   the path convention of [`crate::sim::x_map::path_from_rest`] (Newton on x₂ for q₂, then x₁ is
//!   linear in q₁); ẑ_i(0) = 0 as the paper says, and x̂_i(0) = 0, the zero initial state of
//!   an observer (the paper does not say; with x̂_i(0) = x_i(0) and q̇_i(0) = 0 the observer
//!   would start exact and stay exact, and its Fig. 4 shows non-trivial observation errors).
//!
//! In parts, each depending only on those before it:
//! - [`error`], what can be wrong: [`ScenarioError`].
//! - [`graph`], [`ScenarioGraph`], the graph typed when the scenario is read.
//! - [`types`], the schema, [`Scenario`] and its parts.
//! - [`check`], the field checks, a `validate` per part.
//! - [`located`], the field a serde error on a JSON value falls in.
//! - [`parse`], text or JSON value → [`Scenario`], strictly.
//! - [`prepared`], [`Scenario::prepare`] → [`Prepared`] and its typed updates
//!   ([`Prepared::with_gains`], [`Prepared::with_seed`], [`Prepared::with_integrator`], …),
//!   which check again only what they change and reuse the graph's analysis.

pub mod check;
pub mod error;
pub mod graph;
pub mod located;
pub mod parse;
pub mod prepared;
pub mod types;

pub use error::ScenarioError;
pub use graph::ScenarioGraph;
pub use prepared::{Checked, Prepared, TrackingDesign};
pub use types::{AgentInitial, Initial, Integrator, LeaderSpec, Mode, OutputSpec, Scenario};
