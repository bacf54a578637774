//! A lower bound on the clearance along a joint path, not a sampled value: the smallest
//! distance (less the clearance, self pairs included) over the straight joint motions between
//! consecutive waypoints, by branch and bound on the motion bounds of [`super::certificate`].
//!
//! The model's clearance rows (one per body, one per self pair) are gathered into groups: a
//! link's bodies, a link pair's pairs (for a D-H arm, every row alone). A group's clearance
//! `c_g` is the smallest of its rows, and along the motion `q(t) = q_a + t Δq` of an interval it
//! changes no faster than `M_g = Σ_j R_{g,j} |Δq_j|` per unit `t`, with `R_{g,j}` the largest
//! rate of its rows (a pair counts only the joints between its links, so a rigid pair keeps its
//! distance). Hence `c_g(t) ≥ max(c_{g,a} − t M_g, c_{g,b} − (1 − t) M_g) ≥ (c_{g,a} + c_{g,b} − M_g) / 2`,
//! and the interval's bound is the smallest over the groups. Measured clearances that are lower
//! bounds (a culled solid's gap) serve as well as exact ones. The interval with the smallest
//! bound is split at its middle (measured there) until every bound is within [`TOLERANCE_MM`] of
//! the smallest clearance measured (exact: the general query where the rows are only lower
//! bounds), or [`MAX_SPLITS`] splits were made; the smallest bound left is the answer, never
//! above the true minimum.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use parry3d_f64::math::Vector;

use super::certificate::{MotionBound, RowRates};
use super::fast::RowMask;
use super::model::{Clearances, CollisionModel};
use crate::math::Real;

/// How far (mm) the bound may sit below the smallest measured clearance when the search ends.
pub const TOLERANCE_MM: Real = 0.05;
/// Most interval splits (one clearance measurement each) for one path.
pub const MAX_SPLITS: usize = 4096;

/// One group still open on an interval: its index, its clearances at the interval's ends and
/// its bound over the interval (mm).
#[derive(Clone, Copy)]
struct Open {
    group: usize,
    ends: (Real, Real),
    bound: Real,
}

/// One interval `[t0, t1]` of edge `edge`: the groups whose bound may still fall short of the
/// tolerance, the smallest bound of the others (`closed`), and the smallest of all (mm).
struct Interval {
    edge: usize,
    t: (Real, Real),
    open: Vec<Open>,
    closed: Real,
    bound: Real,
}

impl Interval {
    /// The interval with `open` groups (bounds computed) and the `closed` bound; the groups at
    /// or above `close_at` (mm) join `closed`.
    fn new(edge: usize, t: (Real, Real), mut open: Vec<Open>, mut closed: Real, close_at: Real) -> Self {
        open.retain(|o| {
            let keep = o.bound < close_at;
            if !keep {
                closed = closed.min(o.bound);
            }
            keep
        });
        let bound = open.iter().map(|o| o.bound).fold(closed, Real::min);
        Self { edge, t, open, closed, bound }
    }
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

/// The model's clearance rows (bodies, then self pairs) in groups, with each group's largest
/// rate per joint.
struct RowGroups {
    /// Per group, its rows: a contiguous range.
    ranges: Vec<(usize, usize)>,
    /// Per group, per joint, the largest rate of its rows (mm/rad), group-major.
    rates: Vec<Real>,
    dof: usize,
    /// For a ball robot, per group its link group (`Ok`) or pair block (`Err`): the groups
    /// can be measured alone.
    parts: Option<Vec<Result<usize, usize>>>,
}

impl RowGroups {
    fn new(model: &CollisionModel, rates: &RowRates) -> Self {
        let rows = rates.rows();
        let bodies = model.capsules().len();
        let proposed: Vec<((usize, usize), Result<usize, usize>)> = match model.robot_bodies() {
            Some(r) => r
                .groups
                .iter()
                .enumerate()
                .map(|(k, &g)| (g, Ok(k)))
                .chain(r.pair_blocks.iter().enumerate().map(|(k, b)| ((bodies + b.start, bodies + b.end), Err(k))))
                .filter(|((a, b), _)| a < b)
                .collect(),
            None => Vec::new(),
        };
        // Rows no range holds stand alone, so that every row is in exactly one group.
        let mut held = vec![false; rows];
        let mut ranges = Vec::with_capacity(proposed.len());
        let mut parts = Vec::with_capacity(proposed.len());
        for ((a, b), part) in proposed {
            if b <= rows && held[a..b].iter().all(|h| !h) {
                held[a..b].iter_mut().for_each(|h| *h = true);
                ranges.push((a, b));
                parts.push(part);
            }
        }
        let alone: Vec<(usize, usize)> = (0..rows).filter(|&k| !held[k]).map(|k| (k, k + 1)).collect();
        let parts = (model.has_row_mask() && alone.is_empty()).then_some(parts);
        ranges.extend(alone);
        let dof = model.dof();
        let rates = ranges
            .iter()
            .flat_map(|&(a, b)| (0..dof).map(move |j| rates.joint(j)[a..b].iter().copied().fold(0.0, Real::max)))
            .collect();
        Self { ranges, rates, dof, parts }
    }

    /// Per group, the movement (mm) along the straight motion by `dq` (rad).
    fn movements(&self, dq: &[Real]) -> Vec<Real> {
        self.rates.chunks(self.dof.max(1)).map(|r| r.iter().zip(dq).map(|(r, d)| r * d.abs()).sum()).collect()
    }
}

/// Measures groups of rows at configurations.
struct Probe<'m> {
    model: &'m CollisionModel,
    groups: RowGroups,
    /// Below this (mm), the smallest row is the exact smallest distance.
    exact_below: Real,
    /// For a ball robot, the link groups and pair blocks to measure (cleared after each use).
    mask: Option<RowMask>,
    pts: Vec<Vector>,
    clear: Clearances,
}

