//! The arm-mode objective: joint-space waypoints between a fixed start and goal, scored by the
//! tool path length (mm) plus a collision penalty over every link capsule.
//!
//! Each straight joint motion is sampled coarsely: about one sample per
//! [`ArmObjective::step_mm`] of the largest chord any polyline point travels (at most 12). At each
//! sample the penalty adds [`DEPTH_WEIGHT`] per mm that any capsule comes closer than
//! `margin` to a sphere (or to a non-adjacent capsule), and [`COLLISION_OFFSET`] once if any
//! sample does. So a value below `COLLISION_OFFSET` means the coarse check found the path free;
//! the certified check runs on the result afterwards.

use parry3d_f64::math::Vector;

use crate::collision::certificate::MotionBound;
use crate::collision::model::{Clearances, CollisionModel};
use crate::kinematics::JointBounds;
use crate::math::{PI, Real};
use crate::optimize::Objective;

/// Added once when any coarse sample penetrates the inflated obstacles (mm-equivalent).
pub const COLLISION_OFFSET: Real = 1.0e6;
/// Penalty per mm of penetration at each sample.
pub const DEPTH_WEIGHT: Real = 100.0;
/// Half-width (rad) of each waypoint's search box around the straight start–goal line.
pub const SEARCH_HALF_WIDTH: Real = PI;
/// Most coarse samples per straight joint motion.
const MAX_SAMPLES_PER_EDGE: usize = 12;
/// Under [`LengthMetric::Joint`], a body (or self pair) that keeps more than this (mm) beyond
/// the margin at a sample has no penetration to differentiate there: a gradient probe of joint
/// `j` re-measures only the samples where a body that joint `j` moves is nearer (none, and only
/// the joint length, when there is no such sample). A forward-difference probe moves any arm
/// point by about 10⁻³ mm, far less; bodies the joint does not move do not move at all.
pub const GRADIENT_SLACK_MM: Real = 1.0;

/// Joint-space waypoint search for one arm-mode problem; implements [`Objective`].
#[derive(Debug, Clone)]
pub struct ArmObjective<'a> {
    model: &'a CollisionModel,
    start: Vec<Real>,
    goal: Vec<Real>,
    waypoints: usize,
    lower: Vec<Real>,
    upper: Vec<Real>,
    /// Largest movement (mm) of any arm point between coarse samples.
    pub step_mm: Real,
    /// Extra distance (mm) the search keeps from obstacles, so the certified check passes.
    pub margin: Real,
    /// What the length part of the score measures.
    pub metric: LengthMetric,
    /// The decision vector of a known feasible path ([`Objective::seed_point`]).
    seed: Option<Vec<Real>>,
    /// Per capsule (body), then per self pair: bit `j` set when joint `j` moves it.
    moved_by: (Vec<u32>, Vec<u32>),
}

/// The length a path scores.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthMetric {
    /// The tool's path over the coarse samples (mm): the paper's eq. (26) for the arm.
    Tool,
    /// The joint-space length, the sum of per-edge Euclidean norms (rad).
    Joint,
}

/// What one path scores, split into its parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// Tool path length over the coarse samples (mm), or the joint-space length (rad) under
    /// [`LengthMetric::Joint`].
    pub length: Real,
    /// Summed penetration depth into the inflated obstacles over the samples (mm).
    pub penetration: Real,
}

impl Score {
    /// The objective value: `length + DEPTH_WEIGHT·penetration (+ COLLISION_OFFSET if any)`.
    pub fn value(&self) -> Real {
        let offset = if self.penetration > 0.0 { COLLISION_OFFSET } else { 0.0 };
        self.length + DEPTH_WEIGHT * self.penetration + offset
    }
}

