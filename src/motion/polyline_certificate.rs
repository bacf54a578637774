//! Certifying a densely sampled joint polyline (a trajectory's samples) from anchors.
//!
//! **The bound.** Along consecutive straight motions `q_a → q_{a+1} → … → q_k`, every point of
//! capsule `s` stays within `Σ_i M_s(Δq_i)` (mm) of where it was at `q_a`: each straight motion
//! moves it at most `M_s` ([`super::certificate`]'s bound), and the distances add up along the
//! way. So when the clearance `c_a` of every capsule measured at the anchor `q_a` exceeds that
//! sum (and every self-collision pair's clearance its relative sum), the whole stretch is free
//! with no measurement in between.
//!
//! **Both ends.** A point of the stretch that has moved `S` from `q_a` is also within `M − S`
//! of `q_k` (`M` the stretch's whole sum), so it cannot touch an obstacle when
//! `c_a + c_k > M`, as in the edge certificate. When the next motion would break the one-sided
//! bound, the sample about twice as far on (the weighted test at 2) is measured and the stretch
//! up to it is certified by both ends; failing that, the sample at the end of the motion; failing
//! that too, the motion is certified on its own by [`certify_edge_reusing`]. The sample measured
//! last becomes the new anchor. Far from obstacles a trajectory of hundreds of samples is
//! certified with a few measurements; near them about one per twice the clearance. The verdict
//! is as strict as the edge certificate's: every motion between samples is covered by an anchor
//! bound (one end or both) or certified itself.

use parry3d_f64::math::Vector;

use super::certificate::{EdgeCheck, MotionBound, Scratch, certify_edge_reusing};
use super::collision::{Clearances, CollisionModel};
use crate::math::Real;

/// Certifies the joint polyline `points` (rad) motion by motion as in the module doc; the first
/// failing motion's index and check, or the smallest clearance at the measured samples (mm).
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
    let mut pts: Vec<Vector> = Vec::new();
    let mut scratch = Scratch::default();
    let mut anchor = Anchor::default();
    let mut far = Clearances::default();
    let mut ahead: Vec<Real> = Vec::new();
    let mut anchored = false;
    let mut min = Real::INFINITY;
    let mut k = 0;
    while k + 1 < points.len() {
        let (p, q) = (points[k], points[k + 1]);
        if !anchored {
            model.clearances_into(p, &mut pts, &mut anchor.clear);
            let c = anchor.clear.min();
            if c <= 0.0 {
                return Err((k, EdgeCheck::Collision { t: 0.0, clearance: c }));
            }
            min = min.min(c);
            anchor.reset(model, bound);
            anchored = true;
        }
        if anchor.covers(model, bound, p, q) {
            k += 1;
            continue;
        }
        // Both ends: first the sample about twice as far on, then the end of this motion.
        ahead.clone_from(&anchor.moved);
        let mut e = k + 1;
        while e + 1 < points.len() && anchor.weighted_after(&ahead, points[e], points[e + 1]) < 2.0 {
            for (m, (a, b)) in ahead.iter_mut().zip(points[e].iter().zip(points[e + 1])) {
                *m += (b - a).abs();
            }
            e += 1;
        }
        let mut reached = None;
        if e > k + 1 {
            reached = anchor.reach(model, bound, points[e], &ahead, &mut far, &mut pts).map(|c| (e, c));
        }
        if reached.is_none() {
            ahead.clone_from(&anchor.moved);
            reached = anchor.reach(model, bound, q, &ahead, &mut far, &mut pts).map(|c| (k + 1, c));
        }
        if let Some((e, c)) = reached {
            min = min.min(c);
            std::mem::swap(&mut anchor.clear, &mut far);
            anchor.reset(model, bound);
            k = e;
            continue;
        }
        match certify_edge_reusing(model, bound, p, q, &mut scratch) {
            EdgeCheck::Free { min_clearance, .. } => min = min.min(min_clearance),
            check => return Err((k, check)),
        }
        // The next stretch starts at `q`, whose clearances the certificate measured.
        match scratch.end_clearances() {
            Some(c) => {
                anchor.clear.assign(c);
                anchor.reset(model, bound);
            }
            None => anchored = false,
        }
        k += 1;
    }
    Ok(min)
}

