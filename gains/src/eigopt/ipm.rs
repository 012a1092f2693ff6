//! A dedicated primal–dual interior-point method for the dense range of n: the SDP
//!
//! maximise t  subject to  S = Σ_i p_i A_i − tI ⪰ 0,  u = 1 − p ≥ 0,  l = p − ε ≥ 0,
//!
//! A_i = e_i a_iᵀ + a_i e_iᵀ (a_i row i of A = L+B), and its dual
//!
//! minimise 1ᵀz_u − ε1ᵀz_l  subject to  tr Y = 1,  g(Y) − z_u + z_l = 0,  Y ⪰ 0, z ≥ 0,
//!
//! with g_i(Y) = ⟨A_i, Y⟩ = 2(AY)_ii. Infeasible-start path following on the dual side
//! (the primal p, t, S are always feasible), HKM direction, Mehrotra predictor–corrector,
//! separate primal and dual step lengths.
//!
//! # The Schur complement in closed form
//! The HKM normal equations need M_ij = tr(A_i Y A_j W), W = S⁻¹. With rank-2 A_i:
//! M = (AY)∘(AW)ᵀ + (AW)∘(AY)ᵀ + (AYAᵀ)∘W + Y∘(AWAᵀ), the t-column
//! tr(A_i Y W) = Σ_k (AY)_ik W_ik + Y_ik (AW)_ik and tr(YW): four products of A with dense
//! n×n matrices ([`Operator`]: O(n³) dense, O(nnz·n) sparse) instead of clarabel's
//! n²-sized KKT system. Each iteration also needs S⁻¹, the Cholesky factors of S, Y and M
//! and two dense products for ΔY (O(n³) flops in all).
//!
//! # Certificate
//! Every iterate's Y is positive definite (its Cholesky factorisation succeeds), so
//! U(Y) = Σ_i max(g_i(Y), ε g_i(Y))/tr Y ≥ f*, whatever the dual residual (the eigopt
//! module's docs). But U(Y) − f* is about the duality gap 3nμ, and on a problem whose f* is
//! small against ‖Q‖ (the complete digraph of 1,000: f* = 2.0e-3, ‖Q‖ ≈ 4,000) the relative
//! gap 1e-4 needs μ ≈ 1e-14·‖Q‖, beyond what the Schur complement resolves in double
//! precision (the loop stalled near 3e-3). So each primal iterate p is also certified by the
//! caller from the eigenvectors of its smallest eigenvalues (shift-invert Lanczos with the
//! Cholesky factor of S, [`smallest_vectors`]): that bound's error is first order in
//! ‖p − p*‖, not in μ, and the value second order, so the loop stops as soon as the primal
//! iterate is good enough — at the warm start itself on a complete digraph.

use faer::linalg::solvers::{DenseSolveCore, Llt, Solve};
use faer::{get_global_parallelism, Accum, Mat, MatRef, Side};

use super::boundary::max_step;
use super::certificate::{box_max, smallest_vectors, Certificate};
use super::operator::{for_each_entry, slack_dense, Operator};
use super::settings::{Progress, Settings, Stop};
use crate::error::ComputeError;
use crate::matrices::{dot, GraphMatrices};

/// Largest n for which the eigopt module's `optimal_p` uses this method; above it the ascent
/// runs. Measured with `examples/optimal_p FAMILY N 1e-6 120 ipm|ascent` (CPU seconds, bench
/// and random digraphs; reports/bench/results.md): at n = 200 the interior-point method
/// reaches gap ≤ 1e-6 in 2.3–2.6 s, the ascent stalls at 2.8e-6 in 0.2 s; at n = 500 7–10 s
/// against 0.6–0.9 s (gap ≈ 1e-5); at n = 1,000 20–30 s, beyond the default 10 s budget,
/// against 0.6–2.5 s to gap ≤ 1e-4. The ascent's value is never below the interior-point
/// method's (it is the bound that is looser), and the dense method's memory (about fifteen
/// n×n matrices) grows like n².
pub const IPM_LIMIT: usize = 500;

/// Eigenvectors of the smallest eigenvalues of Q(p) handed to the certificate at each
/// iterate (the multiplicity of λ_min at the optimum that the bound can resolve).
pub const CERTIFICATE_VECTORS: usize = 8;

