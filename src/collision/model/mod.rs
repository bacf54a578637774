//! The whole-arm collision model: link capsules against spheres (plus clearance) and against
//! each other. Two capsules per link, along the D-H `d` and `a` offsets, as
//! [`crate::kinematics::link_polyline`] lays them out; zero-length segments are no capsule.
//! The capsule–ball distance is parry3d's segment projection of the sphere centre.

use parry3d_f64::math::Vector;

use std::sync::Arc;

mod clearances;
pub use clearances::EXACT_BELOW_MM;

use crate::collision::batch::{BatchCore, Verdict};
use crate::collision::bodies::RobotBodies;
use crate::collision::covering::Covering;
use crate::collision::fast::FastScene;
use crate::geometry::{RobotBody, Solids, Sphere};
use crate::kinematics::{ArmSpec, DhConvention, RobotModel};
use crate::math::Real;

/// With a BVH over the solids, clearances to solids are capped here (mm): still lower bounds.
const SOLID_CLEARANCE_CAP: Real = 500.0;

/// Segments shorter than this (mm) are no capsule.
const MIN_CAPSULE_LENGTH: Real = 1e-9;

/// One link capsule: the polyline segment `[segment, segment + 1]` of `link_polyline`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapsuleSpec {
    /// Index of the segment in the link polyline (its first point); the "link" in errors.
    pub segment: usize,
    /// Length of the axis (mm); the same in every configuration.
    pub length: Real,
}

/// The closest contact of one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Contact {
    /// A link capsule against a sphere.
    Sphere {
        /// Polyline segment index of the capsule.
        link: usize,
        /// Index of the sphere in the request's obstacles.
        sphere: usize,
        /// Signed distance from the capsule surface to the sphere surface, less the clearance (mm).
        distance: Real,
    },
    /// Two non-adjacent link capsules.
    SelfCollision {
        /// Polyline segment index of the first capsule.
        link: usize,
        /// Polyline segment index of the second capsule.
        other: usize,
        /// Distance between the capsule surfaces (mm, negative inside).
        distance: Real,
    },
    /// A link capsule against a non-sphere obstacle (box, cylinder, capsule, convex, mesh).
    Obstacle {
        /// Polyline segment index of the capsule.
        link: usize,
        /// Index of the obstacle in the request's obstacles (planning scene objects after them).
        obstacle: usize,
        /// Signed distance from the capsule surface to the obstacle, less the clearance (mm).
        distance: Real,
    },
}

impl Contact {
    /// The signed distance (mm); negative means penetration.
    pub fn distance(&self) -> Real {
        match *self {
            Contact::Sphere { distance, .. }
            | Contact::SelfCollision { distance, .. }
            | Contact::Obstacle { distance, .. } => distance,
        }
    }
}

/// Precomputed D-H row: cached trig of the twist.
#[derive(Debug, Clone, Copy)]
struct Row {
    a: Real,
    d: Real,
    sa: Real,
    ca: Real,
    offset: Real,
}

/// The arm's capsules and the scene's spheres, ready for fast distance queries.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    rows: Vec<Row>,
    convention: DhConvention,
    tool: Vector,
    capsules: Vec<CapsuleSpec>,
    self_pairs: Vec<(usize, usize)>,
    centers: Vec<Vector>,
    reach: Vec<Real>,
    link_radius: Real,
    solids: Solids,
    clearance: Real,
    /// A general robot's bodies (URDF arms); `None` for the D-H capsule model above.
    robot: Option<Arc<RobotBodies>>,
    /// The spheres, for the general model.
    spheres: Vec<Sphere>,
    /// Per self pair: the motion bound's (level of the first body, segment of the second).
    pair_levels: Vec<(usize, usize)>,
    /// The obstacles laid out for the hot loop, when every robot body is a ball.
    fast: Option<Arc<FastScene>>,
    /// The batched core, when every robot body is a ball and every obstacle analytic.
    batch: Option<Arc<BatchCore>>,
    /// For a mesh robot, the model of its covering balls (a ball robot: the hot loop).
    proxy: Option<Arc<CollisionModel>>,
    /// For a mesh robot, which body and pair each covering ball and ball pair stands for.
    covering: Option<Arc<Covering>>,
}

/// Per-configuration clearances: per capsule (min over spheres) and per self-collision pair (mm).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Clearances {
    /// Per capsule: smallest signed distance to any sphere surface, less the clearance (mm).
    pub capsule: Vec<Real>,
    /// Per self-collision pair (same order as [`CollisionModel::self_pairs`]): surface distance (mm).
    pub pair: Vec<Real>,
}

