//! The continuous-mode closed loop's analytic Jacobian ∂f/∂y, assembled by the
//! chain rule over the graph from the per-follower blocks that the symbolic side emits
//! ([`generated`], from `symbolic/elsync_symbolic/follower.py`).
//!
//! # The chain rule over the graph
//!
//! Follower i's rates f_i (its ODE block y_i = (q, q̇, x̂, ẑ, P) and, with the repaired design,
//! w_i) depend on y_i, w_i and on what it receives only through the sums
//! r_i = Σ_j a_ij ρᵢ(m_j) + b_i ρᵢ(m₀), ρᵢ(x', ẑ', q) = (x', ẑ', q₁, X₂ᵢ(q₂)) (cd-03), (rp-03).
//! Follower j's message m_j = (x'_j, ẑ'_j, q_j) depends on y_j, w_j and, through ẇ_j in
//! ẑ'_j = ẑ_j − ẇ_j (rp-04), on the angle sums (E_j, Ξ_j) of r_j. Hence, with F_i = f_i as a
//! function of (y_i, w_i, r_i) and M_j = m_j as one of (y_j, w_j, r_j):
//!
//! ```text
//! ∂f_i/∂y_k = δ_ik ∂F_i/∂y_i
//!           + Σ_j a_ij ∂F_i/∂r_i · Rᵢ(q_j) · (δ_jk ∂M_j/∂y_j + a_jk ∂M_j/∂(E, Ξ)_j · Sⱼ(q_k))
//! ```
//!
//! with Rᵢ(q_j) = ∂ρᵢ/∂m = diag(1, 1, 1, 1, 1, T₂₂ᵢ(q_j2)) (the x₂ map's derivative, errata
//! eq. (15)) and Sⱼ(q_k) = ∂(q_k1, X₂ⱼ(q_k2))/∂y_k = [e_q1; T₂₂ⱼ(q_k2) e_q2]. The leader's
//! message depends on y only through x₀₁ = P₀ + ∫₀^{q₀₂} M₁₂: column P₀ gets b_i ∂F_i/∂X₁.
//! The second term reaches two hops (k an in-neighbour of an in-neighbour) in the repaired
//! design only; in the paper's design w ≡ 0, γ = 0 and ∂M_j/∂(E, Ξ) = 0. Rows of P₀ are zero
//! (its rate depends on t only).
//!
//! The heterogeneous design (and a model error, `controller_robots`) runs the emitted
//! `follower_tracking_*` functions instead: the same chain rule on a block y_i, w_i, σ_i
//! (rp-10) whose rates take the plant's own parameters and the mismatch feed-forward
//! ff_i = (ẇ_ff, ẅ_ff)(η_i) of (hd-03), (hd-04) as inputs; [`tracking`] differentiates ff_i
//! in η_i and gives the leader observer's rows (hd-02). The paper's and the repaired design
//! keep their own functions, so their Jacobian is unchanged bit for bit.
//!
//! [`LoopJacobian`] evaluates the blocks and assembles the triplets; [`PatternJacobian`] puts
//! them in the order of the loop's sparsity pattern, which is what the stiff integrators read.

pub mod generated;
pub mod tracking;

use crate::integrate::jacobian::Pattern;
use crate::model::ModelParams;
use crate::sim::agents::{send_messages, Agents, Scratch};
use crate::sim::controller::{CorrectionRate, Message, Sensed, Switching};
use crate::sim::layout;
use tracking::{FeedforwardJacobian, LeaderObserver, FEEDFORWARD};

/// Entries of a message (x', ẑ', q) and of the received sums r = (X, Z, E, Ξ).
const MESSAGE: usize = 6;
/// Where E and Ξ (the angle sums of rp-03) are in r.
const ANGLE_SUMS: usize = 4;
/// Rows of the tracking functions' rates and columns of their own block: y (9), w (2), σ (2).
const TRACKING_OWN: usize = 13;

/// The columns of one kind of emitted Jacobian block: the own block (y, w and, in the
/// tracking functions, σ) in `0..own`, which is also the number of rows of the rates; the
/// feed-forward in `own..recv` (none in the plain functions); the received sums r from `recv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Shape {
    own: usize,
    recv: usize,
}

