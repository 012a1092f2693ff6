//! The network between the controllers in the sampled-data mode: delays, losses,
//! quantisation and switching graphs, event-driven on the sample instants (no
//! delay-differential solver). Guide: `docs/network.md`.
//!
//! Every edge of the graph, leader → follower edges too, is a slot with its own
//! [`channel::Channel`] and its own random stream ([`stream`]). At sample k (time t_k):
//!
//! 1. [`Links::begin`]: the weights of the active graph at t_k ([`schedule`]); on every
//!    slot the fate of the message of sample k (lost, or used m samples later,
//!    m = ⌈d_k/h⌉), and the newest message that became usable (t_s + d_s ≤ t_k) since the
//!    last sample, which the receiver then holds.
//! 2. The exchange of `sim::agents` runs with [`Links`] as its delivery: a receiver reads,
//!    per in-edge, the message of sample k when its fate is m = 0 (quantised, as the exchange
//!    fills it in: first the angles, then the rest), else the newest message it holds, with
//!    its sequence number and send time (its age is t_k − send time).
//! 3. [`Links::commit`]: every message of sample k with m > 0 is put in flight, to be used
//!    from sample k + m on.
//!
//! The message of sample 0 is used at once on every edge (a start-up handshake), so a
//! receiver always holds a message. A receiver uses the newest message that has arrived: an
//! older one arriving after a newer one is discarded. With zero delays, no losses, no
//! quantisation and a static graph every receiver reads exactly the messages of the plain
//! sampled mode, bit for bit (`toolkit/tests/sim_link.rs`).
//!
//! Each follower's own sampling period and jitter ([`clock`]) make the sampled loop
//! event-driven on the merged instants of every follower; they run on a perfect network
//! ([`schedule::check`]), every receiver reading the newest message each sender has sent.

pub mod channel;
pub mod clock;
pub mod schedule;
pub mod spec;
pub mod stream;

use elsync_follower::message::LEADER;
use elsync_gains::Graph;

use crate::sim::agents::{Agents, Delivery};
use crate::sim::controller::{Message, NeighbourMessages};
use channel::{Channel, Fate};
use schedule::Schedule;
use spec::{graph_edges, NetworkSpec, SpecError};

/// What the network did over a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkStats {
    /// Messages sent (one per slot and sample).
    pub sent: u64,
    /// Messages lost.
    pub lost: u64,
    /// The largest age t_k − send time of a message a receiver used on an active edge (s).
    pub max_age: f64,
}

/// The network's state during a sampled run (see the module doc).
#[derive(Debug, Clone)]
pub struct Links {
    channels: Vec<Channel>,
    /// Each slot's sender: a follower's index, `None` for the leader.
    senders: Vec<Option<usize>>,
    /// Follower i's in-edges (slot, a_ij now) are `rows[offsets[i]..offsets[i + 1]]`.
    rows: Vec<(usize, f64)>,
    offsets: Vec<usize>,
    /// Each follower's leader slot and b_i now.
    leader: Vec<Option<(usize, f64)>>,
    /// The message each slot's receiver reads at this sample.
    delivered: Vec<Message>,
    fates: Vec<Fate>,
    schedule: Schedule,
    h: f64,
    k: u64,
    t: f64,
    stats: LinkStats,
}

impl Links {
    /// The network of `spec` on `graph` at sampling period `h` (the spec checked by
    /// [`schedule::check`]).
    ///
    /// # Errors
    /// What [`schedule::check`] would refuse of the edges and the sequence.
    pub fn new(spec: &NetworkSpec, graph: &Graph, h: f64) -> Result<Self, SpecError> {
        let edges = graph_edges(graph);
        let streams = stream::streams(graph, spec.seed);
        let channels = spec
            .links(graph)?
            .into_iter()
            .zip(&streams)
            .map(|(link, s)| Channel::new(link, *s))
            .collect();
        let schedule = Schedule::new(spec.switching.as_ref(), graph, streams, h)?;
        let mut offsets = vec![0];
        let mut leader = vec![None; graph.len()];
        for i in 0..graph.len() {
            let row = edges
                .iter()
                .filter(|e| e.to == i && e.from.is_some())
                .count();
            offsets.push(offsets[i] + row);
        }
        let rows = edges
            .iter()
            .enumerate()
            .filter(|(_, e)| e.from.is_some())
            .map(|(s, e)| (s, e.weight))
            .collect();
        for (s, e) in edges.iter().enumerate().filter(|(_, e)| e.from.is_none()) {
            leader[e.to] = Some((s, e.weight));
        }
        Ok(Self {
            channels,
            senders: edges.iter().map(|e| e.from).collect(),
            rows,
            offsets,
            leader,
            delivered: vec![Message::default(); edges.len()],
            fates: vec![Fate::After(0); edges.len()],
            schedule,
            h,
            k: 0,
            t: 0.0,
            stats: LinkStats::default(),
        })
    }