impl Clearances {
    /// Makes `self` equal to `other`, reusing its buffers.
    pub fn assign(&mut self, other: &Clearances) {
        self.capsule.clone_from(&other.capsule);
        self.pair.clone_from(&other.pair);
    }

    /// Smallest value over capsules and pairs (mm); `+inf` when there is nothing to hit.
    pub fn min(&self) -> Real {
        self.capsule.iter().chain(&self.pair).copied().fold(Real::INFINITY, Real::min)
    }
}

impl CollisionModel {
    /// Builds the model for `arm` among `spheres`, keeping `clearance` (mm) from every sphere.
    /// Self-collision is off; see [`Self::with_self_collision`].
    pub fn new(arm: &ArmSpec, spheres: &[Sphere], clearance: Real) -> Self {
        Self::with_self_collision(arm, spheres, clearance, false)
    }

    /// As [`Self::new`], and with `self_collision` also non-adjacent capsule pairs, except those
    /// whose capsules in between are together no longer than two radii (they touch around the
    /// joints anyway).
    /// An arm with tool geometry (`tool_shapes`, `payload_shapes`) gets [`Self::for_arm`]'s model.
    pub fn with_self_collision(arm: &ArmSpec, spheres: &[Sphere], clearance: Real, self_collision: bool) -> Self {
        if arm.has_tool_geometry() {
            return Self::for_arm(arm, spheres, clearance, self_collision);
        }
        let rows: Vec<Row> = arm
            .dh
            .iter()
            .map(|r| {
                let (sa, ca) = r.alpha.sin_cos();
                Row { a: r.a, d: r.d, sa, ca, offset: r.theta_offset }
            })
            .collect();
        let tool = arm.tool.map_or(Vector::ZERO, |t| Vector::from_array(t.position));
        let mut lengths = Vec::with_capacity(2 * rows.len() + 1);
        for r in &rows {
            match arm.convention {
                DhConvention::Standard => lengths.extend([r.d.abs(), r.a.abs()]),
                DhConvention::Modified => lengths.extend([r.a.abs(), r.d.abs()]),
            }
        }
        lengths.push(tool.length());
        let capsules: Vec<CapsuleSpec> = lengths
            .iter()
            .enumerate()
            .filter(|(_, l)| **l > MIN_CAPSULE_LENGTH)
            .map(|(segment, &length)| CapsuleSpec { segment, length })
            .collect();
        let mut self_pairs = Vec::new();
        for i in 0..if self_collision { capsules.len() } else { 0 } {
            for j in i + 2..capsules.len() {
                let between: Real = capsules[i + 1..j].iter().map(|c| c.length).sum();
                if between > 2.0 * arm.link_radius {
                    self_pairs.push((i, j));
                }
            }
        }
        let pair_levels = self_pairs.iter().map(|&(i, j)| (capsules[i].segment, capsules[j].segment)).collect();
        Self {
            rows,
            convention: arm.convention,
            tool,
            capsules,
            self_pairs,
            centers: spheres.iter().map(|s| Vector::from_array(s.center)).collect(),
            reach: spheres.iter().map(|s| s.radius + arm.link_radius + clearance).collect(),
            link_radius: arm.link_radius,
            solids: Solids::default(),
            clearance,
            robot: None,
            spheres: Vec::new(),
            pair_levels,
            fast: None,
            batch: None,
            proxy: None,
            covering: None,
        }
    }

    /// The model of D-H arm `arm` as [`RobotModel::from_dh`] lays it out (link capsules and tool
    /// geometry as bodies), with its self-collision pairs when `self_collision`: what arm-mode
    /// planning checks, start to goal, inside the certificate. Without tool geometry and
    /// self-collision, the D-H capsule model of [`Self::new`] (bit for bit as before).
    pub fn for_arm(arm: &ArmSpec, spheres: &[Sphere], clearance: Real, self_collision: bool) -> Self {
        if arm.has_tool_geometry() || self_collision {
            Self::from_robot(&RobotModel::from_dh(arm), spheres, clearance, self_collision)
        } else {
            Self::new(arm, spheres, clearance)
        }
    }

    /// The model of a general robot (a URDF arm's link geometry) among `spheres`, keeping
    /// `clearance` (mm); with `self_collision` its checked link pairs too. Each link shape is
    /// one body: [`Self::capsules`] lists them (`segment` = body index, `length` = the
    /// diameter of its bounding ball), [`Contact`]'s `link` is the link index
    /// ([`Self::link_name`]).
    pub fn from_robot(robot: &RobotModel, spheres: &[Sphere], clearance: Real, self_collision: bool) -> Self {
        Self::from_robot_among(robot, spheres, Solids::default(), clearance, self_collision)
    }

