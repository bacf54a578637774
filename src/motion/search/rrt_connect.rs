//! RRT-Connect in joint space (Kuffner & LaValle 2000): two trees, one rooted at the start and
//! one at the goal, grown in turn towards random samples and towards each other.
//!
//! Every edge of the returned path is a straight joint motion certified free by
//! [`crate::collision::certificate::certify_edge`]. A new configuration is checked first (the early-exit
//! [`CollisionModel::is_free`]), then the edge's interior at a few discrete samples
//! ([`crate::collision::precheck`]); the lazy search ([`rrt_connect`]) accepts the edge there and
//! certifies only the found path, the certified search (its fallback) certifies every edge
//! that passed both. Samples
//! are uniform in the joint limits intersected with `[min(start, goal) − π, max(start, goal) + π]`
//! per joint: a window at least 2π wide holds one representative of every pose of a revolute
//! joint. Randomness comes only from the caller's seed (one [`StdRng`]); nearest neighbours are
//! the smallest squared joint distance, the first node on ties ([`super::nearest`]: a k-d tree
//! that answers as a flat scan would), so a seed reproduces a run bit for bit. A run stops at the node cap, the deadline or the cancel flag.

use std::time::Instant;

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use super::nearest::JointIndex;
use crate::collision::certificate::certify_path;
use crate::collision::certificate::{EdgeCheck, MotionBound};
use crate::collision::model::CollisionModel;
use crate::collision::precheck::{PrecheckScratch, blocked_at_a_sample, certify_edge_prechecked};
use crate::kinematics::JointLimit;
use crate::math::{PI, Real};

/// Default extension step: longest joint-space move per tree edge (rad, Euclidean norm).
pub const STEP_RAD: Real = 0.6;
/// Default cap on the nodes of both trees together.
pub const MAX_NODES: usize = 20_000;

/// Settings of one RRT-Connect run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtSettings {
    /// Longest edge (rad, Euclidean norm in joint space).
    pub step: Real,
    /// Most nodes in both trees together.
    pub max_nodes: usize,
    /// RNG seed.
    pub seed: u64,
    /// Wall-clock deadline.
    pub deadline: Option<Instant>,
}

/// What one run did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RrtStats {
    /// Nodes in both trees, roots included.
    pub nodes: usize,
    /// Random samples drawn.
    pub samples: usize,
    /// Candidate configurations checked (one clearance query each).
    pub configs_checked: usize,
    /// Straight motions given to the certificate.
    pub edges_checked: usize,
    /// Configurations the certificate measured over all edges.
    pub certificate_samples: usize,
    /// True when the lazy search's path failed its certificate and the certified search ran.
    pub certified_rerun: bool,
    /// Wall-clock time (ms).
    pub ms: Real,
}

/// How one run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RrtOutcome {
    /// A joint path from start to goal (rad), every edge certified free.
    Found(Vec<Vec<Real>>),
    /// The trees reached the node cap without meeting.
    NodeCap,
    /// The deadline passed.
    Deadline,
    /// The cancel flag was raised.
    Cancelled,
}

/// One tree: its joint vectors (indexed for nearest neighbours), with each node's parent.
struct Tree {
    index: JointIndex,
    parent: Vec<usize>,
}

impl Tree {
    fn new(root: &[Real]) -> Self {
        Self { index: JointIndex::new(root), parent: vec![0] }
    }

    fn len(&self) -> usize {
        self.parent.len()
    }

    fn node(&self, i: usize) -> &[Real] {
        self.index.point(i)
    }

    fn push(&mut self, q: &[Real], parent: usize) -> usize {
        self.parent.push(parent);
        self.index.push(q)
    }

    /// The node nearest to `target` (squared Euclidean joint distance; the first on ties).
    fn nearest(&mut self, target: &[Real]) -> usize {
        self.index.nearest(target)
    }

    /// Node `i` and its ancestors up to the root, in that order.
    fn branch(&self, mut i: usize) -> Vec<Vec<Real>> {
        let mut out = vec![self.node(i).to_vec()];
        while i != 0 {
            i = self.parent[i];
            out.push(self.node(i).to_vec());
        }
        out
    }
}

/// Result of growing one tree towards a target.
enum Extend {
    /// The target itself was added as this node.
    Reached(usize),
    /// A step towards the target was added as this node.
    Advanced(usize),
    /// The step was in collision or its motion could not be certified.
    Trapped,
}

/// The planner's state: the model, the bound and reusable buffers.
struct Grower<'a> {
    model: &'a CollisionModel,
    bound: &'a MotionBound,
    step: Real,
    scratch: PrecheckScratch,
    pts: Vec<parry3d_f64::math::Vector>,
    stats: RrtStats,
    /// Accept edges on the discrete pre-check alone (the path is certified afterwards).
    lazy: bool,
}

