//! The large-n method: projected quasi-Newton (L-BFGS) ascent on f(p) = λ_min(Q(p)) over
//! the box ε ≤ p_i ≤ 1, in the variables π_i = ln p_i (the p_i spread over orders of
//! magnitude; the log scaling cut the iterations 3–4 times at n = 300), with Noda's
//! iteration as the eigen-oracle, warm-started from the previous eigenvector. Each
//! iteration costs one oracle call per line-search trial (usually one): O(nnz) per inner
//! solve, O(n) memory per L-BFGS pair.
//!
//! # Why f is smooth here
//! For p > 0, Q(p) = P(L+B) + (L+B)ᵀP is a symmetric Z-matrix (Q_ik = p_i m_ik + p_k m_ki
//! ≤ 0 off the diagonal), irreducible when the undirected follower graph is connected. By
//! Perron–Frobenius applied to sI − Q, λ_min(Q) is then simple with a positive eigenvector
//! v, so f is differentiable (indeed analytic) in the open orthant, with gradient
//! g_i = ⟨A_i, v vᵀ⟩ = 2 v_i ((L+B)v)_i (‖v‖ = 1). The bench family, rings and random
//! sparse digraphs are connected; on a disconnected graph f is the minimum of the
//! components' (smooth) values and the ascent still rises, more slowly at ties.
//!
//! # Certificate
//! Value: the lower end of Noda's enclosure of λ_min(Q(p)) ([`spectra::perron_noda`], by
//! Collatz–Wielandt with rounding accounted for), so the value never overstates what the
//! reported P achieves.
//!
//! Bound: for any nonzero x, W = x xᵀ/‖x‖² is PSD with trace one, so (the eigopt module's
//! docs) f* ≤ U(x) = Σ_i max(g_i, ε g_i), g_i = 2 x_i((L+B)x)_i/‖x‖²: this holds
//! for every x, however inaccurate as an eigenvector. With x = v(p), Σ_i p_i g_i = vᵀQv =
//! f(p) (to Noda's accuracy), so U(v) − f(p) = Σ_{g_i>0} (1 − p_i) g_i + Σ_{g_i<0} (p_i − ε)|g_i|
//! is the projected-gradient (Frank–Wolfe) gap, which vanishes exactly at the KKT points of
//! the concave f on the box: the bound closes on f* as p approaches p*. The smallest U
//! over all iterates is reported.

use crate::error::ComputeError;
use crate::matrices::{dot, GraphMatrices};
use crate::spectra::{self, Perron};

use super::certificate::box_max;
use super::settings::{Progress, Settings, Stop};

/// Pairs (s, y) kept by L-BFGS.
const MEMORY: usize = 10;

/// Armijo constant of the projected line search: accept p(α) if
/// f(p(α)) ≥ f(p) + c·gᵀ(p(α) − p).
const ARMIJO: f64 = 1e-4;

/// Backtracking factor and the number of trials before the search gives up.
const BACKTRACK: f64 = 0.25;
const TRIALS: usize = 12;

/// The first step moves the coordinate with the largest |g_i| by this much.
const FIRST_STEP: f64 = 0.1;

/// A rise of the Rayleigh quotient below this fraction of it is at rounding level: the
/// ascent stops.
const STALL: f64 = 1e-13;

/// The iterate, its value and the oracle's data there.
struct Point {
    p: Vec<f64>,
    /// Lower end of Noda's enclosure of λ_min(Q(p)) (the certified value).
    value: f64,
    /// The Rayleigh quotient vᵀQv, the upper end: accurate to the square of v's error, so
    /// the line search compares these (the enclosure's width, 1e-8 relative, would hide
    /// the rises of the last iterations).
    rayleigh: f64,
    /// The unit positive approximate eigenvector.
    v: Vec<f64>,
    /// g_i = 2 v_i ((L+B)v)_i.
    g: Vec<f64>,
}

/// What the ascent found.
pub(super) struct Found {
    pub p: Vec<f64>,
    pub value: f64,
    pub bound: f64,
    pub iterations: usize,
    pub stop: Stop,
}

