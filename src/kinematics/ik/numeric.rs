//! Numerical IK for any D-H arm: damped least squares (Levenberg-Marquardt) on position and
//! orientation, with seeded random restarts (the method of TRAC-IK's KDL half).
//!
//! Each step solves `Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e` (6×6 whatever the joint count), with `e` the
//! position error scaled by the arm's length and the rotation vector of `R_target R_currentᵀ`,
//! and `λ = ½|e|² + μ` (Sugihara's damping plus an adaptive term `μ` raised on a rejected step).
//! The first attempt starts from the seed (mid-range without one); restarts start from
//! configurations drawn by an [`StdRng`] seeded with [`NumericOptions::rng_seed`], so a call is
//! deterministic unless the time budget cuts it short.

use std::time::{Duration, Instant};

use nalgebra::{Matrix6, Vector6};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde_json::json;

use super::joint_wrap::{fit_to_limits, mid_range};
use super::pose_error::pose_error;
use crate::kinematics::ik::types::{IkSolution, Unreachable, UnreachableCode};
use crate::kinematics::robot::arm::{ArmSpec, JointLimit, MAX_JOINTS};
use crate::kinematics::robot::chain::KinematicChain;
use crate::kinematics::robot::fk::DhChain;
use crate::kinematics::robot::frame::Frame;
use crate::kinematics::robot::jacobian::{JacobianColumn, columns_into};
use crate::math::{Iso3, PI, Real};

/// Budget and tolerances of one numerical solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumericOptions {
    /// Position tolerance (mm); default 1e-6.
    pub position_tolerance: Real,
    /// Rotation tolerance (rad); default 1e-9.
    pub rotation_tolerance: Real,
    /// Iterations per attempt; default 100.
    pub max_iterations: usize,
    /// Attempts (the seeded start plus restarts); default 500.
    pub max_attempts: usize,
    /// Wall-clock budget; default 5 ms (TRAC-IK's).
    pub timeout: Duration,
    /// Seed of the restart generator.
    pub rng_seed: u64,
}

impl Default for NumericOptions {
    fn default() -> Self {
        Self {
            position_tolerance: 1e-6,
            rotation_tolerance: 1e-9,
            max_iterations: 100,
            max_attempts: 500,
            timeout: Duration::from_millis(5),
            rng_seed: 0,
        }
    }
}

/// What the numerical solver found.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericOutcome {
    /// The solution, within the joint limits and shifted by `2π` towards the seed.
    pub solution: Option<IkSolution>,
    /// Attempts made (1 = the seeded start converged).
    pub attempts: usize,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Position error of the best configuration (mm).
    pub position_error: Real,
    /// Rotation error of the best configuration (rad).
    pub rotation_error: Real,
    /// Why there is no solution, when `solution` is `None`.
    pub unreachable: Option<Unreachable>,
}

/// A prepared numerical solver for one arm.
#[derive(Debug, Clone)]
pub struct NumericIk {
    chain: IkChain,
    limits: Vec<JointLimit>,
    tool_inverse: Frame,
    /// Position errors are divided by this (mm) so that they weigh like rotations (rad).
    length_scale: Real,
    /// Link-sum bound on the flange's distance from the base (mm).
    flange_reach: Real,
}

/// The chain the solver differentiates: the fast D-H product, or the general chain.
#[derive(Debug, Clone)]
enum IkChain {
    Dh(DhChain),
    General(KinematicChain),
}

impl IkChain {
    fn dof(&self) -> usize {
        match self {
            Self::Dh(c) => c.dof(),
            Self::General(c) => c.dof(),
        }
    }

    #[inline]
    fn frames_into(&self, q: &[Real], out: &mut [Frame]) -> Frame {
        match self {
            Self::Dh(c) => c.frames_into(q, out),
            Self::General(c) => c.frames_into(q, out),
        }
    }

