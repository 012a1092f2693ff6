//! The scenario's `network` block (schema: `schemas/scenario.schema.json`, guide:
//! `docs/network.md`): what every edge of the graph does to the messages it carries, as a
//! default and per edge (leader → follower edges too), and how the graph switches. Parsed by
//! serde with the scenario; [`NetworkSpec::check_fields`] checks its fields against the
//! graph (`sim::link::schedule::check` adds the switching graphs' union check) before
//! anything runs and names the field of the first problem.

use serde::{Deserialize, Serialize};

use elsync_gains::{Graph, NodeId, TopologyError};

use elsync_gains::number::shortest as short;

/// The `network` block: a default link, per-edge overrides, the seed of the edges' random
/// streams and the switching of the graph.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NetworkSpec {
    /// Seed of every edge's random stream (each edge's stream is derived from it and the
    /// edge's ids, see `sim::link::stream`).
    pub seed: u64,
    /// What every edge does unless `edges` says otherwise.
    pub default: LinkSpec,
    /// Per-edge overrides; a field left out is the default's.
    pub edges: Vec<EdgeSpec>,
    /// Switching graphs and random edge failures, with their union check.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub switching: Option<SwitchingSpec>,
    /// Each follower's sampling period and jitter (`sim::link::clock`); default every
    /// follower at the mode's h without jitter.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sampling: Option<SamplingSpec>,
}

/// What one edge does to its messages.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinkSpec {
    /// The delay of each message.
    pub delay: Delay,
    /// Which messages are lost.
    pub drop: Drop,
    /// How the numbers of a message are quantised.
    pub quantiser: Quantiser,
}

/// One edge's overrides of the default [`LinkSpec`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeSpec {
    /// The sender (a follower or the leader).
    pub from: NodeId,
    /// The receiving follower.
    pub to: NodeId,
    /// Its delay, default the default's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay: Option<Delay>,
    /// Its drops, default the default's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drop: Option<Drop>,
    /// Its quantiser, default the default's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantiser: Option<Quantiser>,
}

/// The delay d_k of the message sent at sample k (s). It is used at the first sample at or
/// after t_k + d_k.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Delay {
    /// d_k = `seconds`.
    Constant {
        /// ≥ 0.
        seconds: f64,
    },
    /// d_k uniform on [min, max], independent per message (messages may overtake).
    Uniform {
        /// ≥ 0.
        min: f64,
        /// ≥ min.
        max: f64,
    },
    /// A random walk in [min, max] with |ḋ| ≤ rate < 1 (messages keep their order):
    /// d₀ uniform on [min, max], d_k = clamp(d_{k−1} + rate·h·U[−1, 1], min, max).
    RandomWalk {
        /// ≥ 0.
        min: f64,
        /// ≥ min.
        max: f64,
        /// The rate limit, in [0, 1).
        rate: f64,
    },
}

impl Default for Delay {
    fn default() -> Self {
        Self::Constant { seconds: 0.0 }
    }
}

/// Which messages are lost.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Drop {
    /// Every message arrives.
    #[default]
    None,
    /// Each message is lost with probability p, independently.
    Bernoulli {
        /// In [0, 1].
        p: f64,
    },
    /// Gilbert–Elliott bursts: a two-state Markov chain per edge, advanced once per message
    /// (good → bad with `p_bad`, bad → good with `p_good`), a message lost with `loss_good`
    /// in the good state and `loss_bad` in the bad one. Starts good.
    GilbertElliott {
        /// P(good → bad), in [0, 1].
        p_bad: f64,
        /// P(bad → good), in [0, 1].
        p_good: f64,
        /// Loss probability in the good state, in [0, 1] (default 0).
        #[serde(default)]
        loss_good: f64,
        /// Loss probability in the bad state, in [0, 1] (default 1).
        #[serde(default = "one")]
        loss_bad: f64,
    },
}

fn one() -> f64 {
    1.0
}

