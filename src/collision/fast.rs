//! The hot loop for sphere-approximated robots (every body a ball, as in the MotionBenchMaker
//! spheres URDF): world ball centres in one contiguous array, per-link bounding boxes to cull
//! far solids, analytic ball–box / ball–cylinder / ball–capsule / ball–ball distances
//! ([`PointSolid`]), parry only for convex hulls and meshes, and [`RobotBodies::fast_is_free`]
//! stopping at the first hit where only a verdict is needed.
//!
//! A culled solid still gives every ball of the link a lower bound (the gap between the link's
//! box and the solid's box, capped), so the certificate's per-body clearances stay lower bounds.
//! Self pairs are culled alike by link pair: the gap between the balls holding the two links
//! ([`crate::collision::bodies::GroupBall`]) is a lower bound of every pair's distance between
//! them, used as it is when farther than [`SELF_FAR_GAP`], and the verdict skips a link pair
//! whose holding balls do not overlap.

use std::cell::RefCell;

use parry3d_f64::math::Vector;

use crate::collision::bodies::{PairBlock, RobotBodies};
use crate::geometry::point_solid::PointSolid;
use crate::geometry::{Solids, Sphere};
use crate::kinematics::Frame;
use crate::math::{Real, Vec3};

/// Beyond this gap (mm) between a link's box and a solid's box, the gap stands in for every
/// ball's distance (a lower bound; the certificate needs no more when this far).
pub const FAR_GAP: Real = 40.0;
/// Beyond this gap (mm, insets added) between the balls holding two links, the gap stands in
/// for the distance of every checked pair between them (a lower bound).
pub const SELF_FAR_GAP: Real = 30.0;

/// A request's obstacles laid out for the hot loop.
#[derive(Debug, Clone, Default)]
pub struct FastScene {
    /// Spheres: centre, radius + clearance, request index.
    spheres: Vec<([Real; 3], Real, usize)>,
    /// Boxes, cylinders and capsules.
    analytic: Vec<PointSolid>,
    /// Positions in [`Solids::all`] of the other solids (parry).
    slow: Vec<usize>,
    /// Distance kept from every obstacle (mm).
    clearance: Real,
    /// Clearances are capped here (mm), as for the general model.
    cap: Real,
}

impl FastScene {
    /// The scene of `spheres` and `solids`, keeping `clearance` (mm), distances capped at `cap`.
    pub fn new(spheres: &[Sphere], solids: &Solids, clearance: Real, cap: Real) -> Self {
        let mut analytic = Vec::new();
        let mut slow = Vec::new();
        for (k, s) in solids.all().iter().enumerate() {
            match PointSolid::new(s) {
                Some(p) => analytic.push(p),
                None => slow.push(k),
            }
        }
        let spheres =
            spheres.iter().enumerate().map(|(k, s)| (s.center, s.radius + clearance, solids.sphere_index(k))).collect();
        Self { spheres, analytic, slow, clearance, cap }
    }
}

/// Which rows [`RobotBodies::fast_clearances`] measures: per link group, per pair block.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RowMask {
    /// Per entry of [`RobotBodies::groups`]: measure its bodies' obstacle clearances.
    pub links: Vec<bool>,
    /// Per entry of [`RobotBodies::pair_blocks`]: measure its pairs.
    pub blocks: Vec<bool>,
}

/// World balls of the current configuration: `[x, y, z, radius]` (mm).
struct Placed {
    /// Every body's ball.
    balls: Vec<[Real; 4]>,
    /// Every group's holding ball.
    groups: Vec<[Real; 4]>,
    /// Per group, whether [`RobotBodies::place_marked`] has placed its balls and holding ball
    /// (read only there).
    done: Vec<bool>,
}

thread_local! {
    /// The balls of the configuration being checked.
    static PLACED: RefCell<Placed> =
        const { RefCell::new(Placed { balls: Vec::new(), groups: Vec::new(), done: Vec::new() }) };
}

/// The world ball `[x, y, z, radius]` (mm) of a ball centred at `center` in moving frame `frame`.
#[inline]
fn world_ball(frames: &[Frame], frame: usize, center: &Vec3, radius: Real) -> [Real; 4] {
    let f = &frames[frame];
    let c = f.rotation * center + f.origin;
    [c.x, c.y, c.z, radius]
}

#[inline]
fn dist(a: &[Real; 4], b: &[Real; 3]) -> Real {
    let (x, y, z) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    (x * x + y * y + z * z).sqrt()
}

impl RobotBodies {
    /// True when every body is a ball (the hot loop applies).
    pub fn all_balls(&self) -> bool {
        !self.bodies.is_empty() && self.bodies.iter().all(|b| b.ball.is_some())
    }

