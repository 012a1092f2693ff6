//! The step arithmetic the explicit Runge–Kutta methods share: the next step size and the
//! stage combination.

use super::ode::{IntegrateError, Stats};

/// The step an adaptive method tries from `t`: `h`, shortened to land on `t1`.
///
/// # Errors
/// [`IntegrateError::TooManySteps`] once `stats` has used up `max_steps` (accepted plus
/// rejected), [`IntegrateError::StepSizeUnderflow`] when the step is below rounding level at `t`.
pub(crate) fn next_step<E>(
    t: f64,
    h: f64,
    t1: f64,
    stats: &Stats,
    max_steps: usize,
) -> Result<f64, IntegrateError<E>> {
    if stats.steps + stats.rejected >= max_steps {
        return Err(IntegrateError::TooManySteps { max_steps, t });
    }
    let h = if t + h > t1 { t1 - t } else { h };
    if h <= 1e-14 * t.abs().max(1.0) {
        return Err(IntegrateError::StepSizeUnderflow { t });
    }
    Ok(h)
}

/// out ← y + h Σⱼ aⱼ kⱼ over the stages kⱼ of an explicit Runge–Kutta step (zero aⱼ skipped).
pub(crate) fn combine(out: &mut [f64], y: &[f64], h: f64, a: &[f64], k: &[Vec<f64>]) {
    out.copy_from_slice(y);
    for (aj, kj) in a.iter().zip(k) {
        if *aj != 0.0 {
            axpy(out, h * aj, kj);
        }
    }
}

/// y ← y + a·x.
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}
