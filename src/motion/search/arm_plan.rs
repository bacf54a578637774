//! Arm mode: plan joint-space waypoints so that every link capsule avoids the obstacles.
//!
//! The pipeline, every accepted edge certified by [`crate::collision::certificate::certify_edge`]:
//! 1. Start and goal are checked for collision (link capsule and obstacle named) and for
//!    self-collision.
//! 2. The straight joint motion is tried first; when it is certified free it is the answer.
//! 3. RRT-Connect ([`rrt_connect_lazy`]) finds a joint path free at discrete samples, seeded
//!    from the request's seed, bounded by the deadline, [`MAX_NODES`] and the cancel flag.
//! 4. Shortcutting ([`shorten`]): greedy, random, greedy again, shortcuts taken on the same
//!    discrete check (keeping [`LAZY_SHORTCUT_MARGIN`] more from the obstacles); then only the
//!    edges that survive are certified. When one fails, the
//!    certified pipeline runs from the same seeds: the RRT path certified (or the certified
//!    search, [`certify_or_rerun`]) and shortcuts certified one by one.
//! 5. The chosen optimiser (IGEO by default) polishes the joint-space length: its decision
//!    vector is the shortcut path's interior vertices (subdivided up to `waypoints`), each in a
//!    box of ±[`POLISH_HALF_WIDTH`] rad, with one eagle on the path itself (at most
//!    [`POLISH_POPULATION`] eagles, [`POLISH_ITERATIONS`] iterations); the objective is
//!    [`ArmObjective`] with [`super::arm_objective::LengthMetric::Joint`]. Its result (or the next of its final
//!    memories) is taken only when certified and shorter. The run stops early once its best has
//!    improved by less than [`STALL_IMPROVEMENT`] over [`STALL_ITERATIONS`] iterations. A path
//!    already within [`STALL_IMPROVEMENT`] of the straight joint motion (no path is shorter)
//!    is not polished.
//! 6. With `refine`, a last greedy shortcut (discrete, then certified once; edge by edge when
//!    that fails); the answer's clearance is its certificate's.

use std::sync::atomic::Ordering;
use std::time::Instant;

use rand::SeedableRng;
use rand::rngs::StdRng;
use serde_json::{Value, json};

use super::arm_objective::{ArmObjective, COLLISION_OFFSET, Score};
use super::rrt_connect::{
    MAX_NODES, RrtOutcome, RrtProblem, RrtSettings, STEP_RAD, certify_or_rerun, rrt_connect_lazy,
};
use super::shorten::{EdgeTest, ShortenStats, greedy_shortcut, joint_length, shorten};
use crate::collision::certificate::{MotionBound, certify_path};
use crate::collision::model::{CollisionModel, Contact};
use crate::collision::precheck::path_blocked_at_a_sample;
use crate::kinematics::JointBounds;
use crate::limits::MAX_EVALUATIONS;
use crate::math::Real;
use crate::motion::error::MotionError;
use crate::optimize::{Algorithm, Budget, Optimizer, Progress, RunControl, StopReason, registry};

