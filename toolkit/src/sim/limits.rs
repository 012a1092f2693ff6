//! The magnitudes a run may reach and the sizes a scenario may ask for: the divergence
//! threshold of a run and, two orders below it, the largest number a scenario may hold; the
//! shortest horizon and step; the most steps, state updates and time-series values a scenario
//! may need (checked before a run starts).

/// Largest magnitude of a state entry before a run is declared divergent.
pub const BLOW_UP: f64 = 1e8;

/// The largest magnitude of any number of a scenario outside its graph, seeds and step
/// counts (gains, γ, saturation, leader coefficients, robot parameters, initial states,
/// noise, times): two orders below the divergence threshold [`BLOW_UP`], and the limit of
/// `elsync gains` on gains.
pub const MAGNITUDE_LIMIT: f64 = 1e6;

/// The largest weighted in-degree of a follower (the sum of its in-edges' weights, its
/// coupling), the limit of a number derived from the graph: at the weight-ratio limit
/// (1e8) with unit weights elsewhere, so every graph that check admits at its scale keeps it,
/// and the coupling terms stay far from overflow (gains ≤ 1e6 times errors ≤ 1e8 times it are
/// below 1e22; weights of 1e300 ran NaN from the first step).
pub const IN_DEGREE_LIMIT: f64 = 1e8;

/// The largest magnitude of an initial state entry (q, q̇, x̂, ẑ, or the random scale).
pub const INITIAL_LIMIT: f64 = MAGNITUDE_LIMIT;

/// The shortest horizon (s): below it z̄₀ = sup ‖ż₀‖ over the horizon and the summary's
/// tail statistics lose their meaning (a horizon of 1e-300 s made z̄₀ vanish).
pub const MIN_HORIZON: f64 = 1e-3;

/// The shortest fixed step `dt` (s) of RK4 and of the sampled mode's plant.
pub const MIN_STEP: f64 = 1e-9;

/// The most follower-state-entry updates a fixed-step run may need: followers × the state
/// entries of a follower × steps (the paper's example needs 7.2e6; 20,000 followers at its
/// step need 3.6e10, which ran for more than a minute). An adaptive integrator's
/// `max_steps` (default 10,000,000 accepted plus rejected steps) is lowered to this over
/// followers × 9 state entries, so that no run does more work however stiff it is (the
/// paper's 4 followers keep 1e7 steps, 1,000 followers get 1,111,111).
pub const MAX_STATE_STEPS: f64 = 1e10;

/// The most numbers a run's time series may hold: rows × followers × the recorded values
/// of a follower ([`SERIES_VALUES_PER_FOLLOWER`]); 1.25e8 f64 are 1 GiB.
pub const MAX_SERIES_VALUES: f64 = 1.25e8;

/// The numbers a time series records per follower and row: 7 vectors of 2 and 6 errors.
pub const SERIES_VALUES_PER_FOLLOWER: f64 = 20.0;

/// The most states (followers × 9) of a run by a dense implicit method (`bdf`, `esdirk34`,
/// `dop853_bdf`), whose every Jacobian is n products by differences and a dense LU of O(n³):
/// 50 followers. Measured (`elsync simulate`, a directed ring leader → 1 → … → n → 1 with the
/// paper's gains and ε, dense `bdf` at rtol 1e-6, on 2 cores shared with other builds): a
/// 0.1-s run of 25 followers took 0.43 s (341 steps), of 50 followers 4.45 s (520 steps, 9 ms
/// a step), of 100 followers 36 s (563 steps, 64 ms a step) where `bdf_sparse` takes the
/// same 563 steps in 0.47 s; a 0.01-s run of 150 followers took 34 s, of 300 followers
/// 276 s, so a stiff 20-s run of a few hundred followers ran for hours. Above it
/// `bdf_sparse` (the same BDF on the sparse Jacobian) or `auto`.
pub const MAX_DENSE_STATES: usize = 450;

/// The smallest relative tolerance of an adaptive integrator: 10 × the f64 epsilon, the
/// bound below which Hairer's DOP853 stops with "tolerances are too small" (rounding alone
/// exceeds it; at rtol = 1e-16 the sparse BDF ran for minutes without finishing).
pub const MIN_RTOL: f64 = 10.0 * f64::EPSILON;

/// The most integration steps a fixed-step run (RK4 `dt`, sampled `dt`) may need.
pub const MAX_STEPS: f64 = 1e8;

/// The most rows the time series (CSV) of a run may have.
pub const MAX_CSV_ROWS: f64 = 1e7;

/// The largest stiffness of the switching layer that `auto` and `bdf_sparse` take: a
/// follower's weighted in-degree over ε of tanh/sat (its sliding variable s_i crosses the layer
/// |s| < ε within an error of ε over its in-degree). Measured on the paper's example (one edge's
/// weight raised, 5 s, rtol 1e-6): ε = 0.01 — `auto` fails at a weight of 1e6 ("too many
/// nonlinear solver failures"), `bdf_sparse` at 1e7 and runs 26,524 steps at 1e6; ε = 0.001 —
/// both fail at 1e5 and pass at 1e4; ε = 0.1 — both pass up to 1e7 (17,746–18,319 steps).
/// Every failure has in-degree/ε ≥ 1e8; at that stiffness DoPri5, the dense BDF and ESDIRK3(4)
/// did not finish 5 s within 120 s.
pub const SWITCHING_STIFFNESS_LIMIT: f64 = 1e8;
