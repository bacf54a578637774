//! Is a configuration valid for the benchmark: no link pair of the robot's self-collision pairs
//! overlapping, and no collision shape inside an obstacle of the scene (the sign of the exact
//! parry3d distance).

use parry3d_f64::math::Pose as ParryPose;
use parry3d_f64::query;
use parry3d_f64::shape::Ball;

use crate::geometry::RobotBody;
use crate::kinematics::RobotModel;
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
    placed.iter().all(|p| {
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