impl Grower<'_> {
    /// Adds one step from the node nearest `target` towards it, when the step is free.
    fn extend(&mut self, tree: &mut Tree, target: &[Real]) -> Extend {
        let near = tree.nearest(target);
        let from = tree.node(near);
        let dist = from.iter().zip(target).map(|(a, b)| (a - b) * (a - b)).sum::<Real>().sqrt();
        let reached = dist <= self.step;
        let q: Vec<Real> = if reached {
            target.to_vec()
        } else {
            let s = self.step / dist;
            from.iter().zip(target).map(|(a, b)| a + s * (b - a)).collect()
        };
        self.stats.configs_checked += 1;
        if !self.model.is_free(&q, &mut self.pts) {
            return Extend::Trapped;
        }
        self.stats.edges_checked += 1;
        if self.lazy {
            if blocked_at_a_sample(self.model, self.bound, from, &q, &mut self.scratch) {
                return Extend::Trapped;
            }
        } else {
            match certify_edge_prechecked(self.model, self.bound, from, &q, &mut self.scratch) {
                Some(EdgeCheck::Free { samples, .. }) => self.stats.certificate_samples += samples,
                _ => return Extend::Trapped,
            }
        }
        let i = tree.push(&q, near);
        if reached { Extend::Reached(i) } else { Extend::Advanced(i) }
    }
}

/// One planning problem for RRT-Connect: the model, its motion bound, the joint limits, and
/// start and goal (rad).
#[derive(Clone, Copy)]
pub struct RrtProblem<'a> {
    /// The collision model.
    pub model: &'a CollisionModel,
    /// Its motion bound.
    pub bound: &'a MotionBound,
    /// Joint limits (rad).
    pub limits: &'a [JointLimit],
    /// Start configuration (rad).
    pub start: &'a [Real],
    /// Goal configuration (rad).
    pub goal: &'a [Real],
}

/// Plans a certified joint path from `start` to `goal` (rad) within `limits`; `cancelled` is
/// polled once per extension.
///
/// Lazily first ([`rrt_connect_lazy`]), then [`certify_or_rerun`]: the returned path is always
/// certified and the same request gives the same path.
pub fn rrt_connect(
    model: &CollisionModel,
    bound: &MotionBound,
    limits: &[JointLimit],
    start: &[Real],
    goal: &[Real],
    settings: &RrtSettings,
    cancelled: &dyn Fn() -> bool,
) -> (RrtOutcome, RrtStats) {
    let problem = RrtProblem { model, bound, limits, start, goal };
    let began = Instant::now();
    let (lazy, stats) = rrt_connect_lazy(&problem, settings, cancelled);
    let (outcome, mut stats) = certify_or_rerun(&problem, settings, cancelled, lazy, stats);
    stats.ms = began.elapsed().as_secs_f64() * 1e3;
    (outcome, stats)
}

/// The lazy search alone: the trees accept edges on the discrete pre-check, so a path found is
/// free at those samples but not yet certified. `ms` is its own time.
pub fn rrt_connect_lazy(
    problem: &RrtProblem<'_>,
    settings: &RrtSettings,
    cancelled: &dyn Fn() -> bool,
) -> (RrtOutcome, RrtStats) {
    let began = Instant::now();
    let (outcome, mut stats) = search(problem, settings, cancelled, true);
    stats.ms = began.elapsed().as_secs_f64() * 1e3;
    (outcome, stats)
}

/// The lazy search's `lazy` outcome (with its `stats`) made certified: its path when every edge
/// passes the certificate; otherwise (or after the node cap) the search runs again from the
/// same seed with every edge certified as it is added. `ms` adds the time spent here.
pub fn certify_or_rerun(
    problem: &RrtProblem<'_>,
    settings: &RrtSettings,
    cancelled: &dyn Fn() -> bool,
    lazy: RrtOutcome,
    mut stats: RrtStats,
) -> (RrtOutcome, RrtStats) {
    let began = Instant::now();
    let certified = match &lazy {
        RrtOutcome::Found(path) => certify_path(problem.model, problem.bound, path).is_ok(),
        RrtOutcome::Cancelled | RrtOutcome::Deadline => true,
        RrtOutcome::NodeCap => false,
    };
    let outcome = if certified {
        lazy
    } else {
        let (outcome, again) = search(problem, settings, cancelled, false);
        stats.samples += again.samples;
        stats.configs_checked += again.configs_checked;
        stats.edges_checked += again.edges_checked;
        stats.certificate_samples += again.certificate_samples;
        stats.nodes = again.nodes;
        stats.certified_rerun = true;
        outcome
    };
    stats.ms += began.elapsed().as_secs_f64() * 1e3;
    (outcome, stats)
}

