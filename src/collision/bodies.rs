//! The collision bodies of a general robot ([`RobotModel`]: a URDF arm's link geometry, or a
//! D-H arm's capsules) for [`crate::collision::model::CollisionModel`]: every link shape is one body
//! on one moving frame of the chain, with its bounding ball (for the motion bound and culling).
//! Balls (the MotionBenchMaker spheres URDF) are measured analytically; other shapes by parry.
//!
//! Self-collision pairs are body pairs of the robot's link pairs
//! ([`RobotModel::self_pairs`]: not SRDF-disabled, not one rigid body, not joined by one joint).

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, SharedShape};

use crate::geometry::{RobotBody, Solids, Sphere, ball_cover};
use crate::kinematics::robot::model::frame_pose;
use crate::kinematics::{Frame, RobotModel};
use crate::math::{Real, Vec3};

/// Most chain joints (the frames live on the stack).
const MAX_FRAMES: usize = crate::kinematics::robot::arm::MAX_JOINTS + 1;

/// One collision body: a link shape fixed in a moving frame of the chain.
#[derive(Clone)]
pub struct Body {
    /// Index of the link in [`RobotModel::links`].
    pub link: usize,
    /// The chain's moving frame that carries it (0 = world, `k` = after joint `k`).
    pub frame: usize,
    /// Shape pose in that moving frame (mm).
    pub local: Frame,
    /// The shape.
    pub shape: SharedShape,
    /// `Some(radius)` when the shape is a ball centred on `local.origin` (mm).
    pub ball: Option<Real>,
    /// Centre of a ball holding the shape, in the moving frame (mm).
    pub center: Vec3,
    /// Radius of that ball (mm).
    pub radius: Real,
    /// How far inside the shape the link's surface lies for self-collision (mm).
    pub self_inset: Real,
}

impl std::fmt::Debug for Body {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Body").field("link", &self.link).field("frame", &self.frame).field("ball", &self.ball).finish()
    }
}

/// A robot's bodies, ready for per-configuration distance queries.
#[derive(Debug, Clone)]
pub struct RobotBodies {
    /// The chain (the same code as FK).
    pub chain: crate::kinematics::KinematicChain,
    /// Link names, by link index.
    pub link_names: Vec<String>,
    /// The bodies, in link order.
    pub bodies: Vec<Body>,
    /// Checked self-collision body pairs `(i, j)`, `frame[i] ≤ frame[j]`.
    pub pairs: Vec<(usize, usize)>,
    /// Per link with bodies, the body range `start..end` (bodies of a link are contiguous).
    pub groups: Vec<(usize, usize)>,
    /// Per group, a ball holding all its bodies in their (common) moving frame.
    pub group_balls: Vec<GroupBall>,
    /// Per checked pair, the two links' insets added (mm).
    pub pair_insets: Vec<Real>,
    /// The checked pairs by link pair: contiguous ranges of [`Self::pairs`].
    pub pair_blocks: Vec<PairBlock>,
    /// Per chain joint, the longest slide of a prismatic joint within its limits (mm; 0 for a
    /// revolute joint): how much it may lengthen the chain.
    pub travel: Vec<Real>,
    /// Bodies from this index on are world objects ([`RobotModel::obstacle_pairs`]): fixed in
    /// the world, checked against links through their pairs, never against the obstacles.
    pub world_from: usize,
    /// Pairs from this index on (and pair blocks from [`Self::world_blocks_from`]) are
    /// link-against-world-object pairs, which keep the obstacle clearance.
    pub world_pairs_from: usize,
    /// First pair block of the link-against-world-object pairs.
    pub world_blocks_from: usize,
    /// For a mesh robot, every body's balls ([`Self::collision_balls`]); empty otherwise.
    pub covers: Vec<CollisionBall>,
}

