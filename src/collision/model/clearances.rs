//! One configuration measured by the collision model: its clearance rows (per body or capsule,
//! per self pair), the smallest distance, and the closest contact.

use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::query::details::distance_segment_segment;
use parry3d_f64::shape::Segment;

use super::{Clearances, CollisionModel, Contact, SOLID_CLEARANCE_CAP};
use crate::collision::bodies::RobotBodies;
use crate::collision::covering::Covering;
use crate::collision::fast::{FAR_GAP, FastScene, RowMask, SELF_FAR_GAP};
use crate::math::Real;

/// A mesh robot's body or pair whose balls keep more than this (mm) is not measured exactly:
/// its balls' lower bound stands (above the arm objective's margin and its gradient slack).
pub const EXACT_BELOW_MM: Real = 25.0;

thread_local! {
    /// A mesh robot's ball clearances of the configuration being measured.
    static BALL_CLEARANCES: std::cell::RefCell<Clearances> = std::cell::RefCell::new(Clearances::default());
}

impl CollisionModel {
    /// Clearances of configuration `q` (rad) into `out`, using `pts` as scratch.
    pub fn clearances_into(&self, q: &[Real], pts: &mut Vec<Vector>, out: &mut Clearances) {
        if let Some((r, fast)) = self.ball_robot() {
            return r.fast_clearances(q, pts, fast, &self.solids, None, &mut out.capsule, &mut out.pair);
        }
        if let (Some(r), Some(proxy), Some(covering)) = (&self.robot, &self.proxy, &self.covering) {
            return self.covered_clearances(r, proxy, covering, q, pts, out, EXACT_BELOW_MM);
        }
        if let Some(r) = &self.robot {
            let (spheres, solids, c) = (&self.spheres, &self.solids, self.clearance);
            return r.clearances_into(q, pts, spheres, solids, c, SOLID_CLEARANCE_CAP, &mut out.capsule, &mut out.pair);
        }
        self.polyline_into(q, pts);
        out.capsule.clear();
        for c in &self.capsules {
            let seg = Segment::new(pts[c.segment], pts[c.segment + 1]);
            let mut best = Real::INFINITY;
            for (center, reach) in self.centers.iter().zip(&self.reach) {
                let proj = seg.project_local_point(*center, true).point;
                best = best.min(proj.distance(*center) - reach);
            }
            if let Some((d, _)) = self.solid_clearance(pts[c.segment], pts[c.segment + 1]) {
                best = best.min(d);
            }
            out.capsule.push(best);
        }
        out.pair.clear();
        for &(i, j) in &self.self_pairs {
            let (a, b) = (self.capsules[i].segment, self.capsules[j].segment);
            let sa = Segment::new(pts[a], pts[a + 1]);
            let sb = Segment::new(pts[b], pts[b + 1]);
            let d = distance_segment_segment(&Default::default(), &sa, &sb);
            out.pair.push(d - 2.0 * self.link_radius);
        }
    }

    /// [`Self::clearances_into`] of a ball robot's rows that `only` marks (the others `+inf`);
    /// every row for any other model (see [`Self::has_row_mask`]).
    pub fn marked_clearances_into(&self, q: &[Real], pts: &mut Vec<Vector>, only: &RowMask, out: &mut Clearances) {
        match self.ball_robot() {
            Some((r, fast)) => {
                r.fast_clearances(q, pts, fast, &self.solids, Some(only), &mut out.capsule, &mut out.pair)
            }
            None => self.clearances_into(q, pts, out),
        }
    }

    /// True when [`Self::marked_clearances_into`] measures only the rows marked.
    pub fn has_row_mask(&self) -> bool {
        self.ball_robot().is_some()
    }

    /// A ball robot's bodies and its fast scene: the model whose rows can be measured apart.
    fn ball_robot(&self) -> Option<(&RobotBodies, &FastScene)> {
        Some((self.robot.as_ref()?, self.fast.as_deref()?))
    }