/// The paper's and the repaired design's functions: y (9), w (2), then r.
const PLAIN: Shape = Shape { own: 11, recv: 11 };
/// The `follower_tracking_*` functions: y, w, σ, then ff (4), then r.
const TRACKING: Shape = Shape {
    own: TRACKING_OWN,
    recv: TRACKING_OWN + FEEDFORWARD,
};

impl Shape {
    fn columns(self) -> usize {
        self.recv + MESSAGE
    }
}

/// One follower's inputs to the emitted functions at one (t, y).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FollowerPoint {
    /// Its ODE block (q, q̇, x̂, ẑ, P).
    pub y: [f64; layout::STRIDE],
    /// Its correction w_i (zero in the paper's design).
    pub w: [f64; 2],
    /// X₂ᵢ(q_i2), its x₂ map at its measured q₂.
    pub x2: f64,
    /// r_i = (X, Z, E, Ξ): the weighted sums of what it receives (Ξ = 0 in the paper's
    /// design, where nothing reads it).
    pub recv: [f64; MESSAGE],
    /// d_i = Σ_j a_ij + b_i.
    pub weight: f64,
    /// σ_i of the integral term (rp-10); zero without it.
    pub sigma: [f64; 2],
    /// The feed-forward (ẇ_ff, ẅ_ff) of (hd-03), (hd-04) at η_i; zero outside the
    /// heterogeneous design.
    pub ff: [f64; FEEDFORWARD],
}

/// What the tracking functions take beyond the plain ones: β of (rp-10) (0 for none) and the
/// plant's own parameters (the controller's model differs from them under a model error).
#[derive(Debug, Clone, Copy, PartialEq)]
struct TrackingParams {
    beta: f64,
    plant: ModelParams,
}

/// One follower's constant inputs to the emitted functions.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FollowerParams {
    /// (k_c1, k_c2, k_c3, k_o1, k_o2, κ).
    gains: [f64; 6],
    /// (γ, c): γ = 0 in the paper's design, c = f64::MAX without saturation.
    corr: [f64; 2],
    switching: Switching,
    model: ModelParams,
    /// `Some` when the loop runs the tracking functions.
    tracking: Option<TrackingParams>,
}

impl FollowerParams {
    /// The constants of controller `c` of an arm with parameters `plant`; `tracking`: whether
    /// the loop runs the tracking functions.
    fn new(c: &crate::sim::controller::Controller, plant: &ModelParams, tracking: bool) -> Self {
        let g = c.gains();
        let corr = c.correction().map_or([0.0, f64::MAX], |k| {
            [k.gamma, k.saturation.unwrap_or(f64::MAX)]
        });
        let beta = c.correction().and_then(|k| k.beta).unwrap_or(0.0);
        Self {
            gains: [g.kc1, g.kc2, g.kc3, g.ko1, g.ko2, g.kappa],
            corr,
            switching: c.switching(),
            model: *c.model(),
            tracking: tracking.then_some(TrackingParams {
                beta,
                plant: *plant,
            }),
        }
    }

    /// sw(s) and sw′(s) of this follower's switching function at its sliding variable s at
    /// `p` (from the emitted sliding function of the loop's kind).
    fn switched(&self, p: &FollowerPoint) -> Switched {
        let (m, corr) = (&self.model, &self.corr);
        let s = match &self.tracking {
            Some(extra) => generated::follower_tracking_sliding(
                &p.y,
                &p.w,
                p.x2,
                &p.recv,
                p.weight,
                &self.gains,
                corr,
                &m.o,
                m.g,
                extra.beta,
                &p.sigma,
                &p.ff,
                &extra.plant.o,
                extra.plant.g,
            ),
            None => generated::follower_sliding(
                &p.y,
                &p.w,
                p.x2,
                &p.recv,
                p.weight,
                &self.gains,
                corr,
                &m.o,
                m.g,
            ),
        };
        Switched {
            value: s.map(|s| self.switching.apply(s)),
            slope: s.map(|s| slope(self.switching, s)),
        }
    }

    /// `f` (one of the emitted functions) at `p` with these constants and `sw`.
    fn call<R>(&self, f: Emitted<R>, p: &FollowerPoint, sw: &Switched) -> R {
        let (m, corr) = (&self.model, &self.corr);
        f(
            &p.y,
            &p.w,
            p.x2,
            &p.recv,
            p.weight,
            &self.gains,
            corr,
            &sw.value,
            &sw.slope,
            &m.o,
            m.g,
        )
    }