    #[inline]
    fn columns(&self, frames: &[Frame], p: &crate::math::Vec3, out: &mut [JacobianColumn]) {
        match self {
            Self::Dh(c) => columns_into(c.convention(), frames, p, out),
            Self::General(c) => {
                for ((col, f), j) in out.iter_mut().zip(&frames[1..]).zip(&c.joints) {
                    let a = f.rotation * j.axis;
                    let v = a.cross(&(p - f.origin));
                    *col = [v.x, v.y, v.z, a.x, a.y, a.z];
                }
            }
        }
    }
}

/// State of one attempt.
struct Attempt {
    q: [Real; MAX_JOINTS],
    error: Vector6<Real>,
    cost: Real,
    frames: [Frame; MAX_JOINTS + 1],
}

impl NumericIk {
    /// The solver for `arm` (any D-H table, 1-12 joints; validate the arm first).
    pub fn new(arm: &ArmSpec) -> Self {
        let flange_reach: Real = arm.dh.iter().map(|r| r.a.abs() + r.d.abs()).sum();
        Self {
            chain: IkChain::Dh(DhChain::new(arm)),
            limits: arm.joint_limits.clone(),
            tool_inverse: Frame::from_isometry(&arm.tool_isometry()).inverse(),
            length_scale: flange_reach.max(1.0),
            flange_reach,
        }
    }

    /// The solver for a general chain (1-12 joints) with its joint limits; the tool is the flange.
    pub fn for_chain(chain: &KinematicChain, limits: &[JointLimit]) -> Self {
        let flange_reach: Real =
            chain.joints.iter().map(|j| j.origin.origin.norm()).sum::<Real>() + chain.tip.origin.norm();
        Self {
            chain: IkChain::General(chain.clone()),
            limits: limits.to_vec(),
            tool_inverse: Frame::identity(),
            length_scale: flange_reach.max(1.0),
            flange_reach,
        }
    }

    /// A solution for a tool pose (mm); `seed` (rad) is the first start and the `2π` reference.
    pub fn solve(&self, tool_target: &Iso3, seed: Option<&[Real]>, options: &NumericOptions) -> NumericOutcome {
        let flange = Frame::from_isometry(tool_target).then(&self.tool_inverse);
        self.solve_flange(&flange, seed, options)
    }

    /// A solution for a flange pose (mm), as [`NumericIk::solve`].
    pub fn solve_flange(&self, target: &Frame, seed: Option<&[Real]>, options: &NumericOptions) -> NumericOutcome {
        let started = Instant::now();
        let n = self.chain.dof();
        let reference = seed.filter(|s| s.len() == n).map_or_else(|| mid_range(&self.limits), <[Real]>::to_vec);
        let distance = target.origin.norm();
        if distance > self.flange_reach + 1e-9 {
            return self.failure(out_of_reach(distance, self.flange_reach), 0, 0, (Real::INFINITY, Real::INFINITY));
        }
        let mut rng = StdRng::seed_from_u64(options.rng_seed);
        let mut start = [0.0; MAX_JOINTS];
        for (s, (&r, l)) in start.iter_mut().zip(reference.iter().zip(&self.limits)) {
            *s = r.clamp(l.min, l.max);
        }
        let (mut iterations, mut best) = (0, (Real::INFINITY, Real::INFINITY, start));
        for attempt in 1..=options.max_attempts.max(1) {
            if attempt > 1 {
                self.random_start(&mut rng, &mut start);
            }
            let (q, used, errors) = self.descend(&start, target, options, started);
            iterations += used;
            if errors.0 <= options.position_tolerance && errors.1 <= options.rotation_tolerance {
                let mut joints = q[..n].to_vec();
                fit_to_limits(&mut joints, &self.limits, &reference);
                return NumericOutcome {
                    solution: Some(IkSolution { joints, branch: None }),
                    attempts: attempt,
                    iterations,
                    position_error: errors.0,
                    rotation_error: errors.1,
                    unreachable: None,
                };
            }
            if errors.0 + errors.1 * self.length_scale < best.0 + best.1 * self.length_scale {
                best = (errors.0, errors.1, q);
            }
            if started.elapsed() >= options.timeout {
                return self.no_convergence(attempt, iterations, (best.0, best.1), started.elapsed());
            }
        }
        self.no_convergence(options.max_attempts.max(1), iterations, (best.0, best.1), started.elapsed())
    }

