//! Monte Carlo workspace sweep: N random configurations (the paper uses 30,000), seeded, giving
//! the reach from the base and from the shoulder, a bounding box, and a verdict for a point.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::KinematicsError;
use super::reach::{ReachKind, ReachModel, ReachVerdict};
use crate::kinematics::robot::arm::ArmSpec;
use crate::kinematics::robot::fk::DhChain;
use crate::limits::MAX_WORKSPACE_SAMPLES;
use crate::math::{Real, Vec3};

/// Samples of a sweep when none is given: the paper's 30,000.
pub const DEFAULT_WORKSPACE_SAMPLES: usize = 30_000;

/// An axis-aligned box (mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Aabb {
    /// Lowest corner (mm).
    pub min: [Real; 3],
    /// Highest corner (mm).
    pub max: [Real; 3],
}

/// What a sweep found. Reaches are of the tool point (the flange when there is no tool).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct WorkspaceReport {
    /// Configurations sampled, uniformly within the joint limits.
    pub samples: usize,
    /// RNG seed of the sweep.
    pub seed: u64,
    /// The shoulder: the point of joint 1's axis nearest joint 2's axis (mm).
    pub shoulder: [Real; 3],
    /// Largest sampled distance from the base origin (mm).
    pub max_reach_base_mm: Real,
    /// Largest sampled distance from the shoulder (mm).
    pub max_reach_shoulder_mm: Real,
    /// The sampled configuration farthest from the shoulder (rad).
    pub farthest_joints: Vec<Real>,
    /// Bounding box of the sampled tool points (mm).
    pub aabb: Aabb,
    /// The reach from the shoulder without sampling (mm): exact for UR-type arms, else a bound.
    pub analytic_reach_shoulder_mm: Real,
    /// How `analytic_reach_shoulder_mm` was obtained.
    pub analytic_reach_kind: ReachKind,
    /// The verdict for the requested point, against the analytic reach.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<ReachVerdict>,
}

/// Sweeps `samples` configurations of a validated `arm`, uniform within the joint limits, in
/// parallel chunks of 4,096, each drawn from its own `StdRng` seeded from `seed` and the chunk
/// index; `point` (mm) gets a reachability verdict. Same arguments, same report, bit for bit,
/// whatever the thread count.
pub fn sweep(
    arm: &ArmSpec,
    samples: usize,
    seed: u64,
    point: Option<[Real; 3]>,
) -> Result<WorkspaceReport, KinematicsError> {
    let never = AtomicBool::new(false);
    sweep_until(arm, samples, seed, point, &never).map(|r| r.expect("an unraised flag never stops the sweep"))
}

/// [`sweep`] that stops when `cancel` is raised (checked before every chunk): `Ok(None)`.
pub fn sweep_until(
    arm: &ArmSpec,
    samples: usize,
    seed: u64,
    point: Option<[Real; 3]>,
    cancel: &AtomicBool,
) -> Result<Option<WorkspaceReport>, KinematicsError> {
    if samples == 0 || samples > MAX_WORKSPACE_SAMPLES {
        return Err(KinematicsError::field(
            "samples",
            format!("must be between 1 and {MAX_WORKSPACE_SAMPLES}, got {samples}"),
        ));
    }
    let model = ReachModel::new(arm);
    let shoulder = Vec3::from(model.shoulder());
    let sampler = Sampler::new(arm, shoulder);
    let chunks = samples.div_ceil(CHUNK);
    let parts: Option<Vec<Extremes>> = (0..chunks)
        .into_par_iter()
        .map(|c| {
            (!cancel.load(Ordering::Relaxed)).then(|| sampler.run(chunk_seed(seed, c), CHUNK.min(samples - c * CHUNK)))
        })
        .collect();
    let Some(parts) = parts else { return Ok(None) };
    let mut all = parts.into_iter();
    let first = all.next().unwrap_or_else(|| Extremes::empty(arm.dof()));
    let e = all.fold(first, Extremes::merge);
    Ok(Some(WorkspaceReport {
        samples,
        seed,
        shoulder: shoulder.into(),
        max_reach_base_mm: e.base2.sqrt(),
        max_reach_shoulder_mm: e.shoulder2.sqrt(),
        farthest_joints: e.farthest,
        aabb: Aabb { min: e.lo.into(), max: e.hi.into() },
        analytic_reach_shoulder_mm: model.reach(),
        analytic_reach_kind: model.kind(),
        point: point.map(|p| model.check(p)),
    }))
}

