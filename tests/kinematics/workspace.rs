//! The workspace sweep shows what checking the paper found: the paper's goal is out of the arm's
//! reach, its start within. Endpoints come from the `paper/` scenario fixtures.

use eyrie::kinematics::workspace::{DEFAULT_WORKSPACE_SAMPLES, sweep};
use eyrie::kinematics::{ArmSpec, ReachKind, reach_check};
use eyrie::scenarios;

fn paper_endpoints() -> ([f64; 3], [f64; 3]) {
    let s = scenarios::find("paper/one").expect("paper scenario");
    (s.start.position.expect("start position"), s.goal.position.expect("goal position"))
}

#[test]
fn thirty_thousand_samples_show_the_paper_goal_out_of_reach() {
    let (start, goal) = paper_endpoints();
    let arm = ArmSpec::paper();
    let report = sweep(&arm, DEFAULT_WORKSPACE_SAMPLES, 0, Some(goal)).expect("valid");
    let verdict = report.point.as_ref().expect("asked for a point");
    // Hand computation: |(350, 360, 630) − (0, 0, 144)| = √488296 = 698.78 mm.
    assert!((verdict.distance_mm - 488_296f64.sqrt()).abs() < 1e-9);
    assert!(!verdict.within_reach, "{}", verdict.message);
    assert_eq!(verdict.reach_kind, ReachKind::Exact);
    // The sampled reach approaches the exact one from below, and the goal lies beyond both.
    assert!(report.max_reach_shoulder_mm <= report.analytic_reach_shoulder_mm);
    assert!(report.analytic_reach_shoulder_mm - report.max_reach_shoulder_mm < 2.0, "{report:?}");
    assert!(verdict.distance_mm > report.max_reach_shoulder_mm + 50.0);
    // From the base the goal needs |goal| = 805.6 mm, beyond every sample.
    let goal_from_base = goal.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!(goal_from_base > report.max_reach_base_mm);
    assert!(reach_check(&arm, start).within_reach);
}

#[test]
fn bounding_box_contains_every_known_tool_position() {
    let report = sweep(&ArmSpec::paper(), DEFAULT_WORKSPACE_SAMPLES, 3, None).expect("valid");
    for s in scenarios::with_prefix("arm/") {
        for p in [s.start_tool, s.goal_tool].into_iter().flatten() {
            for k in 0..3 {
                assert!(p[k] >= report.aabb.min[k] - 20.0 && p[k] <= report.aabb.max[k] + 20.0, "{p:?}");
            }
        }
    }
}
