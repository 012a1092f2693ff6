//! The time series of a run, as typed columns: every recorded quantity is a vector of
//! numbers with a name and a unit, one value per recorded instant (every
//! `output.csv_interval` seconds). [`TimeSeries::to_csv`] is one way to write it (the
//! `timeseries.csv` of `elsync simulate --out` and of the report); the report, the CLI and
//! the Python bindings read the columns directly.
//!
//! Units: q in rad, q̇ in rad/s, τ in N·m; x₁ in kg·m² (∫M₁₁ dq₁), x₂ in kg^½·m (∫T₂₂ dq₂),
//! z = ẋ in the same per second; the repaired design's correction w in the units of x. The
//! error norms mix the units of their components where x or z are concerned ("model units").
//!
//! The `x` error is what each design's controller drives to zero: ‖x_i − x₀‖ in the paper's
//! design, ‖x'_i − x₀‖ with x' = x − w (rp-01) in the repaired one, whose true x_i keeps the
//! offset w_i (it is x' that the law makes track x₀, while q_i → q₀). With w ≡ 0 the two are
//! the same number, so the paper's design is unchanged.

use std::fmt::Write as _;

use crate::sim::snapshot::{AgentSnapshot, LeaderState};
use crate::sim::vec2::{self, dist};

/// The errors tracked per follower, in summary, series and CSV order.
pub const ERROR_NAMES: [&str; 6] = ["position", "velocity", "x", "z", "x_observer", "z_observer"];

/// The unit of each error norm, in the order of [`ERROR_NAMES`].
pub const ERROR_UNITS: [&str; 6] = [
    "rad",
    "rad/s",
    "model units",
    "model units",
    "model units",
    "model units",
];

/// A recorded two-component quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Vector {
    /// Its name (`q`, `qd`, `x`, `z`, `xhat`, `zhat`, `tau`, `w`).
    pub name: &'static str,
    /// The unit of each component.
    pub units: [&'static str; 2],
    /// One value per recorded instant.
    pub values: Vec<[f64; 2]>,
}

impl Vector {
    fn new(name: &'static str, units: [&'static str; 2]) -> Self {
        Self {
            name,
            units,
            values: Vec::new(),
        }
    }

    /// Component `k` (0 or 1) of every value.
    #[must_use]
    pub fn component(&self, k: usize) -> Vec<f64> {
        self.values.iter().map(|v| v[k]).collect()
    }
}

/// A recorded scalar quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Scalar {
    /// Its name.
    pub name: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// One value per recorded instant.
    pub values: Vec<f64>,
}

impl Scalar {
    fn new(name: &'static str, unit: &'static str) -> Self {
        Self {
            name,
            unit,
            values: Vec::new(),
        }
    }
}

const RAD: [&str; 2] = ["rad", "rad"];
const RAD_PER_S: [&str; 2] = ["rad/s", "rad/s"];
const X_UNITS: [&str; 2] = ["kg·m²", "kg^½·m"];
const Z_UNITS: [&str; 2] = ["kg·m²/s", "kg^½·m/s"];

/// The leader's recorded quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct LeaderSeries {
    /// q₀.
    pub q: Vector,
    /// q̇₀.
    pub qd: Vector,
    /// x₀ (errata eq. (15)).
    pub x: Vector,
    /// z₀ = T(q₀) q̇₀.
    pub z: Vector,
}

/// One follower's recorded quantities (true states, the observer's estimates, the torque
/// and the error norms).
#[derive(Debug, Clone, PartialEq)]
pub struct FollowerSeries {
    /// Follower id.
    pub id: String,
    /// q_i.
    pub q: Vector,
    /// q̇_i.
    pub qd: Vector,
    /// x_i, from the true path integral.
    pub x: Vector,
    /// z_i = T(q_i) q̇_i.
    pub z: Vector,
    /// x̂_i, the observer's estimate of x_i.
    pub xhat: Vector,
    /// ẑ_i, the observer's estimate of z_i.
    pub zhat: Vector,
    /// τ_i.
    pub tau: Vector,
    /// w_i of (rp-01), the repaired design's correction; `None` in the paper's design.
    pub correction: Option<Vector>,
    /// σ_i of the integral term (rp-10) (rad) and C η_i, the follower's estimate of the
    /// leader's position from its leader observer (hd-02) (rad): the heterogeneous design's
    /// tracking states; `None` in the other designs.
    pub tracking: Option<[Vector; 2]>,
    /// ‖q_i − q₀‖, ‖q̇_i − q̇₀‖, ‖x'_i − x₀‖ (x' = x − w, = x in the paper's design),
    /// ‖z_i − z₀‖, ‖x̂_i − x_i‖, ‖ẑ_i − z_i‖, named by [`ERROR_NAMES`].
    pub errors: [Scalar; 6],
}

