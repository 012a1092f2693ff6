//! The leader: a prescribed joint trajectory q₀(t) of an arm with the followers' dynamics,
//! its (x₀, z₀) and the bound z̄₀ = sup_t ‖ż₀(t)‖ of Assumption 1; [`Leader`], its state in the
//! closed loop ([`LeaderState`]) and what it sends its out-neighbours.

use serde::{Deserialize, Serialize};

use crate::model::{generated, ModelParams, RobotParams};
use crate::sim::controller::Message;
use crate::sim::plant::PlantState;
use crate::sim::x_map::{self, X2Map};

/// One sinusoid A sin(ω t + φ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid {
    /// Amplitude A (rad).
    pub amplitude: f64,
    /// Angular frequency ω (rad/s).
    pub omega: f64,
    /// Phase φ (rad).
    #[serde(default)]
    pub phase: f64,
}

/// One joint's trajectory: a polynomial Σ cₖ tᵏ plus a sum of sinusoids.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointTrajectory {
    /// Polynomial coefficients c₀, c₁, … (rad, rad/s, …), lowest degree first.
    #[serde(default)]
    pub polynomial: Vec<f64>,
    /// Sinusoids added to the polynomial.
    #[serde(default)]
    pub sinusoids: Vec<Sinusoid>,
}

/// Position, velocity and acceleration of a joint or of the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics<T> {
    /// Position (rad).
    pub q: T,
    /// Velocity (rad/s).
    pub qd: T,
    /// Acceleration (rad/s²).
    pub qdd: T,
}

impl JointTrajectory {
    /// Position, velocity and acceleration at time `t`.
    #[must_use]
    pub fn eval(&self, t: f64) -> Kinematics<f64> {
        // Horner for q, q̇ and q̈ together.
        let (mut q, mut qd, mut qdd) = (0.0, 0.0, 0.0);
        for c in self.polynomial.iter().rev() {
            qdd = qdd * t + 2.0 * qd;
            qd = qd * t + q;
            q = q * t + c;
        }
        let mut k = Kinematics { q, qd, qdd };
        for s in &self.sinusoids {
            let (sn, cs) = (s.omega * t + s.phase).sin_cos();
            k.q += s.amplitude * sn;
            k.qd += s.amplitude * s.omega * cs;
            k.qdd -= s.amplitude * s.omega * s.omega * sn;
        }
        k
    }

    /// True if every coefficient and sinusoid parameter is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.polynomial.iter().all(|c| c.is_finite())
            && self
                .sinusoids
                .iter()
                .all(|s| s.amplitude.is_finite() && s.omega.is_finite() && s.phase.is_finite())
    }
}

/// The leader's trajectory q₀(t) = [q₀₁(t), q₀₂(t)].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeaderTrajectory {
    /// Joint 1.
    pub q1: JointTrajectory,
    /// Joint 2.
    pub q2: JointTrajectory,
}

impl LeaderTrajectory {
    /// The paper's Section V leader, q₀(t) = [2t, sin t].
    #[must_use]
    pub fn paper() -> Self {
        Self {
            q1: JointTrajectory {
                polynomial: vec![0.0, 2.0],
                sinusoids: vec![],
            },
            q2: JointTrajectory {
                polynomial: vec![],
                sinusoids: vec![Sinusoid {
                    amplitude: 1.0,
                    omega: 1.0,
                    phase: 0.0,
                }],
            },
        }
    }

    /// q₀, q̇₀, q̈₀ at time `t`.
    #[must_use]
    pub fn eval(&self, t: f64) -> Kinematics<[f64; 2]> {
        let (a, b) = (self.q1.eval(t), self.q2.eval(t));
        Kinematics {
            q: [a.q, b.q],
            qd: [a.qd, b.qd],
            qdd: [a.qdd, b.qdd],
        }
    }

    /// ‖ż₀(t)‖ with ż₀ = Ṫ q̇₀ + T q̈₀ from the generated `z_dot`.
    #[must_use]
    pub fn zdot_norm(&self, t: f64, model: &ModelParams) -> f64 {
        let k = self.eval(t);
        let zd = generated::z_dot(k.q[1], &k.qd, &k.qdd, &model.o);
        zd[0].hypot(zd[1])
    }
}

/// Grid points per unit interval used by [`zbar0`] before refinement.
const GRID_POINTS: usize = 2000;

/// sup of ‖ż₀(t)‖ over t ∈ [t0, t1]: a dense grid of `GRID_POINTS` intervals, then
/// golden-section refinement on the bracket of every grid maximum. Over one period of a
/// periodic ż₀ (the paper's leader: ż₀ depends on t only through sin t and cos t, period 2π)
/// this is z̄₀ of Assumption 1.
#[must_use]
pub fn zbar0(trajectory: &LeaderTrajectory, model: &ModelParams, t0: f64, t1: f64) -> f64 {
    zbar0_with_grid(trajectory, model, t0, t1, GRID_POINTS)
}