/// Noda's enclosure at p from `start`, and the gradient there.
fn evaluate(m: &GraphMatrices, p: Vec<f64>, start: &[f64]) -> Result<Point, ComputeError> {
    let Perron { enclosure, vector } = spectra::perron_noda(&m.q(&p), start)?;
    let av = m.apply(&vector, false);
    let g = vector.iter().zip(&av).map(|(v, a)| 2.0 * v * a).collect();
    Ok(Point {
        p,
        value: enclosure.lower,
        rayleigh: enclosure.upper,
        v: vector,
        g,
    })
}

/// The rank-one bound U(v) of the module docs.
fn bound_at(point: &Point, epsilon: f64) -> f64 {
    box_max(&point.g, epsilon) / dot(&point.v, &point.v)
}

/// Whether coordinate i is held at a bound (it sits there and the gradient pushes out).
fn held(p: f64, g: f64, epsilon: f64) -> bool {
    (p <= epsilon && g < 0.0) || (p >= 1.0 && g > 0.0)
}

/// The L-BFGS direction for the ascent on the free coordinates (two-loop recursion on
/// −f, whose gradient is −g; held coordinates are zeroed in every vector).
fn direction(point: &Point, memory: &[(Vec<f64>, Vec<f64>)], epsilon: f64) -> Vec<f64> {
    let free: Vec<bool> = point
        .p
        .iter()
        .zip(&point.g)
        .map(|(&p, &g)| !held(p, g, epsilon))
        .collect();
    let mask = |x: &[f64]| -> Vec<f64> {
        x.iter()
            .zip(&free)
            .map(|(&x, &f)| if f { x } else { 0.0 })
            .collect()
    };
    let mut q = mask(&log_gradient(point));
    let pairs: Vec<(Vec<f64>, Vec<f64>, f64)> = memory
        .iter()
        .filter_map(|(s, y)| {
            let (s, y) = (mask(s), mask(y));
            let sy = dot(&s, &y);
            (sy > 1e-12 * dot(&s, &s).sqrt() * dot(&y, &y).sqrt()).then(|| (s, y, 1.0 / sy))
        })
        .collect();
    let mut alphas = Vec::with_capacity(pairs.len());
    for (s, y, rho) in pairs.iter().rev() {
        let a = rho * dot(s, &q);
        q.iter_mut().zip(y).for_each(|(qi, yi)| *qi -= a * yi);
        alphas.push(a);
    }
    let gamma = match pairs.last() {
        Some((_, y, rho)) => 1.0 / (rho * dot(y, y)),
        None => {
            let top = log_gradient(point)
                .iter()
                .fold(0.0_f64, |x, g| x.max(g.abs()));
            FIRST_STEP / top.max(f64::MIN_POSITIVE)
        }
    };
    q.iter_mut().for_each(|x| *x *= gamma);
    for ((s, y, rho), a) in pairs.iter().zip(alphas.into_iter().rev()) {
        let b = rho * dot(y, &q);
        q.iter_mut().zip(s).for_each(|(qi, si)| *qi += (a - b) * si);
    }
    mask(&q)
}

/// ∂f/∂(ln p_i) = p_i g_i: the ascent runs in π = ln p, where the p_i, spread over
/// orders of magnitude, are equally well scaled.
fn log_gradient(point: &Point) -> Vec<f64> {
    point.p.iter().zip(&point.g).map(|(p, g)| p * g).collect()
}

/// p·exp(α d) projected onto the box.
fn projected(p: &[f64], d: &[f64], alpha: f64, epsilon: f64) -> Vec<f64> {
    p.iter()
        .zip(d)
        .map(|(p, d)| (p * (alpha * d).exp()).clamp(epsilon, 1.0))
        .collect()
}

/// The largest p_i scaled to 1 (f(cp) = c f(p), g(cp) = g(p): a free rise).
fn rescaled(mut point: Point) -> Point {
    let top = point.p.iter().copied().fold(0.0, f64::max);
    point.p.iter_mut().for_each(|x| *x /= top);
    point.value /= top;
    point.rayleigh /= top;
    point
}

