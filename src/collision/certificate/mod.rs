//! Continuous collision checking with a certificate, not samples.
//!
//! **The bound.** Joint `j` turns the links after it about its axis, which passes through the
//! polyline point `P[f_j]` (`f_j = 2j + 1` for standard D-H: the point after the `d` offset;
//! `f_j = 2j + 2` for modified D-H: the frame origin on axis `j`). A point `p` on capsule
//! segment `s ≥ f_j` moves at speed at most `|q̇_j| · |p − P[f_j]|` from that joint, and
//! `|p − P[f_j]| ≤ R_{s,j} = Σ_{m = f_j}^{s} len(m)`, the chain length from the axis to the
//! segment's far end: a constant of the arm, the same in every configuration. Along the
//! straight joint-space motion `q(t) = q_a + t Δq`, `t ∈ [0, 1]`, every point of capsule `s`
//! therefore moves at most `M_s(Δq) = Σ_j R_{s,j} |Δq_j|` (mm).
//!
//! **The certificate.** With the clearances `c_a`, `c_b` of a capsule measured at both ends of
//! an interval, it cannot touch a sphere inside the interval when `c_a + c_b > M_s(Δq)`: a
//! point at fraction `t` has moved at most `t M` from one end and `(1 − t) M` from the other.
//! Otherwise the interval is bisected and the midpoint measured. A non-positive clearance at a
//! sample is a collision; an interval that stays uncertified below `MIN_STEP` is refused.
//! Self-collision pairs use the relative bound: only the joints between the two capsules move
//! one relative to the other.
//!
//! **General robots** ([`MotionBound::for_model`] of a URDF arm's bodies). Joint `j` turns
//! moving frames `j + 1 …` about its axis, which passes through the origin `o_j` of frame
//! `j + 1` (the joint's origin; the turn does not move it). A body `b` carried by frame
//! `k > j` lies inside its bounding ball (centre `c_b` in frame `k`, radius `r_b`); frame `k`'s
//! origin is reached from `o_j` through the fixed joint offsets `t_{j+1}, …, t_{k-1}` (each
//! rotated, never stretched), so every point `p` of the body has
//! `|p − o_j| ≤ R_{b,j} = Σ_{m=j+1}^{k-1} |t_m| + |c_b| + r_b`, in every configuration. Its
//! speed from joint `j` is `|q̇_j| · dist(p, axis_j) ≤ |q̇_j| · R_{b,j}`, so along the straight
//! motion it moves at most `Σ_j R_{b,j} |Δq_j|` (mm), the same bound as above; joints `j ≥ k`
//! do not move it (`R_{b,j} = 0`). For a body on frame `j + 1` itself (`k = j + 1`), its
//! centre `c_b` is fixed in the frame joint `j` turns, and its distance from the axis,
//! `|c_b − (c_b · a_j) a_j|`, replaces `|c_b|` (a ball on the axis does not move). A prismatic joint `j` slides frames `j + 1 …` along its
//! axis: every point after it moves by exactly the slide, `R_{b,j} = 1000` mm per m (no lever
//! arm), and a slide between a revolute joint and a body lengthens the lever by at most its
//! largest position, which `R_{b,j}` adds. A mimic joint moves with its master's variable,
//! so its rate is added to the master's, times the multiplier. A ball's clearance is its centre's distance less its
//! radius, which changes no faster than the centre moves, so for a ball `r_b` is left out (its
//! centre is `c_b`). For a pair on frames `k_a ≤ k_b`, joints `j < k_a` move
//! both bodies rigidly together, so only `k_a ≤ j < k_b` count. The flange point uses the
//! chain's tip offset in place of `|c_b| + r_b`.
//!
//! **Mesh robots** ([`CollisionModel::covering_model`]). The motion is first certified on the
//! robot's covering balls, a ball robot whose balls contain the bodies: free there is free for
//! the bodies. Otherwise the bodies' own certificate decides, on clearances that are the balls'
//! lower bounds where those keep more than [`crate::collision::model::EXACT_BELOW_MM`] and exact
//! elsewhere. Any lower bound serves: a body's true clearance `d` changes no faster than the
//! body moves, so `d(t) ≥ c_a − t M` and `d(t) ≥ c_b − (1 − t) M`, and `c_a + c_b > M` keeps
//! one of them positive for every `t`.

use parry3d_f64::math::Vector;

