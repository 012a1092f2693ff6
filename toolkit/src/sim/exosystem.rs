//! The leader's trajectory as the output of a known linear exosystem, and the distributed
//! observer of its state that the heterogeneous design runs (`docs/heterogeneous_design.md`,
//! labels hd-NN).
//!
//! eq. (hd-01): η̇ = S η, q₀ = C η. Each joint's polynomial Σ cₖ tᵏ of degree d is a chain of
//! d + 1 integrators holding its value and derivatives (p, ṗ, …, p⁽ᵈ⁾); each sinusoid
//! A sin(ω t + φ) is an oscillator holding (A sin(ω t + φ), A cos(ω t + φ)). S has every
//! eigenvalue on the imaginary axis (0 for the chains, ±iω for the oscillators), so the
//! observer's error dynamics I ⊗ S − μ (L+B) ⊗ I (hd-02) are Hurwitz for every μ > 0.
//!
//! What a follower is assumed to know: the class of the leader's trajectory (the blocks of
//! S and C: the polynomials' degrees and the sinusoids' frequencies), not its coefficients;
//! the leader sends its exosystem state η₀(t) to the followers it pins.

use crate::sim::leader::{JointTrajectory, Kinematics, LeaderTrajectory};

/// The most exosystem states the design carries (a leader whose trajectory needs more is
/// refused before the run).
pub const MAX_STATES: usize = 16;

/// An exosystem state η (its first [`Exosystem::dim`] entries are used, the rest are zero).
pub type ExoState = [f64; MAX_STATES];

/// One block of S.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Block {
    /// A chain of `len` integrators: a polynomial of degree `len − 1`.
    Chain { len: usize },
    /// A harmonic oscillator of angular frequency ω (rad/s).
    Oscillator { omega: f64 },
}

impl Block {
    fn len(self) -> usize {
        match self {
            Self::Chain { len } => len,
            Self::Oscillator { .. } => 2,
        }
    }
}

/// The exosystem (S, C) of a leader trajectory and the trajectory itself (the leader's own
/// state η₀(t) is evaluated from it).
#[derive(Debug, Clone, PartialEq)]
pub struct Exosystem {
    /// Per joint, its blocks in order (the chain first, then one oscillator per sinusoid).
    blocks: [Vec<Block>; 2],
    trajectory: LeaderTrajectory,
    dim: usize,
}

/// A leader trajectory that the exosystem cannot carry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "needs {needed} exosystem states (a polynomial of degree d needs d + 1, a sinusoid 2), \
     more than the design's {MAX_STATES}"
)]
pub struct TooManyStates {
    /// The states the trajectory needs.
    pub needed: usize,
}

fn joint_blocks(joint: &JointTrajectory) -> Vec<Block> {
    let chain = (!joint.polynomial.is_empty()).then_some(Block::Chain {
        len: joint.polynomial.len(),
    });
    chain
        .into_iter()
        .chain(joint.sinusoids.iter().map(|s| Block::Oscillator { omega: s.omega }))
        .collect()
}

/// The k-th derivative of Σ cⱼ tʲ at `t` (Horner on the differentiated coefficients).
fn polynomial_derivative(coefficients: &[f64], k: usize, t: f64) -> f64 {
    let mut value = 0.0;
    for (j, c) in coefficients.iter().enumerate().skip(k).rev() {
        let falling: f64 = ((j - k + 1)..=j).map(|m| m as f64).product();
        value = value * t + falling * c;
    }
    value
}

impl Exosystem {
    /// The exosystem of `trajectory`.
    ///
    /// # Errors
    /// [`TooManyStates`] when it needs more than [`MAX_STATES`] states.
    pub fn new(trajectory: &LeaderTrajectory) -> Result<Self, TooManyStates> {
        let blocks = [joint_blocks(&trajectory.q1), joint_blocks(&trajectory.q2)];
        let dim = blocks.iter().flatten().map(|b| b.len()).sum();
        match dim <= MAX_STATES {
            true => Ok(Self {
                blocks,
                trajectory: trajectory.clone(),
                dim,
            }),
            false => Err(TooManyStates { needed: dim }),
        }
    }

    /// The number of states.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The leader's own state η₀(t) (eq. (hd-01): the chains hold p⁽ᵏ⁾(t), the oscillators
    /// A sin(ω t + φ), A cos(ω t + φ)).
    #[must_use]
    pub fn leader_state(&self, t: f64) -> ExoState {
        let mut eta = [0.0; MAX_STATES];
        let mut k = 0;
        for joint in [&self.trajectory.q1, &self.trajectory.q2] {
            for d in 0..joint.polynomial.len() {
                eta[k] = polynomial_derivative(&joint.polynomial, d, t);
                k += 1;
            }
            for s in &joint.sinusoids {
                let (sn, cs) = (s.omega * t + s.phase).sin_cos();
                eta[k] = s.amplitude * sn;
                eta[k + 1] = s.amplitude * cs;
                k += 2;
            }
        }
        eta
    }