/// Iterations over which the best must improve by at least [`STALL_IMPROVEMENT`] to go on.
pub const STALL_ITERATIONS: usize = 2;
/// Relative improvement (fraction) below which a free best counts as converged.
pub const STALL_IMPROVEMENT: Real = 0.01;
/// Iterations after which a search that is not the last one, with no coarse-free path yet,
/// makes way for the next.
pub const GIVE_UP_ITERATIONS: usize = 30;
/// Half-width of the polish's search box around each vertex, per joint (rad).
pub const POLISH_HALF_WIDTH: Real = 0.25;
/// Distance the polish's coarse check keeps from obstacles (mm).
pub const POLISH_MARGIN: Real = 2.0;
/// Largest movement of any arm point between the polish's coarse samples (mm).
pub const POLISH_STEP_MM: Real = 100.0;
/// Most eagles of the polish (the request's `population` when smaller).
pub const POLISH_POPULATION: usize = 4;
/// Extra distance (mm) the lazy shortcuts' discrete check keeps from every obstacle: a
/// shortcut pulled tight against an obstacle tends to graze it between the samples, and then
/// the certificate fails and the certified pipeline runs (on the public MotionBenchMaker
/// families, 25 of 196 lazy paths fail with 3 mm against 46 with none).
pub const LAZY_SHORTCUT_MARGIN: Real = 3.0;
/// Most iterations of the polish (the request's `iterations` when fewer).
pub const POLISH_ITERATIONS: usize = 2;
/// Most interior vertices the polish searches (6 joints each).
pub const POLISH_MAX_VERTICES: usize = 12;
/// Final memories of the polish tried, best first, when its best is not certified.
const POLISH_CANDIDATES: usize = 8;
/// Salt of the shortcutting RNG and of the polish RNG, from the request's seed.
const SHORTEN_SALT: u64 = 0x5348_4f52_5443_5554;
const POLISH_SALT: u64 = 0x504f_4c49_5348_0000;

/// How to search.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmSettings {
    /// The optimiser that polishes the path.
    pub algorithm: Algorithm,
    /// Population size.
    pub population: usize,
    /// Most iterations.
    pub iterations: usize,
    /// Interior vertices the polish searches at least (the shortcut path's, subdivided).
    pub waypoints: usize,
    /// RNG seed.
    pub seed: u64,
    /// Wall-clock deadline, with its value in ms for the error.
    pub deadline: Option<(Instant, u64)>,
    /// Shortcut the polished path once more.
    pub refine: bool,
}

/// An arm-mode plan: the optimiser's joint path and the refined, certified one.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmPlan {
    /// The optimiser's own best path, start and goal included (rad); the shortcut path when
    /// there was nothing to polish.
    pub optimizer_joints: Vec<Vec<Real>>,
    /// Its score (coarse samples).
    pub optimizer_score: Score,
    /// Whether the optimiser's path is certified free.
    pub optimizer_free: bool,
    /// Smallest clearance at the certificate's samples along the optimiser's path (mm).
    pub optimizer_min_clearance: Real,
    /// The returned path, certified free, start and goal included (rad).
    pub joints: Vec<Vec<Real>>,
    /// Smallest clearance at the certificate's samples along `joints` (mm).
    pub min_clearance: Real,
    /// Best objective value after each iteration of the polish.
    pub curve: Vec<Real>,
    /// Objective evaluations of the polish.
    pub evaluations: u64,
    /// True when the straight joint motion was free and no search ran.
    pub direct: bool,
    /// What each stage did: nodes, edges certified, evaluations, lengths (rad) and times (ms).
    pub details: Value,
}

/// Checks that configuration `q` of `endpoint` (`start` or `goal`) is free.
pub fn check_endpoint(model: &CollisionModel, q: &[Real], endpoint: &'static str) -> Result<(), MotionError> {
    match model.closest_contact(q) {
        Some(Contact::Sphere { link, sphere: obstacle, distance } | Contact::Obstacle { link, obstacle, distance })
            if distance <= 0.0 =>
        {
            Err(MotionError::EndpointInCollision {
                endpoint,
                link,
                link_name: model.link_name(link),
                obstacle,
                obstacle_id: model.obstacle_id(obstacle).map(str::to_owned),
                distance,
            })
        }
        Some(Contact::SelfCollision { link, other, distance }) if distance <= 0.0 => Err(MotionError::SelfCollision {
            endpoint,
            link: model.link_name(link),
            other: model.link_name(other),
            depth: -distance,
        }),
        _ => Ok(()),
    }
}

