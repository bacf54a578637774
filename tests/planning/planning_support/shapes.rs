//! Scenes of boxes, cylinders and meshes drawn like `scenarios/paper.json`, and the shortest
//! clear length among them by the same rubber-band relaxation as the sphere reference, with
//! its own parry3d shapes built from the obstacle definitions (a mesh octahedron as the convex
//! hull of its vertices, a cylinder turned from parry's y axis to the requested z) and parry's
//! point projections and segment distances: not Eyrie's solids, fitness or optimisers.

use parry3d_f64::math::{Pose as Iso, Rot3, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{ConvexPolyhedron, Cuboid, Cylinder, Segment, SharedShape};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use eyrie::geometry::{Obstacle, Pose, ShapeKind};

use super::{P, add, around_line, length, norm, paper_endpoints, refine_grid, scale, sub};

/// One generated scene of solids.
#[derive(Debug, Clone)]
pub struct ShapeScene {
    /// A name for messages.
    pub name: String,
    /// Start point (mm).
    pub start: P,
    /// Goal point (mm).
    pub goal: P,
    /// The obstacles as a request gives them.
    pub obstacles: Vec<Obstacle>,
}

/// Octahedron |x| + |y| + |z| ≤ r: vertices and outward triangles.
fn octahedron(r: f64) -> (Vec<[f64; 3]>, Vec<[u64; 3]>) {
    let v = vec![[r, 0.0, 0.0], [-r, 0.0, 0.0], [0.0, r, 0.0], [0.0, -r, 0.0], [0.0, 0.0, r], [0.0, 0.0, -r]];
    let mut t = Vec::new();
    for &(x, y) in &[(0u64, 2u64), (2, 1), (1, 3), (3, 0)] {
        t.push([x, y, 4]);
        t.push([y, x, 5]);
    }
    (v, t)
}

/// `k` (1-4) obstacles with centres as in `scenarios/paper.json` (near `i / (k + 1)` of the
/// line ± 0.03, 0-60 mm off it), each a box (edges 140-220 mm), a cylinder (radius 60-100 mm,
/// length 200-400 mm) or a mesh octahedron (r 130-180 mm), uniformly oriented, redrawn until
/// the start and goal are 20 mm clear of it.
pub fn shaped(seed: u64, k: usize) -> ShapeScene {
    let (start, goal) = paper_endpoints();
    let mut rng = StdRng::seed_from_u64(seed);
    let obstacles = (1..=k)
        .map(|i| {
            loop {
                let o = draw(&mut rng, &start, &goal, i, k);
                let shape = reference_shape(&o);
                let clear = |p: &P| shape.0.distance_to_point(&shape.1, v(p), true) > 20.0;
                if clear(&start) && clear(&goal) {
                    break o;
                }
            }
        })
        .collect();
    ShapeScene { name: format!("shapes k={k} seed={seed}"), start, goal, obstacles }
}

/// Obstacle `i` of `k`, drawn as [`shaped`] describes.
fn draw(rng: &mut StdRng, start: &P, goal: &P, i: usize, k: usize) -> Obstacle {
    let t = i as f64 / (k + 1) as f64 + rng.random_range(-0.03..0.03);
    let r = rng.random_range(0.0..60.0);
    let phi = rng.random_range(0.0..std::f64::consts::TAU);
    let position = around_line(start, goal, t, r, phi);
    // A uniform rotation: a point uniform in the 4-ball (cube rejection), normalised.
    let quaternion = loop {
        let q: [f64; 4] = [0, 1, 2, 3].map(|_| rng.random_range(-1.0..1.0));
        let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        if n > 0.1 && n <= 1.0 {
            break q.map(|c| c / n);
        }
    };
    let pose = Some(Pose { position, quaternion });
    let base = Obstacle { pose, ..Obstacle::default() };
    match rng.random_range(0..3) {
        0 => Obstacle {
            shape: Some(ShapeKind::Box),
            size: Some([0, 1, 2].map(|_| rng.random_range(140.0..220.0))),
            ..base
        },
        1 => Obstacle {
            shape: Some(ShapeKind::Cylinder),
            radius: Some(rng.random_range(60.0..100.0)),
            length: Some(rng.random_range(200.0..400.0)),
            ..base
        },
        _ => {
            let (v, t) = octahedron(rng.random_range(130.0..180.0));
            Obstacle { shape: Some(ShapeKind::Mesh), vertices: Some(v), triangles: Some(t), ..base }
        }
    }
}

/// The test's own parry shape and world pose of obstacle `o`, from its definition.
pub fn reference_shape(o: &Obstacle) -> (SharedShape, Iso) {
    let pose = o.pose.expect("generated obstacles have a pose");
    let [x, y, z, w] = pose.quaternion;
    let base = Iso::from_parts(Vector::from_array(pose.position), Rot3::from_xyzw(x, y, z, w).normalize());
    match o.shape.expect("generated obstacles have a shape") {
        ShapeKind::Box => {
            let s = o.size.expect("size");
            (SharedShape::new(Cuboid::new(Vector::new(s[0], s[1], s[2]) * 0.5)), base)
        }
        ShapeKind::Cylinder => {
            // parry's cylinder runs along its y axis; the request's along the local z.
            let z_to_y = Iso::from_rotation(Rot3::from_rotation_x(std::f64::consts::FRAC_PI_2));
            let (r, l) = (o.radius.expect("radius"), o.length.expect("length"));
            (SharedShape::new(Cylinder::new(0.5 * l, r)), base * z_to_y)
        }
        ShapeKind::Mesh => {
            let pts: Vec<Vector> =
                o.vertices.as_ref().expect("vertices").iter().map(|v| Vector::from_array(*v)).collect();
            (SharedShape::new(ConvexPolyhedron::from_convex_hull(&pts).expect("an octahedron")), base)
        }
        other => panic!("no reference shape for {other:?}"),
    }
}

fn v(p: &P) -> Vector {
    Vector::new(p[0], p[1], p[2])
}

/// Smallest signed distance (mm) of any segment of `points` to any shape, negative when one
/// penetrates (the contact depth).
pub fn shape_clearance(points: &[P], shapes: &[(SharedShape, Iso)]) -> f64 {
    let identity = Iso::identity();
    let mut best = f64::INFINITY;
    for w in points.windows(2) {
        let seg = Segment::new(v(&w[0]), v(&w[1]));
        for (shape, iso) in shapes {
            let d = query::distance(&identity, &seg, iso, shape.as_ref()).expect("supported pair").distance;
            // Penetrating: the (negative) contact depth.
            let d = if d > 0.0 {
                d
            } else {
                query::contact(&identity, &seg, iso, shape.as_ref(), 0.0)
                    .ok()
                    .flatten()
                    .map_or(0.0, |c| c.dist.min(0.0))
            };
            best = best.min(d);
        }
    }
    best
}

/// Moves `p` out to `margin` (mm) from every shape it is inside of or closer than that to.
fn push_out(p: &mut P, shapes: &[(SharedShape, Iso)], margin: f64) {
    for _ in 0..4 {
        let mut moved = false;
        for (shape, iso) in shapes {
            let proj = shape.project_point(iso, v(p), false);
            let q = proj.point.to_array();
            let d = norm(&sub(p, &q));
            if proj.is_inside && d > 0.0 {
                *p = add(&q, &scale(&sub(&q, p), margin / d));
                moved = true;
            } else if !proj.is_inside && d < margin && d > 0.0 {
                *p = add(&q, &scale(&sub(p, &q), margin / d));
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
}

/// Pushes the interior ends of every chord that cuts a shape out along the contact normal by
/// the depth (plus 1 µm); true when some chord cut one.
fn push_chords(path: &mut [P], shapes: &[(SharedShape, Iso)]) -> bool {
    let identity = Iso::identity();
    let n = path.len();
    let mut cut = false;
    for i in 0..n - 1 {
        for (shape, iso) in shapes {
            let seg = Segment::new(v(&path[i]), v(&path[i + 1]));
            let Some(c) = query::contact(&identity, &seg, iso, shape.as_ref(), 0.0).ok().flatten() else {
                continue;
            };
            if c.dist >= 0.0 {
                continue;
            }
            cut = true;
            let push = scale(&c.normal2.to_array(), 1e-3 - c.dist);
            for j in [i, i + 1] {
                if j > 0 && j < n - 1 {
                    path[j] = add(&path[j], &push);
                }
            }
        }
    }
    cut
}

/// Relaxes the interior points of `path` (midpoint of the neighbours, then pushed out), every
/// 10 sweeps pushing cutting chords out ([`push_chords`]), and at the end until none cuts (or
/// 50 passes run out).
fn relax(path: &mut [P], shapes: &[(SharedShape, Iso)], sweeps: usize) {
    let n = path.len();
    let mut last = f64::INFINITY;
    for sweep in 0..sweeps {
        for parity in [1, 2] {
            for i in (parity..n - 1).step_by(2) {
                let mut p = scale(&add(&path[i - 1], &path[i + 1]), 0.5);
                push_out(&mut p, shapes, 1e-6);
                path[i] = p;
            }
        }
        if sweep % 10 == 9 {
            push_chords(path, shapes);
        }
        if sweep % 20 == 19 {
            let l = length(path);
            if last - l < 1e-10 * l {
                break;
            }
            last = l;
        }
    }
    for _ in 0..50 {
        if !push_chords(path, shapes) {
            break;
        }
    }
}

/// Most a reference chord may cut into a shape (mm) after the final push-out of its chords.
pub const CHORD_CUT_MM: f64 = 0.01;

/// Start → each of `via` → goal, 8 segments, its interior pushed out, relaxed up to 64 segments.
fn coarse_path(s: &P, g: &P, via: &[P], shapes: &[(SharedShape, Iso)]) -> Vec<P> {
    let mut path = vec![*s];
    path.extend_from_slice(via);
    path.push(*g);
    while path.len() < 9 {
        path = refine_grid(&path);
    }
    for p in path.iter_mut().skip(1).rev().skip(1) {
        push_out(p, shapes, 1e-6);
    }
    relax(&mut path, shapes, 4000);
    while path.len() < 65 {
        path = refine_grid(&path);
        relax(&mut path, shapes, 4000);
    }
    path
}

/// Greedy shortcutting of a relaxed band: from each kept point to the farthest later one whose
/// chord to it is clear of every shape (never longer, by the triangle inequality).
fn shortcut(path: &[P], shapes: &[(SharedShape, Iso)]) -> Vec<P> {
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let j =
            (i + 2..path.len()).rev().find(|&j| shape_clearance(&[path[i], path[j]], shapes) > 0.0).unwrap_or(i + 1);
        out.push(path[j]);
        i = j;
    }
    out
}

/// The initial via sequences of [`shape_reference_length`].
fn initial_vias(scene: &ShapeScene, shapes: &[(SharedShape, Iso)]) -> Vec<Vec<P>> {
    let (s, g) = (scene.start, scene.goal);
    let tau = std::f64::consts::TAU;
    let mut vias: Vec<Vec<P>> = vec![vec![]];
    // Around the line, as the sphere reference.
    for j in 0..8 {
        let phi = j as f64 * tau / 8.0;
        for t in [0.25, 0.5, 0.75] {
            for r in [150.0, 300.0] {
                vias.push(vec![around_line(&s, &g, t, r, phi)]);
            }
        }
        vias.push(vec![around_line(&s, &g, 0.33, 200.0, phi), around_line(&s, &g, 0.67, 200.0, phi + tau / 2.0)]);
    }
    // Around each shape by its own bounding sphere, on 8 sides at two distances, in the plane
    // across the line; and each two shapes next along the line, on different ones of 4 sides.
    let d = sub(&g, &s);
    let u = scale(&d, 1.0 / norm(&d));
    let (a, b) = super::frame(&u);
    let side = |c: &P, r: f64, phi: f64| add(c, &add(&scale(&a, r * phi.cos()), &scale(&b, r * phi.sin())));
    let spheres: Vec<(P, f64)> = shapes
        .iter()
        .map(|(shape, iso)| {
            let bs = shape.compute_bounding_sphere(iso);
            (bs.center().to_array(), bs.radius())
        })
        .collect();
    // Along the line, so that vias come in the order a path meets them.
    let mut order: Vec<usize> = (0..spheres.len()).collect();
    order.sort_by(|&i, &j| super::dot(&sub(&spheres[i].0, &s), &u).total_cmp(&super::dot(&sub(&spheres[j].0, &s), &u)));
    for &i in &order {
        let (c, r) = spheres[i];
        for j in 0..8 {
            for f in [0.8, 1.3] {
                vias.push(vec![side(&c, f * r, j as f64 * tau / 8.0)]);
            }
        }
    }
    for w in order.windows(2) {
        let ((ci, ri), (cj, rj)) = (spheres[w[0]], spheres[w[1]]);
        for p in 0..4 {
            for q in 0..4 {
                if p != q {
                    let (pi, pj) = (p as f64 * tau / 4.0, q as f64 * tau / 4.0);
                    vias.push(vec![side(&ci, 1.05 * ri, pi), side(&cj, 1.05 * rj, pj)]);
                }
            }
        }
    }
    vias
}

/// The shortest clear length (mm) found by rubber bands among the shapes: from the straight
/// line, the sphere reference's 56 detours around the line, vias around each shape's bounding
/// sphere on 8 sides at 0.8 and 1.3 of its radius and via pairs past each two shapes next along
/// the line on different ones of 4 sides; relaxed at 64 segments (chords cutting a shape pushed out), those
/// within 1 % of the best coarse length (clear or not) or of the best nearly clear one continued
/// to 512 segments (3,000 sweeps a level), shortcut by clear chords, and the shortest kept whose
/// chords cut no shape deeper than [`CHORD_CUT_MM`]. 1-3 min a scene under load.
pub fn shape_reference_length(scene: &ShapeScene) -> f64 {
    let shapes: Vec<(SharedShape, Iso)> = scene.obstacles.iter().map(reference_shape).collect();
    let (s, g) = (scene.start, scene.goal);
    let coarse: Vec<(f64, f64, Vec<P>)> = initial_vias(scene, &shapes)
        .iter()
        .map(|via| {
            let path = coarse_path(&s, &g, via, &shapes);
            (length(&path), shape_clearance(&path, &shapes), path)
        })
        .collect();
    let best = coarse.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
    let best_clear = coarse.iter().filter(|c| c.1 >= -1.0).map(|c| c.0).fold(f64::INFINITY, f64::min);
    let mut kept: Vec<Vec<P>> = Vec::new();
    for (l, _, path) in coarse {
        if l > 1.01 * best && l > 1.01 * best_clear {
            continue;
        }
        // Only one of each class (the relaxed bands of one class coincide).
        let same = |k: &Vec<P>| k.iter().zip(&path).all(|(a, b)| norm(&sub(a, b)) < 2.0);
        if !kept.iter().any(same) {
            kept.push(path);
        }
    }
    kept.into_iter()
        .filter_map(|mut path| {
            while path.len() < 513 {
                path = refine_grid(&path);
                relax(&mut path, &shapes, 3000);
            }
            let path = shortcut(&path, &shapes);
            (shape_clearance(&path, &shapes) >= -CHORD_CUT_MM).then(|| length(&path))
        })
        .fold(f64::INFINITY, f64::min)
}