use crate::collision::batch::edge::SweepRates;
use crate::collision::bodies::RobotBodies;
use crate::collision::model::{Clearances, CollisionModel};
use crate::kinematics::robot::chain::MM_PER_M;
use crate::kinematics::{ArmSpec, DhConvention, JointMotion};
use crate::math::Real;

mod row_rates;
pub use row_rates::RowRates;

/// Shortest interval, as a fraction of the edge, the bisection may reach.
const MIN_STEP: Real = 1e-9;
/// Most configurations one edge check may measure.
const MAX_SAMPLES: usize = 200_000;

/// The per-capsule, per-joint movement bounds `R_{s,j}` (mm/rad) of one arm.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionBound {
    /// Per polyline segment (all `2n + 1`), per joint: mm of movement per rad.
    per_segment: Vec<Vec<Real>>,
    /// First segment each joint moves (for a general robot: the first moving frame, `j + 1`).
    first_moved: Vec<usize>,
    /// Made for a general robot's bodies rather than a D-H polyline.
    general: bool,
    /// The self pairs' `(level, later)` of the model [`Self::for_model`] made this for (empty
    /// otherwise), and per pair, per joint, the rate of [`Self::relative_movement`] (mm/rad,
    /// 0 for the joints that do not count), flat, `dof` per pair.
    pair_levels: Vec<(usize, usize)>,
    pair_rates: Vec<Real>,
    /// The rates laid out for the batched sweep, when the model has a batched core.
    sweep: Option<SweepRates>,
}

impl MotionBound {
    /// The bounds for `arm` from its D-H lengths and tool offset.
    pub fn new(arm: &ArmSpec) -> Self {
        let ad: Vec<(Real, Real)> = arm.dh.iter().map(|r| (r.a, r.d)).collect();
        let tool = arm.tool.map_or(0.0, |t| Vector::from_array(t.position).length());
        Self::from_dh(arm.convention, &ad, tool)
    }

    /// [`Self::new`] from the D-H `(a, d)` per row and the tool offset's length (mm).
    pub fn from_dh(convention: DhConvention, ad: &[(Real, Real)], tool_length: Real) -> Self {
        let n = ad.len();
        let mut lengths = Vec::with_capacity(2 * n + 1);
        for &(a, d) in ad {
            match convention {
                DhConvention::Standard => lengths.extend([d.abs(), a.abs()]),
                DhConvention::Modified => lengths.extend([a.abs(), d.abs()]),
            }
        }
        lengths.push(tool_length);
        let first_moved: Vec<usize> = (0..n)
            .map(|j| match convention {
                DhConvention::Standard => 2 * j + 1,
                DhConvention::Modified => 2 * j + 2,
            })
            .collect();
        let per_segment = (0..lengths.len())
            .map(|s| first_moved.iter().map(|&f| if s >= f { lengths[f..=s].iter().sum() } else { 0.0 }).collect())
            .collect();
        Self { per_segment, first_moved, general: false, pair_levels: Vec::new(), pair_rates: Vec::new(), sweep: None }
    }

    /// The bounds of `model`'s bodies: [`Self::new`] for a D-H capsule model (bit for bit),
    /// the general chain bound of the module doc for a robot's bodies.
    pub fn for_model(model: &CollisionModel) -> Self {
        let mut bound = match model.robot_bodies() {
            Some(r) => Self::for_bodies(r),
            None => {
                let (convention, ad, tool) = model.dh_parts();
                Self::from_dh(convention, &ad, tool)
            }
        };
        bound.pair_levels = model.pair_levels().to_vec();
        bound.pair_rates = bound
            .pair_levels
            .iter()
            .flat_map(|&(level, later)| {
                let rates = &bound.per_segment[later];
                bound.first_moved.iter().zip(rates).map(move |(f, r)| if *f > level { *r } else { 0.0 })
            })
            .collect();
        bound.sweep = model.batch().map(|core| bound.sweep_rates_of(&core.layout));
        bound
    }

    /// Per link group and per self-pair block of `layout`, per joint, the largest rate of
    /// their balls (pairs): the rates of [`crate::collision::batch::edge::sweep`].
    fn sweep_rates_of(&self, layout: &crate::collision::batch::layout::Layout) -> SweepRates {
        let n = self.first_moved.len();
        let largest = |rows: &mut dyn Iterator<Item = &[Real]>| {
            let mut out = vec![0.0; n];
            for r in rows {
                out.iter_mut().zip(r).for_each(|(o, x)| *o = Real::max(*o, *x));
            }
            out
        };
        let group = layout
            .groups
            .iter()
            .flat_map(|g| largest(&mut (g.start..g.end).map(|b| self.per_segment[b].as_slice())))
            .collect();
        let block = layout
            .blocks
            .iter()
            .flat_map(|b| largest(&mut self.pair_rates[b.start * n..b.end * n].chunks_exact(n.max(1))))
            .collect();
        SweepRates { group, block }
    }