/// Plans a certified collision-free joint path from `start` to `goal` (rad).
pub fn plan_arm(
    bounds: &JointBounds,
    model: &CollisionModel,
    start: &[Real],
    goal: &[Real],
    settings: &ArmSettings,
    control: &mut RunControl<'_>,
) -> Result<ArmPlan, MotionError> {
    check_endpoint(model, start, "start")?;
    check_endpoint(model, goal, "goal")?;
    let began = Instant::now();
    let bound = MotionBound::for_model(model);
    let direct = vec![start.to_vec(), goal.to_vec()];
    let direct_check =
        if path_blocked_at_a_sample(model, &bound, &direct) { None } else { certify_path(model, &bound, &direct).ok() };
    if let Some(min_clearance) = direct_check {
        let probe = ArmObjective::new(bounds, model, start, goal, 0);
        let length = joint_length(&direct);
        return Ok(ArmPlan {
            optimizer_score: probe.score_path(&direct),
            optimizer_joints: direct.clone(),
            optimizer_free: true,
            optimizer_min_clearance: min_clearance,
            joints: direct,
            min_clearance,
            curve: Vec::new(),
            evaluations: 0,
            direct: true,
            details: json!({ "planner": "direct", "path_length_rad": length, "ms": ms_since(began) }),
        });
    }
    let deadline = settings.deadline.map(|d| d.0);
    let deadline_ms = settings.deadline.map_or(0, |d| d.1);
    let rrt_settings = RrtSettings { step: STEP_RAD, max_nodes: MAX_NODES, seed: settings.seed, deadline };
    let cancel = control.cancel_flag();
    let cancelled = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let problem = RrtProblem { model, bound: &bound, limits: &bounds.position, start, goal };
    let (lazy, lazy_stats) = rrt_connect_lazy(&problem, &rrt_settings, &cancelled);
    let shorten_rng = || StdRng::seed_from_u64(settings.seed ^ SHORTEN_SALT);
    // Lazily: the pre-checked path is shortcut on the pre-check too, and only the edges that
    // survive are certified. When one fails, the certified pipeline runs from the same seeds.
    let lazy_short = match &lazy {
        RrtOutcome::Found(path) => {
            let wide = model.with_extra_clearance(LAZY_SHORTCUT_MARGIN);
            let (short, stats) = shorten(&wide, &bound, EdgeTest::Discrete, path, &mut shorten_rng(), deadline);
            certify_path(model, &bound, &short).ok().map(|clearance| (short, stats, clearance))
        }
        _ => None,
    };
    let (outcome, rrt) = match lazy_short {
        Some(_) => (lazy, lazy_stats),
        None => certify_or_rerun(&problem, &rrt_settings, &cancelled, lazy, lazy_stats),
    };
    let rrt_details = json!({
        "nodes": rrt.nodes,
        "samples": rrt.samples,
        "configs_checked": rrt.configs_checked,
        "edges_checked": rrt.edges_checked,
        "certificate_samples": rrt.certificate_samples,
        "certified_rerun": rrt.certified_rerun,
        "ms": rrt.ms,
    });
    let found = match outcome {
        RrtOutcome::Found(path) => path,
        RrtOutcome::Cancelled => {
            return Err(MotionError::Interrupted {
                stop: StopReason::Cancelled,
                deadline_ms: settings.deadline.map(|d| d.1),
            });
        }
        RrtOutcome::Deadline => {
            return Err(MotionError::Interrupted { stop: StopReason::Deadline, deadline_ms: Some(deadline_ms) });
        }
        RrtOutcome::NodeCap => {
            return Err(MotionError::PlanningFailed {
                message: format!(
                    "the straight motion is blocked and RRT-Connect met no path within {} nodes ({} edges \
                     certified, {} configurations checked, {:.1} ms)",
                    rrt.nodes, rrt.edges_checked, rrt.configs_checked, rrt.ms
                ),
                details: json!({ "stage": "rrt_connect", "max_nodes": MAX_NODES, "rrt_connect": rrt_details }),
            });
        }
    };
    let rrt_length = joint_length(&found);
    let lazily = lazy_short.is_some();
    let (short, shortened, short_clearance) = match lazy_short {
        Some((short, stats, clearance)) => (short, stats, Some(clearance)),
        None => {
            let (short, stats) = shorten(model, &bound, EdgeTest::Certified, &found, &mut shorten_rng(), deadline);
            (short, stats, None)
        }
    };
    let polished = polish(bounds, model, &bound, (&short, short_clearance), settings, control)?;
    let mut last = ShortenStats::default();
    let (joints, measured) = if settings.refine {
        refine(model, &bound, polished.joints, polished.min_clearance, &mut last)
    } else {
        (polished.joints, polished.min_clearance)
    };
    let min_clearance = match measured {
        Some(c) => c,
        None => certify_path(model, &bound, &joints)
            .map_err(|_| MotionError::Internal("the final path lost its certificate".into()))?,
    };
    let length = joint_length(&joints);
    let details = json!({
        "planner": format!("rrt_connect+shortcut+{}", registry_name(settings.algorithm)),
        "path_length_rad": length,
        "ms": ms_since(began),
        "rrt_connect": { "vertices": found.len(), "length_rad": rrt_length, "stats": rrt_details },
        "shortcut": {
            "vertices": short.len(),
            "edges_checked": shortened.edges_checked,
            "accepted": shortened.accepted,
            "length_rad": shortened.length_after,
            "edge_test": if lazily { "discrete, survivors certified" } else { "certified" },
            "ms": shortened.ms,
        },
        "polish": polished.details,
        "final_shortcut": { "edges_checked": last.edges_checked, "accepted": last.accepted },
    });
    Ok(ArmPlan {
        optimizer_joints: polished.optimizer_joints,
        optimizer_score: polished.optimizer_score,
        optimizer_free: polished.optimizer_free,
        optimizer_min_clearance: polished.optimizer_min_clearance,
        joints,
        min_clearance,
        curve: polished.curve,
        evaluations: polished.evaluations,
        direct: false,
        details,
    })
}

