//! The best positive diagonal P at scale, by three methods: a certified primal–dual dense
//! interior-point method (`ipm`, n ≤ [`IPM_LIMIT`] = 500 followers, every iterate certified),
//! the projected L-BFGS ascent with Noda's eigen-oracle
//! (`ascent`, above; its certificate and why f is smooth there are in its docs) and a
//! proximal spectral bundle method (C. Helmberg and F. Rendl, "A spectral bundle method
//! for semidefinite programming", SIAM J. Optim. 10 (2000) 673–696; kept as a
//! cross-check: at n = 10,000 it ended at relative gap 8.9 after 120 s) for
//!
//! f* = max { f(p) = λ_min(Q(p)) : ε ≤ p_i ≤ 1 },  Q(p) = P(L+B) + (L+B)ᵀP = Σ_i p_i A_i,
//!
//! A_i = e_i a_iᵀ + a_i e_iᵀ with a_i row i of L+B. f is concave; for a unit eigenvector v of
//! λ_min, g_i = ⟨A_i, v vᵀ⟩ = 2 v_i ((L+B)v)_i is a supergradient. As for the SDP (the
//! crate docs, "Which P the proof needs"), the bound depends on P only through
//! λ_min(Q)/λ̄_P, and the box
//! normalises λ̄_P ≤ 1, so f* is the best ratio among P with p_min/p_max ≥ ε.
//!
//! # Certificate
//! λ_min(X) = min { ⟨X, W⟩ : W ⪰ 0, tr W = 1 }, so for any such W,
//! f* ≤ max_p ⟨Q(p), W⟩ = Σ_i max(g_i(W), ε g_i(W)) with g_i(W) = ⟨A_i, W⟩ (the box is
//! separable). Every subproblem's dual gives a W = V Z Vᵀ + α W̄ (trace one, PSD by
//! construction), whatever the accuracy of the eigenvectors in V; the smallest such bound and
//! the best f(p) seen make the reported gap.
//!
//! Rounding: the bound sums n terms g_i = 2 w_i((L+B)w)_i of size up to ‖Q‖/n that cancel
//! down to about λ_min, so its floating-point error is about n·u·‖Q‖ (u = 2⁻⁵³), and
//! the reported gap is ≥ −n·u·‖Q‖/value rather than ≥ 0. This is the negative gap seen on
//! complete digraphs: at n = 1,000, λ_min = 2.0e-3 against ‖Q‖ ≈ 4,000, the eigenvector
//! bound came out 2.2e-9 (relative) below the value, within n·u·‖Q‖/value ≈ 2e-7.
//!
//! # Warm start
//! P = diag(y_i/h_i), y = (L+B)⁻ᵀ1, makes Q ≻ 0 on every graph (crate docs), so every
//! iterate is at least as good and an early stop still has a positive value and a bound.

mod ascent;
mod boundary;
mod certificate;
mod ipm;
mod operator;
mod oracle;
mod settings;
mod subproblem;

use faer::Side;
use serde::Serialize;

use crate::error::ComputeError;
use crate::matrices::{axpy, dot, normalised, GraphMatrices};
use certificate::{box_max, Certificate};
use oracle::Eigenpairs;
use subproblem::{Model, Step};

pub use ipm::IPM_LIMIT;
pub use oracle::DENSE_EIGEN_LIMIT;
pub use settings::{Progress, Settings, Stop};

/// Eigenvectors taken from each trial point into the bundle.
const NEW_VECTORS: usize = 4;

/// Bundle vectors kept from one model to the next (the dominant part of the dual Z).
const KEPT_VECTORS: usize = 8;

/// A dual eigenvalue of Z below this fraction of the largest is aggregated, not kept.
const KEEP_FRACTION: f64 = 1e-3;

/// Serious-step test: the step is taken if f rises by at least this fraction of the rise the
/// model predicted (the usual Armijo-like constant of bundle methods).
const SERIOUS: f64 = 0.1;

/// A predicted rise below this fraction of the value is within clarabel's accuracy
/// (its default tolerances are 10⁻⁸ on O(1) data).
const STALL: f64 = 1e-10;

/// The first trial step changes p by about this much (in the largest coordinate).
const FIRST_STEP: f64 = 0.2;

