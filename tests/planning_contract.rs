//! The contract every optimiser keeps (GEO, IGEO, DE, GA, SA, PSO), checked once over all of
//! them through the run driver: the budget is respected and every evaluation counted, the box
//! is never left, a seed reproduces a run bit for bit, progress is reported after every
//! iteration and is monotone, and cancel, deadline, evaluation cap and the caller's convergence
//! rule stop the run where they should. Checked on objectives with known minima.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use rand::SeedableRng;
use rand::rngs::StdRng;

use eyrie::optimize::{Algorithm, Budget, Objective, Optimizer, Outcome, Progress, RunControl, StopReason, registry};

/// `sum (x_i - c_i)^2` over `[-5, 5]^n`, counting every call (a value-and-gradient call is one)
/// and recording any probe outside the box.
struct Sphere {
    centre: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    calls: AtomicU64,
    out_of_bounds: AtomicBool,
}

impl Sphere {
    fn new(centre: &[f64]) -> Self {
        let n = centre.len();
        Self {
            centre: centre.to_vec(),
            lower: vec![-5.0; n],
            upper: vec![5.0; n],
            calls: AtomicU64::new(0),
            out_of_bounds: AtomicBool::new(false),
        }
    }

    fn calls(&self) -> u64 {
        self.calls.load(Ordering::Relaxed)
    }

    fn probe(&self, x: &[f64]) -> f64 {
        self.calls.fetch_add(1, Ordering::Relaxed);
        if x.iter().zip(&self.lower).zip(&self.upper).any(|((v, lo), hi)| v < lo || v > hi) {
            self.out_of_bounds.store(true, Ordering::Relaxed);
        }
        x.iter().zip(&self.centre).map(|(a, c)| (a - c) * (a - c)).sum()
    }
}

impl Objective for Sphere {
    fn dim(&self) -> usize {
        self.centre.len()
    }
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn value(&self, x: &[f64]) -> f64 {
        self.probe(x)
    }
    fn value_and_gradient(&self, x: &[f64], grad: &mut [f64]) -> f64 {
        for ((g, a), c) in grad.iter_mut().zip(x).zip(&self.centre) {
            *g = 2.0 * (a - c);
        }
        self.probe(x)
    }
}

/// 2-D Rosenbrock `(1-x)^2 + 100 (y-x^2)^2` on `[-2, 2]^2`, minimum 0 at (1, 1).
struct Rosenbrock;

impl Objective for Rosenbrock {
    fn dim(&self) -> usize {
        2
    }
    fn lower(&self) -> &[f64] {
        &[-2.0, -2.0]
    }
    fn upper(&self) -> &[f64] {
        &[2.0, 2.0]
    }
    fn value(&self, x: &[f64]) -> f64 {
        (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
    }
}

fn every_optimizer() -> Vec<(Algorithm, Box<dyn Optimizer>)> {
    Algorithm::ALL.into_iter().map(|a| (a, registry::optimizer(a).expect("every algorithm is registered"))).collect()
}

fn run(opt: &dyn Optimizer, f: &dyn Objective, budget: &Budget, seed: u64) -> Outcome {
    opt.run(f, budget, &mut StdRng::seed_from_u64(seed), &mut RunControl::none())
}

/// A minimum outside the box: the best point sits on the bound.
const CENTRE: [f64; 4] = [7.0, 1.0, -2.0, 0.5];

#[test]
fn the_budget_is_respected_and_every_evaluation_counted() {
    for (alg, opt) in every_optimizer() {
        let f = Sphere::new(&CENTRE);
        let a = run(opt.as_ref(), &f, &Budget::new(20, 30), 11);
        assert_eq!(a.evaluations, 20 * 31, "{alg}: N·(T+1) evaluations");
        assert_eq!(f.calls(), a.evaluations, "{alg}: the objective saw exactly the evaluations counted");
        assert!(!f.out_of_bounds.load(Ordering::Relaxed), "{alg}: evaluated outside the box");
        assert!(a.best.iter().zip(&f.lower).zip(&f.upper).all(|((v, lo), hi)| v >= lo && v <= hi));
        assert_eq!(a.stop, StopReason::Completed, "{alg}");
        assert_eq!(a.curve.len(), 30, "{alg}");
        assert!(a.curve.windows(2).all(|w| w[1] <= w[0]), "{alg}: the curve is the best so far");
        assert_eq!(a.curve.last().copied(), Some(a.best_value), "{alg}");
        assert_eq!(a.candidates.first(), Some(&a.best), "{alg}: the best is the first candidate");
        assert_eq!(a.best_value, f.value(&a.best), "{alg}: the best value is the objective at the best");
    }
}

#[test]
fn an_evaluation_cap_is_never_exceeded() {
    for (alg, opt) in every_optimizer() {
        let f = Sphere::new(&CENTRE);
        let capped = Budget { max_evaluations: Some(123), ..Budget::new(20, 30) };
        let d = run(opt.as_ref(), &f, &capped, 5);
        // The GEO family runs whole iterations (20 + 5 · 20 fit); the baselines stop mid-iteration.
        let expected = if matches!(alg, Algorithm::Igeo | Algorithm::Geo) { 120 } else { 123 };
        assert_eq!(d.evaluations, expected, "{alg}: stops at the cap");
        assert_eq!(f.calls(), d.evaluations, "{alg}: counted exactly");
        assert_eq!(d.stop, StopReason::EvaluationBudget, "{alg}");
        assert!(d.best_value.is_finite(), "{alg}");
    }
}

#[test]
fn a_seed_reproduces_a_run_bit_for_bit() {
    for (alg, opt) in every_optimizer() {
        let f = Sphere::new(&CENTRE);
        let budget = Budget::new(20, 30);
        let (a, b) = (run(opt.as_ref(), &f, &budget, 11), run(opt.as_ref(), &f, &budget, 11));
        let bits = |o: &Outcome| o.best.iter().chain(&o.curve).map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b), "{alg}: deterministic per seed");
        assert_eq!(a, b, "{alg}");
        // IGEO may land on the sphere's corner minimum from any seed; Rosenbrock tells seeds apart.
        let (r, s) = (run(opt.as_ref(), &Rosenbrock, &budget, 11), run(opt.as_ref(), &Rosenbrock, &budget, 12));
        assert_ne!(r, s, "{alg}: the seed matters");
    }
}

