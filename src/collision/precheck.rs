//! A cheap discrete look along a straight joint motion before its certificate runs.
//!
//! A configuration in collision on the motion means no certificate can pass it, so finding one
//! by the early-exit check ([`CollisionModel::is_free`]) rejects the edge without the
//! certificate's bisection; an edge that passes is then certified as before. The verdict on
//! every edge is therefore the certificate's own: the pre-check changes the time, never the
//! result. Samples are taken in bit-reversed order (1/2, 1/4, 3/4, …) so that a blocked middle
//! is found first, their number from the motion bound: about one per [`PRECHECK_STEP_MM`] of
//! the largest movement of any body, at most [`PRECHECK_MAX_SAMPLES`].

use parry3d_f64::math::Vector;

use super::batch::WIDTH;
use super::batch::edge::{Sweep, SweepScratch, sweep};
use super::certificate::{EdgeCheck, MotionBound, Scratch, certify_edge_reusing};
use crate::collision::model::CollisionModel;
use crate::math::Real;

/// Largest movement (mm) of any body between two pre-check samples.
pub const PRECHECK_STEP_MM: Real = 80.0;
/// Most interior samples of one pre-check (a power of two less one).
pub const PRECHECK_MAX_SAMPLES: usize = 31;

/// Reusable buffers for [`certify_edge_prechecked`].
#[derive(Debug, Default)]
pub struct PrecheckScratch {
    /// The certificate's buffers.
    pub certificate: Scratch,
    pts: Vec<Vector>,
    q: Vec<Real>,
    /// The batched sweep's buffers.
    sweep: SweepScratch,
    /// The samples of one batched pre-check, flat.
    batch: Vec<Real>,
}

/// The batched sweep's spacings (mm): the largest movement of any ball between samples, first
/// coarse, then fine where the coarse one came near; after them the exact certificate runs.
pub const SWEEP_SPACINGS_MM: [Real; 2] = [12.0, 3.0];

/// The fraction of `k`-th sample (1-based) in bit-reversed order: 1/2, 1/4, 3/4, 1/8, …
pub fn bit_reversed_fraction(k: usize) -> Real {
    let level = usize::BITS - 1 - k.leading_zeros();
    let offset = k - (1 << level);
    (2 * offset + 1) as Real / (1u64 << (level + 1)) as Real
}

/// True when some interior sample of the straight motion `qa → qb` (rad) is in collision.
pub fn blocked_at_a_sample(
    model: &CollisionModel,
    bound: &MotionBound,
    qa: &[Real],
    qb: &[Real],
    s: &mut PrecheckScratch,
) -> bool {
    let dq: Vec<Real> = qa.iter().zip(qb).map(|(a, b)| b - a).collect();
    let wanted = (bound.max_movement(&dq) / PRECHECK_STEP_MM).ceil() as usize;
    let n = wanted.saturating_sub(1).min(PRECHECK_MAX_SAMPLES);
    // Round up to a full bit-reversed level so the samples are evenly spread.
    let n = if n == 0 { 0 } else { (n + 1).next_power_of_two() - 1 };
    if model.batch().is_some() {
        return blocked_in_batches(model, qa, &dq, n, s);
    }
    for k in 1..=n {
        let t = bit_reversed_fraction(k);
        s.q.clear();
        s.q.extend(qa.iter().zip(&dq).map(|(a, d)| a + t * d));
        if !model.is_free(&s.q, &mut s.pts) {
            return true;
        }
    }
    false
}

/// [`blocked_at_a_sample`] by the batched core: the same `n` samples, [`WIDTH`] at a time; a
/// sample within its tolerance is decided by the exact check, so the answer is the same.
fn blocked_in_batches(model: &CollisionModel, qa: &[Real], dq: &[Real], n: usize, s: &mut PrecheckScratch) -> bool {
    let Some(core) = model.batch() else { return false };
    let dof = qa.len();
    s.batch.clear();
    for k in 1..=n {
        let t = bit_reversed_fraction(k);
        s.batch.extend(qa.iter().zip(dq).map(|(a, d)| a + t * d));
    }
    for chunk in s.batch.chunks(WIDTH * dof.max(1)) {
        let qs: Vec<&[Real]> = chunk.chunks_exact(dof.max(1)).collect();
        let v = core.verdicts(&qs);
        if v.hit.iter().take(qs.len()).any(|h| *h) {
            return true;
        }
        for (q, near) in qs.iter().zip(v.near) {
            if near && !model.exact_is_free(q, &mut s.pts) {
                return true;
            }
        }
    }
    false
}

