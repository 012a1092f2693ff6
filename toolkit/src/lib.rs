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
//! # Use
//!
//! The root re-exports what a user of the library needs: a [`Scenario`] (every field
//! defaults to the paper's Section V example), checked once into a [`Prepared`], changed by
//! its typed updates and run as often as needed into a [`Run`] (its [`Summary`] and
//! [`TimeSeries`]).
//!
//! ```
//! use elsync::{Gains, Integrator, Scenario, Tolerances};
//!
//! let scenario = Scenario { horizon: 0.05, ..Scenario::default() };
//! let prepared = scenario.prepare()?;
//! let run = elsync::run(&prepared)?;
//! assert_eq!(run.summary.agents.len(), 4);
//! assert_eq!(run.series.len(), 6); // t = 0, 0.01, …, 0.05
//!
//! let adaptive = Integrator::Dopri5(Tolerances { rtol: 1e-6, atol: 1e-8, max_steps: 100_000 });
//! let faster = prepared
//!     .with_gains(Gains { kc2: 40.0, ..Gains::default() })?
//!     .with_integrator(adaptive)?;
//! let run = elsync::run(&faster)?;
//! assert!(run.stats.rejected < run.stats.steps);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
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

pub use elsync_gains::Gains;
pub use error::ErrorKind;
pub use integrate::Tolerances;
pub use model::RobotParams;
pub use sim::correction::Design;
pub use sim::run::{run, run_scenario, Run, SimulateError};
pub use sim::scenario::{Integrator, Mode, Prepared, Scenario, ScenarioError, ScenarioGraph};
pub use sim::series::TimeSeries;
pub use sim::summary::Summary;
