//! Prepare once, run many: [`Scenario::prepare`] checks every field, validates the graph and
//! computes what the simulator needs from it once ([`Checked`]); the typed updates of
//! [`Prepared`] (`with_gains`, `with_seed`, `with_mode`, `with_integrator`, `with_output`,
//! `with_design`, `with_robots`) change one part and check again only that part and what depends on it
//! (the design's γ on κ, an integrator on the design), reusing the graph's analysis, as
//! Clarabel's `update_*` change a problem's data and keep its structure.

use std::collections::BTreeMap;
use std::sync::Arc;

use elsync_gains::number::shortest;
use elsync_gains::Gains;

use super::check::{self, check_gains, check_magnitudes, derived, positive, written};
use super::error::{invalid, ScenarioError};
use super::types::{Initial, Integrator, Mode, OutputSpec, Scenario};
use crate::model::{ModelParams, RobotParams};
use crate::sim::correction::{Correction, Design, GammaSpec, PositionLoop};
use crate::sim::exosystem::{self, Exosystem};
use crate::sim::limits::MAGNITUDE_LIMIT;
use crate::sim::network::Network;
use crate::sim::theorem::ProofP;

/// The checked, derived parts of a scenario that the simulator needs, computed once.
#[derive(Debug, Clone)]
pub struct Checked {
    /// Follower ids in graph order.
    pub ids: Vec<String>,
    /// The validated graph.
    pub graph: elsync_gains::Graph,
    /// The graph as the simulator uses it.
    pub network: Network,
    /// Each follower's model (its true arm), in graph order.
    pub models: Vec<ModelParams>,
    /// Each follower's controller's model of its arm, in graph order (`models` unless
    /// `controller_robots` says otherwise).
    pub controller_models: Vec<ModelParams>,
    /// The leader's model.
    pub leader_model: ModelParams,
    /// The P of the theorem's check for this graph (see [`ProofP::choose`]).
    pub proof_p: Option<ProofP>,
}

/// Each follower's true arm and its controller's model of it, and the leader's arm, in
/// graph order.
#[derive(Debug, Clone)]
struct Models {
    models: Vec<ModelParams>,
    controller_models: Vec<ModelParams>,
    leader_model: ModelParams,
}

/// A checked scenario with its parsed graph, models and graph analysis: prepare once, run
/// many.
#[derive(Debug, Clone)]
pub struct Prepared {
    scenario: Scenario,
    checked: Arc<Checked>,
    correction: Option<Correction>,
    tracking: Option<TrackingDesign>,
}

/// The heterogeneous design's leader observer, resolved: the leader's exosystem (hd-01) and
/// μ of (hd-02).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingDesign {
    /// The exosystem of the leader's trajectory.
    pub exosystem: Exosystem,
    /// μ > 0.
    pub mu: f64,
    /// k_{o,3} of the extended-state observer (hd-09), `None` for none.
    pub ko3: Option<f64>,
    /// The position loop's senders (hd-12).
    pub position_loop: elsync_follower::PositionLoop,
}

impl Prepared {
    /// The scenario.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// What was derived from it.
    #[must_use]
    pub fn checked(&self) -> &Checked {
        &self.checked
    }

    /// The repaired design's correction with γ resolved, `None` for the paper's design.
    #[must_use]
    pub fn correction(&self) -> Option<Correction> {
        self.correction
    }

    /// The heterogeneous design's leader observer, `None` in the other designs and when it
    /// reduces to the repaired design (every controller's model equals the leader's and no
    /// integral term: the feed-forward is then identically zero, hd-06).
    #[must_use]
    pub fn tracking(&self) -> Option<&TrackingDesign> {
        self.tracking.as_ref()
    }

    /// Another scenario, checked. The validated graph, the models and the graph analysis are
    /// reused when it has this one's `graph`, `robot`, `robots`, `controller_robots` and
    /// `leader.robot` (else everything is prepared again): the update of a sweep's cell.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the first invalid field.
    pub fn with_scenario(&self, scenario: Scenario) -> Result<Prepared, ScenarioError> {
        let old = &self.scenario;
        let same_parts = scenario.graph == old.graph
            && scenario.robot == old.robot
            && scenario.robots == old.robots
            && scenario.controller_robots == old.controller_robots
            && scenario.model_error == old.model_error
            && scenario.leader.robot == old.leader.robot;
        if !same_parts {
            return scenario.prepare();
        }
        scenario.check_fields(&self.checked.ids)?;
        scenario.check_on_graph(&self.checked.graph)?;
        scenario.resolved(Arc::clone(&self.checked))
    }

