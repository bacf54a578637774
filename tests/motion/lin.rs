//! `"motion": "lin"`, checked independently: an FK of the tests' own (tests/dh_support, the standard D-H product of the
//! paper arm's table, `ArmSpec::paper()`'s rows) puts every sample within 0.1 mm of the line
//! and 0.1 mrad of the slerp; rest at both ends, samples at exactly `k·dt`, the tool speed
//! within `max_tool_speed` by finite differences; and each failure reason from a crafted request.

use eyrie::kinematics::{ArmInput, ArmSpec, IkMethod, ik};
use eyrie::motion::Trajectory;
use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, JointRateLimits, Motion, PlanError, PlanRequest, execute};
use nalgebra::{UnitQuaternion, Vector3};

use crate::dh_support;
use dh_support::fk;

const START: [f64; 6] = [0.3, -1.2, 1.4, -0.6, 1.1, 0.4];

/// The goal pose: the start's moved by `offset` (mm) and turned 0.2 rad about (1, 1, 0).
fn goal_of(arm: &ArmSpec, offset: [f64; 3]) -> Endpoint {
    let (p, r) = fk(arm, &START);
    let turn = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(Vector3::new(1.0, 1.0, 0.0)), 0.2);
    let g = turn * r;
    let c = g.coords;
    Endpoint {
        position: Some([p.x + offset[0], p.y + offset[1], p.z + offset[2]]),
        quaternion: Some([c.x, c.y, c.z, c.w]),
        ..Endpoint::default()
    }
}

fn lin_request(goal: Endpoint) -> PlanRequest {
    PlanRequest {
        start: Some(Endpoint { joints: Some(START.to_vec()), ..Endpoint::default() }),
        goal: Some(goal),
        obstacles: Some(Vec::new()),
        motion: Motion::Lin,
        ..PlanRequest::default()
    }
}