#[test]
fn progress_is_reported_every_iteration_and_a_cancel_stops_before_the_next() {
    for (alg, opt) in every_optimizer() {
        let f = Sphere::new(&CENTRE);
        let flag = AtomicBool::new(false);
        let seen = Mutex::new(Vec::<Progress>::new());
        let mut observer = |p: &Progress| {
            seen.lock().unwrap().push(*p);
            if p.iteration == 3 {
                flag.store(true, Ordering::Relaxed);
            }
        };
        let mut control = RunControl::new(Some(&flag), Some(&mut observer));
        let out = opt.run(&f, &Budget::new(20, 30), &mut StdRng::seed_from_u64(1), &mut control);
        assert_eq!(out.stop, StopReason::Cancelled, "{alg}");
        assert_eq!(out.curve.len(), 3, "{alg}");
        assert_eq!(out.evaluations, 20 * 4, "{alg}");
        let seen = seen.into_inner().unwrap();
        assert_eq!(seen.iter().map(|p| p.iteration).collect::<Vec<_>>(), vec![1, 2, 3], "{alg}");
        for (k, p) in seen.iter().enumerate() {
            assert_eq!(p.iterations, 30, "{alg}");
            assert_eq!(p.evaluations, 20 * (k as u64 + 2), "{alg}: evaluations after iteration {}", k + 1);
            assert_eq!(p.best_fitness, out.curve[k], "{alg}: the report is the curve");
        }
        assert!(seen.windows(2).all(|w| w[1].best_fitness <= w[0].best_fitness), "{alg}: best never worsens");
    }
}

#[test]
fn the_callers_convergence_rule_stops_the_run_as_converged() {
    for (alg, opt) in every_optimizer() {
        let f = Sphere::new(&CENTRE);
        let budget = Budget::new(20, 30);
        let full = run(opt.as_ref(), &f, &budget, 11);
        let mut asked = Vec::new();
        let mut rule = |p: &Progress| {
            asked.push(p.iteration);
            p.iteration == 5
        };
        let mut control = RunControl::new(None, None).with_convergence(&mut rule);
        let early = opt.run(&f, &budget, &mut StdRng::seed_from_u64(11), &mut control);
        assert_eq!(early.stop, StopReason::Converged, "{alg}: a real convergence stop, not a cancel");
        assert_eq!(asked, vec![1, 2, 3, 4, 5], "{alg}: the rule is asked after every iteration");
        assert_eq!(early.evaluations, 20 * 6, "{alg}");
        assert_eq!(early.curve[..], full.curve[..5], "{alg}: the same run, stopped after iteration 5");
    }
}

#[test]
fn a_passed_deadline_stops_before_the_first_iteration() {
    for (alg, opt) in every_optimizer() {
        let f = Sphere::new(&CENTRE);
        let late = Budget { deadline: Some(Instant::now()), ..Budget::new(20, 30) };
        let e = run(opt.as_ref(), &f, &late, 5);
        assert_eq!(e.stop, StopReason::Deadline, "{alg}");
        assert_eq!(e.evaluations, 20, "{alg}: the initial population only");
        assert!(e.curve.is_empty(), "{alg}");
        assert!(e.best_value.is_finite(), "{alg}");
    }
}

/// Best value after 50 × 200 on a shifted 5-D sphere and on Rosenbrock, both with minimum 0.
#[test]
fn every_optimizer_converges_on_a_shifted_sphere_and_rosenbrock() {
    // (algorithm, sphere bound, Rosenbrock bound): the baselines' bounds as they always were.
    let bounds = [
        (Algorithm::Igeo, 1e-8, 1e-6),
        (Algorithm::Geo, 1e-4, 1e-3),
        (Algorithm::De, 1e-8, 1e-6),
        (Algorithm::Ga, 1e-4, 1e-2),
        (Algorithm::Sa, 1e-4, 1e-3),
        (Algorithm::Pso, 1e-8, 1e-6),
    ];
    for (alg, sphere_bound, rosen_bound) in bounds {
        let opt = registry::optimizer(alg).expect("registered");
        let budget = Budget::new(50, 200);
        let sphere = run(opt.as_ref(), &Sphere::new(&[1.0, -2.0, 0.5, 3.0, -4.0]), &budget, 1);
        let rosen = run(opt.as_ref(), &Rosenbrock, &budget, 2);
        eprintln!("{alg}: sphere {:e}, rosenbrock {:e}", sphere.best_value, rosen.best_value);
        assert!(sphere.best_value < sphere_bound, "{alg}: sphere {}", sphere.best_value);
        assert!(rosen.best_value < rosen_bound, "{alg}: rosenbrock {}", rosen.best_value);
    }
}
