//! Everything the theorem needs from a graph, for Lemma 2's P and for the SDP's P, and the
//! verdict on a gain set.

use serde::Serialize;

use crate::bounds::{self, Alphas, Constants, Gains};
use crate::eigopt::{self, EigOptSolve, Progress, Settings};
use crate::error::ComputeError;
use crate::matrices::GraphMatrices;
use crate::spectra;
use crate::topology::Graph;

/// Which diagonal P.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PChoice {
    /// Lemma 2's P = diag(1/h_i).
    Lemma2,
    /// P = diag(y_i/h_i), y = (L+B)⁻ᵀ1: Q ≻ 0 always (see the crate docs).
    Corrected,
    /// The optimal positive diagonal P ([`crate::eigopt`]).
    Optimal,
}

/// One choice of P and what it gives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PAnalysis {
    /// Which P.
    pub choice: PChoice,
    /// Its diagonal p_i.
    pub p: Vec<f64>,
    /// λ̄_P, the largest p_i.
    pub lambda_max_p: f64,
    /// λ_min(Q) (negative if this P fails to make Q positive definite).
    pub lambda_min_q: f64,
    /// λ̄_P, λ_min(Q), σ̄(L+B) — only if Q ≻ 0; otherwise this P gives no bound at all.
    pub constants: Option<Constants>,
    /// λ_min(Q)/λ̄_P, the figure of merit (the k_c2 bound is inversely proportional to
    /// it); `None` if Q is not positive definite.
    pub ratio: Option<f64>,
    /// The whole spectrum of Q for small n.
    pub q_spectrum: Option<Vec<f64>>,
    /// For the optimal P: the solver's report.
    pub sdp: Option<SdpReport>,
    /// The reported p, λ̄_P, λ_min(Q), ratio and spectrum of Q are those of p_scale·P, P
    /// the one `choice` names: 1, unless the numbers of P itself would under- or overflow
    /// (Lemma 2's Q scales with the square of the weights: weights of 1e-200 give
    /// λ_min(Q) ≈ 1e-400), and then the power of two c of
    /// [`GraphMatrices::normalising_scale`]. Any positive multiple of P gives the same
    /// verdict (Q ≻ 0 or not) and the same k_c2 bound (through λ_min(Q)/λ̄_P).
    pub p_scale: f64,
}

/// The optimiser's solution as checked independently.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SdpReport {
    /// What the optimiser returned (value, bound, gap, method).
    pub solve: EigOptSolve,
    /// True if its P was worse than Lemma 2's (by the independent eigenvalue check)
    /// and Lemma 2's P is used instead.
    pub fell_back_to_lemma2: bool,
}

/// Which P besides Lemma 2's to analyse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Extra {
    /// P = diag(y_i/h_i). For large n its λ_min(Q) is small and not well separated, so
    /// Lanczos may need more than its step limit.
    pub corrected: bool,
    /// The optimal P by [`crate::eigopt`].
    pub optimal: bool,
}

impl Extra {
    /// Every P.
    pub const ALL: Extra = Extra {
        corrected: true,
        optimal: true,
    };
}

/// L+B, H and the analysis for each requested P.
#[derive(Debug, Clone)]
pub struct GraphAnalysis {
    /// L+B and B.
    pub matrices: GraphMatrices,
    /// H = (L+B)⁻¹1, all positive.
    pub h: Vec<f64>,
    /// σ̄(L+B).
    pub sigma_max: f64,
    /// With Lemma 2's P.
    pub lemma2: PAnalysis,
    /// With P = diag(y_i/h_i), which always makes Q ≻ 0, if asked for.
    pub corrected: Option<PAnalysis>,
    /// With the SDP's P, if asked for.
    pub optimal: Option<PAnalysis>,
}

impl GraphAnalysis {
    /// Computes L+B, H, σ̄, Lemma 2's P and, if `optimal`, the SDP's P.
    ///
    /// # Errors
    /// A [`ComputeError`] if a numerical step fails.
    pub fn new(graph: &Graph, optimal: bool) -> Result<Self, ComputeError> {
        let extra = Extra {
            corrected: false,
            optimal,
        };
        Self::with_extra(graph, extra)
    }