    /// `f` (one of the emitted tracking functions) at `p` with these constants, `extra`
    /// and `sw`.
    fn call_tracking<R>(
        &self,
        f: TrackingEmitted<R>,
        p: &FollowerPoint,
        extra: &TrackingParams,
        sw: &Switched,
    ) -> R {
        let (m, corr) = (&self.model, &self.corr);
        f(
            &p.y,
            &p.w,
            p.x2,
            &p.recv,
            p.weight,
            &self.gains,
            corr,
            &sw.value,
            &sw.slope,
            &m.o,
            m.g,
            extra.beta,
            &p.sigma,
            &p.ff,
            &extra.plant.o,
            extra.plant.g,
        )
    }

    fn rhs(&self, p: &FollowerPoint) -> Vec<f64> {
        let sw = self.switched(p);
        match &self.tracking {
            Some(extra) => self
                .call_tracking(generated::follower_tracking_rhs, p, extra, &sw)
                .to_vec(),
            None => self.call(generated::follower_rhs, p, &sw).to_vec(),
        }
    }

    /// The emitted [∂f_i/∂own | ∂f_i/∂ff | ∂f_i/∂r] at `p` into `out` (column-major, of
    /// [`Self::shape`]).
    fn jacobian(&self, p: &FollowerPoint, out: &mut [f64]) {
        let sw = self.switched(p);
        match &self.tracking {
            Some(extra) => out.copy_from_slice(&self.call_tracking(
                generated::follower_tracking_jacobian,
                p,
                extra,
                &sw,
            )),
            None => out.copy_from_slice(&self.call(generated::follower_jacobian, p, &sw)),
        }
    }

    /// The emitted [∂m_i/∂own | ∂m_i/∂ff | ∂m_i/∂r] at `p` into `out` (the message does not
    /// depend on sw(s), so none is evaluated).
    fn message_jacobian(&self, p: &FollowerPoint, out: &mut [f64]) {
        let unread = Switched::default();
        match &self.tracking {
            Some(extra) => out.copy_from_slice(&self.call_tracking(
                generated::follower_tracking_message_jacobian,
                p,
                extra,
                &unread,
            )),
            None => {
                out.copy_from_slice(&self.call(generated::follower_message_jacobian, p, &unread))
            }
        }
    }
}

/// A follower's switching function at its sliding variable s = (s₁, s₂), the emitted
/// functions' inputs `sw` and `dsw`.
#[derive(Debug, Clone, Copy, Default)]
struct Switched {
    /// sw(s_k) (eq_r2_in).
    value: [f64; 2],
    /// sw′(s_k), by [`slope`].
    slope: [f64; 2],
}

/// sw′(s), the derivative of the switching function the Jacobian uses: (1 − tanh²(s/ε))/ε
/// for tanh(s/ε); for sat(s/ε) = clamp(s/ε, −1, 1), 1/ε on |s/ε| ≤ 1 (kinks included) and 0
/// outside; 0 for sign(s) everywhere (its jump at 0 has no derivative).
fn slope(switching: Switching, s: f64) -> f64 {
    match switching {
        Switching::Tanh { epsilon } => {
            let t = (s / epsilon).tanh();
            (1.0 - t * t) / epsilon
        }
        Switching::Sat { epsilon } => match (s / epsilon).abs() <= 1.0 {
            true => 1.0 / epsilon,
            false => 0.0,
        },
        Switching::Sign => 0.0,
    }
}

/// The signature of the emitted functions: (y, w, x2, recv, weight, gains, corr, sw, dsw,
/// o, g).
type Emitted<R> = fn(
    &[f64; layout::STRIDE],
    &[f64; 2],
    f64,
    &[f64; MESSAGE],
    f64,
    &[f64; 6],
    &[f64; 2],
    &[f64; 2],
    &[f64; 2],
    &[f64; 5],
    f64,
) -> R;

/// The signature of the emitted tracking functions: those of [`Emitted`], then (beta, sigma,
/// ff, plant_o, plant_g).
type TrackingEmitted<R> = fn(
    &[f64; layout::STRIDE],
    &[f64; 2],
    f64,
    &[f64; MESSAGE],
    f64,
    &[f64; 6],
    &[f64; 2],
    &[f64; 2],
    &[f64; 2],
    &[f64; 5],
    f64,
    f64,
    &[f64; 2],
    &[f64; FEEDFORWARD],
    &[f64; 5],
    f64,
) -> R;

