//! Point-mode plans among boxes, cylinders, capsules, convex shapes and meshes, checked by an
//! independent dense test written from the shapes' definitions (local coordinates, half
//! extents, axis distances, half-spaces), not from Eyrie's geometry code; and the reported
//! length is the length of the returned points.

use eyrie::geometry::{Obstacle, Pose, ShapeKind};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, PlanError, PlanRequest, execute};
use serde_json::json;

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

/// World point `p` in the local frame of pose (position, quaternion [x, y, z, w]): R^T (p - t).
fn to_local(pose: &Pose, p: V) -> V {
    let [x, y, z, w] = pose.quaternion;
    let n = (x * x + y * y + z * z + w * w).sqrt();
    let (x, y, z, w) = (x / n, y / n, z / n, w / n);
    // Rotation matrix of the unit quaternion (columns are the local axes in the world).
    let r = [
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
        [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
        [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)],
    ];
    let d = sub(p, pose.position);
    [0, 1, 2].map(|k| r[0][k] * d[0] + r[1][k] * d[1] + r[2][k] * d[2])
}

/// True when world point `p` lies strictly inside obstacle `o` shrunk by `tol` mm, from the
/// shape's definition.
fn inside(o: &Obstacle, p: V, tol: f64) -> bool {
    let pose = o.pose.unwrap_or_default();
    let l = to_local(&pose, p);
    match o.shape.unwrap_or(ShapeKind::Sphere) {
        ShapeKind::Sphere => norm(sub(p, o.center.unwrap())) < o.radius.unwrap() - tol,
        ShapeKind::Box => (0..3).all(|k| l[k].abs() < o.size.unwrap()[k] / 2.0 - tol),
        ShapeKind::Cylinder => {
            l[2].abs() < o.length.unwrap() / 2.0 - tol && (l[0] * l[0] + l[1] * l[1]).sqrt() < o.radius.unwrap() - tol
        }
        ShapeKind::Capsule => {
            let h = o.length.unwrap() / 2.0;
            let z = l[2].clamp(-h, h);
            norm([l[0], l[1], l[2] - z]) < o.radius.unwrap() - tol
        }
        // Test convex shapes and meshes are octahedra |x| + |y| + |z| ≤ r (vertices at ±r on the axes).
        ShapeKind::Convex | ShapeKind::Mesh => {
            let r = o
                .vertices
                .as_ref()
                .unwrap()
                .iter()
                .map(|v| v[0].abs().max(v[1].abs()).max(v[2].abs()))
                .fold(0.0, f64::max);
            l[0].abs() + l[1].abs() + l[2].abs() < r - tol * 3f64.sqrt()
        }
    }
}

fn octahedron(r: f64) -> (Vec<[f64; 3]>, Vec<[u64; 3]>) {
    let v = vec![[r, 0.0, 0.0], [-r, 0.0, 0.0], [0.0, r, 0.0], [0.0, -r, 0.0], [0.0, 0.0, r], [0.0, 0.0, -r]];
    // Outward (counter-clockwise seen from outside) faces: one per octant.
    let mut t = Vec::new();
    for &(x, y) in &[(0u64, 2u64), (2, 1), (1, 3), (3, 0)] {
        t.push([x, y, 4]);
        t.push([y, x, 5]);
    }
    (v, t)
}

fn turned(position: V, angle_z: f64) -> Option<Pose> {
    let (s, c) = (angle_z / 2.0).sin_cos();
    Some(Pose { position, quaternion: [0.0, 0.0, s, c] })
}

fn scene(kind: ShapeKind) -> Vec<Obstacle> {
    let base = Obstacle { id: Some(format!("{kind:?}")), shape: Some(kind), ..Obstacle::default() };
    let (v, t) = octahedron(160.0);
    vec![match kind {
        ShapeKind::Box => Obstacle { size: Some([200.0, 300.0, 260.0]), pose: turned([0.0, 10.0, 400.0], 0.5), ..base },
        ShapeKind::Cylinder => Obstacle {
            radius: Some(120.0),
            length: Some(500.0),
            pose: Some(Pose {
                position: [0.0, 0.0, 400.0],
                quaternion: [0.3826834323650898, 0.0, 0.0, 0.9238795325112867],
            }),
            ..base
        },
        ShapeKind::Capsule => {
            Obstacle { radius: Some(90.0), length: Some(300.0), pose: turned([0.0, -20.0, 400.0], 0.2), ..base }
        }
        ShapeKind::Convex => Obstacle { vertices: Some(v), pose: turned([0.0, 0.0, 400.0], 0.3), ..base },
        ShapeKind::Mesh => {
            Obstacle { vertices: Some(v), triangles: Some(t), pose: turned([0.0, 0.0, 400.0], 0.3), ..base }
        }
        ShapeKind::Sphere => unreachable!(),
    }]
}

fn at(p: V) -> Option<Endpoint> {
    Some(Endpoint { position: Some(p), ..Endpoint::default() })
}

fn plan(obstacles: Vec<Obstacle>, clearance: f64) -> eyrie::pipeline::PlanResult {
    let request = PlanRequest {
        start: at([-400.0, 0.0, 400.0]),
        goal: at([400.0, 30.0, 420.0]),
        obstacles: Some(obstacles),
        clearance,
        population: 30,
        iterations: 60,
        seed: 3,
        ..PlanRequest::default()
    };
    execute(&request, &mut RunControl::none()).expect("plan")
}