/// How each number of a message (x, ẑ, q, η; not the header) is quantised.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Quantiser {
    /// Sent as computed.
    #[default]
    None,
    /// v ↦ Δ·round(v/Δ).
    Uniform {
        /// Δ > 0.
        step: f64,
    },
    /// The logarithmic quantiser of density ρ: levels ±ρⁱ (i ∈ ℤ) and 0, v ↦ sign(v)·ρⁱ with
    /// ρⁱ/(1+δ) < |v| ≤ ρⁱ/(1−δ), δ = (1−ρ)/(1+ρ), so |Q(v) − v| ≤ δ|v|.
    Logarithmic {
        /// ρ in (0, 1).
        rho: f64,
    },
}

/// Switching graphs: a sequence of graphs with their start times and/or random edge
/// failures, checked before the run: over every window of `window` seconds the union of
/// the active graphs keeps a spanning tree rooted at the leader.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwitchingSpec {
    /// The window of the union check (s), > 0 and at most the horizon.
    pub window: f64,
    /// The graphs and their start times, increasing; before the first the scenario's graph.
    #[serde(default)]
    pub sequence: Vec<GraphAt>,
    /// Random edge failures on top of the sequence.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failures: Option<Failures>,
}

/// From `t` on, the active graph is `graph`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraphAt {
    /// Start time (s), ≥ 0.
    pub t: f64,
    /// The active edges.
    pub graph: ActiveGraph,
}

/// The active edges of a switching graph: edges of the scenario's graph (an edge left out
/// has weight 0 while this graph is active).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActiveGraph {
    /// The edges.
    pub edges: Vec<ActiveEdge>,
}

/// One active edge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActiveEdge {
    /// The sender.
    pub from: NodeId,
    /// The receiver.
    pub to: NodeId,
    /// Its weight, default the scenario graph's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight: Option<f64>,
}

/// Each edge fails and is repaired at random: an up edge fails over one sample with
/// probability 1 − exp(−`fail_rate`·h), a failed one is repaired with 1 − exp(−`repair_rate`·h).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Failures {
    /// Failures per second of an up edge, ≥ 0.
    pub fail_rate: f64,
    /// Repairs per second of a failed edge, ≥ 0.
    pub repair_rate: f64,
}

/// A `network` field with a value outside its domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("scenario field `{field}`: {problem}")]
pub struct SpecError {
    /// Dotted path of the field, e.g. `network.default.drop.p`.
    pub field: String,
    /// What is wrong with it.
    pub problem: String,
}

pub(crate) fn invalid(field: impl Into<String>, problem: impl Into<String>) -> SpecError {
    SpecError {
        field: field.into(),
        problem: problem.into(),
    }
}

/// One edge of the graph as the link layer sees it: sender (`None` for the leader),
/// receiver, weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GraphEdge {
    pub(crate) from: Option<usize>,
    pub(crate) to: usize,
    pub(crate) weight: f64,
}

/// The graph's edges in the link layer's slot order: the in-edges of follower 0, 1, … in
/// the order of `sim::network::Network` (its compressed rows), then the leader's edge of
/// each pinned follower in follower order.
pub(crate) fn graph_edges(graph: &Graph) -> Vec<GraphEdge> {
    let mut edges: Vec<GraphEdge> = (0..graph.len())
        .flat_map(|i| {
            graph
                .links
                .iter()
                .filter(move |l| l.to == i)
                .map(|l| GraphEdge {
                    from: Some(l.from),
                    to: l.to,
                    weight: l.weight,
                })
        })
        .collect();
    edges.extend(
        graph
            .pinning
            .iter()
            .enumerate()
            .filter(|(_, b)| **b > 0.0)
            .map(|(to, &weight)| GraphEdge {
                from: None,
                to,
                weight,
            }),
    );
    edges
}