/// The optimiser's name in results.
fn registry_name(algorithm: Algorithm) -> String {
    serde_json::to_value(algorithm).ok().and_then(|v| v.as_str().map(str::to_owned)).unwrap_or_default()
}

fn ms_since(t: Instant) -> Real {
    t.elapsed().as_secs_f64() * 1e3
}

/// What the polish returned.
struct Polished {
    joints: Vec<Vec<Real>>,
    /// The smallest clearance of `joints`' certificate (mm), when the polish certified exactly
    /// that path.
    min_clearance: Option<Real>,
    optimizer_joints: Vec<Vec<Real>>,
    optimizer_score: Score,
    optimizer_free: bool,
    optimizer_min_clearance: Real,
    curve: Vec<Real>,
    evaluations: u64,
    details: Value,
}

/// `path` with midpoints inserted into its longest edges until it has `interior` interior
/// vertices (a midpoint of a certified edge is on it, so the path stays certified).
fn subdivide(path: &[Vec<Real>], interior: usize) -> Vec<Vec<Real>> {
    let mut out = path.to_vec();
    while out.len() < interior + 2 {
        let (e, _) = out.windows(2).enumerate().fold((0, -1.0), |best, (i, w)| {
            let d = super::shorten::joint_distance(&w[0], &w[1]);
            if d > best.1 { (i, d) } else { best }
        });
        let mid = out[e].iter().zip(&out[e + 1]).map(|(a, b)| 0.5 * (a + b)).collect();
        out.insert(e + 1, mid);
    }
    out
}

