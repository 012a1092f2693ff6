//! The classical fourth-order Runge–Kutta method with a fixed step.

use super::ode::{IntegrateError, OdeSystem, Stats};

/// Integrates `sys` from `t0` to `t1` in ⌈(t1 − t0)/dt⌉ equal steps (the last step lands
/// exactly on t1), calling `after_step(sys, t, y)` after every step; an `Err` from it stops the
/// integration.
///
/// # Errors
/// [`IntegrateError::Stopped`] with the callback's error.
pub fn integrate<S: OdeSystem, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    dt: f64,
    mut after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    let steps = (((t1 - t0) / dt) - 1e-9).ceil().max(1.0) as usize;
    let h = (t1 - t0) / steps as f64;
    let mut stepper = Rk4::new(sys.dim());
    for k in 0..steps {
        let t = t0 + h * k as f64;
        stepper.step(sys, t, y, h);
        after_step(sys, t0 + h * (k + 1) as f64, y).map_err(IntegrateError::Stopped)?;
    }
    Ok(Stats {
        steps,
        rejected: 0,
        rhs_evaluations: 4 * steps,
        ..Stats::default()
    })
}

/// Scratch space for RK4 steps.
#[derive(Debug, Clone)]
pub struct Rk4 {
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
}

impl Rk4 {
    /// Buffers for a system of dimension `n`.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
        }
    }

    /// One step y(t) → y(t + h).
    pub fn step<S: OdeSystem>(&mut self, sys: &mut S, t: f64, y: &mut [f64], h: f64) {
        let [k1, k2, k3, k4] = &mut self.k;
        sys.rhs(t, y, k1);
        stage(&mut self.tmp, y, 0.5 * h, k1);
        sys.rhs(t + 0.5 * h, &self.tmp, k2);
        stage(&mut self.tmp, y, 0.5 * h, k2);
        sys.rhs(t + 0.5 * h, &self.tmp, k3);
        stage(&mut self.tmp, y, h, k3);
        sys.rhs(t + h, &self.tmp, k4);
        for i in 0..y.len() {
            y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }
}

/// tmp ← y + a·k.
fn stage(tmp: &mut [f64], y: &[f64], a: f64, k: &[f64]) {
    for ((t, yi), ki) in tmp.iter_mut().zip(y).zip(k) {
        *t = yi + a * ki;
    }
}
