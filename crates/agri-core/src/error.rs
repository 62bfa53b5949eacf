//! Typed errors: bad input (the caller's to fix) apart from our own bugs.

use thiserror::Error;

/// Every error the library returns.
///
/// `InvalidField` and `InvalidOptions` are the caller's input; `Planning` means the input is valid
/// but no plan could be made for it (for example a field too narrow for the spray width);
/// `Internal` is a bug of ours.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AgriError {
    /// The field file or geometry is not acceptable. `location` names where: the feature, ring and
    /// vertex, e.g. `feature 0 (field), exterior ring, vertex 12`.
    #[error("invalid field: {problem} at {location}")]
    InvalidField {
        /// What is wrong, in a few words.
        problem: String,
        /// Where it is.
        location: String,
    },
    /// An option is out of its range (NaN, negative width, ...).
    #[error("invalid option --{option}: {problem}")]
    InvalidOptions {
        /// The option's name as the CLI spells it (without the dashes).
        option: String,
        /// What is wrong.
        problem: String,
    },
    /// The input is valid but cannot be planned (e.g. nothing is sprayable at this width).
    #[error("cannot plan: {0}")]
    Planning(String),
    /// A work limit was reached (too many vertices, swaths, waypoints); the message names it and
    /// the option that raises it.
    #[error("limit exceeded: {0}")]
    Limit(String),
    /// A bug of ours: please consider filing an issue with the input that caused it.
    #[error("internal error (please consider filing an issue): {0}")]
    Internal(String),
}

impl AgriError {
    /// Shorthand for an [`AgriError::InvalidField`].
    pub fn field(problem: impl Into<String>, location: impl Into<String>) -> Self {
        AgriError::InvalidField { problem: problem.into(), location: location.into() }
    }

    /// Shorthand for an [`AgriError::InvalidOptions`].
    pub fn option(option: impl Into<String>, problem: impl Into<String>) -> Self {
        AgriError::InvalidOptions { option: option.into(), problem: problem.into() }
    }

    /// True for errors caused by the caller's input (exit code 2 in the CLI).
    pub fn is_input_error(&self) -> bool {
        matches!(self, AgriError::InvalidField { .. } | AgriError::InvalidOptions { .. })
    }
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, AgriError>;
