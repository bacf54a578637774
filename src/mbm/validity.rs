//! Is a configuration valid for the benchmark: no link pair of the robot's self-collision pairs
//! overlapping, no world object inside a link the allowed-collision matrix does not let it
//! touch ([`RobotModel::obstacle_pairs`]), and no other collision shape inside an obstacle of
//! the scene (the sign of the exact parry3d distance). The robot is the one the plan uses: the
//! scene's matrix, attached objects and padding applied.

use parry3d_f64::math::Pose as ParryPose;
use parry3d_f64::query;
use parry3d_f64::shape::Ball;

use crate::geometry::RobotBody;
use crate::kinematics::RobotModel;
use crate::kinematics::robot::model::signed_distance;
use crate::math::Real;
use crate::pipeline::obstacles::World;

/// Distance (mm) below which a closest-solid query may stop: only the sign matters here.
const SIGN_REACH_MM: Real = 1.0;

/// True when `q` (rad) is collision-free: robot against itself (its checked pairs) and against
/// every sphere and solid of `world`.
pub fn configuration_free(robot: &RobotModel, world: &World, q: &[Real]) -> bool {
    if robot.self_distance(q).is_some_and(|c| c.distance < 0.0) {
        return false;
    }
    let placed = robot.shapes_at(q);
    let world_object = |link: usize| robot.obstacle_pairs.iter().any(|&(_, w)| w == link);
    for &(link, object) in &robot.obstacle_pairs {
        let (on_link, on_object) =
            (placed.iter().filter(|p| p.link == link), placed.iter().filter(|p| p.link == object));
        let mut pairs = on_link.flat_map(|a| on_object.clone().map(move |b| (a, b)));
        if pairs.any(|(a, b)| signed_distance(a, b) < 0.0) {
            return false;
        }
    }
    // A world object is not checked against the other obstacles.
    placed.iter().filter(|p| !world_object(p.link)).all(|p| {
        let body = RobotBody::Shape { shape: p.shape.as_ref(), pose: p.pose };
        let solids_clear = world.solids.closest_to_body(&body, SIGN_REACH_MM).is_none_or(|(d, _)| d >= 0.0);
        solids_clear
            && world.spheres.iter().all(|s| {
                let at =
                    ParryPose::from_translation(parry3d_f64::math::Vector::new(s.center[0], s.center[1], s.center[2]));
                query::distance(&p.pose, p.shape.as_ref(), &at, &Ball::new(s.radius)).is_ok_and(|d| d.distance > 0.0)
            })
    })
}
