//! Choosing the class before refining: the optimiser's best path can sit on the wrong side of
//! a sphere, a local optimum that refinement cannot leave. So several distinct candidates (a
//! flock's memories, detours around the line's middle and the straight line itself) each get a
//! short, coarse gradient stage; the best few are refined fully
//! ([`super::refine::refine_points`]), more when none of them comes out clear, and the
//! shortest strictly clear result wins. Every evaluation is counted.

use std::time::Instant;

use super::polish::Bfgs;
use super::refine::{
    RefineOptions, check, polyline_length, refine_points, refine_stage, resample, shortcut, strictly_clear,
};
use super::{Objective, PointProblem, RunControl, StopReason};
use crate::geometry::segment_sphere::P3;
use crate::math::Real;

/// How candidates are chosen and compared; [`SelectOptions::default`] is what plans use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelectOptions {
    /// Most candidates given a coarse stage (default 16).
    pub max_candidates: usize,
    /// Two candidates are distinct when their paths, resampled to 8 points by arc length,
    /// differ by more than this somewhere (mm, default 20).
    pub distinct: Real,
    /// A candidate is considered only if its objective is within this share above the best's
    /// (default 1).
    pub slack: Real,
    /// Interior points of the coarse stage (default 12).
    pub coarse_points: usize,
    /// Most evaluations of one candidate's coarse stage (default 300).
    pub coarse_evaluations: usize,
    /// Candidates refined fully, best coarse value first (default 5).
    pub finalists: usize,
    /// Detour candidates added to the flock's: start → one point → goal, the point on the
    /// start–goal line at one of `detour_stations`, pushed off it by 1.5 × the largest radius
    /// (a solid's bounding radius) plus clearance in this many directions evenly spaced around
    /// it (default 16 per station; 0 for none).
    pub detours: usize,
    /// Points along the start–goal line the detours leave from, evenly spaced: station `k` of
    /// `n` at fraction `k / (n + 1)` (default 3: a quarter, half and three quarters of the
    /// way; 1 is the middle only). Among solids, the shortest class can pass an obstacle
    /// near either end on a side no middle detour leads to.
    pub detour_stations: usize,
    /// Adds the straight start–goal line as a candidate (default true), always refined fully
    /// beside the `finalists`: its gradient stages push it out of the obstacles it crosses,
    /// into the class that threads closest to the line, the one a flock's few waypoints rarely
    /// find among clutter.
    pub straight_line: bool,
    /// When the winner's gradient stage stopped on its evaluation cap rather than converging,
    /// it is refined again from its result with at most this many evaluations (default 6,000;
    /// 0 for none). Among many contacts (clutter) 2,000 leave it up to 0.3 % long.
    pub final_evaluations: usize,
}

impl Default for SelectOptions {
    fn default() -> Self {
        Self {
            max_candidates: 16,
            distinct: 20.0,
            slack: 1.0,
            coarse_points: 12,
            coarse_evaluations: 300,
            finalists: 5,
            detours: 16,
            detour_stations: 3,
            straight_line: true,
            final_evaluations: 6_000,
        }
    }
}

/// A refined path and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// The path, start … goal (mm).
    pub points: Vec<P3>,
    /// Objective evaluations spent on refinement (candidate scoring, coarse and fine stages).
    pub evaluations: u64,
    /// Distinct candidates given a coarse stage.
    pub candidates: usize,
}

/// Refines the best of `candidates` (decision vectors of `problem`, best first; at least one)
/// into the shortest strictly clear path it can find: picks distinct candidates, runs a coarse
/// stage on each, refines the best `finalists` fully, and the winner further when its stage
/// was cut off by the cap (`final_evaluations`). Falls back to what
/// [`super::refine::refine`] gives on the first candidate.
pub fn refine_candidates(
    problem: &PointProblem,
    candidates: &[Vec<Real>],
    options: &RefineOptions,
    select: &SelectOptions,
    control: &RunControl<'_>,
    deadline: Option<Instant>,
) -> Result<Refined, StopReason> {
    let mut evaluations = 0u64;
    let mut picked = pick_distinct(problem, candidates, select, &mut evaluations);
    picked.extend(detours(problem, select.detours, select.detour_stations));
    let straight = select.straight_line.then_some(picked.len());
    if straight.is_some() {
        picked.push(vec![problem.start(), problem.goal()]);
    }
    let coarse = problem.with_waypoints(select.coarse_points);
    let mut scored: Vec<(Real, Vec<P3>)> = Vec::with_capacity(picked.len());
    for original in &picked {
        check(control, deadline)?;
        let base = if strictly_clear(problem, original) { shortcut(problem, original) } else { original.clone() };
        let mut stage = Bfgs::new(&resample(&base, select.coarse_points), options.first_step);
        for _ in 0..select.coarse_evaluations {
            stage.step(&coarse);
            evaluations += 1;
            if stage.converged() {
                break;
            }
        }
        scored.push((stage.value(), coarse.points(stage.point())));
    }
    // Stable: equal values keep the candidates' order.
    let mut order: Vec<usize> = (0..scored.len()).collect();
    order.sort_by(|&a, &b| scored[a].0.total_cmp(&scored[b].0));
    // The straight line's class is refined in any case, beside the best `finalists` of the
    // others (its coarse value can beat a shorter class's at 12 points); when none comes out
    // clear, the next ones in turn until one does.
    let usable = |p: &[P3]| within_bounds(problem, p) && strictly_clear(problem, p);
    let mut results = Vec::new();
    if let Some(k) = straight {
        results.push(refine_stage(problem, &scored[k].1, options, control, deadline, &mut evaluations)?);
    }
    for (rank, &i) in order.iter().filter(|&&i| Some(i) != straight).enumerate() {
        if rank >= select.finalists.max(1) && results.iter().any(|(p, _): &(Vec<P3>, bool)| usable(p)) {
            break;
        }
        results.push(refine_stage(problem, &scored[i].1, options, control, deadline, &mut evaluations)?);
    }
    // The first candidate's own refinement is the fallback when no candidate is clear.
    let clear_best = results
        .iter()
        .filter(|(p, _)| usable(p))
        .min_by(|(a, _), (b, _)| polyline_length(a).total_cmp(&polyline_length(b)))
        .cloned();
    let points = match clear_best {
        Some((p, true)) => p,
        Some((p, false)) if select.final_evaluations > 0 => {
            let more = RefineOptions { max_evaluations: select.final_evaluations, ..*options };
            let again = refine_points(problem, &p, &more, control, deadline, &mut evaluations)?;
            if within_bounds(problem, &again) { again } else { p }
        }
        Some((p, false)) => p,
        None => refine_points(problem, &problem.points(&candidates[0]), options, control, deadline, &mut evaluations)?,
    };
    Ok(Refined { points, evaluations, candidates: picked.len() })
}