/// Which method solved it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The dense primal–dual interior-point method (n ≤ [`IPM_LIMIT`]).
    InteriorPoint,
    /// The spectral bundle method (kept as a cross-check; [`Method::Ascent`] replaces it
    /// above [`IPM_LIMIT`]).
    Bundle,
    /// Projected L-BFGS ascent with Noda's eigen-oracle (n above [`IPM_LIMIT`]).
    Ascent,
}

impl Method {
    /// The method [`optimal_p`] uses for n followers: interior point up to [`IPM_LIMIT`],
    /// the ascent above.
    pub fn for_size(n: usize) -> Method {
        match n <= IPM_LIMIT {
            true => Method::InteriorPoint,
            false => Method::Ascent,
        }
    }
}

/// What the optimiser found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EigOptSolve {
    /// The best diagonal of P found, scaled to max p_i = 1.
    pub p: Vec<f64>,
    /// λ_min(Q(p)) by the eigen-oracle (the primal value).
    pub value: f64,
    /// An upper bound on f* from a dual W (see the module docs).
    pub bound: f64,
    /// (bound − value)/value.
    pub gap: f64,
    /// Why it stopped.
    pub stop: Stop,
    /// Which method.
    pub method: Method,
    /// Iterations (bundle subproblems or interior-point steps).
    pub iterations: usize,
    /// Iterations that moved the point: the bundle method's serious steps, every step of
    /// the ascent, 0 for the interior-point method.
    pub serious_steps: usize,
    /// The floor ε on p_i.
    pub epsilon: f64,
    /// λ_min(Q) of the warm start P = diag(y_i/h_i), scaled to max p_i = 1.
    pub warm_start_value: f64,
    /// `dense` or `lanczos`.
    pub eigen_solver: &'static str,
    /// Whether every Lanczos call met its residual tolerance (always true for dense).
    pub eigen_converged: bool,
    /// Wall time in seconds.
    pub solve_time_s: f64,
}

/// The floor ε = min(10⁻⁴, ½ h_min/h_max, ½ w_min/w_max): small enough that Lemma 2's P and
/// the warm start `w` are feasible, so the optimum is never worse than either.
pub fn floor(h: &[f64], warm: &[f64]) -> f64 {
    const EPSILON_MAX: f64 = 1e-4;
    EPSILON_MAX.min(0.5 * spread(h)).min(0.5 * spread(warm))
}

/// min/max of positive numbers.
fn spread(x: &[f64]) -> f64 {
    let (lo, hi) = x.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    });
    lo / hi
}

/// The bundle: orthonormal vectors and their images under L+B.
struct Bundle {
    v: Vec<Vec<f64>>,
    av: Vec<Vec<f64>>,
}

impl Bundle {
    /// Orthonormalises `vectors` (two Gram–Schmidt passes; nearly dependent ones dropped).
    fn new(m: &GraphMatrices, vectors: Vec<Vec<f64>>) -> Self {
        let mut v: Vec<Vec<f64>> = Vec::with_capacity(vectors.len());
        for mut x in vectors {
            let before = dot(&x, &x).sqrt();
            for _ in 0..2 {
                for q in &v {
                    axpy(-dot(&x, q), q, &mut x);
                }
            }
            if dot(&x, &x).sqrt() > 1e-8 * before {
                v.push(normalised(x));
            }
        }
        let av = v.iter().map(|x| m.apply(x, false)).collect();
        Bundle { v, av }
    }

    fn model<'a>(&'a self, aggregate: Option<&'a [f64]>) -> Model<'a> {
        Model {
            v: &self.v,
            av: &self.av,
            aggregate,
        }
    }
}

/// g(w wᵀ)_i = 2 w_i ((L+B)w)_i added to `g` with weight `s`.
fn add_rank_one(g: &mut [f64], s: f64, w: &[f64], aw: &[f64]) {
    for ((gi, wi), awi) in g.iter_mut().zip(w).zip(aw) {
        *gi += 2.0 * s * wi * awi;
    }
}

