//! Shared by the planning tests: scene generators drawn like `scenarios/paper.json` (and
//! cluttered ones), and an independent reference for the shortest collision-free length.
//!
//! The reference does not use Eyrie's optimisers, fitness or geometry: it is a dense polyline
//! relaxed by the classic "rubber band" iteration (each point moves to the midpoint of its
//! neighbours, then is pushed out of every sphere), coarse to fine, from many initial detours,
//! with its own exact segment–sphere distance for the final check.

#![allow(dead_code)]

pub mod shapes;

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use eyrie::geometry::Sphere;
use eyrie::scenarios;

/// A point (mm).
pub type P = [f64; 3];

/// One generated scene: endpoints and spheres.
#[derive(Debug, Clone)]
pub struct Scene {
    /// A name for messages.
    pub name: String,
    /// Start point (mm).
    pub start: P,
    /// Goal point (mm).
    pub goal: P,
    /// The spheres.
    pub spheres: Vec<Sphere>,
}

fn sub(a: &P, b: &P) -> P {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: &P, b: &P) -> P {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: &P, s: f64) -> P {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: &P, b: &P) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: &P) -> f64 {
    dot(a, a).sqrt()
}
fn cross(a: &P, b: &P) -> P {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// The paper experiment's start and goal, from the project's scenario file.
pub fn paper_endpoints() -> (P, P) {
    let s = scenarios::find("paper/one").expect("paper/one exists");
    (s.start.position.expect("position"), s.goal.position.expect("position"))
}

/// Two unit vectors perpendicular to `u` and to each other.
fn frame(u: &P) -> (P, P) {
    let helper = if u[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let v = cross(u, &helper);
    let v = scale(&v, 1.0 / norm(&v));
    (v, cross(u, &v))
}

/// A point at fraction `t` of the start–goal line, offset `r` (mm) at angle `phi` around it.
fn around_line(start: &P, goal: &P, t: f64, r: f64, phi: f64) -> P {
    let d = sub(goal, start);
    let u = scale(&d, 1.0 / norm(&d));
    let (v, w) = frame(&u);
    let on = add(start, &scale(&d, t));
    add(&on, &add(&scale(&v, r * phi.cos()), &scale(&w, r * phi.sin())))
}

/// `k` (1-4) radius-100 spheres as in `scenarios/paper.json`: centres near `i / (k + 1)` of the
/// start–goal line (±0.03), offset 0-60 mm from it in a random direction.
pub fn paper_like(seed: u64, k: usize) -> Scene {
    let (start, goal) = paper_endpoints();
    let mut rng = StdRng::seed_from_u64(seed);
    let spheres = (1..=k)
        .map(|i| {
            let t = i as f64 / (k + 1) as f64 + rng.random_range(-0.03..0.03);
            let r = rng.random_range(0.0..60.0);
            let phi = rng.random_range(0.0..std::f64::consts::TAU);
            Sphere { center: around_line(&start, &goal, t, r, phi), radius: 100.0 }
        })
        .collect();
    Scene { name: format!("paper-like k={k} seed={seed}"), start, goal, spheres }
}

/// `count` spheres of radius 40-90 mm around the start–goal line: centres at 0.1-0.9 of it,
/// up to 120 mm off it, none within 10 mm of the start or goal.
pub fn cluttered(seed: u64, count: usize) -> Scene {
    let (start, goal) = paper_endpoints();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut spheres = Vec::new();
    while spheres.len() < count {
        let t = rng.random_range(0.1..0.9);
        let r = rng.random_range(0.0..120.0);
        let phi = rng.random_range(0.0..std::f64::consts::TAU);
        let radius = rng.random_range(40.0..90.0);
        let center = around_line(&start, &goal, t, r, phi);
        if norm(&sub(&center, &start)) > radius + 10.0 && norm(&sub(&center, &goal)) > radius + 10.0 {
            spheres.push(Sphere { center, radius });
        }
    }
    Scene { name: format!("cluttered n={count} seed={seed}"), start, goal, spheres }
}

/// Exact distance (mm) from sphere centre `c` to segment `a`–`b`.
pub fn segment_distance(a: &P, b: &P, c: &P) -> f64 {
    let ab = sub(b, a);
    let len2 = dot(&ab, &ab);
    let t = if len2 > 0.0 { (dot(&sub(c, a), &ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    norm(&sub(&add(a, &scale(&ab, t)), c))
}

/// Polyline length (mm).
pub fn length(points: &[P]) -> f64 {
    points.windows(2).map(|w| norm(&sub(&w[1], &w[0]))).sum()
}

/// Smallest `distance − radius` (mm) of any segment of `points` to any sphere.
pub fn clearance(points: &[P], spheres: &[Sphere]) -> f64 {
    points
        .windows(2)
        .flat_map(|w| spheres.iter().map(move |s| segment_distance(&w[0], &w[1], &s.center) - s.radius))
        .fold(f64::INFINITY, f64::min)
}

/// Pushes `p` out of every sphere grown to `grow(radius)` (a few passes, for overlaps).
fn push_out(p: &mut P, spheres: &[Sphere], grown: &[f64]) {
    for _ in 0..4 {
        let mut moved = false;
        for (s, &r) in spheres.iter().zip(grown) {
            let d = sub(p, &s.center);
            let n = norm(&d);
            if n < r {
                *p = if n > 1e-12 { add(&s.center, &scale(&d, r / n)) } else { add(&s.center, &[r, 0.0, 0.0]) };
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
}

/// Relaxes the interior points of `path` until its length stops falling (or `sweeps` run out).
fn relax(path: &mut [P], spheres: &[Sphere], sweeps: usize) {
    let n = path.len();
    let seg = length(path) / (n - 1) as f64;
    // A chord of length s between points on a sphere of radius R passes at √(R² − s²/4) from
    // the centre; growing R so that this is ≥ r keeps whole segments clear (1.5 s headroom).
    let grown: Vec<f64> = spheres.iter().map(|s| (s.radius.powi(2) + (0.75 * seg).powi(2)).sqrt()).collect();
    let mut last = f64::INFINITY;
    for sweep in 0..sweeps {
        for parity in [1, 2] {
            for i in (parity..n - 1).step_by(2) {
                let mut p = scale(&add(&path[i - 1], &path[i + 1]), 0.5);
                push_out(&mut p, spheres, &grown);
                path[i] = p;
            }
        }
        if sweep % 20 == 19 {
            let l = length(path);
            if last - l < 1e-10 * l {
                break;
            }
            last = l;
        }
    }
}

/// Inserts the midpoint of every segment.
fn refine_grid(path: &[P]) -> Vec<P> {
    let mut out = Vec::with_capacity(2 * path.len());
    for w in path.windows(2) {
        out.push(w[0]);
        out.push(scale(&add(&w[0], &w[1]), 0.5));
    }
    out.push(path[path.len() - 1]);
    out
}

/// A polyline through `via` relaxed to a locally shortest one at 64 segments (8 → 64).
fn coarse_from(scene: &Scene, via: &[P]) -> Vec<P> {
    let mut knots = vec![scene.start];
    knots.extend_from_slice(via);
    knots.push(scene.goal);
    // 8 segments spread along the knots by arc length.
    let total = length(&knots);
    let mut path = vec![scene.start];
    for k in 1..8 {
        let target = total * k as f64 / 8.0;
        let mut walked = 0.0;
        for w in knots.windows(2) {
            let l = norm(&sub(&w[1], &w[0]));
            if walked + l >= target {
                path.push(add(&w[0], &scale(&sub(&w[1], &w[0]), (target - walked) / l.max(1e-12))));
                break;
            }
            walked += l;
        }
    }
    path.push(scene.goal);
    relax(&mut path, &scene.spheres, 4000);
    while path.len() < 65 {
        path = refine_grid(&path);
        relax(&mut path, &scene.spheres, 4000);
    }
    path
}

/// Continues a coarse path to 512 segments; `None` if its exact final check fails.
fn fine_from(scene: &Scene, mut path: Vec<P>) -> Option<Vec<P>> {
    while path.len() < 513 {
        path = refine_grid(&path);
        relax(&mut path, &scene.spheres, 600);
    }
    (clearance(&path, &scene.spheres) >= 0.0).then_some(path)
}

/// The shortest clear length (mm) found over the straight line and 56 initial detours: one via
/// point at 1/4, 1/2 or 3/4 of the line, 150 or 300 mm off it in 8 directions, and a two-via
/// zigzag in each direction. Every start is relaxed at 64 segments; those within 1 % of the
/// shortest are continued to 512 segments and checked exactly.
pub fn reference_length(scene: &Scene) -> f64 {
    reference_path(scene).map_or(f64::INFINITY, |p| length(&p))
}

/// The shortest clear polyline of [`reference_length`] (512 segments), `None` if none is clear.
pub fn reference_path(scene: &Scene) -> Option<Vec<P>> {
    let mut vias: Vec<Vec<P>> = vec![vec![]];
    for j in 0..8 {
        let phi = j as f64 * std::f64::consts::TAU / 8.0;
        for t in [0.25, 0.5, 0.75] {
            for r in [150.0, 300.0] {
                vias.push(vec![around_line(&scene.start, &scene.goal, t, r, phi)]);
            }
        }
        vias.push(vec![
            around_line(&scene.start, &scene.goal, 0.33, 200.0, phi),
            around_line(&scene.start, &scene.goal, 0.67, 200.0, phi + std::f64::consts::PI),
        ]);
    }
    let coarse: Vec<Vec<P>> = vias.iter().map(|v| coarse_from(scene, v)).collect();
    let best = coarse.iter().map(|p| length(p)).fold(f64::INFINITY, f64::min);
    coarse
        .into_iter()
        .filter(|p| length(p) <= 1.01 * best)
        .filter_map(|p| fine_from(scene, p))
        .min_by(|a, b| length(a).total_cmp(&length(b)))
}

/// Distance (mm) of `p` from the start–goal line, and its angle (rad) around it in the frame of
/// the generators.
pub fn offset_from_line(scene: &Scene, p: &P) -> (f64, f64) {
    let d = sub(&scene.goal, &scene.start);
    let u = scale(&d, 1.0 / norm(&d));
    let (v, w) = frame(&u);
    let q = sub(p, &scene.start);
    let off = sub(&q, &scale(&u, dot(&q, &u)));
    (norm(&off), dot(&off, &w).atan2(dot(&off, &v)))
}

/// The point at fraction `t` (0-1) of the arc length of `points`.
pub fn at_fraction(points: &[P], t: f64) -> P {
    let target = t * length(points);
    let mut walked = 0.0;
    for w in points.windows(2) {
        let l = norm(&sub(&w[1], &w[0]));
        if walked + l >= target && l > 0.0 {
            return add(&w[0], &scale(&sub(&w[1], &w[0]), (target - walked) / l));
        }
        walked += l;
    }
    points[points.len() - 1]
}
