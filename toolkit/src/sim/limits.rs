//! The magnitudes a run may reach and the sizes a scenario may ask for: the divergence
//! threshold of a run and, two orders below it, the largest initial state; the most steps and
//! time-series rows a scenario may need (checked before a run starts).

/// Largest magnitude of a state entry before a run is declared divergent.
pub const BLOW_UP: f64 = 1e8;

/// The largest magnitude of an initial state entry (q, q̇, x̂, ẑ, or the random scale): two
/// orders below the divergence threshold [`BLOW_UP`].
pub const INITIAL_LIMIT: f64 = 1e6;

/// The most integration steps a fixed-step run (RK4 `dt`, sampled `dt`) may need.
pub const MAX_STEPS: f64 = 1e8;

/// The most rows the time series (CSV) of a run may have.
pub const MAX_CSV_ROWS: f64 = 1e7;
