//! The point-mode pipeline: validation names the field, collisions are exact, endpoints inside
//! spheres are refused with the sphere's index, deadlines and cancellation stop a plan.

use std::sync::atomic::AtomicBool;

use eyrie::geometry::Sphere;
use eyrie::optimize::{PointProblem, RunControl};
use eyrie::pipeline::{Endpoint, PlanError, PlanRequest, execute};

fn request(scenario: &str) -> PlanRequest {
    PlanRequest { scenario: Some(scenario.into()), population: 20, iterations: 30, ..PlanRequest::default() }
}

fn field_of(r: &PlanRequest) -> String {
    match execute(r, &mut RunControl::none()) {
        Err(PlanError::InvalidRequest { field, .. }) => field,
        other => panic!("expected INVALID_REQUEST, got {other:?}"),
    }
}

fn at(p: [f64; 3]) -> Option<Endpoint> {
    Some(Endpoint { position: Some(p), ..Endpoint::default() })
}

#[test]
fn validation_errors_name_the_field() {
    let base = request("paper/two");
    assert_eq!(field_of(&PlanRequest { waypoints: 65, ..base.clone() }), "waypoints");
    assert_eq!(field_of(&PlanRequest { population: 10_001, ..base.clone() }), "population");
    assert_eq!(field_of(&PlanRequest { iterations: 100_001, ..base.clone() }), "iterations");
    assert_eq!(field_of(&PlanRequest { population: 10_000, iterations: 1_000, ..base.clone() }), "iterations");
    assert_eq!(field_of(&PlanRequest { scenario: Some("paper/five".into()), ..base.clone() }), "scenario");
    let many = vec![Sphere { center: [0.0, 0.0, 1e4], radius: 1.0 }; 1001];
    assert_eq!(
        field_of(&PlanRequest { obstacles: Some(many.into_iter().map(Into::into).collect()), ..base.clone() }),
        "obstacles"
    );
    let bad_radius =
        vec![Sphere { center: [0.0, 0.0, 0.0], radius: 1.0 }, Sphere { center: [0.0, 0.0, 0.0], radius: 0.0 }];
    assert_eq!(
        field_of(&PlanRequest { obstacles: Some(bad_radius.into_iter().map(Into::into).collect()), ..base.clone() }),
        "obstacles[1].radius"
    );
    assert_eq!(field_of(&PlanRequest { start: at([0.0, f64::NAN, 0.0]), ..base.clone() }), "start.position[1]");
    let no_goal = PlanRequest { scenario: None, start: at([0.0; 3]), ..base.clone() };
    assert_eq!(field_of(&no_goal), "goal");
    assert_eq!(field_of(&PlanRequest { clearance: f64::INFINITY, ..base }), "clearance");
}

#[test]
fn endpoints_inside_a_sphere_are_refused_with_its_index() {
    let base = request("paper/two");
    let s = eyrie::scenarios::find("paper/two").expect("exists").obstacles[1];
    match execute(&PlanRequest { start: at(s.center), ..base.clone() }, &mut RunControl::none()) {
        Err(PlanError::StartInCollision { sphere: 1, distance, .. }) => assert_eq!(distance, -s.radius),
        other => panic!("expected START_IN_COLLISION, got {other:?}"),
    }
    match execute(&PlanRequest { goal: at(s.center), ..base }, &mut RunControl::none()) {
        Err(PlanError::GoalInCollision { sphere: 1, .. }) => {}
        other => panic!("expected GOAL_IN_COLLISION, got {other:?}"),
    }
}

#[test]
fn a_segment_passing_through_a_sphere_collides_though_its_endpoints_do_not() {
    let sphere = Sphere { center: [0.0, 0.0, 0.0], radius: 50.0 };
    // Start, waypoint and goal all lie outside; the first segment passes the centre at 40 mm.
    let p = PointProblem::new([-100.0, 40.0, 0.0], [100.0, 200.0, 0.0], vec![sphere], 0.0, 1);
    let x = [100.0, 40.0, 0.0];
    for point in p.points(&x) {
        assert!(p.point_in_collision(&point).is_none(), "{point:?} is outside");
    }
    assert!(!p.collision_free(&x));
    assert!((p.min_clearance(&x) + 10.0).abs() < 1e-12);
    // With clearance 0 a path at exactly 50 mm touches but does not collide; at 49.999 it does.
    let q = PointProblem::new([-100.0, 50.0, 0.0], [100.0, 50.0, 0.0], vec![sphere], 0.0, 1);
    assert!(q.collision_free(&[0.0, 50.0, 0.0]));
    assert!(!q.collision_free(&[0.0, 49.999, 0.0]));
}

#[test]
fn a_plan_reports_both_paths_and_its_budget() {
    let r = execute(&request("paper/four"), &mut RunControl::none()).expect("plans");
    assert_eq!(r.evaluations, 20 * 31);
    assert_eq!(r.convergence.len(), 30);
    assert_eq!(r.optimizer_path.points.len(), 5);
    assert!(r.path.collision_free && r.path.min_clearance.is_some_and(|c| c > 0.0));
    assert!(r.path.length <= r.optimizer_path.length || !r.optimizer_path.collision_free);
    assert_eq!(
        r.fitness,
        if r.optimizer_path.collision_free { r.optimizer_path.length } else { 101.0 * r.optimizer_path.length }
    );
}

#[test]
fn cancellation_and_deadline_stop_a_plan() {
    let flag = AtomicBool::new(true);
    let mut control = RunControl::new(Some(&flag), None);
    assert_eq!(execute(&request("paper/one"), &mut control), Err(PlanError::Cancelled));
    let slow = PlanRequest { population: 2000, iterations: 2000, deadline_ms: Some(1), ..request("paper/four") };
    assert_eq!(execute(&slow, &mut RunControl::none()), Err(PlanError::TimedOut { deadline_ms: 1 }));
}
