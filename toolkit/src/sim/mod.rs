//! The closed loop of the paper, one concept per module. Data flows one way:
//!
//! ```text
//! scenario ──prepare──▶ Prepared (graph, models, ProofP)
//!     │
//!     ▼
//! agents::Agents: plant (equ01) · measurement · controller (x-map (15), observer
//!                 (ob-03)/(ob-08), law (eq_r2_in)) · network (cd-03) · leader
//!     │  continuous: closed_loop::ClosedLoop (an ODE, layout in `layout`)
//!     │  sampled:    sampled::SampledLoop (owns the controllers' states)
//!     ▼
//! run ──snapshots──▶ summary (Summary) + series (TimeSeries) + theorem (V_c of eq_r2_001)
//! ```
//!
//! - [`scenario`]: the scenario file, its checks, [`scenario::Prepared`].
//! - [`layout`]: where each state lives in the ODE vector.
//! - [`plant`]: the arm, eq. (equ01), from the true state.
//! - [`model_error`]: a relative error per parameter of the controllers' models.
//! - [`measurement`]: what a controller may read (positions; the path integral P).
//! - [`x_map`]: x of the errata's eq. (15) and its inverse.
//! - [`observer`]: the observers (ob-03)/(ob-08).
//! - [`controller`]: the law (cd-02)–(cd-05), (eq_r2_in); messages and inboxes.
//! - [`correction`]: the correction w of the repaired design (rp-01…rp-12) and of the
//!   heterogeneous design.
//! - [`exosystem`]: the leader's trajectory as the heterogeneous design's exosystem (hd-01),
//!   and the leader's own exosystem state η₀(t).
//! - [`network`]: who listens to whom, (L+B) applied to stacked 2-vectors.
//! - [`leader`]: q₀(t), z̄₀ of Assumption 1, the leader's state and message.
//! - [`limits`]: the divergence threshold and the limits on initial states, steps and rows.
//! - [`link`]: the sampled mode's network: delays, losses, quantisation, switching graphs.
//! - [`agents`]: the agents together; one instant's exchange of messages.
//! - [`closed_loop`]: the continuous-mode ODE.
//! - [`jacobian`]: the continuous-mode ODE's analytic Jacobian, assembled over the graph from
//!   the per-follower blocks emitted from CasADi.
//! - [`sampled`]: the sampled-data mode.
//! - [`snapshot`]: the true quantities of every agent at one instant.
//! - [`sparsity`]: which entries of the continuous loop's Jacobian can be nonzero.
//! - [`series`]: the typed time series and its CSV form.
//! - [`summary`]: per-error statistics and verdicts.
//! - [`theorem`]: eq. (eq_r2_them) for the scenario's gains, the V_c check of (eq_r2_16).
//! - [`run`]: one run end to end.
//! - [`vec2`]: arithmetic on 2-vectors.

pub mod agents;
pub mod closed_loop;
pub mod controller;
pub mod correction;
pub mod exosystem;
pub mod jacobian;
pub mod layout;
pub mod leader;
pub mod limits;
pub mod link;
pub mod measurement;
pub mod model_error;
pub mod network;
pub mod observer;
pub mod plant;
pub mod robot_source;
pub mod run;
pub mod sampled;
pub mod scenario;
pub mod series;
pub mod snapshot;
pub mod sparsity;
pub mod summary;
pub mod theorem;
pub mod vec2;
pub mod x_map;
