//! Theorem 1, numerically: does the scenario's gain set satisfy eq. (eq_r2_them) (asked of the
//! gains crate, with Lemma 2's P, or the SDP's P where Lemma 2's Q is indefinite), and — when it does — does the proof's V_c of eq.
//! (eq_r2_001) obey the inequality (eq_r2_16),
//! V̇_c ≤ −ᾱ V_c + α₃‖z̃_r‖² + α₄‖x̃‖²,
//! along the simulated trajectory?
//!
//! V_c = ½ sᵀ(P⊗I₂)s + ϖ/2 ‖x_r‖² with s of (cd-04) (from x and ẑ), x_r of (cd-03),
//! z̃_r = ((L+B)⊗I₂)(ẑ − z), x̃ = x̂ − x, all from the true states; ϖ, ᾱ, α₃, α₄ are the
//! gains crate's (ϖ maximising ᾱ). V̇_c is the difference quotient between successive
//! integrator steps, compared with the mean of the bound at both ends. The proof assumes
//! sign(s); with tanh/sat the k_{c,3} terms are weaker near s = 0, so violations there are
//! expected and are reported, not hidden.

use serde::Serialize;

use elsync_gains::{Gains, Graph, GraphAnalysis};

use crate::sim::network::Network;
use crate::sim::snapshot::{AgentSnapshot, LeaderState};
use crate::sim::vec2;

/// What the theorem says about the scenario, and what the trajectory did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TheoremCheck {
    /// z̄₀ = sup ‖ż₀‖ over the horizon, of the leader's trajectory on its arm.
    pub zbar0: f64,
    /// The diagonal P used: Lemma 2's when its Q is positive definite, else the SDP's
    /// optimal P (for graphs small enough for the SDP); `None` if neither gives a bound.
    pub p_choice: Option<elsync_gains::PChoice>,
    /// The gains crate's verdict with that P.
    pub assessment: Option<elsync_gains::Assessment>,
    /// The V_c check, present only when the gains satisfy the theorem.
    pub lyapunov: Option<LyapunovCheck>,
}

/// How V_c behaved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LyapunovCheck {
    /// V_c(0).
    pub initial: f64,
    /// V_c at the end.
    pub final_value: f64,
    /// Number of step intervals compared.
    pub intervals: usize,
    /// Intervals where V̇_c exceeded the bound by more than the tolerance
    /// 1e-6·(|V̇_c| + |bound|) + 1e-12 (difference-quotient error of a smooth V_c).
    pub violations: usize,
    /// Largest V̇_c − bound over the violating intervals (0 if none).
    pub worst_excess: f64,
    /// Time of the worst excess (s).
    pub worst_time: f64,
}

/// The diagonal P the theorem's check uses for a graph, with the three numbers of the bound:
/// Lemma 2's P when its Q is positive definite, else the SDP's optimal P (for graphs of at
/// most [`elsync_gains::sdp::SDP_LIMIT`] followers). It depends on the graph alone, so a
/// prepared scenario computes it once for every run.
#[derive(Debug, Clone, PartialEq)]
pub struct ProofP {
    /// Which P.
    pub choice: elsync_gains::PChoice,
    /// λ̄_P, λ_min(Q), σ̄(L+B).
    pub constants: elsync_gains::Constants,
    /// Its diagonal, in graph order.
    pub p: Vec<f64>,
}

impl ProofP {
    /// The P for `graph`, or `None` if neither Lemma 2's nor (for small graphs) the SDP's P
    /// gives a bound.
    ///
    /// # Errors
    /// The gains crate's [`elsync_gains::ComputeError`].
    pub fn choose(graph: &Graph) -> Result<Option<Self>, elsync_gains::ComputeError> {
        let mut analysis = GraphAnalysis::new(graph, false)?;
        if analysis.lemma2.constants.is_none() && graph.len() <= elsync_gains::sdp::SDP_LIMIT {
            analysis = GraphAnalysis::new(graph, true)?;
        }
        let chosen = [Some(&analysis.lemma2), analysis.optimal.as_ref()]
            .into_iter()
            .flatten()
            .find_map(|pa| {
                pa.constants.map(|constants| ProofP {
                    choice: pa.choice,
                    constants,
                    p: pa.p.clone(),
                })
            });
        Ok(chosen)
    }
}