/// The slot of edge `from → to` in `edges`, or an error naming `field`.
fn find_edge(
    graph: &Graph,
    edges: &[GraphEdge],
    from: &NodeId,
    to: &NodeId,
    field: &str,
) -> Result<usize, SpecError> {
    let index = |id: &NodeId| graph.followers.iter().position(|f| f == id);
    let sender = match *from == graph.leader {
        true => Some(None),
        false => index(from).map(Some),
    };
    let found = sender
        .zip(index(to))
        .and_then(|(from, to)| edges.iter().position(|e| e.from == from && e.to == to));
    found.ok_or_else(|| {
        invalid(
            field,
            format!("{from} → {to} is not an edge of the scenario's graph"),
        )
    })
}

/// The slot of every edge `from → to` of a list named `field` (`network.edges`, a switching
/// graph's `edges`), each an edge of `graph` and listed once: a repeated edge is refused with
/// the scenario graph's own error ([`TopologyError::DuplicateEdge`]), naming its entry.
pub(crate) fn slots_once<'a>(
    graph: &Graph,
    edges: &[GraphEdge],
    named: impl Iterator<Item = (&'a NodeId, &'a NodeId)>,
    field: &str,
) -> Result<Vec<usize>, SpecError> {
    let mut seen = vec![false; edges.len()];
    let mut slots = Vec::new();
    for (k, (from, to)) in named.enumerate() {
        let field = format!("{field}[{k}]");
        let slot = find_edge(graph, edges, from, to, &field)?;
        if std::mem::replace(&mut seen[slot], true) {
            let repeated = TopologyError::DuplicateEdge {
                from: from.clone(),
                to: to.clone(),
            };
            return Err(invalid(field, repeated.to_string()));
        }
        slots.push(slot);
    }
    Ok(slots)
}

/// `v` must be finite and ≥ 0.
fn non_negative(field: &str, v: f64) -> Result<(), SpecError> {
    match v.is_finite() && v >= 0.0 {
        true => Ok(()),
        false => Err(invalid(
            field,
            format!("must be finite and ≥ 0, got {}", short(v)),
        )),
    }
}

/// `p` must be a probability, in [0, 1].
fn probability(field: &str, p: f64) -> Result<(), SpecError> {
    match (0.0..=1.0).contains(&p) {
        true => Ok(()),
        false => Err(invalid(
            field,
            format!("a probability must be in [0, 1], got {}", short(p)),
        )),
    }
}

impl Delay {
    /// The largest delay it can give (s).
    #[must_use]
    pub fn max(&self) -> f64 {
        match *self {
            Self::Constant { seconds } => seconds,
            Self::Uniform { max, .. } | Self::RandomWalk { max, .. } => max,
        }
    }

    fn check(&self, field: &str, horizon: f64) -> Result<(), SpecError> {
        let range = |min: f64, max: f64| {
            non_negative(&format!("{field}.min"), min)?;
            non_negative(&format!("{field}.max"), max)?;
            match max >= min {
                true => Ok(()),
                false => Err(invalid(
                    format!("{field}.max"),
                    format!("must be ≥ min = {}, got {}", short(min), short(max)),
                )),
            }
        };
        match *self {
            Self::Constant { seconds } => non_negative(&format!("{field}.seconds"), seconds)?,
            Self::Uniform { min, max } => range(min, max)?,
            Self::RandomWalk { min, max, rate } => {
                range(min, max)?;
                if !(rate.is_finite() && (0.0..1.0).contains(&rate)) {
                    return Err(invalid(
                        format!("{field}.rate"),
                        format!(
                            "the rate limit |ḋ| must be in [0, 1) (messages keep their order), got {}",
                            short(rate)
                        ),
                    ));
                }
            }
        }
        match self.max() <= horizon {
            true => Ok(()),
            false => Err(invalid(
                field,
                format!(
                    "a delay of {} s exceeds the horizon {} s",
                    short(self.max()),
                    short(horizon)
                ),
            )),
        }
    }
}