    /// Computes L+B, H, σ̄ and Lemma 2's P, and the other P that `extra` asks for.
    ///
    /// The numerics run on c(L+B), c = [`GraphMatrices::normalising_scale`] (scaling all
    /// weights by c scales h by 1/c, Lemma 2's P by c, σ̄ by c and its Q by c², and leaves
    /// every verdict unchanged), and each reported number is unscaled and checked finite.
    ///
    /// # Errors
    /// A [`ComputeError`] if a numerical step fails, [`ComputeError::OutOfRange`] if a
    /// reported number is not finite (or is zero where it must be positive) once unscaled.
    pub fn with_extra(graph: &Graph, extra: Extra) -> Result<Self, ComputeError> {
        Self::with_progress(graph, extra, Settings::default(), &mut |_| {})
    }

    /// As [`GraphAnalysis::with_extra`], with the optimiser's `settings` and a `progress`
    /// callback called after each of its iterations.
    ///
    /// # Errors
    /// A [`ComputeError`] if a numerical step fails.
    pub fn with_progress(
        graph: &Graph,
        extra: Extra,
        settings: Settings,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<Self, ComputeError> {
        let matrices = GraphMatrices::new(graph);
        let c = matrices.normalising_scale();
        let work = matrices.scaled(c);
        let h_work = work.h()?;
        let h = unscaled("h", &h_work, c)?;
        let sigma_max = in_range("σ̄(L+B)", spectra::sigma_max(&work)? / c)?;
        let lemma2 = analyse_p(
            &work,
            Scaled {
                choice: PChoice::Lemma2,
                p: h_work.iter().map(|x| 1.0 / x).collect(),
                p_factor: 1.0 / c,
                c,
            },
            sigma_max,
            None,
        )?;
        // diag(y_i/h_i) is the same for c(L+B) as for L+B (y and h both scale by 1/c).
        let corrected_p = match extra.corrected || extra.optimal {
            true => {
                let y = work.left_h()?;
                Some(
                    y.iter()
                        .zip(&h_work)
                        .map(|(y, h)| y / h)
                        .collect::<Vec<f64>>(),
                )
            }
            false => None,
        };
        let corrected = match (extra.corrected, &corrected_p) {
            (true, Some(p)) => {
                let scaled = Scaled {
                    choice: PChoice::Corrected,
                    p: p.clone(),
                    p_factor: 1.0,
                    c,
                };
                Some(analyse_p(&work, scaled, sigma_max, None)?)
            }
            _ => None,
        };
        let optimal = match (extra.optimal, &corrected_p) {
            (true, Some(warm)) => {
                let solve = eigopt::optimal_p(&matrices, &h, warm, settings, progress)?;
                Some(optimise(&work, c, solve, sigma_max, &lemma2)?)
            }
            _ => None,
        };
        Ok(GraphAnalysis {
            matrices,
            h,
            sigma_max,
            lemma2,
            corrected,
            optimal,
        })
    }
}

/// `value` if it is finite, else [`ComputeError::OutOfRange`] naming `quantity`.
fn in_range(quantity: &str, value: f64) -> Result<f64, ComputeError> {
    match value.is_finite() {
        true => Ok(value),
        false => Err(ComputeError::OutOfRange {
            quantity: quantity.into(),
            value,
        }),
    }
}

/// c·x_i for each i, each checked finite and positive (named `name_i`, 1-based).
fn unscaled(name: &str, x: &[f64], c: f64) -> Result<Vec<f64>, ComputeError> {
    x.iter()
        .enumerate()
        .map(|(i, v)| match c * v {
            u if u.is_finite() && u > 0.0 => Ok(u),
            u => Err(ComputeError::OutOfRange {
                quantity: format!("{name}_{}", i + 1),
                value: u,
            }),
        })
        .collect()
}

/// A diagonal P for the scaled matrices c(L+B), and the factors that turn its p and its
/// Q into those of the unscaled L+B.
struct Scaled {
    choice: PChoice,
    /// p_i for c(L+B).
    p: Vec<f64>,
    /// The unscaled p is p_factor·p.
    p_factor: f64,
    /// The scale of the matrices: the unscaled Q is (p_factor/c)·Q, computed as
    /// (x·p_factor)/c so that only a result that is itself out of range under- or
    /// overflows (1/c² underflows for weights of 1e-200).
    c: f64,
}

/// The analysis of one P: its spectrum on the scaled matrices, reported for P itself, or
/// for p_scale·P (see [`PAnalysis::p_scale`]) if a number of P itself is out of range.
fn analyse_p(
    work: &GraphMatrices,
    scaled: Scaled,
    sigma_max: f64,
    sdp: Option<SdpReport>,
) -> Result<PAnalysis, ComputeError> {
    if let Some(i) = scaled.p.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(ComputeError::NotPositiveDefinite {
            matrix: "P",
            detail: format!("p_{} = {}", i + 1, scaled.p[i]),
        });
    }
    let spectrum = spectra::spectrum(work, &scaled.p)?;
    match report_p(&spectrum, &scaled, 1.0, sigma_max, sdp.clone()) {
        Err(ComputeError::OutOfRange { .. }) if scaled.p_factor != 1.0 => {
            let p_scale = 1.0 / scaled.p_factor;
            let rescaled = Scaled {
                p_factor: 1.0,
                ..scaled
            };
            report_p(&spectrum, &rescaled, p_scale, sigma_max, sdp)
        }
        other => other,
    }
}