/// The projected line search along d from `point`: the first α = 1, ¼, … with an
/// Armijo rise, or `None` after [`TRIALS`] trials.
fn line_search(
    m: &GraphMatrices,
    point: &Point,
    d: &[f64],
    epsilon: f64,
) -> Result<Option<Point>, ComputeError> {
    let mut alpha = 1.0;
    for _ in 0..TRIALS {
        let p = projected(&point.p, d, alpha, epsilon);
        let rise: f64 = point
            .g
            .iter()
            .zip(p.iter().zip(&point.p))
            .map(|(g, (a, b))| g * (a - b))
            .sum();
        let trial = evaluate(m, p, &point.v)?;
        if trial.rayleigh >= point.rayleigh + ARMIJO * rise && trial.rayleigh > point.rayleigh {
            return Ok(Some(rescaled(trial)));
        }
        alpha *= BACKTRACK;
    }
    Ok(None)
}

/// The ascent from `start` (in the box, max = 1) with floor `epsilon`, and the start's
/// value.
///
/// # Errors
/// [`ComputeError::NoConvergence`] if Noda's iteration fails at the start (a failure at a
/// later trial point ends the search with [`Stop::Accuracy`] and the best point so far).
pub(super) fn solve(
    m: &GraphMatrices,
    start: &[f64],
    epsilon: f64,
    settings: Settings,
    progress: &mut dyn FnMut(&Progress),
) -> Result<(Found, f64), ComputeError> {
    let clock = std::time::Instant::now();
    let mut point = evaluate(m, start.to_vec(), &vec![1.0; m.len()])?;
    let start_value = point.value;
    // The iterates rise in the Rayleigh quotient; the certified value (Noda's lower end)
    // of the best of them is reported.
    let mut best = (point.p.clone(), point.value);
    let mut state = Progress {
        iteration: 0,
        value: point.value,
        bound: bound_at(&point, epsilon),
    };
    let mut memory: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    let mut stop = Stop::IterationLimit;
    while state.iteration < settings.max_iterations {
        if state.gap() <= settings.gap_tolerance {
            stop = Stop::Gap;
            break;
        }
        let spent = clock.elapsed().as_secs_f64();
        if state.iteration > 0
            && spent * (1.0 + 1.0 / state.iteration as f64) > settings.max_seconds
        {
            stop = Stop::TimeLimit;
            break;
        }
        let mut d = direction(&point, &memory, epsilon);
        if dot(&d, &log_gradient(&point)) <= 0.0 {
            memory.clear();
            d = direction(&point, &memory, epsilon);
        }
        let next = match line_search(m, &point, &d, epsilon) {
            Ok(Some(next)) => Some(next),
            Ok(None) if !memory.is_empty() => {
                memory.clear();
                let d = direction(&point, &memory, epsilon);
                line_search(m, &point, &d, epsilon).ok().flatten()
            }
            _ => None,
        };
        let Some(next) = next else {
            stop = Stop::Accuracy;
            break;
        };
        let rise = next.rayleigh - point.rayleigh;
        let s: Vec<f64> = next
            .p
            .iter()
            .zip(&point.p)
            .map(|(a, b)| (a / b).ln())
            .collect();
        let (old, new) = (log_gradient(&point), log_gradient(&next));
        let y: Vec<f64> = old.iter().zip(&new).map(|(a, b)| a - b).collect();
        if memory.len() == MEMORY {
            memory.remove(0);
        }
        memory.push((s, y));
        point = next;
        state.iteration += 1;
        if point.value > best.1 {
            best = (point.p.clone(), point.value);
        }
        state.value = best.1;
        state.bound = state.bound.min(bound_at(&point, epsilon));
        progress(&state);
        if rise <= STALL * point.rayleigh.abs() {
            stop = Stop::Accuracy;
            break;
        }
    }
    let found = Found {
        p: best.0,
        value: best.1,
        bound: state.bound,
        iterations: state.iteration,
        stop,
    };
    Ok((found, start_value))
}
