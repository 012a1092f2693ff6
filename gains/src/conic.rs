//! Running clarabel on a conic program, for the dense SDP reference and the bundle method's
//! subproblem alike: quiet default settings, and only a (nearly) solved status is a result.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolution, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Solves min ½ xᵀPx + qᵀx subject to A x + s = b, s in `cones`, with clarabel's default
/// settings and no output.
///
/// # Errors
/// The detail of the failure: clarabel's rejection of the data, or its final status when that
/// is neither `Solved` nor `AlmostSolved`.
pub(crate) fn solve(
    p: &CscMatrix<f64>,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
) -> Result<DefaultSolution<f64>, String> {
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver =
        DefaultSolver::new(p, q, a, b, cones, settings).map_err(|e| format!("{e:?}"))?;
    solver.solve();
    let sol = solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(sol),
        status => Err(format!("clarabel status {status:?}")),
    }
}