impl<'a> ArmObjective<'a> {
    /// The search over `waypoints` joint vectors between `start` and `goal` (rad), each within
    /// `SEARCH_HALF_WIDTH` of the straight line and within the joint limits.
    pub fn new(
        bounds: &JointBounds,
        model: &'a CollisionModel,
        start: &[Real],
        goal: &[Real],
        waypoints: usize,
    ) -> Self {
        let n = start.len();
        let mut lower = Vec::with_capacity(n * waypoints);
        let mut upper = Vec::with_capacity(n * waypoints);
        for w in 0..waypoints {
            let t = (w + 1) as Real / (waypoints + 1) as Real;
            for (j, lim) in bounds.position.iter().enumerate() {
                let mid = start[j] + t * (goal[j] - start[j]);
                lower.push((mid - SEARCH_HALF_WIDTH).max(lim.min));
                upper.push((mid + SEARCH_HALF_WIDTH).min(lim.max));
            }
        }
        let bound = MotionBound::for_model(model);
        let mask = |rates: &[Real], counts: &dyn Fn(usize) -> bool| {
            rates.iter().enumerate().filter(|&(j, r)| *r > 0.0 && counts(j)).fold(0u32, |m, (j, _)| m | 1 << j)
        };
        let capsules = model.capsules().iter().map(|c| mask(bound.segment_rates(c.segment), &|_| true)).collect();
        let pairs = model
            .pair_levels()
            .iter()
            .map(|&(level, later)| mask(bound.segment_rates(later), &|j| bound.moves_after(j, level)))
            .collect();
        Self {
            moved_by: (capsules, pairs),
            model,
            start: start.to_vec(),
            goal: goal.to_vec(),
            waypoints,
            lower,
            upper,
            step_mm: 100.0,
            margin: 10.0,
            metric: LengthMetric::Tool,
            seed: None,
        }
    }

    /// The search over the interior vertices of `path` (rad), each within `half_width` (rad)
    /// of its vertex per joint and within the joint limits, scored by joint-space length: the
    /// polish of a feasible path, whose first eagles are then perturbations of it.
    pub fn around(bounds: &JointBounds, model: &'a CollisionModel, path: &[Vec<Real>], half_width: Real) -> Self {
        let (start, goal) = (&path[0], &path[path.len() - 1]);
        let mut objective = Self::new(bounds, model, start, goal, path.len() - 2);
        objective.lower.clear();
        objective.upper.clear();
        for q in &path[1..path.len() - 1] {
            for (x, lim) in q.iter().zip(&bounds.position) {
                objective.lower.push((x - half_width).max(lim.min));
                objective.upper.push((x + half_width).min(lim.max));
            }
        }
        objective.metric = LengthMetric::Joint;
        objective.seed = Some(path[1..path.len() - 1].concat());
        objective
    }

    /// The joint path `start, waypoints of x…, goal` (rad).
    pub fn path(&self, x: &[Real]) -> Vec<Vec<Real>> {
        let mut path = Vec::with_capacity(self.waypoints + 2);
        path.push(self.start.clone());
        path.extend(x.chunks(self.start.len()).map(<[Real]>::to_vec));
        path.push(self.goal.clone());
        path
    }

    /// Scores the joint polyline `path` (rad) by coarse sampling.
    pub fn score_path(&self, path: &[Vec<Real>]) -> Score {
        let mut buf = Buffers::new(self.start.len());
        let mut score = self.config_penalty(&path[0], &mut buf);
        for w in path.windows(2) {
            score.add(self.score_edge(&w[0], &w[1], &mut buf));
        }
        score
    }

    /// Penetration at one configuration (no length).
    fn config_penalty(&self, q: &[Real], buf: &mut Buffers) -> Score {
        self.model.clearances_into(q, &mut buf.pts, &mut buf.clear);
        Score { length: 0.0, penetration: self.penetration(&buf.clear) }
    }

    fn penetration(&self, c: &Clearances) -> Real {
        c.capsule.iter().chain(&c.pair).map(|c| (self.margin - c).max(0.0)).sum()
    }

