//! elsync: the paper's model (generated from CasADi), the closed-loop simulator, the gain
//! report and the HTML report.
//!
//! # Data flow
//!
//! ```text
//! symbolic/ (Python, CasADi) ──emit──▶ model::generated (M, C, G, T, D, f, x-maps, …)
//!                                         │
//! elsync-gains (graph → L+B, P, Q, bounds, SDP)   │
//!        │                                │
//!        ├──▶ gains_report (`elsync gains`, `elsync.gains`)
//!        ▼                                ▼
//!       sim: scenario ─prepare─▶ closed loop (plant · measurement · observer · controller
//!            · network · leader) ─run─▶ Summary + TimeSeries
//!        │
//!        ▼
//!       report (feature `report`: figures, sweep, HTML) ──▶ CLI (`src/main.rs`, feature `cli`)
//!                                                          and the Python bindings (bindings/)
//! ```
//!
//! # Where the paper's equations live
//!
//! | equation | module |
//! |---|---|
//! | (equ01) the arm, M, C, G | [`model`] (generated), [`sim::plant`] |
//! | (equ02), (equ14): T, D, f, δ | [`model::generated`] |
//! | errata eq. (15): the x-maps | [`sim::x_map`], [`sim::measurement`] (the path integral P) |
//! | (ob-03), (ob-08): the observers | [`sim::observer`] (the `elsync_follower` crate's) |
//! | (cd-02)–(cd-05), (eq_r2_in): the law | [`sim::controller`] (on `elsync_follower::Law`) |
//! | (cd-03) over the graph, L+B | [`sim::network`], `elsync_gains::matrices` |
//! | Assumption 1, z̄₀ | [`sim::leader`] |
//! | Lemma 2, (eq_r2_them), α₁…α₄ | `elsync_gains` (`analysis`, `bounds`, `sdp`) |
//! | (eq_r2_001), (eq_r2_16): V_c along a run | [`sim::theorem`] |
//!
//! # Modules
//!
//! - [`model`]: robot parameters and the generated model functions.
//! - [`sim`]: the scenario, the closed loop in both modes, runs, summary and time series.
//! - [`integrate`]: ODE integrators (RK4, DoPri5, DOP853, BDF, ESDIRK) and their tolerances.
//! - [`gains_report`]: the report of `elsync gains` (the same for the CLI and Python).
//! - `report` (feature `report`): the HTML report of `elsync report`.
//! - `sweep` (feature `sweep`): design sweeps, cells in parallel (rayon), their tidy table.
//! - [`urdf`]: a scenario's robot read from its URDF, checked to be the paper's planar 2R arm.
//! - [`input`]: reading JSON input with file, line and column in errors.
//! - [`output`]: writing an output directory's files all together or not at all.
//! - [`error`]: [`error::ErrorKind`], what kind of failure a library error is.
//! - [`export`]: one follower's controller as a crate of its own (`elsync export`).

pub mod error;
pub mod export;
pub mod gains_report;
pub mod input;
pub mod integrate;
pub mod model;
pub mod output;
#[cfg(feature = "report")]
pub mod report;
pub mod sim;
#[cfg(feature = "sweep")]
pub mod sweep;
pub mod urdf;
