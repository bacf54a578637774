//! Where a contact of the collision model lies: the closest points of the two bodies it names,
//! by parry3d over the robot model's link shapes at that configuration.

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Shape, SharedShape};

use crate::collision::model::{CollisionModel, Contact};
use crate::kinematics::robot::model::signed_distance;
use crate::kinematics::{PlacedShape, RobotModel};
use crate::math::Real;
use crate::pipeline::validated::Validated;

/// What a contact names and where: the pair, its kind and the closest points (mm).
pub struct Located {
    /// Link and obstacle name, or two links.
    pub pair: [String; 2],
    /// `obstacle` or `self`.
    pub kind: &'static str,
    /// Closest point on the first body (mm).
    pub point: [Real; 3],
    /// Closest point on the second body (mm).
    pub other_point: [Real; 3],
}

/// The name errors give obstacle `index`: its `id`, else `obstacles[i]`.
pub fn obstacle_name(valid: &Validated, index: usize) -> String {
    valid.solids.id(index).map_or_else(|| format!("obstacles[{index}]"), str::to_owned)
}

/// The obstacle of request index `index` as a parry shape at its pose.
pub fn obstacle_shape(valid: &Validated, index: usize) -> Option<(SharedShape, Pose)> {
    if let Some(k) = (0..valid.obstacles.len()).find(|&k| valid.solids.sphere_index(k) == index) {
        let s = valid.obstacles[k];
        return Some((SharedShape::new(Ball::new(s.radius)), Pose::from_translation(Vector::from_array(s.center))));
    }
    valid.solids.all().iter().find(|s| s.index == index).map(|s| s.shared_shape())
}

/// The closest points of two shapes (mm): parry's contact points with an unbounded prediction,
/// else the closest points, else the two poses' origins.
pub fn points(a: &Pose, ga: &dyn Shape, b: &Pose, gb: &dyn Shape) -> ([Real; 3], [Real; 3]) {
    if let Ok(Some(c)) = query::contact(a, ga, b, gb, Real::MAX / 4.0) {
        return (c.point1.to_array(), c.point2.to_array());
    }
    match query::closest_points(a, ga, b, gb, Real::MAX / 4.0) {
        Ok(query::ClosestPoints::WithinMargin(p, q)) => (p.to_array(), q.to_array()),
        _ => (a.translation.to_array(), b.translation.to_array()),
    }
}

/// The placed shapes of link `name` at `q`.
fn link_shapes<'a>(robot: &'a RobotModel, placed: &[PlacedShape<'a>], name: &str) -> Vec<PlacedShape<'a>> {
    let Some(link) = robot.link_index(name) else { return Vec::new() };
    placed.iter().filter(|p| p.link == link).copied().collect()
}

/// Locates `contact` of configuration `q` (rad) on `robot`'s shapes; `None` when the link it
/// names has no shapes.
pub fn locate(
    robot: &RobotModel,
    model: &CollisionModel,
    valid: &Validated,
    q: &[Real],
    contact: &Contact,
) -> Option<Located> {
    let placed = robot.shapes_at(q);
    match *contact {
        Contact::Sphere { link, sphere: index, .. } | Contact::Obstacle { link, obstacle: index, .. } => {
            let name = model.link_name(link);
            let (shape, pose) = obstacle_shape(valid, index)?;
            let obstacle = PlacedShape { link: usize::MAX, pose, shape: &shape };
            let best = link_shapes(robot, &placed, &name)
                .into_iter()
                .min_by(|x, y| signed_distance(x, &obstacle).total_cmp(&signed_distance(y, &obstacle)))?;
            let (point, other_point) = points(&best.pose, best.shape.as_ref(), &pose, shape.as_ref());
            Some(Located { pair: [name, obstacle_name(valid, index)], kind: "obstacle", point, other_point })
        }
        Contact::SelfCollision { link, other, .. } => {
            let (a, b) = (model.link_name(link), model.link_name(other));
            let (sa, sb) = (link_shapes(robot, &placed, &a), link_shapes(robot, &placed, &b));
            let best = sa
                .iter()
                .flat_map(|x| sb.iter().map(move |y| (x, y)))
                .min_by(|p, r| signed_distance(p.0, p.1).total_cmp(&signed_distance(r.0, r.1)))?;
            let (x, y) = best;
            let (point, other_point) = points(&x.pose, x.shape.as_ref(), &y.pose, y.shape.as_ref());
            Some(Located { pair: [a, b], kind: "self", point, other_point })
        }
    }
}