/// The numbers of one P (that of `scaled` times `p_scale`) from the spectrum of its Q on
/// the scaled matrices.
fn report_p(
    spectrum: &spectra::Spectrum,
    scaled: &Scaled,
    p_scale: f64,
    sigma_max: f64,
    sdp: Option<SdpReport>,
) -> Result<PAnalysis, ComputeError> {
    let choice = format!("{:?}", scaled.choice).to_lowercase();
    let name = |what: &str| format!("{what} for the {choice} P");
    let p = unscaled(&name("p"), &scaled.p, scaled.p_factor)?;
    let lambda_max_p = p.iter().copied().fold(0.0, f64::max);
    let lambda_min_q = in_range(
        &name("λ_min(Q)"),
        spectrum.lambda_min * scaled.p_factor / scaled.c,
    )?;
    let constants = match spectrum.positive_definite() {
        Some(_) if lambda_min_q == 0.0 => {
            return Err(ComputeError::OutOfRange {
                quantity: name("λ_min(Q)"),
                value: lambda_min_q,
            })
        }
        Some(_) => Some(Constants {
            lambda_max_p,
            lambda_min_q,
            sigma_max,
        }),
        None => None,
    };
    let ratio = match constants {
        Some(c) => Some(in_range(
            &name("λ_min(Q)/λ̄_P"),
            c.lambda_min_q / c.lambda_max_p,
        )?),
        None => None,
    };
    let q_spectrum = match &spectrum.all {
        Some(all) => Some(
            all.iter()
                .map(|v| in_range(&name("an eigenvalue of Q"), v * scaled.p_factor / scaled.c))
                .collect::<Result<Vec<_>, _>>()?,
        ),
        None => None,
    };
    Ok(PAnalysis {
        choice: scaled.choice,
        lambda_max_p,
        lambda_min_q,
        ratio,
        constants,
        q_spectrum,
        p,
        sdp,
        p_scale,
    })
}

