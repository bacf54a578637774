//! A robot model with the robot's part of a MoveIt scene applied ([`SceneRobot`]): link
//! padding grows each named link's shapes (the Minkowski sum with a ball: balls and capsules
//! get a larger radius, boxes, cylinders and convex hulls a rounded border), each attached
//! object becomes a link on its link's moving frame (so its motion bound is its link's), and
//! the checked pairs drop those the allowed-collision matrix allows. An attached object is
//! checked against every other link except its own link and its `touch_links`. A world object
//! the matrix lets touch some links becomes a link fixed in the world, checked as an obstacle
//! against every link the matrix does not let it touch ([`RobotModel::obstacle_pairs`]).

use parry3d_f64::shape::SharedShape;

use super::model::{LinkShape, RobotLink, RobotModel};
use crate::geometry::obstacle::Built;
use crate::geometry::scene_robot::SceneRobot;
use crate::geometry::{GeometryError, Obstacle};
use crate::kinematics::KinematicsError;
use crate::limits::MAX_LENGTH_MM;
use crate::math::{Mat3, Real, Vec3};

fn to_kinematics(e: GeometryError) -> KinematicsError {
    let GeometryError::InvalidField { field, message } = e;
    KinematicsError::field(field, message)
}

/// `shape` grown by `pad` (mm) in every direction; `None` for a shape that cannot be grown.
fn padded(shape: &SharedShape, pad: Real) -> Option<SharedShape> {
    if let Some(b) = shape.as_ball() {
        return Some(SharedShape::ball(b.radius + pad));
    }
    if let Some(c) = shape.as_capsule() {
        return Some(SharedShape::capsule(c.segment.a, c.segment.b, c.radius + pad));
    }
    if let Some(c) = shape.as_cuboid() {
        let h = c.half_extents;
        return Some(SharedShape::round_cuboid(h.x, h.y, h.z, pad));
    }
    if let Some(c) = shape.as_cylinder() {
        return Some(SharedShape::round_cylinder(c.half_height, c.radius, pad));
    }
    if let Some(p) = shape.as_convex_polyhedron() {
        return SharedShape::round_convex_hull(p.points(), pad);
    }
    None
}

/// The shapes of one attached object (posed in its link frame, mm).
fn object_shapes(field: &str, shapes: &[Obstacle]) -> Result<Vec<LinkShape>, KinematicsError> {
    let mut out = Vec::with_capacity(shapes.len());
    for (i, o) in shapes.iter().enumerate() {
        let f = format!("{field}.object.shapes[{i}]");
        out.push(match o.build(&f, i, MAX_LENGTH_MM).map_err(to_kinematics)? {
            Built::Sphere(s) => LinkShape {
                local: super::frame::Frame { rotation: Mat3::identity(), origin: Vec3::from(s.center) },
                shape: SharedShape::ball(s.radius),
            },
            Built::Solid(solid) => {
                let (shape, pose) = solid.shared_shape();
                LinkShape { local: super::tool_shapes::parry_frame(&pose), shape }
            }
        });
    }
    Ok(out)
}

/// `model` with `scene` applied; unknown link names are refused, naming the field.
pub fn apply(model: &RobotModel, scene: &SceneRobot) -> Result<RobotModel, KinematicsError> {
    let mut robot = model.clone();
    for (k, (name, pad)) in scene.padding.iter().enumerate() {
        let field = format!("planning_scene.link_padding[{k}]");
        let l = robot.link_index(name).ok_or_else(|| {
            KinematicsError::field(format!("{field}.link_name"), format!("no link \"{name}\" in the robot"))
        })?;
        for s in &mut robot.links[l].shapes {
            s.shape = padded(&s.shape, *pad).ok_or_else(|| {
                KinematicsError::field(field.clone(), format!("a shape of link \"{name}\" cannot be padded (a mesh)"))
            })?;
        }
    }
    let names: Vec<String> = robot.links.iter().map(|l| l.name.clone()).collect();
    robot.self_pairs.retain(|&(a, b)| !scene.allows(&names[a], &names[b]));
    let base = robot.links.len();
    for object in &scene.attached {
        let l = robot.link_index(&object.link).filter(|&l| l < base).ok_or_else(|| {
            KinematicsError::field(
                format!("{}.link_name", object.field),
                format!("no link \"{}\" in the robot", object.link),
            )
        })?;
        if robot.link_index(&object.id).is_some() {
            return Err(KinematicsError::field(
                format!("{}.object.id", object.field),
                format!("\"{}\" is already a link or an attached object", object.id),
            ));
        }
        let shapes = object_shapes(&object.field, &object.shapes)?;
        let n = robot.links.len();
        robot.links.push(RobotLink {
            name: object.id.clone(),
            frame: robot.links[l].frame,
            offset: robot.links[l].offset,
            shapes,
            self_inset: 0.0,
        });
        for j in 0..n {
            let other = &robot.links[j];
            // Parts on one link move as one body with it.
            let attached_here = j >= base && scene.attached.iter().any(|a| a.id == other.name && a.link == object.link);
            if j == l
                || other.shapes.is_empty()
                || attached_here
                || object.touch_links.contains(&other.name)
                || scene.allows(&object.id, &other.name)
            {
                continue;
            }
            robot.self_pairs.push((j, n));
        }
    }
    for object in &scene.world_objects {
        if robot.link_index(&object.id).is_some() {
            return Err(KinematicsError::field(
                format!("{}.id", object.field),
                format!(
                    "\"{}\" is also a link or an attached object; the allowed-collision matrix names each once",
                    object.id
                ),
            ));
        }
        let shapes = object_shapes(&object.field, &object.shapes)?;
        let n = robot.links.len();
        let pairs: Vec<(usize, usize)> = (0..n)
            .filter(|&j| {
                let other = &robot.links[j];
                let world = scene.world_objects.iter().any(|w| w.id == other.name);
                !other.shapes.is_empty() && !world && !scene.allows(&object.id, &other.name)
            })
            .map(|j| (j, n))
            .collect();
        // Allowed to touch every link: nothing to check.
        if pairs.is_empty() {
            continue;
        }
        // Fixed in the world (frame 0), so its motion bound against a link is the link's. World
        // objects are the last links.
        robot.links.push(RobotLink {
            name: object.id.clone(),
            frame: 0,
            offset: super::frame::Frame::identity(),
            shapes,
            self_inset: 0.0,
        });
        robot.obstacle_pairs.extend(pairs);
    }
    Ok(robot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::math::{Pose, Vector};
    use parry3d_f64::query;

    #[test]
    fn padding_grows_the_distance_by_the_pad() {
        let ball = SharedShape::ball(1.0);
        let cube = SharedShape::cuboid(1.0, 1.0, 1.0);
        for shape in [&ball, &cube] {
            let grown = padded(shape, 0.5).unwrap();
            let far = Pose::from_translation(Vector::new(10.0, 0.0, 0.0));
            let at = Pose::from_translation(Vector::ZERO);
            let probe = SharedShape::ball(1.0);
            let d0 = query::distance(&at, shape.as_ref(), &far, probe.as_ref()).map_or(0.0, |d| d.distance);
            let d1 = query::distance(&at, grown.as_ref(), &far, probe.as_ref()).map_or(0.0, |d| d.distance);
            assert!((d0 - d1 - 0.5).abs() < 1e-6, "{d0} {d1}");
        }
    }
}
