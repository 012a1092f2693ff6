//! The scenario's `model_error`: a relative error per physical parameter of what each
//! controller takes its arm to be (the paper's Remark on parameter uncertainty). The
//! controller's model of follower i is its arm (`controller_robots.i`, else its true arm)
//! with every parameter p replaced by p·(1 + e_p), e_p from `followers.i` where it names p,
//! else from `default`; the plant keeps the true arm. Guide: `docs/network.md` § Model error.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::model::RobotParams;
use elsync_gains::number::shortest as short;

/// Relative errors of the eight physical parameters (0 where not given); g is known.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterErrors {
    /// Of m1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m1: Option<f64>,
    /// Of m2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m2: Option<f64>,
    /// Of l1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub l1: Option<f64>,
    /// Of l2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub l2: Option<f64>,
    /// Of lc1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lc1: Option<f64>,
    /// Of lc2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lc2: Option<f64>,
    /// Of J1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub j1: Option<f64>,
    /// Of J2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub j2: Option<f64>,
}

/// The names of the parameters, in the order of [`RobotParams::scaled`].
pub const PARAMETERS: [&str; 8] = ["m1", "m2", "l1", "l2", "lc1", "lc2", "j1", "j2"];

impl ParameterErrors {
    /// The errors in the order of [`PARAMETERS`].
    #[must_use]
    pub fn entries(&self) -> [Option<f64>; 8] {
        [
            self.m1, self.m2, self.l1, self.l2, self.lc1, self.lc2, self.j1, self.j2,
        ]
    }
}

/// The `model_error` block.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelError {
    /// The errors of every controller.
    pub default: ParameterErrors,
    /// Per follower id, errors that replace the default's where given.
    pub followers: BTreeMap<String, ParameterErrors>,
}

/// A `model_error` field with a value outside its domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("scenario field `{field}`: {problem}")]
pub struct ModelErrorError {
    /// Dotted path of the field.
    pub field: String,
    /// What is wrong with it.
    pub problem: String,
}

impl ModelError {
    /// True when no error is given anywhere.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.followers.is_empty() && self.default == ParameterErrors::default()
    }

    /// The factors 1 + e_p of follower `id`, `None` when every e_p is zero.
    #[must_use]
    pub fn factors(&self, id: &str) -> Option<[f64; 8]> {
        let own = self.followers.get(id).copied().unwrap_or_default();
        let factors = std::array::from_fn(|k| {
            1.0 + own.entries()[k]
                .or(self.default.entries()[k])
                .unwrap_or(0.0)
        });
        factors.iter().any(|f| *f != 1.0).then_some(factors)
    }

    /// The controller's model of follower `id` whose arm (as its controller would otherwise
    /// take it) is `arm`.
    #[must_use]
    pub fn apply(&self, id: &str, arm: &RobotParams) -> Option<RobotParams> {
        self.factors(id).map(|f| arm.scaled(&f))
    }

    /// Every error finite and > −1 (a parameter stays positive), every follower id one of
    /// `ids`.
    ///
    /// # Errors
    /// [`ModelErrorError`] naming the first invalid field.
    pub fn check(&self, ids: &[String]) -> Result<(), ModelErrorError> {
        if let Some(id) = self.followers.keys().find(|id| !ids.contains(id)) {
            return Err(ModelErrorError {
                field: format!("model_error.followers.{id}"),
                problem: "not a follower of the graph".into(),
            });
        }
        let blocks = std::iter::once(("model_error.default".to_string(), &self.default)).chain(
            self.followers
                .iter()
                .map(|(id, e)| (format!("model_error.followers.{id}"), e)),
        );
        for (field, errors) in blocks {
            for (name, e) in PARAMETERS.iter().zip(errors.entries()) {
                match e {
                    Some(e) if !(e.is_finite() && e > -1.0) => {
                        return Err(ModelErrorError {
                            field: format!("{field}.{name}"),
                            problem: format!(
                                "a relative error must be finite and > -1 (the parameter stays positive), got {}",
                                short(e)
                            ),
                        })
                    }
                    _ => {}
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A follower's own error replaces the default's for the parameters it names only.
    #[test]
    fn a_followers_errors_replace_the_defaults_where_given() {
        let e: ModelError = serde_json::from_value(serde_json::json!({
            "default": {"m1": 0.1, "l2": -0.05},
            "followers": {"3": {"m1": 0.2}}
        }))
        .unwrap();
        let f = e.factors("3").unwrap();
        assert_eq!((f[0], f[3], f[1]), (1.2, 0.95, 1.0));
        assert_eq!(e.factors("1").unwrap()[0], 1.1);
        assert_eq!(ModelError::default().factors("1"), None);
        assert!(e.check(&["1".into()]).is_err());
        assert!(e.check(&["1".into(), "3".into()]).is_ok());
    }
}
