//! Extreme eigenvalues and singular values: dense faer for n ≤ [`DENSE_LIMIT`]; above it
//! λ_min(Q) by Noda's shift-and-invert iteration with a guaranteed enclosure, and σ̄(L+B)
//! by Lanczos with partial reorthogonalisation (Simon 1984).

use faer::Side;

use crate::cholesky::{low_fill, ShiftedCholesky};
use crate::error::ComputeError;
use crate::incomplete::IncompletePattern;
use crate::lanczos::{congruential, Lanczos};
use crate::matrices::{axpy, dot, normalised, GraphMatrices, Sparse};

/// Largest n for which dense decompositions (and the whole spectrum of Q) are computed.
pub const DENSE_LIMIT: usize = 1000;

/// Relative accuracy of Lanczos Ritz values: stop when the residual bound |β_k y_k| is at
/// most this times the Ritz value (the Ritz value is then within that relative distance
/// of an eigenvalue).
const LANCZOS_TOL: f64 = 1e-12;

/// Lanczos steps before giving up (memory: this many vectors of length n).
const LANCZOS_MAX_STEPS: usize = 600;

/// Steps between convergence checks (each solves the k×k tridiagonal eigenproblem).
const LANCZOS_CHECK_EVERY: usize = 5;

/// Relative width of the enclosure of λ_min(Q) at which Noda's iteration stops (on top of
/// the width that rounding in Q x allows, see [`lambda_min_noda`]). Solves with a nearly
/// singular Q − σI limit the lower bound's accuracy (on a tree with weights over six
/// decades, λ_min ≈ 4e-10 ‖Q‖, it stalls at 2e-9 relative); eight digits are far more
/// than the k_c2 bound, proportional to 1/λ_min, needs.
const NODA_TOL: f64 = 1e-8;

/// Noda steps before giving up; the iteration converges quadratically, so a handful of
/// steps suffice once the shift is near λ_min.
const NODA_MAX_STEPS: usize = 40;

/// Conjugate-gradient iterations per inner solve when Q − σI cannot be factorised.
const CG_MAX_STEPS: usize = 500;

/// Relative residual at which an inner conjugate-gradient solve stops: the iteration only
/// needs the direction of (Q − σI)⁻¹x, and its enclosure is rigorous whatever x is.
const CG_TOL: f64 = 1e-6;

/// σ̄(L+B) is reported as the upper bound √(‖L+B‖₁‖L+B‖_∞) when Lanczos cannot resolve
/// the top of the spectrum (a long path or ring clusters it within 1/n² of the top; at
/// n = 1,500 the Ritz value after 600 steps is still 2.5e-6 below) but its Ritz value, a
/// lower bound, is within this relative distance of that upper bound. The reported σ̄ is
/// then at most this fraction too large, in the direction that keeps the k_c2 bound valid
/// (the bound grows with σ̄), and the bound moves by at most this fraction.
const SIGMA_BRACKET_TOL: f64 = 1e-4;

/// The spectrum of a symmetric matrix Q, as far as computed.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Smallest eigenvalue.
    pub lambda_min: f64,
    /// All eigenvalues in nondecreasing order, for n ≤ [`DENSE_LIMIT`].
    pub all: Option<Vec<f64>>,
}

impl Spectrum {
    /// λ_min(Q) if Q is positive definite.
    pub fn positive_definite(&self) -> Option<f64> {
        (self.lambda_min > 0.0).then_some(self.lambda_min)
    }
}

/// Eigenvalues of Q = P(L+B) + (L+B)ᵀP, P = diag(p): all of them densely for small n,
/// else λ_min(Q) by [`lambda_min_noda`].
///
/// # Errors
/// [`ComputeError::NoConvergence`] if an eigensolver fails.
pub fn spectrum(m: &GraphMatrices, p: &[f64]) -> Result<Spectrum, ComputeError> {
    if m.len() <= DENSE_LIMIT {
        let all = m
            .q(p)
            .to_dense()
            .self_adjoint_eigenvalues(Side::Lower)
            .map_err(|e| no_convergence("dense eigenvalues of Q", e))?;
        return Ok(Spectrum {
            lambda_min: all[0],
            all: Some(all),
        });
    }
    Ok(Spectrum {
        lambda_min: lambda_min_noda(&m.q(p))?.lower,
        all: None,
    })
}