    /// Frames for `q` (rad); ball centres (world) and radii into `balls`; the flange frame.
    fn balls_into(&self, q: &[Real], frames: &mut [Frame], balls: &mut Vec<[Real; 4]>) -> Frame {
        let flange = self.chain.frames_into(q, &mut frames[..self.frame_count()]);
        balls.clear();
        balls.extend(self.bodies.iter().map(|b| world_ball(frames, b.frame, &b.center, b.radius)));
        flange
    }

    /// Frames for `q` (rad); body and group balls (world) into `placed`; the flange frame.
    fn place_balls(&self, q: &[Real], frames: &mut [Frame], placed: &mut Placed) -> Frame {
        let flange = self.balls_into(q, frames, &mut placed.balls);
        placed.groups.clear();
        placed.groups.extend(self.group_balls.iter().map(|g| world_ball(frames, g.frame, &g.center, g.radius)));
        flange
    }

    /// Frames for `q` (rad) and, in `placed`, only the balls of the groups `mask` reads (its
    /// links, and both links of its pair blocks); the flange frame.
    fn place_marked(&self, q: &[Real], frames: &mut [Frame], placed: &mut Placed, mask: &RowMask) -> Frame {
        let flange = self.chain.frames_into(q, &mut frames[..self.frame_count()]);
        placed.balls.resize(self.bodies.len(), [0.0; 4]);
        placed.groups.resize(self.group_balls.len(), [0.0; 4]);
        placed.done.clear();
        placed.done.resize(self.groups.len(), false);
        let marked_blocks = self.pair_blocks.iter().zip(&mask.blocks).filter(|(_, m)| **m);
        let wanted = mask
            .links
            .iter()
            .enumerate()
            .filter(|(_, m)| **m)
            .map(|(k, _)| k)
            .chain(marked_blocks.flat_map(|(b, _)| [b.a, b.b]));
        for k in wanted {
            if placed.done[k] {
                continue;
            }
            placed.done[k] = true;
            let (start, end) = self.groups[k];
            for (b, out) in self.bodies[start..end].iter().zip(&mut placed.balls[start..end]) {
                *out = world_ball(frames, b.frame, &b.center, b.radius);
            }
            let g = &self.group_balls[k];
            placed.groups[k] = world_ball(frames, g.frame, &g.center, g.radius);
        }
        flange
    }

    /// A lower bound of the distance (mm, insets added) of every pair of `block`.
    #[inline]
    fn block_gap(block: &PairBlock, groups: &[[Real; 4]]) -> Real {
        let (a, b) = (&groups[block.a], &groups[block.b]);
        dist(a, &[b[0], b[1], b[2]]) - a[3] - b[3] + block.inset
    }

    /// The box of the balls `range` (mm).
    fn group_box(balls: &[[Real; 4]]) -> ([Real; 3], [Real; 3]) {
        let mut lo = [Real::INFINITY; 3];
        let mut hi = [Real::NEG_INFINITY; 3];
        for b in balls {
            for k in 0..3 {
                lo[k] = lo[k].min(b[k] - b[3]);
                hi[k] = hi[k].max(b[k] + b[3]);
            }
        }
        (lo, hi)
    }