    /// What the network did so far.
    #[must_use]
    pub fn stats(&self) -> LinkStats {
        self.stats
    }

    /// The message of this sample on slot `s` as its channel carries it, stamped.
    fn carried(&self, s: usize, leader: &Message, messages: &[Message]) -> Message {
        let (m, id) = match self.senders[s] {
            Some(j) => (&messages[j], j as u32),
            None => (leader, LEADER),
        };
        self.channels[s].carry(m).stamped(id, self.k, self.t)
    }
}

impl Delivery for Links {
    /// Sample k at t_k: the active graph's weights, the fates of this sample's messages and
    /// the arrivals (step 1 of the module doc).
    fn begin(&mut self, k: u64, t: f64) {
        (self.k, self.t) = (k, t);
        if k == 0 || !self.schedule.is_static() {
            let weights = self.schedule.weights_at(k);
            for row in &mut self.rows {
                row.1 = weights[row.0];
            }
            for (s, b) in self.leader.iter_mut().flatten() {
                *b = weights[*s];
            }
        }
        for (s, c) in self.channels.iter_mut().enumerate() {
            self.fates[s] = c.fate(k, self.h);
            if let Some(m) = c.arrivals(k) {
                self.delivered[s] = m;
            }
        }
        let active = self.rows.iter().chain(self.leader.iter().flatten());
        let delivered = &self.delivered;
        let fates = &self.fates;
        let oldest = active
            .filter(|(s, w)| *w > 0.0 && fates[*s] != Fate::After(0))
            .map(|(s, _)| t - delivered[*s].send_time)
            .fold(0.0, f64::max);
        self.stats.max_age = self.stats.max_age.max(oldest);
    }

    fn inbox<'a>(
        &'a self,
        _: &'a Agents,
        i: usize,
        _: &'a Message,
        _: &'a [Message],
    ) -> NeighbourMessages<'a> {
        NeighbourMessages {
            leader: self.leader[i]
                .filter(|(_, b)| *b > 0.0)
                .map(|(s, b)| (b, &self.delivered[s])),
            edges: &self.rows[self.offsets[i]..self.offsets[i + 1]],
            messages: &self.delivered,
        }
    }

    fn update(&mut self, leader: &Message, messages: &[Message]) {
        for s in 0..self.channels.len() {
            if self.fates[s] == Fate::After(0) {
                self.delivered[s] = self.carried(s, leader, messages);
            }
        }
    }

    /// Puts this sample's messages in flight (step 3 of the module doc).
    fn commit(&mut self, leader: &Message, messages: &[Message]) {
        for s in 0..self.channels.len() {
            self.stats.sent += 1;
            match self.fates[s] {
                Fate::Lost => self.stats.lost += 1,
                Fate::After(0) => self.channels[s].hold(self.k),
                Fate::After(m) => {
                    let carried = self.carried(s, leader, messages);
                    self.channels[s].send(self.k + m, carried);
                }
            }
        }
    }
}

/// The sampled loop's delivery: [`Links`] when there is a network, at once without one.
impl Delivery for Option<Links> {
    fn begin(&mut self, k: u64, t: f64) {
        if let Some(links) = self {
            links.begin(k, t);
        }
    }

    fn inbox<'a>(
        &'a self,
        agents: &'a Agents,
        i: usize,
        leader: &'a Message,
        messages: &'a [Message],
    ) -> NeighbourMessages<'a> {
        match self {
            Some(links) => links.inbox(agents, i, leader, messages),
            None => agents.inbox(i, leader, messages),
        }
    }

    fn update(&mut self, leader: &Message, messages: &[Message]) {
        if let Some(links) = self {
            links.update(leader, messages);
        }
    }

    fn commit(&mut self, leader: &Message, messages: &[Message]) {
        if let Some(links) = self {
            links.commit(leader, messages);
        }
    }
}