    /// [`Self::from_robot`] among `solids` too, as [`Self::with_solids`] makes it, with the fast
    /// scene built once.
    pub fn from_robot_among(
        robot: &RobotModel,
        spheres: &[Sphere],
        solids: Solids,
        clearance: Real,
        self_collision: bool,
    ) -> Self {
        let mut bodies = RobotBodies::new(robot, self_collision);
        bodies.set_world_clearance(clearance);
        Self::from_bodies(bodies, spheres, solids, clearance)
    }

    /// [`Self::from_robot_among`] of a robot's bodies as they are laid out; a mesh robot's
    /// covering balls ([`Covering`]) get a model of their own ([`Self::covering_model`]).
    fn from_bodies(bodies: RobotBodies, spheres: &[Sphere], solids: Solids, clearance: Real) -> Self {
        let capsules =
            bodies.bodies.iter().enumerate().map(|(b, x)| CapsuleSpec { segment: b, length: 2.0 * x.radius }).collect();
        let pair_levels = bodies.pairs.iter().map(|&(i, j)| (bodies.bodies[i].frame, j)).collect();
        let fast =
            bodies.all_balls().then(|| Arc::new(FastScene::new(spheres, &solids, clearance, SOLID_CLEARANCE_CAP)));
        let batch = fast.as_ref().and_then(|_| BatchCore::new(&bodies, spheres, &solids, clearance)).map(Arc::new);
        let covering = Covering::of(&bodies).map(Arc::new);
        let proxy =
            covering.as_ref().map(|c| Arc::new(Self::from_bodies(c.balls.clone(), spheres, solids.clone(), clearance)));
        Self {
            rows: Vec::new(),
            convention: DhConvention::Standard,
            tool: Vector::ZERO,
            capsules,
            self_pairs: bodies.pairs.clone(),
            centers: Vec::new(),
            reach: Vec::new(),
            link_radius: 0.0,
            solids,
            clearance,
            robot: Some(Arc::new(bodies)),
            spheres: spheres.to_vec(),
            pair_levels,
            fast,
            batch,
            proxy,
            covering,
        }
    }

    /// For a mesh robot, the model of its covering balls: a ball robot on the same chain,
    /// links and checked pairs, among the same obstacles, whose bodies contain this model's.
    /// A configuration or motion free in it is free here.
    pub fn covering_model(&self) -> Option<&CollisionModel> {
        self.proxy.as_deref()
    }

    /// A D-H model's convention, `(a, d)` per row and tool offset length (mm), for its bound.
    pub fn dh_parts(&self) -> (DhConvention, Vec<(Real, Real)>, Real) {
        (self.convention, self.rows.iter().map(|r| (r.a, r.d)).collect(), self.tool.length())
    }

    /// The general robot's bodies, `None` for a D-H capsule model.
    pub fn robot_bodies(&self) -> Option<&RobotBodies> {
        self.robot.as_deref()
    }

    /// Per checked self pair, the arguments of [`super::certificate::MotionBound::relative_movement`].
    pub fn pair_levels(&self) -> &[(usize, usize)] {
        &self.pair_levels
    }

    /// The name of `link` as [`Contact`] reports it: the URDF link's name; for a D-H arm the
    /// link carrying polyline segment `link`, named as [`RobotModel::from_dh`] names them
    /// (`link_0` the base, `link_k` moved by joint `k`, `tool` the tool offset).
    pub fn link_name(&self, link: usize) -> String {
        if let Some(r) = &self.robot {
            return r.link_names.get(link).cloned().unwrap_or_else(|| format!("link {link}"));
        }
        let n = self.rows.len();
        if link >= 2 * n {
            return "tool".to_owned();
        }
        let frame = match self.convention {
            DhConvention::Standard => link / 2 + 1,
            DhConvention::Modified => link / 2 + link % 2,
        };
        format!("link_{frame}")
    }

    /// The `id` of obstacle `index` (request order), when it has one.
    pub fn obstacle_id(&self, index: usize) -> Option<&str> {
        self.solids.id(index)
    }

    /// The same model among `solids` too (their [`Solids::sphere_index`] also renames the
    /// spheres of [`Contact::Sphere`] to their request indices).
    pub fn with_solids(mut self, solids: Solids) -> Self {
        if let Some(p) = self.proxy.take() {
            self.proxy = Some(Arc::new(Arc::unwrap_or_clone(p).with_solids(solids.clone())));
        }
        self.solids = solids;
        if self.fast.is_some() {
            self.fast =
                Some(Arc::new(FastScene::new(&self.spheres, &self.solids, self.clearance, SOLID_CLEARANCE_CAP)));
        }
        self.rebuild_batch();
        self
    }