/// The subproblem's dual split into the part kept in the bundle and the rest.
struct Split {
    /// Columns V z_j of the dominant dual eigenvectors.
    kept: Vec<Vec<f64>>,
    /// The upper bound from the whole W.
    bound: f64,
    /// g(W_rest)/tr W_rest, the new aggregate, if the rest has weight.
    aggregate: Option<Vec<f64>>,
}

/// Splits W = V Z Vᵀ + α W̄ by the eigendecomposition of Z (negative eigenvalues, rounding
/// of the interior-point dual, are set to zero, so W is PSD exactly as used).
fn split(
    bundle: &Bundle,
    step: &Step,
    aggregate: Option<&[f64]>,
    epsilon: f64,
) -> Result<Split, ComputeError> {
    let n = bundle.v[0].len();
    let evd = step
        .z
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| ComputeError::NoConvergence {
            what: "eigendecomposition of the bundle dual",
            detail: format!("{e:?}"),
        })?;
    let (s, z) = (evd.S().column_vector(), evd.U());
    let k = bundle.v.len();
    let sigma_max = (0..k).fold(0.0_f64, |x, j| x.max(s[j]));
    let (mut g_all, mut g_rest) = (vec![0.0; n], vec![0.0; n]);
    let (mut trace_all, mut trace_rest) = (0.0, 0.0);
    if let Some(a) = aggregate {
        let alpha = step.alpha.max(0.0);
        axpy(alpha, a, &mut g_all);
        axpy(alpha, a, &mut g_rest);
        trace_all += alpha;
        trace_rest += alpha;
    }
    let mut kept = Vec::new();
    // faer orders eigenvalues ascending: the dominant ones are last.
    for j in (0..k).rev() {
        let sj = s[j].max(0.0);
        let (mut w, mut aw) = (vec![0.0; n], vec![0.0; n]);
        for a in 0..k {
            axpy(z[(a, j)], &bundle.v[a], &mut w);
            axpy(z[(a, j)], &bundle.av[a], &mut aw);
        }
        let weight = sj * dot(&w, &w);
        add_rank_one(&mut g_all, sj, &w, &aw);
        trace_all += weight;
        if kept.len() < KEPT_VECTORS && sj > KEEP_FRACTION * sigma_max {
            kept.push(w);
        } else {
            add_rank_one(&mut g_rest, sj, &w, &aw);
            trace_rest += weight;
        }
    }
    let bound = box_max(&g_all, epsilon) / trace_all;
    let aggregate = (trace_rest > 1e-12 * trace_all)
        .then(|| g_rest.iter().map(|g| g / trace_rest).collect())
        .or_else(|| aggregate.map(<[f64]>::to_vec));
    Ok(Split {
        kept,
        bound,
        aggregate,
    })
}

/// The bound U(W) of the dual W of `step` (see [`split`]).
fn split_bound(
    bundle: &Bundle,
    step: &Step,
    aggregate: Option<&[f64]>,
    epsilon: f64,
) -> Result<f64, ComputeError> {
    Ok(split(bundle, step, aggregate, epsilon)?.bound)
}

/// A start vector for Lanczos: the given one plus a small Weyl-sequence perturbation (so the
/// Krylov space is never trapped in an invariant subspace of an exact eigenvector).
fn start_from(v: &[f64]) -> Vec<f64> {
    let golden = 0.618_033_988_749_894_9;
    let scale = 1e-2 / (v.len() as f64).sqrt();
    v.iter()
        .enumerate()
        .map(|(i, x)| x + scale * (((i + 1) as f64 * golden).fract() - 0.5))
        .collect()
}

/// The best diagonal P from the warm start `warm` (positive; P = diag(y_i/h_i) in
/// the gains analysis), with floor [`floor`]`(h, warm)`: by the interior-point method
/// for n ≤ [`IPM_LIMIT`] (dense O(n²) memory, O(n³) per iteration), else by the
/// ascent (O(n) memory per L-BFGS pair). `progress` is called after every iteration.
///
/// # Errors
/// [`ComputeError::NoConvergence`] if an eigensolver fails (a failing subproblem or step
/// ends the search with [`Stop::Accuracy`] and the best certified point so far, the warm
/// start at worst).
pub fn optimal_p(
    m: &GraphMatrices,
    h: &[f64],
    warm: &[f64],
    settings: Settings,
    progress: impl FnMut(&Progress),
) -> Result<EigOptSolve, ComputeError> {
    optimal_p_by(Method::for_size(m.len()), m, h, warm, settings, progress)
}