/// Polishes the certified `path` with the chosen optimiser (module doc, step 5); returns it
/// unchanged when it is a single edge or the optimiser finds nothing certified and shorter.
fn polish(
    bounds: &JointBounds,
    model: &CollisionModel,
    bound: &MotionBound,
    (path, path_clearance): (&[Vec<Real>], Option<Real>),
    settings: &ArmSettings,
    control: &mut RunControl<'_>,
) -> Result<Polished, MotionError> {
    let began = Instant::now();
    let before = joint_length(path);
    // A path returned unchanged: its certificate gives the answer its clearance.
    let certified_path = || path_clearance.or_else(|| certify_path(model, bound, path).ok());
    let unchanged = |why: &str, evaluations: u64, curve: Vec<Real>, probe: Option<&ArmObjective<'_>>| {
        let check = certified_path();
        Polished {
            joints: path.to_vec(),
            min_clearance: check,
            optimizer_joints: path.to_vec(),
            optimizer_score: probe.map_or(Score { length: before, penetration: 0.0 }, |o| o.score_path(path)),
            optimizer_free: true,
            optimizer_min_clearance: check.unwrap_or(0.0),
            curve,
            evaluations,
            details: json!({ "accepted": false, "reason": why, "evaluations": evaluations, "length_rad": before,
                         "ms": ms_since(began) }),
        }
    };
    if path.len() <= 2 {
        return Ok(unchanged("single edge", 0, Vec::new(), None));
    }
    // No path is shorter than the straight joint motion: when the path is within
    // STALL_IMPROVEMENT of it, the polish could not gain what its stall test asks of it.
    let straight = super::shorten::joint_distance(&path[0], &path[path.len() - 1]);
    if before - straight < STALL_IMPROVEMENT * before {
        return Ok(unchanged("near the straight motion", 0, Vec::new(), None));
    }
    let interior = (path.len() - 2).max(settings.waypoints.min(POLISH_MAX_VERTICES));
    if interior > POLISH_MAX_VERTICES {
        return Ok(unchanged("too many vertices", 0, Vec::new(), None));
    }
    let seeded = subdivide(path, interior);
    let mut objective = ArmObjective::around(bounds, model, &seeded, POLISH_HALF_WIDTH);
    objective.margin = POLISH_MARGIN;
    objective.step_mm = POLISH_STEP_MM;
    let optimizer = registry::optimizer(settings.algorithm)?;
    let mut rng = StdRng::seed_from_u64(settings.seed ^ POLISH_SALT);
    let budget = ArmSettings {
        population: settings.population.min(POLISH_POPULATION),
        iterations: settings.iterations.min(POLISH_ITERATIONS),
        ..settings.clone()
    };
    let outcome = match run_with_stall_stop(optimizer.as_ref(), &objective, &budget, true, &mut rng, control) {
        Ok(outcome) => outcome,
        // Solved already: a polish cut short by the deadline keeps the shortcut path.
        Err(MotionError::Interrupted { stop: StopReason::Deadline, .. }) => {
            return Ok(unchanged("deadline", 0, Vec::new(), Some(&objective)));
        }
        Err(e) => return Err(e),
    };
    let best_path = objective.path(&outcome.best);
    let best_check = certify_path(model, bound, &best_path);
    let mut accepted = None;
    let mut tried = 0;
    for x in std::iter::once(&outcome.best).chain(outcome.candidates.iter().skip(1)).take(POLISH_CANDIDATES) {
        let candidate = objective.path(x);
        if objective.score_path(&candidate).value() >= COLLISION_OFFSET || joint_length(&candidate) >= before {
            continue;
        }
        tried += 1;
        let check = if tried == 1 && x == &outcome.best {
            best_check
        } else if path_blocked_at_a_sample(model, bound, &candidate) {
            continue;
        } else {
            certify_path(model, bound, &candidate)
        };
        if let Ok(c) = check {
            accepted = Some((candidate, c));
            break;
        }
    }
    let after = accepted.as_ref().map_or(before, |(p, _)| joint_length(p));
    let details = json!({
        "accepted": accepted.is_some(),
        "evaluations": outcome.evaluations,
        "iterations": outcome.curve.len(),
        "vertices": seeded.len() - 2,
        "candidates_certified": tried,
        "length_before_rad": before,
        "length_rad": after,
        "ms": ms_since(began),
    });
    let (joints, min_clearance) = match accepted {
        Some((p, c)) => (p, Some(c)),
        None => (path.to_vec(), path_clearance),
    };
    Ok(Polished {
        joints,
        min_clearance,
        optimizer_score: objective.score_path(&best_path),
        optimizer_free: best_check.is_ok(),
        optimizer_min_clearance: best_check.unwrap_or(Real::NEG_INFINITY),
        optimizer_joints: best_path,
        curve: outcome.curve,
        evaluations: outcome.evaluations,
        details,
    })
}

