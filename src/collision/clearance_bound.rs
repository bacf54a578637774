//! A lower bound on the clearance along a joint path, not a sampled value: the smallest
//! distance (less the clearance, self pairs included) over the straight joint motions between
//! consecutive waypoints, by branch and bound on the motion bound of [`super::certificate`].
//!
//! Along the motion `q(t) = q_a + t Δq` of an interval, every body point moves at most
//! `M = max_movement(Δq)` mm, so the clearance `c(t)` changes no faster than `M` per unit `t`
//! and `c(t) ≥ max(c_a − t M, c_b − (1 − t) M) ≥ (c_a + c_b − M) / 2`. The interval with the
//! smallest such bound is split at its middle (measured there) until every bound is within
//! [`TOLERANCE_MM`] of the smallest clearance measured, or [`MAX_SPLITS`] splits were made; the
//! smallest bound left is the answer, never above the true minimum.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::certificate::MotionBound;
use super::model::CollisionModel;
use crate::math::Real;

/// How far (mm) the bound may sit below the smallest measured clearance when the search ends.
pub const TOLERANCE_MM: Real = 0.05;
/// Most interval splits (one clearance measurement each) for one path.
pub const MAX_SPLITS: usize = 4096;

/// One interval `[t0, t1]` of edge `edge`, with the clearances at its ends and its bound.
struct Interval {
    edge: usize,
    t: (Real, Real),
    c: (Real, Real),
    bound: Real,
}

impl PartialEq for Interval {
    fn eq(&self, other: &Self) -> bool {
        self.bound.total_cmp(&other.bound) == Ordering::Equal
    }
}
impl Eq for Interval {}
impl PartialOrd for Interval {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Interval {
    /// The smallest bound first out of a max-heap.
    fn cmp(&self, other: &Self) -> Ordering {
        other.bound.total_cmp(&self.bound)
    }
}

/// Lower bound of the clearance over an interval with end clearances `c` and movement `m` (mm).
fn interval_bound(c: (Real, Real), m: Real) -> Real {
    (0.5 * (c.0 + c.1 - m)).min(c.0).min(c.1)
}

/// A lower bound (mm) on the clearance of `model` along the straight joint motions between
/// consecutive `joints` (rad); `None` when the model has nothing to measure.
pub fn min_clearance_bound(model: &CollisionModel, joints: &[Vec<Real>]) -> Option<Real> {
    let clearance = |q: &[Real]| model.smallest_distance(q);
    let at_waypoints: Vec<Real> = joints.iter().map(|q| clearance(q)).collect::<Option<_>>()?;
    let mut measured = at_waypoints.iter().copied().fold(Real::INFINITY, Real::min);
    let bound = MotionBound::for_model(model);
    let deltas: Vec<Vec<Real>> =
        joints.windows(2).map(|w| w[1].iter().zip(&w[0]).map(|(b, a)| b - a).collect()).collect();
    let movement = |edge: usize, span: Real| span * bound.max_movement(&deltas[edge]);
    let mut heap: BinaryHeap<Interval> = (0..deltas.len())
        .map(|edge| {
            let c = (at_waypoints[edge], at_waypoints[edge + 1]);
            Interval { edge, t: (0.0, 1.0), c, bound: interval_bound(c, movement(edge, 1.0)) }
        })
        .collect();
    let mut q = vec![0.0; joints.first().map_or(0, Vec::len)];
    for _ in 0..MAX_SPLITS {
        let Some(worst) = heap.pop() else { break };
        if worst.bound >= measured - TOLERANCE_MM {
            heap.push(worst);
            break;
        }
        let mid = 0.5 * (worst.t.0 + worst.t.1);
        let start = &joints[worst.edge];
        for ((x, a), d) in q.iter_mut().zip(start).zip(&deltas[worst.edge]) {
            *x = a + mid * d;
        }
        let c_mid = clearance(&q)?;
        measured = measured.min(c_mid);
        let half = movement(worst.edge, 0.5 * (worst.t.1 - worst.t.0));
        for (t, c) in [((worst.t.0, mid), (worst.c.0, c_mid)), ((mid, worst.t.1), (c_mid, worst.c.1))] {
            heap.push(Interval { edge: worst.edge, t, c, bound: interval_bound(c, half) });
        }
    }
    let lowest = heap.peek().map_or(measured, |i| i.bound);
    Some(lowest.min(measured))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Sphere;
    use crate::kinematics::ArmSpec;

    #[test]
    fn the_bound_never_exceeds_a_dense_sampling_and_comes_within_the_tolerance() {
        let arm = ArmSpec::paper();
        let spheres = [Sphere { center: [300.0, 200.0, 400.0], radius: 80.0 }];
        let model = CollisionModel::for_arm(&arm, &spheres, 0.0, false);
        let joints = vec![vec![0.0, -0.5, 0.8, 0.0, 0.6, 0.0], vec![1.2, -0.9, 1.1, 0.4, 0.2, 0.3]];
        let bound = min_clearance_bound(&model, &joints).expect("a sphere to measure");
        // Independent: 20,001 samples along the edge.
        let dense = (0..=20_000)
            .map(|k| {
                let t = k as Real / 20_000.0;
                let q: Vec<Real> = joints[0].iter().zip(&joints[1]).map(|(a, b)| a + t * (b - a)).collect();
                model.closest_contact(&q).expect("measured").distance()
            })
            .fold(Real::INFINITY, Real::min);
        assert!(bound <= dense + 1e-9, "bound {bound} above the dense minimum {dense}");
        assert!(bound >= dense - 2.0 * TOLERANCE_MM, "bound {bound} far below the dense minimum {dense}");
    }
}
