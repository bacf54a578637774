//! IGEO: the reference GEO loop ([`super::geo`]) plus the paper's gradient step (eq. 23) and
//! Cauchy mutation (eqs. 24-25), in this precise reading:
//!
//! - **Gradient step, eq. (23), one eagle at a time.** `θ ← θ − η H ∇J(θ)` on one memory: `J`
//!   is the objective's own gradient ([`Objective::value_and_gradient`]; for the point problem
//!   the analytic gradient of length plus depth penalty), `H` a BFGS inverse-Hessian estimate
//!   (identity scaled to `first_step` at the start) and `η` an Armijo backtracking line search
//!   ([`crate::optimize::local::polish::Bfgs`]). The memory polished is the best memory not polished since it last
//!   changed; it switches when a fresher memory beats it, and moves on once converged. Each
//!   accepted point enters that eagle's memory under the strict memory rule.
//! - **Cauchy mutation, eqs. (24)-(25).** An eagle whose memory has not improved for
//!   `stagnation` iterations rotates instead of hunting: `x_j ← x_j + A_j tan(π (r_j − ½))`,
//!   `A` its attack vector of this iteration and `r_j` uniform per component (a Cauchy variate
//!   of scale `|A_j|` around its position, eq. 24), clamped to the box. Acceptance is the strict
//!   memory rule; its stagnation count restarts.
//! - **Budget.** Every evaluation counts, gradient ones included (one value-and-gradient call =
//!   one evaluation). Each iteration spends exactly N: `gradient_evaluations` on the gradient
//!   step and the rest on hunting eagles (the eagles that sit out rotate round-robin), so a run
//!   costs N·(T+1) like GEO's.

use rand::RngExt;
use rand::rngs::StdRng;

use super::geo::{Flock, evaluate, flock_outcome, permutation, propensities};
use crate::math::{PI, Real};
use crate::optimize::driver::{Counted, Driver};
use crate::optimize::local::polish::Bfgs;
use crate::optimize::{Budget, Objective, Optimizer, Outcome, RunControl};

/// IGEO's switches and parameters; [`Igeo::default`] is what `algorithm: "igeo"` runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Igeo {
    /// Use the gradient step (eq. 23).
    pub gradient: bool,
    /// Use the Cauchy mutation (eqs. 24-25).
    pub cauchy: bool,
    /// Share of each iteration's N evaluations spent on the gradient step (default 0.1).
    pub gradient_share: Real,
    /// Iterations without memory improvement before an eagle rotates, as a share of T
    /// (default 0.05, at least 3 iterations).
    pub stagnation_share: Real,
    /// Length of the first gradient step, as a share of the box diagonal (default 0.01).
    pub first_step_share: Real,
    /// A memory this close to a local optimum the gradient step already reached, as a share of
    /// the box diagonal, is not polished again (default 0.01).
    pub basin_share: Real,
}

impl Default for Igeo {
    fn default() -> Self {
        Self {
            gradient: true,
            cauchy: true,
            gradient_share: 0.5,
            stagnation_share: 0.05,
            first_step_share: 0.01,
            basin_share: 0.01,
        }
    }
}

impl Igeo {
    /// IGEO without the gradient step (ablation).
    pub fn without_gradient() -> Self {
        Self { gradient: false, ..Self::default() }
    }

    /// IGEO without the Cauchy mutation (ablation).
    pub fn without_cauchy() -> Self {
        Self { cauchy: false, ..Self::default() }
    }
}

/// The gradient step's state: which memory it polishes and which memories are already done.
struct Polisher {
    stage: Option<(usize, Bfgs)>,
    polished: Vec<bool>,
    first_step: Real,
    /// Local optima the stage has converged to, and how close a start must be to count as
    /// already explored (same unit as the decision variables).
    optima: Vec<Vec<Real>>,
    basin_radius: Real,
}

impl Polisher {
    /// The best memory not yet polished and not within `basin_radius` of a known local optimum
    /// (those are marked polished on the way), if any.
    fn freshest(&mut self, flock: &Flock) -> Option<usize> {
        loop {
            let i = (0..flock.size)
                .filter(|&i| !self.polished[i])
                .min_by(|&a, &b| flock.f_mem[a].total_cmp(&flock.f_mem[b]))?;
            let m = flock.memory(i);
            let r2 = self.basin_radius * self.basin_radius;
            if !self.optima.iter().any(|o| o.iter().zip(m).map(|(a, b)| (a - b).powi(2)).sum::<Real>() < r2) {
                return Some(i);
            }
            self.polished[i] = true;
        }
    }