/// A guaranteed interval [lower, upper] ∋ λ_min.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Enclosure {
    /// A lower bound on λ_min (the value reported: it never overstates Q's definiteness).
    pub lower: f64,
    /// An upper bound on λ_min.
    pub upper: f64,
}

/// λ_min of a symmetric Z-matrix Q (off-diagonal entries ≤ 0, as Q = P(L+B) + (L+B)ᵀP is
/// for positive diagonal P), with an enclosure that holds whatever its conditioning and
/// sign, by Noda's iteration (T. Noda, "Note on the computation of the maximal eigenvalue
/// of a non-negative irreducible matrix", Numer. Math. 17 (1971), 382–386) applied to
/// sI − Q.
///
/// For any x > 0, Collatz–Wielandt's bounds for the non-negative matrix sI − Q
/// (s ≥ max Q_ii) give min_i (Qx)_i/x_i ≤ λ_min(Q), and the Rayleigh quotient
/// xᵀQx/xᵀx ≥ λ_min(Q). Rounding in Qx is accounted for: each (Qx)_i is within
/// γ (|Q|x)_i, γ = (row length + 2)ε, with |Q|x = 2 diag(Q)∘x − Qx. Noda's step sets
/// σ to the lower bound (so Q − σI is a nonsingular M-matrix with (Q − σI)⁻¹ ≥ 0) and
/// x ← (Q − σI)⁻¹x, which stays positive; the bounds then close quadratically. The
/// solves use a sparse Cholesky factor of Q − σI when its fill is affordable
/// (`cholesky::ShiftedCholesky`), else conjugate gradients preconditioned by an incomplete
/// Cholesky factor (`incomplete::IncompleteCholesky`, its pattern worked out once per Q;
/// any inexact solve only slows the iteration: the bounds hold for every positive x). The iteration
/// stops when upper − lower ≤ `NODA_TOL` (1e-8)·|λ| plus twice the rounding term plus 16ε‖Q‖_∞
/// (Q's own rounding determines λ_min only to about ε‖Q‖).
///
/// # Errors
/// [`ComputeError::NoConvergence`], with the enclosure reached, after `NODA_MAX_STEPS` (40)
/// steps or when no shift can be factorised.
pub fn lambda_min_noda(q: &Sparse) -> Result<Enclosure, ComputeError> {
    Ok(perron_noda(q, &vec![1.0; q.nrows()])?.enclosure)
}

/// The enclosure of λ_min and the last positive iterate of Noda's iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct Perron {
    /// [lower, upper] ∋ λ_min(Q).
    pub enclosure: Enclosure,
    /// The last positive unit vector x (an approximate eigenvector of λ_min).
    pub vector: Vec<f64>,
}

/// [`lambda_min_noda`] from the start vector `start` (non-positive entries raised to a tiny
/// positive value), also returning the last iterate: a warm start from a nearby Q's
/// eigenvector closes the enclosure in fewer steps.
///
/// # Errors
/// As [`lambda_min_noda`].
pub fn perron_noda(q: &Sparse, start: &[f64]) -> Result<Perron, ComputeError> {
    let n = q.nrows();
    let (ptr, rows, vals) = (q.symbolic().col_ptr(), q.symbolic().row_idx(), q.val());
    let longest = (0..n).map(|j| ptr[j + 1] - ptr[j]).max().unwrap_or(0);
    let gamma = (longest + 2) as f64 * f64::EPSILON;
    let diag: Vec<f64> = (0..n)
        .map(|j| {
            (ptr[j]..ptr[j + 1])
                .filter(|&k| rows[k] == j)
                .map(|k| vals[k])
                .sum()
        })
        .collect();
    // λ_min of Q is determined only to about ε‖Q‖ by Q's own rounding (Weyl): the floor
    // of the enclosure's width.
    let floor = 16.0 * f64::EPSILON * infinity_norm(q);
    let inner = match ShiftedCholesky::new(q.clone()) {
        Some(chol) => Inner::Direct(Box::new(chol)),
        None => Inner::Iterative(IncompletePattern::new(q)),
    };
    let mut x = positive_normalised(start.to_vec());
    let (mut y, mut abs) = (vec![0.0; n], vec![0.0; n]);
    let mut enclosure = Enclosure {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
    };
    for _ in 0..NODA_MAX_STEPS {
        symmetric_apply(q, &x, &mut y);
        for i in 0..n {
            abs[i] = 2.0 * diag[i] * x[i] - y[i];
        }
        let noise = (0..n).map(|i| gamma * abs[i] / x[i]).fold(0.0, f64::max);
        let lower = (0..n)
            .map(|i| (y[i] - gamma * abs[i]) / x[i])
            .fold(f64::INFINITY, f64::min);
        let upper = dot(&x, &y) + gamma * dot(&x, &abs);
        enclosure = Enclosure {
            lower: lower.max(enclosure.lower),
            upper: upper.min(enclosure.upper),
        };
        let width = enclosure.upper - enclosure.lower;
        let scale = enclosure.upper.abs().max(enclosure.lower.abs());
        if width <= NODA_TOL * scale + 2.0 * noise + floor {
            return Ok(Perron {
                enclosure,
                vector: x,
            });
        }
        let shifts = [enclosure.lower, enclosure.lower - width];
        let Some(z) = shifts.iter().find_map(|&sigma| match &inner {
            Inner::Direct(chol) => chol.factor(sigma).map(|f| {
                let mut z = x.clone();
                f.solve_in_place(&mut z);
                z
            }),
            Inner::Iterative(pattern) => Some(shifted_cg(q, pattern, &diag, sigma, &x)),
        }) else {
            break;
        };
        x = positive_normalised(z);
    }
    Err(ComputeError::NoConvergence {
        what: "Noda's iteration for λ_min(Q)",
        detail: format!(
            "λ_min(Q) is only known to lie in [{:e}, {:e}] (inner solves by {})",
            enclosure.lower,
            enclosure.upper,
            match inner {
                Inner::Direct(_) => "sparse Cholesky",
                Inner::Iterative(_) => "conjugate gradients",
            }
        ),
    })
}