/// `count` polylines start → via → goal per station, `via` the station's point of the
/// start–goal line (station `k` of `stations` at fraction `k / (stations + 1)`) pushed off it by
/// 1.5 × (largest radius or solid bounding radius + clearance) in `count` directions evenly
/// spaced around it.
fn detours(problem: &PointProblem, count: usize, stations: usize) -> Vec<Vec<P3>> {
    let (s, g) = (problem.start(), problem.goal());
    let d: P3 = [g[0] - s[0], g[1] - s[1], g[2] - s[2]];
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let radii = problem.spheres().iter().map(|o| o.radius);
    let Some(largest) = radii.chain(problem.solids().all().iter().map(|s| s.bounding_radius())).reduce(Real::max)
    else {
        return Vec::new();
    };
    if len == 0.0 || count == 0 {
        return Vec::new();
    }
    let u = d.map(|v| v / len);
    let helper: P3 = if u[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let cross =
        |a: &P3, b: &P3| -> P3 { [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]] };
    let v = cross(&u, &helper);
    let vn = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let v = v.map(|c| c / vn);
    let w = cross(&u, &v);
    let offset = 1.5 * (largest + problem.clearance());
    // The middle station first, so that one station gives the middle detours alone.
    let mut fractions: Vec<Real> = (1..=stations).map(|k| k as Real / (stations + 1) as Real).collect();
    fractions.sort_by(|a, b| (a - 0.5).abs().total_cmp(&(b - 0.5).abs()));
    let mut out = Vec::with_capacity(count * stations);
    for f in fractions {
        for k in 0..count {
            let phi = k as Real * std::f64::consts::TAU / count as Real;
            let via: P3 = std::array::from_fn(|i| {
                let on_line = if f == 0.5 { 0.5 * (s[i] + g[i]) } else { s[i] + f * (g[i] - s[i]) };
                on_line + offset * (phi.cos() * v[i] + phi.sin() * w[i])
            });
            let path = vec![s, via, g];
            if within_bounds(problem, &path) {
                out.push(path);
            }
        }
    }
    out
}

/// True when every point of `path` lies in the problem's search box (1 µm of slack): a
/// refined path never leaves the box the request set.
fn within_bounds(problem: &PointProblem, path: &[P3]) -> bool {
    const SLACK_MM: Real = 1e-3;
    let (min, max) = problem.bounds();
    path.iter().all(|p| (0..3).all(|i| p[i] >= min[i] - SLACK_MM && p[i] <= max[i] + SLACK_MM))
}

/// Up to `max_candidates` polylines from `candidates`, best first, each within `slack` of the
/// best objective and farther than `distinct` from every one picked before it. Scoring a
/// candidate costs one evaluation, added to `evaluations`.
fn pick_distinct(
    problem: &PointProblem,
    candidates: &[Vec<Real>],
    select: &SelectOptions,
    evaluations: &mut u64,
) -> Vec<Vec<P3>> {
    let mut picked: Vec<Vec<P3>> = Vec::new();
    let mut shapes: Vec<Vec<Real>> = Vec::new();
    let mut limit = Real::INFINITY;
    for c in candidates {
        if picked.len() >= select.max_candidates.max(1) {
            break;
        }
        let value = problem.value(c);
        *evaluations += 1;
        if picked.is_empty() {
            limit = if value.is_finite() { value * (1.0 + select.slack) } else { Real::INFINITY };
        } else if value.is_nan() || value > limit {
            continue;
        }
        let points = problem.points(c);
        let shape = resample(&points, 8);
        let far = |s: &Vec<Real>| {
            s.chunks_exact(3)
                .zip(shape.chunks_exact(3))
                .any(|(a, b)| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<Real>() > select.distinct * select.distinct)
        };
        if shapes.iter().all(far) {
            shapes.push(shape);
            picked.push(points);
        }
    }
    picked
}
