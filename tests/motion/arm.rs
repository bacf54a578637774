//! Arm mode on the 8 built-in arm scenarios, checked independently of the production code: a
//! D-H product written out here, a plain point–segment distance, and sub-samples between every
//! pair of trajectory samples so that the tool moves no more than 5 mm between checks.

use eyrie::kinematics::ArmSpec;
use eyrie::optimize::RunControl;
use eyrie::pipeline::{PlanRequest, execute};
use eyrie::scenarios;

type V = [f64; 3];

fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: V) -> f64 {
    dot(a, a).sqrt()
}

/// Standard D-H skeleton: base, then per joint the point after `d` and the frame origin.
fn skeleton(arm: &ArmSpec, q: &[f64]) -> Vec<V> {
    // Row-major 3x4 transform.
    let mut t = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
    let mut pts = vec![[0.0; 3]];
    for (row, &qi) in arm.dh.iter().zip(q) {
        let z = [t[0][2], t[1][2], t[2][2]];
        let o = [t[0][3], t[1][3], t[2][3]];
        pts.push([o[0] + z[0] * row.d, o[1] + z[1] * row.d, o[2] + z[2] * row.d]);
        let (st, ct) = (qi + row.theta_offset).sin_cos();
        let (sa, ca) = row.alpha.sin_cos();
        let m = [[ct, -st * ca, st * sa, row.a * ct], [st, ct * ca, -ct * sa, row.a * st], [0.0, sa, ca, row.d]];
        let mut n = [[0.0; 4]; 3];
        for i in 0..3 {
            for j in 0..4 {
                n[i][j] = (0..3).map(|k| t[i][k] * m[k][j]).sum::<f64>() + if j == 3 { t[i][3] } else { 0.0 };
            }
        }
        t = n;
        pts.push([t[0][3], t[1][3], t[2][3]]);
    }
    pts
}

fn point_segment(p: V, a: V, b: V) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 { (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
    norm(sub(p, [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]]))
}

/// Smallest capsule–sphere surface distance (mm) of configuration `q`.
fn clearance(arm: &ArmSpec, q: &[f64], spheres: &[eyrie::geometry::Sphere], link_radius: f64) -> f64 {
    let pts = skeleton(arm, q);
    let mut min = f64::INFINITY;
    for w in pts.windows(2) {
        for s in spheres {
            min = min.min(point_segment(s.center, w[0], w[1]) - s.radius - link_radius);
        }
    }
    min
}