/// Fraction of the step to the boundary taken.
const FRACTION: f64 = 0.95;

/// Factor by which a step is shortened when its Cholesky check fails, and how often.
const BACKTRACK: f64 = 0.7;
const MAX_BACKTRACKS: usize = 30;

/// Below this step length (both sides) the method cannot make progress.
const MIN_STEP: f64 = 1e-10;

/// What the interior-point method found (in the units of the given L+B).
pub struct Found {
    /// The certified iterate of largest value, clamped into [ε, 1] and scaled to max p_i = 1.
    pub p: Vec<f64>,
    /// The smallest certified upper bound on f*.
    pub bound: f64,
    /// Iterations done.
    pub iterations: usize,
    /// Why it stopped.
    pub stop: Stop,
}

/// The current point.
struct Point {
    p: Vec<f64>,
    t: f64,
    y: Mat<f64>,
    zu: Vec<f64>,
    zl: Vec<f64>,
    /// Cholesky factors of S and Y (both checked positive definite).
    s_llt: Llt<f64>,
    y_llt: Llt<f64>,
}

/// What one iteration needs from the point (the expensive products).
struct Factored {
    w: Mat<f64>,
    ay: Mat<f64>,
    aw: Mat<f64>,
    u: Vec<f64>,
    l: Vec<f64>,
    schur: Schur,
}

/// A Newton direction.
struct Direction {
    dp: Vec<f64>,
    dt: f64,
    ds: Operator,
    dy: Mat<f64>,
    dzu: Vec<f64>,
    dzl: Vec<f64>,
}

/// The problem on a scaled copy of L+B.
struct Problem {
    m: GraphMatrices,
    a: Operator,
    epsilon: f64,
}

/// What certifies an iterate: from a point p (scaled to max p_i = 1) and unit vectors
/// spanning the eigenspace of its smallest eigenvalues, the value and an upper bound on f*,
/// in the units of the caller's L+B.
pub type Certify<'a> = dyn FnMut(&[f64], Vec<Vec<f64>>) -> Result<Certificate, ComputeError> + 'a;

/// Runs the method from the warm start `warm` (positive, max warm_i = 1, with
/// `warm_value` = λ_min(Q(warm)) > 0) with floor `epsilon`; `certify` is called at every
/// primal iterate (the warm start first) with the eigenvectors of its
/// [`CERTIFICATE_VECTORS`] smallest eigenvalues, and the method stops as soon as the certified gap meets the tolerance;
/// `progress` is called after each iteration.
///
/// # Errors
/// [`ComputeError::NotPositiveDefinite`] if the start is not interior (a warm start
/// with Q ⪯ 0); what `certify` returns.
pub fn solve(
    m: &GraphMatrices,
    warm: &[f64],
    warm_value: f64,
    epsilon: f64,
    settings: Settings,
    certify: &mut Certify<'_>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Found, ComputeError> {
    let clock = std::time::Instant::now();
    let c = m.normalising_scale();
    let work = m.scaled(c);
    let problem = Problem {
        a: Operator::new(work.l_plus_b().clone()),
        m: work,
        epsilon,
    };
    let mut point = problem.start(warm, 0.45 * warm_value * c)?;
    let mut best = (f64::NEG_INFINITY, point.p.clone());
    let mut state = Progress {
        iteration: 0,
        value: f64::NEG_INFINITY,
        bound: f64::INFINITY,
    };
    let mut stop = Stop::IterationLimit;
    while state.iteration < settings.max_iterations {
        let top = point.p.iter().copied().fold(0.0, f64::max);
        let scaled: Vec<f64> = point
            .p
            .iter()
            .map(|x| (x / top).clamp(epsilon, 1.0))
            .collect();
        let vectors = smallest_vectors(&point.s_llt, CERTIFICATE_VECTORS);
        let certificate = certify(&scaled, vectors)?;
        if certificate.value > best.0 {
            best = (certificate.value, scaled);
        }
        state.value = best.0;
        state.bound = state.bound.min(certificate.bound);
        state.iteration += 1;
        // The certified gap may already be met (at the warm start, on a complete digraph):
        // then the O(n³) factorisation below is not needed.
        let factored = match state.gap() <= settings.gap_tolerance {
            true => None,
            false => problem.factor(&point),
        };
        let g = factored.as_ref().map(|f| {
            let g: Vec<f64> = (0..point.p.len()).map(|i| 2.0 * f.ay[(i, i)]).collect();
            let trace = (0..point.p.len()).map(|i| point.y[(i, i)]).sum::<f64>();
            state.bound = state.bound.min(box_max(&g, epsilon) / trace / c);
            g
        });
        progress(&state);
        if state.gap() <= settings.gap_tolerance {
            stop = Stop::Gap;
            break;
        }
        let (Some(f), Some(g)) = (factored, g) else {
            stop = Stop::Accuracy;
            break;
        };
        if clock.elapsed().as_secs_f64() > settings.max_seconds {
            stop = Stop::TimeLimit;
            break;
        }
        match problem.step(point, &f, &g) {
            Some(next) => point = next,
            None => {
                stop = Stop::Accuracy;
                break;
            }
        }
    }
    Ok(Found {
        p: best.1,
        bound: state.bound,
        iterations: state.iteration,
        stop,
    })
}

