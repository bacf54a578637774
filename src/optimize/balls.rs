//! The point problem's spheres as the objective sees them, with a bounding-volume hierarchy
//! over their boxes once there are many, so a segment visits only the spheres whose boxes it
//! crosses instead of every sphere. The tree is built by median splits (depth ≤ log₂ n + 1)
//! and walked with a fixed stack, so a query never allocates (with parry's `Bvh` a counting
//! allocator caught allocations on a grid of spheres, most likely its inline stack spilling).

use std::sync::Arc;

use super::ball::Ball;
use crate::geometry::segment_sphere::P3;
use crate::math::Real;

/// From this many spheres on, segment queries go through the BVH instead of a linear scan.
/// Below it (the paper's 1-4 spheres) the scan is faster and keeps the request order.
pub const BALL_BVH_THRESHOLD: usize = 16;

/// Most spheres in one leaf.
const LEAF_SIZE: usize = 4;
/// Most spheres visited in request order (a bit per sphere on the stack); beyond, tree order.
const ORDERED_MAX: usize = 2048;
/// Traversal stack depth: more than any median-split tree over `u32` indices needs.
const STACK: usize = 64;

/// Relative and absolute padding of every sphere's box (mm), so rounding in the box test never
/// drops a sphere the exact segment query would count.
const BOX_PAD_RELATIVE: Real = 1e-9;
const BOX_PAD_MM: Real = 1e-6;

/// One node of the flattened tree: its box, and either a leaf range of `order` or, for an
/// inner node, its right child (the left child follows it directly).
#[derive(Debug, Clone, Copy)]
struct Node {
    lo: P3,
    hi: P3,
    /// Leaf: first index into `order`; inner: index of the right child.
    first_or_right: u32,
    /// Leaf: number of spheres (≥ 1); inner: 0.
    count: u32,
}

#[derive(Debug)]
struct Tree {
    nodes: Vec<Node>,
    /// Sphere indices in leaf order.
    order: Vec<u32>,
}

/// The spheres of a problem, in request order, with the BVH when there are
/// [`BALL_BVH_THRESHOLD`] or more (cheap to clone: the tree is shared).
#[derive(Debug, Clone, Default)]
pub(crate) struct Balls {
    list: Vec<Ball>,
    tree: Option<Arc<Tree>>,
}

impl PartialEq for Balls {
    fn eq(&self, other: &Self) -> bool {
        self.list == other.list
    }
}

impl Balls {
    /// `list` indexed, with a BVH over the boxes of the spheres grown to their `keep_radius`.
    pub fn new(list: Vec<Ball>) -> Self {
        let tree = (list.len() >= BALL_BVH_THRESHOLD).then(|| Arc::new(Tree::build(&list)));
        Self { list, tree }
    }

    /// Every sphere, in request order.
    pub fn all(&self) -> &[Ball] {
        &self.list
    }

    /// The same spheres without the BVH: every query scans them all in request order.
    pub fn plain_scan(&self) -> Self {
        Self { list: self.list.clone(), tree: None }
    }

    /// True when segment queries go through the BVH.
    pub fn has_bvh(&self) -> bool {
        self.tree.is_some()
    }

    /// Calls `f` with every sphere that segment `a`–`b` may come within `keep_radius` of: all of
    /// them without a BVH; with one, those whose boxes the segment crosses. Always in request
    /// order (up to [`ORDERED_MAX`] spheres), so sums over the spheres are the plain scan's bit
    /// for bit: a skipped sphere would only have added zero. Allocates nothing.
    #[inline]
    pub fn near_segment(&self, a: &P3, b: &P3, mut f: impl FnMut(&Ball)) {
        let Some(tree) = &self.tree else {
            self.list.iter().for_each(f);
            return;
        };
        if self.list.len() > ORDERED_MAX {
            return tree.visit(a, b, |i| f(&self.list[i]));
        }
        let mut hit = [0u64; ORDERED_MAX / 64];
        tree.visit(a, b, |i| hit[i / 64] |= 1 << (i % 64));
        for (w, &word) in hit[..self.list.len().div_ceil(64)].iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                f(&self.list[64 * w + bits.trailing_zeros() as usize]);
                bits &= bits - 1;
            }
        }
    }
}

impl Tree {
    /// Calls `f` with the index of every sphere whose box segment `a`–`b` crosses, in the
    /// tree's fixed order.
    #[inline]
    fn visit(&self, a: &P3, b: &P3, mut f: impl FnMut(usize)) {
        let tree = self;
        let mut stack = [0u32; STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let index = stack[top];
            let node = &tree.nodes[index as usize];
            if !segment_meets_box(a, b, &node.lo, &node.hi) {
                continue;
            }
            if node.count > 0 {
                let first = node.first_or_right as usize;
                for &i in &tree.order[first..first + node.count as usize] {
                    f(i as usize);
                }
            } else {
                // The left child (next in the array) on top, so it is visited first.
                stack[top] = node.first_or_right;
                stack[top + 1] = index + 1;
                top += 2;
            }
        }
    }