impl FollowerSeries {
    fn new(id: &str, corrected: bool, tracking: bool) -> Self {
        Self {
            id: id.to_string(),
            q: Vector::new("q", RAD),
            qd: Vector::new("qd", RAD_PER_S),
            x: Vector::new("x", X_UNITS),
            z: Vector::new("z", Z_UNITS),
            xhat: Vector::new("xhat", X_UNITS),
            zhat: Vector::new("zhat", Z_UNITS),
            tau: Vector::new("tau", ["N·m", "N·m"]),
            correction: corrected.then(|| Vector::new("w", X_UNITS)),
            tracking: tracking.then(|| [Vector::new("sigma", RAD), Vector::new("q0hat", RAD)]),
            errors: std::array::from_fn(|k| Scalar::new(ERROR_NAMES[k], ERROR_UNITS[k])),
        }
    }

    /// Every two-component quantity of both designs, in a fixed order (w, of the repaired
    /// design only, is [`FollowerSeries::correction`]).
    #[must_use]
    pub fn vectors(&self) -> [&Vector; 7] {
        [
            &self.q, &self.qd, &self.x, &self.z, &self.xhat, &self.zhat, &self.tau,
        ]
    }
}

/// A run's time series.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    /// Time (s).
    pub t: Scalar,
    /// The leader.
    pub leader: LeaderSeries,
    /// The followers, in graph order.
    pub followers: Vec<FollowerSeries>,
}

/// The six error norms of [`ERROR_NAMES`] from the true states (the `x` error of x' = x − w,
/// see the module doc).
#[must_use]
pub fn error_norms(l: &LeaderState, a: &AgentSnapshot) -> [f64; 6] {
    let x_corrected = vec2::sub(&a.x, &a.correction);
    [
        dist(&a.plant.q, &l.plant.q),
        dist(&a.plant.qd, &l.plant.qd),
        dist(&x_corrected, &l.x),
        dist(&a.z, &l.z),
        dist(&a.observer.xhat, &a.x),
        dist(&a.observer.zhat, &a.z),
    ]
}

/// The leader's CSV columns (after `t_s`).
const LEADER_CSV: [&str; 4] = [
    "leader_q1_rad",
    "leader_q2_rad",
    "leader_qd1_rad_per_s",
    "leader_qd2_rad_per_s",
];

/// Each follower's CSV columns, prefixed `{id}_`: q, q̇, τ, then the error norms in the
/// order of [`ERROR_NAMES`] (then [`CORRECTION_CSV`] with the repaired design).
const FOLLOWER_CSV: [&str; 12] = [
    "q1_rad",
    "q2_rad",
    "qd1_rad_per_s",
    "qd2_rad_per_s",
    "tau1_N_m",
    "tau2_N_m",
    "err_q_rad",
    "err_qd_rad_per_s",
    "err_x",
    "err_z",
    "err_xhat",
    "err_zhat",
];

/// The repaired design's extra columns per follower, prefixed `{id}_`: w₁ (kg·m²), w₂ (kg^½·m).
const CORRECTION_CSV: [&str; 2] = ["w1_kg_m2", "w2_kg_sqrt_m"];

/// The heterogeneous design's extra columns per follower after [`CORRECTION_CSV`], prefixed
/// `{id}_`: σ (rad) and the leader observer's estimate of q₀ (rad).
const TRACKING_CSV: [&str; 4] = ["sigma1_rad", "sigma2_rad", "q0hat1_rad", "q0hat2_rad"];