/// One entry (row, column, value) of the Jacobian; entries with the same (row, column) add.
pub type Triplet = (usize, usize, f64);

/// The closed loop's analytic Jacobian: the followers' constant inputs and the buffers of one
/// evaluation, reused across evaluations.
#[derive(Debug, Clone)]
pub struct LoopJacobian {
    params: Vec<FollowerParams>,
    /// The emitted functions' columns (the same for every follower of a loop).
    shape: Shape,
    /// The leader observer's rows (the heterogeneous design), `None` without one.
    leader_observer: Option<LeaderObserver>,
    sensed: Vec<Sensed>,
    messages: Vec<Message>,
    rates: Vec<CorrectionRate>,
    points: Vec<FollowerPoint>,
    /// Each follower's ∂ff_i/∂η_i (the heterogeneous design).
    feedforward: Vec<FeedforwardJacobian>,
    /// Each follower's emitted rhs Jacobian block, `shape.own × shape.columns()` entries.
    rhs_blocks: Vec<f64>,
    /// Each follower's emitted message Jacobian block, `MESSAGE × shape.columns()` entries.
    message_blocks: Vec<f64>,
}

impl LoopJacobian {
    /// The Jacobian of the closed loop of `agents` (continuous mode).
    #[must_use]
    pub fn new(agents: &Agents) -> Self {
        let n = agents.len();
        let model_error = agents
            .controllers
            .iter()
            .zip(&agents.plants)
            .any(|(c, p)| *c.model() != p.model);
        let tracking = agents.blocks.tracking > 0 || model_error;
        let params: Vec<_> = agents
            .controllers
            .iter()
            .zip(&agents.plants)
            .map(|(c, p)| FollowerParams::new(c, &p.model, tracking))
            .collect();
        let shape = if tracking { TRACKING } else { PLAIN };
        let leader_observer = agents
            .controllers
            .first()
            .and_then(|c| c.tracking())
            .map(LeaderObserver::new);
        Self {
            params,
            shape,
            leader_observer,
            sensed: vec![Sensed::default(); n],
            messages: vec![Message::default(); n],
            rates: vec![CorrectionRate::default(); n],
            points: vec![FollowerPoint::default(); n],
            feedforward: vec![[[0.0; elsync_follower::MAX_STATES]; FEEDFORWARD]; n],
            rhs_blocks: vec![0.0; n * shape.own * shape.columns()],
            message_blocks: vec![0.0; n * MESSAGE * shape.columns()],
        }
    }

    /// Every follower's inputs to the emitted functions at (t, y): the controllers sense and
    /// exchange their messages as in `ClosedLoop`'s rhs (the same [`send_messages`]), and
    /// each follower's inbox is summed into r_i; in the heterogeneous design also σ_i, the
    /// feed-forward at η_i and its derivative in η_i.
    pub fn points(&mut self, agents: &Agents, t: f64, y: &[f64]) -> &[FollowerPoint] {
        let n = agents.len();
        let leader = agents
            .leader
            .state(t, y[layout::leader_path_index(n)])
            .message();
        let states = |i| layout::controller_state(y, n, i, agents.blocks);
        let mut scratch = Scratch {
            sensed: &mut self.sensed,
            messages: &mut self.messages,
            rates: &mut self.rates,
        };
        send_messages(
            agents,
            &mut scratch,
            &states,
            |i| layout::continuous_measurement(y, i),
            &leader,
        );
        for i in 0..n {
            let (recv, weight) = self.received(agents, i, &leader);
            let b = i * layout::STRIDE;
            self.points[i] = FollowerPoint {
                y: std::array::from_fn(|k| y[b + k]),
                w: layout::correction(y, n, i),
                x2: self.sensed[i].x[1],
                recv,
                weight,
                ..FollowerPoint::default()
            };
            self.track(agents, y, i);
        }
        &self.points
    }

