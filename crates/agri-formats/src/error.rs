//! Import errors: each says which format, what is wrong and, where it can, how to go on.

use thiserror::Error;

/// A field the input holds, as listed by `agri-cli import --list` and in errors.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FieldEntry {
    /// Identifier that picks it (`--partfield ID`).
    pub id: String,
    /// Name, if any (`--partfield NAME` picks it too when it is unique).
    pub name: Option<String>,
    /// Geodesic area of its boundary minus holes, m² (None without boundary or in local metres:
    /// then the planar area).
    pub area_m2: Option<f64>,
    /// Area the file declares, m² (ISOXML).
    pub declared_area_m2: Option<f64>,
    /// Parts of the boundary (0: no boundary: it cannot be imported).
    pub parts: usize,
    /// Holes of the boundary.
    pub holes: usize,
    /// Obstacles tied to it.
    pub obstacles: usize,
    /// No-spray zones tied to it.
    pub no_spray: usize,
}

impl std::fmt::Display for FieldEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.id)?;
        if let Some(n) = &self.name {
            write!(f, " \"{n}\"")?;
        }
        if self.parts == 0 {
            return write!(f, " (no boundary)");
        }
        if let Some(a) = self.area_m2 {
            write!(f, " ({:.2} ha", a / 1e4)?;
        } else {
            write!(f, " (")?;
        }
        if self.holes > 0 {
            write!(f, ", {} holes", self.holes)?;
        }
        if self.obstacles > 0 {
            write!(f, ", {} obstacles", self.obstacles)?;
        }
        if self.no_spray > 0 {
            write!(f, ", {} no-spray zones", self.no_spray)?;
        }
        write!(f, ")")
    }
}

fn list(fields: &[FieldEntry]) -> String {
    fields.iter().map(|f| f.to_string()).collect::<Vec<_>>().join("; ")
}

/// Every error of the field import. All of them are the input's (exit code 2 in the CLI).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ImportError {
    /// The content is none of the known formats.
    #[error("unknown field format: {0}")]
    UnknownFormat(String),
    /// The content is of a known format but broken or not a field.
    #[error("{format}: {problem}")]
    Invalid {
        /// Format name.
        format: String,
        /// What is wrong.
        problem: String,
    },
    /// The content is valid but uses something this importer does not handle.
    #[error("{format}: not supported: {problem}")]
    Unsupported {
        /// Format name.
        format: String,
        /// What is not handled, and what to do instead.
        problem: String,
    },
    /// Several fields and no choice: never planned at random.
    #[error("{format}: the file holds {} fields; choose one with --partfield ID or NAME: {}", fields.len(), list(fields))]
    Ambiguous {
        /// Format name.
        format: String,
        /// The fields.
        fields: Vec<FieldEntry>,
    },
    /// The chosen field is not in the file, or its name is not unique.
    #[error("{format}: {problem}; the file holds: {}", list(fields))]
    NoSuchField {
        /// Format name.
        format: String,
        /// What did not match.
        problem: String,
        /// The fields.
        fields: Vec<FieldEntry>,
    },
}

impl ImportError {
    /// Shorthand for [`ImportError::Invalid`].
    pub fn invalid(format: &str, problem: impl Into<String>) -> Self {
        ImportError::Invalid { format: format.to_string(), problem: problem.into() }
    }

    /// Shorthand for [`ImportError::Unsupported`].
    pub fn unsupported(format: &str, problem: impl Into<String>) -> Self {
        ImportError::Unsupported { format: format.to_string(), problem: problem.into() }
    }
}