/// One ball of a robot for sphere checks, fixed in a moving frame of the chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionBall {
    /// The body it is or covers (index into [`RobotBodies::bodies`]).
    pub body: usize,
    /// The moving frame carrying it.
    pub frame: usize,
    /// Centre in that frame (mm).
    pub center: Vec3,
    /// Radius (mm).
    pub radius: Real,
    /// True when the ball is the body; false when it is one of the balls covering it.
    pub exact: bool,
}

/// A ball holding every body of one link, fixed in the link's moving frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupBall {
    /// The moving frame carrying the link.
    pub frame: usize,
    /// Centre in that frame (mm).
    pub center: Vec3,
    /// Radius (mm).
    pub radius: Real,
}

/// The checked pairs of one link pair: `pairs[start..end]`, between the bodies of groups `a`
/// and `b`, with the links' insets added (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairBlock {
    /// Group (index into [`RobotBodies::groups`]) of the first bodies.
    pub a: usize,
    /// Group of the second bodies.
    pub b: usize,
    /// First pair.
    pub start: usize,
    /// One past the last pair.
    pub end: usize,
    /// The two links' insets added (mm).
    pub inset: Real,
}

/// The ball holding `bodies` (all on one frame): centred on their boxes' middle.
fn group_ball(bodies: &[Body]) -> GroupBall {
    let mut lo = Vec3::repeat(Real::INFINITY);
    let mut hi = Vec3::repeat(Real::NEG_INFINITY);
    for b in bodies {
        lo = lo.inf(&b.center.add_scalar(-b.radius));
        hi = hi.sup(&b.center.add_scalar(b.radius));
    }
    let center = 0.5 * (lo + hi);
    let radius = bodies.iter().map(|b| (b.center - center).norm() + b.radius).fold(0.0, Real::max);
    GroupBall { frame: bodies[0].frame, center, radius }
}

/// The balls of every body when some body is a convex hull (a mesh robot): a ball body
/// itself, the covering balls of a hull, box or cylinder, the bounding ball of anything else.
fn cover_bodies(bodies: &[Body]) -> Vec<CollisionBall> {
    if !bodies.iter().any(|b| ball_cover::is_hull(b.shape.as_ref())) {
        return Vec::new();
    }
    let mut out = Vec::new();
    for (i, b) in bodies.iter().enumerate() {
        let one =
            |center: Vec3, radius: Real, exact: bool| CollisionBall { body: i, frame: b.frame, center, radius, exact };
        if let Some(r) = b.ball {
            out.push(one(b.center, r, true));
            continue;
        }
        match ball_cover::cover_shape(b.shape.as_ref()).filter(|c| !c.is_empty()) {
            Some(cover) => {
                out.extend(cover.iter().map(|c| one(b.local.rotation * c.center + b.local.origin, c.radius, false)))
            }
            None => out.push(one(b.center, b.radius, false)),
        }
    }
    out
}

/// The closest obstacle of a body: `(body, signed distance less clearance (mm), obstacle's
/// request index)`.
pub type ObstacleHit = (usize, Real, usize);
/// The closest self pair: `(pair index, signed distance (mm))`.
pub type PairHit = (usize, Real);

/// The world pose of a body: world-space centre (mm) and parry pose.
struct Placed {
    center: Vector,
    pose: Option<Pose>,
}

