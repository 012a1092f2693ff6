//! What can be wrong with a scenario: always the input's fault
//! ([`crate::error::ErrorKind::Input`]).

/// A scenario that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read or is not valid JSON of the scenario's shape.
    #[error(transparent)]
    Input(#[from] crate::input::InputError),
    /// A JSON value (not a file's text, which has positions: [`ScenarioError::Input`]) is
    /// not of the scenario's shape: serde's message.
    #[error("scenario field `(scenario)`: {message}")]
    Shape {
        /// What serde found wrong.
        message: String,
    },
    /// A field has a value outside its domain.
    #[error("scenario field `{field}`: {problem}")]
    Invalid {
        /// Dotted path of the field, e.g. `gains.kappa`.
        field: String,
        /// What is wrong with it.
        problem: String,
    },
}

/// [`ScenarioError::Invalid`] for `field`.
pub(super) fn invalid(field: impl Into<String>, problem: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.into(),
        problem: problem.into(),
    }
}
