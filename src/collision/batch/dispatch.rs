//! Run-time dispatch of the lane loops to the widest SIMD the CPU has, through `pulp`
//! (AVX2 on x86-64-v3 machines, SSE2 otherwise; NEON on aarch64): each check below is compiled
//! once per instruction set (everything it calls is `#[inline(always)]`) and the set is picked
//! at run time, so one binary runs on any x86-64. Every set gives the same bits: the lanes use
//! plain IEEE `f32` operations (no fused multiply-add, no approximate root), which each set
//! rounds alike.

use std::sync::LazyLock;

use pulp::{Simd, WithSimd};

use super::lanes::Lanes;
use super::layout::Layout;
use super::scene::LaneScene;
use super::single::{OneScratch, check_one};
use super::verdict::{LaneVerdict, Pads, Scratch, check};

/// The instruction sets found on this CPU.
static ARCH: LazyLock<pulp::Arch> = LazyLock::new(pulp::Arch::new);

/// [`check`]'s arguments.
struct Many<'a, 'p, const L: usize> {
    layout: &'a Layout,
    scene: &'a LaneScene,
    q: &'a [Lanes<L>],
    pads: Option<Pads<'p>>,
    stop_at_near: bool,
    s: &'a mut Scratch<L>,
}

impl<const L: usize> WithSimd for Many<'_, '_, L> {
    type Output = LaneVerdict<L>;

    #[inline(always)]
    fn with_simd<S: Simd>(self, _: S) -> Self::Output {
        check(self.layout, self.scene, self.q, self.pads, self.stop_at_near, self.s)
    }
}

/// [`check_one`]'s arguments.
struct One<'a> {
    layout: &'a Layout,
    scene: &'a LaneScene,
    q: &'a [Lanes<1>],
    s: &'a mut OneScratch,
}

impl WithSimd for One<'_> {
    type Output = LaneVerdict<1>;

    #[inline(always)]
    fn with_simd<S: Simd>(self, _: S) -> Self::Output {
        check_one(self.layout, self.scene, self.q, self.s)
    }
}

/// [`check`], compiled for the widest instruction set of this CPU.
pub fn check_widest<const L: usize>(
    layout: &Layout,
    scene: &LaneScene,
    q: &[Lanes<L>],
    pads: Option<Pads<'_>>,
    stop_at_near: bool,
    s: &mut Scratch<L>,
) -> LaneVerdict<L> {
    ARCH.dispatch(Many { layout, scene, q, pads, stop_at_near, s })
}

/// [`check_one`], compiled for the widest instruction set of this CPU.
pub fn check_one_widest(layout: &Layout, scene: &LaneScene, q: &[Lanes<1>], s: &mut OneScratch) -> LaneVerdict<1> {
    ARCH.dispatch(One { layout, scene, q, s })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::batch::lanes::sin_cos;

    struct SinCos([f32; 8]);

    impl WithSimd for SinCos {
        type Output = ([f32; 8], [f32; 8]);

        #[inline(always)]
        fn with_simd<S: Simd>(self, _: S) -> Self::Output {
            sin_cos(&self.0)
        }
    }

    #[test]
    fn the_widest_set_gives_the_baselines_bits() {
        let xs: Vec<f32> = (0..4_000).map(|k| -20.0 + 0.01 * k as f32).collect();
        for x in xs.chunks_exact(8) {
            let lanes: [f32; 8] = x.try_into().expect("8 lanes");
            let plain = sin_cos(&lanes);
            let wide = ARCH.dispatch(SinCos(lanes));
            assert_eq!(plain.0.map(f32::to_bits), wide.0.map(f32::to_bits));
            assert_eq!(plain.1.map(f32::to_bits), wide.1.map(f32::to_bits));
        }
    }
}
