//! The state layout of the continuous ODE, in one place.
//!
//! Per follower i (in graph order), [`STRIDE`] entries: q (2), q̇ (2) — the plant —; x̂ (2),
//! ẑ (2) — the controller's observer —; P (1) — the continuous position sensor's path
//! integral (see [`crate::sim::measurement`]). One more entry at the end holds the leader's
//! own path integral P₀ (the leader knows its trajectory). With the repaired design
//! ([`crate::sim::correction`]) each follower's correction w_i (2 entries, `w1`, `w2`) follows,
//! in graph order, after P₀; the paper's design has no such block, so its layout is unchanged.
//! With the heterogeneous design each follower's tracking states follow the correction block,
//! [`Blocks::tracking`] entries each in graph order: σ_i (2, `sigma1`, `sigma2`, of rp-10),
//! η_i (the leader observer's, hd-02, `eta1`, …), with an extended-state observer d̂_i
//! (2, `dhat1`, `dhat2`, hd-09) and, in the local position loop, the virtual leader's P̂₀ᵢ
//! (1, `p0hat`, hd-10). A new state (e.g. a controller's extra states) is added here.

use crate::sim::controller::{ControllerState, Tracking};
use crate::sim::measurement::Measurement;
use crate::sim::observer::ObserverState;
use crate::sim::plant::PlantState;

/// ODE entries per follower.
pub const STRIDE: usize = 9;
/// Offset of q.
pub const Q: usize = 0;
/// Offset of q̇.
pub const QD: usize = 2;
/// Offset of x̂.
pub const XHAT: usize = 4;
/// Offset of ẑ.
pub const ZHAT: usize = 6;
/// Offset of P.
pub const PATH: usize = 8;

/// The name of each entry of a follower's block (in messages).
pub const NAMES: [&str; STRIDE] = [
    "q1", "q2", "qd1", "qd2", "xhat1", "xhat2", "zhat1", "zhat2", "P",
];

/// The blocks of the ODE state after the followers' and P₀, which the design adds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Blocks {
    /// The correction block (w_i, 2 entries per follower): the repaired and heterogeneous
    /// designs.
    pub corrected: bool,
    /// Entries per follower of the tracking block, σ_i (2), η_i, then d̂_i (2) when
    /// `disturbance`: the heterogeneous design; 0 without the block.
    pub tracking: usize,
    /// The tracking block has the extended-state observer's d̂_i (hd-09).
    pub disturbance: bool,
    /// The tracking block ends with the virtual leader's P̂₀ᵢ (the local position loop, hd-10).
    pub leader_path: bool,
}

impl Blocks {
    /// The tracking block of the heterogeneous design: σ_i, `eta_len` exosystem states, d̂_i
    /// with an extended-state observer and P̂₀ᵢ in the local position loop.
    #[must_use]
    pub fn heterogeneous(eta_len: usize, disturbance: bool, leader_path: bool) -> Self {
        Self {
            corrected: true,
            tracking: 2 + eta_len + 2 * usize::from(disturbance) + usize::from(leader_path),
            disturbance,
            leader_path,
        }
    }

    /// The exosystem states per follower in the tracking block.
    #[must_use]
    pub fn eta_len(&self) -> usize {
        let extra = 2 * usize::from(self.disturbance) + usize::from(self.leader_path);
        self.tracking.saturating_sub(2 + extra)
    }

    /// Offset of d̂_i in a follower's tracking block (P̂₀ᵢ follows d̂_i, or η_i without it).
    fn disturbance_offset(&self) -> usize {
        2 + self.eta_len()
    }

    /// Offset of P̂₀ᵢ in a follower's tracking block.
    fn leader_path_offset(&self) -> usize {
        self.disturbance_offset() + 2 * usize::from(self.disturbance)
    }
}

/// Length of the ODE state of `n` followers with the design's `blocks`.
#[must_use]
pub fn dim(n: usize, blocks: Blocks) -> usize {
    let correction = if blocks.corrected { 2 * n } else { 0 };
    n * STRIDE + 1 + correction + n * blocks.tracking
}

/// Index of the first entry of the tracking block for `n` followers (the correction block,
/// which every design with a tracking block has, comes first).
fn tracking_start(n: usize) -> usize {
    n * STRIDE + 1 + 2 * n
}

/// Index of follower i's σ_i (η_i follows it) in the tracking block of `n` followers with
/// the design's `blocks`.
#[must_use]
pub fn tracking_index(n: usize, i: usize, blocks: Blocks) -> usize {
    tracking_start(n) + i * blocks.tracking
}

/// Follower i's tracking states (σ_i, η_i, d̂_i, P̂₀ᵢ) in `y` of `n` followers (zero without
/// a tracking block, d̂_i without an extended state, P̂₀ᵢ outside the local position loop).
#[must_use]
pub fn tracking(y: &[f64], n: usize, i: usize, blocks: Blocks) -> Tracking {
    let mut t = Tracking::default();
    if blocks.tracking == 0 {
        return t;
    }
    let k = tracking_index(n, i, blocks);
    let e = k + 2 + blocks.eta_len();
    t.sigma = [y[k], y[k + 1]];
    t.eta[..blocks.eta_len()].copy_from_slice(&y[k + 2..e]);
    if blocks.disturbance {
        t.disturbance = [y[e], y[e + 1]];
    }
    if blocks.leader_path {
        t.leader_path = y[k + blocks.leader_path_offset()];
    }
    t
}