    /// One damped-least-squares descent from `start`; returns the last configuration, the
    /// iterations used and its (position mm, rotation rad) error.
    fn descend(
        &self,
        start: &[Real; MAX_JOINTS],
        target: &Frame,
        options: &NumericOptions,
        started: Instant,
    ) -> ([Real; MAX_JOINTS], usize, (Real, Real)) {
        let n = self.chain.dof();
        let mut cur = self.evaluate(start, target);
        let mut mu = 1e-4;
        let mut cols = [[0.0; 6]; MAX_JOINTS];
        for it in 0..options.max_iterations {
            let errors = self.errors(&cur.error);
            if errors.0 <= options.position_tolerance && errors.1 <= options.rotation_tolerance {
                return (cur.q, it, errors);
            }
            if mu > 1e6 || (it % 16 == 15 && started.elapsed() >= options.timeout) {
                return (cur.q, it, errors);
            }
            let flange = &cur.frames[n];
            self.chain.columns(&cur.frames[..=n], &flange.origin, &mut cols[..n]);
            let mut next = cur.q;
            if !self.step(&cols[..n], &cur.error, cur.cost + mu, &mut next[..n]) {
                mu *= 10.0;
                continue;
            }
            let candidate = self.evaluate(&next, target);
            if candidate.cost < cur.cost {
                cur = candidate;
                mu = (mu * 0.5).max(1e-9);
            } else {
                mu *= 10.0;
            }
        }
        let errors = self.errors(&cur.error);
        (cur.q, options.max_iterations, errors)
    }

    /// `q += Jᵀ (J Jᵀ + λ I)⁻¹ e`, clamped to the limits; `false` if the system is not solvable.
    fn step(&self, cols: &[JacobianColumn], error: &Vector6<Real>, lambda: Real, q: &mut [Real]) -> bool {
        let s = 1.0 / self.length_scale;
        let scaled = |c: &JacobianColumn| Vector6::new(c[0] * s, c[1] * s, c[2] * s, c[3], c[4], c[5]);
        let mut a = Matrix6::identity() * lambda;
        for c in cols {
            let j = scaled(c);
            a += j * j.transpose();
        }
        let Some(chol) = a.cholesky() else { return false };
        let y = chol.solve(error);
        for ((qi, c), l) in q.iter_mut().zip(cols).zip(&self.limits) {
            *qi = (*qi + scaled(c).dot(&y)).clamp(l.min, l.max);
        }
        true
    }

    /// FK at `q` and the scaled error against `target`.
    fn evaluate(&self, q: &[Real; MAX_JOINTS], target: &Frame) -> Attempt {
        let n = self.chain.dof();
        let mut frames = [Frame::identity(); MAX_JOINTS + 1];
        let flange = self.chain.frames_into(&q[..n], &mut frames);
        let (dp, dr) = pose_error(&flange, target);
        let dp = dp / self.length_scale;
        let error = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
        Attempt { q: *q, cost: 0.5 * error.norm_squared(), error, frames }
    }

