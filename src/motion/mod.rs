//! Whole-arm motion: tool path → joint path ([`search`]) → time-parameterised trajectory
//! ([`timing`]) → verified and delivered ([`delivery`]), checked against the world model of
//! [`crate::collision`].

pub mod delivery;
pub mod endpoint;
pub mod error;
pub mod search;
pub mod timing;
pub mod trajectory;

pub use error::MotionError;
pub use trajectory::{Trajectory, TrajectoryPoint};
