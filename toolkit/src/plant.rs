//! The plant: one Euler–Lagrange arm, eq. (equ01), M q̈ + C(q, q̇) q̇ + G(q) = τ, integrated in
//! (q, q̇) with the generated M, C, G — never in the transformed coordinates, so that a
//! simulation tests the transformation instead of assuming it.

use crate::model::{generated, ModelParams};

/// The true state of one arm. Only the simulator and the summary read it; controllers receive
/// a [`crate::measurement::Measurement`] instead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    /// Joint angles q (rad).
    pub q: [f64; 2],
    /// Joint velocities q̇ (rad/s).
    pub qd: [f64; 2],
}

/// One arm with its own physical parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    /// Its O and g.
    pub model: ModelParams,
}

impl Plant {
    /// q̈ = M⁻¹(τ − C q̇ − G), eq. (equ01).
    #[must_use]
    pub fn acceleration(&self, state: &PlantState, tau: &[f64; 2]) -> [f64; 2] {
        generated::forward_dynamics(&state.q, &state.qd, tau, &self.model.o, self.model.g)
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