    /// One straight joint motion `a → b`: tool length over its samples and the penetration at
    /// every sample but the first. The sample count comes from the largest chord any polyline
    /// point travels, over `step_mm`.
    fn score_edge(&self, a: &[Real], b: &[Real], buf: &mut Buffers) -> Score {
        let steps = self.steps(a, b, buf);
        let mut prev = buf.first[buf.first.len() - 1];
        let mut score = Score { length: 0.0, penetration: 0.0 };
        buf.near.clear();
        buf.pens.clear();
        for k in 1..=steps {
            let t = k as Real / steps as Real;
            for ((qi, x), y) in buf.q.iter_mut().zip(a).zip(b) {
                *qi = x + t * (y - x);
            }
            self.model.clearances_into(&buf.q, &mut buf.pts, &mut buf.clear);
            let tool = buf.pts[buf.pts.len() - 1];
            score.length += prev.distance(tool);
            prev = tool;
            let p = self.penetration(&buf.clear);
            score.penetration += p;
            buf.pens.push(p);
            buf.near.push(self.near_joints(&buf.clear));
        }
        if self.metric == LengthMetric::Joint {
            score.length = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<Real>().sqrt();
        }
        score
    }

    /// The path point `i` of the decision vector `x`: 0 is the start, `waypoints + 1` the goal.
    fn point<'x>(&'x self, x: &'x [Real], i: usize) -> &'x [Real] {
        let n = self.start.len();
        match i {
            0 => &self.start,
            i if i > self.waypoints => &self.goal,
            i => &x[(i - 1) * n..i * n],
        }
    }

    /// Scores decision vector `x`; with `edges`, each motion's score and sample slacks into it.
    fn score_x(&self, x: &[Real], buf: &mut Buffers, mut edges: Option<&mut Vec<Scored>>) -> Score {
        if let Some(e) = edges.as_deref_mut() {
            e.clear();
        }
        let mut total = self.config_penalty(&self.start, buf);
        for i in 0..=self.waypoints {
            let score = self.score_edge(self.point(x, i), self.point(x, i + 1), buf);
            total.add(score);
            if let Some(e) = edges.as_deref_mut() {
                e.push(Scored { score, near: buf.near.clone(), pens: buf.pens.clone() });
            }
        }
        total
    }

    /// Joints (bit `j` for joint `j`) that move a body or pair within [`GRADIENT_SLACK_MM`] of
    /// the margin at a sample of clearances `c`.
    fn near_joints(&self, c: &Clearances) -> u32 {
        let near = self.margin + GRADIENT_SLACK_MM;
        let caps = c.capsule.iter().zip(&self.moved_by.0);
        let pairs = c.pair.iter().zip(&self.moved_by.1);
        caps.chain(pairs).filter(|(c, _)| **c <= near || c.is_nan()).fold(0, |m, (_, j)| m | j)
    }

    /// The score of motion `a → b` for a gradient probe of joint `joint` of the unprobed motion
    /// `base`: under [`LengthMetric::Joint`], the joint length and the penetration at only the
    /// samples where that joint moves a near body ([`GRADIENT_SLACK_MM`]; the penetration
    /// elsewhere is unchanged); the full score when the sample count changed or under the tool
    /// metric.
    fn probe_edge(&self, a: &[Real], b: &[Real], joint: usize, base: &Scored, buf: &mut Buffers) -> Score {
        if self.metric != LengthMetric::Joint {
            return self.score_edge(a, b, buf);
        }
        let length = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<Real>().sqrt();
        let bit = 1u32.checked_shl(joint as u32).unwrap_or(u32::MAX);
        if base.near.iter().all(|&m| m & bit == 0) {
            return Score { length, penetration: base.score.penetration };
        }
        if self.steps(a, b, buf) != base.near.len() {
            return self.score_edge(a, b, buf);
        }
        let steps = base.near.len();
        let mut penetration = base.score.penetration;
        for (k, &near) in (1..=steps).zip(&base.near) {
            if near & bit == 0 {
                continue;
            }
            let t = k as Real / steps as Real;
            for ((qi, x), y) in buf.q.iter_mut().zip(a).zip(b) {
                *qi = x + t * (y - x);
            }
            self.model.clearances_into(&buf.q, &mut buf.pts, &mut buf.clear);
            penetration += self.penetration(&buf.clear) - base.sample_penetration(k - 1);
        }
        Score { length, penetration }
    }

