//! Point mode's follow step: on the paper's scenarios the goal is out of the arm's reach, which
//! the plan must say with the numbers while still returning the point path; a reachable path is
//! followed with a verified trajectory.

use eyrie::kinematics::{ArmSpec, tool_pose};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, PlanRequest, execute};

#[test]
fn paper_four_reports_the_goal_out_of_reach_and_keeps_the_point_path() {
    let request = PlanRequest { scenario: Some("paper/four".into()), ..PlanRequest::default() };
    let result = execute(&request, &mut RunControl::none()).expect("the point path is planned");
    assert!(result.path.collision_free && result.path.points.len() >= 2);
    assert!(result.trajectory.is_none());
    let w = result.warnings.iter().find(|w| w.code == "GOAL_UNREACHABLE").expect("GOAL_UNREACHABLE warning");
    // paper findings: the goal is 698.8 mm from the shoulder, the reach is 643.8 mm.
    let distance = w.details["distance_mm"].as_f64().expect("distance_mm");
    let reach = w.details["reach_mm"].as_f64().expect("reach_mm");
    assert!((distance - 698.8).abs() < 0.1, "{distance}");
    assert!((reach - 643.8).abs() < 1.0, "{reach}");
    assert!(w.message.contains("698.8"), "{}", w.message);
}

#[test]
fn a_reachable_point_path_is_followed_with_a_verified_trajectory() {
    let arm = ArmSpec::paper();
    let qa = vec![0.2, -0.6, 1.0, -0.3, 1.2, 0.1];
    let qb = vec![0.8, -0.4, 0.7, -0.5, 1.0, 0.3];
    let request = PlanRequest {
        start: Some(Endpoint { joints: Some(qa.clone()), ..Default::default() }),
        goal: Some(Endpoint { joints: Some(qb.clone()), ..Default::default() }),
        obstacles: Some(vec![]),
        ..PlanRequest::default()
    };
    let result = execute(&request, &mut RunControl::none()).expect("planned");
    assert!(result.warnings.is_empty(), "{:?}", result.warnings);
    let traj = result.trajectory.expect("trajectory");
    let first = &traj.points.first().expect("points").to_point();
    let last = &traj.points.last().expect("points").to_point();
    assert!(first.positions.iter().zip(&qa).all(|(a, b)| (a - b).abs() < 1e-9));
    // The goal pose is reached (the goal joints or another branch of the same pose).
    let want = tool_pose(&arm, &qb);
    let got = tool_pose(&arm, &last.positions);
    assert!((want.translation.vector - got.translation.vector).norm() < 1e-6);
    let tool_path = result.tool_path.expect("tool path");
    let start_tool = tool_pose(&arm, &qa).translation.vector;
    assert!((start_tool - nalgebra::Vector3::from(tool_path[0])).norm() < 1e-6);
}