    /// The scenario changed by `change`, checked as [`Prepared::with_scenario`]: for changes
    /// of several fields at once.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the first invalid field.
    pub fn vary(&self, change: impl FnOnce(&mut Scenario)) -> Result<Prepared, ScenarioError> {
        let mut scenario = self.scenario.clone();
        change(&mut scenario);
        self.with_scenario(scenario)
    }

    /// The scenario with other gains: the gains and the switching function checked, their
    /// magnitudes, and the design again (γ of `"auto"` depends on κ).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the gain.
    pub fn with_gains(&self, gains: Gains) -> Result<Prepared, ScenarioError> {
        check_gains(&gains, self.scenario.switching)?;
        check_magnitudes(&written(&gains)?, "gains")?;
        self.updated(Scenario {
            gains,
            ..self.scenario.clone()
        })
    }

    /// The scenario with another seed of its random initial state (`initial.seed`); every
    /// seed is valid, so nothing is checked again.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming `initial.seed` if the initial state is explicit.
    pub fn with_seed(&self, seed: u64) -> Result<Prepared, ScenarioError> {
        let Initial::RandomX { scale, .. } = self.scenario.initial else {
            return Err(invalid(
                "initial.seed",
                "an explicit initial state has no seed",
            ));
        };
        let scenario = Scenario {
            initial: Initial::RandomX { scale, seed },
            ..self.scenario.clone()
        };
        Ok(Prepared {
            scenario,
            ..self.clone()
        })
    }

    /// The scenario with another mode: its steps and tolerances, their magnitudes, the work
    /// of a fixed-step run and a dense Jacobian's size checked, and whether the design can
    /// run on it.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the field of the mode.
    pub fn with_mode(&self, mode: Mode) -> Result<Prepared, ScenarioError> {
        let scenario = Scenario {
            mode,
            ..self.scenario.clone()
        };
        mode.validate(scenario.horizon)?;
        check_magnitudes(&written(&mode)?, "mode")?;
        scenario.check_work(self.checked.ids.len())?;
        scenario.check_dense_states(self.checked.ids.len())?;
        scenario.check_on_graph(&self.checked.graph)?;
        self.updated(scenario)
    }

    /// The continuous mode with `integrator`, checked as [`Prepared::with_mode`].
    ///
    /// # Errors
    /// As [`Prepared::with_mode`].
    pub fn with_integrator(&self, integrator: Integrator) -> Result<Prepared, ScenarioError> {
        self.with_mode(Mode::Continuous { integrator })
    }

    /// The scenario with other output options, checked for its horizon and followers.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the output's field.
    pub fn with_output(&self, output: OutputSpec) -> Result<Prepared, ScenarioError> {
        output.validate(self.scenario.horizon, self.checked.ids.len())?;
        check_magnitudes(&written(&output)?, "output")?;
        let scenario = Scenario {
            output,
            ..self.scenario.clone()
        };
        Ok(Prepared {
            scenario,
            ..self.clone()
        })
    }

    /// The scenario with another design: its magnitudes and the design resolved again.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the design's field.
    pub fn with_design(&self, design: Design) -> Result<Prepared, ScenarioError> {
        check_magnitudes(&written(&design)?, "design")?;
        self.updated(Scenario {
            design,
            ..self.scenario.clone()
        })
    }

    /// The scenario with other per-follower arms (`robots`): their magnitudes and models
    /// checked, the design resolved again; the graph and its analysis are kept.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the robot's field.
    pub fn with_robots(
        &self,
        robots: BTreeMap<String, RobotParams>,
    ) -> Result<Prepared, ScenarioError> {
        check_magnitudes(&written(&robots)?, "robots")?;
        let scenario = Scenario {
            robots,
            ..self.scenario.clone()
        };
        let Models {
            models,
            controller_models,
            leader_model,
        } = scenario.models(&self.checked.ids)?;
        let checked = Checked {
            models,
            controller_models,
            leader_model,
            ..(*self.checked).clone()
        };
        scenario.resolved(Arc::new(checked))
    }

    /// `scenario`, which differs from this one only in parts that leave the graph and the
    /// models as they are, with its design resolved again.
    fn updated(&self, scenario: Scenario) -> Result<Prepared, ScenarioError> {
        scenario.resolved(Arc::clone(&self.checked))
    }
}

