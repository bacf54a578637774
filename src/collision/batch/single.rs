//! The verdict on one configuration, with the lanes across the robot instead of across
//! configurations: the frames in scalar `f32`, then every link's holding ball against one
//! obstacle [`WIDTH`] links at a time, and every link pair's two holding balls [`WIDTH`] pairs at
//! a time; only the links and link pairs that come near have their balls tested, one by one.
//!
//! Each lane computes what [`super::verdict::check`] computes for that link or pair, with the
//! same `f32` operations in the same order, so every value has the same bits; the verdict
//! (hit, near, free) is an OR over all of them and does not depend on the order of the tests.

// The lane loops index several arrays by lane on purpose: plain indexed loops are what
// the compiler vectorises.
#![allow(clippy::needless_range_loop)]

use super::fk::{LaneFrame, frames_into};
use super::lanes::{Lanes, WIDTH, any};
use super::layout::Layout;
use super::scene::LaneScene;
use super::verdict::{LaneVerdict, lower, place_group, squared_distance, upper};

/// Reusable buffers of [`check_one`].
#[derive(Debug, Clone, Default)]
pub struct OneScratch {
    frames: Vec<LaneFrame<1>>,
    /// Holding-ball centres, [`WIDTH`] links per entry (mm).
    holds: Vec<[Lanes<WIDTH>; 3]>,
    /// Ball centres (mm), placed per link on demand.
    centres: Vec<[Lanes<1>; 3]>,
    placed: Vec<bool>,
    /// Per block of [`WIDTH`] link pairs: the two holding balls' centres (mm).
    pair_a: Vec<[Lanes<WIDTH>; 3]>,
    pair_b: Vec<[Lanes<WIDTH>; 3]>,
}

/// The verdict on the configuration `q` (one value per variable), stopping at the first hit:
/// the same as [`super::verdict::check`] with one lane and no pads.
#[inline(always)]
pub fn check_one(layout: &Layout, scene: &LaneScene, q: &[Lanes<1>], s: &mut OneScratch) -> LaneVerdict<1> {
    let groups = layout.groups.len();
    s.frames.resize(layout.joints.len() + 1, LaneFrame::identity());
    s.centres.resize(layout.balls.len(), [[0.0]; 3]);
    s.placed.clear();
    s.placed.resize(groups, false);
    frames_into(&layout.joints, q, &mut s.frames);
    // Far lanes past the last link: a huge centre is never near anything.
    s.holds.clear();
    s.holds.resize(groups.div_ceil(WIDTH), [[f32::MAX; WIDTH]; 3]);
    for (g, group) in layout.groups.iter().enumerate() {
        let c = s.frames[group.hold.frame].place(&group.hold);
        for i in 0..3 {
            s.holds[g / WIDTH][i][g % WIDTH] = c[i][0];
        }
    }
    let mut out = LaneVerdict { hit: [false], near: [false] };
    for o in &scene.obstacles {
        for chunk in 0..s.holds.len() {
            let v = o.value(&s.holds[chunk]);
            let radii = &layout.hold_radii[chunk];
            let mut near = [false; WIDTH];
            for k in 0..WIDTH {
                near[k] = v[k] <= upper(o.grow + radii[k]);
            }
            if !any(&near) {
                continue;
            }
            for k in (0..WIDTH).filter(|&k| near[k] && chunk * WIDTH + k < groups) {
                let g = chunk * WIDTH + k;
                place_group(layout, g, &s.frames, &mut s.centres, &mut s.placed);
                let group = &layout.groups[g];
                for b in group.start..group.end {
                    let ball = &layout.balls[b];
                    let v = o.value(&s.centres[b]);
                    let reach = o.grow + ball.radius;
                    let hit = if ball.exact { lower(reach) } else { -1.0 };
                    out.hit[0] |= v[0] <= hit;
                    out.near[0] |= v[0] <= upper(reach);
                }
                if out.hit[0] {
                    return out;
                }
            }
        }
    }
    let blocks = layout.blocks.len();
    s.pair_a.clear();
    s.pair_b.clear();
    s.pair_a.resize(blocks.div_ceil(WIDTH), [[0.0; WIDTH]; 3]);
    s.pair_b.resize(blocks.div_ceil(WIDTH), [[f32::MAX; WIDTH]; 3]);
    for (k, block) in layout.blocks.iter().enumerate() {
        let (chunk, l) = (k / WIDTH, k % WIDTH);
        let (a, b) = ((block.a / WIDTH, block.a % WIDTH), (block.b / WIDTH, block.b % WIDTH));
        for i in 0..3 {
            s.pair_a[chunk][i][l] = s.holds[a.0][i][a.1];
            s.pair_b[chunk][i][l] = s.holds[b.0][i][b.1];
        }
    }
    for chunk in 0..s.pair_a.len() {
        let v = squared_distance(&s.pair_a[chunk], &s.pair_b[chunk]);
        let reach = &layout.block_reach[chunk];
        let mut near = [false; WIDTH];
        for l in 0..WIDTH {
            near[l] = v[l] <= upper(reach[l]);
        }
        if !any(&near) {
            continue;
        }
        for l in (0..WIDTH).filter(|&l| near[l] && chunk * WIDTH + l < blocks) {
            let block = &layout.blocks[chunk * WIDTH + l];
            place_group(layout, block.a, &s.frames, &mut s.centres, &mut s.placed);
            place_group(layout, block.b, &s.frames, &mut s.centres, &mut s.placed);
            for &(i, j) in &layout.pairs[block.start..block.end] {
                let (a, b) = (&layout.balls[i], &layout.balls[j]);
                let d = squared_distance(&s.centres[i], &s.centres[j]);
                let reach = a.radius + b.radius - block.inset;
                let hit = if a.exact && b.exact { lower(reach) } else { -1.0 };
                out.hit[0] |= d[0] <= hit;
                out.near[0] |= d[0] <= upper(reach);
            }
            if out.hit[0] {
                return out;
            }
        }
    }
    out
}
