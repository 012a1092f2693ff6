//! The plant: one Euler–Lagrange arm, eq. (equ01), M q̈ + C(q, q̇) q̇ + G(q) = τ, integrated in
//! (q, q̇) with the generated M, C, G — never in the transformed coordinates, so that a
//! simulation tests the transformation instead of assuming it.

use crate::model::{generated, ModelParams};

/// The true state of one arm. Only the simulator and the summary read it; controllers receive
/// a [`crate::sim::measurement::Measurement`] instead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    /// Joint angles q (rad).
    pub q: [f64; 2],
    /// Joint velocities q̇ (rad/s).
    pub qd: [f64; 2],
}

/// The rates of one arm's true state that the closed loop integrates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantRates {
    /// q̈ = M⁻¹(τ − C q̇ − G), eq. (equ01).
    pub qdd: [f64; 2],
    /// Ṗ = M₁₁(q₂) q̇₁: the rate of the path integral P of errata eq. (15), which the
    /// continuous sensor integrates from the true motion (see [`crate::sim::measurement`]).
    pub path_rate: f64,
}

/// One arm with its own physical parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    /// Its O and g.
    pub model: ModelParams,
}

impl Plant {
    /// q̈ (eq. (equ01)) and Ṗ at `state` under `tau`, from one evaluation of the generated
    /// `plant_rates` (M, C, G and M₁₁ share their sines and cosines).
    #[must_use]
    pub fn rates(&self, state: &PlantState, tau: &[f64; 2]) -> PlantRates {
        let [qdd1, qdd2, path_rate] =
            generated::plant_rates(&state.q, &state.qd, tau, &self.model.o, self.model.g);
        PlantRates {
            qdd: [qdd1, qdd2],
            path_rate,
        }
    }

    /// Total energy ½ q̇ᵀ M q̇ + U(q) (J).
    #[must_use]
    pub fn energy(&self, state: &PlantState) -> f64 {
        generated::energy(&state.q, &state.qd, &self.model.o, self.model.g)
    }

    /// The gravity torque G(q) of eq. (equ01).
    #[must_use]
    pub fn gravity(&self, q: &[f64; 2]) -> [f64; 2] {
        generated::gravity(q, &self.model.o, self.model.g)
    }

    /// The true transformed velocity z = T(q) q̇, eq. (equ02).
    #[must_use]
    pub fn z(&self, state: &PlantState) -> [f64; 2] {
        generated::z_from_qd(state.q[1], &state.qd, &self.model.o)
    }
}
