//! The reference Golden Eagle Optimizer (Mohammadi-Balani et al. 2021), exactly as the authors'
//! `GEO.m` v1.0 runs it (`notes/geo.md`): prey by random permutation of the flock memory, attack
//! vector (eq. 14), cruise vector in the attack's normal hyperplane (eqs. 15-19), step (eq. 20)
//! with one `r1`, `r2` per eagle, move from the current position and clamp (eq. 21), strict
//! memory update, propensities from linspace (eq. 22, with `pc` falling as the code has it).

use rand::RngExt;
use rand::rngs::StdRng;

use crate::math::Real;
use crate::optimize::driver::{Counted, Driver};
use crate::optimize::{Budget, Objective, Optimizer, Outcome, RunControl, StopReason};

/// Attack propensity at the first iteration.
pub const ATTACK_START: Real = 0.5;
/// Attack propensity at the last iteration.
pub const ATTACK_END: Real = 2.0;
/// Cruise propensity at the first iteration.
pub const CRUISE_START: Real = 1.0;
/// Cruise propensity at the last iteration.
pub const CRUISE_END: Real = 0.5;
/// The fixed cruise component `k` is drawn among attack components with `|A_k|` at least this
/// fraction of `max_j |A_j|` (the reference picks any non-zero one; a tiny `A_k` would make
/// `C_k` huge and line the cruise up with axis k).
pub const CRUISE_TOLERANCE: Real = 1e-6;

/// Attack and cruise propensities `(pa, pc)` at iteration `t` (1-based) of `iterations`:
/// `linspace(0.5, 2, T)[t]` and `linspace(1, 0.5, T)[t]`, eq. (22). With `T = 1` MATLAB's
/// `linspace` gives the end values.
pub fn propensities(t: usize, iterations: usize) -> (Real, Real) {
    let s = if iterations > 1 { (t - 1) as Real / (iterations - 1) as Real } else { 1.0 };
    (ATTACK_START + s * (ATTACK_END - ATTACK_START), CRUISE_START + s * (CRUISE_END - CRUISE_START))
}

/// Writes a random cruise direction into `c`: components uniform in `[-1, 1]`, then component k
/// (drawn among the attack's components above [`CRUISE_TOLERANCE`]) set so that `A · C = 0`,
/// eq. (18)-(19). Returns false, with `c` zero, when no free component exists (n = 1 or A = 0).
pub fn cruise_vector(attack: &[Real], rng: &mut StdRng, c: &mut [Real]) -> bool {
    let n = attack.len();
    for v in c.iter_mut() {
        *v = rng.random_range(-1.0..=1.0);
    }
    let largest = attack.iter().fold(0.0, |m: Real, a| m.max(a.abs()));
    let eligible = attack.iter().filter(|a| a.abs() >= CRUISE_TOLERANCE * largest && **a != 0.0).count();
    if n < 2 || eligible == 0 {
        c.fill(0.0);
        return false;
    }
    let pick = rng.random_range(0..eligible);
    let k = (0..n).filter(|&j| attack[j].abs() >= CRUISE_TOLERANCE * largest && attack[j] != 0.0).nth(pick);
    let Some(k) = k else { return false };
    let rest: Real = (0..n).filter(|&j| j != k).map(|j| attack[j] * c[j]).sum();
    c[k] = -rest / attack[k];
    true
}

/// The step of eq. (20) as the code computes it, written into `dx`:
/// `dx = r1 · pa · A + r2 · pc · |A| · C / |C|` (no cruise term when `C = 0`).
pub fn step(attack: &[Real], cruise: &[Real], r1: Real, r2: Real, pa: Real, pc: Real, dx: &mut [Real]) {
    let a_norm = attack.iter().map(|v| v * v).sum::<Real>().sqrt();
    let c_norm = cruise.iter().map(|v| v * v).sum::<Real>().sqrt();
    let cruise_scale = if c_norm > 0.0 { r2 * pc * a_norm / c_norm } else { 0.0 };
    for ((d, a), c) in dx.iter_mut().zip(attack).zip(cruise) {
        *d = r1 * pa * a + cruise_scale * c;
    }
}

/// The objective at `x`, NaN counted as +∞.
pub(crate) fn evaluate(objective: &dyn Objective, x: &[Real]) -> Real {
    let v = objective.value(x);
    if v.is_nan() { Real::INFINITY } else { v }
}

/// The flock: current positions, memories and their fitness, stored row by row.
pub(crate) struct Flock {
    pub dim: usize,
    pub size: usize,
    pub x: Vec<Real>,
    pub mem: Vec<Real>,
    pub f_mem: Vec<Real>,
    attack: Vec<Real>,
    cruise: Vec<Real>,
    dx: Vec<Real>,
}

