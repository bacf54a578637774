//! The controller's sample clock: whole periods of `dt` covering a duration.

use crate::math::Real;

/// Whole periods of `dt` covering `t` (s); a round-off below a whole number counts as it.
pub(crate) fn grid_periods(t: Real, dt: Real) -> usize {
    let x = t / dt;
    let n = x.round();
    if (x - n).abs() <= 1e-9 * n.max(1.0) { n as usize } else { x.ceil() as usize }
}