/// The batched certified sweep of `qa → qb` (rad): `Some(true)` certified free, `Some(false)`
/// a sample certainly collides, `None` when the sweep proves nothing (or does not apply).
pub fn swept_free(
    model: &CollisionModel,
    bound: &MotionBound,
    qa: &[Real],
    qb: &[Real],
    s: &mut PrecheckScratch,
) -> Option<bool> {
    let (core, rates) = (model.batch()?, bound.sweep_rates()?);
    for spacing in SWEEP_SPACINGS_MM {
        match sweep(core, rates, qa, qb, spacing, &mut s.sweep) {
            Sweep::Free(_) => return Some(true),
            Sweep::Blocked => return Some(false),
            Sweep::Unknown => {}
        }
    }
    None
}

/// [`certify_edge_reusing`] after the discrete pre-check: `None` when a sample is in collision
/// (the edge cannot be certified), the certificate's verdict otherwise. `s` serves one model.
pub fn certify_edge_prechecked(
    model: &CollisionModel,
    bound: &MotionBound,
    qa: &[Real],
    qb: &[Real],
    s: &mut PrecheckScratch,
) -> Option<EdgeCheck> {
    if blocked_at_a_sample(model, bound, qa, qb, s) {
        return None;
    }
    Some(certify_edge_reusing(model, bound, qa, qb, &mut s.certificate))
}

/// True when the straight motion `qa → qb` (rad) is certified free: pre-checked and certified.
pub fn edge_is_free(
    model: &CollisionModel,
    bound: &MotionBound,
    qa: &[Real],
    qb: &[Real],
    s: &mut PrecheckScratch,
) -> bool {
    // The batched sweep ([`swept_free`]) is not asked here: on the MotionBenchMaker problems
    // its fixed spacing costs more instructions than the adaptive certificate (callgrind).
    certify_edge_prechecked(model, bound, qa, qb, s).is_some_and(|c| c.is_free())
}

/// True when some interior sample of some edge of the joint polyline `path` is in collision
/// (then [`super::certificate::certify_path`] cannot pass it).
pub fn path_blocked_at_a_sample(model: &CollisionModel, bound: &MotionBound, path: &[Vec<Real>]) -> bool {
    let mut s = PrecheckScratch::default();
    path.windows(2).any(|w| blocked_at_a_sample(model, bound, &w[0], &w[1], &mut s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::certificate::certify_edge;
    use crate::geometry::Sphere;
    use crate::kinematics::ArmSpec;

    #[test]
    fn fractions_are_bit_reversed() {
        let f: Vec<Real> = (1..=7).map(bit_reversed_fraction).collect();
        assert_eq!(f, vec![0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875]);
    }

    #[test]
    fn the_verdict_is_the_certificates() {
        let arm = ArmSpec::paper();
        let qa = vec![0.0, -0.3, 0.6, 0.0, 1.0, 0.0];
        // A sphere on the tool's arc at q0 = 1 rad: the sweeps past it are blocked.
        let mut on_arc = qa.clone();
        on_arc[0] = 1.0;
        let tool = CollisionModel::new(&arm, &[], 0.0).tool_point(&on_arc, &mut Vec::new());
        let sphere = Sphere { center: [tool.x, tool.y, tool.z], radius: 60.0 };
        let model = CollisionModel::new(&arm, &[sphere], 0.0);
        let bound = MotionBound::new(&arm);
        let (mut s, mut plain) = (PrecheckScratch::default(), Scratch::default());
        let mut blocked = 0;
        for k in 0..24 {
            let mut qb = qa.clone();
            qb[0] = -1.5 + 0.25 * k as Real;
            let certified = certify_edge(&model, &bound, &qa, &qb, &mut plain).is_free();
            if blocked_at_a_sample(&model, &bound, &qa, &qb, &mut s) {
                blocked += 1;
                assert!(!certified, "a sample is in collision but the certificate passed (k={k})");
            }
            assert_eq!(edge_is_free(&model, &bound, &qa, &qb, &mut s), certified, "k={k}");
        }
        assert!(blocked > 0, "the sphere blocks no edge: the test checks nothing");
    }
}