impl Problem {
    fn n(&self) -> usize {
        self.m.len()
    }

    /// p = 0.9·warm (inside the box: warm_i ≥ 2ε by the choice of ε), t = `t` (below
    /// λ_min(Q(p))), and the dual on the central path: Y = W/tr W, z = μ/u, μ/l with
    /// μ = 1/tr W, so that YS = μI exactly.
    fn start(&self, warm: &[f64], t: f64) -> Result<Point, ComputeError> {
        let p: Vec<f64> = warm.iter().map(|w| 0.9 * w).collect();
        let s_llt = slack_dense(&self.m, &p, t).llt(Side::Lower).map_err(|e| {
            ComputeError::NotPositiveDefinite {
                matrix: "Q(p) − tI at the interior-point start",
                detail: format!("{e:?}"),
            }
        })?;
        let w = s_llt.inverse();
        let trace: f64 = (0..p.len()).map(|i| w[(i, i)]).sum();
        let y = Mat::from_fn(p.len(), p.len(), |i, j| w[(i, j)] / trace);
        let mu = 1.0 / trace;
        let y_llt = y
            .llt(Side::Lower)
            .map_err(|e| ComputeError::NotPositiveDefinite {
                matrix: "Y at the interior-point start",
                detail: format!("{e:?}"),
            })?;
        Ok(Point {
            zu: p.iter().map(|x| mu / (1.0 - x)).collect(),
            zl: p.iter().map(|x| mu / (x - self.epsilon)).collect(),
            p,
            t,
            y,
            s_llt,
            y_llt,
        })
    }

    /// W = S⁻¹, AY, AW and the Cholesky factor of the Schur complement (None if it is not
    /// numerically positive definite).
    fn factor(&self, x: &Point) -> Option<Factored> {
        let n = self.n();
        let w = x.s_llt.inverse();
        let ay = self.a.times(x.y.as_ref());
        let aw = self.a.times(w.as_ref());
        let ayat = self.a.times(ay.transpose());
        let awat = self.a.times(aw.transpose());
        let u: Vec<f64> = x.p.iter().map(|p| 1.0 - p).collect();
        let l: Vec<f64> = x.p.iter().map(|p| p - self.epsilon).collect();
        let y = &x.y;
        let mut h = Mat::from_fn(n + 1, n + 1, |i, j| match (i < n, j < n) {
            (true, true) => {
                ay[(i, j)] * aw[(j, i)]
                    + aw[(i, j)] * ay[(j, i)]
                    + ayat[(i, j)] * w[(i, j)]
                    + y[(i, j)] * awat[(i, j)]
            }
            _ => 0.0,
        });
        for i in 0..n {
            h[(i, i)] += x.zu[i] / u[i] + x.zl[i] / l[i];
            let hi: f64 = (0..n)
                .map(|k| ay[(i, k)] * w[(i, k)] + y[(i, k)] * aw[(i, k)])
                .sum();
            h[(i, n)] = -hi;
            h[(n, i)] = -hi;
        }
        h[(n, n)] = inner(y.as_ref(), w.as_ref());
        let schur = Schur::new(h)?;
        Some(Factored {
            w,
            ay,
            aw,
            u,
            l,
            schur,
        })
    }