    /// Builds the batched core again for the current obstacles and clearance.
    fn rebuild_batch(&mut self) {
        self.batch = match (&self.robot, &self.fast) {
            (Some(r), Some(_)) => BatchCore::new(r, &self.spheres, &self.solids, self.clearance).map(Arc::new),
            _ => None,
        };
    }

    /// The batched core ([`crate::collision::batch`]), when the robot's bodies are all balls
    /// and every obstacle is a sphere, box, cylinder or capsule.
    pub fn batch(&self) -> Option<&BatchCore> {
        self.batch.as_deref()
    }

    /// The same model keeping `extra` (mm) more from every obstacle, world objects of the
    /// allowed-collision matrix included (self pairs unchanged).
    pub fn with_extra_clearance(&self, extra: Real) -> Self {
        let mut out = self.clone();
        out.proxy = self.proxy.as_ref().map(|p| Arc::new(p.with_extra_clearance(extra)));
        out.clearance += extra;
        out.reach.iter_mut().for_each(|r| *r += extra);
        if let Some(r) = &out.robot
            && r.world_pairs_from < r.pairs.len()
        {
            let mut bodies = RobotBodies::clone(r);
            bodies.set_world_clearance(out.clearance);
            out.robot = Some(Arc::new(bodies));
        }
        if out.fast.is_some() {
            out.fast = Some(Arc::new(FastScene::new(&out.spheres, &out.solids, out.clearance, SOLID_CLEARANCE_CAP)));
        }
        out.rebuild_batch();
        out
    }

    /// True when configuration `q` (rad) keeps more than the clearance from every obstacle and
    /// no checked pair overlaps; the sphere-robot hot loop stops at the first hit. The batched
    /// core answers first where it applies; within its `f32` tolerance the exact check decides,
    /// so the verdict is the exact one. `pts` is scratch.
    pub fn is_free(&self, q: &[Real], pts: &mut Vec<Vector>) -> bool {
        if let Some(core) = &self.batch {
            match core.verdict(q) {
                Verdict::Free => return true,
                Verdict::Hit => return false,
                Verdict::Near => {}
            }
        }
        self.exact_is_free(q, pts)
    }

    /// [`Self::is_free`] by the `f64` model alone (the batched core's referee).
    pub fn exact_is_free(&self, q: &[Real], pts: &mut Vec<Vector>) -> bool {
        if let (Some(r), Some(fast)) = (&self.robot, &self.fast) {
            return r.fast_is_free(q, fast, &self.solids);
        }
        if let (Some(r), Some(proxy), Some(covering)) = (&self.robot, &self.proxy, &self.covering) {
            if proxy.is_free(q, pts) {
                return true;
            }
            let mut c = Clearances::default();
            self.covered_clearances(r, proxy, covering, q, pts, &mut c, 0.0);
            return c.min() > 0.0;
        }
        let mut c = Clearances::default();
        self.clearances_into(q, pts, &mut c);
        c.min() > 0.0
    }

    /// Signed distance from capsule `a`–`b` to the nearest solid, less the clearance (mm),
    /// and that solid's request index.
    fn solid_clearance(&self, a: Vector, b: Vector) -> Option<(Real, usize)> {
        if self.solids.is_empty() {
            return None;
        }
        let body = RobotBody::Capsule { a: a.to_array(), b: b.to_array(), radius: self.link_radius };
        self.solids.closest_to_body(&body, SOLID_CLEARANCE_CAP).map(|(d, i)| (d - self.clearance, i))
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.robot.as_ref().map_or(self.rows.len(), |r| r.dof())
    }

    /// The capsules, in chain order.
    pub fn capsules(&self) -> &[CapsuleSpec] {
        &self.capsules
    }

    /// The checked self-collision pairs, as indices into [`Self::capsules`].
    pub fn self_pairs(&self) -> &[(usize, usize)] {
        &self.self_pairs
    }