impl Flock {
    /// `size` eagles uniform in the box (the first on the objective's seed point, when it has
    /// one), memories equal to them, evaluated (`size` evaluations).
    pub fn new(objective: &dyn Objective, size: usize, rng: &mut StdRng) -> Self {
        let (lb, ub, dim) = (objective.lower(), objective.upper(), objective.dim());
        let mut x: Vec<Real> = (0..size * dim).map(|j| uniform(rng, lb[j % dim], ub[j % dim])).collect();
        if let Some(seed) = objective.seed_point().filter(|s| s.len() == dim && size > 0) {
            x[..dim].copy_from_slice(seed);
        }
        let f_mem = (0..size).map(|i| evaluate(objective, &x[i * dim..(i + 1) * dim])).collect();
        Self { dim, size, mem: x.clone(), x, f_mem, attack: vec![0.0; dim], cruise: vec![0.0; dim], dx: vec![0.0; dim] }
    }

    /// Index of the best memory (first among equals).
    pub fn best(&self) -> usize {
        (0..self.size).fold(0, |b, i| if self.f_mem[i] < self.f_mem[b] { i } else { b })
    }

    /// Eagle `i`'s position.
    pub fn position(&self, i: usize) -> &[Real] {
        &self.x[i * self.dim..(i + 1) * self.dim]
    }

    /// Eagle `i`'s memory.
    pub fn memory(&self, i: usize) -> &[Real] {
        &self.mem[i * self.dim..(i + 1) * self.dim]
    }

    /// Moves eagle `i` towards memory `prey` (attack, cruise, step, move, clamp); it stays put
    /// when the attack vector is zero. Draws `dim` + 1 + 2 numbers from `rng` otherwise.
    pub fn hunt(&mut self, i: usize, prey: usize, (pa, pc): (Real, Real), rng: &mut StdRng, objective: &dyn Objective) {
        let (lb, ub) = (objective.lower(), objective.upper());
        let d = self.dim;
        for j in 0..d {
            self.attack[j] = self.mem[prey * d + j] - self.x[i * d + j];
        }
        if self.attack.iter().all(|a| *a == 0.0) {
            return;
        }
        cruise_vector(&self.attack, rng, &mut self.cruise);
        let (r1, r2): (Real, Real) = (rng.random(), rng.random());
        step(&self.attack, &self.cruise, r1, r2, pa, pc, &mut self.dx);
        for j in 0..d {
            self.x[i * d + j] = (self.x[i * d + j] + self.dx[j]).clamp(lb[j], ub[j]);
        }
    }

    /// Places eagle `i` at `p` (already inside the box).
    pub fn place(&mut self, i: usize, p: &[Real]) {
        self.x[i * self.dim..(i + 1) * self.dim].copy_from_slice(p);
    }

    /// The strict memory rule: memory takes eagle `i`'s position only if `f < f_mem[i]`.
    pub fn remember(&mut self, i: usize, f: Real) -> bool {
        if f < self.f_mem[i] {
            let d = self.dim;
            let (mem, x) = (&mut self.mem, &self.x);
            mem[i * d..(i + 1) * d].copy_from_slice(&x[i * d..(i + 1) * d]);
            self.f_mem[i] = f;
            true
        } else {
            false
        }
    }
}

/// A uniform draw in `[low, high]`.
pub(crate) fn uniform(rng: &mut StdRng, low: Real, high: Real) -> Real {
    low + (high - low) * rng.random::<Real>()
}

/// A random permutation of `0..n` (Fisher–Yates), written into `perm`.
pub(crate) fn permutation(rng: &mut StdRng, perm: &mut Vec<usize>, n: usize) {
    perm.clear();
    perm.extend(0..n);
    for i in (1..n).rev() {
        let j = rng.random_range(0..=i);
        perm.swap(i, j);
    }
}

/// The run's outcome from the flock's best memory; every memory is a candidate, best first.
pub(crate) fn flock_outcome(run: Driver<'_, '_>, flock: &Flock, stop: StopReason) -> Outcome {
    let b = flock.best();
    let mut order: Vec<usize> = (0..flock.size).collect();
    order.sort_by(|&i, &j| flock.f_mem[i].total_cmp(&flock.f_mem[j]).then(i.cmp(&j)));
    order.retain(|&i| i != b);
    order.insert(0, b);
    let candidates = order.iter().map(|&i| flock.memory(i).to_vec()).collect();
    run.outcome(flock.memory(b).to_vec(), flock.f_mem[b], candidates, stop)
}

