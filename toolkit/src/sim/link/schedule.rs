//! Switching graphs: the weight of every slot at every sample, from the sequence of graphs
//! (the one started last at or before t_k; the scenario's graph before the first) and the
//! random failures (a two-state chain per edge on the edge's own stream), and the check,
//! before the run, that the union of the active graphs over every window keeps a spanning
//! tree rooted at the leader. The failures depend only on the seed, the edges' ids and the
//! sample, so the check sees exactly the pattern the run will.

use elsync_gains::Graph;

use super::spec::{
    graph_edges, invalid, slots_once, GraphEdge, NetworkSpec, SpecError, SwitchingSpec,
};
use super::stream::{streams, EdgeStream, Purpose};
use elsync_gains::number::shortest as short;

/// The weights of every slot over time.
#[derive(Debug, Clone)]
pub struct Schedule {
    base: Vec<f64>,
    /// (first sample, weight of every slot) of each graph of the sequence.
    sequence: Vec<(u64, Vec<f64>)>,
    /// Per sample, P(up → failed) and P(failed → up), when edges fail.
    failures: Option<(f64, f64)>,
    streams: Vec<EdgeStream>,
    up: Vec<bool>,
    weights: Vec<f64>,
}

/// The first sample at or after t (s), with the tolerance of a whole number of periods.
fn first_sample(t: f64, h: f64) -> u64 {
    super::channel::samples_after(t, h)
}

impl Schedule {
    /// The schedule of `spec` (`None`: the scenario's graph throughout) on `graph` with
    /// sampling period `h`; `streams` are the slots' streams. The spec is checked.
    ///
    /// # Errors
    /// A field of the sequence that [`SwitchingSpec::check_fields`] refuses.
    pub(crate) fn new(
        spec: Option<&SwitchingSpec>,
        graph: &Graph,
        streams: Vec<EdgeStream>,
        h: f64,
    ) -> Result<Self, SpecError> {
        let edges = graph_edges(graph);
        let base: Vec<f64> = edges.iter().map(|e| e.weight).collect();
        let mut sequence = Vec::new();
        for (k, g) in spec.map_or(&[][..], |s| &s.sequence).iter().enumerate() {
            let mut w = vec![0.0; edges.len()];
            let named = g.graph.edges.iter().map(|e| (&e.from, &e.to));
            let field = format!("network.switching.sequence[{k}].graph.edges");
            for (slot, e) in slots_once(graph, &edges, named, &field)?
                .into_iter()
                .zip(&g.graph.edges)
            {
                w[slot] = e.weight.unwrap_or(base[slot]);
            }
            sequence.push((first_sample(g.t, h), w));
        }
        let per_sample = |rate: f64| -(-rate * h).exp_m1();
        let failures = spec
            .and_then(|s| s.failures)
            .map(|f| (per_sample(f.fail_rate), per_sample(f.repair_rate)));
        Ok(Self {
            up: vec![true; edges.len()],
            weights: base.clone(),
            base,
            sequence,
            failures,
            streams,
        })
    }

    /// True when the weights never change.
    #[must_use]
    pub fn is_static(&self) -> bool {
        self.sequence.is_empty() && self.failures.is_none()
    }

    /// The weights of every slot at sample k; called for k = 0, 1, … in order.
    pub fn weights_at(&mut self, k: u64) -> &[f64] {
        let graph = self
            .sequence
            .iter()
            .rev()
            .find(|(from, _)| *from <= k)
            .map_or(&self.base, |(_, w)| w);
        if let Some((fail, repair)) = self.failures {
            for (up, s) in self.up.iter_mut().zip(&self.streams) {
                let u = s.uniform(Purpose::Failure, k);
                *up = match *up {
                    true => u >= fail,
                    false => u < repair,
                };
            }
        }
        for ((w, g), up) in self.weights.iter_mut().zip(graph).zip(&self.up) {
            *w = if *up { *g } else { 0.0 };
        }
        &self.weights
    }
}