    /// r_i and d_i of follower i from its inbox of this instant.
    fn received(&self, agents: &Agents, i: usize, leader: &Message) -> ([f64; MESSAGE], f64) {
        let x2_map = agents.controllers[i].x2_map();
        let senders = agents
            .network
            .in_edges(i)
            .iter()
            .map(|&(j, a)| (a, &self.messages[j]))
            .chain(Some((agents.network.leader_weight(i), leader)));
        let (mut recv, mut weight) = ([0.0; MESSAGE], 0.0);
        for (a, m) in senders.filter(|(a, _)| *a > 0.0) {
            weight += a;
            let received = [m.x[0], m.x[1], m.zhat[0], m.zhat[1], m.q[0]];
            for (r, v) in recv.iter_mut().zip(received) {
                *r += a * v;
            }
            if agents.blocks.corrected {
                recv[ANGLE_SUMS + 1] += a * x2_map.x2(m.q[1]);
            }
        }
        (recv, weight)
    }

    /// Follower i's σ_i, ff_i and ∂ff_i/∂η_i at y (the heterogeneous design; nothing else).
    fn track(&mut self, agents: &Agents, y: &[f64], i: usize) {
        let Some(h) = agents.controllers[i].tracking() else {
            return;
        };
        let state = layout::tracking(y, agents.len(), i, agents.blocks);
        let own = &self.params[i].model.o;
        self.points[i].sigma = state.sigma;
        self.points[i].ff = tracking::feedforward(h, own, &state.eta);
        self.feedforward[i] = tracking::feedforward_jacobian(h, own, &state.eta);
    }

    /// Follower i's rates at `point` from the emitted rhs (the expression the Jacobian blocks
    /// are derived from; `tests/sim_jacobian.rs` checks it against `ClosedLoop`'s rhs):
    /// [q̇, q̈, dx̂/dt, dẑ/dt, Ṗ, ẇ], and σ̇ when the loop runs the tracking functions (the
    /// heterogeneous design, a model error).
    #[must_use]
    pub fn follower_rhs(&self, i: usize, point: &FollowerPoint) -> Vec<f64> {
        self.params[i].rhs(point)
    }

    /// ∂f/∂y at (t, y) as triplets in `out` (cleared first; entries with the same row and
    /// column add), by the chain rule of the module documentation.
    pub fn triplets(&mut self, agents: &Agents, t: f64, y: &[f64], out: &mut Vec<Triplet>) {
        self.points(agents, t, y);
        let (rhs_len, message_len) = self.block_lens();
        for (i, p) in self.params.iter().enumerate() {
            let point = &self.points[i];
            p.jacobian(point, &mut self.rhs_blocks[i * rhs_len..(i + 1) * rhs_len]);
            let message = &mut self.message_blocks[i * message_len..(i + 1) * message_len];
            p.message_jacobian(point, message);
        }
        out.clear();
        for i in 0..agents.len() {
            self.follower_rows(agents, i, out);
            self.leader_observer_rows(agents, i, out);
        }
    }

    /// Entries of one follower's rhs block and of its message block.
    fn block_lens(&self) -> (usize, usize) {
        let columns = self.shape.columns();
        (self.shape.own * columns, MESSAGE * columns)
    }

    /// ∂f/∂y at (t, y) as a dense row-major matrix (for small n).
    pub fn dense(&mut self, agents: &Agents, t: f64, y: &[f64]) -> Vec<f64> {
        let dim = layout::dim(agents.len(), agents.blocks);
        let mut entries = Vec::new();
        self.triplets(agents, t, y, &mut entries);
        let mut j = vec![0.0; dim * dim];
        for (r, c, v) in entries {
            j[r * dim + c] += v;
        }
        j
    }