    /// The sample count of motion `a → b`: the largest chord any polyline point travels over
    /// `step_mm`, within `1..=MAX_SAMPLES_PER_EDGE`.
    fn steps(&self, a: &[Real], b: &[Real], buf: &mut Buffers) -> usize {
        self.model.polyline_into(a, &mut buf.pts);
        buf.first.clone_from(&buf.pts);
        self.model.polyline_into(b, &mut buf.pts);
        let chord = buf.first.iter().zip(&buf.pts).map(|(p, q)| p.distance(*q)).fold(0.0, Real::max);
        ((chord / self.step_mm).ceil() as usize).clamp(1, MAX_SAMPLES_PER_EDGE)
    }
}

/// One scored motion of the unprobed path: its score and, per sample after the first, the
/// joints that move a near body ([`ArmObjective::near_joints`]) and the penetration (mm).
#[derive(Debug, Clone)]
struct Scored {
    score: Score,
    near: Vec<u32>,
    pens: Vec<Real>,
}

impl Scored {
    fn sample_penetration(&self, k: usize) -> Real {
        self.pens[k]
    }
}

/// Scratch space for one evaluation.
struct Buffers {
    pts: Vec<Vector>,
    first: Vec<Vector>,
    q: Vec<Real>,
    clear: Clearances,
    /// Per sample of the last scored motion: the joints that move a near body
    /// ([`ArmObjective::near_joints`]) and the penetration (mm).
    near: Vec<u32>,
    pens: Vec<Real>,
}

impl Buffers {
    fn new(n: usize) -> Self {
        Self {
            pts: Vec::with_capacity(2 * n + 2),
            first: Vec::new(),
            q: vec![0.0; n],
            clear: Clearances::default(),
            near: Vec::new(),
            pens: Vec::new(),
        }
    }
}

impl Score {
    fn add(&mut self, other: Score) {
        self.length += other.length;
        self.penetration += other.penetration;
    }
}