/// The clearances at the start of a stretch and the joint movement since.
#[derive(Debug, Default)]
struct Anchor {
    /// Clearances measured at the anchor (mm).
    clear: Clearances,
    /// Per joint, `max` over bodies and pairs of rate / clearance (1/rad): `Σ_j w_j A_j < 1`
    /// implies every body and pair keeps its clearance.
    weight: Vec<Real>,
    /// Per joint, the summed absolute movement since the anchor (rad).
    moved: Vec<Real>,
    /// Per self pair, the movement bound of `moved` (mm; scratch).
    pair_moved: Vec<Real>,
}

impl Anchor {
    /// Starts a stretch at the clearances in `self.clear`.
    fn reset(&mut self, model: &CollisionModel, bound: &MotionBound) {
        let n = model.dof();
        self.moved.clear();
        self.moved.resize(n, 0.0);
        self.weight.clear();
        self.weight.resize(n, 0.0);
        for (c, caps) in self.clear.capsule.iter().zip(model.capsules()) {
            for (w, r) in self.weight.iter_mut().zip(bound.segment_rates(caps.segment)) {
                *w = w.max(r / c);
            }
        }
        if let Some(rates) = bound.pair_rates_for(model) {
            // The same weights: a joint that does not count has rate 0, and 0 / c adds nothing.
            for (c, rates) in self.clear.pair.iter().zip(rates.chunks_exact(n)) {
                for (w, r) in self.weight.iter_mut().zip(rates).filter(|(_, r)| **r > 0.0) {
                    *w = w.max(r / c);
                }
            }
            return;
        }
        for (c, &(level, later)) in self.clear.pair.iter().zip(model.pair_levels()) {
            for (j, (w, r)) in self.weight.iter_mut().zip(bound.segment_rates(later)).enumerate() {
                if bound.moves_after(j, level) {
                    *w = w.max(r / c);
                }
            }
        }
    }

    /// The weighted test's sum (1 is the one-sided limit) for the movement `moved` (rad, per
    /// joint) and the motion `p → q` (rad) after it.
    fn weighted_after(&self, moved: &[Real], p: &[Real], q: &[Real]) -> Real {
        let after = moved.iter().zip(p.iter().zip(q)).map(|(m, (a, b))| m + (b - a).abs());
        self.weight.iter().zip(after).map(|(w, m)| w * m).sum()
    }

    /// Measures `q` (rad) into `far` and checks the stretch from the anchor to it, which moved
    /// each joint by `moved` (rad, summed), by both ends: the smallest clearance at `q` (mm)
    /// when `q` is free and every body and pair keeps the sum of its two clearances above its
    /// movement bound.
    fn reach(
        &mut self,
        model: &CollisionModel,
        bound: &MotionBound,
        q: &[Real],
        moved: &[Real],
        far: &mut Clearances,
        pts: &mut Vec<Vector>,
    ) -> Option<Real> {
        model.clearances_into(q, pts, far);
        let c = far.min();
        if c <= 0.0 {
            return None;
        }
        let mut capsules = self.clear.capsule.iter().zip(&far.capsule).zip(model.capsules());
        if !capsules.all(|((a, b), caps)| a + b > bound.segment_movement(caps.segment, moved)) {
            return None;
        }
        bound.pair_movements(model, moved, &mut self.pair_moved);
        self.clear.pair.iter().zip(&far.pair).zip(&self.pair_moved).all(|((a, b), m)| a + b > *m).then_some(c)
    }

    /// Adds the motion `p → q` (rad); true when the stretch so far stays within the anchor's
    /// clearances (the quick weighted test, then body by body).
    fn covers(&mut self, model: &CollisionModel, bound: &MotionBound, p: &[Real], q: &[Real]) -> bool {
        for (m, (a, b)) in self.moved.iter_mut().zip(p.iter().zip(q)) {
            *m += (b - a).abs();
        }
        if self.weight.iter().zip(&self.moved).map(|(w, m)| w * m).sum::<Real>() < 1.0 {
            return true;
        }
        let capsules = self.clear.capsule.iter().zip(model.capsules());
        if !capsules.into_iter().all(|(c, caps)| *c > bound.segment_movement(caps.segment, &self.moved)) {
            return false;
        }
        bound.pair_movements(model, &self.moved, &mut self.pair_moved);
        self.clear.pair.iter().zip(&self.pair_moved).all(|(c, m)| c > m)
    }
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
            let anchored = certify_polyline(&model, &bound, path.iter().map(Vec::as_slice));
            assert_eq!(plain.is_ok(), anchored.is_ok(), "k={k}: {plain:?} vs {anchored:?}");
            if let (Ok(a), Ok(b)) = (plain, anchored) {
                assert!(b >= a, "the anchored minimum is over fewer samples: {b} < {a}");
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