fn to_vector(v: &Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

impl RobotBodies {
    /// The bodies of `robot`; with `self_collision`, its link pairs as body pairs.
    pub fn new(robot: &RobotModel, self_collision: bool) -> Self {
        let mut bodies = Vec::new();
        for (l, link) in robot.links.iter().enumerate() {
            for s in &link.shapes {
                let local = link.offset.then(&s.local);
                let sphere = s.shape.compute_local_bounding_sphere();
                let c = sphere.center();
                let center = local.rotation * Vec3::new(c.x, c.y, c.z) + local.origin;
                let ball = s.shape.as_ball().filter(|_| c.length() == 0.0).map(|b| b.radius);
                bodies.push(Body {
                    link: l,
                    frame: link.frame,
                    local,
                    shape: s.shape.clone(),
                    ball,
                    center,
                    radius: sphere.radius(),
                    self_inset: link.self_inset,
                });
            }
        }
        let link_pairs: &[(usize, usize)] = if self_collision { &robot.self_pairs } else { &[] };
        let world_pairs = &robot.obstacle_pairs;
        let travel = robot
            .chain
            .joints
            .iter()
            .map(|j| match (j.motion, robot.joint_limits.get(j.var)) {
                (crate::kinematics::JointMotion::Prismatic, Some(l)) => {
                    (j.scale.abs() * l.min.abs().max(l.max.abs()) + j.offset.abs())
                        * crate::kinematics::robot::chain::MM_PER_M
                }
                _ => 0.0,
            })
            .collect();
        let link_names = robot.links.iter().map(|l| l.name.clone()).collect();
        Self::from_parts(robot.chain.clone(), link_names, bodies, link_pairs, world_pairs, travel)
    }

    /// The bodies `bodies` (in link order) on `chain`, checked against each other on the link
    /// pairs `link_pairs`, and links against world objects on `world_pairs` (link, world
    /// object's link; [`RobotModel::obstacle_pairs`]); `travel` as [`Self::travel`]. A robot with a convex hull among its
    /// bodies also gets its covering balls ([`Self::collision_balls`]).
    pub fn from_parts(
        chain: crate::kinematics::KinematicChain,
        link_names: Vec<String>,
        bodies: Vec<Body>,
        link_pairs: &[(usize, usize)],
        world_pairs: &[(usize, usize)],
        travel: Vec<Real>,
    ) -> Self {
        let mut by_link: Vec<Vec<usize>> = vec![Vec::new(); link_names.len()];
        for (i, b) in bodies.iter().enumerate() {
            if let Some(l) = by_link.get_mut(b.link) {
                l.push(i);
            }
        }
        let groups: Vec<(usize, usize)> =
            by_link.iter().filter(|b| !b.is_empty()).map(|b| (b[0], b[b.len() - 1] + 1)).collect();
        let mut group_of = vec![usize::MAX; by_link.len()];
        for (g, l) in by_link.iter().enumerate().filter(|(_, b)| !b.is_empty()).map(|(l, _)| l).enumerate() {
            group_of[l] = g;
        }
        let mut pairs = Vec::new();
        let mut pair_blocks = Vec::new();
        let (mut world_pairs_from, mut world_blocks_from) = (0, 0);
        for (k, &(a, b)) in link_pairs.iter().chain(world_pairs).enumerate() {
            if k == link_pairs.len() {
                (world_pairs_from, world_blocks_from) = (pairs.len(), pair_blocks.len());
            }
            let (Some(on_a), Some(on_b)) = (by_link.get(a), by_link.get(b)) else { continue };
            let start = pairs.len();
            for &i in on_a {
                for &j in on_b {
                    pairs.push(if bodies[i].frame <= bodies[j].frame { (i, j) } else { (j, i) });
                }
            }
            if pairs.len() > start {
                let inset = bodies[on_a[0]].self_inset + bodies[on_b[0]].self_inset;
                pair_blocks.push(PairBlock { a: group_of[a], b: group_of[b], start, end: pairs.len(), inset });
            }
        }
        if world_pairs.is_empty() {
            (world_pairs_from, world_blocks_from) = (pairs.len(), pair_blocks.len());
        }
        let world_link = world_pairs.iter().map(|p| p.1).min().unwrap_or(usize::MAX);
        let world_from = bodies.iter().position(|b| b.link >= world_link).unwrap_or(bodies.len());
        let group_balls = groups.iter().map(|&(s, e)| group_ball(&bodies[s..e])).collect();
        let pair_insets = pairs.iter().map(|&(i, j)| bodies[i].self_inset + bodies[j].self_inset).collect();
        let covers = cover_bodies(&bodies);
        Self {
            travel,
            chain,
            link_names,
            bodies,
            pairs,
            groups,
            group_balls,
            pair_insets,
            pair_blocks,
            world_from,
            world_pairs_from,
            world_blocks_from,
            covers,
        }
    }

    /// Every ball of the robot for sphere checks, in body order: a ball body itself
    /// (`exact`), or one of the balls covering another body (a proxy: its hit means "ask the
    /// exact check of that body"). Empty unless every body is a ball or some body is a
    /// convex hull (a mesh robot).
    pub fn collision_balls(&self) -> Vec<CollisionBall> {
        if self.covers.is_empty() {
            if !self.bodies.iter().all(|b| b.ball.is_some()) {
                return Vec::new();
            }
            return self
                .bodies
                .iter()
                .enumerate()
                .map(|(i, b)| CollisionBall {
                    body: i,
                    frame: b.frame,
                    center: b.center,
                    radius: b.ball.unwrap_or(b.radius),
                    exact: true,
                })
                .collect();
        }
        self.covers.clone()
    }

    /// The link pairs checked against each other (link indices), in [`Self::pair_blocks`] order.
    pub fn link_pairs(&self) -> Vec<(usize, usize)> {
        let link = |g: usize| self.groups.get(g).map_or(usize::MAX, |&(s, _)| self.bodies[s].link);
        self.pair_blocks.iter().map(|b| (link(b.a), link(b.b))).collect()
    }

    /// Keeps `clearance` (mm) between the links and the world objects of their pairs, as from
    /// every obstacle: their pairs' insets become `-clearance`.
    pub fn set_world_clearance(&mut self, clearance: Real) {
        self.pair_insets[self.world_pairs_from..].fill(-clearance);
        for block in &mut self.pair_blocks[self.world_blocks_from..] {
            block.inset = -clearance;
        }
    }

    /// True when body `i` is a world object (checked through its pairs only).
    pub fn is_world(&self, i: usize) -> bool {
        i >= self.world_from
    }

    /// Number of planned variables of the chain.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// Number of moving frames (world included; one per chain joint, mimic joints included).
    pub fn frame_count(&self) -> usize {
        self.chain.frame_count()
    }

    /// The moving frames for `q` (rad or m) into `frames`; returns the flange frame.
    fn frames(&self, q: &[Real], frames: &mut [Frame; MAX_FRAMES]) -> Frame {
        self.chain.frames_into(q, &mut frames[..self.frame_count()])
    }

    /// Key points for `q` (rad): the moving frames' origins, then the flange (last).
    pub fn polyline_into(&self, q: &[Real], pts: &mut Vec<Vector>) {
        let mut frames = [Frame::identity(); MAX_FRAMES];
        let flange = self.frames(q, &mut frames);
        pts.clear();
        pts.extend(frames[..self.frame_count()].iter().map(|f| to_vector(&f.origin)));
        pts.push(to_vector(&flange.origin));
    }

    fn place(&self, frames: &[Frame; MAX_FRAMES], out: &mut Vec<Placed>) {
        out.clear();
        for b in &self.bodies {
            let f = &frames[b.frame];
            let center = to_vector(&(f.rotation * b.center + f.origin));
            let pose = b.ball.is_none().then(|| frame_pose(&f.then(&b.local)));
            out.push(Placed { center, pose });
        }
    }

    /// Signed distance of body `i` (placed) to the nearest sphere and solid, less `clearance`
    /// (mm), with the obstacle's request index.
    fn obstacle_distance(
        &self,
        i: usize,
        p: &Placed,
        spheres: &[Sphere],
        solids: &Solids,
        clearance: Real,
        cap: Real,
    ) -> Option<(Real, usize)> {
        let b = &self.bodies[i];
        let mut best: Option<(Real, usize)> = None;
        let mut keep = |d: Real, k: usize| {
            if best.is_none_or(|(x, _)| d < x) {
                best = Some((d, k));
            }
        };
        for (k, s) in spheres.iter().enumerate() {
            let c = Vector::from_array(s.center);
            let d = match &p.pose {
                Some(pose) if b.ball.is_none() => {
                    shape_distance(pose, b.shape.as_ref(), &Pose::from_translation(c), &Ball::new(s.radius))
                }
                _ => p.center.distance(c) - b.ball.unwrap_or(b.radius) - s.radius,
            };
            keep(d - clearance, solids.sphere_index(k));
        }
        if !solids.is_empty() {
            let ball;
            let body = match (b.ball, &p.pose) {
                (None, Some(pose)) => RobotBody::Shape { shape: b.shape.as_ref(), pose: *pose },
                (r, _) => {
                    ball = Ball::new(r.unwrap_or(b.radius));
                    RobotBody::Shape { shape: &ball, pose: Pose::from_translation(p.center) }
                }
            };
            if let Some((d, k)) = solids.closest_to_body(&body, cap) {
                keep(d - clearance, k);
            }
        }
        best
    }

    /// Signed distance of self pair `k` (mm), the links' insets added.
    fn pair_distance(&self, k: usize, placed: &[Placed]) -> Real {
        let (i, j) = self.pairs[k];
        let (a, b) = (&self.bodies[i], &self.bodies[j]);
        let d = match (a.ball, b.ball) {
            (Some(ra), Some(rb)) => placed[i].center.distance(placed[j].center) - ra - rb,
            _ => {
                let pose = |p: &Placed| p.pose.unwrap_or_else(|| Pose::from_translation(p.center));
                shape_distance(&pose(&placed[i]), a.shape.as_ref(), &pose(&placed[j]), b.shape.as_ref())
            }
        };
        d + self.pair_insets[k]
    }

    /// Per-body obstacle clearances and per-pair self distances for `q` (rad), mm; `pts` gets
    /// the key points of [`Self::polyline_into`].
    #[allow(clippy::too_many_arguments)]
    pub fn clearances_into(
        &self,
        q: &[Real],
        pts: &mut Vec<Vector>,
        spheres: &[Sphere],
        solids: &Solids,
        clearance: Real,
        cap: Real,
        body_out: &mut Vec<Real>,
        pair_out: &mut Vec<Real>,
    ) {
        let mut frames = [Frame::identity(); MAX_FRAMES];
        let flange = self.frames(q, &mut frames);
        pts.clear();
        pts.extend(frames[..self.frame_count()].iter().map(|f| to_vector(&f.origin)));
        pts.push(to_vector(&flange.origin));
        let mut placed = Vec::with_capacity(self.bodies.len());
        self.place(&frames, &mut placed);
        body_out.clear();
        for (i, p) in placed.iter().enumerate() {
            let d = if self.is_world(i) {
                Real::INFINITY
            } else {
                self.obstacle_distance(i, p, spheres, solids, clearance, cap).map_or(Real::INFINITY, |(d, _)| d)
            };
            body_out.push(d);
        }
        pair_out.clear();
        pair_out.extend((0..self.pairs.len()).map(|k| self.pair_distance(k, &placed)));
    }

    /// The exact clearances of the bodies whose entry of `body_out` is at most `below` (mm) on
    /// entry, and the exact distances of the pairs whose entry of `pair_out` is (as
    /// [`Self::clearances_into`] measures them); every other entry is kept as it is (a lower
    /// bound from the robot's balls).
    #[allow(clippy::too_many_arguments)]
    pub fn refine_clearances(
        &self,
        q: &[Real],
        spheres: &[Sphere],
        solids: &Solids,
        clearance: Real,
        cap: Real,
        below: Real,
        body_out: &mut [Real],
        pair_out: &mut [Real],
    ) {
        if !body_out.iter().chain(pair_out.iter()).any(|d| *d <= below || d.is_nan()) {
            return;
        }
        let mut frames = [Frame::identity(); MAX_FRAMES];
        self.frames(q, &mut frames);
        let mut placed = Vec::with_capacity(self.bodies.len());
        self.place(&frames, &mut placed);
        for (i, (p, o)) in placed.iter().zip(body_out.iter_mut()).enumerate() {
            if *o <= below || o.is_nan() {
                *o = self.obstacle_distance(i, p, spheres, solids, clearance, cap).map_or(Real::INFINITY, |(d, _)| d);
            }
        }
        for (k, o) in pair_out.iter_mut().enumerate() {
            if *o <= below || o.is_nan() {
                *o = self.pair_distance(k, &placed);
            }
        }
    }

    /// The smallest exact signed distance (mm, as [`Self::closest`] measures it) of `q` (rad),
    /// given lower bounds of every body's clearance `body_lower` and of every pair's distance
    /// `pair_lower`: bodies and pairs are measured nearest bound first, until the next bound
    /// is no smaller than the smallest distance measured.
    #[allow(clippy::too_many_arguments)]
    pub fn smallest_distance(
        &self,
        q: &[Real],
        spheres: &[Sphere],
        solids: &Solids,
        clearance: Real,
        cap: Real,
        body_lower: &[Real],
        pair_lower: &[Real],
    ) -> Real {
        let mut order: Vec<(Real, usize)> = body_lower
            .iter()
            .copied()
            .enumerate()
            .map(|(i, d)| (d, i))
            .chain(pair_lower.iter().copied().enumerate().map(|(k, d)| (d, body_lower.len() + k)))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut frames = [Frame::identity(); MAX_FRAMES];
        self.frames(q, &mut frames);
        let mut placed = Vec::with_capacity(self.bodies.len());
        self.place(&frames, &mut placed);
        let mut best = Real::INFINITY;
        for (lower, k) in order {
            if lower >= best {
                break;
            }
            let d = match k.checked_sub(body_lower.len()) {
                None => self
                    .obstacle_distance(k, &placed[k], spheres, solids, clearance, cap)
                    .map_or(Real::INFINITY, |(d, _)| d),
                Some(pair) => self.pair_distance(pair, &placed),
            };
            best = best.min(d);
        }
        best
    }

    /// The closest obstacle contact `(body, distance, obstacle)` and the closest self pair
    /// `(pair, distance)` of `q` (rad).
    pub fn closest(
        &self,
        q: &[Real],
        spheres: &[Sphere],
        solids: &Solids,
        clearance: Real,
        cap: Real,
    ) -> (Option<ObstacleHit>, Option<PairHit>) {
        let mut frames = [Frame::identity(); MAX_FRAMES];
        self.frames(q, &mut frames);
        let mut placed = Vec::with_capacity(self.bodies.len());
        self.place(&frames, &mut placed);
        let mut obstacle: Option<(usize, Real, usize)> = None;
        for (i, p) in placed.iter().enumerate().take(self.world_from) {
            if let Some((d, k)) = self.obstacle_distance(i, p, spheres, solids, clearance, cap)
                && obstacle.is_none_or(|(_, x, _)| d < x)
            {
                obstacle = Some((i, d, k));
            }
        }
        let mut pair: Option<(usize, Real)> = None;
        for k in 0..self.pairs.len() {
            let d = self.pair_distance(k, &placed);
            if pair.is_none_or(|(_, x)| d < x) {
                pair = Some((k, d));
            }
        }
        (obstacle, pair)
    }

    /// The flange point for `q` (rad), mm.
    pub fn tool_point(&self, q: &[Real]) -> Vector {
        to_vector(&self.chain.flange(q).origin)
    }
}

/// Signed distance between two posed shapes (mm): parry's distance, or minus the penetration
/// depth when they overlap.
pub fn shape_distance(
    pa: &Pose,
    a: &dyn parry3d_f64::shape::Shape,
    pb: &Pose,
    b: &dyn parry3d_f64::shape::Shape,
) -> Real {
    let d = query::distance(pa, a, pb, b).map_or(0.0, |d| d.distance);
    if d > 0.0 {
        return d;
    }
    match query::contact(pa, a, pb, b, 0.0) {
        Ok(Some(c)) => c.dist.min(0.0),
        _ => 0.0,
    }
}
