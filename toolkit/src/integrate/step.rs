//! The step arithmetic the explicit Runge–Kutta methods share: the start (first stage and
//! first step size), the next step size and the stage combination.

use super::ode::{IntegrateError, OdeSystem, Stats, Tolerances};

/// Where an embedded Runge–Kutta pair with `K` stages starts from (t0, y): the stages with
/// k[0] = f(t0, y) evaluated, a buffer for a step's new solution, the counts so far (that one
/// evaluation) and the first step size ([`initial_step`] for the span t1 − t0).
pub(crate) fn start<S: OdeSystem, const K: usize>(
    sys: &mut S,
    y: &[f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
) -> ([Vec<f64>; K], Vec<f64>, Stats, f64) {
    let n = sys.dim();
    let mut k: [Vec<f64>; K] = std::array::from_fn(|_| vec![0.0; n]);
    sys.rhs(t0, y, &mut k[0]);
    let stats = Stats {
        rhs_evaluations: 1,
        ..Stats::default()
    };
    let h = initial_step(y, &k[0], tol, t1 - t0);
    (k, vec![0.0; n], stats, h)
}

/// The step an adaptive method tries from `t`: `h`, shortened to land on `t1`.
///
/// # Errors
/// [`IntegrateError::TooManySteps`] once `stats` has used up `max_steps` (accepted plus
/// rejected), [`IntegrateError::StepSizeUnderflow`] when a step that does not reach `t1` is
/// below rounding level at `t` (a last step shortened to land on `t1` may be shorter: the
/// interval left, not the solution, makes it so).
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
    if t + h > t1 {
        return Ok(t1 - t);
    }
    if t + h < t1 && below_rounding(h, t) {
        return Err(IntegrateError::StepSizeUnderflow { t });
    }
    Ok(h)
}

/// Whether a step `h` from `t` is below rounding level: h ≤ 1e-14 · max(|t|, 1).
pub(crate) fn below_rounding(h: f64, t: f64) -> bool {
    h <= 1e-14 * t.abs().max(1.0)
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

/// A first step from the size of y and f (Hairer–Wanner's simple estimate).
fn initial_step(y: &[f64], f: &[f64], tol: &Tolerances, span: f64) -> f64 {
    let scale = |v: f64| tol.atol + tol.rtol * v.abs();
    let d0 = rms(y.iter().map(|&v| v / scale(v)));
    let d1 = rms(y.iter().zip(f).map(|(&v, &fv)| fv / scale(v)));
    let h = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h.min(span)
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for v in values {
        s += v * v;
        n += 1;
    }
    (s / n.max(1) as f64).sqrt()
}