    /// The link polyline for `q` (rad) into `pts` (`2n + 2` points, mm): the same points as
    /// [`crate::kinematics::link_polyline`], without allocating.
    /// For a general robot: the moving frames' origins, then the flange (always last).
    pub fn polyline_into(&self, q: &[Real], pts: &mut Vec<Vector>) {
        if let Some(r) = &self.robot {
            return r.polyline_into(q, pts);
        }
        pts.clear();
        let (mut x, mut y, mut z) = (Vector::X, Vector::Y, Vector::Z);
        let mut o = Vector::ZERO;
        pts.push(o);
        for (r, &qi) in self.rows.iter().zip(q) {
            let (st, ct) = (qi + r.offset).sin_cos();
            // Columns of the joint's rotation and its translation, in the previous frame.
            let (cx, cy, cz, t) = match self.convention {
                DhConvention::Standard => {
                    pts.push(o + z * r.d);
                    (
                        [ct, st, 0.0],
                        [-st * r.ca, ct * r.ca, r.sa],
                        [st * r.sa, -ct * r.sa, r.ca],
                        [r.a * ct, r.a * st, r.d],
                    )
                }
                DhConvention::Modified => {
                    pts.push(o + x * r.a);
                    (
                        [ct, st * r.ca, st * r.sa],
                        [-st, ct * r.ca, ct * r.sa],
                        [0.0, -r.sa, r.ca],
                        [r.a, -r.sa * r.d, r.ca * r.d],
                    )
                }
            };
            let map = |c: [Real; 3]| x * c[0] + y * c[1] + z * c[2];
            o += map(t);
            (x, y, z) = (map(cx), map(cy), map(cz));
            pts.push(o);
        }
        pts.push(o + x * self.tool.x + y * self.tool.y + z * self.tool.z);
    }

    /// The tool point for `q` (rad), in mm, without allocating beyond `pts`.
    pub fn tool_point(&self, q: &[Real], pts: &mut Vec<Vector>) -> Vector {
        if let Some(r) = &self.robot {
            return r.tool_point(q);
        }
        self.polyline_into(q, pts);
        pts[pts.len() - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::link_polyline;

    #[test]
    fn polyline_matches_kinematics() {
        let mut arm = ArmSpec::paper();
        arm.tool =
            Some(crate::kinematics::ToolTransform { position: [10.0, -20.0, 50.0], quaternion: [0.0, 0.0, 0.0, 1.0] });
        for convention in [DhConvention::Standard, DhConvention::Modified] {
            arm.convention = convention;
            let model = CollisionModel::new(&arm, &[], 0.0);
            let q = [0.3, -1.2, 0.5, 2.1, -0.7, 0.9];
            let mut pts = Vec::new();
            model.polyline_into(&q, &mut pts);
            let want = link_polyline(&arm, &q);
            assert_eq!(pts.len(), want.len());
            for (p, w) in pts.iter().zip(&want) {
                assert!((p.x - w.x).abs() + (p.y - w.y).abs() + (p.z - w.z).abs() < 1e-9, "{p:?} vs {w:?}");
            }
        }
    }

    #[test]
    fn paper_arm_has_six_capsules_and_a_sphere_on_the_base_collides() {
        let arm = ArmSpec::paper();
        // A 50 mm sphere centred 100 mm from the base column at height 72 mm: 100 - 30 - 50 = 20 mm.
        let model = CollisionModel::new(&arm, &[Sphere { center: [100.0, 0.0, 72.0], radius: 50.0 }], 5.0);
        assert_eq!(model.capsules().iter().map(|c| c.segment).collect::<Vec<_>>(), vec![0, 3, 5, 6, 8, 10]);
        let Some(Contact::Sphere { link, sphere, distance }) = model.closest_contact(&[0.0; 6]) else {
            panic!("expected a sphere contact");
        };
        assert_eq!((link, sphere), (0, 0));
        assert!((distance - 15.0).abs() < 1e-9, "{distance}");
    }

    #[test]
    fn an_extra_clearance_moves_every_obstacle_closer_by_that_much() {
        let arm = ArmSpec::paper();
        // The base column's surface is 20 mm from the sphere's (previous test).
        let sphere = Sphere { center: [100.0, 0.0, 72.0], radius: 50.0 };
        let robot = crate::kinematics::RobotModel::from_dh(&arm);
        for model in
            [CollisionModel::new(&arm, &[sphere], 5.0), CollisionModel::from_robot(&robot, &[sphere], 5.0, false)]
        {
            let q = [0.0; 6];
            let mut pts = Vec::new();
            for (extra, free) in [(0.0, true), (14.0, true), (16.0, false)] {
                let wide = model.with_extra_clearance(extra);
                assert_eq!(wide.is_free(&q, &mut pts), free, "extra {extra}");
                let mut c = Clearances::default();
                wide.clearances_into(&q, &mut pts, &mut c);
                assert!((c.min() - (15.0 - extra)).abs() < 1e-9, "extra {extra}: {}", c.min());
            }
        }
    }
}