#[test]
fn all_eight_arm_scenarios_are_solved_collision_free_within_limits() {
    let arm = ArmSpec::paper();
    let names: Vec<&str> = scenarios::with_prefix("arm/").map(|s| s.name.as_str()).collect();
    assert_eq!(names.len(), 8);
    for s in scenarios::with_prefix("arm/") {
        let request = PlanRequest { scenario: Some(s.name.clone()), ..PlanRequest::default() };
        let result = execute(&request, &mut RunControl::none()).unwrap_or_else(|e| panic!("{}: {e}", s.name));
        let traj = result.trajectory.as_ref().unwrap_or_else(|| panic!("{}: no trajectory", s.name));
        let (start, goal) = (s.start.joints.as_ref().expect("joints"), s.goal.joints.as_ref().expect("joints"));
        let first = &traj.points.first().expect("points").to_point();
        let last = &traj.points.last().expect("points").to_point();
        for (got, want) in [(&first.positions, start), (&last.positions, goal)] {
            let err = got.iter().zip(want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(err <= 1e-9, "{}: endpoint off by {err} rad", s.name);
        }
        assert!(first.velocities.iter().chain(&last.velocities).all(|v| v.abs() <= 1e-12), "{}: not at rest", s.name);
        let radius = s.link_radius.expect("arm scenarios give the link radius");
        let tol = |x: f64| x * (1.0 + 1e-9);
        for (k, p) in traj.points.iter().enumerate() {
            for j in 0..6 {
                let lim = arm.joint_limits[j];
                assert!(p.positions[j] >= lim.min - 1e-9 && p.positions[j] <= lim.max + 1e-9, "{} sample {k}", s.name);
                assert!(p.velocities[j].abs() <= tol(arm.max_velocity[j]), "{} sample {k} joint {j} velocity", s.name);
                assert!(p.accelerations[j].abs() <= tol(arm.max_acceleration[j]), "{} sample {k} joint {j}", s.name);
            }
        }
        // Velocity continuity: successive velocities differ by at most a_max · Δt.
        for w in traj.points.to_points().windows(2) {
            let dt = w[1].time_from_start - w[0].time_from_start;
            assert!(dt > 0.0, "{}: time must increase", s.name);
            for j in 0..6 {
                let dv = (w[1].velocities[j] - w[0].velocities[j]).abs();
                assert!(dv <= tol(arm.max_acceleration[j] * dt) + 1e-12, "{}: velocity jump {dv} rad/s", s.name);
            }
        }
        // Collision: sub-sample every pair of samples so the tool moves ≤ 5 mm between checks.
        let mut worst = f64::INFINITY;
        for w in traj.points.to_points().windows(2) {
            let (a, b) = (&w[0].positions, &w[1].positions);
            let tool = |q: &[f64]| *skeleton(&arm, q).last().expect("tool");
            let chord = norm(sub(tool(b), tool(a)));
            let n = ((chord / 1.0).ceil() as usize).max(1);
            let mut prev = tool(a);
            for i in 0..=n {
                let t = i as f64 / n as f64;
                let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
                let here = tool(&q);
                assert!(norm(sub(here, prev)) <= 5.0, "{}: tool moved more than 5 mm between checks", s.name);
                prev = here;
                worst = worst.min(clearance(&arm, &q, &s.obstacles, radius));
            }
        }
        assert!(worst > 0.0, "{}: a link capsule reaches {worst} mm into a sphere", s.name);
        assert!(result.path.collision_free && result.path.joints.is_some(), "{}", s.name);
        assert!(traj.min_clearance.is_some_and(|c| c > 0.0), "{}", s.name);
    }
}

#[test]
fn a_start_inside_a_sphere_names_the_link_and_the_sphere() {
    let s = scenarios::find("arm/a0").expect("a0");
    let arm = ArmSpec::paper();
    let q = s.start.joints.clone().expect("joints");
    // Put a sphere on the elbow (the end of the upper arm): skeleton point 4.
    let elbow = skeleton(&arm, &q)[4];
    let mut obstacles = s.obstacles.clone();
    obstacles.push(eyrie::geometry::Sphere { center: elbow, radius: 20.0 });
    let request = PlanRequest {
        scenario: Some("arm/a0".into()),
        obstacles: Some(obstacles.into_iter().map(Into::into).collect()),
        ..PlanRequest::default()
    };
    let err = execute(&request, &mut RunControl::none()).expect_err("start collides");
    match err {
        eyrie::pipeline::PlanError::EndpointContact { endpoint: "start", obstacle: sphere, link, distance, .. } => {
            assert_eq!(sphere, 1);
            assert!(matches!(link, 3 | 5), "{link:?}");
            assert!(distance < 0.0);
        }
        other => panic!("expected START_IN_COLLISION, got {other:?}"),
    }
}

#[test]
fn an_unreachable_pose_goal_is_goal_unreachable_with_numbers() {
    let s = scenarios::find("arm/a0").expect("a0");
    let goal = eyrie::pipeline::Endpoint { position: Some([2000.0, 0.0, 500.0]), ..Default::default() };
    let request = PlanRequest { scenario: Some(s.name.clone()), goal: Some(goal), ..PlanRequest::default() };
    let err = execute(&request, &mut RunControl::none()).expect_err("out of reach");
    assert_eq!(err.code().as_str(), "GOAL_UNREACHABLE", "{err}");
    let details = err.details().expect("numbers");
    let distance = details["distance_mm"].as_f64().or_else(|| details["distance"].as_f64());
    assert!(distance.is_some_and(|d| d > 1000.0), "{details}");
}
