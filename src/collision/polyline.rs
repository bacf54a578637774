//! Certifying a densely sampled joint polyline (a trajectory's samples) by bisection over its
//! samples.
//!
//! **The bound.** Along consecutive straight motions `q_a → q_{a+1} → … → q_b`, every point of
//! capsule `s` stays within `Σ_i M_s(Δq_i)` (mm) of where it was at `q_a`: each straight motion
//! moves it at most `M_s` ([`super::certificate`]'s bound), and the distances add up along the
//! way. `M_s` is linear in the per-joint `|Δq_j|`, so the stretch's bound is `M_s` of the summed
//! per-joint movements `A_j = Σ_i |Δq_{i,j}|` (kept as prefix sums, so any stretch costs one
//! subtraction per joint).
//!
//! **Both ends.** A point of the stretch that has moved `S` from `q_a` is also within `A − S`
//! of `q_b`, so it cannot touch an obstacle when `c_a + c_b > M_s(A)`, as in the edge
//! certificate; self pairs alike with their relative rates. A stretch that fails the test is
//! split at its middle sample, which is measured; a stretch of one motion that fails is
//! certified on its own by [`certify_edge_reusing`]. Far from obstacles a trajectory of
//! thousands of samples is certified with a few measurements; near them about one per twice
//! the clearance of movement, as for the path's own edges. The verdict is as strict as the edge
//! certificate's: every motion between samples lies in a stretch certified by both its ends, or
//! is certified itself.

use parry3d_f64::math::Vector;

use super::certificate::{EdgeCheck, MotionBound, RowRates, Scratch, certify_edge_reusing};
use crate::collision::model::{Clearances, CollisionModel};
use crate::math::Real;

/// Rounding allowance: the summed movements are raised by this fraction, so a computed pass is
/// a pass in exact arithmetic.
const ROUNDING: Real = 1e-12;

/// The measured samples: per sample index, its clearance rows (capsules, then pairs, mm).
#[derive(Default)]
struct Measured {
    clear: Clearances,
    pts: Vec<Vector>,
    /// Row lists by slot, how many stretches still to check end at each, and the slots free
    /// for reuse.
    rows: Vec<Vec<Real>>,
    uses: Vec<usize>,
    free: Vec<usize>,
}

impl Measured {
    /// Measures `q` (rad): its slot and smallest clearance (mm).
    fn measure(&mut self, model: &CollisionModel, q: &[Real]) -> (usize, Real) {
        model.clearances_into(q, &mut self.pts, &mut self.clear);
        let slot = self.free.pop().unwrap_or_else(|| {
            self.rows.push(Vec::new());
            self.uses.push(0);
            self.rows.len() - 1
        });
        let rows = &mut self.rows[slot];
        rows.clear();
        rows.extend(self.clear.capsule.iter().chain(&self.clear.pair));
        (slot, self.clear.min())
    }

    /// `n` more stretches still to check end at `slot`.
    fn hold(&mut self, slot: usize, n: usize) {
        self.uses[slot] += n;
    }

    /// One stretch ending at `slot` is checked; the slot is free once none is left.
    fn done_with(&mut self, slot: usize) {
        self.uses[slot] -= 1;
        if self.uses[slot] == 0 {
            self.free.push(slot);
        }
    }
}