    /// The rates of the batched sweep, when this bound was made by [`Self::for_model`] for a
    /// model with a batched core.
    pub fn sweep_rates(&self) -> Option<&SweepRates> {
        self.sweep.as_ref()
    }

    /// Per self pair of `model` (in order), per joint, the rate of [`Self::relative_movement`]
    /// (mm/rad, 0 for a joint that does not count), flat: when this bound was made by
    /// [`Self::for_model`] for a model with the same pairs.
    pub fn pair_rates_for(&self, model: &CollisionModel) -> Option<&[Real]> {
        let levels = model.pair_levels();
        (!levels.is_empty() && self.pair_levels == levels).then_some(self.pair_rates.as_slice())
    }

    /// Per self pair of `model`, [`Self::relative_movement`] along the straight motion by `dq`
    /// (rad) into `out` (mm): from the rates kept for the model when this bound was made for
    /// one with the same pairs, the same values.
    pub fn pair_movements(&self, model: &CollisionModel, dq: &[Real], out: &mut Vec<Real>) {
        out.clear();
        let levels = model.pair_levels();
        if let Some(rates) = self.pair_rates_for(model) {
            let n = self.first_moved.len();
            out.extend(rates.chunks_exact(n).map(|r| r.iter().zip(dq).map(|(r, d)| r * d.abs()).sum::<Real>()));
        } else {
            out.extend(levels.iter().map(|&(level, later)| self.relative_movement(level, later, dq)));
        }
    }

    /// The general bound: per body then the flange, per variable (mm/rad, or mm/m for a
    /// prismatic joint). Computed per chain joint, then summed into each joint's variable
    /// (times the mimic multiplier); a variable counts as moving from its last chain joint, so
    /// the relative bound of a pair never leaves out a mimic joint between the two bodies.
    fn for_bodies(r: &RobotBodies) -> Self {
        let joints = &r.chain.joints;
        let m = joints.len();
        let offsets: Vec<Real> = joints.iter().map(|j| j.origin.origin.norm()).collect();
        // From joint j's axis point (frame j + 1's origin) to frame k's origin, k > j: the fixed
        // offsets and the longest slide of every prismatic joint in between.
        let reach = |j: usize, k: usize| -> Real { (j + 1..k).map(|i| offsets[i] + r.travel[i]).sum() };
        let rate = |j: usize, frame: usize, lever: Real| -> Real {
            if frame <= j {
                0.0
            } else if joints[j].motion == JointMotion::Prismatic {
                // A slide moves every point after it by exactly the slide: no lever arm.
                MM_PER_M
            } else {
                reach(j, frame) + lever
            }
        };
        // A point `c` of frame `j + 1` turns about joint j's axis, which passes through that
        // frame's origin along `axis`: its lever is its distance from the axis, not from the
        // origin (a ball on the axis does not move).
        let lever = |j: usize, frame: usize, c: &crate::math::Vec3| -> Real {
            if frame == j + 1 && joints[j].motion == JointMotion::Revolute {
                (c - joints[j].axis * c.dot(&joints[j].axis)).norm()
            } else {
                c.norm()
            }
        };
        let per_joint: Vec<Vec<Real>> = r
            .bodies
            .iter()
            .map(|b| {
                // A ball's clearance moves with its centre; any other shape's with its farthest point.
                let extent = if b.ball.is_some() { 0.0 } else { b.radius };
                (0..m).map(|j| rate(j, b.frame, lever(j, b.frame, &b.center) + extent)).collect()
            })
            .chain(std::iter::once((0..m).map(|j| rate(j, m, lever(j, m, &r.chain.tip.origin))).collect()))
            .collect();
        let n = r.dof();
        let per_segment = per_joint
            .iter()
            .map(|rates| {
                let mut v = vec![0.0; n];
                for (j, rate) in joints.iter().zip(rates) {
                    v[j.var] += j.scale.abs() * rate;
                }
                v
            })
            .collect();
        let mut first_moved = vec![0; n];
        for (i, j) in joints.iter().enumerate() {
            first_moved[j.var] = first_moved[j.var].max(i + 1);
        }
        Self { per_segment, first_moved, general: true, pair_levels: Vec::new(), pair_rates: Vec::new(), sweep: None }
    }

