//! The robot's collision bodies as drawable shapes, and poses as `[x, y, z, qx, qy, qz, qw]`.

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::Shape;
use parry3d_f64::transformation::convex_hull;

use super::{BodyShape, MAX_HULL_VERTICES, Pose7, SceneBody, SceneLink, SceneRobot};
use crate::kinematics::robot::model::frame_pose;
use crate::kinematics::{Frame, RobotModel};

/// A parry pose as `[x, y, z, qx, qy, qz, qw]`.
pub fn pose7(p: &Pose) -> Pose7 {
    let (t, r) = (p.translation, p.rotation);
    [t.x, t.y, t.z, r.x, r.y, r.z, r.w]
}

/// A kinematics frame as `[x, y, z, qx, qy, qz, qw]`.
pub fn frame7(f: &Frame) -> Pose7 {
    pose7(&frame_pose(f))
}

fn xyz(v: Vector) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// A triangle mesh, its hull recomputed from an even subsample when it has more than
/// [`MAX_HULL_VERTICES`] vertices.
fn bounded_mesh(vertices: Vec<Vector>, triangles: Vec<[u32; 3]>) -> BodyShape {
    let (vertices, triangles) = if vertices.len() > MAX_HULL_VERTICES {
        let step = vertices.len().div_ceil(MAX_HULL_VERTICES);
        let kept: Vec<Vector> = vertices.iter().step_by(step).copied().collect();
        convex_hull(&kept)
    } else {
        (vertices, triangles)
    };
    BodyShape::Mesh { vertices: vertices.into_iter().map(xyz).collect(), triangles }
}

/// The drawable parts of `shape` at `pose` (in the link frame): compounds flattened; a shape
/// with no drawable kind becomes its bounding box.
fn parts(shape: &dyn Shape, pose: Pose, out: &mut Vec<SceneBody>) {
    let mut push = |shape: BodyShape| out.push(SceneBody { pose: pose7(&pose), shape });
    if let Some(b) = shape.as_ball() {
        push(BodyShape::Ball { radius: b.radius });
    } else if let Some(c) = shape.as_capsule() {
        push(BodyShape::Capsule { a: xyz(c.segment.a), b: xyz(c.segment.b), radius: c.radius });
    } else if let Some(c) = shape.as_cuboid() {
        push(BodyShape::Cuboid { half_extents: xyz(c.half_extents) });
    } else if let Some(c) = shape.as_cylinder() {
        push(BodyShape::Cylinder { half_height: c.half_height, radius: c.radius });
    } else if let Some(c) = shape.as_convex_polyhedron() {
        let (v, t) = c.to_trimesh();
        push(bounded_mesh(v, t));
    } else if let Some(m) = shape.as_trimesh() {
        push(bounded_mesh(m.vertices().to_vec(), m.indices().to_vec()));
    } else if let Some(c) = shape.as_compound() {
        for (local, s) in c.shapes() {
            parts(s.as_ref(), pose * *local, out);
        }
    } else {
        let bb = shape.compute_local_aabb();
        let centre = Pose::from_translation(bb.center());
        out.push(SceneBody {
            pose: pose7(&(pose * centre)),
            shape: BodyShape::Cuboid { half_extents: xyz(bb.half_extents()) },
        });
    }
}

/// Every link of `robot` with its bodies in the link frame.
pub fn scene_robot(robot: &RobotModel) -> SceneRobot {
    let links = robot
        .links
        .iter()
        .map(|link| {
            let mut bodies = Vec::new();
            for s in &link.shapes {
                parts(s.shape.as_ref(), frame_pose(&s.local), &mut bodies);
            }
            SceneLink { name: link.name.clone(), bodies }
        })
        .collect();
    SceneRobot { name: robot.name.clone(), links }
}