/// [`optimal_p`] by the given method, whatever n (to cross-check the two).
///
/// # Errors
/// As [`optimal_p`].
pub fn optimal_p_by(
    method: Method,
    m: &GraphMatrices,
    h: &[f64],
    warm: &[f64],
    settings: Settings,
    mut progress: impl FnMut(&Progress),
) -> Result<EigOptSolve, ComputeError> {
    let start = Start::new(m, h, warm, settings);
    match method {
        Method::InteriorPoint => interior_point(start, &mut progress),
        Method::Bundle => bundle(start, progress),
        Method::Ascent => by_ascent(start, &mut progress),
    }
}

/// What every method starts from.
struct Start<'a> {
    /// The graph's matrices.
    m: &'a GraphMatrices,
    /// The lower bound ε of the p_i ([`floor`]).
    epsilon: f64,
    /// The warm start scaled to λ̄_P = 1.
    p: Vec<f64>,
    /// The stopping rules.
    settings: Settings,
    /// When the solve began (its `solve_time_s` and time budget count from here).
    clock: std::time::Instant,
}

impl<'a> Start<'a> {
    fn new(m: &'a GraphMatrices, h: &[f64], warm: &[f64], settings: Settings) -> Self {
        let clock = std::time::Instant::now();
        let top = warm.iter().copied().fold(0.0, f64::max);
        Start {
            m,
            epsilon: floor(h, warm),
            p: warm.iter().map(|w| w / top).collect(),
            settings,
            clock,
        }
    }
}

/// [`optimal_p`] by [`ascent`]: the value is the lower end of Noda's enclosure at the
/// returned p, the bound the best rank-one certificate of the iterates.
fn by_ascent(
    from: Start<'_>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<EigOptSolve, ComputeError> {
    let (epsilon, clock) = (from.epsilon, from.clock);
    let (found, warm_start_value) =
        ascent::solve(from.m, &from.p, epsilon, from.settings, progress)?;
    let bound = final_bound(from.m, &found.p, epsilon).map_or(found.bound, |b| b.min(found.bound));
    let gap = (bound - found.value) / found.value;
    let stop = match gap <= from.settings.gap_tolerance {
        true => Stop::Gap,
        false => found.stop,
    };
    Ok(EigOptSolve {
        gap,
        p: found.p,
        value: found.value,
        bound,
        stop,
        method: Method::Ascent,
        iterations: found.iterations,
        serious_steps: found.iterations,
        epsilon,
        warm_start_value,
        eigen_solver: "noda",
        eigen_converged: true,
        solve_time_s: clock.elapsed().as_secs_f64(),
    })
}

/// The bound of [`subspace_certificate`] on the [`KEPT_VECTORS`] smallest eigenvectors of
/// Q(p) at the ascent's final p, for n ≤ [`DENSE_EIGEN_LIMIT`] (one dense eigen-solve after
/// the search, ≈ 0.4 s of CPU at n = 1,000); `None` above, where the Lanczos solve for eight
/// clustered eigenvalues took ≈ 8 s of CPU at n = 10,000, beyond any small time budget. The
/// rank-one bounds of the iterates close only linearly in the distance to p*; a W mixing the
/// lowest eigenvectors does better: at n = 1,000 (`examples/optimal_p`,
/// reports/bench/results.md) it took the random digraph's gap from 1.22e-4 to 9.3e-5 and the
/// bench graph's from 9.8e-5 to 4.3e-5. The bound holds for any vectors, however inaccurate;
/// if the eigen-solve fails, the iterates' bound stands.
fn final_bound(m: &GraphMatrices, p: &[f64], epsilon: f64) -> Option<f64> {
    if m.len() > DENSE_EIGEN_LIMIT {
        return None;
    }
    let pairs = oracle::smallest(m, p, KEPT_VECTORS, p).ok()?;
    subspace_certificate(m, p, pairs.vectors, epsilon)
        .ok()
        .map(|c| c.bound)
}