impl Scenario {
    /// Checks every field, validates the graph and computes what the simulator needs.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the first invalid field.
    pub fn prepare(&self) -> Result<Prepared, ScenarioError> {
        let graph = self
            .graph
            .topology()
            .validate()
            .map_err(|e| invalid("graph", e.to_string()))?;
        check::check_in_degrees(&graph)?;
        let ids: Vec<String> = graph.followers.iter().map(|id| id.0.clone()).collect();
        self.check_fields(&ids)?;
        self.check_on_graph(&graph)?;
        let network = Network::from_graph(&graph);
        let Models {
            models,
            controller_models,
            leader_model,
        } = self.models(&ids)?;
        let proof_p = ProofP::choose(&graph).map_err(|e| invalid("graph", e.to_string()))?;
        let checked = Checked {
            ids,
            graph,
            network,
            models,
            controller_models,
            leader_model,
            proof_p,
        };
        self.resolved(Arc::new(checked))
    }

    /// This scenario, prepared on `checked`: its design resolved and an adaptive
    /// integrator's steps bounded for the graph's followers.
    fn resolved(&self, checked: Arc<Checked>) -> Result<Prepared, ScenarioError> {
        let (correction, tracking) = self.resolve_design(&checked)?;
        let mut scenario = self.clone();
        scenario.bound_adaptive_steps(checked.ids.len());
        Ok(Prepared {
            scenario,
            checked,
            correction,
            tracking,
        })
    }

