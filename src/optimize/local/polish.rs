//! A local gradient stage: BFGS (inverse-Hessian) steps with a backtracking Armijo line search
//! inside a box, one objective evaluation (value and analytic gradient) per call, so a caller
//! can spend evaluations on it in slices. IGEO's gradient step (eq. 23) and the path refiner
//! use it.

use super::Objective;
use crate::math::Real;

/// Sufficient-decrease constant of the Armijo rule.
const ARMIJO: Real = 1e-4;
/// The line search gives up below this step fraction.
const MIN_STEP: Real = 1e-10;
/// Relative decrease under which an accepted step counts as no progress.
const FLAT: Real = 1e-14;
/// After this many accepted steps without progress the stage has converged.
const FLAT_STEPS: usize = 3;

/// BFGS state on one point: `θ ← θ − η H ∇J(θ)`, with `H` the inverse-Hessian estimate and `η`
/// from the line search.
#[derive(Debug, Clone)]
pub struct Bfgs {
    dim: usize,
    x: Vec<Real>,
    f: Real,
    g: Vec<Real>,
    /// The inverse-Hessian estimate by columns: `h[j · dim + i] = H_ij`.
    h: Vec<Real>,
    started: bool,
    scaled: bool,
    direction: Vec<Real>,
    slope: Real,
    alpha: Real,
    trial: Vec<Real>,
    trial_g: Vec<Real>,
    s: Vec<Real>,
    y: Vec<Real>,
    hy: Vec<Real>,
    first_step: Real,
    flat: usize,
    done: bool,
}

impl Bfgs {
    /// A stage starting at `x0`; `first_step` (same unit as `x`) bounds the length of the very
    /// first step, before any curvature is known.
    pub fn new(x0: &[Real], first_step: Real) -> Self {
        let dim = x0.len();
        Self {
            dim,
            x: x0.to_vec(),
            f: Real::INFINITY,
            g: vec![0.0; dim],
            h: identity(dim),
            started: false,
            scaled: false,
            direction: vec![0.0; dim],
            slope: 0.0,
            alpha: 1.0,
            trial: vec![0.0; dim],
            trial_g: vec![0.0; dim],
            s: vec![0.0; dim],
            y: vec![0.0; dim],
            hy: vec![0.0; dim],
            first_step,
            flat: 0,
            done: dim == 0,
        }
    }

    /// The current point.
    pub fn point(&self) -> &[Real] {
        &self.x
    }

    /// The objective at the current point (+∞ before the first evaluation).
    pub fn value(&self) -> Real {
        self.f
    }

    /// True once the stage cannot make progress.
    pub fn converged(&self) -> bool {
        self.done
    }

    /// One evaluation: the first call evaluates the start; later calls try one line-search
    /// point and accept it or shrink the step. Returns true when the current point improved.
    pub fn step(&mut self, objective: &dyn Objective) -> bool {
        if self.done {
            return false;
        }
        let (lb, ub) = (objective.lower(), objective.upper());
        if !self.started {
            self.f = objective.value_and_gradient(&self.x, &mut self.g);
            self.started = true;
            if !self.f.is_finite() {
                self.done = true;
            }
            self.new_direction();
            return false;
        }
        for j in 0..self.dim {
            self.trial[j] = (self.x[j] + self.alpha * self.direction[j]).clamp(lb[j], ub[j]);
        }
        let ft = objective.value_and_gradient(&self.trial, &mut self.trial_g);
        if ft.is_finite() && ft <= self.f + ARMIJO * self.alpha * self.slope {
            self.accept(ft);
            true
        } else {
            // Minimiser of the quadratic through f, slope and ft, kept within [0.1, 0.5] α.
            let a = self.alpha;
            let curvature = ft - self.f - a * self.slope;
            let guess =
                if ft.is_finite() && curvature > 0.0 { -self.slope * a * a / (2.0 * curvature) } else { 0.1 * a };
            self.alpha = guess.clamp(0.1 * a, 0.5 * a);
            if self.alpha < MIN_STEP {
                self.done = true;
            }
            false
        }
    }

    fn accept(&mut self, ft: Real) {
        let d = self.dim;
        for j in 0..d {
            self.s[j] = self.trial[j] - self.x[j];
            self.y[j] = self.trial_g[j] - self.g[j];
        }
        let sy: Real = self.s.iter().zip(&self.y).map(|(a, b)| a * b).sum();
        let yy: Real = self.y.iter().map(|v| v * v).sum();
        let ss: Real = self.s.iter().map(|v| v * v).sum();
        let progress = self.f - ft;
        self.flat = if progress <= FLAT * self.f.abs().max(1.0) { self.flat + 1 } else { 0 };
        if sy > 1e-12 * (ss * yy).sqrt() && sy > 0.0 {
            if !self.scaled {
                let scale = sy / yy;
                set_scaled_identity(&mut self.h, d, scale);
                self.scaled = true;
            }
            self.update_inverse_hessian(sy);
        }
        self.x.copy_from_slice(&self.trial);
        self.g.copy_from_slice(&self.trial_g);
        self.f = ft;
        if self.flat >= FLAT_STEPS || ss == 0.0 {
            self.done = true;
        }
        self.new_direction();
    }