    /// g(X)_i = ⟨A_i, X⟩ = 2 Σ_k a_ik X_ki for a symmetric X, O(nnz).
    fn g_sym(&self, x: MatRef<'_, f64>) -> Vec<f64> {
        let mut g = vec![0.0; self.n()];
        for_each_entry(&self.m, |i, k, a| g[i] += 2.0 * a * x[(k, i)]);
        g
    }

    /// The HKM direction towards the point of the central path with parameter `target`
    /// (0: the affine predictor), with Mehrotra's second-order correction from `pred`.
    fn direction(
        &self,
        x: &Point,
        f: &Factored,
        target: f64,
        pred: Option<&Direction>,
    ) -> Direction {
        let n = self.n();
        let (w, aw) = (&f.w, &f.aw);
        // The corrector's second-order terms: G = ΔY_a ΔS_a, C = G W (its g and trace),
        // and Δz_aΔu_a/u, Δz_aΔl_a/l.
        let (mut gc, mut trc) = (vec![0.0; n], 0.0);
        let (mut lin_u, mut lin_l) = (vec![0.0; n], vec![0.0; n]);
        let mut gmat = None;
        if let Some(a) = pred {
            let gm = a.ds.times(a.dy.as_ref()).transpose().to_owned();
            let ag = self.a.times(gm.as_ref());
            for i in 0..n {
                gc[i] = (0..n)
                    .map(|k| ag[(i, k)] * w[(k, i)] + gm[(i, k)] * aw[(i, k)])
                    .sum();
                lin_u[i] = -a.dzu[i] * a.dp[i] / f.u[i];
                lin_l[i] = a.dzl[i] * a.dp[i] / f.l[i];
            }
            trc = inner(gm.transpose(), w.as_ref());
            gmat = Some(gm);
        }
        let mut rhs = Mat::from_fn(n + 1, 1, |i, _| match i < n {
            true => {
                target * (2.0 * aw[(i, i)] - 1.0 / f.u[i] + 1.0 / f.l[i]) - gc[i] + lin_u[i]
                    - lin_l[i]
            }
            false => 1.0 - target * (0..n).map(|k| w[(k, k)]).sum::<f64>() + trc,
        });
        f.schur.solve_in_place(&mut rhs);
        let dp: Vec<f64> = (0..n).map(|i| rhs[(i, 0)]).collect();
        let dt = rhs[(n, 0)];
        let ds = self.a.slack_like(&self.m, &dp, dt);
        // ΔY = target·W − Y − sym((YΔS + G) W), YΔS = (ΔS Y)ᵀ.
        let mut yds = ds.times(x.y.as_ref()).transpose().to_owned();
        if let Some(gm) = &gmat {
            yds += gm;
        }
        let mut prod = Mat::zeros(n, n);
        faer::linalg::matmul::matmul(
            prod.as_mut(),
            Accum::Replace,
            yds.as_ref(),
            w.as_ref(),
            1.0,
            get_global_parallelism(),
        );
        let dy = Mat::from_fn(n, n, |i, j| {
            target * w[(i, j)] - x.y[(i, j)] - 0.5 * (prod[(i, j)] + prod[(j, i)])
        });
        Direction {
            dzu: (0..n)
                .map(|i| target / f.u[i] - x.zu[i] + x.zu[i] * dp[i] / f.u[i] - lin_u[i])
                .collect(),
            dzl: (0..n)
                .map(|i| target / f.l[i] - x.zl[i] - x.zl[i] * dp[i] / f.l[i] - lin_l[i])
                .collect(),
            dp,
            dt,
            ds,
            dy,
        }
    }

    /// The longest primal and dual steps (to the boundary, not shortened).
    fn max_steps(&self, x: &Point, f: &Factored, d: &Direction) -> (f64, f64) {
        let mut primal = max_step(x.s_llt.L(), |v, out| d.ds.apply(v, out));
        let mut dual = max_step(x.y_llt.L(), |v, out| dense_apply(d.dy.as_ref(), v, out));
        for i in 0..self.n() {
            primal = primal
                .min(ratio(f.u[i], -d.dp[i]))
                .min(ratio(f.l[i], d.dp[i]));
            dual = dual
                .min(ratio(x.zu[i], d.dzu[i]))
                .min(ratio(x.zl[i], d.dzl[i]));
        }
        (primal, dual)
    }