    /// (position mm, rotation rad) from a scaled error.
    fn errors(&self, e: &Vector6<Real>) -> (Real, Real) {
        let p = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt() * self.length_scale;
        let r = (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt();
        (p, r)
    }

    /// A random start: uniform in each joint's range, cut to `[−π, π]` where the range allows.
    fn random_start(&self, rng: &mut StdRng, q: &mut [Real; MAX_JOINTS]) {
        for (qi, l) in q.iter_mut().zip(&self.limits) {
            let (lo, hi) = (l.min.max(-PI), l.max.min(PI));
            let (lo, hi) = if lo < hi { (lo, hi) } else { (l.min, l.max) };
            *qi = rng.random_range(lo..hi);
        }
    }

    fn no_convergence(
        &self,
        attempts: usize,
        iterations: usize,
        best: (Real, Real),
        elapsed: Duration,
    ) -> NumericOutcome {
        let why = Unreachable::new(
            UnreachableCode::NoConvergence,
            format!(
                "no configuration within tolerance after {attempts} attempts, {iterations} iterations and {:.3} ms; \
                 best error {:.6} mm, {:.3e} rad",
                elapsed.as_secs_f64() * 1e3,
                best.0,
                best.1
            ),
            json!({ "attempts": attempts, "iterations": iterations, "elapsed_ms": elapsed.as_secs_f64() * 1e3,
                    "position_error_mm": best.0, "rotation_error_rad": best.1 }),
        );
        self.failure(why, attempts, iterations, best)
    }

    fn failure(&self, why: Unreachable, attempts: usize, iterations: usize, best: (Real, Real)) -> NumericOutcome {
        NumericOutcome {
            solution: None,
            attempts,
            iterations,
            position_error: best.0,
            rotation_error: best.1,
            unreachable: Some(why),
        }
    }
}

fn out_of_reach(distance: Real, reach: Real) -> Unreachable {
    Unreachable::new(
        UnreachableCode::OutOfReach,
        format!("the flange target is {distance:.3} mm from the base, beyond the sum of link lengths {reach:.3} mm"),
        json!({ "distance_mm": distance, "reach_mm": reach }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::ik::pose_error::pose_distance;
    use crate::kinematics::robot::fk::flange_frame;

    #[test]
    fn converges_to_a_reachable_pose_from_mid_range() {
        let arm = ArmSpec::paper();
        let target = flange_frame(&arm, &[0.4, -0.9, 1.1, 0.5, 0.8, -1.3]);
        let out = NumericIk::new(&arm).solve_flange(&target, None, &NumericOptions::default());
        let q = out.solution.expect("converges").joints;
        let (dp, dr) = pose_distance(&flange_frame(&arm, &q), &target);
        assert!(dp < 1e-6 && dr < 1e-9, "{dp} {dr}");
    }

    #[test]
    fn a_seed_at_the_answer_returns_it() {
        let arm = ArmSpec::paper();
        let q = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];
        let target = flange_frame(&arm, &q);
        let out = NumericIk::new(&arm).solve_flange(&target, Some(&q), &NumericOptions::default());
        assert_eq!(out.attempts, 1);
        let got = out.solution.expect("converges").joints;
        assert!(got.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
    }

    #[test]
    fn a_far_target_fails_fast_with_numbers() {
        let arm = ArmSpec::paper();
        let mut target = flange_frame(&arm, &[0.0; 6]);
        target.origin.x = 2000.0;
        let why = NumericIk::new(&arm).solve_flange(&target, None, &NumericOptions::default()).unreachable;
        assert_eq!(why.map(|w| w.code), Some(UnreachableCode::OutOfReach));
    }

    #[test]
    fn an_unreachable_orientation_reports_no_convergence_within_budget() {
        let mut arm = ArmSpec::paper();
        arm.dh.truncate(3);
        arm.joint_limits.truncate(3);
        let target = flange_frame(&ArmSpec::paper(), &[0.4, -0.9, 1.1, 0.5, 0.8, -1.3]);
        let options = NumericOptions { max_attempts: 5, timeout: Duration::from_secs(10), ..NumericOptions::default() };
        let out = NumericIk::new(&arm).solve_flange(&target, None, &options);
        assert_eq!(out.attempts, 5);
        assert_eq!(out.unreachable.map(|w| w.code), Some(UnreachableCode::NoConvergence));
    }
}