    /// `H ← (I − ρ s yᵀ) H (I − ρ y sᵀ) + ρ s sᵀ`, `ρ = 1 / (yᵀ s)`.
    fn update_inverse_hessian(&mut self, sy: Real) {
        let d = self.dim;
        let rho = 1.0 / sy;
        let (s, y, h, hy) = (&self.s, &self.y, &mut self.h, &mut self.hy);
        matrix_times(h, d, y, hy);
        let yhy: Real = y.iter().zip(hy.iter()).map(|(a, b)| a * b).sum();
        let c = rho * rho * yhy + rho;
        for (j, column) in h.chunks_exact_mut(d).enumerate() {
            let (sj, hyj) = (s[j], hy[j]);
            for ((h, &si), &hyi) in column.iter_mut().zip(s.iter()).zip(hy.iter()) {
                *h += c * si * sj - rho * (hyi * sj + si * hyj);
            }
        }
    }

    /// `direction = −H g`; falls back to steepest descent (and resets `H`) when that is not a
    /// descent direction. The first direction is scaled to `first_step`.
    fn new_direction(&mut self) {
        let d = self.dim;
        matrix_times(&self.h, d, &self.g, &mut self.direction);
        for v in &mut self.direction {
            *v = -*v;
        }
        self.slope = self.direction.iter().zip(&self.g).map(|(a, b)| a * b).sum();
        let g_norm = self.g.iter().map(|v| v * v).sum::<Real>().sqrt();
        if g_norm == 0.0 || !g_norm.is_finite() {
            self.done = true;
            return;
        }
        if !self.scaled || self.slope >= 0.0 {
            let scale = self.first_step / g_norm;
            set_scaled_identity(&mut self.h, d, 1.0);
            self.scaled = false;
            for i in 0..d {
                self.direction[i] = -scale * self.g[i];
            }
            self.slope = -scale * g_norm * g_norm;
        }
        self.alpha = 1.0;
    }
}

/// The `d × d` matrix held by columns in `columns`, times `v`, into `out`. Each entry's sum
/// runs in column order from −0, as `Iterator::sum` over the row would, bit for bit; going
/// column by column only makes the sums independent, so that they vectorise.
fn matrix_times(columns: &[Real], d: usize, v: &[Real], out: &mut [Real]) {
    let out = &mut out[..d];
    out.fill(-0.0);
    if d == 0 {
        return;
    }
    for (column, &vj) in columns.chunks_exact(d).zip(v) {
        for (o, &m) in out.iter_mut().zip(column) {
            *o += m * vj;
        }
    }
}

/// Sets the `d × d` matrix `h` to `scale` times the identity, in place.
fn set_scaled_identity(h: &mut Vec<Real>, d: usize, scale: Real) {
    h.clear();
    h.resize(d * d, 0.0);
    for i in 0..d {
        h[i * d + i] = scale;
    }
}

/// The `d × d` identity.
fn identity(d: usize) -> Vec<Real> {
    let mut h = Vec::new();
    set_scaled_identity(&mut h, d, 1.0);
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Quadratic;
    impl Objective for Quadratic {
        fn dim(&self) -> usize {
            2
        }
        fn lower(&self) -> &[Real] {
            &[-10.0, -10.0]
        }
        fn upper(&self) -> &[Real] {
            &[10.0, 10.0]
        }
        fn value(&self, x: &[Real]) -> Real {
            (x[0] - 1.0).powi(2) + 100.0 * (x[1] + 2.0).powi(2)
        }
        fn value_and_gradient(&self, x: &[Real], g: &mut [Real]) -> Real {
            g[0] = 2.0 * (x[0] - 1.0);
            g[1] = 200.0 * (x[1] + 2.0);
            self.value(x)
        }
    }

    #[test]
    fn finds_the_minimum_of_an_ill_conditioned_quadratic() {
        let mut b = Bfgs::new(&[5.0, 5.0], 1.0);
        for _ in 0..60 {
            b.step(&Quadratic);
        }
        assert!((b.point()[0] - 1.0).abs() < 1e-6 && (b.point()[1] + 2.0).abs() < 1e-6, "{:?}", b.point());
    }

    #[test]
    fn matrix_times_gives_each_rows_own_sum_bit_for_bit() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as Real / (1u64 << 53) as Real * 2.0 - 1.0
        };
        for d in [1, 3, 7, 8, 9, 17, 144] {
            // Row-major `m`, handed over by columns.
            let m: Vec<Real> = (0..d * d).map(|_| next() * 1e3).collect();
            let columns: Vec<Real> = (0..d * d).map(|k| m[(k % d) * d + k / d]).collect();
            let v: Vec<Real> = (0..d).map(|_| if d == 3 { 0.0 } else { next() }).collect();
            let mut out = vec![0.0; d];
            matrix_times(&columns, d, &v, &mut out);
            for i in 0..d {
                let row: Real = m[i * d..(i + 1) * d].iter().zip(&v).map(|(a, b)| a * b).sum();
                assert_eq!(out[i].to_bits(), row.to_bits(), "d {d} row {i}");
            }
        }
        let mut none = [];
        matrix_times(&[], 0, &[], &mut none);
    }
}
