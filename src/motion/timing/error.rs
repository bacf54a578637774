//! Why a joint path cannot be timed, shared by every timing method.

use crate::math::Real;

/// Why a path cannot be timed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimingError {
    /// A limit vector has the wrong length or a non-positive entry.
    #[error(
        "joint {joint}: velocity limit {velocity} rad/s and acceleration limit {acceleration} rad/s² must be positive"
    )]
    BadLimit {
        /// Joint index.
        joint: usize,
        /// Its velocity limit after scaling (rad/s).
        velocity: Real,
        /// Its acceleration limit after scaling (rad/s²).
        acceleration: Real,
    },
    /// The path has no point.
    #[error("the path is empty")]
    Empty,
    /// The blended speed profile came to rest before the goal.
    #[error("the speed profile stalls at arc length {s} rad")]
    Stalled {
        /// Arc length along the blended path (rad).
        s: Real,
    },
    /// The blended speed profile breaks a limit (its own check, before sampling).
    #[error("at arc length {s} rad, joint {joint}: {quantity} {value} outside the limit {limit}")]
    Limit {
        /// Arc length along the blended path (rad).
        s: Real,
        /// Joint index.
        joint: usize,
        /// `velocity` or `acceleration`.
        quantity: &'static str,
        /// The value (rad/s or rad/s²).
        value: Real,
        /// The limit (same unit).
        limit: Real,
    },
    /// A jerk limit is not positive and finite.
    #[error("joint {joint}: jerk limit {jerk} rad/s³ must be positive")]
    BadJerk {
        /// Joint index.
        joint: usize,
        /// Its jerk limit after scaling (rad/s³).
        jerk: Real,
    },
}
