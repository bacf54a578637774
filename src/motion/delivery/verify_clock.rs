//! The controller-side checks of a trajectory, run with [`super::verify`] before it is
//! returned: every sample at exactly `k·dt` (the last one included), at rest with zero
//! acceleration at both ends, and, under a jerk limit, every sample-to-sample jerk
//! `(a_{k+1} − a_k)/dt` within it (1e-9 relative tolerance).

use super::verify::LIMIT_TOLERANCE;
use crate::math::Real;
use crate::motion::Trajectory;

/// Why a trajectory fails the clock or jerk checks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClockError {
    /// A sample is off the `k·dt` grid.
    #[error("sample {sample} is at {time} s, not at {sample}·dt = {expected} s")]
    OffGrid {
        /// Sample index.
        sample: usize,
        /// Its time (s).
        time: Real,
        /// `sample · dt` (s).
        expected: Real,
    },
    /// The first or last sample accelerates.
    #[error("the {which} sample has acceleration {value} rad/s², not 0")]
    NotAtRest {
        /// `first` or `last`.
        which: &'static str,
        /// The largest acceleration magnitude (rad/s²).
        value: Real,
    },
    /// A sample-to-sample jerk breaks the limit.
    #[error("between samples {sample} and {}, joint {joint}: jerk {value} rad/s³ outside the limit {limit}", sample + 1)]
    Jerk {
        /// Index of the first sample.
        sample: usize,
        /// Joint index.
        joint: usize,
        /// The finite-difference jerk (rad/s³).
        value: Real,
        /// The limit (rad/s³).
        limit: Real,
    },
}

/// Checks `trajectory`'s clock (`dt`, s), its rest at both ends, and its jerk against
/// `max_jerk` (rad/s³, already scaled) when given.
pub fn verify_clock(trajectory: &Trajectory, dt: Real, max_jerk: Option<&[Real]>) -> Result<(), ClockError> {
    let points = &trajectory.points;
    for (sample, p) in points.iter().enumerate() {
        let expected = sample as Real * dt;
        if p.time_from_start != expected {
            return Err(ClockError::OffGrid { sample, time: p.time_from_start, expected });
        }
    }
    let largest = |v: &[Real]| v.iter().map(|x| x.abs()).fold(0.0, Real::max);
    for (which, p) in [("first", points.first()), ("last", points.last())] {
        let value = p.map_or(0.0, |p| largest(p.accelerations));
        if value != 0.0 {
            return Err(ClockError::NotAtRest { which, value });
        }
    }
    let Some(jmax) = max_jerk else { return Ok(()) };
    for (sample, (w0, w1)) in points.iter().zip(points.iter().skip(1)).enumerate() {
        let h = w1.time_from_start - w0.time_from_start;
        for (joint, &limit) in jmax.iter().enumerate() {
            let value = (w1.accelerations[joint] - w0.accelerations[joint]) / h;
            if value.is_nan() || value.abs() > limit * (1.0 + LIMIT_TOLERANCE) {
                return Err(ClockError::Jerk { sample, joint, value, limit });
            }
        }
    }
    Ok(())
}