/// Runs `optimizer`, forwarding progress to `control`, stopping early once the best is free
/// and has stalled (or, unless `last`, when nothing free turned up within
/// [`GIVE_UP_ITERATIONS`]); maps a user cancel or the deadline to errors.
fn run_with_stall_stop(
    optimizer: &dyn Optimizer,
    objective: &ArmObjective<'_>,
    settings: &ArmSettings,
    last: bool,
    rng: &mut StdRng,
    control: &mut RunControl<'_>,
) -> Result<crate::optimize::Outcome, MotionError> {
    let mut history: Vec<Real> = Vec::new();
    let mut converged = |p: &Progress| {
        history.push(p.best_fitness);
        let stalled = history.len() > STALL_ITERATIONS
            && p.best_fitness < COLLISION_OFFSET
            && history[history.len() - 1 - STALL_ITERATIONS] - p.best_fitness
                < STALL_IMPROVEMENT * p.best_fitness.abs();
        let hopeless = !last && history.len() >= GIVE_UP_ITERATIONS && p.best_fitness >= COLLISION_OFFSET;
        stalled || hopeless
    };
    let cancel = control.cancel_flag();
    let mut forward = |p: &Progress| control.report(p);
    let mut inner = RunControl::new(cancel, Some(&mut forward)).with_convergence(&mut converged);
    let budget = Budget {
        population: settings.population,
        iterations: settings.iterations,
        max_evaluations: Some(MAX_EVALUATIONS),
        deadline: settings.deadline.map(|d| d.0),
    };
    let outcome = optimizer.run(objective, &budget, rng, &mut inner);
    MotionError::check_stop(outcome.stop, settings.deadline.map(|d| d.1))?;
    Ok(outcome)
}

/// Greedy shortcutting: from each kept waypoint, jump to the farthest later one reachable by a
/// certified free straight motion. The result is certified edge by edge.
pub fn shortcut(model: &CollisionModel, bound: &MotionBound, path: &[Vec<Real>]) -> Vec<Vec<Real>> {
    greedy_shortcut(model, bound, EdgeTest::Certified, path, &mut ShortenStats::default())
}

/// The last greedy shortcut of the certified `path` (whose clearance is `clearance`, mm, when
/// known): taken on the pre-check and certified once; when that fails, taken again edge by edge
/// certified. Returns the path and its clearance when measured here (or still known).
fn refine(
    model: &CollisionModel,
    bound: &MotionBound,
    path: Vec<Vec<Real>>,
    clearance: Option<Real>,
    stats: &mut ShortenStats,
) -> (Vec<Vec<Real>>, Option<Real>) {
    let mut lazy = ShortenStats::default();
    let shortcut = greedy_shortcut(model, bound, EdgeTest::Discrete, &path, &mut lazy);
    if lazy.accepted == 0 {
        *stats = lazy;
        return (path, clearance);
    }
    if let Ok(c) = certify_path(model, bound, &shortcut) {
        *stats = lazy;
        return (shortcut, Some(c));
    }
    let shortcut = greedy_shortcut(model, bound, EdgeTest::Certified, &path, stats);
    stats.edges_checked += lazy.edges_checked;
    if stats.accepted == 0 { (path, clearance) } else { (shortcut, None) }
}
