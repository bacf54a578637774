//! The batched collision core: a sphere robot against an analytic scene (spheres, oriented
//! boxes, cylinders, capsules), [`WIDTH`] configurations at once, in `f32` lanes.
//!
//! **Layout** ([`layout`]): the chain's joints and every ball (frame, centre in it, radius),
//! structure-of-arrays; FK of all frames runs lane by lane ([`fk`]), then every link's holding
//! ball, and only where it comes near, the link's balls, are tested against the obstacles
//! ([`scene`]) and the checked self pairs ([`verdict`]), stopping at the first hit. The lanes
//! are `[f32; L]` loops of plain `a * b + c` (no fused multiply-add, no approximate root):
//! every lane's bits are the same whatever the SIMD width, so plans stay deterministic. The
//! loops are auto-vectorised for each instruction set and picked at run time ([`dispatch`]:
//! AVX2 where the CPU has it, else SSE2 on x86-64; NEON on aarch64).
//!
//! **Rounding.** Every input is rounded to `f32` (relative error `ε = 2⁻²⁴`): joint values
//! (`|q| ≤ 2π`: ≤ 2.4e-7 rad each, moving a ball by at most `Σ_j R_{b,j}` times that, below
//! 2e-3 mm for arms within 2 m), lengths and obstacle poses (≤ 2e-4 mm for coordinates
//! within 4 m), sines and cosines (≤ 2e-7 absolute, as for the joint values). FK chains at
//! most a few dozen products of rotations (entries ≤ 1) and sums of coordinates (≤ 4 m), each
//! rounding by at most `ε` of its operands: with 24 joints, under 100 roundings of ≤ 2.4e-4 mm
//! each along any coordinate, 0.024 mm. The distance itself adds a few roundings of values
//! within 4 m. [`F32_TOLERANCE`] = 0.05 mm covers the sum; the test
//! `tests/planning/batch_core.rs` holds the batched verdict to an independent checker on
//! random MotionBenchMaker UR5 configurations.
//!
//! **Verdict.** A ball of radius `r` collides with an obstacle when its centre lies within
//! `g + r` of the obstacle's core ([`scene`]), with two balls of a checked pair when their
//! centres lie within `r_a + r_b − inset`. The `f32` distance lies within the tolerance of the
//! exact one, so below `reach − tolerance` the configuration collides, above
//! `reach + tolerance` it does not, and in between (*near*) the exact `f64` check decides:
//! the batched verdict is the exact model's, at `f32` speed.
//!
//! **Certified motion** ([`edge`]). Along `q(t) = q_a + t Δq` a ball centre of link `g`
//! moves at most `M_g = Σ_j R_{g,j} |Δq_j|` (mm), `R_{g,j}` the per-joint rates of
//! [`crate::collision::certificate`] (the largest over the link's balls), and moves no faster
//! than `M_g` per unit of `t`. With `n` chosen so that `M_g / n ≤ spacing` and the samples
//! `t_i = i / n`, every `t` lies within `1 / (2n)` of a sample, where the centre is within
//! `d_g / 2 = M_g / (2n)` of where it is at `t`. So the ball at `t` lies inside the sample's
//! ball grown by `d_g / 2`: the grown balls at the samples cover every ball's swept volume,
//! and if none of them comes within the clearance of an obstacle (with the tolerance above),
//! no configuration of the motion does. A self pair's distance changes no faster than the
//! relative movement of its two balls ([`crate::collision::certificate::MotionBound::relative_movement`]'s
//! rates, the largest over the pairs of a link pair): the pair's reach grown by half the
//! relative movement between samples covers it likewise. A free sweep is therefore a proof;
//! a sweep that comes near proves nothing and the caller runs the exact `f64` certificate.
//!
//! **Mesh robots.** The layout comes from one function ([`layout::robot_balls`]) that gives
//! every ball with a flag: exact (the ball is the body) or covering (a proxy). A hit on a
//! covering ball is never a collision, only *near*: the exact check decides.

// The lane loops index several arrays by lane on purpose: plain indexed loops are what
// the compiler vectorises.
#![allow(clippy::needless_range_loop)]

pub mod dispatch;
pub mod edge;
pub mod fk;
pub mod lanes;
pub mod layout;
pub mod scene;
pub mod single;
pub mod verdict;

use std::cell::RefCell;

use crate::collision::bodies::RobotBodies;
use crate::geometry::{Solids, Sphere};
use crate::math::Real;
use layout::Layout;
use scene::LaneScene;
use single::OneScratch;
use verdict::{LaneVerdict, Scratch};

pub use verdict::F32_TOLERANCE;

pub use lanes::WIDTH;

/// The robot and scene ready for batched checks.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchCore {
    /// The robot's balls and chain.
    pub layout: Layout,
    /// The obstacles.
    pub scene: LaneScene,
}

/// The verdict on one configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Certainly free.
    Free,
    /// Certainly in collision.
    Hit,
    /// Within the `f32` tolerance (or a covering ball hit): ask the exact check.
    Near,
}

thread_local! {
    static ONE: RefCell<OneScratch> = RefCell::new(OneScratch::default());
    static MANY: RefCell<Scratch<WIDTH>> = RefCell::new(Scratch::default());
}

impl BatchCore {
    /// The core for `bodies` among `spheres` and `solids`, keeping `clearance` (mm); `None`
    /// when a body is not a ball or a solid is not analytic (the exact path then runs).
    pub fn new(bodies: &RobotBodies, spheres: &[Sphere], solids: &Solids, clearance: Real) -> Option<Self> {
        // World objects of the allowed-collision matrix are checked through their pairs only,
        // never against the obstacles: the exact path handles them.
        if bodies.world_from < bodies.bodies.len() || bodies.world_pairs_from < bodies.pairs.len() {
            return None;
        }
        let layout = Layout::new(bodies)?;
        if layout.joints.len() > crate::kinematics::robot::arm::MAX_JOINTS || clearance.is_nan() || clearance < 0.0 {
            return None;
        }
        let scene = LaneScene::new(spheres, solids, clearance)?;
        Some(Self { layout, scene })
    }

    /// The verdict on configuration `q` (rad).
    pub fn verdict(&self, q: &[Real]) -> Verdict {
        ONE.with_borrow_mut(|s| {
            let mut lanes = [[0.0f32; 1]; crate::kinematics::robot::arm::MAX_JOINTS];
            for (l, x) in lanes.iter_mut().zip(q) {
                l[0] = *x as f32;
            }
            let q = &lanes[..self.layout.dof];
            let v = dispatch::check_one_widest(&self.layout, &self.scene, q, s);
            if v.hit[0] {
                Verdict::Hit
            } else if v.near[0] {
                Verdict::Near
            } else {
                Verdict::Free
            }
        })
    }

    /// The verdicts on up to [`WIDTH`] configurations `qs` (rad) at once, stopping at the first
    /// hit (lanes past `qs.len()` repeat the last configuration).
    pub fn verdicts(&self, qs: &[&[Real]]) -> LaneVerdict<WIDTH> {
        MANY.with_borrow_mut(|s| {
            let mut lanes = [[0.0f32; WIDTH]; crate::kinematics::robot::arm::MAX_JOINTS];
            for l in 0..WIDTH {
                if let Some(q) = qs.get(l.min(qs.len().saturating_sub(1))) {
                    for (j, x) in q.iter().enumerate().take(self.layout.dof) {
                        lanes[j][l] = *x as f32;
                    }
                }
            }
            let q = &lanes[..self.layout.dof];
            dispatch::check_widest(&self.layout, &self.scene, q, None, false, s)
        })
    }
}