impl TimeSeries {
    /// An empty series for followers `ids`, with the correction w when `corrected` and the
    /// heterogeneous design's σ and estimate of q₀ when `tracking`.
    #[must_use]
    pub fn new(ids: &[String], corrected: bool, tracking: bool) -> Self {
        Self {
            t: Scalar::new("t", "s"),
            leader: LeaderSeries {
                q: Vector::new("q", RAD),
                qd: Vector::new("qd", RAD_PER_S),
                x: Vector::new("x", X_UNITS),
                z: Vector::new("z", Z_UNITS),
            },
            followers: ids
                .iter()
                .map(|id| FollowerSeries::new(id, corrected, tracking))
                .collect(),
        }
    }

    /// Number of recorded instants.
    #[must_use]
    pub fn len(&self) -> usize {
        self.t.values.len()
    }

    /// True before the first record.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.t.values.is_empty()
    }

    /// Records one instant (`errors[i]` are follower i's [`error_norms`]).
    pub fn push(
        &mut self,
        t: f64,
        leader: &LeaderState,
        agents: &[AgentSnapshot],
        errors: &[[f64; 6]],
    ) {
        self.t.values.push(t);
        let l = &mut self.leader;
        l.q.values.push(leader.plant.q);
        l.qd.values.push(leader.plant.qd);
        l.x.values.push(leader.x);
        l.z.values.push(leader.z);
        for ((f, a), e) in self.followers.iter_mut().zip(agents).zip(errors) {
            f.q.values.push(a.plant.q);
            f.qd.values.push(a.plant.qd);
            f.x.values.push(a.x);
            f.z.values.push(a.z);
            f.xhat.values.push(a.observer.xhat);
            f.zhat.values.push(a.observer.zhat);
            f.tau.values.push(a.tau);
            if let Some(w) = &mut f.correction {
                w.values.push(a.correction);
            }
            if let (Some([sigma, estimate]), Some(t)) = (&mut f.tracking, &a.tracking) {
                sigma.values.push(t.sigma);
                estimate.values.push(t.leader_estimate);
            }
            for (col, v) in f.errors.iter_mut().zip(e) {
                col.values.push(*v);
            }
        }
    }

    /// The series as CSV text, header first: `t_s`, the leader's q and q̇, then per follower
    /// `{id}_` q, q̇, τ, the error norms and, with the repaired design, w (x, z, x̂ and ẑ
    /// themselves are in the columns, not in the CSV). Time is written in Rust's shortest round-trip form, the rest in `e`
    /// notation.
    #[must_use]
    pub fn to_csv(&self) -> String {
        let mut out = String::from("t_s");
        for col in LEADER_CSV {
            let _ = write!(out, ",{col}");
        }
        for f in &self.followers {
            let extra = f
                .correction
                .as_ref()
                .map_or(&[][..], |_| &CORRECTION_CSV[..]);
            let tracking = f.tracking.as_ref().map_or(&[][..], |_| &TRACKING_CSV[..]);
            for col in FOLLOWER_CSV.iter().chain(extra).chain(tracking) {
                let _ = write!(out, ",{}", csv_field(&format!("{}_{col}", f.id)));
            }
        }
        out.push('\n');
        for (k, t) in self.t.values.iter().enumerate() {
            let _ = write!(out, "{t}");
            let l = &self.leader;
            for v in l.q.values[k].iter().chain(&l.qd.values[k]) {
                let _ = write!(out, ",{v:e}");
            }
            for f in &self.followers {
                let vectors = [&f.q, &f.qd, &f.tau].map(|c| c.values[k]);
                let errors = f.errors.iter().map(|c| c.values[k]);
                let w = f.correction.iter().flat_map(|w| w.values[k]);
                let tracking = f.tracking.iter().flatten().flat_map(|c| c.values[k]);
                for v in vectors
                    .iter()
                    .flatten()
                    .copied()
                    .chain(errors)
                    .chain(w)
                    .chain(tracking)
                {
                    let _ = write!(out, ",{v:e}");
                }
            }
            out.push('\n');
        }
        out
    }
}

/// One CSV field per RFC 4180: quoted (with `"` doubled) when it holds a comma, a quote or
/// a line break, as a follower id may.
fn csv_field(text: &str) -> std::borrow::Cow<'_, str> {
    match text.contains([',', '"', '\n', '\r']) {
        true => format!("\"{}\"", text.replace('"', "\"\"")).into(),
        false => text.into(),
    }
}