impl Objective for ArmObjective<'_> {
    fn dim(&self) -> usize {
        self.lower.len()
    }

    fn lower(&self) -> &[Real] {
        &self.lower
    }

    fn upper(&self) -> &[Real] {
        &self.upper
    }

    fn seed_point(&self) -> Option<&[Real]> {
        self.seed.as_deref()
    }

    fn value(&self, x: &[Real]) -> Real {
        let mut buf = Buffers::new(self.start.len());
        self.score_x(x, &mut buf, None).value()
    }

    /// Forward differences that re-score only the two motions next to the moved waypoint, and
    /// of those only the samples near obstacles ([`GRADIENT_SLACK_MM`]).
    fn value_and_gradient(&self, x: &[Real], grad: &mut [Real]) -> Real {
        let n = self.start.len();
        let mut buf = Buffers::new(n);
        let mut edges = Vec::with_capacity(self.waypoints + 1);
        let base = self.score_x(x, &mut buf, Some(&mut edges));
        let f0 = base.value();
        let mut probe = x.to_vec();
        for i in 0..x.len() {
            let h = 1e-6 * (1.0 + x[i].abs());
            probe[i] = x[i] + h;
            let m = i / n + 1; // the moved path point; edges m - 1 and m touch it
            let mut s = base;
            for e in [m - 1, m] {
                let old = edges[e].score;
                let (a, b) = (self.point(&probe, e), self.point(&probe, e + 1));
                let new = self.probe_edge(a, b, i % n, &edges[e], &mut buf);
                s.length += new.length - old.length;
                s.penetration += new.penetration - old.penetration;
            }
            grad[i] = (s.value() - f0) / h;
            probe[i] = x[i];
        }
        f0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Sphere;
    use crate::kinematics::{ArmSpec, JointBounds};

    #[test]
    fn free_straight_motion_scores_its_tool_length() {
        let arm = ArmSpec::paper();
        let model = CollisionModel::new(&arm, &[], 0.0);
        // Only joint 1 turns by 0.5 rad at q = 0: the flange circles the base axis at radius
        // |(0, -174)| = 174 mm (FK of q = 0 is (0, -174, 530)), an arc of 87 mm.
        let start = vec![0.0; 6];
        let mut goal = start.clone();
        goal[0] = 0.5;
        let obj = ArmObjective::new(&JointBounds::of_arm(&arm), &model, &start, &goal, 1);
        let mid: Vec<Real> = start.iter().zip(&goal).map(|(a, b)| 0.5 * (a + b)).collect();
        let s = obj.score_path(&obj.path(&mid));
        assert_eq!(s.penetration, 0.0);
        assert!((s.length - 87.0).abs() < 0.5, "{}", s.length);
    }

    #[test]
    fn a_sphere_on_the_path_costs_the_offset() {
        let arm = ArmSpec::paper();
        let sphere = [Sphere { center: [0.0, -174.0, 530.0], radius: 50.0 }];
        let model = CollisionModel::new(&arm, &sphere, 0.0);
        let obj = ArmObjective::new(&JointBounds::of_arm(&arm), &model, &[0.0; 6], &[0.1; 6], 1);
        assert!(obj.value(&[0.05; 6]) > COLLISION_OFFSET);
    }

    #[test]
    fn far_from_obstacles_the_gradient_is_the_joint_lengths() {
        let arm = ArmSpec::paper();
        // A sphere far beyond the arm's reach: every motion has slack, none penetrates.
        let model = CollisionModel::new(&arm, &[Sphere { center: [5000.0, 0.0, 0.0], radius: 10.0 }], 0.0);
        let path = vec![vec![0.0; 6], vec![0.3, -0.2, 0.1, 0.4, 0.0, 0.2], vec![0.5, 0.1, -0.3, 0.2, 0.6, -0.1]];
        let obj = ArmObjective::around(&JointBounds::of_arm(&arm), &model, &path, 0.25);
        let x = path[1].clone();
        let mut grad = vec![0.0; 6];
        let f = obj.value_and_gradient(&x, &mut grad);
        let norm = |a: &[Real], b: &[Real]| a.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum::<Real>().sqrt();
        let (d0, d1) = (norm(&x, &path[0]), norm(&x, &path[2]));
        assert!((f - (d0 + d1)).abs() < 1e-12, "{f}");
        for j in 0..6 {
            // d/dx_j (|x - a| + |x - b|), the length's own derivative.
            let exact = (x[j] - path[0][j]) / d0 + (x[j] - path[2][j]) / d1;
            assert!((grad[j] - exact).abs() < 1e-4, "joint {j}: {} vs {exact}", grad[j]);
        }
    }

    #[test]
    fn near_obstacles_the_gradient_matches_full_forward_differences() {
        let arm = ArmSpec::paper();
        let path = vec![
            vec![0.0, -0.3, 0.6, 0.0, 1.0, 0.0],
            vec![0.5, -0.3, 0.6, 0.2, 1.0, 0.1],
            vec![1.0, -0.3, 0.6, 0.0, 1.0, 0.0],
        ];
        // A sphere on the tool's path near the middle vertex: some samples penetrate the margin.
        let tool = CollisionModel::new(&arm, &[], 0.0).tool_point(&path[1], &mut Vec::new());
        let sphere = Sphere { center: [tool.x + 40.0, tool.y, tool.z], radius: 45.0 };
        let model = CollisionModel::new(&arm, &[sphere], 0.0);
        let mut obj = ArmObjective::around(&JointBounds::of_arm(&arm), &model, &path, 0.25);
        obj.margin = 10.0;
        let x = path[1].clone();
        let mut grad = vec![0.0; 6];
        let f = obj.value_and_gradient(&x, &mut grad);
        assert!(f > COLLISION_OFFSET, "the test needs penetration: {f}");
        for j in 0..6 {
            let h = 1e-6 * (1.0 + x[j].abs());
            let mut p = x.clone();
            p[j] += h;
            let full = (obj.value(&p) - f) / h;
            assert!((grad[j] - full).abs() <= 1e-6 * full.abs().max(1.0), "joint {j}: {} vs {full}", grad[j]);
        }
    }
}