/// [`zbar0`] with a grid of `n` intervals (n ≥ 2), for convergence tests.
#[must_use]
pub fn zbar0_with_grid(
    trajectory: &LeaderTrajectory,
    model: &ModelParams,
    t0: f64,
    t1: f64,
    n: usize,
) -> f64 {
    let n = n.max(2);
    let h = (t1 - t0) / n as f64;
    let f = |t: f64| trajectory.zdot_norm(t.clamp(t0, t1), model);
    let values: Vec<f64> = (0..=n).map(|k| f(t0 + h * k as f64)).collect();
    let mut best = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    for k in 0..=n {
        let left = if k == 0 {
            f64::NEG_INFINITY
        } else {
            values[k - 1]
        };
        let right = if k == n {
            f64::NEG_INFINITY
        } else {
            values[k + 1]
        };
        if values[k] >= left && values[k] >= right {
            let a = t0 + h * (k as f64 - 1.0);
            let b = t0 + h * (k as f64 + 1.0);
            best = best.max(golden_max(&f, a.max(t0), b.min(t1)).1);
        }
    }
    best
}

/// Golden-section search for the maximum of a unimodal `f` on [a, b]; returns (t*, f(t*)).
/// Stops when the bracket is below 1e-12 relative to its position (the value is then accurate
/// to ~1e-24 relative near a smooth maximum, far below rounding).
pub fn golden_max(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while (b - a).abs() > 1e-12 * (1.0 + a.abs().max(b.abs())) {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    let t = 0.5 * (a + b);
    (t, f(t))
}

/// z̄₀ for the paper's Section V example: the leader q₀(t) = [2t, sin t] on the paper's robot,
/// maximised over one period [0, 2π].
///
/// # Panics
/// Never: the paper's robot parameters are valid.
#[must_use]
pub fn paper_zbar0() -> f64 {
    let model = RobotParams::paper()
        .model()
        .expect("the paper's robot parameters are valid");
    zbar0(
        &LeaderTrajectory::paper(),
        &model,
        0.0,
        std::f64::consts::TAU,
    )
}

/// The leader: its arm, trajectory and x₂ map.
#[derive(Debug, Clone)]
pub struct Leader {
    /// Its model.
    pub model: ModelParams,
    /// q₀(t).
    pub trajectory: LeaderTrajectory,
    x2_map: X2Map,
}

/// The leader's state at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeaderState {
    /// q₀, q̇₀.
    pub plant: PlantState,
    /// x₀ (errata eq. (15)).
    pub x: [f64; 2],
    /// z₀ = T(q₀) q̇₀.
    pub z: [f64; 2],
    /// dP₀/dt = M₁₁(q₀₂) q̇₀₁.
    pub path_rate: f64,
}

/// The leader's quantities at time `t` that do not depend on its path integral P₀.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LeaderAt {
    pub(crate) t: f64,
    plant: PlantState,
    /// ∫₀^{q₀₂} M₁₂, so that x₀₁ = P₀ + int_m12.
    int_m12: f64,
    /// x₀₂.
    x2: f64,
    /// z₀ = T(q₀) q̇₀.
    z: [f64; 2],
    /// dP₀/dt = M₁₁(q₀₂) q̇₀₁.
    path_rate: f64,
}

impl LeaderAt {
    /// The leader's state with path integral `path`.
    pub(crate) fn state(&self, path: f64) -> LeaderState {
        LeaderState {
            plant: self.plant,
            x: x_map::x_from_parts(path, self.int_m12, self.x2),
            z: self.z,
            path_rate: self.path_rate,
        }
    }
}

impl LeaderState {
    /// What the leader sends its out-neighbours: (x₀, z₀, q₀).
    #[must_use]
    pub fn message(&self) -> Message {
        Message::new(self.x, self.z, self.plant.q)
    }
}

impl Leader {
    /// A leader with `model` following `trajectory`.
    #[must_use]
    pub fn new(model: ModelParams, trajectory: LeaderTrajectory) -> Self {
        Self {
            x2_map: X2Map::new(&model),
            model,
            trajectory,
        }
    }

    /// Its x₂ map.
    #[must_use]
    pub fn x2_map(&self) -> &X2Map {
        &self.x2_map
    }

    /// Its state at `t` given its path integral P₀(t).
    #[must_use]
    pub fn state(&self, t: f64, path: f64) -> LeaderState {
        self.at(t).state(path)
    }

    /// What its state at `t` does not take from P₀, from one evaluation of q₀(t).
    pub(crate) fn at(&self, t: f64) -> LeaderAt {
        let k = self.trajectory.eval(t);
        LeaderAt {
            t,
            plant: PlantState { q: k.q, qd: k.qd },
            int_m12: generated::int_m12(k.q[1], &self.model.o),
            x2: self.x2_map.x2(k.q[1]),
            z: generated::z_from_qd(k.q[1], &k.qd, &self.model.o),
            path_rate: self.path_rate_of(&k),
        }
    }

    /// dP₀/dt = M₁₁(q₀₂) q̇₀₁ at `t` (alone, for the sampled mode's plant steps).
    #[must_use]
    pub fn path_rate(&self, t: f64) -> f64 {
        self.path_rate_of(&self.trajectory.eval(t))
    }

    fn path_rate_of(&self, k: &Kinematics<[f64; 2]>) -> f64 {
        x_map::m11(k.q[1], &self.model) * k.qd[0]
    }

    /// P₀(0) with the path convention of [`x_map::path_from_rest`].
    #[must_use]
    pub fn initial_path(&self) -> f64 {
        x_map::path_from_rest(self.trajectory.eval(0.0).q, &self.model)
    }
}
