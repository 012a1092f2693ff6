//! The leader's trajectory as the follower crate's exosystem (hd-01,
//! [`elsync_follower::exosystem`]): each joint's polynomial a chain of integrators, each
//! sinusoid an oscillator; and the leader's own exosystem state η₀(t), which it sends.

use elsync_follower::exosystem::{Block, TooManyStates};
pub use elsync_follower::{ExoState, Exosystem, MAX_STATES};

use crate::sim::leader::{JointTrajectory, LeaderTrajectory};

/// A leader trajectory that the exosystem cannot carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "needs {needed} exosystem states (a polynomial of degree d needs d + 1, a sinusoid 2), \
     more than the design's {MAX_STATES}"
)]
pub struct TooLarge {
    /// The states the trajectory needs.
    pub needed: usize,
}

fn joint_blocks(joint: u32, trajectory: &JointTrajectory) -> impl Iterator<Item = Block> + '_ {
    let len = trajectory.polynomial.len() as u32;
    let chain = (len > 0).then_some(Block::Chain { joint, len });
    chain
        .into_iter()
        .chain(trajectory.sinusoids.iter().map(move |s| Block::Oscillator {
            joint,
            omega: s.omega,
        }))
}

/// The exosystem of `trajectory` (eq. (hd-01)).
///
/// # Errors
/// [`TooLarge`] when it needs more than [`MAX_STATES`] states.
pub fn of(trajectory: &LeaderTrajectory) -> Result<Exosystem, TooLarge> {
    let blocks: Vec<Block> = joint_blocks(0, &trajectory.q1)
        .chain(joint_blocks(1, &trajectory.q2))
        .collect();
    Exosystem::new(&blocks).map_err(|TooManyStates { needed }| TooLarge { needed })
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

/// The leader's own state η₀(t) in the state order of [`of`] (eq. (hd-01): the chains hold
/// p⁽ᵏ⁾(t), the oscillators A sin(ω t + φ), A cos(ω t + φ)).
#[must_use]
pub fn leader_state(trajectory: &LeaderTrajectory, t: f64) -> ExoState {
    let mut eta = [0.0; MAX_STATES];
    let mut k = 0;
    for joint in [&trajectory.q1, &trajectory.q2] {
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

    /// C η₀(t), C S η₀(t), C S² η₀(t) are the trajectory's q, q̇, q̈ at t; tolerance: 1e-12
    /// relative (the two evaluations round differently, a few ulps of the largest term).
    #[test]
    fn the_leader_state_reproduces_the_trajectory() {
        let traj = cubic_and_two_sines();
        let exo = of(&traj).unwrap();
        assert_eq!(exo.dim(), 4 + 2 + 2);
        for t in [0.0, 0.3, 1.7, 12.5] {
            let m = exo.motion(&leader_state(&traj, t));
            let want = traj.eval(t);
            for j in 0..2 {
                for (got, want) in [(m.q, want.q), (m.qd, want.qd), (m.qdd, want.qdd)] {
                    assert!((got[j] - want[j]).abs() <= 1e-12 * (1.0 + want[j].abs()));
                }
            }
        }
    }

    /// η̇ = S η: the leader's state moves by S η₀ (central difference, h = 1e-5: error
    /// O(h²) times the third derivative, below 1e-8 here).
    #[test]
    fn the_leader_state_moves_by_s() {
        let traj = cubic_and_two_sines();
        let exo = of(&traj).unwrap();
        let (t, h) = (0.9, 1e-5);
        let (a, b) = (leader_state(&traj, t + h), leader_state(&traj, t - h));
        let rate = exo.rate(&leader_state(&traj, t));
        for k in 0..exo.dim() {
            assert!(
                ((a[k] - b[k]) / (2.0 * h) - rate[k]).abs() < 1e-8,
                "entry {k}"
            );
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
        assert_eq!(of(&traj).unwrap_err(), TooLarge { needed: 17 });
    }
}
