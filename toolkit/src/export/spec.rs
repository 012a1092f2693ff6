//! One follower's constants for the follower crate, from a prepared scenario: its law (as the
//! simulator builds it), its in-edges in the simulator's order, b_i, the sampling period and
//! the observer's initial value.

use elsync_follower::{Law, ObserverState, Params, State};

use crate::export::error::ExportError;
use crate::sim::agents::Agents;
use crate::sim::layout;
use crate::sim::scenario::{Mode, Prepared};

/// A received message older than this many sampling periods at t_k raises a stale flag: the
/// message of the previous sample (one period of delay) is not stale, two periods are.
pub const STALE_PERIODS: f64 = 1.5;

/// Follower `id`'s constants.
#[derive(Debug, Clone, PartialEq)]
pub struct FollowerSpec {
    /// Its id in the scenario's graph.
    pub id: String,
    /// Its index among the followers (the `sender` of its messages).
    pub index: u32,
    /// Its model, gains, switching and design.
    pub law: Law,
    /// (index, a_ij) of every in-neighbour, in the order the simulator sums them.
    pub in_edges: Vec<(u32, f64)>,
    /// The ids of the in-neighbours, in the same order.
    pub in_ids: Vec<String>,
    /// b_i.
    pub leader_weight: f64,
    /// The sampling period h_i (s): the follower's `network.sampling` period, else `mode.h`.
    pub period: f64,
    /// (x̂ᵢ(0), ẑᵢ(0)) as the simulator initialises them.
    pub initial: ObserverState,
}

impl FollowerSpec {
    /// The constants of follower `id` of a scenario prepared in the sampled mode.
    ///
    /// # Errors
    /// [`ExportError::UnknownFollower`], [`ExportError::NotSampled`].
    pub fn new(prepared: &Prepared, id: &str) -> Result<Self, ExportError> {
        let checked = prepared.checked();
        let Mode::Sampled { h, .. } = prepared.scenario().mode else {
            return Err(ExportError::NotSampled);
        };
        let i = checked.ids.iter().position(|x| x == id).ok_or_else(|| {
            ExportError::UnknownFollower {
                id: id.to_string(),
                known: checked.ids.clone(),
            }
        })?;
        let agents = Agents::new(prepared);
        let edges = checked.network.in_edges(i);
        Ok(Self {
            id: id.to_string(),
            index: i as u32,
            law: *agents.controllers[i].law(),
            in_edges: edges.iter().map(|&(j, a)| (j as u32, a)).collect(),
            in_ids: edges.iter().map(|&(j, _)| checked.ids[j].clone()).collect(),
            leader_weight: checked.network.leader_weight(i),
            period: prepared
                .scenario()
                .network
                .as_ref()
                .and_then(|n| n.sampling.as_ref())
                .and_then(|s| s.period_of(id))
                .unwrap_or(h),
            initial: layout::observer_state(&agents.initial_state(prepared), i),
        })
    }

    /// Its in-degree N.
    #[must_use]
    pub fn in_degree(&self) -> usize {
        self.in_edges.len()
    }

    /// The follower crate's parameters, for an in-degree `N` equal to [`Self::in_degree`].
    ///
    /// # Errors
    /// [`ExportError::InDegree`] when `N` differs.
    pub fn params<const N: usize>(&self) -> Result<Params<N>, ExportError> {
        if N != self.in_degree() {
            return Err(ExportError::InDegree {
                expected: self.in_degree(),
                found: N,
            });
        }
        Ok(Params {
            law: self.law,
            id: self.index,
            neighbours: core::array::from_fn(|k| self.in_edges[k].0),
            weights: core::array::from_fn(|k| self.in_edges[k].1),
            leader_weight: self.leader_weight,
            period: self.period,
            max_age: self.max_age(),
        })
    }

    /// The staleness threshold: [`STALE_PERIODS`] periods.
    #[must_use]
    pub fn max_age(&self) -> f64 {
        STALE_PERIODS * self.period
    }

    /// The state before the first sample.
    #[must_use]
    pub fn initial_state(&self) -> State {
        State::new(self.initial)
    }
}
