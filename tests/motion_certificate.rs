//! Property test of the certificate's movement bound: along random straight joint motions, no
//! point of any link capsule (or the tool) moves farther than the bound says. True positions
//! come from `kinematics::link_polyline`, not from the collision model's own FK.

use eyrie::collision::certificate::MotionBound;
use eyrie::kinematics::{ArmSpec, DhConvention, link_polyline};
use proptest::prelude::*;

fn lerp(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
}

fn check(arm: &ArmSpec, qa: &[f64], qb: &[f64], u: f64) -> Result<(), TestCaseError> {
    let bound = MotionBound::new(arm);
    let p0 = link_polyline(arm, qa);
    let dq: Vec<f64> = qa.iter().zip(qb).map(|(a, b)| b - a).collect();
    for k in 1..=50 {
        let t = k as f64 / 50.0;
        let pt = link_polyline(arm, &lerp(qa, qb, t));
        let scaled: Vec<f64> = dq.iter().map(|d| d * t).collect();
        for s in 0..p0.len() - 1 {
            // A point at fraction u along segment s, before and after.
            let before = p0[s] + (p0[s + 1] - p0[s]) * u;
            let after = pt[s] + (pt[s + 1] - pt[s]) * u;
            let moved = (after - before).norm();
            let m = bound.segment_movement(s, &scaled);
            prop_assert!(moved <= m + 1e-9, "segment {s} moved {moved} mm > bound {m} mm at t={t}");
        }
        let tool_moved = (pt[pt.len() - 1] - p0[p0.len() - 1]).norm();
        prop_assert!(tool_moved <= bound.tool_movement(&scaled) + 1e-9);
    }
    Ok(())
}

fn joints() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-3.2f64..3.2, 6)
}

proptest! {
    #![proptest_config(ProptestConfig { rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::with_cases(64) })]

    #[test]
    fn bound_covers_true_displacement_paper_arm(qa in joints(), qb in joints(), u in 0.0f64..=1.0) {
        check(&ArmSpec::paper(), &qa, &qb, u)?;
    }

    #[test]
    fn bound_covers_true_displacement_with_tool_and_modified_dh(qa in joints(), qb in joints(), u in 0.0f64..=1.0) {
        let mut arm = ArmSpec::paper();
        arm.convention = DhConvention::Modified;
        arm.tool = Some(eyrie::kinematics::ToolTransform { position: [20.0, -40.0, 90.0], quaternion: [0.0, 0.0, 0.0, 1.0] });
        check(&arm, &qa, &qb, u)?;
    }
}

#[test]
fn bound_lies_between_the_true_arc_and_the_chain_length() {
    // Joint 1 turning the paper arm: the flange is 174 mm from the base axis at q = 0, the
    // bound is the chain length 788 mm, so the bound must not be below the true arc (174 mm/rad).
    let arm = ArmSpec::paper();
    let bound = MotionBound::new(&arm);
    let mut dq = [0.0; 6];
    dq[0] = 1.0;
    let b = bound.tool_movement(&dq);
    assert!((174.0..=788.0 + 1e-9).contains(&b), "{b}");
}