    /// Bound on how far any point of polyline segment `segment` moves along the straight
    /// joint motion by `dq` (rad), in mm.
    pub fn segment_movement(&self, segment: usize, dq: &[Real]) -> Real {
        self.per_segment[segment].iter().zip(dq).map(|(r, d)| r * d.abs()).sum()
    }

    /// Bound on how far the tool point moves along the straight joint motion by `dq` (mm).
    pub fn tool_movement(&self, dq: &[Real]) -> Real {
        self.segment_movement(self.per_segment.len() - 1, dq)
    }

    /// Bound on how far segment `later` moves relative to the link carrying segment `earlier`
    /// along the straight joint motion by `dq` (mm): only joints moving `later` but not
    /// `earlier` count.
    pub fn relative_movement(&self, earlier: usize, later: usize, dq: &[Real]) -> Real {
        self.per_segment[later]
            .iter()
            .zip(dq)
            .zip(&self.first_moved)
            .filter(|(_, f)| **f > earlier)
            .map(|((r, d), _)| r * d.abs())
            .sum()
    }

    /// True when this bound was made for a model of `model`'s kind and size (a D-H bound for a
    /// D-H model; the general one for a robot's bodies).
    pub fn fits(&self, model: &CollisionModel) -> bool {
        let rows = match model.robot_bodies() {
            Some(r) => r.bodies.len() + 1,
            None => 2 * model.dof() + 1,
        };
        self.per_segment.len() == rows && self.general == model.robot_bodies().is_some()
    }

    /// Per joint, the movement bound of polyline segment `segment` (mm per rad, the `R_{s,j}`).
    pub fn segment_rates(&self, segment: usize) -> &[Real] {
        &self.per_segment[segment]
    }

    /// True when joint `joint` moves segments after level `earlier` relative to it (it counts
    /// in [`Self::relative_movement`] for `earlier`).
    pub fn moves_after(&self, joint: usize, earlier: usize) -> bool {
        self.first_moved[joint] > earlier
    }

    /// The largest movement bound over all segments for `dq` (mm).
    pub fn max_movement(&self, dq: &[Real]) -> Real {
        (0..self.per_segment.len()).map(|s| self.segment_movement(s, dq)).fold(0.0, Real::max)
    }
}

/// What the certified check of one straight joint motion found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EdgeCheck {
    /// Certified free; the smallest clearance measured at the samples (mm), and how many
    /// configurations were measured.
    Free {
        /// Smallest clearance at the samples (mm).
        min_clearance: Real,
        /// Configurations measured, both ends included.
        samples: usize,
    },
    /// A sample is in collision (clearance ≤ 0) at fraction `t` of the motion.
    Collision {
        /// Fraction of the motion, in [0, 1].
        t: Real,
        /// The clearance found there (mm).
        clearance: Real,
    },
    /// The bisection could not certify the motion (it grazes an obstacle) near fraction `t`.
    Uncertified {
        /// Fraction of the motion, in [0, 1].
        t: Real,
    },
}

impl EdgeCheck {
    /// True when the motion is certified free.
    pub fn is_free(&self) -> bool {
        matches!(self, EdgeCheck::Free { .. })
    }
}

/// Reusable buffers for [`certify_edge`] and [`certify_edge_reusing`].
#[derive(Debug, Default)]
pub struct Scratch {
    pts: Vec<Vector>,
    q: Vec<Real>,
    dq: Vec<Real>,
    capsule_m: Vec<Real>,
    pair_m: Vec<Real>,
    /// The clearances measured by the current check: `store[..used]` (the rest are buffers).
    store: Vec<Clearances>,
    used: usize,
    stack: Vec<(Real, Real, usize, usize)>,
    /// The two ends of the last motion [`certify_edge_reusing`] checked, with their clearances.
    known: Vec<(Vec<Real>, Clearances)>,
    /// For a mesh robot, the buffers and bound of its covering balls' model.
    covering: Option<Box<CoveringScratch>>,
}

/// The certificate's buffers for a mesh robot's covering balls ([`CollisionModel::covering_model`]).
#[derive(Debug, Default)]
struct CoveringScratch {
    bound: Option<MotionBound>,
    scratch: Scratch,
}

impl Scratch {
    /// The clearances measured at the end `qb` of the last motion [`certify_edge`] certified
    /// free (or reached a verdict on), if any (none when a mesh robot's balls certified it).
    pub fn end_clearances(&self) -> Option<&Clearances> {
        self.store[..self.used].get(1)
    }

