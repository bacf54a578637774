//! The paper's point-path problem (section IV): a polyline start → n waypoints → goal among
//! sphere obstacles, its decision vector being the 3n waypoint coordinates (mm).

use super::ball::Ball;
use super::balls::Balls;
use crate::geometry::segment_sphere::P3;
use crate::geometry::{Solids, Sphere};
use crate::math::Real;

/// How far the default search box reaches beyond the start, goal and spheres (mm), on top of
/// the largest sphere radius plus clearance.
pub const DEFAULT_BOUNDS_PADDING: Real = 100.0;

/// The point-path problem: minimise the length of start → `waypoints` points → goal (eq. 26)
/// with no segment closer to a sphere centre than its radius plus `clearance` (eq. 27).
///
/// As an [`Objective`](super::Objective) it is the graded objective `length + penalty`, where
/// the penalty grows with penetration depth (see [`PointProblem::graded`]); the paper's own
/// fitness, eq. (28), is [`PointProblem::paper_fitness`].
#[derive(Debug, Clone, PartialEq)]
pub struct PointProblem {
    pub(super) start: P3,
    pub(super) goal: P3,
    pub(super) spheres: Vec<Sphere>,
    pub(super) balls: Balls,
    pub(super) clearance: Real,
    pub(super) waypoints: usize,
    pub(super) lower: Vec<Real>,
    pub(super) upper: Vec<Real>,
    /// Every non-sphere obstacle (box, cylinder, capsule, convex, mesh); empty for the paper.
    pub(super) solids: Solids,
}

impl PointProblem {
    /// A problem with the default search box ([`PointProblem::default_bounds`]). `clearance`
    /// (mm) is added to every radius.
    pub fn new(start: P3, goal: P3, spheres: Vec<Sphere>, clearance: Real, waypoints: usize) -> Self {
        Self::with_solids(start, goal, spheres, Solids::default(), clearance, waypoints)
    }

    /// As [`PointProblem::new`], among `solids` too; the default box also holds every solid's
    /// bounding box grown by the clearance.
    pub fn with_solids(
        start: P3,
        goal: P3,
        spheres: Vec<Sphere>,
        solids: Solids,
        clearance: Real,
        waypoints: usize,
    ) -> Self {
        let (mut min, mut max) = Self::default_bounds(&start, &goal, &spheres, clearance);
        let pad = spheres.iter().map(|s| s.radius + clearance).fold(0.0, Real::max) + DEFAULT_BOUNDS_PADDING;
        for s in solids.all() {
            let b = s.aabb();
            let (lo, hi) = (b.mins.to_array(), b.maxs.to_array());
            for k in 0..3 {
                min[k] = min[k].min(lo[k] - clearance - pad);
                max[k] = max[k].max(hi[k] + clearance + pad);
            }
        }
        let balls = Balls::new(spheres.iter().map(|s| Ball::new(s, clearance)).collect());
        let mut problem =
            Self { start, goal, spheres, balls, clearance, waypoints, lower: Vec::new(), upper: Vec::new(), solids };
        problem.set_bounds(min, max);
        problem
    }

    /// True when segment queries over the spheres go through a BVH (from
    /// [`super::balls::BALL_BVH_THRESHOLD`] spheres on).
    pub fn spheres_have_bvh(&self) -> bool {
        self.balls.has_bvh()
    }

    /// The same problem with the spheres scanned in request order instead of through the BVH:
    /// the reference the BVH's results are compared against.
    pub fn with_plain_scan(&self) -> Self {
        let mut problem = self.clone();
        problem.balls = self.balls.plain_scan();
        problem
    }

    /// The non-sphere obstacles.
    pub fn solids(&self) -> &Solids {
        &self.solids
    }

    /// The same problem searched within the box `[min, max]` (mm) instead.
    pub fn with_bounds(mut self, min: P3, max: P3) -> Self {
        self.set_bounds(min, max);
        self
    }

    /// The same obstacles and endpoints with another number of waypoints, in the same box.
    pub fn with_waypoints(&self, waypoints: usize) -> Self {
        let mut problem = self.clone();
        problem.waypoints = waypoints;
        let (min, max) = self.bounds();
        problem.set_bounds(min, max);
        problem
    }

    fn set_bounds(&mut self, min: P3, max: P3) {
        self.lower = (0..self.waypoints).flat_map(|_| min).collect();
        self.upper = (0..self.waypoints).flat_map(|_| max).collect();
    }

    /// The default search box (mm): the axis-aligned box holding the start, the goal and every
    /// sphere grown by the clearance, widened on every side by the largest radius plus
    /// clearance plus [`DEFAULT_BOUNDS_PADDING`], so a path can detour around any sphere.
    pub fn default_bounds(start: &P3, goal: &P3, spheres: &[Sphere], clearance: Real) -> (P3, P3) {
        let mut min = *start;
        let mut max = *start;
        let mut grow = |p: &P3, r: Real| {
            for k in 0..3 {
                min[k] = min[k].min(p[k] - r);
                max[k] = max[k].max(p[k] + r);
            }
        };
        grow(goal, 0.0);
        let mut largest: Real = 0.0;
        for s in spheres {
            grow(&s.center, s.radius + clearance);
            largest = largest.max(s.radius + clearance);
        }
        let pad = largest + DEFAULT_BOUNDS_PADDING;
        (min.map(|v| v - pad), max.map(|v| v + pad))
    }

    /// The search box of one waypoint (mm).
    pub fn bounds(&self) -> (P3, P3) {
        if self.waypoints == 0 {
            return (self.start, self.start);
        }
        ([self.lower[0], self.lower[1], self.lower[2]], [self.upper[0], self.upper[1], self.upper[2]])
    }

    /// Number of interpolation points n.
    pub fn waypoints(&self) -> usize {
        self.waypoints
    }

    /// Start point (mm).
    pub fn start(&self) -> P3 {
        self.start
    }

    /// Goal point (mm).
    pub fn goal(&self) -> P3 {
        self.goal
    }

    /// The spheres.
    pub fn spheres(&self) -> &[Sphere] {
        &self.spheres
    }

    /// Clearance added to every radius (mm).
    pub fn clearance(&self) -> Real {
        self.clearance
    }

    /// The whole polyline for decision vector `x`: start, the n waypoints, goal (mm).
    pub fn points(&self, x: &[Real]) -> Vec<P3> {
        let mut points = Vec::with_capacity(self.waypoints + 2);
        points.push(self.start);
        points.extend(x.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        points.push(self.goal);
        points
    }

    /// The decision vector of the straight line: n points evenly spaced from start to goal.
    pub fn straight_line(&self) -> Vec<Real> {
        let n = self.waypoints;
        (1..=n)
            .flat_map(|i| {
                let t = i as Real / (n + 1) as Real;
                (0..3).map(move |k| self.start[k] + t * (self.goal[k] - self.start[k]))
            })
            .collect()
    }

    /// The index and signed surface distance (mm, negative inside, clearance included) of the
    /// first sphere containing point `p`, if any.
    pub fn point_in_collision(&self, p: &P3) -> Option<(usize, Real)> {
        self.balls
            .all()
            .iter()
            .enumerate()
            .find_map(|(i, b)| {
                let d = b.point_distance(p) - b.hit_radius;
                (d < 0.0).then_some((self.solids.sphere_index(i), d))
            })
            .or_else(|| {
                self.solids.all().iter().find_map(|s| {
                    let d = s.point_signed_distance(p) - self.clearance;
                    (d < 0.0).then_some((s.index, d))
                })
            })
    }
}
