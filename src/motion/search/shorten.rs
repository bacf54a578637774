//! Shortening a joint path: random shortcuts between points anywhere on the path, then greedy
//! vertex-to-vertex shortcuts. With [`EdgeTest::Certified`] every new edge is certified by
//! [`crate::collision::certificate::certify_edge`] (after the discrete pre-check of [`crate::collision::precheck`]);
//! the pieces kept are sub-motions of certified edges, so a certified path stays certified.
//! With [`EdgeTest::Discrete`] a new edge is taken on the pre-check alone, and the caller
//! certifies the result (the few edges that survive) once at the end.

use std::time::Instant;

use rand::RngExt;
use rand::rngs::StdRng;

use crate::collision::certificate::MotionBound;
use crate::collision::model::CollisionModel;
use crate::collision::precheck::{PrecheckScratch, blocked_at_a_sample, edge_is_free};
use crate::math::Real;

/// Random shortcut attempts per run.
pub const RANDOM_ATTEMPTS: usize = 24;
/// A shortcut is kept only when it saves more than this (rad).
const MIN_SAVING: Real = 1e-9;

/// How a shortcut's straight motion is accepted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeTest {
    /// Certified free (the continuous certificate, after the pre-check).
    Certified,
    /// No collision at the pre-check's discrete samples; the result still needs certifying.
    Discrete,
}

impl EdgeTest {
    /// True when the straight motion `qa → qb` (rad) passes this test.
    fn passes(
        self,
        model: &CollisionModel,
        bound: &MotionBound,
        qa: &[Real],
        qb: &[Real],
        scratch: &mut PrecheckScratch,
    ) -> bool {
        match self {
            EdgeTest::Certified => edge_is_free(model, bound, qa, qb, scratch),
            EdgeTest::Discrete => !blocked_at_a_sample(model, bound, qa, qb, scratch),
        }
    }
}

/// What shortening did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShortenStats {
    /// Straight motions given to the certificate.
    pub edges_checked: usize,
    /// Shortcuts kept.
    pub accepted: usize,
    /// Joint-space length before (rad).
    pub length_before: Real,
    /// Joint-space length after (rad).
    pub length_after: Real,
    /// Wall-clock time (ms).
    pub ms: Real,
}

/// Euclidean joint distance between `a` and `b` (rad).
pub fn joint_distance(a: &[Real], b: &[Real]) -> Real {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<Real>().sqrt()
}

/// Joint-space length of `path`: the sum of per-segment Euclidean norms (rad), MotionBenchMaker's
/// path-length figure.
pub fn joint_length(path: &[Vec<Real>]) -> Real {
    path.windows(2).map(|w| joint_distance(&w[0], &w[1])).sum()
}

/// The point at arc length `s` (rad) along `path` and the index of the edge it lies on.
fn point_at(path: &[Vec<Real>], cumulative: &[Real], s: Real) -> (usize, Vec<Real>) {
    let e = cumulative.partition_point(|&c| c <= s).saturating_sub(1).min(path.len() - 2);
    let len = cumulative[e + 1] - cumulative[e];
    let t = if len > 0.0 { ((s - cumulative[e]) / len).clamp(0.0, 1.0) } else { 0.0 };
    (e, path[e].iter().zip(&path[e + 1]).map(|(a, b)| a + t * (b - a)).collect())
}

