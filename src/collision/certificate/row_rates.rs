//! The motion bound's rates laid out per row of a model's clearances, for loops over many rows
//! at once (the polyline certificate's slack).

use super::MotionBound;
use crate::collision::model::CollisionModel;
use crate::math::Real;

/// Per joint, the movement rate (mm/rad) of every row of a model's [`crate::collision::model::Clearances`] (its capsules,
/// then its self pairs with the relative rates), joint-major, with each joint's largest rate:
/// the bound's rates laid out for loops over many rows at once.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RowRates {
    rows: usize,
    by_joint: Vec<Real>,
    peak: Vec<Real>,
}

impl RowRates {
    /// The rates of `model`'s rows under `bound` (one made for `model`).
    pub fn new(model: &CollisionModel, bound: &MotionBound) -> Self {
        let n = model.dof();
        let capsules = model.capsules();
        let levels = model.pair_levels();
        let rows = capsules.len() + levels.len();
        let mut by_joint = vec![0.0; n * rows];
        for (b, c) in capsules.iter().enumerate() {
            for (j, r) in bound.segment_rates(c.segment).iter().enumerate().take(n) {
                by_joint[j * rows + b] = *r;
            }
        }
        for (p, &(level, later)) in levels.iter().enumerate() {
            for (j, r) in bound.segment_rates(later).iter().enumerate().take(n) {
                if bound.moves_after(j, level) {
                    by_joint[j * rows + capsules.len() + p] = *r;
                }
            }
        }
        let peak = (0..n).map(|j| by_joint[j * rows..(j + 1) * rows].iter().copied().fold(0.0, Real::max)).collect();
        Self { rows, by_joint, peak }
    }

    /// Number of rows (capsules plus pairs).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The rates of joint `j` (mm/rad), one per row.
    pub fn joint(&self, j: usize) -> &[Real] {
        &self.by_joint[j * self.rows..(j + 1) * self.rows]
    }

    /// Per joint, the largest rate over all rows (mm/rad).
    pub fn peak(&self) -> &[Real] {
        &self.peak
    }

    /// `out[row] = base[row] − Σ_j rate_j[row] · moved_j`: what is left of each row's clearance
    /// (mm) after the movement `moved` (rad per joint, non-negative).
    pub fn slack_into(&self, base: &[Real], moved: &[Real], out: &mut Vec<Real>) {
        out.clear();
        out.extend_from_slice(base);
        for (j, m) in moved.iter().enumerate() {
            if *m != 0.0 {
                for (o, r) in out.iter_mut().zip(self.joint(j)) {
                    *o -= r * m;
                }
            }
        }
    }
}
