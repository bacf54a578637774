//! The geometry layer's error: a malformed obstacle or scene, naming the field at fault.

use thiserror::Error;

/// A shape or scene that cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// A field is malformed or breaks a limit.
    #[error("{field}: {message}")]
    InvalidField {
        /// JSON path of the field, e.g. `obstacles[3].size[1]`.
        field: String,
        /// What is wrong.
        message: String,
    },
}

impl GeometryError {
    /// Shorthand for [`GeometryError::InvalidField`].
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidField { field: field.into(), message: message.into() }
    }
}