impl Drop {
    fn check(&self, field: &str) -> Result<(), SpecError> {
        let f = |name: &str| format!("{field}.{name}");
        match *self {
            Self::None => Ok(()),
            Self::Bernoulli { p } => probability(&f("p"), p),
            Self::GilbertElliott {
                p_bad,
                p_good,
                loss_good,
                loss_bad,
            } => {
                probability(&f("p_bad"), p_bad)?;
                probability(&f("p_good"), p_good)?;
                probability(&f("loss_good"), loss_good)?;
                probability(&f("loss_bad"), loss_bad)
            }
        }
    }
}

impl Quantiser {
    fn check(&self, field: &str) -> Result<(), SpecError> {
        match *self {
            Self::None => Ok(()),
            Self::Uniform { step } => match step.is_finite() && step > 0.0 {
                true => Ok(()),
                false => Err(invalid(
                    format!("{field}.step"),
                    format!("must be finite and > 0, got {}", short(step)),
                )),
            },
            Self::Logarithmic { rho } => match rho > 0.0 && rho < 1.0 {
                true => Ok(()),
                false => Err(invalid(
                    format!("{field}.rho"),
                    format!("the density ρ must be in (0, 1), got {}", short(rho)),
                )),
            },
        }
    }
}

impl LinkSpec {
    fn check(&self, field: &str, horizon: f64) -> Result<(), SpecError> {
        self.delay.check(&format!("{field}.delay"), horizon)?;
        self.drop.check(&format!("{field}.drop"))?;
        self.quantiser.check(&format!("{field}.quantiser"))
    }
}

impl EdgeSpec {
    /// The default with this edge's overrides.
    #[must_use]
    pub fn over(&self, default: &LinkSpec) -> LinkSpec {
        LinkSpec {
            delay: self.delay.unwrap_or(default.delay),
            drop: self.drop.unwrap_or(default.drop),
            quantiser: self.quantiser.unwrap_or(default.quantiser),
        }
    }
}

impl NetworkSpec {
    /// True when every message arrives at once, unchanged, on a static graph.
    #[must_use]
    pub fn is_perfect(&self) -> bool {
        let perfect = LinkSpec::default();
        self.default == perfect
            && self.edges.iter().all(|e| e.over(&self.default) == perfect)
            && self.switching.is_none()
    }

    /// The resolved link of every slot of [`graph_edges`].
    ///
    /// # Errors
    /// An override of an edge that is not in the graph, or given twice.
    pub(crate) fn links(&self, graph: &Graph) -> Result<Vec<LinkSpec>, SpecError> {
        let edges = graph_edges(graph);
        let mut links = vec![self.default; edges.len()];
        let named = self.edges.iter().map(|e| (&e.from, &e.to));
        for (slot, e) in slots_once(graph, &edges, named, "network.edges")?
            .into_iter()
            .zip(&self.edges)
        {
            links[slot] = e.over(&self.default);
        }
        Ok(links)
    }

    /// Checks every field for `graph` and `horizon` (s): delays finite, ≥ 0, min ≤ max,
    /// within the horizon, a rate limit in [0, 1); probabilities in [0, 1]; quantisers'
    /// Δ > 0 and ρ in (0, 1); every edge named is an edge of the graph, once; the switching
    /// fields (not their union).
    ///
    /// # Errors
    /// [`SpecError`] naming the first invalid field.
    pub fn check_fields(&self, graph: &Graph, horizon: f64) -> Result<(), SpecError> {
        self.default.check("network.default", horizon)?;
        for (k, e) in self.edges.iter().enumerate() {
            e.over(&self.default)
                .check(&format!("network.edges[{k}]"), horizon)?;
        }
        self.links(graph)?;
        match &self.switching {
            Some(s) => s.check_fields(graph, horizon),
            None => Ok(()),
        }
    }
}