/// Every sample on the line and slerp, at `k·dt`, at rest at both ends; the peak tool speed (mm/s).
fn assert_on_line(arm: &ArmSpec, traj: &Trajectory, goal: &Endpoint) -> f64 {
    let (p0, r0) = fk(arm, &START);
    let p1 = Vector3::from(goal.position.expect("position"));
    let [x, y, z, w] = goal.quaternion.expect("quaternion");
    let r1 = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
    let pts = &traj.points.to_points();
    assert!(pts.len() > 10, "{} samples", pts.len());
    let dt = pts[1].time_from_start;
    let d = p1 - p0;
    let mut peak: f64 = 0.0;
    let mut last = p0;
    for (k, s) in pts.iter().enumerate() {
        assert_eq!(s.time_from_start, k as f64 * dt, "sample {k} off the grid");
        let (p, r) = fk(arm, &s.positions);
        let t = ((p - p0).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        let dev = (p - (p0 + d * t)).norm();
        let ang = r0.slerp(&r1, t).angle_to(&r);
        assert!(dev <= 0.1, "sample {k}: {dev} mm off the line");
        assert!(ang <= 1e-4, "sample {k}: {ang} rad off the slerp");
        if k > 0 {
            peak = peak.max((p - last).norm() / dt);
        }
        last = p;
    }
    let (pe, re) = fk(arm, &pts[pts.len() - 1].positions);
    assert!((pe - p1).norm() < 1e-6 && re.angle_to(&r1) < 1e-6, "ends at the goal");
    for s in [&pts[0], &pts[pts.len() - 1]] {
        assert!(s.velocities.iter().chain(&s.accelerations).all(|v| v.abs() < 1e-9), "at rest at the ends");
    }
    peak
}

#[test]
fn lin_follows_the_line_within_tolerance_and_tool_speed() {
    let arm = ArmSpec::paper();
    let goal = goal_of(&arm, [80.0, -60.0, 50.0]);
    let request = PlanRequest { max_tool_speed: Some(100.0), ..lin_request(goal.clone()) };
    let result = execute(&request, &mut RunControl::none()).expect("planned");
    let peak = assert_on_line(&arm, result.trajectory.as_ref().expect("trajectory"), &goal);
    assert!(peak <= 100.0 * (1.0 + 1e-9), "tool speed {peak} mm/s above 100");
    assert!(peak > 50.0, "tool speed {peak} mm/s: the limit is not used");
}

#[test]
fn lin_under_a_jerk_limit_stays_on_the_line() {
    let arm = ArmSpec::paper();
    let goal = goal_of(&arm, [40.0, 30.0, -30.0]);
    let limits = JointRateLimits { max_jerk: Some(vec![200.0; 6]), ..JointRateLimits::default() };
    let request = PlanRequest { limits: Some(limits), ..lin_request(goal.clone()) };
    let result = execute(&request, &mut RunControl::none()).expect("planned");
    assert_on_line(&arm, result.trajectory.as_ref().expect("trajectory"), &goal);
}

/// The `details` of a `PLANNING_FAILED`, with the reason checked and the fraction in (0, 1].
fn failure(request: &PlanRequest, reason: &str) -> serde_json::Value {
    match execute(request, &mut RunControl::none()) {
        Err(PlanError::PlanningFailed { details, message }) => {
            assert_eq!(details["reason"], reason, "{message}: {details}");
            let f = details["fraction"].as_f64().expect("fraction");
            assert!((0.0..=1.0).contains(&f), "{details}");
            assert!(details["pose"]["position"].as_array().is_some_and(|p| p.len() == 3), "{details}");
            details
        }
        other => panic!("expected PLANNING_FAILED {reason}, got {other:?}"),
    }
}

#[test]
fn a_line_out_of_reach_stops_at_a_singularity() {
    let arm = ArmSpec::paper();
    let details = failure(&lin_request(goal_of(&arm, [2000.0, 0.0, 0.0])), "SINGULARITY");
    // Reach of the paper arm is under 1,000 mm, so the stop lies well before the end.
    let f = details["fraction"].as_f64().unwrap_or(1.0);
    assert!(f > 0.0 && f < 0.5, "{details}");
}

#[test]
fn a_line_past_a_joint_limit_fails_with_joint_limit() {
    let mut arm = ArmSpec::paper();
    arm.joint_limits[0].min = 0.0;
    arm.joint_limits[0].max = 0.5;
    let goal = goal_of(&ArmSpec::paper(), [-250.0, 250.0, 0.0]);
    let request = PlanRequest { arm: Some(ArmInput::Dh(arm)), ..lin_request(goal) };
    let details = failure(&request, "JOINT_LIMIT");
    assert!(details["fraction"].as_f64().is_some_and(|f| f > 0.0 && f < 1.0), "{details}");
}

#[test]
fn an_obstacle_on_the_line_fails_with_collision() {
    let arm = ArmSpec::paper();
    let goal = goal_of(&arm, [80.0, -60.0, 50.0]);
    let (p0, _) = fk(&arm, &START);
    let mid = [p0.x + 40.0, p0.y - 30.0, p0.z + 25.0];
    let sphere = serde_json::from_value(serde_json::json!({ "center": mid, "radius": 20.0 })).expect("sphere");
    let request = PlanRequest { obstacles: Some(vec![sphere]), ..lin_request(goal) };
    let details = failure(&request, "COLLISION");
    assert!(details["fraction"].as_f64().is_some_and(|f| f < 0.5), "{details}");
}

#[test]
fn a_goal_on_another_branch_fails_with_branch_change() {
    let arm = ArmSpec::paper();
    let goal = goal_of(&arm, [40.0, 30.0, -30.0]);
    let target = {
        let [x, y, z, w] = goal.quaternion.expect("quaternion");
        let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        nalgebra::Isometry3::from_parts(Vector3::from(goal.position.expect("position")).into(), r)
    };
    let solutions = ik::solve(&arm, &target, Some(&START), IkMethod::Auto).expect("ik").solutions;
    let other = solutions.last().expect("several branches").joints.clone();
    let request = lin_request(Endpoint { joints: Some(other), ..Endpoint::default() });
    failure(&request, "BRANCH_CHANGE");
}

#[test]
fn a_bad_tool_speed_names_the_field() {
    let arm = ArmSpec::paper();
    for v in [0.0, -5.0, f64::NAN, 1e9] {
        let request = PlanRequest { max_tool_speed: Some(v), ..lin_request(goal_of(&arm, [10.0, 0.0, 0.0])) };
        match execute(&request, &mut RunControl::none()) {
            Err(PlanError::InvalidRequest { field, .. }) => assert_eq!(field, "max_tool_speed"),
            other => panic!("max_tool_speed {v}: {other:?}"),
        }
    }
}

#[test]
fn the_readme_example_ends_on_the_goal_joints() {
    let arm = ArmSpec::paper();
    let goal_q = [0.4, -1.1, 1.3, -0.5, 1.2, 0.3];
    let (p, r) = fk(&arm, &goal_q);
    let c = r.coords;
    let pose =
        Endpoint { position: Some([p.x, p.y, p.z]), quaternion: Some([c.x, c.y, c.z, c.w]), ..Endpoint::default() };
    let request = PlanRequest {
        max_tool_speed: Some(100.0),
        ..lin_request(Endpoint { joints: Some(goal_q.to_vec()), ..Endpoint::default() })
    };
    let result = execute(&request, &mut RunControl::none()).expect("planned");
    let traj = result.trajectory.expect("trajectory");
    let peak = assert_on_line(&arm, &traj, &pose);
    assert!(peak <= 100.0 * (1.0 + 1e-9), "tool speed {peak} mm/s");
    let end = &traj.points.last().expect("a sample").positions.to_vec();
    assert!(end.iter().zip(&goal_q).all(|(a, b)| (a - b).abs() < 1e-3), "{end:?}");
}
