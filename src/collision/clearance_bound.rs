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

/// One interval `[t0, t1]` of edge `edge`: the measurements at its ends (indices into
/// [`Measured`]), each group's bound and the smallest of them (mm).
struct Interval {
    edge: usize,
    t: (Real, Real),
    ends: (usize, usize),
    groups: Vec<Real>,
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

    /// The mask measuring the groups marked in `active`, when the groups can be measured alone.
    fn mask(&self, model: &CollisionModel, active: &[bool]) -> Option<RowMask> {
        let parts = self.parts.as_ref()?;
        let r = model.robot_bodies()?;
        let mut mask = RowMask { links: vec![false; r.groups.len()], blocks: vec![false; r.pair_blocks.len()] };
        for (part, on) in parts.iter().zip(active) {
            match part {
                Ok(k) => mask.links[*k] = *on,
                Err(k) => mask.blocks[*k] = *on,
            }
        }
        Some(mask)
    }
}

/// The configurations measured so far: per measurement, each group's clearance (mm; NaN for a
/// group not measured there).
struct Measured<'m> {
    model: &'m CollisionModel,
    groups: RowGroups,
    values: Vec<Real>,
    /// Below this (mm), the smallest row is the exact smallest distance.
    exact_below: Real,
    pts: Vec<Vector>,
    clear: Clearances,
}

impl Measured<'_> {
    /// Measures the groups marked in `active` (all without it) at `q` (rad): the
    /// measurement's index and the exact smallest clearance (mm) of the groups measured, or,
    /// when that is not known exactly, of the configuration; `None` when the model has nothing
    /// to measure.
    fn measure(&mut self, q: &[Real], active: Option<&[bool]>) -> Option<(usize, Real)> {
        let mask = active.and_then(|a| self.groups.mask(self.model, a));
        match &mask {
            Some(m) => self.model.marked_clearances_into(q, &mut self.pts, m, &mut self.clear),
            None => self.model.clearances_into(q, &mut self.pts, &mut self.clear),
        }
        let (body, pair) = (&self.clear.capsule, &self.clear.pair);
        let row = |k: usize| if k < body.len() { body[k] } else { pair[k - body.len()] };
        let index = self.values.len() / self.groups.ranges.len().max(1);
        let mut smallest = Real::INFINITY;
        for (g, &(a, b)) in self.groups.ranges.iter().enumerate() {
            let value = if mask.is_none() || active.is_some_and(|on| on[g]) {
                let v = (a..b).map(row).fold(Real::INFINITY, Real::min);
                smallest = smallest.min(v);
                v
            } else {
                Real::NAN
            };
            self.values.push(value);
        }
        let exact = if smallest < self.exact_below { Some(smallest) } else { self.model.smallest_distance(q) };
        exact.map(|e| (index, e))
    }

    fn at(&self, index: usize, group: usize) -> Real {
        self.values[index * self.groups.ranges.len() + group]
    }

    /// Per group, the bound (mm) over an interval of `span` between measurements `ends` whose
    /// groups move at most `moved` (mm) over the whole edge, never below `parent`'s.
    fn bounds(&self, ends: (usize, usize), moved: &[Real], span: Real, parent: Option<&[Real]>) -> Vec<Real> {
        (0..self.groups.ranges.len())
            .map(|g| {
                let (ca, cb) = (self.at(ends.0, g), self.at(ends.1, g));
                let own = (0.5 * (ca + cb - span * moved[g])).min(ca).min(cb);
                match parent {
                    Some(p) if own.is_nan() => p[g],
                    Some(p) => own.max(p[g]),
                    None => own,
                }
            })
            .collect()
    }
}

/// The smallest of `bounds` (mm).
fn lowest(bounds: &[Real]) -> Real {
    bounds.iter().copied().fold(Real::INFINITY, Real::min)
}

/// A lower bound (mm) on the clearance of `model` along the straight joint motions between
/// consecutive `joints` (rad); `None` when the model has nothing to measure.
pub fn min_clearance_bound(model: &CollisionModel, joints: &[Vec<Real>]) -> Option<Real> {
    let bound = MotionBound::for_model(model);
    let groups = RowGroups::new(model, &RowRates::new(model, &bound));
    let mut measured = Measured {
        model,
        groups,
        values: Vec::new(),
        exact_below: model.clearances_exact_below(),
        pts: Vec::new(),
        clear: Clearances::default(),
    };
    let mut smallest = Real::INFINITY;
    let mut at_waypoints = Vec::with_capacity(joints.len());
    for q in joints {
        let (index, c) = measured.measure(q, None)?;
        smallest = smallest.min(c);
        at_waypoints.push(index);
    }
    let deltas: Vec<Vec<Real>> =
        joints.windows(2).map(|w| w[1].iter().zip(&w[0]).map(|(b, a)| b - a).collect()).collect();
    let moved: Vec<Vec<Real>> = deltas.iter().map(|d| measured.groups.movements(d)).collect();
    let mut heap: BinaryHeap<Interval> = (0..deltas.len())
        .map(|edge| {
            let ends = (at_waypoints[edge], at_waypoints[edge + 1]);
            let groups = measured.bounds(ends, &moved[edge], 1.0, None);
            Interval { edge, t: (0.0, 1.0), ends, bound: lowest(&groups), groups }
        })
        .collect();
    let mut q = vec![0.0; joints.first().map_or(0, Vec::len)];
    for _ in 0..MAX_SPLITS {
        let Some(worst) = heap.pop() else { break };
        if worst.bound >= smallest - TOLERANCE_MM {
            heap.push(worst);
            break;
        }
        let mid = 0.5 * (worst.t.0 + worst.t.1);
        for ((x, a), d) in q.iter_mut().zip(&joints[worst.edge]).zip(&deltas[worst.edge]) {
            *x = a + mid * d;
        }
        // A group whose bound is already within the tolerance stays so in every part of the
        // interval (the bounds only rise, the smallest measured only falls): it is not measured.
        let active: Vec<bool> = worst.groups.iter().map(|b| *b < smallest - TOLERANCE_MM).collect();
        let (middle, c_mid) = measured.measure(&q, Some(&active))?;
        smallest = smallest.min(c_mid);
        let half = 0.5 * (worst.t.1 - worst.t.0);
        for (t, ends) in [((worst.t.0, mid), (worst.ends.0, middle)), ((mid, worst.t.1), (middle, worst.ends.1))] {
            let groups = measured.bounds(ends, &moved[worst.edge], half, Some(&worst.groups));
            heap.push(Interval { edge: worst.edge, t, ends, bound: lowest(&groups), groups });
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