    /// μ = (⟨S,Y⟩ + uᵀz_u + lᵀz_l)/(3n) after steps `ap`, `ad` along `d` (0, 0: now).
    fn mu_after(&self, x: &Point, f: &Factored, g: &[f64], d: &Direction, ap: f64, ad: f64) -> f64 {
        let n = self.n();
        let trace = |m: &Mat<f64>| (0..n).map(|i| m[(i, i)]).sum::<f64>();
        // ⟨Q(q) − τI, X⟩ = qᵀg(X) − τ tr X; S = Q(p) − tI.
        let pair = |q: &[f64], tau: f64, gx: &[f64], trx: f64| dot(q, gx) - tau * trx;
        let gdy = self.g_sym(d.dy.as_ref());
        let (try_, trdy) = (trace(&x.y), trace(&d.dy));
        let sy = pair(&x.p, x.t, g, try_)
            + ap * pair(&d.dp, d.dt, g, try_)
            + ad * pair(&x.p, x.t, &gdy, trdy)
            + ap * ad * pair(&d.dp, d.dt, &gdy, trdy);
        let lin: f64 = (0..n)
            .map(|i| {
                (f.u[i] - ap * d.dp[i]) * (x.zu[i] + ad * d.dzu[i])
                    + (f.l[i] + ap * d.dp[i]) * (x.zl[i] + ad * d.dzl[i])
            })
            .sum();
        (sy + lin) / (3 * n) as f64
    }

    /// One predictor–corrector iteration; None if no step can be taken.
    fn step(&self, x: Point, f: &Factored, g: &[f64]) -> Option<Point> {
        let pred = self.direction(&x, f, 0.0, None);
        let mu = self.mu_after(&x, f, g, &pred, 0.0, 0.0);
        let (ap, ad) = self.max_steps(&x, f, &pred);
        let (ap, ad) = (ap.min(1.0), ad.min(1.0));
        let mu_aff = self.mu_after(&x, f, g, &pred, ap, ad);
        let sigma = (mu_aff / mu).clamp(0.0, 1.0).powi(3);
        let d = self.direction(&x, f, sigma * mu, Some(&pred));
        let (ap, ad) = self.max_steps(&x, f, &d);
        let primal = self.take_primal(&x, &d, (FRACTION * ap).min(1.0))?;
        let dual = self.take_dual(&x, &d, (FRACTION * ad).min(1.0))?;
        if primal.0 < MIN_STEP && dual.0 < MIN_STEP {
            return None;
        }
        let (_, p, t, s_llt) = primal;
        let (_, y, zu, zl, y_llt) = dual;
        Some(Point {
            p,
            t,
            y,
            zu,
            zl,
            s_llt,
            y_llt,
        })
    }

    /// p + αΔp, t + αΔt with S recomputed from them and factored, backtracking α until
    /// the factorisation succeeds at α/[`FRACTION`] too.
    ///
    /// The second factorisation keeps the step at most [`FRACTION`] of the way to the
    /// boundary of S ⪰ 0: the Lanczos estimate of that boundary ([`max_step`]) can overshoot,
    /// and a step accepted only because S + αΔS still factors could end next to the
    /// boundary, after which the steps stayed short (0.12–0.37 for eight iterations on the
    /// bench digraph of 300, measured).
    fn take_primal(
        &self,
        x: &Point,
        d: &Direction,
        mut alpha: f64,
    ) -> Option<(f64, Vec<f64>, f64, Llt<f64>)> {
        let at = |alpha: f64| -> (Vec<f64>, f64) {
            let p = x.p.iter().zip(&d.dp).map(|(p, q)| p + alpha * q).collect();
            (p, x.t + alpha * d.dt)
        };
        for _ in 0..MAX_BACKTRACKS {
            let (p, t) = at(alpha);
            let inside = p.iter().all(|&v| v > self.epsilon && v < 1.0);
            let (far_p, far_t) = at(alpha / FRACTION);
            if inside && slack_dense(&self.m, &far_p, far_t).llt(Side::Lower).is_ok() {
                if let Ok(llt) = slack_dense(&self.m, &p, t).llt(Side::Lower) {
                    return Some((alpha, p, t, llt));
                }
            }
            alpha *= BACKTRACK;
        }
        None
    }

