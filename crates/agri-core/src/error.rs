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
    /// The plan was stopped before it was done: the caller cancelled it, or its time budget
    /// ([`PlanConfig::time_budget_s`](crate::PlanConfig)) was spent ([`crate::control`]).
    #[error("{0}")]
    Stopped(crate::control::Stop),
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

    /// Which kind of error this is: what an embedder matches on (the message is for people).
    pub fn kind(&self) -> ErrorKind {
        match self {
            AgriError::InvalidField { .. } => ErrorKind::InvalidField,
            AgriError::InvalidOptions { .. } => ErrorKind::InvalidOption,
            AgriError::Planning(_) => ErrorKind::Planning,
            AgriError::Limit(_) => ErrorKind::Limit,
            AgriError::Stopped(_) => ErrorKind::Stopped,
            AgriError::Internal(_) => ErrorKind::Internal,
        }
    }
}

/// The kind of an [`AgriError`], without its message: stable to match on, and the exit code
/// every front end (CLI, C API) gives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The field is not acceptable.
    InvalidField,
    /// An option is out of its range.
    InvalidOption,
    /// A valid input that cannot be planned.
    Planning,
    /// A size limit was reached.
    Limit,
    /// Cancelled, or the time budget was spent.
    Stopped,
    /// A bug of ours.
    Internal,
}

impl ErrorKind {
    /// The process exit code of this kind: 2 bad input (a limit included: the input is too
    /// large), 3 a valid field that cannot be planned (or not within the time budget, or
    /// cancelled), 70 an internal error (`EX_SOFTWARE`).
    pub fn exit_code(self) -> u8 {
        match self {
            ErrorKind::InvalidField | ErrorKind::InvalidOption | ErrorKind::Limit => 2,
            ErrorKind::Planning | ErrorKind::Stopped => 3,
            ErrorKind::Internal => 70,
        }
    }
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, AgriError>;