/// Random shortcutting: [`RANDOM_ATTEMPTS`] times, two arc-length positions on different edges are
/// drawn from `rng`; the straight motion between them replaces the stretch in between when it
/// passes `test` and is shorter. Stops early at `deadline`.
pub fn random_shortcut(
    model: &CollisionModel,
    bound: &MotionBound,
    test: EdgeTest,
    path: &[Vec<Real>],
    rng: &mut StdRng,
    deadline: Option<Instant>,
    stats: &mut ShortenStats,
) -> Vec<Vec<Real>> {
    let mut path = path.to_vec();
    let mut scratch = PrecheckScratch::default();
    let mut cumulative = Vec::new();
    for _ in 0..RANDOM_ATTEMPTS {
        if path.len() < 3 || deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        cumulative.clear();
        cumulative.push(0.0);
        for w in path.windows(2) {
            cumulative.push(cumulative[cumulative.len() - 1] + joint_distance(&w[0], &w[1]));
        }
        let total = cumulative[cumulative.len() - 1];
        let (mut s1, mut s2) = (rng.random_range(0.0..=total), rng.random_range(0.0..=total));
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let (e1, q1) = point_at(&path, &cumulative, s1);
        let (e2, q2) = point_at(&path, &cumulative, s2);
        if e1 == e2 || joint_distance(&q1, &q2) + MIN_SAVING >= s2 - s1 {
            continue;
        }
        stats.edges_checked += 1;
        if !test.passes(model, bound, &q1, &q2, &mut scratch) {
            continue;
        }
        stats.accepted += 1;
        let mut next = path[..=e1].to_vec();
        for q in [q1, q2] {
            if joint_distance(&q, &next[next.len() - 1]) > MIN_SAVING {
                next.push(q);
            }
        }
        for q in &path[e2 + 1..] {
            if joint_distance(q, &next[next.len() - 1]) > MIN_SAVING {
                next.push(q.clone());
            }
        }
        path = next;
    }
    path
}

/// Greedy shortcutting: from each kept vertex, jump to the farthest later vertex reachable by a
/// straight motion that passes `test`.
pub fn greedy_shortcut(
    model: &CollisionModel,
    bound: &MotionBound,
    test: EdgeTest,
    path: &[Vec<Real>],
    stats: &mut ShortenStats,
) -> Vec<Vec<Real>> {
    let mut scratch = PrecheckScratch::default();
    let mut out = vec![path[0].clone()];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut next = i + 1;
        for j in (i + 2..path.len()).rev() {
            stats.edges_checked += 1;
            if test.passes(model, bound, &path[i], &path[j], &mut scratch) {
                stats.accepted += 1;
                next = j;
                break;
            }
        }
        out.push(path[next].clone());
        i = next;
    }
    out
}

/// Greedy, random, then greedy shortcutting of `path`, drawing from `rng`, new edges taken by
/// `test`.
pub fn shorten(
    model: &CollisionModel,
    bound: &MotionBound,
    test: EdgeTest,
    path: &[Vec<Real>],
    rng: &mut StdRng,
    deadline: Option<Instant>,
) -> (Vec<Vec<Real>>, ShortenStats) {
    let began = Instant::now();
    let mut stats = ShortenStats { length_before: joint_length(path), ..ShortenStats::default() };
    let greedy = greedy_shortcut(model, bound, test, path, &mut stats);
    let random = random_shortcut(model, bound, test, &greedy, rng, deadline, &mut stats);
    let out = greedy_shortcut(model, bound, test, &random, &mut stats);
    stats.length_after = joint_length(&out);
    stats.ms = began.elapsed().as_secs_f64() * 1e3;
    (out, stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::ArmSpec;
    use rand::SeedableRng;

    #[test]
    fn a_detour_in_free_space_becomes_the_straight_motion() {
        let arm = ArmSpec::paper();
        let model = CollisionModel::new(&arm, &[], 0.0);
        let bound = MotionBound::new(&arm);
        let path = vec![vec![0.0; 6], vec![0.5, 0.5, 0.0, 0.0, 0.0, 0.0], vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0]];
        let mut rng = StdRng::seed_from_u64(3);
        let (out, stats) = shorten(&model, &bound, EdgeTest::Certified, &path, &mut rng, None);
        assert_eq!(out, vec![path[0].clone(), path[2].clone()]);
        assert!((stats.length_before - 2.0 * 0.5_f64.hypot(0.5)).abs() < 1e-12);
        assert!((stats.length_after - 1.0).abs() < 1e-12);
    }

    #[test]
    fn point_at_interpolates_along_the_edge() {
        let path = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 2.0]];
        let cumulative = [0.0, 1.0, 3.0];
        assert_eq!(point_at(&path, &cumulative, 0.25), (0, vec![0.25, 0.0]));
        assert_eq!(point_at(&path, &cumulative, 2.0), (1, vec![1.0, 1.0]));
        assert_eq!(point_at(&path, &cumulative, 3.0), (1, vec![1.0, 2.0]));
    }
}