    /// The tree over `list`'s padded boxes: median split along the longest axis of the centres.
    fn build(list: &[Ball]) -> Self {
        let mut order: Vec<u32> = (0..list.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * list.len() / LEAF_SIZE + 1);
        Self::split(list, &mut order, 0, &mut nodes);
        Self { nodes, order }
    }

    /// Appends the subtree over `order` (which starts at `offset` in the whole order) to `nodes`.
    fn split(list: &[Ball], order: &mut [u32], offset: usize, nodes: &mut Vec<Node>) {
        let (mut lo, mut hi) = ([Real::INFINITY; 3], [Real::NEG_INFINITY; 3]);
        let (mut clo, mut chi) = ([Real::INFINITY; 3], [Real::NEG_INFINITY; 3]);
        for &i in order.iter() {
            let b = &list[i as usize];
            let r = b.keep_radius * (1.0 + BOX_PAD_RELATIVE) + BOX_PAD_MM;
            for k in 0..3 {
                lo[k] = lo[k].min(b.center[k] - r);
                hi[k] = hi[k].max(b.center[k] + r);
                clo[k] = clo[k].min(b.center[k]);
                chi[k] = chi[k].max(b.center[k]);
            }
        }
        let here = nodes.len();
        if order.len() <= LEAF_SIZE {
            nodes.push(Node { lo, hi, first_or_right: offset as u32, count: order.len() as u32 });
            return;
        }
        nodes.push(Node { lo, hi, first_or_right: 0, count: 0 });
        let axis = (0..3).max_by(|&x, &y| (chi[x] - clo[x]).total_cmp(&(chi[y] - clo[y]))).unwrap_or(0);
        let mid = order.len() / 2;
        // Ties broken by index: the same spheres always give the same tree.
        order.select_nth_unstable_by(mid, |&x, &y| {
            list[x as usize].center[axis].total_cmp(&list[y as usize].center[axis]).then(x.cmp(&y))
        });
        let (left, right) = order.split_at_mut(mid);
        Self::split(list, left, offset, nodes);
        nodes[here].first_or_right = nodes.len() as u32;
        Self::split(list, right, offset + mid, nodes);
    }
}

/// True when segment `a`–`b` meets the closed box `[lo, hi]` (slab test, exact for
/// axis-parallel segments).
#[inline]
fn segment_meets_box(a: &P3, b: &P3, lo: &P3, hi: &P3) -> bool {
    let (mut t0, mut t1): (Real, Real) = (0.0, 1.0);
    for k in 0..3 {
        let d = b[k] - a[k];
        if d == 0.0 {
            if a[k] < lo[k] || a[k] > hi[k] {
                return false;
            }
            continue;
        }
        let (mut ta, mut tb) = ((lo[k] - a[k]) / d, (hi[k] - a[k]) / d);
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
        }
        t0 = t0.max(ta);
        t1 = t1.min(tb);
        if t0 > t1 {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    use super::*;
    use crate::geometry::Sphere;
    use crate::geometry::segment_sphere::closest;

    /// The BVH visits every sphere a segment comes within `keep_radius` of: checked against a
    /// plain scan on random spheres and random segments (long, short, axis-parallel).
    #[test]
    fn the_bvh_misses_no_sphere_a_segment_reaches() {
        let mut rng = StdRng::seed_from_u64(7);
        let list: Vec<Ball> = (0..300)
            .map(|_| {
                let center = [0, 1, 2].map(|_| rng.random_range(-500.0..500.0));
                Ball::new(&Sphere { center, radius: rng.random_range(5.0..60.0) }, 2.0)
            })
            .collect();
        let balls = Balls::new(list.clone());
        assert!(balls.has_bvh());
        let mut visited_total = 0;
        for s in 0..2_000 {
            let a: P3 = [0, 1, 2].map(|_| rng.random_range(-600.0..600.0));
            let mut b: P3 = if s % 2 == 0 { [0, 1, 2].map(|_| rng.random_range(-600.0..600.0)) } else { a };
            if s % 2 == 1 {
                b[s % 3] += rng.random_range(-300.0..300.0);
            }
            let mut visited = Vec::new();
            balls.near_segment(&a, &b, |ball| visited.push(ball.center));
            visited_total += visited.len();
            for ball in &list {
                if closest(&a, &b, &ball.center).distance() <= ball.keep_radius {
                    assert!(visited.contains(&ball.center), "segment {s} misses a sphere it reaches");
                }
            }
        }
        let tree = balls.tree.as_ref().expect("a tree");
        assert_eq!(tree.order.len(), list.len());
        // The pruning is real: far fewer visits than a scan.
        assert!(visited_total < 2_000 * list.len() / 4, "{visited_total} visits");
    }
}
