//! The certified sweep of one straight joint motion `q(t) = q_a + t Δq`, `t ∈ [0, 1]`: the
//! `n + 1` samples `t_i = i / n` checked in batches of [`WIDTH`], every ball of link `g`
//! inflated by `d_g / 2` and every self pair of block `p` by `d_p / 2`, where `d_g`, `d_p`
//! (mm) bound how far a ball (of the link, or relative to the other ball of the pair) moves
//! between consecutive samples. See [`super`] for why a free answer is a proof.

use super::dispatch::check_widest;
use super::lanes::Lanes;
use super::verdict::{Pads, Scratch};
use super::{BatchCore, WIDTH};
use crate::math::Real;

/// Most samples one sweep takes; beyond, the sweep answers [`Sweep::Unknown`].
pub const MAX_SWEEP_SAMPLES: usize = 1 << 14;

/// Per-link and per-block movement rates (mm/rad, or mm/m for a slide), `dof` per row: a
/// ball's centre moves at most `Σ_j rate_j |Δq_j|` along the motion (relative to the other
/// ball, for a block). The largest rate over the link's balls (the block's pairs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SweepRates {
    /// Per group, `dof` rates.
    pub group: Vec<Real>,
    /// Per block, `dof` rates.
    pub block: Vec<Real>,
}

/// What a sweep found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sweep {
    /// Certified free; the samples checked.
    Free(usize),
    /// A sample certainly collides.
    Blocked,
    /// An inflated sample came near: the sweep proves nothing.
    Unknown,
}

/// Reusable buffers of [`sweep`].
#[derive(Debug, Clone, Default)]
pub struct SweepScratch {
    group_pad: Vec<f32>,
    block_pad: Vec<f32>,
    lanes: Scratch<WIDTH>,
    q: Vec<Lanes<WIDTH>>,
}

/// Movement bounds (mm) of each row of `rates` (`dof` per row) for the motion `dq`.
fn movements(rates: &[Real], dq: &[Real], out: &mut Vec<Real>) {
    out.clear();
    out.extend(rates.chunks_exact(dq.len().max(1)).map(|r| r.iter().zip(dq).map(|(r, d)| r * d.abs()).sum::<Real>()));
}

/// Sweeps `qa → qb` (rad) so that no ball moves more than about `spacing` (mm) between
/// samples.
pub fn sweep(
    core: &BatchCore,
    rates: &SweepRates,
    qa: &[Real],
    qb: &[Real],
    spacing: Real,
    s: &mut SweepScratch,
) -> Sweep {
    let dof = core.layout.dof;
    if rates.group.len() != core.layout.groups.len() * dof || rates.block.len() != core.layout.blocks.len() * dof {
        return Sweep::Unknown;
    }
    let dq: Vec<Real> = qa.iter().zip(qb).map(|(a, b)| b - a).collect();
    let (mut gm, mut bm) = (Vec::new(), Vec::new());
    movements(&rates.group, &dq, &mut gm);
    movements(&rates.block, &dq, &mut bm);
    let largest = gm.iter().chain(&bm).copied().fold(0.0, Real::max);
    let n = (largest / spacing).ceil().max(1.0);
    if n.is_nan() || n > MAX_SWEEP_SAMPLES as Real {
        return Sweep::Unknown;
    }
    let n = n as usize;
    // Half the movement between samples; the f32 rounding of the pad is in the tolerance.
    let half = |m: &Real| (0.5 * m / n as Real) as f32;
    s.group_pad.clear();
    s.group_pad.extend(gm.iter().map(half));
    s.block_pad.clear();
    s.block_pad.extend(bm.iter().map(half));
    let batches = (n + 1).div_ceil(WIDTH);
    s.q.resize(dof, [0.0; WIDTH]);
    for b in 0..batches {
        // Lane l takes sample l · batches + b: each batch spans the whole motion.
        for l in 0..WIDTH {
            let i = (l * batches + b).min(n);
            let t = i as Real / n as Real;
            for (j, lanes) in s.q.iter_mut().enumerate() {
                lanes[l] = (qa[j] + t * dq[j]) as f32;
            }
        }
        let pads = Pads { group: &s.group_pad, block: &s.block_pad };
        let (q, lanes) = (&s.q, &mut s.lanes);
        let v = check_widest(&core.layout, &core.scene, q, Some(pads), true, lanes);
        if v.hit.iter().any(|h| *h) {
            return Sweep::Blocked;
        }
        if v.near.iter().any(|h| *h) {
            return Sweep::Unknown;
        }
    }
    Sweep::Free(n + 1)
}
