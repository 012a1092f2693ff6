//! Each follower's own sample instants: the clocks of the `network.sampling` block
//! ([`SamplingSpec`]: a period h_i and a jitter J_i per follower, with a default for all)
//! and the instants they give,
//! t_{i,k} = k·h_i + δ_{i,k}, δ_{i,0} = 0 (every follower samples at the start) and δ_{i,k}
//! uniform on [0, J_i) for k ≥ 1, drawn from the follower's own stream ([`stream`], keyed by
//! the network's seed and the follower's id, purpose [`Purpose::Jitter`]). With J_i < h_i
//! the instants strictly increase: t_{i,k+1} − t_{i,k} > h_i − J_i > 0.
//!
//! The controller does not know its jitter: it advances its observer over its period h_i
//! (the constant `Params::period` that `elsync export` deploys), while the plant holds its
//! torque over the actual interval.

use elsync_gains::Graph;

use super::spec::{SamplingSpec, SpecError};
use super::stream::{EdgeStream, Purpose};

/// A follower's resolved clock: period, jitter and stream.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// h_i (s).
    pub period: f64,
    /// J_i (s).
    pub jitter: f64,
    stream: EdgeStream,
}

impl Clock {
    /// A clock of period `period` (s) without jitter.
    #[must_use]
    pub fn regular(period: f64) -> Self {
        Self {
            period,
            jitter: 0.0,
            stream: EdgeStream::new(0, "", ""),
        }
    }

    /// t_{i,k} (s), see the module doc.
    #[must_use]
    pub fn instant(&self, k: u64) -> f64 {
        let t = self.period * k as f64;
        match k == 0 || self.jitter == 0.0 {
            true => t,
            false => t + self.jitter * self.stream.uniform(Purpose::Jitter, k),
        }
    }

    /// The number of instants before `horizon` (s): k < ⌈horizon/h_i − 10⁻⁹⌉ (at least one)
    /// and t_{i,k} < horizon.
    #[must_use]
    pub fn samples(&self, horizon: f64) -> u64 {
        let nominal = ((horizon / self.period) - 1e-9).ceil().max(1.0) as u64;
        match nominal > 1 && self.instant(nominal - 1) >= horizon {
            true => nominal - 1,
            false => nominal,
        }
    }
}

/// Instants of different followers closer than this fraction of the shortest period are one
/// event (k·h and k'·3h may differ by rounding where they coincide).
const MERGE: f64 = 1e-9;

/// Every follower's instants before a horizon, merged into one queue of events in time order.
#[derive(Debug, Clone)]
pub struct Events<'a> {
    clocks: &'a [Clock],
    /// Each follower's next sample number.
    next: Vec<u64>,
    /// Each follower's next instant (sampled or not).
    times: Vec<f64>,
    /// Each follower's number of instants before the horizon.
    samples: Vec<u64>,
    tolerance: f64,
}

impl<'a> Events<'a> {
    /// The queue of `clocks` up to `horizon` (s).
    #[must_use]
    pub fn new(clocks: &'a [Clock], horizon: f64) -> Self {
        let shortest = clocks
            .iter()
            .map(|c| c.period)
            .fold(f64::INFINITY, f64::min);
        Self {
            clocks,
            next: vec![0; clocks.len()],
            times: clocks.iter().map(|c| c.instant(0)).collect(),
            samples: clocks.iter().map(|c| c.samples(horizon)).collect(),
            tolerance: MERGE * shortest,
        }
    }

    /// The next event's time (s), the followers sampling at it written to `who` in follower
    /// order; `None` after the last.
    pub fn next(&mut self, who: &mut Vec<usize>) -> Option<f64> {
        who.clear();
        let pending = |i: &usize| self.next[*i] < self.samples[*i];
        let t = (0..self.clocks.len())
            .filter(pending)
            .map(|i| self.times[i])
            .fold(f64::INFINITY, f64::min);
        if t == f64::INFINITY {
            return None;
        }
        who.extend(
            (0..self.clocks.len()).filter(|i| pending(i) && self.times[*i] <= t + self.tolerance),
        );
        for &i in who.iter() {
            self.next[i] += 1;
            self.times[i] = self.clocks[i].instant(self.next[i]);
        }
        Some(t)
    }

    /// Where the plant runs to after the current event: the next event, or after the last
    /// one the earliest next instant of any follower (at or near the horizon).
    #[must_use]
    pub fn end(&self) -> f64 {
        let earliest = |pending: bool| {
            (0..self.clocks.len())
                .filter(|&i| !pending || self.next[i] < self.samples[i])
                .map(|i| self.times[i])
                .fold(f64::INFINITY, f64::min)
        };
        match earliest(true) {
            t if t.is_finite() => t,
            _ => earliest(false),
        }
    }

    /// True when follower i's next instant is the one at `end` (it samples there, or would).
    #[must_use]
    pub fn due(&self, i: usize, end: f64) -> bool {
        self.times[i] <= end + self.tolerance
    }
}

impl SamplingSpec {
    /// The clock of every follower of `graph`, in graph order, at the mode's period `h`
    /// (the default's default), with the streams of `seed`.
    ///
    /// # Errors
    /// An override of an id that is no follower, or given twice.
    pub fn clocks(&self, graph: &Graph, seed: u64, h: f64) -> Result<Vec<Clock>, SpecError> {
        let resolved = self.resolved(graph)?;
        Ok(graph
            .followers
            .iter()
            .zip(resolved)
            .map(|(id, c)| Clock {
                period: c.period.unwrap_or(h),
                jitter: c.jitter,
                stream: EdgeStream::new(seed, &id.0, &id.0),
            })
            .collect())
    }

    /// The clocks of `graph`'s followers under `seed` when they are not every follower at
    /// the mode's `h` without jitter (`None`: the plain sampled mode).
    ///
    /// # Errors
    /// As [`SamplingSpec::clocks`].
    pub fn own_clocks(
        &self,
        graph: &Graph,
        seed: u64,
        h: f64,
    ) -> Result<Option<Vec<Clock>>, SpecError> {
        match self.is_uniform(h) {
            true => Ok(None),
            false => self.clocks(graph, seed, h).map(Some),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clock(period: f64, jitter: f64, id: &str) -> Clock {
        Clock {
            period,
            jitter,
            stream: EdgeStream::new(3, id, id),
        }
    }

    /// With jitter the instants stay in [k h, k h + J), strictly increase, and the first is 0.
    #[test]
    fn jittered_instants_stay_in_their_window_and_increase() {
        let c = clock(1e-3, 9e-4, "1");
        assert_eq!(c.instant(0), 0.0);
        let ts: Vec<f64> = (0..10_000).map(|k| c.instant(k)).collect();
        for (k, w) in ts.windows(2).enumerate() {
            assert!(w[1] > w[0], "{k}: {} then {}", w[0], w[1]);
            let lo = 1e-3 * (k + 1) as f64;
            assert!(w[1] >= lo && w[1] < lo + 9e-4, "{k}: {}", w[1]);
        }
    }

    /// Without jitter, t_k = k h bit for bit (the plain sampled mode's instants).
    #[test]
    fn unjittered_instants_are_the_grid() {
        let c = clock(1e-3, 0.0, "1");
        for k in 0..1000u64 {
            assert_eq!(c.instant(k).to_bits(), (1e-3 * k as f64).to_bits());
        }
        assert_eq!(c.samples(1.0), 1000);
    }
}