    /// Per-ball obstacle clearances (mm, lower bounds, less the clearance) and per-pair self
    /// distances for `q` (rad); `pts` gets the frames' origins and the flange (last). With
    /// `only`, just the link groups and pair blocks it marks are measured; the other entries
    /// are `+inf`.
    #[allow(clippy::too_many_arguments)]
    pub fn fast_clearances(
        &self,
        q: &[Real],
        pts: &mut Vec<Vector>,
        scene: &FastScene,
        solids: &Solids,
        only: Option<&RowMask>,
        body_out: &mut Vec<Real>,
        pair_out: &mut Vec<Real>,
    ) {
        let mut frames = [Frame::identity(); crate::kinematics::robot::arm::MAX_JOINTS + 1];
        PLACED.with_borrow_mut(|placed| {
            let flange = match only {
                Some(mask) => self.place_marked(q, &mut frames, placed, mask),
                None => self.place_balls(q, &mut frames, placed),
            };
            let balls = &placed.balls;
            pts.clear();
            pts.extend(frames[..self.frame_count()].iter().map(|f| Vector::new(f.origin.x, f.origin.y, f.origin.z)));
            pts.push(Vector::new(flange.origin.x, flange.origin.y, flange.origin.z));
            body_out.clear();
            body_out.resize(balls.len(), Real::INFINITY);
            let measured_link = |k: usize| only.is_none_or(|m| m.links[k]);
            for (_, &(start, end)) in
                self.groups.iter().enumerate().filter(|(k, g)| !self.is_world(g.0) && measured_link(*k))
            {
                let group = &balls[start..end];
                let out = &mut body_out[start..end];
                for (c, reach, _) in &scene.spheres {
                    for (b, o) in group.iter().zip(out.iter_mut()) {
                        *o = o.min(dist(b, c) - b[3] - reach);
                    }
                }
                let (lo, hi) = Self::group_box(group);
                // Far solids: the nearest of their box gaps stands in for every ball (a root
                // only for a new nearest).
                let mut far_squared = Real::INFINITY;
                for s in &scene.analytic {
                    let gap_squared = s.box_gap_squared(&lo, &hi);
                    if gap_squared > FAR_GAP * FAR_GAP {
                        far_squared = far_squared.min(gap_squared);
                        continue;
                    }
                    for (b, o) in group.iter().zip(out.iter_mut()) {
                        let d = s.signed_distance([b[0], b[1], b[2]]).min(scene.cap) - b[3];
                        *o = o.min(d - scene.clearance);
                    }
                }
                if far_squared < Real::INFINITY {
                    let bound = far_squared.sqrt().min(scene.cap) - scene.clearance;
                    out.iter_mut().for_each(|o| *o = o.min(bound));
                }
                for &k in &scene.slow {
                    let s = &solids.all()[k];
                    for (b, o) in group.iter().zip(out.iter_mut()) {
                        let d = s.point_signed_distance(&[b[0], b[1], b[2]]).min(scene.cap) - b[3];
                        *o = o.min(d - scene.clearance);
                    }
                }
            }
            pair_out.clear();
            pair_out.resize(self.pairs.len(), Real::INFINITY);
            for (_, block) in self.pair_blocks.iter().enumerate().filter(|(k, _)| only.is_none_or(|m| m.blocks[*k])) {
                let out = &mut pair_out[block.start..block.end];
                let gap = Self::block_gap(block, &placed.groups);
                if gap > SELF_FAR_GAP {
                    out.fill(gap);
                    continue;
                }
                let pairs = self.pairs[block.start..block.end].iter().zip(&self.pair_insets[block.start..block.end]);
                for (o, (&(i, j), inset)) in out.iter_mut().zip(pairs) {
                    let (a, b) = (&balls[i], &balls[j]);
                    *o = dist(a, &[b[0], b[1], b[2]]) - a[3] - b[3] + inset;
                }
            }
        });
    }

    /// True when no ball comes within the clearance of an obstacle and no checked pair
    /// overlaps at `q` (rad); stops at the first hit.
    pub fn fast_is_free(&self, q: &[Real], scene: &FastScene, solids: &Solids) -> bool {
        let mut frames = [Frame::identity(); crate::kinematics::robot::arm::MAX_JOINTS + 1];
        PLACED.with_borrow_mut(|placed| {
            self.place_balls(q, &mut frames, placed);
            let balls = &placed.balls;
            for block in &self.pair_blocks {
                if Self::block_gap(block, &placed.groups) > 0.0 {
                    continue;
                }
                let pairs = self.pairs[block.start..block.end].iter().zip(&self.pair_insets[block.start..block.end]);
                for (&(i, j), inset) in pairs {
                    let (a, b) = (&balls[i], &balls[j]);
                    if dist(a, &[b[0], b[1], b[2]]) - a[3] - b[3] + inset <= 0.0 {
                        return false;
                    }
                }
            }
            for &(start, end) in self.groups.iter().filter(|g| !self.is_world(g.0)) {
                let group = &balls[start..end];
                for (c, reach, _) in &scene.spheres {
                    if group.iter().any(|b| dist(b, c) - b[3] - reach <= 0.0) {
                        return false;
                    }
                }
                let (lo, hi) = Self::group_box(group);
                // The clearance is not negative: comparing squares is comparing gaps.
                let reach_squared = scene.clearance * scene.clearance;
                for s in &scene.analytic {
                    if s.box_gap_squared(&lo, &hi) > reach_squared {
                        continue;
                    }
                    if group.iter().any(|b| s.signed_distance([b[0], b[1], b[2]]) - b[3] - scene.clearance <= 0.0) {
                        return false;
                    }
                }
                for &k in &scene.slow {
                    let s = &solids.all()[k];
                    if group
                        .iter()
                        .any(|b| s.point_signed_distance(&[b[0], b[1], b[2]]) - b[3] - scene.clearance <= 0.0)
                    {
                        return false;
                    }
                }
            }
            true
        })
    }
}
