//! Each follower's own sample instants: the `network.sampling` block (a period h_i and a
//! jitter J_i per follower, with a default for all) and the instants it gives,
//! t_{i,k} = k·h_i + δ_{i,k}, δ_{i,0} = 0 (every follower samples at the start) and δ_{i,k}
//! uniform on [0, J_i) for k ≥ 1, drawn from the follower's own stream ([`stream`], keyed by
//! the network's seed and the follower's id, purpose [`Purpose::Jitter`]). With J_i < h_i
//! the instants strictly increase: t_{i,k+1} − t_{i,k} > h_i − J_i > 0.
//!
//! The controller does not know its jitter: it advances its observer over its period h_i
//! (the constant `Params::period` that `elsync export` deploys), while the plant holds its
//! torque over the actual interval.

use serde::{Deserialize, Serialize};

use elsync_gains::number::shortest as short;
use elsync_gains::{Graph, NodeId};

use super::spec::{invalid, SpecError};
use super::stream::{EdgeStream, Purpose};

/// The `network.sampling` block: a default clock and per-follower overrides.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SamplingSpec {
    /// Every follower's clock unless `followers` says otherwise.
    pub default: ClockSpec,
    /// Per-follower overrides; a field left out is the default's.
    pub followers: Vec<FollowerClock>,
}

/// One follower's clock.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClockSpec {
    /// The sampling period h_i (s), > 0, an integer multiple of `mode.dt`; default `mode.h`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    /// The jitter J_i (s), in [0, h_i); default 0.
    pub jitter: f64,
}

/// One follower's overrides of the default [`ClockSpec`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FollowerClock {
    /// The follower.
    pub id: NodeId,
    /// Its period (s), default the default's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    /// Its jitter (s), default the default's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter: Option<f64>,
}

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
        let resolve = |id: &NodeId, c: ClockSpec| Clock {
            period: c.period.unwrap_or(h),
            jitter: c.jitter,
            stream: EdgeStream::new(seed, &id.0, &id.0),
        };
        let mut clocks: Vec<Clock> = graph
            .followers
            .iter()
            .map(|id| resolve(id, self.default))
            .collect();
        let mut seen = vec![false; clocks.len()];
        for (k, f) in self.followers.iter().enumerate() {
            let field = format!("network.sampling.followers[{k}].id");
            let Some(i) = graph.followers.iter().position(|id| *id == f.id) else {
                return Err(invalid(field, format!("{} is not a follower", f.id)));
            };
            if std::mem::replace(&mut seen[i], true) {
                return Err(invalid(field, format!("{} is given twice", f.id)));
            }
            clocks[i] = resolve(
                &f.id,
                ClockSpec {
                    period: f.period.or(self.default.period),
                    jitter: f.jitter.unwrap_or(self.default.jitter),
                },
            );
        }
        Ok(clocks)
    }

    /// Checks every field for `graph`, the mode's `h` and `dt` and the `horizon` (s): each
    /// period finite, > 0, at most the horizon and an integer multiple of dt; each jitter
    /// finite, ≥ 0 and < its period; every id a follower, once.
    ///
    /// # Errors
    /// [`SpecError`] naming the first invalid field.
    pub fn check_fields(
        &self,
        graph: &Graph,
        (h, dt): (f64, f64),
        horizon: f64,
    ) -> Result<(), SpecError> {
        check_clock("network.sampling.default", self.default, (h, dt), horizon)?;
        for (k, f) in self.followers.iter().enumerate() {
            let own = ClockSpec {
                period: f.period.or(self.default.period),
                jitter: f.jitter.unwrap_or(self.default.jitter),
            };
            check_clock(
                &format!("network.sampling.followers[{k}]"),
                own,
                (h, dt),
                horizon,
            )?;
        }
        self.clocks(graph, 0, h).map(|_| ())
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

    /// Follower `id`'s period when the block gives one (its own, else the default's).
    #[must_use]
    pub fn period_of(&self, id: &str) -> Option<f64> {
        let own = self.followers.iter().find(|f| f.id.0 == id);
        own.and_then(|f| f.period).or(self.default.period)
    }

    /// True when every follower samples at k·h exactly (period h, no jitter): the plain
    /// sampled mode.
    #[must_use]
    pub fn is_uniform(&self, h: f64) -> bool {
        let same = |c: ClockSpec| c.period.is_none_or(|p| p == h) && c.jitter == 0.0;
        same(self.default)
            && self.followers.iter().all(|f| {
                same(ClockSpec {
                    period: f.period.or(self.default.period),
                    jitter: f.jitter.unwrap_or(self.default.jitter),
                })
            })
    }
}

fn check_clock(
    field: &str,
    c: ClockSpec,
    (h, dt): (f64, f64),
    horizon: f64,
) -> Result<(), SpecError> {
    let period = c.period.unwrap_or(h);
    if c.period.is_some() {
        let f = format!("{field}.period");
        if !(period.is_finite() && period > 0.0 && period <= horizon) {
            return Err(invalid(
                f,
                format!(
                    "must be > 0 and at most the horizon {} s, got {}",
                    short(horizon),
                    short(period)
                ),
            ));
        }
        let ratio = period / dt;
        if (ratio - ratio.round()).abs() > 1e-9 * ratio || ratio.round() < 1.0 {
            return Err(invalid(
                f,
                format!(
                    "must be an integer multiple of mode.dt = {}, got {}",
                    short(dt),
                    short(period)
                ),
            ));
        }
    }
    match c.jitter.is_finite() && c.jitter >= 0.0 && c.jitter < period {
        true => Ok(()),
        false => Err(invalid(
            format!("{field}.jitter"),
            format!(
                "must be ≥ 0 and smaller than the period {} s, got {}",
                short(period),
                short(c.jitter)
            ),
        )),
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