/// Writes follower i's tracking entries (σ_i, η_i, d̂_i, P̂₀ᵢ, or their rates) into `y` of `n`
/// followers, which must have the tracking block.
pub fn set_tracking(y: &mut [f64], n: usize, i: usize, blocks: Blocks, t: &Tracking) {
    let k = tracking_index(n, i, blocks);
    let e = k + 2 + blocks.eta_len();
    y[k..k + 2].copy_from_slice(&t.sigma);
    y[k + 2..e].copy_from_slice(&t.eta[..blocks.eta_len()]);
    if blocks.disturbance {
        y[e..e + 2].copy_from_slice(&t.disturbance);
    }
    if blocks.leader_path {
        y[k + blocks.leader_path_offset()] = t.leader_path;
    }
}

/// Index of follower i's w_i in the correction block of `n` followers.
#[must_use]
pub fn correction_index(n: usize, i: usize) -> usize {
    n * STRIDE + 1 + 2 * i
}

/// Follower i's correction w_i in `y` of `n` followers (zero when `y` has no correction
/// block: the paper's design).
#[must_use]
pub fn correction(y: &[f64], n: usize, i: usize) -> [f64; 2] {
    let k = correction_index(n, i);
    y.get(k..k + 2).map_or([0.0; 2], |w| [w[0], w[1]])
}

/// Writes follower i's correction entries (w_i or its rate) into `y` of `n` followers, which
/// must have the correction block.
pub fn set_correction(y: &mut [f64], n: usize, i: usize, w: &[f64; 2]) {
    let k = correction_index(n, i);
    y[k..k + 2].copy_from_slice(w);
}

/// Index of the leader's path integral P₀ for `n` followers.
#[must_use]
pub fn leader_path_index(n: usize) -> usize {
    n * STRIDE
}

/// Follower i's true plant state in the ODE state `y`.
#[must_use]
pub fn plant_state(y: &[f64], i: usize) -> PlantState {
    let b = i * STRIDE;
    PlantState {
        q: [y[b + Q], y[b + Q + 1]],
        qd: [y[b + QD], y[b + QD + 1]],
    }
}

/// Follower i's observer state in `y`.
#[must_use]
pub fn observer_state(y: &[f64], i: usize) -> ObserverState {
    let b = i * STRIDE;
    ObserverState {
        xhat: [y[b + XHAT], y[b + XHAT + 1]],
        zhat: [y[b + ZHAT], y[b + ZHAT + 1]],
    }
}

/// Follower i's controller state in `y` of `n` followers with the design's `blocks` (the
/// continuous mode: no sampled path).
#[must_use]
pub fn controller_state(y: &[f64], n: usize, i: usize, blocks: Blocks) -> ControllerState {
    ControllerState {
        observer: observer_state(y, i),
        correction: correction(y, n, i),
        tracking: tracking(y, n, i, blocks),
    }
}

/// Follower i's true path integral P in `y` (the continuous sensor's value).
#[must_use]
pub fn path(y: &[f64], i: usize) -> f64 {
    y[i * STRIDE + PATH]
}

/// What the continuous sensor of follower i delivers: q and P, nothing else.
#[must_use]
pub fn continuous_measurement(y: &[f64], i: usize) -> Measurement {
    let b = i * STRIDE;
    Measurement {
        q: [y[b + Q], y[b + Q + 1]],
        path: y[b + PATH],
    }
}

/// Writes follower i's plant state, observer state and path integral into `y`.
pub fn set_follower(y: &mut [f64], i: usize, plant: &PlantState, obs: &ObserverState, path: f64) {
    let b = i * STRIDE;
    y[b + Q..b + Q + 2].copy_from_slice(&plant.q);
    y[b + QD..b + QD + 2].copy_from_slice(&plant.qd);
    set_observer(y, i, obs);
    y[b + PATH] = path;
}

/// Writes follower i's observer state into `y`.
pub fn set_observer(y: &mut [f64], i: usize, obs: &ObserverState) {
    let b = i * STRIDE;
    y[b + XHAT..b + XHAT + 2].copy_from_slice(&obs.xhat);
    y[b + ZHAT..b + ZHAT + 2].copy_from_slice(&obs.zhat);
}

/// The name of entry `k` of the state of followers `ids` with the design's `blocks`: the
/// follower's id (`leader` for P₀) and the entry's name.
#[must_use]
pub fn describe(k: usize, ids: &[String], blocks: Blocks) -> (String, String) {
    let n = ids.len();
    if k >= tracking_start(n) && blocks.tracking > 0 {
        let c = k - tracking_start(n);
        let name = match c % blocks.tracking {
            0 => "sigma1".to_string(),
            1 => "sigma2".to_string(),
            e if e < blocks.disturbance_offset() => format!("eta{}", e - 1),
            e if e < blocks.leader_path_offset() => {
                format!("dhat{}", e + 1 - blocks.disturbance_offset())
            }
            _ => "p0hat".to_string(),
        };
        return (ids[c / blocks.tracking].clone(), name);
    }
    match k.cmp(&(n * STRIDE)) {
        std::cmp::Ordering::Less => (ids[k / STRIDE].clone(), NAMES[k % STRIDE].to_string()),
        std::cmp::Ordering::Equal => ("leader".to_string(), "P0".to_string()),
        std::cmp::Ordering::Greater => {
            let c = k - n * STRIDE - 1;
            (ids[c / 2].clone(), ["w1", "w2"][c % 2].to_string())
        }
    }
}
