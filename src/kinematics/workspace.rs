//! Monte Carlo workspace sweep: N random configurations (the paper uses 30,000), seeded, giving
//! the reach from the base and from the shoulder, a bounding box, and a verdict for a point.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::KinematicsError;
use super::arm::ArmSpec;
use super::fk::DhChain;
use super::reach::{ReachKind, ReachModel, ReachVerdict};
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

/// Sweeps `samples` configurations of a validated `arm` drawn with `StdRng::seed_from_u64(seed)`;
/// `point` (mm) gets a reachability verdict. Same arguments, same report, bit for bit.
pub fn sweep(
    arm: &ArmSpec,
    samples: usize,
    seed: u64,
    point: Option<[Real; 3]>,
) -> Result<WorkspaceReport, KinematicsError> {
    if samples == 0 || samples > MAX_WORKSPACE_SAMPLES {
        return Err(KinematicsError::field(
            "samples",
            format!("must be between 1 and {MAX_WORKSPACE_SAMPLES}, got {samples}"),
        ));
    }
    let model = ReachModel::new(arm);
    let shoulder = Vec3::from(model.shoulder());
    let chain = DhChain::new(arm);
    let tool = arm.tool.map_or_else(Vec3::zeros, |t| Vec3::from(t.position));
    let mut rng = StdRng::seed_from_u64(seed);
    let mut q = vec![0.0; arm.dof()];
    let mut farthest = q.clone();
    let (mut lo, mut hi) = (Vec3::repeat(Real::INFINITY), Vec3::repeat(Real::NEG_INFINITY));
    let (mut base2, mut shoulder2) = (0.0_f64, 0.0_f64);
    for _ in 0..samples {
        for (qi, l) in q.iter_mut().zip(&arm.joint_limits) {
            *qi = rng.random_range(l.min..l.max);
        }
        let f = chain.flange(&q);
        let p = f.origin + f.rotation * tool;
        lo = lo.inf(&p);
        hi = hi.sup(&p);
        base2 = base2.max(p.norm_squared());
        let s2 = (p - shoulder).norm_squared();
        if s2 > shoulder2 {
            shoulder2 = s2;
            farthest.copy_from_slice(&q);
        }
    }
    Ok(WorkspaceReport {
        samples,
        seed,
        shoulder: shoulder.into(),
        max_reach_base_mm: base2.sqrt(),
        max_reach_shoulder_mm: shoulder2.sqrt(),
        farthest_joints: farthest,
        aabb: Aabb { min: lo.into(), max: hi.into() },
        analytic_reach_shoulder_mm: model.reach(),
        analytic_reach_kind: model.kind(),
        point: point.map(|p| model.check(p)),
    })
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
}