    /// Spends one evaluation on the gradient step; false when there was nothing to polish.
    /// With `look`, a fresher memory better than the polished one takes over.
    fn spend(&mut self, objective: &dyn Objective, flock: &mut Flock, look: bool) -> bool {
        let busy = self.stage.as_ref().is_some_and(|(_, b)| !b.converged());
        if busy && !look {
            return self.advance(objective, flock);
        }
        let fresh = self.freshest(flock);
        let switch = match (&self.stage, fresh) {
            (_, None) => false,
            (None, Some(_)) => true,
            (Some((_, b)), Some(i)) => b.converged() || flock.f_mem[i] < b.value(),
        };
        if !busy && !switch {
            return false;
        }
        if switch {
            let Some(i) = fresh else { return false };
            if let Some((_, b)) = &self.stage
                && b.converged()
            {
                self.optima.push(b.point().to_vec());
            }
            self.polished[i] = true;
            self.stage = Some((i, Bfgs::new(flock.memory(i), self.first_step)));
        }
        self.advance(objective, flock)
    }

    /// One evaluation of the current stage; an improvement enters its eagle's memory.
    fn advance(&mut self, objective: &dyn Objective, flock: &mut Flock) -> bool {
        let Some((source, stage)) = self.stage.as_mut() else { return false };
        if stage.step(objective) {
            let f = stage.value();
            let i = *source;
            if f < flock.f_mem[i] {
                flock.place(i, stage.point());
                flock.remember(i, f);
            }
        }
        true
    }
}

impl Optimizer for Igeo {
    fn name(&self) -> &'static str {
        "igeo"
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
        let iterations = budget.iterations;
        let mut flock = Flock::new(&objective, size, rng);
        let (lb, ub) = (objective.lower(), objective.upper());
        let diagonal = lb.iter().zip(ub).map(|(l, u)| (u - l).powi(2)).sum::<Real>().sqrt();
        let gradient_slots =
            if self.gradient { ((self.gradient_share * size as Real).round() as usize).clamp(1, size) } else { 0 };
        let stagnation = ((self.stagnation_share * iterations as Real).round() as usize).max(3);
        let mut polisher = Polisher {
            stage: None,
            polished: vec![false; size],
            first_step: self.first_step_share * diagonal,
            optima: Vec::new(),
            basin_radius: self.basin_share * diagonal,
        };
        let mut idle = vec![0usize; size];
        let mut perm = Vec::with_capacity(size);
        let mut hunting = vec![true; size];
        let stop = run.drive(size as u64, |_, t| {
            let propensity = propensities(t, iterations);
            permutation(rng, &mut perm, size);
            // The gradient step first, on the slots it can use; unused slots go back to hunting.
            let mut used = 0;
            while used < gradient_slots && polisher.spend(&objective, &mut flock, used == 0) {
                used += 1;
            }
            hunting.fill(true);
            for j in 0..used {
                hunting[(t * gradient_slots + j) % size] = false;
            }
            for i in 0..size {
                if !hunting[i] {
                    continue;
                }
                if self.cauchy && idle[i] >= stagnation {
                    rotate(&mut flock, i, perm[i], rng, lb, ub);
                    idle[i] = 0;
                } else {
                    flock.hunt(i, perm[i], propensity, rng, &objective);
                }
            }
            for i in 0..size {
                if hunting[i] {
                    let f = evaluate(&objective, flock.position(i));
                    if flock.remember(i, f) {
                        idle[i] = 0;
                        polisher.polished[i] = false;
                    } else {
                        idle[i] += 1;
                    }
                }
            }
            flock.f_mem[flock.best()]
        });
        flock_outcome(run, &flock, stop)
    }
}

/// The Cauchy rotation of eq. (25): `x_j ← x_j + A_j tan(π (r_j − ½))`, clamped to the box.
fn rotate(flock: &mut Flock, i: usize, prey: usize, rng: &mut StdRng, lb: &[Real], ub: &[Real]) {
    let d = flock.dim;
    let x: Vec<Real> = (0..d)
        .map(|j| {
            let attack = flock.memory(prey)[j] - flock.position(i)[j];
            let r: Real = rng.random();
            (flock.position(i)[j] + attack * cauchy_quantile(r)).clamp(lb[j], ub[j])
        })
        .collect();
    flock.place(i, &x);
}

/// The standard Cauchy quantile `tan(π (p − ½))`, eq. (24) with `x0 = 0`, `γ = 1`.
pub fn cauchy_quantile(p: Real) -> Real {
    (PI * (p - 0.5)).tan()
}