/// [`optimal_p`] by [`ipm`], every iterate certified by [`subspace_certificate`]; the value
/// is λ_min(Q(p)) of the returned p by a dense eigensolver (the warm start's if the search
/// found nothing better).
fn interior_point(
    from: Start<'_>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<EigOptSolve, ComputeError> {
    let (m, epsilon, clock, start) = (from.m, from.epsilon, from.clock, from.p);
    let warm_start_value = dense_lambda_min(m, &start)?;
    let mut certify = |p: &[f64], vectors| subspace_certificate(m, p, vectors, epsilon);
    let found = ipm::solve(
        m,
        &start,
        warm_start_value,
        epsilon,
        from.settings,
        &mut certify,
        progress,
    )?;
    let value = dense_lambda_min(m, &found.p)?;
    let (p, value) = match value >= warm_start_value {
        true => (found.p, value),
        false => (start, warm_start_value),
    };
    Ok(EigOptSolve {
        p,
        value,
        bound: found.bound,
        gap: (found.bound - value) / value,
        stop: found.stop,
        method: Method::InteriorPoint,
        iterations: found.iterations,
        serious_steps: 0,
        epsilon,
        warm_start_value,
        eigen_solver: "dense",
        eigen_converged: true,
        solve_time_s: clock.elapsed().as_secs_f64(),
    })
}

/// The value (smallest Rayleigh quotient) and the bound U(W) of the best W = V Z Vᵀ on the
/// span V of `vectors`, eigenvectors of the smallest eigenvalues of Q(p) (the bundle
/// subproblem without its proximal term, and W = v₁v₁ᵀ). At the optimum Y* lives in the
/// eigenspace of λ_min (S*Y* = 0), so near it this bound is accurate to the eigenvectors'
/// accuracy, whereas the interior-point Y's bound is limited by the method's absolute
/// accuracy (see [`ipm`]).
fn subspace_certificate(
    m: &GraphMatrices,
    p: &[f64],
    vectors: Vec<Vec<f64>>,
    epsilon: f64,
) -> Result<Certificate, ComputeError> {
    let bundle = Bundle::new(m, vectors);
    let value = bundle
        .v
        .iter()
        .zip(&bundle.av)
        .map(|(v, av)| 2.0 * (0..p.len()).map(|i| p[i] * v[i] * av[i]).sum::<f64>())
        .fold(f64::INFINITY, f64::min);
    let rank_one = rank_one_bound(&bundle, epsilon);
    let bound = match subproblem::solve(&bundle.model(None), p, 0.0, epsilon) {
        Ok(top) => rank_one.min(split_bound(&bundle, &top, None, epsilon)?),
        Err(_) => rank_one,
    };
    Ok(Certificate { value, bound })
}

/// λ_min(Q(p)) by a dense symmetric eigensolver (eigenvalues only).
fn dense_lambda_min(m: &GraphMatrices, p: &[f64]) -> Result<f64, ComputeError> {
    operator::slack_dense(m, p, 0.0)
        .self_adjoint_eigenvalues(Side::Lower)
        .map(|s| s[0])
        .map_err(|e| ComputeError::NoConvergence {
            what: "dense eigenvalues of Q",
            detail: format!("{e:?}"),
        })
}