/// How Noda's iteration solves with Q − σI.
enum Inner<'a> {
    /// A sparse Cholesky factor per shift (its fill is affordable).
    Direct(Box<ShiftedCholesky>),
    /// Conjugate gradients preconditioned by IC(0) on this pattern.
    Iterative(IncompletePattern<'a>),
}

/// ‖Q‖_∞ = ‖Q‖₁ of a symmetric Q, the largest absolute column sum.
fn infinity_norm(q: &Sparse) -> f64 {
    let ptr = q.symbolic().col_ptr();
    (0..q.ncols())
        .map(|j| {
            q.val()[ptr[j]..ptr[j + 1]]
                .iter()
                .map(|v| v.abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

/// y = Q x for a symmetric Q in compressed columns (column j dotted with x is (Qx)_j).
fn symmetric_apply(q: &Sparse, x: &[f64], y: &mut [f64]) {
    let (ptr, rows, vals) = (q.symbolic().col_ptr(), q.symbolic().row_idx(), q.val());
    for (j, yj) in y.iter_mut().enumerate() {
        *yj = (ptr[j]..ptr[j + 1]).fold(0.0, |acc, k| acc + vals[k] * x[rows[k]]);
    }
}

/// z ≈ (Q − σI)⁻¹ b by conjugate gradients (Q − σI is symmetric positive definite for
/// σ < λ_min(Q)) preconditioned by the incomplete Cholesky factor IC(0) of Q − σI, or by
/// its diagonal (Jacobi) if that factor has a pivot that is not positive; stopping at
/// relative residual [`CG_TOL`] or after [`CG_MAX_STEPS`] iterations, whichever comes
/// first. Jacobi alone is not enough on a random digraph of 100,000 followers with
/// weights over six decades: its solves stop at the step limit and leave the smallest
/// components of x, which bound λ_min from below, inaccurate (Noda's enclosure stalled at
/// a relative width of 7e-6 after 40 steps and 68 s); IC(0) keeps the strong couplings
/// that the weights spread over six decades create.
fn shifted_cg(
    q: &Sparse,
    pattern: &IncompletePattern<'_>,
    diag: &[f64],
    sigma: f64,
    b: &[f64],
) -> Vec<f64> {
    let n = b.len();
    let apply = |v: &[f64], out: &mut [f64]| {
        symmetric_apply(q, v, out);
        for (o, vi) in out.iter_mut().zip(v) {
            *o -= sigma * vi;
        }
    };
    let incomplete = pattern.factor(sigma);
    let inv: Vec<f64> = diag.iter().map(|d| 1.0 / (d - sigma)).collect();
    let precondition = |r: &[f64], z: &mut [f64]| match &incomplete {
        Some(ic) => {
            z.copy_from_slice(r);
            ic.solve_in_place(z);
        }
        None => {
            for ((zi, ri), d) in z.iter_mut().zip(r).zip(&inv) {
                *zi = ri * d;
            }
        }
    };
    let mut x = vec![0.0; n];
    let mut r = b.to_vec();
    let mut z = vec![0.0; n];
    precondition(&r, &mut z);
    let mut p = z.clone();
    let mut ap = vec![0.0; n];
    let mut rz = dot(&r, &z);
    let stop = CG_TOL * dot(b, b).sqrt();
    for _ in 0..CG_MAX_STEPS {
        apply(&p, &mut ap);
        let alpha = rz / dot(&p, &ap);
        if !alpha.is_finite() {
            break;
        }
        axpy(alpha, &p, &mut x);
        axpy(-alpha, &ap, &mut r);
        if dot(&r, &r).sqrt() <= stop {
            break;
        }
        precondition(&r, &mut z);
        let rz_new = dot(&r, &z);
        for (pi, zi) in p.iter_mut().zip(&z) {
            *pi = zi + (rz_new / rz) * *pi;
        }
        rz = rz_new;
    }
    x
}

/// z normalised, with entries that an inexact solve left non-positive (or non-finite)
/// raised to a tiny positive value, so that the Collatz–Wielandt bounds apply.
fn positive_normalised(z: Vec<f64>) -> Vec<f64> {
    let top = z
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let floor = match top > 0.0 {
        true => top * f64::EPSILON,
        false => 1.0,
    };
    normalised(
        z.into_iter()
            .map(|v| match v.is_finite() && v > 0.0 {
                true => v,
                false => floor,
            })
            .collect(),
    )
}

/// λ_min(Q) of Q = P(L+B) + (L+B)ᵀP by Lanczos on Q x (formed row by row,
/// [`GraphMatrices::q_apply_into`]); the smallest Ritz value needs no factorisation, so it
/// also works, and tells the sign, when Q is indefinite.
///
/// # Errors
/// [`ComputeError::NoConvergence`] if Lanczos does not converge.
pub fn lambda_min_lanczos(m: &GraphMatrices, p: &[f64]) -> Result<f64, ComputeError> {
    let apply = |x: &[f64], y: &mut [f64]| m.q_apply_into(p, x, y);
    lanczos(m.len(), apply, Extreme::Smallest, |_| false)?.converged("Lanczos for λ_min(Q)")
}

/// σ̄(L+B), the largest singular value: dense SVD for small n, else Lanczos on (L+B)ᵀ(L+B).
///
/// # Errors
/// [`ComputeError::NoConvergence`] if the solver fails.
pub fn sigma_max(m: &GraphMatrices) -> Result<f64, ComputeError> {
    let n = m.len();
    if n <= DENSE_LIMIT {
        let s = m
            .l_plus_b()
            .to_dense()
            .singular_values()
            .map_err(|e| no_convergence("dense SVD of L+B", e))?;
        Ok(s[0])
    } else {
        sigma_max_lanczos(m)
    }
}

/// σ̄(L+B) by Lanczos on (L+B)ᵀ(L+B); if its residual test fails but the Ritz value
/// (a lower bound) is within `SIGMA_BRACKET_TOL` (1e-4) of an upper bound, that upper bound
/// (conservative in the k_c2 bound, which grows with σ̄). The upper bound is
/// √(‖L+B‖₁‖L+B‖_∞), or the tighter [`sigma_abs_upper`] where that is cheap; Lanczos stops
/// as soon as its Ritz value is that close to it (on a binary tree of 100,000 followers the
/// top of the spectrum clusters and the residual test would need more than
/// `LANCZOS_MAX_STEPS` (600) steps, while the Ritz value meets the tight bound early).
///
/// # Errors
/// [`ComputeError::NoConvergence`] with both bounds if they are further apart.
pub fn sigma_max_lanczos(m: &GraphMatrices) -> Result<f64, ComputeError> {
    let gram = |x: &[f64], y: &mut [f64]| m.gram_into(x, y);
    let norms = m.norm_product_bound().sqrt();
    let above = sigma_abs_upper(m).map_or(norms, |s| s.min(norms));
    let bracketed = |theta: f64| above - theta.sqrt() <= SIGMA_BRACKET_TOL * above;
    let ritz = lanczos(m.len(), gram, Extreme::Largest, bracketed)?;
    let below = ritz.value.sqrt();
    if ritz.converged {
        return Ok(below);
    }
    if above - below <= SIGMA_BRACKET_TOL * above {
        return Ok(above);
    }
    Err(ComputeError::NoConvergence {
        what: "Lanczos for σ̄(L+B)",
        detail: format!(
            "σ̄(L+B) is only known to lie in [{below:e}, {above:e}] after {LANCZOS_MAX_STEPS} steps"
        ),
    })
}

/// An upper bound on σ̄(L+B): σ̄(|L+B|) (|Ax| ≤ |A||x| entrywise, so σ̄(A) ≤ σ̄(|A|)),
/// the square root of −λ_min of the Z-matrix −|L+B|ᵀ|L+B| by [`lambda_min_noda`] (its
/// guaranteed lower bound, so an upper bound on σ̄(|L+B|)²). Computed only when that matrix
/// is small and has a sparse Cholesky factor without much fill (stars, paths, trees, rings: the
/// families whose clustered spectra slow Lanczos down), else `None`. It equals σ̄(L+B)
/// when L+B's sign pattern is balanced, D₁(L+B)D₂ = |L+B| for diagonal signs D₁, D₂: a
/// directed forest (each follower hearing one sender) with signs alternating by depth.
fn sigma_abs_upper(m: &GraphMatrices) -> Option<f64> {
    let gram = m.negated_abs_gram()?;
    if !low_fill(&gram) {
        return None;
    }
    let enclosure = lambda_min_noda(&gram).ok()?;
    let s = (-enclosure.lower).sqrt();
    s.is_finite().then_some(s)
}

/// A Ritz value of [`lanczos`] and whether its residual bound met [`LANCZOS_TOL`].
struct Ritz {
    value: f64,
    converged: bool,
}

impl Ritz {
    /// The value if it converged, else [`ComputeError::NoConvergence`] naming `what`.
    fn converged(self, what: &'static str) -> Result<f64, ComputeError> {
        match self.converged {
            true => Ok(self.value),
            false => Err(ComputeError::NoConvergence {
                what,
                detail: format!(
                    "residual above {LANCZOS_TOL:e} after {LANCZOS_MAX_STEPS} steps (last Ritz value {:e})",
                    self.value
                ),
            }),
        }
    }
}

fn no_convergence(what: &'static str, e: impl std::fmt::Debug) -> ComputeError {
    ComputeError::NoConvergence {
        what,
        detail: format!("{e:?}"),
    }
}

/// Which end of the spectrum.
#[derive(Clone, Copy)]
enum Extreme {
    Smallest,
    Largest,
}

/// An extreme eigenvalue of the symmetric operator `op` (`op(x, y)` sets y = A x) by
/// Lanczos with partial reorthogonalisation ([`Lanczos::partial`]) from a fixed
/// pseudo-random start vector; convergence is checked every [`LANCZOS_CHECK_EVERY`] steps.
/// It also stops, unconverged, as soon as `good_enough` accepts the Ritz value.
fn lanczos(
    n: usize,
    mut op: impl FnMut(&[f64], &mut [f64]),
    which: Extreme,
    good_enough: impl Fn(f64) -> bool,
) -> Result<Ritz, ComputeError> {
    let steps = LANCZOS_MAX_STEPS.min(n);
    let mut lanczos = Lanczos::partial(congruential(n), steps);
    for k in 0..steps {
        let b = lanczos.step(&mut op);
        if (k + 1) % LANCZOS_CHECK_EVERY == 0 || k + 1 == steps || b == 0.0 {
            let (theta, last) = extreme_ritz(&lanczos, which)?;
            let converged = (b * last).abs() <= LANCZOS_TOL * theta.abs() || k + 1 == n || b == 0.0;
            if converged || k + 1 == steps || good_enough(theta) {
                return Ok(Ritz {
                    value: theta,
                    converged,
                });
            }
        }
        lanczos.extend(b);
    }
    Err(ComputeError::NoConvergence {
        what: "Lanczos",
        detail: "no step was taken (an empty matrix)".into(),
    })
}

/// The extreme eigenvalue of the Lanczos tridiagonal matrix and the last component of its
/// eigenvector.
fn extreme_ritz(lanczos: &Lanczos, which: Extreme) -> Result<(f64, f64), ComputeError> {
    let k = lanczos.len();
    let evd = lanczos
        .tridiagonal()
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| no_convergence("tridiagonal eigenproblem", e))?;
    let index = match which {
        Extreme::Smallest => 0,
        Extreme::Largest => k - 1,
    };
    Ok((evd.S().column_vector()[index], evd.U()[(k - 1, index)]))
}
