//! The path returned to users: the optimiser's best, refined towards the true shortest
//! collision-free path. Shortcut it, resample it to more points, run the local gradient stage
//! (BFGS on length + depth penalty, [`super::polish::Bfgs`]) on those points, shortcut again,
//! and keep the result only if it is strictly collision-free (exact segment checks) and no
//! longer than what it started from.

use std::time::Instant;

use super::polish::Bfgs;
use super::{PointProblem, RunControl, StopReason};
use crate::geometry::segment_sphere::{P3, closest};
use crate::math::Real;

/// How the refiner works; [`RefineOptions::default`] is what plans use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineOptions {
    /// Interior points of the refined polyline before the final shortcut (default 48).
    pub points: usize,
    /// Most gradient-stage evaluations (default 2,000).
    pub max_evaluations: usize,
    /// Length of the first gradient step (mm, default 1).
    pub first_step: Real,
}

impl Default for RefineOptions {
    fn default() -> Self {
        Self { points: 48, max_evaluations: 2_000, first_step: 1.0 }
    }
}

/// Polyline length (mm), eq. (26).
pub fn polyline_length(points: &[P3]) -> Real {
    points.windows(2).map(|w| (0..3).map(|k| (w[1][k] - w[0][k]).powi(2)).sum::<Real>().sqrt()).sum()
}

/// True when segment `a`–`b` stays strictly farther than radius + clearance from every sphere.
fn segment_clear(problem: &PointProblem, a: &P3, b: &P3) -> bool {
    let mut clear = true;
    problem.balls.near_segment(a, b, |ball| clear &= closest(a, b, &ball.center).distance() > ball.hit_radius);
    clear && (problem.solids().is_empty() || problem.solids_strictly_clear(a, b))
}

/// True when every segment of `points` is strictly clear of every sphere.
pub fn strictly_clear(problem: &PointProblem, points: &[P3]) -> bool {
    points.windows(2).all(|w| segment_clear(problem, &w[0], &w[1]))
}

/// Greedy shortcutting: from each kept point, jump to the farthest later point reachable by a
/// strictly clear segment. Never longer (triangle inequality) and clear if the input was.
pub fn shortcut(problem: &PointProblem, points: &[P3]) -> Vec<P3> {
    let mut out = vec![points[0]];
    let mut i = 0;
    while i + 1 < points.len() {
        let j = (i + 1..points.len()).rev().find(|&j| j == i + 1 || segment_clear(problem, &points[i], &points[j]));
        let j = j.unwrap_or(i + 1);
        out.push(points[j]);
        i = j;
    }
    out
}

/// `count` interior points evenly spaced by arc length along `points`, as a decision vector.
pub fn resample(points: &[P3], count: usize) -> Vec<Real> {
    let total = polyline_length(points);
    let mut x = Vec::with_capacity(3 * count);
    let mut seg = 0;
    let mut walked = 0.0;
    for k in 1..=count {
        let target = total * k as Real / (count + 1) as Real;
        loop {
            let (a, b) = (points[seg], points[seg + 1]);
            let len = polyline_length(&[a, b]);
            if walked + len >= target || seg + 2 == points.len() {
                let t = if len > 0.0 { ((target - walked) / len).clamp(0.0, 1.0) } else { 0.0 };
                x.extend((0..3).map(|i| a[i] + t * (b[i] - a[i])));
                break;
            }
            walked += len;
            seg += 1;
        }
    }
    x
}

/// Refines decision vector `x` of `problem` into a path (start … goal, mm). Returns the
/// optimiser's own path, shortcut, when refinement does not give a strictly clear, shorter
/// one. Checks `control`'s flag and `deadline` every 100 evaluations. One candidate of
/// [`super::refine_select::refine_candidates`], which also counts the evaluations.
pub fn refine(
    problem: &PointProblem,
    x: &[Real],
    options: &RefineOptions,
    control: &RunControl<'_>,
    deadline: Option<Instant>,
) -> Result<Vec<P3>, StopReason> {
    let original = problem.points(x);
    let mut evaluations = 0;
    refine_points(problem, &original, options, control, deadline, &mut evaluations)
}

/// The refinement of polyline `original` (start … goal, mm): shortcut, resample to
/// `options.points`, the gradient stage (at most `options.max_evaluations`, each one added to
/// `evaluations`), shortcut again; the result if strictly clear and shorter, else `original`
/// shortcut.
pub fn refine_points(
    problem: &PointProblem,
    original: &[P3],
    options: &RefineOptions,
    control: &RunControl<'_>,
    deadline: Option<Instant>,
    evaluations: &mut u64,
) -> Result<Vec<P3>, StopReason> {
    refine_stage(problem, original, options, control, deadline, evaluations).map(|(points, _)| points)
}

/// [`refine_points`], and whether its gradient stage converged before `options.max_evaluations`.
pub(crate) fn refine_stage(
    problem: &PointProblem,
    original: &[P3],
    options: &RefineOptions,
    control: &RunControl<'_>,
    deadline: Option<Instant>,
    evaluations: &mut u64,
) -> Result<(Vec<P3>, bool), StopReason> {
    let base = if strictly_clear(problem, original) { shortcut(problem, original) } else { original.to_vec() };
    let fine = problem.with_waypoints(options.points);
    let mut stage = Bfgs::new(&resample(&base, options.points), options.first_step);
    for e in 0..options.max_evaluations {
        if e % 100 == 0 {
            check(control, deadline)?;
        }
        stage.step(&fine);
        *evaluations += 1;
        if stage.converged() {
            break;
        }
    }
    let refined = fine.points(stage.point());
    let refined = if strictly_clear(problem, &refined) { shortcut(problem, &refined) } else { refined };
    let better = strictly_clear(problem, &refined)
        && (!strictly_clear(problem, &base) || polyline_length(&refined) < polyline_length(&base));
    Ok((if better { refined } else { base }, stage.converged()))
}

/// `Err` with the reason when `control`'s flag is raised or `deadline` has passed.
pub(crate) fn check(control: &RunControl<'_>, deadline: Option<Instant>) -> Result<(), StopReason> {
    if control.cancelled() {
        return Err(StopReason::Cancelled);
    }
    if deadline.is_some_and(|d| Instant::now() >= d) {
        return Err(StopReason::Deadline);
    }
    Ok(())
}