/// The followers with no path from the leader over the slots whose count is positive.
fn unreachable(edges: &[GraphEdge], counts: &[u32], n: usize) -> Vec<usize> {
    let mut reached = vec![false; n];
    let mut frontier: Vec<usize> = edges
        .iter()
        .zip(counts)
        .filter(|(e, c)| e.from.is_none() && **c > 0)
        .map(|(e, _)| e.to)
        .collect();
    while let Some(i) = frontier.pop() {
        if std::mem::replace(&mut reached[i], true) {
            continue;
        }
        frontier.extend(
            edges
                .iter()
                .zip(counts)
                .filter(|(e, c)| e.from == Some(i) && **c > 0 && !reached[e.to])
                .map(|(e, _)| e.to),
        );
    }
    (0..n).filter(|i| !reached[*i]).collect()
}

/// Checks a `network` block for `graph`, the mode's sampling period `h` and plant step `dt`
/// and `horizon` (s): every field ([`NetworkSpec::check_fields`]), the switching graphs'
/// union over every window ([`check_union`]), the sampling fields
/// ([`super::spec::SamplingSpec::check_fields`]), and that per-follower periods or jitter
/// come with a perfect network (the delivery of delayed, lost, quantised or switched
/// messages is counted in samples of one period shared by every follower).
///
/// # Errors
/// [`SpecError`] naming the first invalid field.
pub fn check(
    spec: &NetworkSpec,
    graph: &Graph,
    (h, dt): (f64, f64),
    horizon: f64,
) -> Result<(), SpecError> {
    spec.check_fields(graph, horizon)?;
    if let Some(s) = &spec.switching {
        check_union(s, graph, spec.seed, h, horizon)?;
    }
    let Some(sampling) = &spec.sampling else {
        return Ok(());
    };
    sampling.check_fields(graph, (h, dt), horizon)?;
    match sampling.is_uniform(h) || spec.is_perfect() {
        true => Ok(()),
        false => Err(invalid(
            "network.sampling",
            "per-follower periods and jitter run on a perfect network only: leave out the \
             delays, drops, quantisers and switching, or give every follower mode.h without jitter",
        )),
    }
}

/// The union check of `spec` on `graph` (with the failures of `seed`) at period `h` over
/// `horizon`: for every window [t_a, t_a + window) of samples (a = 0 … S − W, W = ⌈window/h⌉
/// samples of the S of the run), every follower has a path from the leader over the edges
/// active at some sample of the window. A union only shrinks when a sample leaves the
/// window, so the reachability is recomputed only when an edge's count in the window falls
/// to zero or rises from it.
///
/// # Errors
/// `network.switching` naming the first window and the followers it leaves unreachable.
fn check_union(
    spec: &SwitchingSpec,
    graph: &Graph,
    seed: u64,
    h: f64,
    horizon: f64,
) -> Result<(), SpecError> {
    let edges = graph_edges(graph);
    let mut schedule = Schedule::new(Some(spec), graph, streams(graph, seed), h)?;
    let samples = ((horizon / h) - 1e-9).ceil().max(1.0) as u64;
    let width = first_sample(spec.window, h).clamp(1, samples);
    let active: Vec<Vec<bool>> = (0..samples)
        .map(|k| schedule.weights_at(k).iter().map(|w| *w > 0.0).collect())
        .collect();
    let mut counts = vec![0u32; edges.len()];
    let add = |counts: &mut [u32], k: usize, up: bool| {
        let mut changed = false;
        for (c, _) in counts.iter_mut().zip(&active[k]).filter(|(_, a)| **a) {
            let before = *c > 0;
            *c = if up { *c + 1 } else { *c - 1 };
            changed |= before != (*c > 0);
        }
        changed
    };
    for k in 0..width as usize {
        add(&mut counts, k, true);
    }
    let mut dirty = true;
    for a in 0..=(samples - width) as usize {
        if a > 0 {
            dirty |= add(&mut counts, a - 1, false);
            dirty |= add(&mut counts, a - 1 + width as usize, true);
        }
        if !std::mem::take(&mut dirty) {
            continue;
        }
        let lost = unreachable(&edges, &counts, graph.len());
        if !lost.is_empty() {
            let ids: Vec<String> = lost
                .iter()
                .map(|i| graph.followers[*i].to_string())
                .collect();
            let t = a as f64 * h;
            return Err(invalid(
                "network.switching",
                format!(
                    "over [{}, {}) s the union of the active graphs leaves follower(s) {} without a path from the leader",
                    short(t),
                    short(t + width as f64 * h),
                    ids.join(", ")
                ),
            ));
        }
    }
    Ok(())
}