impl SwitchingSpec {
    /// Checks the fields (not the union): the window, the times (increasing, before the
    /// horizon), the edges (each once), the weights, the rates.
    pub(crate) fn check_fields(&self, graph: &Graph, horizon: f64) -> Result<(), SpecError> {
        let window = self.window;
        if !(window.is_finite() && window > 0.0 && window <= horizon) {
            return Err(invalid(
                "network.switching.window",
                format!(
                    "must be > 0 and at most the horizon {} s, got {}",
                    short(horizon),
                    short(window)
                ),
            ));
        }
        let edges = graph_edges(graph);
        let mut last = f64::NEG_INFINITY;
        for (k, g) in self.sequence.iter().enumerate() {
            let field = format!("network.switching.sequence[{k}]");
            non_negative(&format!("{field}.t"), g.t)?;
            if g.t >= horizon {
                return Err(invalid(
                    format!("{field}.t"),
                    format!(
                        "starts at {} s, at or after the horizon {} s: it would never be active",
                        short(g.t),
                        short(horizon)
                    ),
                ));
            }
            if g.t <= last {
                return Err(invalid(
                    format!("{field}.t"),
                    format!(
                        "times must increase, got {} after {}",
                        short(g.t),
                        short(last)
                    ),
                ));
            }
            last = g.t;
            let named = g.graph.edges.iter().map(|e| (&e.from, &e.to));
            slots_once(graph, &edges, named, &format!("{field}.graph.edges"))?;
            for (m, e) in g.graph.edges.iter().enumerate() {
                let field = format!("{field}.graph.edges[{m}]");
                if let Some(w) = e.weight {
                    if !(w.is_finite() && w > 0.0) {
                        return Err(invalid(
                            format!("{field}.weight"),
                            format!("must be finite and > 0, got {}", short(w)),
                        ));
                    }
                }
            }
        }
        if let Some(f) = &self.failures {
            non_negative("network.switching.failures.fail_rate", f.fail_rate)?;
            non_negative("network.switching.failures.repair_rate", f.repair_rate)?;
        }
        Ok(())
    }
}

/// The `network.sampling` block: each follower's sampling period and jitter, a default clock
/// and per-follower overrides (`sim::link::clock`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SamplingSpec {
    /// Every follower's clock unless `followers` says otherwise.
    pub default: ClockSpec,
    /// Per-follower overrides; a field left out is the default's.
    pub followers: Vec<FollowerClock>,
}

/// One follower's clock (`sim::link::clock` gives its instants).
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

impl FollowerClock {
    /// The default with this follower's overrides.
    #[must_use]
    pub fn over(&self, default: &ClockSpec) -> ClockSpec {
        ClockSpec {
            period: self.period.or(default.period),
            jitter: self.jitter.unwrap_or(default.jitter),
        }
    }
}

impl SamplingSpec {
    /// Each follower's clock as the block gives it, in graph order (its override over the
    /// default).
    ///
    /// # Errors
    /// An override of an id that is no follower, or given twice.
    pub fn resolved(&self, graph: &Graph) -> Result<Vec<ClockSpec>, SpecError> {
        let mut clocks = vec![self.default; graph.followers.len()];
        let mut seen = vec![false; clocks.len()];
        for (k, f) in self.followers.iter().enumerate() {
            let field = format!("network.sampling.followers[{k}].id");
            let Some(i) = graph.followers.iter().position(|id| *id == f.id) else {
                return Err(invalid(field, format!("{} is not a follower", f.id)));
            };
            if std::mem::replace(&mut seen[i], true) {
                return Err(invalid(field, format!("{} is given twice", f.id)));
            }
            clocks[i] = f.over(&self.default);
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
            let own = f.over(&self.default);
            check_clock(
                &format!("network.sampling.followers[{k}]"),
                own,
                (h, dt),
                horizon,
            )?;
        }
        self.resolved(graph).map(|_| ())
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
        same(self.default) && self.followers.iter().all(|f| same(f.over(&self.default)))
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
