//! Why a motion could not be made: motion's own error, in its own words. The pipeline turns it
//! into a [`crate::pipeline::PlanError`] (one `From` in `pipeline/`), which keeps the API's codes.

use serde_json::Value;
use thiserror::Error;

use crate::kinematics::KinematicsError;
use crate::optimize::StopReason;
use crate::optimize::baseline::ParameterError;

/// A motion error, with the numbers the caller needs.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MotionError {
    /// A field is malformed or impossible, e.g. `start.joints` in self-collision.
    #[error("{field}: {message}")]
    InvalidField {
        /// JSON path of the field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// An endpoint configuration has a link inside an obstacle.
    #[error("the {endpoint} is in collision with obstacle {obstacle} (link {link_name})")]
    EndpointInCollision {
        /// `start` or `goal`.
        endpoint: &'static str,
        /// The link's index (a D-H polyline segment, or a URDF link).
        link: usize,
        /// The link's name.
        link_name: String,
        /// Index of the obstacle (request `obstacles`, then the planning scene's objects).
        obstacle: usize,
        /// The obstacle's `id`, when it has one.
        obstacle_id: Option<String>,
        /// Distance from the obstacle's surface (mm, negative inside).
        distance: f64,
    },
    /// Two links of an endpoint configuration overlap.
    #[error("the {endpoint} is in self-collision: links {link} and {other} overlap by {depth:.3} mm")]
    SelfCollision {
        /// `start` or `goal`.
        endpoint: &'static str,
        /// One link of the pair.
        link: String,
        /// The other link.
        other: String,
        /// Penetration depth (mm, positive).
        depth: f64,
    },
    /// An endpoint pose is out of the arm's reach.
    #[error("the {endpoint} is out of reach: {message}")]
    Unreachable {
        /// `start` or `goal`.
        endpoint: &'static str,
        /// The reason, with numbers.
        message: String,
        /// The numbers, machine-readable.
        details: Value,
    },
    /// IK found no configuration for an endpoint pose.
    #[error("no inverse-kinematics solution for the {endpoint}: {message}")]
    NoIkSolution {
        /// `start` or `goal`.
        endpoint: &'static str,
        /// The reason, with numbers.
        message: String,
        /// The numbers, machine-readable.
        details: Value,
    },
    /// No collision-free motion within the budget.
    #[error("no collision-free path found: {message}")]
    PlanningFailed {
        /// The reason, with numbers.
        message: String,
        /// The numbers, machine-readable.
        details: Value,
    },
    /// The optimiser was cut short (cancelled, or past the deadline of `deadline_ms`).
    #[error("the search stopped early ({stop:?})")]
    Interrupted {
        /// Why the run stopped.
        stop: StopReason,
        /// The caller's deadline (ms), when one was set.
        deadline_ms: Option<u64>,
    },
    /// The arm model refused a value.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// An optimiser's parameter out of range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// A bug; the message goes to the log only.
    #[error("internal error: {0}")]
    Internal(String),
}

impl MotionError {
    /// Shorthand for [`MotionError::InvalidField`].
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidField { field: field.into(), message: message.into() }
    }

    /// `Err(Interrupted)` when `stop` cut the run short; the run's best stands otherwise.
    pub fn check_stop(stop: StopReason, deadline_ms: Option<u64>) -> Result<(), MotionError> {
        if stop.interrupted() { Err(MotionError::Interrupted { stop, deadline_ms }) } else { Ok(()) }
    }
}