/// Samples per parallel chunk; each chunk has its own generator, so the report does not
/// depend on the number of threads.
const CHUNK: usize = 4_096;

/// The generator seed of chunk `c`: SplitMix64 of `seed` and `c`.
fn chunk_seed(seed: u64, c: usize) -> u64 {
    let mut z = seed ^ (c as u64).wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// What one chunk of samples found.
struct Extremes {
    base2: Real,
    shoulder2: Real,
    farthest: Vec<Real>,
    lo: Vec3,
    hi: Vec3,
}

impl Extremes {
    fn empty(dof: usize) -> Self {
        Self {
            base2: 0.0,
            shoulder2: 0.0,
            farthest: vec![0.0; dof],
            lo: Vec3::repeat(Real::INFINITY),
            hi: Vec3::repeat(Real::NEG_INFINITY),
        }
    }

    /// Both chunks' extremes; on a tie the earlier chunk's farthest configuration stays.
    fn merge(self, other: Self) -> Self {
        let (shoulder2, farthest) = if other.shoulder2 > self.shoulder2 {
            (other.shoulder2, other.farthest)
        } else {
            (self.shoulder2, self.farthest)
        };
        Self {
            base2: self.base2.max(other.base2),
            shoulder2,
            farthest,
            lo: self.lo.inf(&other.lo),
            hi: self.hi.sup(&other.hi),
        }
    }
}

/// The arm prepared for sampling.
struct Sampler {
    chain: DhChain,
    tool: Vec3,
    shoulder: Vec3,
    /// Per joint: lowest angle and range width (rad).
    ranges: Vec<(Real, Real)>,
}

impl Sampler {
    fn new(arm: &ArmSpec, shoulder: Vec3) -> Self {
        Self {
            chain: DhChain::new(arm),
            tool: arm.tool.map_or_else(Vec3::zeros, |t| Vec3::from(t.position)),
            shoulder,
            ranges: arm.joint_limits.iter().map(|l| (l.min, l.max - l.min)).collect(),
        }
    }

    /// `count` uniform configurations drawn from `StdRng::seed_from_u64(seed)`.
    fn run(&self, seed: u64, count: usize) -> Extremes {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut e = Extremes::empty(self.ranges.len());
        let mut q = vec![0.0; self.ranges.len()];
        for _ in 0..count {
            for (qi, &(min, width)) in q.iter_mut().zip(&self.ranges) {
                *qi = min + width * rng.random::<Real>();
            }
            let f = self.chain.flange(&q);
            let p = f.origin + f.rotation * self.tool;
            e.lo = e.lo.inf(&p);
            e.hi = e.hi.sup(&p);
            e.base2 = e.base2.max(p.norm_squared());
            let s2 = (p - self.shoulder).norm_squared();
            if s2 > e.shoulder2 {
                e.shoulder2 = s2;
                e.farthest.copy_from_slice(&q);
            }
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_is_deterministic_and_below_the_exact_reach() {
        let arm = ArmSpec::paper();
        let a = sweep(&arm, 2_000, 7, None).expect("valid");
        let b = sweep(&arm, 2_000, 7, None).expect("valid");
        assert_eq!(a, b);
        assert!(a.max_reach_shoulder_mm <= a.analytic_reach_shoulder_mm);
        assert!(a.max_reach_shoulder_mm > 0.9 * a.analytic_reach_shoulder_mm);
        assert!(a.aabb.min[2] < 144.0 && a.aabb.max[2] > 144.0);
    }

    #[test]
    fn sample_count_is_bounded() {
        let arm = ArmSpec::paper();
        assert!(sweep(&arm, 0, 0, None).is_err());
        let err = sweep(&arm, MAX_WORKSPACE_SAMPLES + 1, 0, None).expect_err("too many");
        assert!(err.to_string().starts_with("samples"));
    }

    #[test]
    fn a_raised_flag_stops_the_sweep_without_a_report() {
        let arm = ArmSpec::default();
        let raised = AtomicBool::new(true);
        assert!(sweep_until(&arm, MAX_WORKSPACE_SAMPLES, 0, None, &raised).expect("valid").is_none());
        let lowered = AtomicBool::new(false);
        let report = sweep_until(&arm, 2_000, 7, None, &lowered).expect("valid").expect("not cancelled");
        assert_eq!(report, sweep(&arm, 2_000, 7, None).expect("valid"));
    }
}
