//! Time integrators for the continuous mode: fixed-step classical RK4 ([`rk4`]), the
//! adaptive embedded Dormand–Prince pairs 5(4) ([`dopri5`]) and 8(5,3) ([`dop853`]) with
//! error control, diffsol's stiff implicit BDF and ESDIRK3(4) methods on dense matrices
//! ([`implicit`]), diffsol's BDF on a sparse Jacobian with faer's sparse LU ([`sparse_bdf`]),
//! DOP853 followed by BDF from a given time ([`switched`]), and an explicit method handing
//! over to the BDF when a stiffness estimate says so ([`auto`]). What they share: [`ode`] (the ODE
//! interface, tolerances, statistics, errors; re-exported here), [`jacobian`] (a sparse
//! Jacobian and its pattern, for the stiff methods), [`colouring`] (a sparse Jacobian by
//! coloured finite differences) and `step` (the explicit methods' step arithmetic).

pub mod auto;
pub mod colouring;
mod dense_lu;
pub mod dop853;
pub mod dopri5;
pub mod implicit;
pub mod jacobian;
pub mod ode;
pub mod rk4;
pub mod sparse_bdf;
mod step;
pub mod switched;

pub use ode::{IntegrateError, OdeSystem, Reached, Stats, Tolerances};
