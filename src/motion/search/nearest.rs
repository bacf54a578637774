//! Nearest neighbours of joint vectors for the tree search: a k-d tree grown one node at a
//! time, whose answer is exactly the flat scan's (the smallest squared Euclidean distance, the
//! first node on ties), so a seeded search finds the same nodes, bit for bit, only sooner once
//! a tree holds thousands of nodes.
//!
//! A node splits on joint `depth mod dof` at its own value. A subtree beyond the split is
//! skipped only when the split's squared gap alone exceeds the best squared distance found:
//! every point there is at least that far (rounded sums of non-negative terms never fall below
//! one term), so no nearer or equally near node is skipped.

use crate::math::Real;

/// Below this many points a query scans them all: the scan is as fast up to about 5,000
/// vectors of 7 joints (`benches/nearest.rs`).
const SCAN_BELOW: usize = 5000;

/// Joint vectors (one flat array, `dof` values each) and their k-d tree.
#[derive(Debug, Clone)]
pub struct JointIndex {
    dof: usize,
    points: Vec<Real>,
    /// Per point, its children below and above its split (`NONE` when absent).
    children: Vec<[u32; 2]>,
    /// Per point, its split joint.
    axis: Vec<u8>,
    /// Search stack, reused: subtrees with a lower bound of their squared distances.
    stack: Vec<(u32, Real)>,
}

const NONE: u32 = u32::MAX;

impl JointIndex {
    /// An index of vectors of `dof` joints, holding `first`.
    pub fn new(first: &[Real]) -> Self {
        let mut index =
            Self { dof: first.len(), points: Vec::new(), children: Vec::new(), axis: Vec::new(), stack: Vec::new() };
        index.push(first);
        index
    }

    /// Number of vectors held.
    pub fn len(&self) -> usize {
        self.children.len()
    }

    /// True when no vector is held (never, after [`Self::new`]).
    pub fn is_empty(&self) -> bool {
        self.children.is_empty()
    }

    /// Vector `i` (rad).
    pub fn point(&self, i: usize) -> &[Real] {
        &self.points[i * self.dof..(i + 1) * self.dof]
    }

    /// Adds `q` (rad) as vector `len()`, returning its index.
    pub fn push(&mut self, q: &[Real]) -> usize {
        let i = self.len();
        self.points.extend_from_slice(q);
        self.children.push([NONE; 2]);
        if i == 0 {
            self.axis.push(0);
            return 0;
        }
        let (mut at, mut depth) = (0usize, 0usize);
        loop {
            let axis = self.axis[at] as usize;
            let side = usize::from(q[axis] >= self.point(at)[axis]);
            depth += 1;
            match self.children[at][side] {
                NONE => {
                    self.children[at][side] = i as u32;
                    self.axis.push((depth % self.dof) as u8);
                    return i;
                }
                next => at = next as usize,
            }
        }
    }

    /// The vector nearest `target`: the smallest squared distance, the first on ties.
    pub fn nearest(&mut self, target: &[Real]) -> usize {
        if self.len() < SCAN_BELOW {
            return scan(&self.points, self.dof, target);
        }
        let mut best = (Real::INFINITY, usize::MAX);
        let mut stack = std::mem::take(&mut self.stack);
        stack.clear();
        // Each stacked subtree with a lower bound of every squared distance in it.
        stack.push((0, 0.0));
        while let Some((at, bound)) = stack.pop() {
            if bound > best.0 {
                continue;
            }
            let at = at as usize;
            let d = distance2(self.point(at), target);
            if d < best.0 || (d == best.0 && at < best.1) {
                best = (d, at);
            }
            let axis = self.axis[at] as usize;
            let gap = target[axis] - self.point(at)[axis];
            let (near, far) = if gap >= 0.0 { (1, 0) } else { (0, 1) };
            // Pushed first, popped last: the far side once the near side is done.
            if self.children[at][far] != NONE {
                stack.push((self.children[at][far], bound.max(gap * gap)));
            }
            if self.children[at][near] != NONE {
                stack.push((self.children[at][near], bound));
            }
        }
        self.stack = stack;
        best.1
    }
}

/// The flat scan: the index of the vector of `points` (`dof` values each) nearest `target`,
/// the first on ties.
pub fn scan(points: &[Real], dof: usize, target: &[Real]) -> usize {
    let mut best = (Real::INFINITY, 0);
    for (i, q) in points.chunks_exact(dof).enumerate() {
        let d = distance2(q, target);
        if d < best.0 {
            best = (d, i);
        }
    }
    best.1
}

/// The squared Euclidean distance from `q` to `target`, summed in joint order.
fn distance2(q: &[Real], target: &[Real]) -> Real {
    q.iter().zip(target).map(|(a, b)| (a - b) * (a - b)).sum()
}

#[cfg(test)]
mod tests {
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    use super::*;

    /// The search as it was: every squared distance summed, the first smallest kept.
    fn plain_scan(points: &[Real], dof: usize, target: &[Real]) -> usize {
        let mut best = (Real::INFINITY, 0);
        for (i, q) in points.chunks_exact(dof).enumerate() {
            let d: Real = q.iter().zip(target).map(|(a, b)| (a - b) * (a - b)).sum();
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    #[test]
    fn the_tree_and_the_scan_answer_as_the_plain_scan() {
        let mut rng = StdRng::seed_from_u64(3);
        for dof in [1, 3, 7] {
            let first: Vec<Real> = (0..dof).map(|_| rng.random_range(-3.0..3.0)).collect();
            let mut index = JointIndex::new(&first);
            for n in 1..6000 {
                // Clustered points and repeated values, as a tree search grows them.
                if n % 7 == 0 {
                    let again = index.point(n / 2).to_vec();
                    index.push(&again);
                } else {
                    let q: Vec<Real> = (0..dof)
                        .map(|_| if rng.random_range(0..4) == 0 { 0.5 } else { rng.random_range(-3.0..3.0) })
                        .collect();
                    index.push(&q);
                }
                if n < SCAN_BELOW && n % 64 != 0 {
                    continue;
                }
                let target: Vec<Real> = (0..dof).map(|_| rng.random_range(-3.5..3.5)).collect();
                let want = plain_scan(&index.points, dof, &target);
                assert_eq!(index.nearest(&target), want, "dof {dof}, {n} points");
                assert_eq!(scan(&index.points, dof, &target), want);
                let on_a_point = index.point(rng.random_range(0..index.len())).to_vec();
                assert_eq!(index.nearest(&on_a_point), plain_scan(&index.points, dof, &on_a_point));
            }
        }
    }
}