/// Certifies the joint polyline `points` (rad) as in the module doc; the first failing motion
/// found (its index and check), or the smallest clearance at the measured samples (mm).
pub fn certify_polyline<'p>(
    model: &CollisionModel,
    bound: &MotionBound,
    points: impl Iterator<Item = &'p [Real]>,
) -> Result<Real, (usize, EdgeCheck)> {
    let own;
    let bound = if bound.fits(model) {
        bound
    } else {
        own = MotionBound::for_model(model);
        &own
    };
    let points: Vec<&[Real]> = points.collect();
    let Some(last) = points.len().checked_sub(1) else { return Ok(Real::INFINITY) };
    if last == 0 {
        return Ok(Real::INFINITY);
    }
    let rates = RowRates::new(model, bound);
    let n = model.dof();
    // Per sample, per joint: the summed |Δq_j| from the first sample (rad).
    let mut prefix = vec![0.0; points.len() * n];
    for k in 1..points.len() {
        for j in 0..n {
            prefix[k * n + j] = prefix[(k - 1) * n + j] + (points[k][j] - points[k - 1][j]).abs();
        }
    }
    let mut measured = Measured::default();
    let mut scratch = Scratch::default();
    let mut moved = vec![0.0; n];
    let (mut both, mut slack) = (Vec::new(), Vec::new());
    let mut min = Real::INFINITY;
    let mut ends = [(0, 0); 2];
    for (end, k) in ends.iter_mut().zip([0, last]) {
        let (slot, c) = measured.measure(model, points[k]);
        if c <= 0.0 {
            return Err((k.min(last - 1), EdgeCheck::Collision { t: if k == 0 { 0.0 } else { 1.0 }, clearance: c }));
        }
        min = min.min(c);
        *end = (k, slot);
    }
    // Stretches (first sample, its slot, last sample, its slot); the left half on top.
    let mut stack = vec![(ends[0].0, ends[0].1, ends[1].0, ends[1].1)];
    measured.hold(ends[0].1, 1);
    measured.hold(ends[1].1, 1);
    while let Some((a, sa, b, sb)) = stack.pop() {
        for (m, (pb, pa)) in moved.iter_mut().zip(prefix[b * n..(b + 1) * n].iter().zip(&prefix[a * n..(a + 1) * n])) {
            *m = (pb - pa) * (1.0 + ROUNDING);
        }
        both.clear();
        both.extend(measured.rows[sa].iter().zip(&measured.rows[sb]).map(|(x, y)| x + y));
        rates.slack_into(&both, &moved, &mut slack);
        let certified = slack.iter().all(|s| *s > 0.0);
        if !certified {
            if b == a + 1 {
                match certify_edge_reusing(model, bound, points[a], points[b], &mut scratch) {
                    EdgeCheck::Free { min_clearance, .. } => min = min.min(min_clearance),
                    check => return Err((a, check)),
                }
            } else {
                let mid = a + (b - a) / 2;
                let (sm, c) = measured.measure(model, points[mid]);
                if c <= 0.0 {
                    return Err((mid - 1, EdgeCheck::Collision { t: 1.0, clearance: c }));
                }
                min = min.min(c);
                // The halves take over the stretch's ends and share the middle.
                measured.hold(sm, 2);
                stack.push((mid, sm, b, sb));
                stack.push((a, sa, mid, sm));
                continue;
            }
        }
        measured.done_with(sa);
        measured.done_with(sb);
    }
    Ok(min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Sphere;
    use crate::kinematics::ArmSpec;

    /// `n + 1` evenly spaced samples of the straight motion `qa → qb`.
    fn samples(qa: &[Real], qb: &[Real], n: usize) -> Vec<Vec<Real>> {
        (0..=n).map(|i| qa.iter().zip(qb).map(|(a, b)| a + (b - a) * i as Real / n as Real).collect()).collect()
    }

    #[test]
    fn agrees_with_the_edge_by_edge_certificate() {
        let arm = ArmSpec::paper();
        let qa = vec![0.0, -0.3, 0.6, 0.0, 1.0, 0.0];
        let mut on_arc = qa.clone();
        on_arc[0] = 1.0;
        let tool = CollisionModel::new(&arm, &[], 0.0).tool_point(&on_arc, &mut Vec::new());
        let sphere = Sphere { center: [tool.x, tool.y, tool.z], radius: 60.0 };
        let model = CollisionModel::new(&arm, &[sphere], 0.0);
        let bound = MotionBound::new(&arm);
        let mut blocked = 0;
        for k in 0..16 {
            let mut qb = qa.clone();
            qb[0] = -1.5 + 0.25 * k as Real;
            let path = samples(&qa, &qb, 200);
            let plain = super::super::certificate::certify_path(&model, &bound, &path);
            let bisected = certify_polyline(&model, &bound, path.iter().map(Vec::as_slice));
            assert_eq!(plain.is_ok(), bisected.is_ok(), "k={k}: {plain:?} vs {bisected:?}");
            if let (Ok(a), Ok(b)) = (plain, bisected) {
                assert!(b >= a, "the bisected minimum is over fewer samples: {b} < {a}");
            }
            blocked += usize::from(plain.is_err());
        }
        assert!(blocked > 0, "the sphere blocks no motion: the test checks nothing");
    }

    #[test]
    fn a_single_point_is_trivially_certified() {
        let arm = ArmSpec::paper();
        let model = CollisionModel::new(&arm, &[], 0.0);
        let q = vec![0.0; 6];
        assert_eq!(
            certify_polyline(&model, &MotionBound::new(&arm), std::iter::once(q.as_slice())),
            Ok(Real::INFINITY)
        );
    }
}
