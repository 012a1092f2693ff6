//! What the explicit Runge–Kutta methods share: the one driver loop of the embedded pairs
//! ([`integrate_until`]: error control, step-size control, the hooks, the step budget) over a
//! pair given as data ([`Pair`]: its tableau, error norm and step-size controller), and the step
//! arithmetic (the start, the next step size, the stage combination).

use super::ode::{IntegrateError, OdeSystem, Reached, Stats, Tolerances};

/// An explicit embedded Runge–Kutta pair with `K` stages, as data.
pub(crate) struct Pair<const K: usize> {
    /// Nodes cᵢ of the stages.
    pub c: [f64; K],
    /// Stage coefficients aᵢⱼ (row i = stage i, j < i; row 0 unused).
    pub a: [[f64; K]; K],
    /// How a step's solution is formed.
    pub solution: Solution<K>,
    /// The scaled norm of the embedded error estimate of a step of size h from y to ŷ with
    /// stages k (a step is accepted when it is ≤ 1).
    pub error_norm: ErrorNorm<K>,
    /// How the step size follows the error norm.
    pub control: Control,
}

/// An embedded pair's error norm: (y, ŷ, stages, h, tolerances) ↦ ‖e‖.
pub(crate) type ErrorNorm<const K: usize> =
    fn(&[f64], &[f64], &[Vec<f64>; K], f64, &Tolerances) -> f64;

/// How an embedded pair forms its solution ŷ.
pub(crate) enum Solution<const K: usize> {
    /// First same as last: the last stage's row holds the weights, so ŷ is its argument and
    /// its value f(t + h, ŷ) is the next step's first stage.
    LastStage,
    /// ŷ = y + h Σ bⱼkⱼ with these weights; f(t + h, ŷ) is evaluated after acceptance.
    Weights([f64; K]),
}

/// The step-size controller h ← h·clamp(0.9‖e‖^{−1/`order`}, `shrink`, `grow`) (`grow` when
/// ‖e‖ = 0), after every attempt.
pub(crate) struct Control {
    /// The exponent's order (that of the error estimate plus one).
    pub order: f64,
    /// The smallest factor.
    pub shrink: f64,
    /// The largest factor.
    pub grow: f64,
    /// Whether the step may not grow right after a rejection.
    pub hold_after_reject: bool,
}

impl Control {
    fn factor(&self, err: f64) -> f64 {
        if err == 0.0 {
            self.grow
        } else {
            (0.9 * err.powf(-1.0 / self.order)).clamp(self.shrink, self.grow)
        }
    }
}

/// Integrates `sys` from `t0` to `t1` with `pair` and error control, calling
/// `after_step(sys, t, y)` after every accepted step (the last one lands on t1).
///
/// # Errors
/// [`IntegrateError::Stopped`] from the callback, [`IntegrateError::StepSizeUnderflow`],
/// [`IntegrateError::TooManySteps`].
pub(crate) fn integrate<S: OdeSystem, E, const K: usize>(
    pair: &Pair<K>,
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    match integrate_until(pair, sys, y, t0, t1, tol, after_step, |_, _, _| false)? {
        (_, Reached::Underflow(t)) => Err(IntegrateError::StepSizeUnderflow { t }),
        (stats, _) => Ok(stats),
    }
}

/// As [`integrate`], but stops early after the first accepted step at which
/// `stop(sys, t, y)` (asked after `after_step`) is true, or where the step falls below
/// rounding level; returns the counts and where it ended, with y the state there.
///
/// # Errors
/// As [`integrate`], except a step size underflow ([`Reached::Underflow`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_until<S: OdeSystem, E, const K: usize>(
    pair: &Pair<K>,
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    mut after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
    mut stop: impl FnMut(&mut S, f64, &[f64]) -> bool,
) -> Result<(Stats, Reached), IntegrateError<E>> {
    let (mut k, mut ynew, mut stats, mut h) = start::<_, K>(sys, y, t0, t1, tol);
    let mut t = t0;
    let mut just_rejected = false;
    while t < t1 {
        h = match next_step(t, h, t1, &stats, tol.max_steps) {
            Err(IntegrateError::StepSizeUnderflow { t }) => {
                return Ok((stats, Reached::Underflow(t)));
            }
            step => step?,
        };
        stats.rhs_evaluations += attempt(pair, sys, t, y, h, &mut k, &mut ynew);
        let err = (pair.error_norm)(y, &ynew, &k, h, tol);
        let mut factor = pair.control.factor(err);
        if err <= 1.0 {
            t += h;
            y.copy_from_slice(&ynew);
            stats.rhs_evaluations += first_stage(pair, sys, t, y, &mut k);
            stats.steps += 1;
            if just_rejected && pair.control.hold_after_reject {
                factor = factor.min(1.0);
            }
            just_rejected = false;
            after_step(sys, t, y).map_err(IntegrateError::Stopped)?;
            if stop(sys, t, y) {
                return Ok((stats, Reached::Stopped(t)));
            }
        } else {
            stats.rejected += 1;
            just_rejected = true;
        }
        h *= factor;
    }
    Ok((stats, Reached::End))
}

/// One step of size h from (t, y) with k[0] = f(t, y) given: fills the stages k[1..K] and
/// writes the solution into `ynew`; returns the right-hand-side evaluations (K − 1).
pub(crate) fn attempt<S: OdeSystem, const K: usize>(
    pair: &Pair<K>,
    sys: &mut S,
    t: f64,
    y: &[f64],
    h: f64,
    k: &mut [Vec<f64>; K],
    ynew: &mut [f64],
) -> usize {
    for s in 1..K {
        combine(ynew, y, h, &pair.a[s][..s], k);
        sys.rhs(t + pair.c[s] * h, ynew, &mut k[s]);
    }
    if let Solution::Weights(b) = &pair.solution {
        combine(ynew, y, h, b, k);
    }
    K - 1
}

/// After an accepted step to (t, y): k[0] = f(t, y), the next step's first stage (the last
/// stage's value for a first-same-as-last pair, else one evaluation); returns the evaluations.
fn first_stage<S: OdeSystem, const K: usize>(
    pair: &Pair<K>,
    sys: &mut S,
    t: f64,
    y: &[f64],
    k: &mut [Vec<f64>; K],
) -> usize {
    match pair.solution {
        Solution::LastStage => {
            k.swap(0, K - 1);
            0
        }
        Solution::Weights(_) => {
            sys.rhs(t, y, &mut k[0]);
            1
        }
    }
}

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