    /// The arms of followers `ids` (`robots` over `robot`), their controllers' models
    /// (`controller_robots` over the true arm) and the leader's (`leader.robot` over `robot`),
    /// each checked; an override of an id that is not a follower is refused.
    fn models(&self, ids: &[String]) -> Result<Models, ScenarioError> {
        let model_of =
            |field: &str, r: &RobotParams| r.model().map_err(|e| invalid(field, e.to_string()));
        let default_model = model_of("robot", &self.robot)?;
        let not_a_follower = |field: &str, given: &BTreeMap<String, RobotParams>| match given
            .keys()
            .find(|id| !ids.contains(id))
        {
            Some(id) => Err(invalid(
                format!("{field}.{id}"),
                "not a follower of the graph",
            )),
            None => Ok(()),
        };
        not_a_follower("robots", &self.robots)?;
        let models = ids
            .iter()
            .map(|id| match self.robots.get(id) {
                Some(r) => model_of(&format!("robots.{id}"), r),
                None => Ok(default_model),
            })
            .collect::<Result<Vec<_>, _>>()?;
        not_a_follower("controller_robots", &self.controller_robots)?;
        self.model_error
            .check(ids)
            .map_err(|e| invalid(e.field, e.problem))?;
        let controller_models = ids
            .iter()
            .zip(&models)
            .map(|(id, true_model)| {
                let given = self.controller_robots.get(id);
                let arm = given.or(self.robots.get(id)).unwrap_or(&self.robot);
                match (self.model_error.apply(id, arm), given) {
                    (Some(r), _) => model_of(&format!("model_error (follower {id})"), &r),
                    (None, Some(r)) => model_of(&format!("controller_robots.{id}"), r),
                    (None, None) => Ok(*true_model),
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        let leader_model = match &self.leader.robot {
            Some(r) => model_of("leader.robot", r)?,
            None => default_model,
        };
        Ok(Models {
            models,
            controller_models,
            leader_model,
        })
    }

    /// The design's correction and leader observer: γ checked (finite, > 0) or proposed for
    /// the graph and κ by (rp-09), the saturation checked (finite, > 0); for the
    /// heterogeneous design also μ (hd-08), β (rp-10), k_{o,3} (hd-09) and the leader's
    /// exosystem (hd-01).
    fn resolve_design(
        &self,
        checked: &Checked,
    ) -> Result<(Option<Correction>, Option<TrackingDesign>), ScenarioError> {
        let (gamma, saturation) = match self.design {
            Design::Paper => return Ok((None, None)),
            Design::Repaired { gamma, saturation }
            | Design::Heterogeneous {
                gamma, saturation, ..
            } => (gamma, saturation),
        };
        if let Some(c) = saturation {
            positive("design.saturation", c)?;
        }
        let matrices = || elsync_gains::matrices::GraphMatrices::new(&checked.graph);
        let gamma = resolve_gain("design.gamma", gamma, "γ", || {
            elsync_gains::repair::propose(&matrices(), self.gains.kappa)
                .map(|p| p.gamma)
                .map_err(|e| e.to_string())
        })?;
        let Design::Heterogeneous {
            mu,
            beta,
            ko3,
            position_loop,
            ..
        } = self.design
        else {
            let correction = Correction {
                gamma,
                saturation,
                beta: None,
            };
            return Ok((Some(correction), None));
        };
        let beta = beta
            .map(|beta| {
                resolve_gain("design.beta", beta, "β", || {
                    elsync_gains::repair::outer_spectrum(&matrices())
                        .map(|spectrum| elsync_gains::repair::integral_gain(gamma, &spectrum))
                        .map_err(|e| e.to_string())
                })
            })
            .transpose()?;
        let local = position_loop == PositionLoop::Local;
        if local {
            self.local_position_loop(mu)?;
        }
        let mu = resolve_gain("design.mu", mu, "μ", || {
            Ok(elsync_gains::repair::leader_observer_gain(gamma))
        })?;
        let correction = Correction {
            gamma,
            saturation,
            beta,
        };
        let feedforward_vanishes = checked
            .controller_models
            .iter()
            .all(|m| *m == checked.leader_model);
        if let Some(k) = ko3 {
            self.extended_state_gain(k)?;
        }
        if feedforward_vanishes && beta.is_none() && ko3.is_none() && !local {
            return Ok((Some(correction), None));
        }
        let exosystem = exosystem::of(&self.leader.trajectory).map_err(|e| {
            invalid(
                "leader.trajectory",
                format!("the heterogeneous design's leader observer {e}"),
            )
        })?;
        Ok((
            Some(correction),
            Some(TrackingDesign {
                exosystem,
                mu,
                ko3,
                position_loop: position_loop.into(),
            }),
        ))
    }

    /// The local position loop (hd-12) needs an explicit μ (the rule hd-08, μ = 2γ, sets the
    /// leader observer against the graph loop's rate γ; in the local loop the positions
    /// converge once η_i has, and on a long graph that takes μ min Re λ(L+B) of the
    /// horizon's order, which the user sets against the horizon and the stiffness it costs,
    /// §6 of `docs/heterogeneous_design.md`) and an integrator that can run it (the analytic
    /// Jacobian has no rows of the virtual leader).
    fn local_position_loop(&self, mu: GammaSpec) -> Result<(), ScenarioError> {
        if let GammaSpec::Auto(_) = mu {
            return Err(invalid(
                "design.mu",
                "\"auto\" (μ = 2γ, hd-08) is the graph position loop's rule; with \
                 \"position_loop\": \"local\" give μ > 0, so that μ min Re λ(L+B) is fast \
                 enough for the horizon (docs/heterogeneous_design.md §6)",
            ));
        }
        self.explicit_or_difference_jacobian(
            "design.position_loop",
            "the local position loop (\"position_loop\": \"local\")",
        )
    }

    /// k_{o,3} of the extended-state observer (hd-09): finite, > 0 and below k_{o,1} k_{o,2},
    /// where s³ + k_{o,1} s² + k_{o,2} s + k_{o,3} (its error's characteristic polynomial) is
    /// Hurwitz; an integrator that can run it (the analytic Jacobian has no d̂ rows).
    fn extended_state_gain(&self, ko3: f64) -> Result<(), ScenarioError> {
        positive("design.ko3", ko3)?;
        let bound = self.gains.ko1 * self.gains.ko2;
        if ko3 >= bound {
            return Err(invalid(
                "design.ko3",
                format!(
                    "must be below k_o1 k_o2 = {} for the extended-state observer to be \
                     stable (s³ + k_o1 s² + k_o2 s + k_o3 Hurwitz), got {}",
                    shortest(bound),
                    shortest(ko3)
                ),
            ));
        }
        self.explicit_or_difference_jacobian(
            "mode.integrator.kind",
            "the extended-state observer (design.ko3)",
        )
    }
}

/// A design gain (γ, β, μ): given, it must be finite and > 0; `"auto"`, the `proposal`
/// (its error is the field's) must be finite and within [`MAGNITUDE_LIMIT`], the message
/// naming it `what`.
fn resolve_gain(
    field: &str,
    spec: GammaSpec,
    what: &str,
    proposal: impl FnOnce() -> Result<f64, String>,
) -> Result<f64, ScenarioError> {
    match spec {
        GammaSpec::Value(v) => positive(field, v).map(|()| v),
        GammaSpec::Auto(_) => {
            let v = proposal().map_err(|e| invalid(field, e))?;
            derived(field, &format!("\"auto\" gives {what}"), v, MAGNITUDE_LIMIT)
        }
    }
}
