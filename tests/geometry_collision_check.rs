//! `POST /v1/collision`'s work (`api::collision::check`): link capsules against a box, with
//! distances from the box's definition (face distance less the link radius), the closest pair
//! by name, and the same pair and depth in arm mode's `START_IN_COLLISION`.

use eyrie::api::routes::collision::{CollisionRequest, check};
use eyrie::geometry::{Obstacle, Pose, ShapeKind};
use eyrie::kinematics::ArmSpec;
use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, Mode, PlanError, PlanRequest, execute};

fn block(center: [f64; 3], edge: f64) -> Obstacle {
    Obstacle {
        id: Some("block".into()),
        shape: Some(ShapeKind::Box),
        size: Some([edge; 3]),
        pose: Some(Pose { position: center, ..Pose::default() }),
        ..Obstacle::default()
    }
}

fn request(obstacles: Vec<Obstacle>, configurations: Vec<Vec<f64>>) -> CollisionRequest {
    CollisionRequest { arm: None, obstacles: Some(obstacles), planning_scene: None, clearance: 0.0, configurations }
}

#[test]
fn the_base_column_is_judged_against_a_box_from_its_faces() {
    let r = ArmSpec::paper().link_radius;
    // The base column is the capsule on the z axis from 0 to 144 mm; a 40 mm cube centred at
    // (100, 0, 72) has its near face at x = 80: the capsule surface is 80 - r away.
    let answer = check(&request(vec![block([100.0, 0.0, 72.0], 40.0)], vec![vec![0.0; 6]])).unwrap();
    let v = &answer.results[0];
    assert!(v.collision_free);
    // parry's capsule–cuboid distance is iterative (GJK): exact to well below a micrometre.
    assert!((v.distance_mm.unwrap() - (80.0 - r)).abs() < 1e-6, "{v:?}");
    let pair = v.closest.as_ref().unwrap();
    // Link 1 carries the base column (link 0 is the fixed base, without geometry).
    assert_eq!((pair.link, pair.obstacle, pair.obstacle_id.as_deref()), (1, Some(0), Some("block")));
    assert_eq!(pair.link_name, "link_1");
    // A 100 mm cube centred on the column: the axis is 50 mm inside from the nearest face.
    let answer = check(&request(vec![block([0.0, 0.0, 72.0], 100.0)], vec![vec![0.0; 6]])).unwrap();
    let v = &answer.results[0];
    assert!(!v.collision_free);
    assert!((v.distance_mm.unwrap() + 50.0 + r).abs() < 1e-6, "{v:?}");
    // The same pair and depth when an arm-mode plan starts there.
    let plan = PlanRequest {
        mode: Some(Mode::Arm),
        start: Some(Endpoint { joints: Some(vec![0.0; 6]), ..Endpoint::default() }),
        goal: Some(Endpoint { joints: Some(vec![0.5, 0.0, 0.0, 0.0, 0.0, 0.0]), ..Endpoint::default() }),
        obstacles: Some(vec![block([0.0, 0.0, 72.0], 100.0)]),
        ..PlanRequest::default()
    };
    match execute(&plan, &mut RunControl::none()) {
        Err(PlanError::EndpointContact { endpoint, obstacle, link, link_name, distance, .. }) => {
            assert_eq!((endpoint, obstacle, link), ("start", 0, 1));
            // Segment 0 is the base column, carried by the first joint's frame.
            assert_eq!(link_name, "link_1");
            assert_eq!(distance, v.distance_mm.unwrap());
        }
        other => panic!("expected START_IN_COLLISION, got {other:?}"),
    }
}

#[test]
fn too_many_configurations_and_bad_joints_are_refused_naming_the_field() {
    let field = |r: CollisionRequest| match check(&r) {
        Err(PlanError::InvalidRequest { field, .. }) => field,
        other => panic!("expected INVALID_REQUEST, got {other:?}"),
    };
    assert_eq!(field(request(vec![], vec![vec![0.0; 6]; 10_001])), "configurations");
    assert_eq!(field(request(vec![], vec![])), "configurations");
    assert!(field(request(vec![], vec![vec![0.0; 6], vec![0.0; 5]])).starts_with("configurations[1]"));
    assert_eq!(field(request(vec![block([0.0; 3], -1.0)], vec![vec![0.0; 6]])), "obstacles[0].size[0]");
}
