//! The verdict on `L` configurations at once: every ball against every obstacle and every
//! checked self pair, link by link behind the ball holding each link's balls, stopping at the
//! first hit. A lane's value is compared with two thresholds, [`F32_TOLERANCE`] below and
//! above the exact one, so that `f32` rounding never turns a verdict: below the lower one the
//! configuration collides (a *hit*), above the upper one it is free, in between it is *near*
//! and the exact `f64` check decides. Each ball, link and self pair may be inflated by a pad
//! (mm) for the certified sweep of [`super::edge`]; a pad only raises the upper threshold.

// The lane loops index several arrays by lane on purpose: plain indexed loops are what
// the compiler vectorises.
#![allow(clippy::needless_range_loop)]

use super::fk::{LaneFrame, frames_into};
use super::lanes::{Lanes, any, any_at_most};
use super::layout::Layout;
use super::scene::LaneScene;

/// Bound (mm) on how far the `f32` value of a ball's distance to an obstacle or to another
/// ball may lie from the exact one, rounding of the inputs included. Derived in [`super`].
pub const F32_TOLERANCE: f32 = 0.05;

/// Pads (mm) per link group and per self-pair block; all zero for a plain verdict.
#[derive(Debug, Clone, Copy)]
pub struct Pads<'a> {
    /// Per group of [`Layout::groups`].
    pub group: &'a [f32],
    /// Per block of [`Layout::blocks`].
    pub block: &'a [f32],
}

/// Per lane: some exact ball collides (`hit`), or some value lies within the upper threshold
/// (`near`, set for hits too).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LaneVerdict<const L: usize> {
    /// Certainly in collision.
    pub hit: [bool; L],
    /// Not certainly free.
    pub near: [bool; L],
}

/// Reusable buffers of [`check`].
#[derive(Debug, Clone, Default)]
pub struct Scratch<const L: usize> {
    frames: Vec<LaneFrame<L>>,
    centres: Vec<[Lanes<L>; 3]>,
    holds: Vec<[Lanes<L>; 3]>,
    placed: Vec<bool>,
}

/// `(a − t)²`, or −1 (no value is below) when `a − t` is negative.
#[inline(always)]
pub(super) fn lower(a: f32) -> f32 {
    let t = a - F32_TOLERANCE;
    if t >= 0.0 { t * t } else { -1.0 }
}

/// `(a + t)²`, or −1 when `a + t` is negative.
#[inline(always)]
pub(super) fn upper(a: f32) -> f32 {
    let t = a + F32_TOLERANCE;
    if t >= 0.0 { t * t } else { -1.0 }
}

/// Places the balls of group `g` (their centres, from the group's frame) unless already placed.
#[inline(always)]
pub(super) fn place_group<const L: usize>(
    layout: &Layout,
    g: usize,
    frames: &[LaneFrame<L>],
    centres: &mut [[Lanes<L>; 3]],
    placed: &mut [bool],
) {
    if placed[g] {
        return;
    }
    placed[g] = true;
    let group = &layout.groups[g];
    let frame = &frames[group.hold.frame];
    for b in group.start..group.end {
        centres[b] = frame.place(&layout.balls[b]);
    }
}

#[inline(always)]
pub(super) fn squared_distance<const L: usize>(a: &[Lanes<L>; 3], b: &[Lanes<L>; 3]) -> Lanes<L> {
    let mut out = [0.0; L];
    for k in 0..L {
        let (x, y, z) = (a[0][k] - b[0][k], a[1][k] - b[1][k], a[2][k] - b[2][k]);
        out[k] = x * x + y * y + z * z;
    }
    out
}

/// The verdict on the configurations `q` (`q[var]`, one lane each): stops at the first hit,
/// or at the first near value when `stop_at_near`.
#[inline(always)]
pub fn check<const L: usize>(
    layout: &Layout,
    scene: &LaneScene,
    q: &[Lanes<L>],
    pads: Option<Pads<'_>>,
    stop_at_near: bool,
    s: &mut Scratch<L>,
) -> LaneVerdict<L> {
    s.frames.resize(layout.joints.len() + 1, LaneFrame::identity());
    s.centres.resize(layout.balls.len(), [[0.0; L]; 3]);
    s.placed.clear();
    s.placed.resize(layout.groups.len(), false);
    frames_into(&layout.joints, q, &mut s.frames);
    // Every holding ball once: the obstacles and the self blocks both read them.
    s.holds.clear();
    for group in &layout.groups {
        let hold = s.frames[group.hold.frame].place(&group.hold);
        s.holds.push(hold);
    }
    let mut out = LaneVerdict { hit: [false; L], near: [false; L] };
    let done = |out: &LaneVerdict<L>| any(&out.hit) || stop_at_near && any(&out.near);
    for (g, group) in layout.groups.iter().enumerate() {
        let pad = pads.map_or(0.0, |p| p.group[g]);
        for o in &scene.obstacles {
            let v = o.value(&s.holds[g]);
            let t = upper(o.grow + group.hold.radius + pad);
            if !any_at_most(&v, t) {
                continue;
            }
            place_group(layout, g, &s.frames, &mut s.centres, &mut s.placed);
            for b in group.start..group.end {
                let ball = &layout.balls[b];
                let v = o.value(&s.centres[b]);
                let reach = o.grow + ball.radius;
                let (hit, near) = (if ball.exact { lower(reach) } else { -1.0 }, upper(reach + pad));
                for k in 0..L {
                    out.hit[k] |= v[k] <= hit;
                    out.near[k] |= v[k] <= near;
                }
            }
            if done(&out) {
                return out;
            }
        }
    }
    for (k, block) in layout.blocks.iter().enumerate() {
        let pad = pads.map_or(0.0, |p| p.block[k]);
        let (ga, gb) = (&layout.groups[block.a], &layout.groups[block.b]);
        let t = upper(ga.hold.radius + gb.hold.radius - block.inset + pad);
        if !any_at_most(&squared_distance(&s.holds[block.a], &s.holds[block.b]), t) {
            continue;
        }
        place_group(layout, block.a, &s.frames, &mut s.centres, &mut s.placed);
        place_group(layout, block.b, &s.frames, &mut s.centres, &mut s.placed);
        for &(i, j) in &layout.pairs[block.start..block.end] {
            let (a, b) = (&layout.balls[i], &layout.balls[j]);
            let v = squared_distance(&s.centres[i], &s.centres[j]);
            let reach = a.radius + b.radius - block.inset;
            let (hit, near) = (if a.exact && b.exact { lower(reach) } else { -1.0 }, upper(reach + pad));
            for l in 0..L {
                out.hit[l] |= v[l] <= hit;
                out.near[l] |= v[l] <= near;
            }
        }
        if done(&out) {
            return out;
        }
    }
    out
}
