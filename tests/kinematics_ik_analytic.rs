//! Closed-form IK property tests: over 10,000 random configurations of the paper's arm, every
//! solution reproduces the pose (1e-6 mm, 1e-9 in rotation) and, away from the wrist
//! singularity, the original configuration is among the solutions modulo 2π. A UR5-signed
//! table with a tool transform gets the same check.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use eyrie::kinematics::ik::{IkMethod, solve};
use eyrie::kinematics::robot::fk::flange_frame;
use eyrie::kinematics::{ArmSpec, DhJoint, ToolTransform, tool_pose};
use eyrie::math::Iso3;
use proptest::prelude::*;

fn wrap(x: f64) -> f64 {
    let y = x - TAU * (x / TAU).round();
    if y <= -PI { y + TAU } else { y }
}

fn check(arm: &ArmSpec, q: &[f64]) -> Result<(), TestCaseError> {
    let target: Iso3 = tool_pose(arm, q);
    let result = solve(arm, &target, None, IkMethod::Analytic).map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert!(!result.solutions.is_empty(), "no solution for {q:?}: {:?}", result.unreachable);
    prop_assert!(result.solutions.len() <= 8);
    let want = target.rotation.to_rotation_matrix().into_inner();
    for s in &result.solutions {
        let got = tool_pose(arm, &s.joints);
        let dp = (got.translation.vector - target.translation.vector).norm();
        let dr = (got.rotation.to_rotation_matrix().into_inner() - want).abs().max();
        prop_assert!(dp < 1e-6, "position error {dp} mm for {q:?} -> {:?}", s.joints);
        prop_assert!(dr < 1e-9, "rotation error {dr} for {q:?} -> {:?}", s.joints);
        for (v, l) in s.joints.iter().zip(&arm.joint_limits) {
            prop_assert!(*v >= l.min && *v <= l.max);
        }
    }
    if !result.singular {
        let found = result.solutions.iter().any(|s| s.joints.iter().zip(q).all(|(a, b)| wrap(a - b).abs() < 1e-6));
        prop_assert!(found, "original {q:?} not among {:?}", result.solutions);
    }
    Ok(())
}

fn ur5_with_tool() -> ArmSpec {
    let mut arm = ArmSpec::paper();
    let rows = [
        (0.0, FRAC_PI_2, 89.2),
        (-425.0, 0.0, 0.0),
        (-392.0, 0.0, 0.0),
        (0.0, FRAC_PI_2, 109.3),
        (0.0, -FRAC_PI_2, 94.75),
        (0.0, 0.0, 82.5),
    ];
    arm.dh = rows.iter().map(|&(a, alpha, d)| DhJoint { a, alpha, d, theta_offset: 0.0 }).collect();
    arm.tool = Some(ToolTransform {
        position: [15.0, -20.0, 120.0],
        quaternion: [0.0, 0.25881904510252074, 0.0, 0.9659258262890683],
    });
    arm
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10_000, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(2), ..ProptestConfig::default() })]

    #[test]
    fn paper_arm_round_trips(q in prop::array::uniform6(-TAU..TAU)) {
        check(&ArmSpec::paper(), &q)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2_000, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(5), ..ProptestConfig::default() })]

    #[test]
    fn ur5_signed_table_with_tool_round_trips(q in prop::array::uniform6(-TAU..TAU)) {
        check(&ur5_with_tool(), &q)?;
    }
}

#[test]
fn solutions_are_sorted_by_distance_to_the_seed() {
    let arm = ArmSpec::paper();
    let q = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];
    let r = solve(&arm, &tool_pose(&arm, &q), Some(&q), IkMethod::Analytic).expect("valid");
    let d: Vec<f64> = r.solutions.iter().map(|s| s.joints.iter().zip(&q).map(|(a, b)| (a - b).powi(2)).sum()).collect();
    assert!(d.windows(2).all(|w| w[0] <= w[1]), "{d:?}");
    assert!(d[0] < 1e-18);
    let b = r.solutions[0].branch.expect("closed form labels branches");
    assert_eq!(r.branch(b.index).map(|s| &s.joints), Some(&r.solutions[0].joints));
}

#[test]
fn wrist_singular_pose_is_flagged_and_theta6_follows_the_seed() {
    let arm = ArmSpec::paper();
    let q = [0.3, -1.0, 1.4, -0.2, 0.0, 0.7];
    let target = tool_pose(&arm, &q);
    let mut seed = q;
    seed[5] = -1.9;
    let r = solve(&arm, &target, Some(&seed), IkMethod::Analytic).expect("valid");
    assert!(r.singular);
    let best = &r.solutions[0].joints;
    assert!((best[5] - seed[5]).abs() < 1e-9, "{best:?}");
    let f = flange_frame(&arm, best);
    let t = flange_frame(&arm, &q);
    assert!((f.origin - t.origin).norm() < 1e-9 && (f.rotation - t.rotation).abs().max() < 1e-12);
}