    /// A mesh robot's clearances for `q` (rad) into `out`: its balls' lower bounds, measured
    /// exactly where they are at most `below` (mm).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn covered_clearances(
        &self,
        r: &RobotBodies,
        proxy: &CollisionModel,
        covering: &Covering,
        q: &[Real],
        pts: &mut Vec<Vector>,
        out: &mut Clearances,
        below: Real,
    ) {
        Self::ball_lower_bounds(r, proxy, covering, q, pts, out);
        let (spheres, solids, c) = (&self.spheres, &self.solids, self.clearance);
        r.refine_clearances(q, spheres, solids, c, SOLID_CLEARANCE_CAP, below, &mut out.capsule, &mut out.pair);
    }

    /// A mesh robot's per-body clearances and per-pair distances at `q` (rad) into `out`, as
    /// lower bounds from its covering balls (`pts` is scratch).
    fn ball_lower_bounds(
        r: &RobotBodies,
        proxy: &CollisionModel,
        covering: &Covering,
        q: &[Real],
        pts: &mut Vec<Vector>,
        out: &mut Clearances,
    ) {
        BALL_CLEARANCES.with_borrow_mut(|balls| {
            proxy.clearances_into(q, pts, balls);
            let (bodies, pairs) = (r.bodies.len(), r.pairs.len());
            covering.lower_bounds(&balls.capsule, &balls.pair, bodies, pairs, &mut out.capsule, &mut out.pair);
        });
    }

    /// The smallest signed distance of `q` (rad, mm, less the clearance; self pairs included),
    /// `None` when there is nothing to hit: [`Self::closest_contact`]'s distance; for a mesh
    /// robot measured exactly on only the bodies and pairs whose balls' bound may be smallest.
    pub fn smallest_distance(&self, q: &[Real]) -> Option<Real> {
        if let (Some(r), Some(proxy), Some(covering)) = (&self.robot, &self.proxy, &self.covering) {
            let mut c = Clearances::default();
            Self::ball_lower_bounds(r, proxy, covering, q, &mut Vec::new(), &mut c);
            let (spheres, solids, cl) = (&self.spheres, &self.solids, self.clearance);
            let d = r.smallest_distance(q, spheres, solids, cl, SOLID_CLEARANCE_CAP, &c.capsule, &c.pair);
            return d.is_finite().then_some(d);
        }
        if self.ball_robot().is_some() {
            let mut pts = Vec::new();
            let smallest = BALL_CLEARANCES.with_borrow_mut(|c| {
                self.clearances_into(q, &mut pts, c);
                c.min()
            });
            if smallest < self.clearances_exact_below() {
                return Some(smallest);
            }
        }
        self.closest_contact(q).map(|c| c.distance())
    }

    /// Below this (mm), the smallest entry of [`Self::clearances_into`] is the exact smallest
    /// distance of [`Self::smallest_distance`]. A ball robot's fast clearances are exact below
    /// the culling gaps (a culled solid or link pair stands in with its gap, at least that
    /// far); a mesh robot's rows are exact up to [`EXACT_BELOW_MM`]; a D-H arm's rows are the
    /// general query's own values; a robot of other bodies is never taken on trust (0).
    pub fn clearances_exact_below(&self) -> Real {
        match (&self.robot, &self.fast, &self.covering) {
            (Some(_), Some(_), _) => (FAR_GAP - self.clearance).min(SELF_FAR_GAP),
            (Some(_), None, Some(_)) => EXACT_BELOW_MM,
            (Some(_), None, None) => 0.0,
            (None, _, _) => Real::INFINITY,
        }
    }

    /// The closest contact of configuration `q` (rad), or `None` when there is nothing to hit.
    pub fn closest_contact(&self, q: &[Real]) -> Option<Contact> {
        if let Some(r) = &self.robot {
            return self.robot_contact(r, q);
        }
        let mut pts = Vec::with_capacity(2 * self.dof() + 2);
        self.polyline_into(q, &mut pts);
        let mut best: Option<Contact> = None;
        let mut keep = |c: Contact| {
            if best.is_none_or(|b| c.distance() < b.distance()) {
                best = Some(c);
            }
        };
        for c in &self.capsules {
            let seg = Segment::new(pts[c.segment], pts[c.segment + 1]);
            for (sphere, (center, reach)) in self.centers.iter().zip(&self.reach).enumerate() {
                let distance = seg.project_local_point(*center, true).point.distance(*center) - reach;
                keep(Contact::Sphere { link: c.segment, sphere: self.solids.sphere_index(sphere), distance });
            }
            if let Some((distance, obstacle)) = self.solid_clearance(pts[c.segment], pts[c.segment + 1]) {
                keep(Contact::Obstacle { link: c.segment, obstacle, distance });
            }
        }
        let mut scratch = Clearances::default();
        self.clearances_into(q, &mut pts, &mut scratch);
        for (&(i, j), &distance) in self.self_pairs.iter().zip(&scratch.pair) {
            keep(Contact::SelfCollision { link: self.capsules[i].segment, other: self.capsules[j].segment, distance });
        }
        best
    }

    fn robot_contact(&self, r: &RobotBodies, q: &[Real]) -> Option<Contact> {
        let (obstacle, pair) = r.closest(q, &self.spheres, &self.solids, self.clearance, SOLID_CLEARANCE_CAP);
        let obstacle = obstacle.map(|(body, distance, index)| {
            let link = r.bodies[body].link;
            if self.solids.sphere_indices().contains(&index) || self.solids.is_empty() && !self.spheres.is_empty() {
                Contact::Sphere { link, sphere: index, distance }
            } else {
                Contact::Obstacle { link, obstacle: index, distance }
            }
        });
        let pair = pair.map(|(k, distance)| {
            let (i, j) = r.pairs[k];
            Contact::SelfCollision { link: r.bodies[i].link, other: r.bodies[j].link, distance }
        });
        match (obstacle, pair) {
            (Some(a), Some(b)) => Some(if b.distance() < a.distance() { b } else { a }),
            (a, b) => a.or(b),
        }
    }
}