/// The gains crate's verdict for `gains` with the graph's [`ProofP`] and the leader's z̄₀.
#[must_use]
pub fn assess(proof_p: Option<&ProofP>, gains: &Gains, zbar0: f64) -> TheoremCheck {
    TheoremCheck {
        zbar0,
        p_choice: proof_p.map(|pp| pp.choice),
        assessment: proof_p.map(|pp| elsync_gains::assess(&pp.constants, gains, Some(zbar0))),
        lyapunov: None,
    }
}

/// Evaluates V_c and the bound of (eq_r2_16) at every step.
#[derive(Debug, Clone)]
pub struct LyapunovTracker {
    network: Network,
    p: Vec<f64>,
    kappa: f64,
    varpi: f64,
    alpha_bar: f64,
    alpha3: f64,
    alpha4: f64,
    previous: Option<(f64, f64, f64)>,
    check: LyapunovCheck,
}

impl LyapunovTracker {
    /// A tracker if the assessment says the theorem holds (else `None`).
    #[must_use]
    pub fn new(check: &TheoremCheck, p: Vec<f64>, network: Network, kappa: f64) -> Option<Self> {
        let a = check.assessment.as_ref()?;
        if a.satisfied != Some(true) {
            return None;
        }
        let (alphas, varpi, alpha_bar) = (a.alphas?, a.varpi?, a.alpha_bar?);
        Some(Self {
            network,
            p,
            kappa,
            varpi,
            alpha_bar,
            alpha3: alphas.alpha3,
            alpha4: alphas.alpha4,
            previous: None,
            check: LyapunovCheck {
                initial: f64::NAN,
                final_value: f64::NAN,
                intervals: 0,
                violations: 0,
                worst_excess: 0.0,
                worst_time: 0.0,
            },
        })
    }

    /// (V_c, bound on V̇_c) at one instant.
    fn evaluate(&self, leader: &LeaderState, agents: &[AgentSnapshot]) -> (f64, f64) {
        let rel = |f: &dyn Fn(&AgentSnapshot) -> [f64; 2], r: [f64; 2]| -> Vec<[f64; 2]> {
            agents.iter().map(|a| vec2::sub(&f(a), &r)).collect()
        };
        let x_r = self.network.apply_l_plus_b(&rel(&|a| a.x, leader.x));
        let z_r = self
            .network
            .apply_l_plus_b(&rel(&|a| a.observer.zhat, leader.z));
        let zt_r = self.network.apply_l_plus_b(
            &agents
                .iter()
                .map(|a| vec2::sub(&a.observer.zhat, &a.z))
                .collect::<Vec<_>>(),
        );
        let mut vc = 0.0;
        for i in 0..agents.len() {
            let s = vec2::add_scaled(&z_r[i], self.kappa, &x_r[i]);
            vc += 0.5 * self.p[i] * vec2::norm_sq(&s) + 0.5 * self.varpi * vec2::norm_sq(&x_r[i]);
        }
        let zt: f64 = zt_r.iter().map(vec2::norm_sq).sum();
        let xt: f64 = agents
            .iter()
            .map(|a| vec2::norm_sq(&vec2::sub(&a.observer.xhat, &a.x)))
            .sum();
        (
            vc,
            -self.alpha_bar * vc + self.alpha3 * zt + self.alpha4 * xt,
        )
    }

    /// Records one instant.
    pub fn record(&mut self, t: f64, leader: &LeaderState, agents: &[AgentSnapshot]) {
        let (vc, bound) = self.evaluate(leader, agents);
        match self.previous {
            None => self.check.initial = vc,
            Some((t0, v0, b0)) if t > t0 => {
                let rate = (vc - v0) / (t - t0);
                let mean_bound = 0.5 * (bound + b0);
                let excess = rate - mean_bound;
                self.check.intervals += 1;
                if excess > 1e-6 * (rate.abs() + mean_bound.abs()) + 1e-12 {
                    self.check.violations += 1;
                    if excess > self.check.worst_excess {
                        self.check.worst_excess = excess;
                        self.check.worst_time = t;
                    }
                }
            }
            Some(_) => {}
        }
        self.check.final_value = vc;
        self.previous = Some((t, vc, bound));
    }

    /// The result.
    #[must_use]
    pub fn finish(&self) -> LyapunovCheck {
        self.check
    }
}