/// [`optimal_p`] by the proximal spectral bundle method.
fn bundle(
    from: Start<'_>,
    mut progress: impl FnMut(&Progress),
) -> Result<EigOptSolve, ComputeError> {
    let (m, epsilon, settings, clock) = (from.m, from.epsilon, from.settings, from.clock);
    let mut centre = from.p;
    let ones = vec![1.0; m.len()];
    let first = oracle::smallest(m, &centre, NEW_VECTORS, &start_from(&ones))?;
    let mut eigen_converged = first.converged;
    let mut value = first.values[0];
    let warm_start_value = value;
    let mut lead = first.vectors[0].clone();
    let mut bundle = Bundle::new(m, first.vectors);
    let mut u = initial_weight(&bundle);
    let mut aggregate: Option<Vec<f64>> = None;
    let mut state = Progress {
        iteration: 0,
        value,
        bound: rank_one_bound(&bundle, epsilon),
    };
    let mut serious_steps = 0;
    let mut stop = Stop::IterationLimit;
    let loop_start = clock.elapsed().as_secs_f64();
    while state.iteration < settings.max_iterations {
        let model = bundle.model(aggregate.as_deref());
        let step = match subproblem::solve(&model, &centre, u, epsilon) {
            Ok(step) => step,
            // Even a failure of the first subproblem leaves a certified answer: the warm
            // start with the bound of its own eigenvector.
            Err(_) => {
                stop = Stop::Accuracy;
                break;
            }
        };
        let split = split(&bundle, &step, aggregate.as_deref(), epsilon)?;
        state.iteration += 1;
        state.bound = state.bound.min(split.bound);
        if let Ok(top) = subproblem::solve(&model, &centre, 0.0, epsilon) {
            state.bound =
                state
                    .bound
                    .min(split_bound(&bundle, &top, aggregate.as_deref(), epsilon)?);
        }
        progress(&state);
        if state.gap() <= settings.gap_tolerance {
            stop = Stop::Gap;
            break;
        }
        // Stop when the next iteration, as long as the mean one so far, would end past the
        // budget: checking only after an iteration overshot by a whole iteration (11.6 s for
        // 5 s at n = 20,000).
        let spent = clock.elapsed().as_secs_f64();
        let per_iteration = (spent - loop_start) / state.iteration as f64;
        if spent + per_iteration > settings.max_seconds {
            stop = Stop::TimeLimit;
            break;
        }
        // clarabel's trial point may leave the box by its feasibility tolerance (~1e-8);
        // a value outside it is not covered by the bound (which assumes ε ≤ p ≤ 1).
        let trial_p: Vec<f64> = step.p.iter().map(|x| x.clamp(epsilon, 1.0)).collect();
        let trial: Eigenpairs = oracle::smallest(m, &trial_p, NEW_VECTORS, &start_from(&lead))?;
        eigen_converged &= trial.converged;
        let predicted = step.model_value - value;
        if predicted <= STALL * value.abs() {
            stop = Stop::Accuracy;
            break;
        }
        let rise = trial.values[0] - value;
        if rise > 0.0 && rise >= SERIOUS * predicted {
            // f(cp) = c f(p): rescale the centre to max p_i = 1.
            let top = trial_p.iter().copied().fold(0.0, f64::max);
            centre = trial_p.iter().map(|x| x / top).collect();
            value = trial.values[0] / top;
            state.value = value;
            serious_steps += 1;
            lead = trial.vectors[0].clone();
            if rise >= 0.5 * predicted {
                u *= 0.5;
            }
        } else if rise < 0.0 {
            u *= 1.5;
        }
        aggregate = split.aggregate;
        let mut vectors = split.kept;
        vectors.extend(trial.vectors);
        bundle = Bundle::new(m, vectors);
    }
    Ok(EigOptSolve {
        p: centre,
        value,
        bound: state.bound,
        gap: state.gap(),
        stop,
        method: Method::Bundle,
        iterations: state.iteration,
        serious_steps,
        epsilon,
        warm_start_value,
        eigen_solver: oracle::solver_name(m.len()),
        eigen_converged,
        solve_time_s: clock.elapsed().as_secs_f64(),
    })
}

/// The bound from W = v₁v₁ᵀ, v₁ the first bundle vector: finite from the start.
fn rank_one_bound(bundle: &Bundle, epsilon: f64) -> f64 {
    let mut g = vec![0.0; bundle.v[0].len()];
    add_rank_one(&mut g, 1.0, &bundle.v[0], &bundle.av[0]);
    box_max(&g, epsilon)
}

/// u such that the first step, p − p̂ ≈ g/u, moves the largest coordinate by [`FIRST_STEP`]
/// (g the supergradient of the first eigenvector).
fn initial_weight(bundle: &Bundle) -> f64 {
    let mut g = vec![0.0; bundle.v[0].len()];
    add_rank_one(&mut g, 1.0, &bundle.v[0], &bundle.av[0]);
    let top = g.iter().fold(0.0_f64, |x, y| x.max(y.abs()));
    top.max(f64::MIN_POSITIVE) / FIRST_STEP
}