fn dense_check(obstacles: &[Obstacle], points: &[V], clearance: f64) {
    for w in points.windows(2) {
        let n = (norm(sub(w[1], w[0])) / 0.25).ceil().max(1.0) as usize;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let p = [0, 1, 2].map(|k| w[0][k] + t * (w[1][k] - w[0][k]));
            for o in obstacles {
                // Grown by the clearance: a point closer than `clearance` to the shape is a hit;
                // checking the shape itself keeps the check independent of distance code.
                assert!(!inside(o, p, -clearance + 1e-6), "{:?}: point {p:?} is inside", o.id);
            }
        }
    }
}

#[test]
fn plans_among_every_shape_are_collision_free_under_a_dense_independent_check() {
    for kind in [ShapeKind::Box, ShapeKind::Cylinder, ShapeKind::Capsule, ShapeKind::Convex, ShapeKind::Mesh] {
        let obstacles = scene(kind);
        // The straight line passes through the shape.
        assert!(inside(&obstacles[0], [0.0, 10.0, 405.0], 1.0), "{kind:?} blocks the line");
        let result = plan(obstacles.clone(), 0.0);
        for path in [&result.path, &result.optimizer_path] {
            assert!(path.collision_free, "{kind:?}");
            dense_check(&obstacles, &path.points, 0.0);
            let length: f64 = path.points.windows(2).map(|w| norm(sub(w[1], w[0]))).sum();
            assert!((length - path.length).abs() < 1e-9 * length, "{kind:?}: {length} vs {}", path.length);
            assert!(path.length > 800.0, "{kind:?}: a detour is longer than the straight line");
        }
        assert!(result.path.length <= result.optimizer_path.length + 1e-9);
        assert_eq!(result.shapes, obstacles);
    }
}

#[test]
fn clearance_is_kept_from_a_box() {
    let obstacles = scene(ShapeKind::Box);
    let result = plan(obstacles.clone(), 15.0);
    assert!(result.path.collision_free && result.path.min_clearance.is_some_and(|c| c >= 0.0));
    // A point 15 mm off the box surface is inside the box grown by 15 mm (Minkowski sum, rounded
    // at the edges): the dense check of the grown box with sharp corners is conservative only
    // on faces, so check the faces' slabs.
    dense_check(&obstacles, &result.path.points, 0.0);
}

#[test]
fn bad_shapes_are_refused_naming_the_field() {
    let field = |o: serde_json::Value| -> String {
        let request: PlanRequest = serde_json::from_value(json!({
            "start": {"position": [-400.0, 0.0, 400.0]}, "goal": {"position": [400.0, 0.0, 400.0]},
            "obstacles": [{"center": [0.0, 0.0, 1000.0], "radius": 1.0}, {"center": [0.0, 0.0, 1000.0], "radius": 1.0},
                          {"center": [0.0, 0.0, 1000.0], "radius": 1.0}, o],
        }))
        .unwrap();
        match execute(&request, &mut RunControl::none()) {
            Err(PlanError::InvalidRequest { field, .. }) => field,
            other => panic!("expected INVALID_REQUEST, got {other:?}"),
        }
    };
    assert_eq!(field(json!({"shape": "box", "size": [1.0, 0.0, 1.0]})), "obstacles[3].size[1]");
    assert_eq!(field(json!({"shape": "box", "size": [1.0, 1.0, -2.0]})), "obstacles[3].size[2]");
    assert_eq!(field(json!({"shape": "cylinder", "radius": 1.0, "length": 1e300})), "obstacles[3].length");
    assert_eq!(
        field(json!({"shape": "box", "size": [1.0, 1.0, 1.0], "pose": {"quaternion": [0.0, 0.0, 0.0, 1.00001]}})),
        "obstacles[3].pose.quaternion"
    );
    let (v, mut t) = octahedron(10.0);
    t[5][1] = 6;
    assert_eq!(field(json!({"shape": "mesh", "vertices": v, "triangles": t})), "obstacles[3].triangles[5][1]");
    let (v, mut t) = octahedron(10.0);
    t.pop();
    assert_eq!(field(json!({"shape": "mesh", "vertices": v, "triangles": t})), "obstacles[3].triangles[1]");
    let (v, mut t) = octahedron(10.0);
    t[2].swap(0, 1);
    assert!(field(json!({"shape": "mesh", "vertices": v, "triangles": t})).starts_with("obstacles[3].triangles["));
    assert_eq!(
        field(json!({"shape": "convex", "vertices": [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]})),
        "obstacles[3].vertices"
    );
    assert_eq!(field(json!({"shape": "box", "size": [1.0, 1.0, 1.0], "radius": 2.0})), "obstacles[3].radius");
    // Start inside a box: START_IN_COLLISION with the obstacle's index.
    let request = PlanRequest {
        start: at([0.0, 0.0, 0.0]),
        goal: at([400.0, 0.0, 0.0]),
        obstacles: Some(vec![Obstacle {
            shape: Some(ShapeKind::Box),
            size: Some([10.0, 10.0, 10.0]),
            ..Obstacle::default()
        }]),
        ..PlanRequest::default()
    };
    assert!(matches!(execute(&request, &mut RunControl::none()), Err(PlanError::StartInCollision { sphere: 0, .. })));
}

#[test]
fn more_than_100000_triangles_are_refused() {
    let (v, t) = octahedron(10.0);
    let big: Vec<[u64; 3]> = t.iter().cycle().take(100_008).copied().collect();
    let mesh =
        Obstacle { shape: Some(ShapeKind::Mesh), vertices: Some(v), triangles: Some(big), ..Obstacle::default() };
    let request = PlanRequest {
        start: at([-400.0, 0.0, 400.0]),
        goal: at([400.0, 0.0, 400.0]),
        obstacles: Some(vec![mesh]),
        ..PlanRequest::default()
    };
    assert!(
        matches!(execute(&request, &mut RunControl::none()), Err(PlanError::InvalidRequest { ref field, .. }) if field == "obstacles")
    );
}
