//! The true quantities of every agent at one instant: what the summary, the time series and
//! the theorem's V_c check read (a leaf module: the run produces snapshots, they consume them).

use crate::sim::observer::ObserverState;
use crate::sim::plant::PlantState;

pub use crate::sim::leader::LeaderState;

/// The true quantities of one follower at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentSnapshot {
    /// True plant state.
    pub plant: PlantState,
    /// True x (errata eq. (15), with the true path integral), in the controller's model of
    /// its arm (the plant's own without a model error).
    pub x: [f64; 2],
    /// True z = T q̇, with T of the controller's model of its arm.
    pub z: [f64; 2],
    /// Observer state.
    pub observer: ObserverState,
    /// Applied torque.
    pub tau: [f64; 2],
    /// The correction w_i of the repaired design (rp-01), zero in the paper's design.
    pub correction: [f64; 2],
    /// The heterogeneous design's tracking states, `None` in the other designs.
    pub tracking: Option<TrackingSnapshot>,
}

/// A follower's tracking states in the heterogeneous design at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingSnapshot {
    /// σ_i of the integral term (rp-10).
    pub sigma: [f64; 2],
    /// C η_i: the follower's estimate of the leader's position from its leader observer
    /// (hd-02) (rad).
    pub leader_estimate: [f64; 2],
}