    /// A buffer for the next measurement: its index in `store`.
    fn next_slot(&mut self) -> usize {
        if self.used == self.store.len() {
            self.store.push(Clearances::default());
        }
        self.used += 1;
        self.used - 1
    }
}

/// Certifies the straight joint motion `qa → qb` (rad) against `model`, by the bound above.
pub fn certify_edge(
    model: &CollisionModel,
    bound: &MotionBound,
    qa: &[Real],
    qb: &[Real],
    s: &mut Scratch,
) -> EdgeCheck {
    s.known.clear();
    certify(model, bound, qa, qb, s, false)
}

/// [`certify_edge`] that takes the clearances of an end equal (bit for bit) to an end of the
/// previous motion checked with `s` from that check instead of measuring it again: the same
/// verdict for one less clearance query along a chain of motions (a path, a tree's extension,
/// shortcuts from one vertex). `s` must serve one `model` only.
pub fn certify_edge_reusing(
    model: &CollisionModel,
    bound: &MotionBound,
    qa: &[Real],
    qb: &[Real],
    s: &mut Scratch,
) -> EdgeCheck {
    let check = certify(model, bound, qa, qb, s, true);
    if s.used >= 2 {
        s.known.resize_with(2, Default::default);
        for (k, q) in [qa, qb].into_iter().enumerate() {
            let (known, store) = (&mut s.known[k], &s.store[k]);
            known.0.clear();
            known.0.extend_from_slice(q);
            known.1.assign(store);
        }
    }
    check
}

fn certify(
    model: &CollisionModel,
    bound: &MotionBound,
    qa: &[Real],
    qb: &[Real],
    s: &mut Scratch,
    reuse: bool,
) -> EdgeCheck {
    if let Some(balls) = model.covering_model() {
        let CoveringScratch { bound, scratch } = &mut **s.covering.get_or_insert_with(Default::default);
        let bound = match bound {
            Some(b) if b.fits(balls) => b,
            _ => bound.insert(MotionBound::for_model(balls)),
        };
        let check = if reuse {
            certify_edge_reusing(balls, bound, qa, qb, scratch)
        } else {
            certify_edge(balls, bound, qa, qb, scratch)
        };
        if check.is_free() {
            s.used = 0;
            return check;
        }
    }
    let own;
    let bound = if bound.fits(model) {
        bound
    } else {
        own = MotionBound::for_model(model);
        &own
    };
    let mut dq = std::mem::take(&mut s.dq);
    dq.clear();
    dq.extend(qa.iter().zip(qb).map(|(a, b)| b - a));
    let mut capsule_m = std::mem::take(&mut s.capsule_m);
    capsule_m.clear();
    capsule_m.extend(model.capsules().iter().map(|c| bound.segment_movement(c.segment, &dq)));
    let mut pair_m = std::mem::take(&mut s.pair_m);
    bound.pair_movements(model, &dq, &mut pair_m);
    let check = bisect(model, qa, qb, s, reuse, (&dq, &capsule_m, &pair_m));
    (s.dq, s.capsule_m, s.pair_m) = (dq, capsule_m, pair_m);
    check
}