    /// The rows of follower i's rates (its block, w_i and σ_i): its own block, each
    /// in-neighbour's and, in the repaired design, each in-neighbour's in-neighbours', the
    /// leader's P₀ and, through the feed-forward, its own and its in-neighbours' η.
    fn follower_rows(&self, agents: &Agents, i: usize, out: &mut Vec<Triplet>) {
        let n = agents.len();
        let own = own_len(agents.blocks);
        let index = |agent: usize, k: usize| entry_index(n, agents.blocks, agent, k);
        let (rhs_len, message_len) = self.block_lens();
        let rows = self.shape.own;
        let rhs = &self.rhs_blocks[i * rhs_len..(i + 1) * rhs_len];
        let at = |r: usize, c: usize| rhs[c * rows + r];
        for c in 0..own {
            for r in 0..own {
                out.push((index(i, r), index(i, c), at(r, c)));
            }
        }
        self.through_feedforward(agents, i, &|r, f| at(r, self.shape.own + f), own, i, out);
        let recv = self.shape.recv;
        let o_i = &self.params[i].model.o;
        for &(j, a) in agents.network.in_edges(i) {
            // ∂f_i/∂m_j = a_ij ∂F_i/∂r_i · Rᵢ(q_j).
            let t22 = crate::model::generated::t22(self.messages[j].q[1], o_i);
            let d: [[f64; MESSAGE]; TRACKING_OWN] = std::array::from_fn(|r| {
                std::array::from_fn(|m| match r < rows {
                    true => a * at(r, recv + m) * if m == MESSAGE - 1 { t22 } else { 1.0 },
                    false => 0.0,
                })
            });
            let mj = &self.message_blocks[j * message_len..(j + 1) * message_len];
            let msg = |m: usize, c: usize| mj[c * MESSAGE + m];
            for c in 0..own {
                for (r, dr) in d.iter().enumerate().take(own) {
                    let v: f64 = (0..MESSAGE).map(|m| dr[m] * msg(m, c)).sum();
                    out.push((index(i, r), index(j, c), v));
                }
            }
            let via_ff = |r: usize, f: usize| -> f64 {
                (0..MESSAGE)
                    .map(|m| d[r][m] * msg(m, self.shape.own + f))
                    .sum()
            };
            self.through_feedforward(agents, i, &via_ff, own, j, out);
            if !agents.blocks.corrected {
                continue; // γ = 0: m_j does not depend on the angle sums.
            }
            let o_j = &self.params[j].model.o;
            for &(k, a_jk) in agents.network.in_edges(j) {
                let t22_k = crate::model::generated::t22(self.messages[k].q[1], o_j);
                for (r, dr) in d.iter().enumerate().take(own) {
                    let via = |e: usize| -> f64 {
                        (0..MESSAGE)
                            .map(|m| dr[m] * msg(m, recv + ANGLE_SUMS + e))
                            .sum()
                    };
                    out.push((index(i, r), index(k, 0), a_jk * via(0)));
                    out.push((index(i, r), index(k, 1), a_jk * via(1) * t22_k));
                }
            }
        }
        let b = agents.network.leader_weight(i);
        if b > 0.0 {
            let p0 = layout::leader_path_index(n);
            for r in 0..own {
                out.push((index(i, r), p0, b * at(r, recv)));
            }
        }
    }

    /// Follower i's rows (the first `own`) in the columns of η_k, by the chain rule through
    /// follower k's feed-forward: Σ_f `d_ff`(r, f) ∂ff_k/∂η_k (the heterogeneous design;
    /// nothing else).
    fn through_feedforward(
        &self,
        agents: &Agents,
        i: usize,
        d_ff: &dyn Fn(usize, usize) -> f64,
        own: usize,
        k: usize,
        out: &mut Vec<Triplet>,
    ) {
        let Some(observer) = &self.leader_observer else {
            return;
        };
        let n = agents.len();
        let eta_k = layout::tracking_index(n, k, agents.blocks) + 2;
        let dff = &self.feedforward[k];
        for e in 0..observer.dim() {
            for r in 0..own {
                let v: f64 = dff.iter().enumerate().map(|(f, d)| d_ff(r, f) * d[e]).sum();
                out.push((entry_index(n, agents.blocks, i, r), eta_k + e, v));
            }
        }
    }

    /// Follower i's rows of η̇_i (hd-02), the heterogeneous design; nothing else.
    fn leader_observer_rows(&self, agents: &Agents, i: usize, out: &mut Vec<Triplet>) {
        let Some(observer) = &self.leader_observer else {
            return;
        };
        let (n, blocks) = (agents.len(), agents.blocks);
        let eta = |j: usize| layout::tracking_index(n, j, blocks) + 2;
        let neighbours = agents
            .network
            .in_edges(i)
            .iter()
            .filter(|(_, a)| *a > 0.0)
            .map(|&(j, a)| (eta(j), a));
        observer.rows(eta(i), neighbours, self.points[i].weight, out);
    }
}

