//! Validation of `segments` (a sequence of goals): at most [`MAX_SEGMENTS`], each goal checked
//! like `goal` (naming `segments[2].goal.position[1]`), blend radii within
//! [0, [`MAX_BLEND_RADIUS`]] mm, the last one 0, and the optimiser budget of all PTP segments
//! together within the evaluation cap.

use super::{Mode, Motion, PlanError, PlanRequest, Segment};
use crate::limits::MAX_EVALUATIONS;
use crate::math::Real;

/// Most segments a request may have.
pub const MAX_SEGMENTS: usize = 64;
/// Largest blend radius (mm).
pub const MAX_BLEND_RADIUS: Real = 1_000.0;

/// The motion of segment `segment` of `request` (its own, else the request's).
pub fn motion_of(request: &PlanRequest, segment: &Segment) -> Motion {
    segment.motion.unwrap_or(request.motion)
}

/// Checks the sequence fields of `request` (not the goals' values: [`super::validate`] does
/// that with the arm): exactly one of `goal` or `segments`, the count, the radii, the mode and
/// the total optimiser budget.
pub fn check_segments(request: &PlanRequest) -> Result<(), PlanError> {
    let Some(segments) = &request.segments else { return Ok(()) };
    if request.goal.is_some() {
        return Err(PlanError::invalid("segments", "give either `goal` or `segments`, not both"));
    }
    if segments.is_empty() || segments.len() > MAX_SEGMENTS {
        return Err(PlanError::invalid(
            "segments",
            format!("must hold 1 to {MAX_SEGMENTS} segments, got {}", segments.len()),
        ));
    }
    if request.mode == Some(Mode::Point) {
        return Err(PlanError::invalid("mode", "`segments` are planned in arm mode; leave `mode` out or use `arm`"));
    }
    for (i, s) in segments.iter().enumerate() {
        let r = s.blend_radius;
        if !(r.is_finite() && (0.0..=MAX_BLEND_RADIUS).contains(&r)) {
            return Err(PlanError::invalid(
                format!("segments[{i}].blend_radius"),
                format!("must be between 0 and {MAX_BLEND_RADIUS} mm, got {r}"),
            ));
        }
        if i + 1 == segments.len() && r > 0.0 {
            return Err(PlanError::invalid(
                format!("segments[{i}].blend_radius"),
                format!("the last segment always stops at its goal: must be 0, got {r}"),
            ));
        }
    }
    let ptp = segments.iter().filter(|s| motion_of(request, s) == Motion::Ptp).count() as u64;
    let evaluations = request.population as u64 * request.iterations as u64 * ptp;
    if evaluations > MAX_EVALUATIONS {
        return Err(PlanError::invalid(
            "segments",
            format!(
                "population × iterations × {ptp} PTP segments = {evaluations} exceeds the budget cap of \
                 {MAX_EVALUATIONS} evaluations"
            ),
        ));
    }
    Ok(())
}