/// The bisection of [`certify`], with the motion `dq` (rad) and the per-capsule and per-pair
/// movement bounds (mm) of the whole motion.
fn bisect(
    model: &CollisionModel,
    qa: &[Real],
    qb: &[Real],
    s: &mut Scratch,
    reuse: bool,
    (dq, capsule_m, pair_m): (&[Real], &[Real], &[Real]),
) -> EdgeCheck {
    s.used = 0;
    s.stack.clear();
    let measure = |t: Real, s: &mut Scratch| -> usize {
        s.q.clear();
        s.q.extend(qa.iter().zip(dq).map(|(a, d)| a + t * d));
        let i = s.next_slot();
        model.clearances_into(&s.q, &mut s.pts, &mut s.store[i]);
        i
    };
    let known = |q: &[Real], s: &mut Scratch| -> Option<usize> {
        let k = s.known.iter().position(|(k, _)| k.as_slice() == q)?;
        let i = s.next_slot();
        let (known, store) = (&s.known[k].1, &mut s.store[i]);
        store.assign(known);
        Some(i)
    };
    let ia = if reuse { known(qa, s) } else { None }.unwrap_or_else(|| measure(0.0, s));
    let ib = if reuse { known(qb, s) } else { None }.unwrap_or_else(|| measure(1.0, s));
    let mut min_clearance = Real::INFINITY;
    for (i, t) in [(ia, 0.0), (ib, 1.0)] {
        let c = s.store[i].min();
        if c <= 0.0 {
            return EdgeCheck::Collision { t, clearance: c };
        }
        min_clearance = min_clearance.min(c);
    }
    s.stack.push((0.0, 1.0, ia, ib));
    while let Some((t0, t1, i0, i1)) = s.stack.pop() {
        let w = t1 - t0;
        let (c0, c1) = (&s.store[i0], &s.store[i1]);
        let capsules_ok = || c0.capsule.iter().zip(&c1.capsule).zip(capsule_m).all(|((a, b), m)| a + b > w * m);
        let pairs_ok = || c0.pair.iter().zip(&c1.pair).zip(pair_m).all(|((a, b), m)| a + b > w * m);
        if capsules_ok() && pairs_ok() {
            continue;
        }
        let tm = 0.5 * (t0 + t1);
        if w < MIN_STEP || s.used >= MAX_SAMPLES {
            return EdgeCheck::Uncertified { t: tm };
        }
        let im = measure(tm, s);
        let c = s.store[im].min();
        if c <= 0.0 {
            return EdgeCheck::Collision { t: tm, clearance: c };
        }
        min_clearance = min_clearance.min(c);
        s.stack.push((tm, t1, im, i1));
        s.stack.push((t0, tm, i0, im));
    }
    EdgeCheck::Free { min_clearance, samples: s.used }
}

/// Certifies the joint polyline `path` edge by edge; the first failing edge's index and result,
/// or the smallest sampled clearance over the whole path (mm).
pub fn certify_path(
    model: &CollisionModel,
    bound: &MotionBound,
    path: &[Vec<Real>],
) -> Result<Real, (usize, EdgeCheck)> {
    let mut scratch = Scratch::default();
    let mut min = Real::INFINITY;
    for (i, w) in path.windows(2).enumerate() {
        match certify_edge_reusing(model, bound, &w[0], &w[1], &mut scratch) {
            EdgeCheck::Free { min_clearance, .. } => min = min.min(min_clearance),
            other => return Err((i, other)),
        }
    }
    Ok(min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Sphere;

    #[test]
    fn paper_arm_bounds_are_chain_lengths() {
        let bound = MotionBound::new(&ArmSpec::paper());
        // Joint 1 about the base axis: everything after it, 264 + 236 + 106 + 114 + 68 = 788 mm
        // plus the zero-length pieces (the first moved segment is the a1 = 0 one).
        let mut dq = [0.0; 6];
        dq[0] = 1.0;
        assert!((bound.tool_movement(&dq) - 788.0).abs() < 1e-12);
        // The base column (segment 0) never moves.
        assert_eq!(bound.segment_movement(0, &[1.0; 6]), 0.0);
        // Joint 6 only turns the zero-length tool offset: the flange point does not move.
        let mut dq6 = [0.0; 6];
        dq6[5] = 1.0;
        assert_eq!(bound.tool_movement(&dq6), 0.0);
    }

    #[test]
    fn certificate_agrees_with_dense_sampling() {
        let arm = ArmSpec::paper();
        let sphere = Sphere { center: [300.0, 200.0, 300.0], radius: 80.0 };
        let model = CollisionModel::new(&arm, &[sphere], 0.0);
        let bound = MotionBound::new(&arm);
        let qa = vec![0.0, -0.3, 0.6, 0.0, 1.0, 0.0];
        let mut scratch = Scratch::default();
        for k in 0..24 {
            let mut qb = qa.clone();
            qb[0] = -1.5 + 0.25 * k as Real;
            let check = certify_edge(&model, &bound, &qa, &qb, &mut scratch);
            let dense_min = (0..=2000)
                .map(|i| {
                    let t = i as Real / 2000.0;
                    let q: Vec<Real> = qa.iter().zip(&qb).map(|(a, b)| a + t * (b - a)).collect();
                    model.closest_contact(&q).map_or(Real::INFINITY, |c| c.distance())
                })
                .fold(Real::INFINITY, Real::min);
            if check.is_free() {
                assert!(dense_min > 0.0, "certified free but dense sampling found {dense_min} (k={k})");
            }
            if dense_min < -1.0 {
                assert!(!check.is_free(), "dense sampling found {dense_min} but certified (k={k})");
            }
        }
    }
}