impl Probe<'_> {
    /// Measures `q` (rad): into `values`, the clearance (mm) of each group of `which` (every
    /// group when `None`), in that order; returns the exact smallest clearance of the groups
    /// measured, or, when that is not known exactly, of the configuration; `None` when the
    /// model has nothing to measure.
    fn measure(&mut self, q: &[Real], which: Option<&[Open]>, values: &mut Vec<Real>) -> Option<Real> {
        let masked = match (which, self.mask.as_mut(), self.groups.parts.as_ref()) {
            (Some(open), Some(mask), Some(parts)) => {
                for o in open {
                    match parts[o.group] {
                        Ok(k) => mask.links[k] = true,
                        Err(k) => mask.blocks[k] = true,
                    }
                }
                self.model.marked_clearances_into(q, &mut self.pts, mask, &mut self.clear);
                mask.links.fill(false);
                mask.blocks.fill(false);
                true
            }
            _ => false,
        };
        if !masked {
            self.model.clearances_into(q, &mut self.pts, &mut self.clear);
        }
        let (body, pair) = (&self.clear.capsule, &self.clear.pair);
        let row = |k: usize| if k < body.len() { body[k] } else { pair[k - body.len()] };
        let ranges = &self.groups.ranges;
        let value = |g: usize| (ranges[g].0..ranges[g].1).map(row).fold(Real::INFINITY, Real::min);
        values.clear();
        match which {
            Some(open) => values.extend(open.iter().map(|o| value(o.group))),
            None => values.extend((0..ranges.len()).map(value)),
        }
        let smallest = values.iter().copied().fold(Real::INFINITY, Real::min);
        if smallest < self.exact_below { Some(smallest) } else { self.model.smallest_distance(q) }
    }
}

/// The bound (mm) of a group with clearances `c` at an interval's ends that moves at most
/// `moved` (mm) over it.
fn group_bound(c: (Real, Real), moved: Real) -> Real {
    (0.5 * (c.0 + c.1 - moved)).min(c.0).min(c.1)
}

/// A lower bound (mm) on the clearance of `model` along the straight joint motions between
/// consecutive `joints` (rad); `None` when the model has nothing to measure.
pub fn min_clearance_bound(model: &CollisionModel, joints: &[Vec<Real>]) -> Option<Real> {
    let bound = MotionBound::for_model(model);
    let groups = RowGroups::new(model, &RowRates::new(model, &bound));
    let mask = groups
        .parts
        .as_ref()
        .and_then(|_| model.robot_bodies())
        .map(|r| RowMask { links: vec![false; r.groups.len()], blocks: vec![false; r.pair_blocks.len()] });
    let exact_below = model.clearances_exact_below();
    let mut probe = Probe { model, groups, exact_below, mask, pts: Vec::new(), clear: Clearances::default() };
    let mut smallest = Real::INFINITY;
    let mut at_waypoints = Vec::with_capacity(joints.len());
    let mut values = Vec::new();
    for q in joints {
        smallest = smallest.min(probe.measure(q, None, &mut values)?);
        at_waypoints.push(values.clone());
    }
    let deltas: Vec<Vec<Real>> =
        joints.windows(2).map(|w| w[1].iter().zip(&w[0]).map(|(b, a)| b - a).collect()).collect();
    let moved: Vec<Vec<Real>> = deltas.iter().map(|d| probe.groups.movements(d)).collect();
    let close_at = |smallest: Real| smallest - TOLERANCE_MM;
    let mut heap: BinaryHeap<Interval> = (0..deltas.len())
        .map(|edge| {
            let (a, b) = (&at_waypoints[edge], &at_waypoints[edge + 1]);
            let open = (0..a.len())
                .map(|group| {
                    let ends = (a[group], b[group]);
                    Open { group, ends, bound: group_bound(ends, moved[edge][group]) }
                })
                .collect();
            Interval::new(edge, (0.0, 1.0), open, Real::INFINITY, close_at(smallest))
        })
        .collect();
    let mut q = vec![0.0; joints.first().map_or(0, Vec::len)];
    for _ in 0..MAX_SPLITS {
        let Some(worst) = heap.pop() else { break };
        if worst.bound >= close_at(smallest) {
            heap.push(worst);
            break;
        }
        // A group whose bound is already within the tolerance stays so in every part of the
        // interval (the bounds only rise, the smallest measured only falls): it is closed, and
        // no longer measured.
        let worst = Interval::new(worst.edge, worst.t, worst.open, worst.closed, close_at(smallest));
        let mid = 0.5 * (worst.t.0 + worst.t.1);
        for ((x, a), d) in q.iter_mut().zip(&joints[worst.edge]).zip(&deltas[worst.edge]) {
            *x = a + mid * d;
        }
        smallest = smallest.min(probe.measure(&q, Some(&worst.open), &mut values)?);
        let half = 0.5 * (worst.t.1 - worst.t.0);
        let moved = &moved[worst.edge];
        for left in [true, false] {
            let open = worst
                .open
                .iter()
                .zip(&values)
                .map(|(o, &c)| {
                    let ends = if left { (o.ends.0, c) } else { (c, o.ends.1) };
                    // The parent's bound holds on each half too.
                    Open { group: o.group, ends, bound: group_bound(ends, half * moved[o.group]).max(o.bound) }
                })
                .collect();
            let t = if left { (worst.t.0, mid) } else { (mid, worst.t.1) };
            heap.push(Interval::new(worst.edge, t, open, worst.closed, close_at(smallest)));
        }
    }
    let lowest = heap.peek().map_or(smallest, |i| i.bound);
    Some(lowest.min(smallest))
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