/// The reference GEO. A run costs N·(T+1) evaluations.
#[derive(Debug, Clone, Copy, Default)]
pub struct Geo;

impl Optimizer for Geo {
    fn name(&self) -> &'static str {
        "geo"
    }

    fn run(
        &self,
        objective: &dyn Objective,
        budget: &Budget,
        rng: &mut StdRng,
        control: &mut RunControl<'_>,
    ) -> Outcome {
        let objective = Counted::new(objective);
        let mut run = Driver::new(&objective, budget, control);
        let size = run.population();
        let mut flock = Flock::new(&objective, size, rng);
        let mut perm = Vec::with_capacity(size);
        let stop = run.drive(size as u64, |_, t| {
            let propensity = propensities(t, budget.iterations);
            permutation(rng, &mut perm, size);
            for (i, &prey) in perm.iter().enumerate() {
                flock.hunt(i, prey, propensity, rng, &objective);
            }
            for i in 0..size {
                let f = evaluate(&objective, flock.position(i));
                flock.remember(i, f);
            }
            flock.f_mem[flock.best()]
        });
        flock_outcome(run, &flock, stop)
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    struct Bowl;
    impl Objective for Bowl {
        fn dim(&self) -> usize {
            2
        }
        fn lower(&self) -> &[Real] {
            &[-5.0, -5.0]
        }
        fn upper(&self) -> &[Real] {
            &[5.0, 5.0]
        }
        fn value(&self, x: &[Real]) -> Real {
            x[0] * x[0] + x[1] * x[1]
        }
    }

    #[test]
    fn propensities_follow_linspace_from_the_first_to_the_last_iteration() {
        assert_eq!(propensities(1, 5), (0.5, 1.0));
        assert_eq!(propensities(3, 5), (1.25, 0.75));
        assert_eq!(propensities(5, 5), (2.0, 0.5));
        assert_eq!(propensities(1, 1), (2.0, 0.5));
    }

    #[test]
    fn step_is_r1_pa_attack_plus_r2_pc_norm_a_unit_cruise() {
        // A = (3, 4), |A| = 5; C = (-4, 3), |C| = 5: dx = 0.5·1·A + 0.2·2·5·C/5 = (1.5, 2) + (-1.6, 1.2).
        let mut dx = [0.0; 2];
        step(&[3.0, 4.0], &[-4.0, 3.0], 0.5, 0.2, 1.0, 2.0, &mut dx);
        assert!((dx[0] + 0.1).abs() < 1e-12 && (dx[1] - 3.2).abs() < 1e-12, "{dx:?}");
    }

    #[test]
    fn cruise_is_perpendicular_to_attack() {
        let mut rng = StdRng::seed_from_u64(1);
        let attack = [0.3, -2.0, 1e-9, 4.0, 0.0, -0.7, 1.5, 2.2, -3.1];
        let mut c = [0.0; 9];
        for _ in 0..1000 {
            assert!(cruise_vector(&attack, &mut rng, &mut c));
            let dot: Real = attack.iter().zip(&c).map(|(a, b)| a * b).sum();
            let scale = c.iter().map(|v| v.abs()).fold(0.0, Real::max);
            assert!(dot.abs() < 1e-12 * scale.max(1.0), "A·C = {dot}");
            // The components below the tolerance (1e-9 and 0) are never the fixed one.
            assert!(c[2].abs() <= 1.0 && c[4].abs() <= 1.0);
        }
    }

    #[test]
    fn one_dimension_has_no_cruise_and_steps_along_the_attack() {
        let mut rng = StdRng::seed_from_u64(2);
        let mut c = [7.0];
        assert!(!cruise_vector(&[2.0], &mut rng, &mut c));
        assert_eq!(c, [0.0]);
        let mut dx = [0.0];
        step(&[2.0], &c, 0.5, 0.9, 1.5, 1.0, &mut dx);
        assert_eq!(dx, [1.5]);
    }

    #[test]
    fn memory_takes_a_position_only_when_strictly_better() {
        let mut rng = StdRng::seed_from_u64(3);
        let mut flock = Flock::new(&Bowl, 2, &mut rng);
        let before = flock.memory(0).to_vec();
        let f0 = flock.f_mem[0];
        flock.place(0, &[1.0, 1.0]);
        assert!(!flock.remember(0, f0), "an equal value must not replace the memory");
        assert_eq!(flock.memory(0), &before[..]);
        assert!(flock.remember(0, f0 - 1e-9));
        assert_eq!(flock.memory(0), &[1.0, 1.0]);
        assert_eq!(flock.position(0), &[1.0, 1.0]);
    }
}