/// One RRT-Connect search; `lazy` as in [`Grower`].
fn search(
    problem: &RrtProblem<'_>,
    settings: &RrtSettings,
    cancelled: &dyn Fn() -> bool,
    lazy: bool,
) -> (RrtOutcome, RrtStats) {
    let RrtProblem { model, bound, limits, start, goal } = *problem;
    let (lo, hi): (Vec<Real>, Vec<Real>) = limits
        .iter()
        .zip(start.iter().zip(goal))
        .map(|(l, (s, g))| ((s.min(*g) - PI).max(l.min), (s.max(*g) + PI).min(l.max)))
        .unzip();
    let mut rng = StdRng::seed_from_u64(settings.seed);
    let mut grower = Grower {
        model,
        bound,
        step: settings.step,
        scratch: PrecheckScratch::default(),
        pts: Vec::new(),
        stats: RrtStats::default(),
        lazy,
    };
    let mut a = Tree::new(start);
    let mut b = Tree::new(goal);
    // True when `a` is the goal tree.
    let mut swapped = false;
    let mut target = vec![0.0; start.len()];
    let outcome = 'search: loop {
        let stop = |a: &Tree, b: &Tree| {
            if cancelled() {
                Some(RrtOutcome::Cancelled)
            } else if settings.deadline.is_some_and(|d| Instant::now() >= d) {
                Some(RrtOutcome::Deadline)
            } else if a.len() + b.len() >= settings.max_nodes {
                Some(RrtOutcome::NodeCap)
            } else {
                None
            }
        };
        if let Some(o) = stop(&a, &b) {
            break o;
        }
        grower.stats.samples += 1;
        for (t, (l, h)) in target.iter_mut().zip(lo.iter().zip(&hi)) {
            *t = if h > l { rng.random_range(*l..*h) } else { *l };
        }
        let new = match grower.extend(&mut a, &target) {
            Extend::Reached(i) | Extend::Advanced(i) => i,
            Extend::Trapped => {
                std::mem::swap(&mut a, &mut b);
                swapped = !swapped;
                continue;
            }
        };
        let q_new = a.node(new).to_vec();
        // Connect: grow `b` towards the new node until it gets there or is blocked.
        loop {
            match grower.extend(&mut b, &q_new) {
                Extend::Reached(j) => {
                    let mut path = a.branch(new);
                    path.reverse();
                    path.extend(b.branch(j).into_iter().skip(1));
                    if swapped {
                        path.reverse();
                    }
                    break 'search RrtOutcome::Found(path);
                }
                Extend::Advanced(_) => {
                    if let Some(o) = stop(&a, &b) {
                        break 'search o;
                    }
                }
                Extend::Trapped => break,
            }
        }
        std::mem::swap(&mut a, &mut b);
        swapped = !swapped;
    };
    grower.stats.nodes = a.len() + b.len();
    (outcome, grower.stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::certificate::{Scratch, certify_edge};
    use crate::geometry::Sphere;
    use crate::kinematics::ArmSpec;

    #[test]
    fn finds_a_certified_path_around_a_sphere_and_repeats_it() {
        let arm = ArmSpec::paper();
        let sphere = Sphere { center: [300.0, 0.0, 300.0], radius: 120.0 };
        let model = CollisionModel::new(&arm, &[sphere], 0.0);
        let bound = MotionBound::new(&arm);
        let start = [-1.2, -0.3, 0.6, 0.0, 1.0, 0.0];
        let goal = [1.2, -0.3, 0.6, 0.0, 1.0, 0.0];
        let settings = RrtSettings { step: STEP_RAD, max_nodes: MAX_NODES, seed: 7, deadline: None };
        let run = || rrt_connect(&model, &bound, &arm.joint_limits, &start, &goal, &settings, &|| false);
        let (first, stats) = run();
        let RrtOutcome::Found(path) = &first else { panic!("{first:?}") };
        assert_eq!(path[0], start.to_vec());
        assert_eq!(path.last().expect("goal"), &goal.to_vec());
        assert!(stats.edges_checked >= path.len() - 1);
        let mut scratch = Scratch::default();
        for w in path.windows(2) {
            assert!(certify_edge(&model, &bound, &w[0], &w[1], &mut scratch).is_free());
            let d = w[0].iter().zip(&w[1]).map(|(a, b)| (a - b) * (a - b)).sum::<Real>().sqrt();
            assert!(d <= STEP_RAD + 1e-12, "edge of {d} rad");
        }
        assert_eq!(run().0, first);
    }

    #[test]
    fn a_tiny_step_stops_at_the_node_cap() {
        let arm = ArmSpec::paper();
        let model = CollisionModel::new(&arm, &[], 0.0);
        let bound = MotionBound::new(&arm);
        let settings = RrtSettings { step: 0.01, max_nodes: 50, seed: 1, deadline: None };
        let start = [0.0; 6];
        let goal = [3.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let (outcome, stats) = rrt_connect(&model, &bound, &arm.joint_limits, &start, &goal, &settings, &|| false);
        assert_eq!(outcome, RrtOutcome::NodeCap);
        assert_eq!(stats.nodes, 50);
    }
}