    /// Y + αΔY, z + αΔz, backtracking α until Y + αΔY factors (at α/[`FRACTION`] too, as
    /// in [`Problem::take_primal`]) and z stays positive.
    #[allow(clippy::type_complexity)]
    fn take_dual(
        &self,
        x: &Point,
        d: &Direction,
        mut alpha: f64,
    ) -> Option<(f64, Mat<f64>, Vec<f64>, Vec<f64>, Llt<f64>)> {
        let n = self.n();
        let at = |alpha: f64| Mat::from_fn(n, n, |i, j| x.y[(i, j)] + alpha * d.dy[(i, j)]);
        for _ in 0..MAX_BACKTRACKS {
            let y = at(alpha);
            let step = |z: &[f64], dz: &[f64]| -> Vec<f64> {
                z.iter().zip(dz).map(|(z, dz)| z + alpha * dz).collect()
            };
            let (zu, zl) = (step(&x.zu, &d.dzu), step(&x.zl, &d.dzl));
            let positive = zu.iter().chain(&zl).all(|&z| z > 0.0);
            if positive && at(alpha / FRACTION).llt(Side::Lower).is_ok() {
                if let Ok(llt) = y.llt(Side::Lower) {
                    return Some((alpha, y, zu, zl, llt));
                }
            }
            alpha *= BACKTRACK;
        }
        None
    }
}

/// The Schur complement M, factored as D M D = LLᵀ with D = diag(M_ii^(−1/2)): near the
/// optimum the p-block and the t-entry of M differ by many orders of magnitude (W = S⁻¹
/// grows like 1/μ in the directions of λ_min), and the equilibration keeps the
/// factorisation from failing on scaling alone.
struct Schur {
    llt: Llt<f64>,
    d: Vec<f64>,
}

impl Schur {
    /// Factors M; if even the equilibrated M fails, δI is added with δ from 1e-14 up by
    /// factors of 100 (the direction is then slightly inexact, which the step-length
    /// safeguards and the certificate do not depend on). None if δ = 1e-4 fails too.
    fn new(h: Mat<f64>) -> Option<Schur> {
        let n = h.nrows();
        let d: Vec<f64> = (0..n)
            .map(|i| 1.0 / h[(i, i)].max(f64::MIN_POSITIVE).sqrt())
            .collect();
        let mut scaled = Mat::from_fn(n, n, |i, j| d[i] * h[(i, j)] * d[j]);
        let mut delta = 1e-14;
        for _ in 0..7 {
            if let Ok(llt) = scaled.llt(Side::Lower) {
                return Some(Schur { llt, d });
            }
            for i in 0..n {
                scaled[(i, i)] += delta;
            }
            delta *= 100.0;
        }
        None
    }

    /// Solves M x = b in place.
    fn solve_in_place(&self, b: &mut Mat<f64>) {
        for (i, di) in self.d.iter().enumerate() {
            b[(i, 0)] *= di;
        }
        self.llt.solve_in_place(b.as_mut());
        for (i, di) in self.d.iter().enumerate() {
            b[(i, 0)] *= di;
        }
    }
}

/// The largest α ≥ 0 with v + α dv ≥ 0 (v > 0).
fn ratio(v: f64, dv: f64) -> f64 {
    match dv < 0.0 {
        true => -v / dv,
        false => f64::INFINITY,
    }
}

/// ⟨X, Z⟩ = Σ X_ij Z_ij.
fn inner(x: MatRef<'_, f64>, z: MatRef<'_, f64>) -> f64 {
    let mut sum = 0.0;
    for j in 0..x.ncols() {
        for i in 0..x.nrows() {
            sum += x[(i, j)] * z[(i, j)];
        }
    }
    sum
}

/// out = X v for a dense X.
fn dense_apply(x: MatRef<'_, f64>, v: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for (j, vj) in v.iter().enumerate() {
        let col = x.col(j);
        for (i, o) in out.iter_mut().enumerate() {
            *o += col[i] * vj;
        }
    }
}
