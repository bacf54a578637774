//! Errors of the kinematics layer, each naming the field or joint at fault.

use thiserror::Error;

/// Why an arm description or a joint vector was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum KinematicsError {
    /// A field of the request is malformed; `field` is a JSON path such as `arm.dh[2].a`.
    #[error("{field}: {message}")]
    InvalidField {
        /// JSON path of the offending field.
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

impl KinematicsError {
    /// Shorthand for [`KinematicsError::InvalidField`].
    pub fn field(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidField { field: field.into(), message: message.into() }
    }
}
