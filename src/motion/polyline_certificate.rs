//! Certifying a densely sampled joint polyline (a trajectory's samples) from anchors.
//!
//! **The bound.** Along consecutive straight motions `q_a → q_{a+1} → … → q_k`, every point of
//! capsule `s` stays within `Σ_i M_s(Δq_i)` (mm) of where it was at `q_a`: each straight motion
//! moves it at most `M_s` ([`super::certificate`]'s bound), and the distances add up along the
//! way. So when the clearance `c_a` of every capsule measured at the anchor `q_a` exceeds that
//! sum (and every self-collision pair's clearance its relative sum), the whole stretch is free
//! with no measurement in between. When the next motion would break that, it is certified on
//! its own by [`certify_edge_reusing`] and its end becomes the new anchor. Far from obstacles a
//! trajectory of hundreds of samples is certified with a few measurements; near them it costs
//! what the edge-by-edge certificate costs. The verdict is as strict as the edge certificate's:
//! every motion between samples is covered by the anchor bound or certified itself.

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
    let mut pts: Vec<Vector> = Vec::new();
    let mut scratch = Scratch::default();
    let mut anchor = Anchor::default();
    let mut anchored = false;
    let mut min = Real::INFINITY;
    let mut prev: Option<&[Real]> = None;
    for (k, q) in points.enumerate() {
        let Some(p) = prev.replace(q) else { continue };
        let edge = k - 1;
        if !anchored {
            model.clearances_into(p, &mut pts, &mut anchor.clear);
            let c = anchor.clear.min();
            if c <= 0.0 {
                return Err((edge, EdgeCheck::Collision { t: 0.0, clearance: c }));
            }
            min = min.min(c);
            anchor.reset(model, bound);
            anchored = true;
        }
        if anchor.covers(model, bound, p, q) {
            continue;
        }
        match certify_edge_reusing(model, bound, p, q, &mut scratch) {
            EdgeCheck::Free { min_clearance, .. } => min = min.min(min_clearance),
            check => return Err((edge, check)),
        }
        // The next stretch starts at `q`, whose clearances the certificate measured.
        match scratch.end_clearances() {
            Some(c) => {
                anchor.clear.assign(c);
                anchor.reset(model, bound);
            }
            None => anchored = false,
        }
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
        for (c, &(level, later)) in self.clear.pair.iter().zip(model.pair_levels()) {
            for (j, (w, r)) in self.weight.iter_mut().zip(bound.segment_rates(later)).enumerate() {
                if bound.moves_after(j, level) {
                    *w = w.max(r / c);
                }
            }
        }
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
        capsules.into_iter().all(|(c, caps)| *c > bound.segment_movement(caps.segment, &self.moved))
            && self
                .clear
                .pair
                .iter()
                .zip(model.pair_levels())
                .all(|(c, &(level, later))| *c > bound.relative_movement(level, later, &self.moved))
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