/// The optimiser's P, re-evaluated by [`spectra::spectrum`]; Lemma 2's P if that is better
/// (Lemma 2's P can fail to make Q ≻ 0, see the crate docs; then any P with Q ≻ 0 wins).
fn optimise(
    work: &GraphMatrices,
    c: f64,
    solve: EigOptSolve,
    sigma_max: f64,
    lemma2: &PAnalysis,
) -> Result<PAnalysis, ComputeError> {
    let scaled = Scaled {
        choice: PChoice::Optimal,
        p: solve.p.clone(),
        p_factor: 1.0,
        c,
    };
    let report = |fell_back| SdpReport {
        solve: solve.clone(),
        fell_back_to_lemma2: fell_back,
    };
    let candidate = analyse_p(work, scaled, sigma_max, Some(report(false)));
    match candidate {
        Ok(c) if c.ratio.is_some() && c.ratio >= lemma2.ratio => Ok(c),
        _ if lemma2.ratio.is_none() => Err(ComputeError::Sdp {
            detail: "the optimiser's P does not make Q positive definite".into(),
        }),
        _ => Ok(PAnalysis {
            choice: PChoice::Optimal,
            sdp: Some(report(true)),
            ..lemma2.clone()
        }),
    }
}

/// The k_c3 condition k_c3 > z̄₀ of eq. (eq_r2_them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Kc3Condition {
    /// z̄₀ = sup_t ‖ż₀(t)‖ if known.
    pub zbar0: Option<f64>,
    /// Whether k_c3 > z̄₀, if z̄₀ is known.
    pub satisfied: Option<bool>,
}

/// What the theorem says about a gain set with one choice of P.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Assessment {
    /// The lower bound on k_c2 of eq. (eq_r2_them) at the gain set's κ.
    pub kc2_bound: f64,
    /// k_c2 − bound (positive iff the k_c2 condition holds).
    pub kc2_margin: f64,
    /// The admissible open interval of ϖ, `None` if empty.
    pub varpi_interval: Option<(f64, f64)>,
    /// The ϖ maximising ᾱ (see [`bounds::best_varpi`]), if the interval is nonempty.
    pub varpi: Option<f64>,
    /// α₁…α₄ at that ϖ.
    pub alphas: Option<Alphas>,
    /// ᾱ = 2 min(α₁, α₂)/max(λ̄_P, ϖ) at that ϖ.
    pub alpha_bar: Option<f64>,
    /// k_c3 > z̄₀.
    pub kc3: Kc3Condition,
    /// Whether the gain set satisfies Theorem 1; `None` if z̄₀ is unknown and the k_c2
    /// condition holds.
    pub satisfied: Option<bool>,
}

/// Assesses a validated gain set against the constants of one P.
pub fn assess(c: &Constants, g: &Gains, zbar0: Option<f64>) -> Assessment {
    let kc2_bound = bounds::kc2_bound(c, g.kappa, g.kc1, g.ko2);
    let varpi = bounds::best_varpi(c, g);
    let alphas = varpi.map(|w| bounds::alphas(c, g, w));
    let kc3_ok = zbar0.map(|z| g.kc3 > z);
    let kc2_ok = g.kc2 > kc2_bound && varpi.is_some();
    Assessment {
        kc2_bound,
        kc2_margin: g.kc2 - kc2_bound,
        varpi_interval: bounds::varpi_interval(c, g),
        varpi,
        alpha_bar: alphas
            .zip(varpi)
            .map(|(a, w)| bounds::decay_constant(c, &a, w)),
        alphas,
        kc3: Kc3Condition {
            zbar0,
            satisfied: kc3_ok,
        },
        satisfied: match kc2_ok {
            false => Some(false),
            true => kc3_ok,
        },
    }
}

/// What the paper leaves unknown about the overall decay rate, in words.
pub const RATE_NOTE: &str = "V = V_c + ϱV_o decays at rate min{ᾱ, β̄/ϱ} (so ‖(s, x_r)‖ at half \
that rate, at most ᾱ/2): β > 0 is the converse-Lyapunov constant of the observer error \
system (eq-f-1), which the paper does not compute; ϱ > max(α₃, α₄)/β is free; \
β̄ = βϱ − max(α₃, α₄) (the paper writes max{βϱ−α₃, βϱ−α₄}; only the min is supported \
by the inequality). Only ᾱ is computable here.";