/// The analytic Jacobian in the order of a [`Pattern`]'s entries, as
/// [`crate::integrate::jacobian::SparseJacobian`] asks: the triplets of
/// [`LoopJacobian::triplets`] added into the entry of their (row, column).
///
/// Which entry each triplet goes to depends on the graph and the design only, never on the
/// values, so it is found once (by a search in the triplet's row) at the first evaluation.
/// Triplets outside the pattern are the structural zeros of the emitted blocks (e.g. ∂q̇/∂x̂)
/// and are dropped; that the pattern holds every nonzero is tested in `tests/sim_jacobian.rs`.
#[derive(Debug, Clone)]
pub struct PatternJacobian {
    jacobian: LoopJacobian,
    pattern: Pattern,
    triplets: Vec<Triplet>,
    /// The pattern entry of each triplet, [`OUTSIDE`] for a structural zero outside it.
    slots: Vec<usize>,
}

/// The slot of a triplet outside the pattern.
const OUTSIDE: usize = usize::MAX;

impl PatternJacobian {
    /// The analytic Jacobian of the closed loop of `agents` in the order of `pattern` (the
    /// loop's [`crate::sim::sparsity::pattern`]).
    #[must_use]
    pub fn new(agents: &Agents, pattern: Pattern) -> Self {
        Self {
            jacobian: LoopJacobian::new(agents),
            pattern,
            triplets: Vec::new(),
            slots: Vec::new(),
        }
    }

    /// Writes ∂f/∂y at (t, y) into `values`, one value per entry of the pattern, in its order.
    pub fn values(&mut self, agents: &Agents, t: f64, y: &[f64], values: &mut [f64]) {
        self.jacobian.triplets(agents, t, y, &mut self.triplets);
        if self.slots.len() != self.triplets.len() {
            let p = &self.pattern;
            self.slots = self
                .triplets
                .iter()
                .map(|&(r, c, _)| {
                    let row = p.row_starts[r]..p.row_starts[r + 1];
                    p.columns[row.clone()]
                        .binary_search(&c)
                        .map_or(OUTSIDE, |k| row.start + k)
                })
                .collect();
        }
        values.fill(0.0);
        for (&slot, &(_, _, v)) in self.slots.iter().zip(&self.triplets) {
            if slot != OUTSIDE {
                values[slot] += v;
            }
        }
    }
}

/// Entries of a follower's rows and columns: its ODE block, w_i with the correction and σ_i
/// with the tracking block.
fn own_len(blocks: layout::Blocks) -> usize {
    match (blocks.corrected, blocks.tracking > 0) {
        (_, true) => TRACKING_OWN,
        (true, false) => PLAIN.own,
        (false, false) => layout::STRIDE,
    }
}

/// The ODE index of entry k of follower i's extended block (y_i, then w_i, then σ_i) of `n`
/// followers with the design's `blocks`.
fn entry_index(n: usize, blocks: layout::Blocks, i: usize, k: usize) -> usize {
    match k {
        k if k < layout::STRIDE => i * layout::STRIDE + k,
        k if k < PLAIN.own => layout::correction_index(n, i) + k - layout::STRIDE,
        k => layout::tracking_index(n, i, blocks) + k - PLAIN.own,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// sat's slope is 1/ε on the closed interval |s| ≤ ε and 0 outside (exact: one division).
    #[test]
    fn sat_has_slope_one_over_eps_on_the_closed_interval() {
        let sat = Switching::Sat { epsilon: 0.5 };
        for (s, want) in [
            (0.25, 2.0),
            (-0.5, 2.0),
            (0.5, 2.0),
            (0.75, 0.0),
            (-3.0, 0.0),
        ] {
            assert_eq!(slope(sat, s), want, "s = {s}");
        }
    }

    #[test]
    fn sign_has_slope_zero_everywhere() {
        for s in [0.25, -2.0, 0.0] {
            assert_eq!(slope(Switching::Sign, s), 0.0, "s = {s}");
        }
    }

    /// tanh's slope is its analytic derivative and a central difference of the value agrees
    /// to 1e-8 relative (step 1e-7 ε: truncation ~1e-14, rounding ~1e-9).
    #[test]
    fn tanh_slope_is_the_derivative_of_its_value() {
        let eps = 0.01;
        let tanh = Switching::Tanh { epsilon: eps };
        let d = slope(tanh, 0.003);
        let exact = (1.0 - 0.3_f64.tanh().powi(2)) / eps;
        assert!((d - exact).abs() <= 1e-13 * exact, "{d} vs {exact}");
        let h = 1e-7 * eps;
        let fd = (tanh.apply(0.003 + h) - tanh.apply(0.003 - h)) / (2.0 * h);
        assert!((d - fd).abs() <= 1e-8 * d, "{d} vs {fd}");
    }
}