    /// S η, eq. (hd-01).
    #[must_use]
    pub fn rate(&self, eta: &ExoState) -> ExoState {
        let mut out = [0.0; MAX_STATES];
        let mut k = 0;
        for block in self.blocks.iter().flatten() {
            match *block {
                Block::Chain { len } => out[k..k + len - 1].copy_from_slice(&eta[k + 1..k + len]),
                Block::Oscillator { omega } => {
                    out[k] = omega * eta[k + 1];
                    out[k + 1] = -omega * eta[k];
                }
            }
            k += block.len();
        }
        out
    }

    /// (C η, C S η, C S² η): the position, velocity and acceleration that η stands for.
    #[must_use]
    pub fn kinematics(&self, eta: &ExoState) -> Kinematics<[f64; 2]> {
        let mut out = Kinematics {
            q: [0.0; 2],
            qd: [0.0; 2],
            qdd: [0.0; 2],
        };
        let mut k = 0;
        for (joint, blocks) in self.blocks.iter().enumerate() {
            for block in blocks {
                let derivative = |d: usize| eta[k..k + block.len()].get(d).copied();
                match *block {
                    Block::Chain { .. } => {
                        out.q[joint] += eta[k];
                        out.qd[joint] += derivative(1).unwrap_or(0.0);
                        out.qdd[joint] += derivative(2).unwrap_or(0.0);
                    }
                    Block::Oscillator { omega } => {
                        out.q[joint] += eta[k];
                        out.qd[joint] += omega * eta[k + 1];
                        out.qdd[joint] -= omega * omega * eta[k];
                    }
                }
                k += block.len();
            }
        }
        out
    }

    /// eq. (hd-02): follower i's leader observer,
    /// η̇_i = S η_i + μ [Σ_j a_ij (η_j − η_i) + b_i (η₀ − η_i)], from its own η_i and the
    /// weighted estimates its in-neighbours (and the leader, η₀) sent.
    #[must_use]
    pub fn observer_rate<'a>(
        &self,
        mu: f64,
        own: &ExoState,
        senders: impl Iterator<Item = (f64, &'a ExoState)>,
    ) -> ExoState {
        let mut out = self.rate(own);
        let mut pull = [0.0; MAX_STATES];
        for (a, eta) in senders {
            for k in 0..self.dim {
                pull[k] += a * (eta[k] - own[k]);
            }
        }
        for k in 0..self.dim {
            out[k] += mu * pull[k];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::leader::Sinusoid;

    fn cubic_and_two_sines() -> LeaderTrajectory {
        LeaderTrajectory {
            q1: JointTrajectory {
                polynomial: vec![0.5, -1.0, 0.25, 0.125],
                sinusoids: vec![Sinusoid {
                    amplitude: 0.3,
                    omega: 2.0,
                    phase: 0.7,
                }],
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

    /// C η₀(t), C S η₀(t), C S² η₀(t) are the trajectory's q, q̇, q̈ at t; tolerance: a few
    /// ulps of the largest term (the two evaluations round differently).
    #[test]
    fn the_leader_state_reproduces_the_trajectory() {
        let traj = cubic_and_two_sines();
        let exo = Exosystem::new(&traj).unwrap();
        assert_eq!(exo.dim(), 4 + 2 + 2);
        for t in [0.0, 0.3, 1.7, 12.5] {
            let k = exo.kinematics(&exo.leader_state(t));
            let want = traj.eval(t);
            for j in 0..2 {
                for (got, want) in [(k.q, want.q), (k.qd, want.qd), (k.qdd, want.qdd)] {
                    assert!((got[j] - want[j]).abs() <= 1e-12 * (1.0 + want[j].abs()));
                }
            }
        }
    }

    /// η̇ = S η: the leader's state moves by S η₀ (central difference, h = 1e-5, error O(h²)
    /// times the third derivative, below 1e-8 here).
    #[test]
    fn the_leader_state_moves_by_s() {
        let exo = Exosystem::new(&cubic_and_two_sines()).unwrap();
        let (t, h) = (0.9, 1e-5);
        let (a, b) = (exo.leader_state(t + h), exo.leader_state(t - h));
        let rate = exo.rate(&exo.leader_state(t));
        for k in 0..exo.dim() {
            assert!(((a[k] - b[k]) / (2.0 * h) - rate[k]).abs() < 1e-8, "entry {k}");
        }
    }

    #[test]
    fn a_trajectory_needing_too_many_states_is_refused() {
        let traj = LeaderTrajectory {
            q1: JointTrajectory {
                polynomial: vec![1.0; 17],
                sinusoids: vec![],
            },
            q2: JointTrajectory::default(),
        };
        assert_eq!(
            Exosystem::new(&traj).unwrap_err(),
            TooManyStates { needed: 17 }
        );
    }
}
