//! The robot part of a request's planning scene applied to its arm: a URDF arm gets its
//! attached objects, allowed collisions and padding ([`crate::kinematics::robot::scene`]); a
//! D-H arm carries attached objects as `payload_shapes` on its tool frame (their self-collision
//! exclusions are those of payload shapes), and the matrix and padding are listed as ignored.

use super::PlanError;
use crate::geometry::ShapeKind;
use crate::geometry::scene_robot::SceneRobot;
use crate::kinematics::Robot;

/// `robot` with `scene` applied; `ignored` gets what a D-H arm cannot use.
pub fn apply_scene(robot: Robot, scene: &SceneRobot, ignored: &mut Vec<String>) -> Result<Robot, PlanError> {
    let Some(dh) = robot.dh_arm() else { return Ok(robot.with_scene(scene)?) };
    let mut arm = dh.clone();
    let flange = format!("link_{}", arm.dh.len());
    for object in &scene.attached {
        let on_tool = object.link == "tool" || (object.link == flange && arm.tool.is_none());
        if !on_tool {
            return Err(PlanError::invalid(
                format!("{}.link_name", object.field),
                format!(
                    "is \"{}\"; a D-H arm carries parts on its tool frame: link_name \"tool\"{}",
                    object.link,
                    if arm.tool.is_none() { format!(" (or \"{flange}\")") } else { String::new() }
                ),
            ));
        }
        for (k, shape) in object.shapes.iter().enumerate() {
            if matches!(shape.kind(), ShapeKind::Convex | ShapeKind::Mesh) {
                return Err(PlanError::invalid(
                    format!("{}.object.meshes[{k}]", object.field),
                    "a part carried by a D-H arm is made of spheres, boxes, cylinders or capsules",
                ));
            }
            arm.payload_shapes.push(shape.clone());
        }
    }
    arm.validate("planning_scene.robot_state.attached_collision_objects")?;
    if !scene.allowed.is_empty() || !scene.allowed_always.is_empty() {
        ignored.push("planning_scene.allowed_collision_matrix (a D-H arm's link pairs are fixed)".to_owned());
    }
    if !scene.joint_values.is_empty() {
        ignored.push("planning_scene.robot_state.joint_state (a D-H arm has no joint off its chain)".to_owned());
    }
    if !scene.padding.is_empty() {
        ignored.push("planning_scene.link_padding (a D-H arm's capsules have their own link_radius)".to_owned());
    }
    Ok(robot.with_dh_arm(|a| *a = arm))
}
