//! The covering balls of mesh links (MotionBenchMaker UR5 STL hulls, Panda OBJ hulls): every
//! hull vertex, random points inside each hull and random points on its surface lie in the
//! union of the link's covering balls, by the test's own point-in-ball arithmetic; and the
//! covering is as tight as `docs/robots.md` states (union volume against hull volume by Monte
//! Carlo, largest gap between a ball's surface and the hull by parry's point distance).

use std::path::Path;

use eyrie::collision::bodies::RobotBodies;
use eyrie::kinematics::{ArmInput, RobotModel};
use eyrie::mbm::urdf_arm_from_files;
use nalgebra::Vector3;
use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQuery;

/// Largest union volume of a link's balls over its hull's volume (measured: `docs/robots.md`;
/// the flat bases are the loosest).
const MAX_VOLUME_RATIO: f64 = 6.0;
/// Largest gap (mm) between a covering ball's surface and its hull, per link.
const MAX_GAP_MM: f64 = 90.0;

/// A small deterministic generator (xorshift64*), so the test needs no crate's RNG.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn robot(dir: &Path, urdf: &str, srdf: &str, group: &str) -> RobotModel {
    let arm = urdf_arm_from_files(&dir.join(urdf), Some(&dir.join(srdf)), Some(group)).unwrap();
    ArmInput::Urdf(arm).robot().unwrap()
}

/// Per hull body: `(link name, hull volume mm³, union volume mm³, largest gap mm, balls)`.
fn check_covering(robot: &RobotModel, what: &str) -> Vec<(String, f64, f64, f64, usize)> {
    let bodies = RobotBodies::new(robot, true);
    let balls = bodies.collision_balls();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut rows = Vec::new();
    for (i, body) in bodies.bodies.iter().enumerate() {
        let Some(hull) = body.shape.as_convex_polyhedron() else { continue };
        let mine: Vec<(Vector3<f64>, f64)> =
            balls.iter().filter(|b| b.body == i && !b.exact).map(|b| (b.center, b.radius)).collect();
        assert!(!mine.is_empty(), "{what}: body {i} has no covering balls");
        assert!(balls.iter().filter(|b| b.body == i).all(|b| b.frame == body.frame));
        // Hull points in the body's moving frame (mm).
        let to_frame = |p: &Vector| body.local.rotation * Vector3::new(p.x, p.y, p.z) + body.local.origin;
        let inside = |p: &Vector3<f64>| mine.iter().any(|(c, r)| (p - c).norm_squared() <= r * r);
        let vertices: Vec<Vector3<f64>> = hull.points().iter().map(to_frame).collect();
        let name = &bodies.link_names[body.link];
        for (k, v) in vertices.iter().enumerate() {
            assert!(inside(v), "{what} {name}: hull vertex {k} {v:?} is in no covering ball");
        }
        // Inside: random convex combinations of four vertices.
        let n = vertices.len();
        for _ in 0..4000 {
            let w: Vec<f64> = (0..4).map(|_| rng.unit()).collect();
            let total: f64 = w.iter().sum();
            let p = (0..4).fold(Vector3::zeros(), |a, k| {
                a + vertices[((rng.unit() * n as f64) as usize).min(n - 1)] * (w[k] / total)
            });
            assert!(inside(&p), "{what} {name}: interior point {p:?} is in no covering ball");
        }
        // On the surface: random points of random faces.
        let (points, triangles) = hull.to_trimesh();
        for _ in 0..4000 {
            let t = triangles[((rng.unit() * triangles.len() as f64) as usize).min(triangles.len() - 1)];
            let (mut a, mut b) = (rng.unit(), rng.unit());
            if a + b > 1.0 {
                (a, b) = (1.0 - a, 1.0 - b);
            }
            let [p0, p1, p2] = t.map(|k| to_frame(&points[k as usize]));
            let p = p0 + (p1 - p0) * a + (p2 - p0) * b;
            assert!(inside(&p), "{what} {name}: surface point {p:?} is in no covering ball");
        }
        // Tightness. The hull in its own frame; the balls taken back there.
        let back = |p: &Vector3<f64>| {
            let l = body.local.rotation.transpose() * (p - body.local.origin);
            Vector::new(l.x, l.y, l.z)
        };
        let mut gap: f64 = 0.0;
        for (c, r) in &mine {
            for _ in 0..400 {
                let (z, phi) = (2.0 * rng.unit() - 1.0, std::f64::consts::TAU * rng.unit());
                let s = (1.0 - z * z).sqrt();
                let p = c + Vector3::new(s * phi.cos(), s * phi.sin(), z) * *r;
                gap = gap.max(hull.distance_to_local_point(back(&p), true));
            }
        }
        let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        for (c, r) in &mine {
            lo = lo.inf(&c.add_scalar(-r));
            hi = hi.sup(&c.add_scalar(*r));
        }
        let (mut in_union, mut in_hull) = (0usize, 0usize);
        let samples = 40_000;
        for _ in 0..samples {
            let p = Vector3::new(
                lo.x + (hi.x - lo.x) * rng.unit(),
                lo.y + (hi.y - lo.y) * rng.unit(),
                lo.z + (hi.z - lo.z) * rng.unit(),
            );
            in_union += usize::from(inside(&p));
            in_hull += usize::from(hull.contains_local_point(back(&p)));
        }
        let box_volume = (hi - lo).product();
        let (hull_volume, union_volume) =
            (box_volume * in_hull as f64 / samples as f64, box_volume * in_union as f64 / samples as f64);
        rows.push((name.clone(), hull_volume, union_volume, gap, mine.len()));
    }
    assert!(!rows.is_empty(), "{what}: no hull bodies");
    for (name, hull, union, gap, count) in &rows {
        eprintln!(
            "{what} {name}: {count} balls, union/hull volume {:.2}, largest gap {gap:.1} mm",
            union / hull.max(1e-9)
        );
    }
    for (name, hull, union, gap, _) in &rows {
        assert!(union / hull <= MAX_VOLUME_RATIO, "{what} {name}: union/hull volume {}", union / hull);
        assert!(*gap <= MAX_GAP_MM, "{what} {name}: largest gap {gap} mm");
    }
    rows
}

#[test]
fn every_ur5_hull_lies_inside_its_covering_balls_which_fit_it_closely() {
    let dir = Path::new(crate::robot_support::MBM);
    check_covering(&robot(dir, "ur5.urdf", "ur5.srdf", "manipulator"), "ur5");
}

#[test]
fn every_panda_hull_lies_inside_its_covering_balls_which_fit_it_closely() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/mbm-panda");
    if !dir.is_dir() {
        assert!(std::env::var("CI").as_deref() != Ok("true"), "CI=true but {} is absent", dir.display());
        eprintln!("skipped: {} is absent", dir.display());
        return;
    }
    check_covering(&robot(&dir, "panda.urdf", "panda.srdf", "panda_arm"), "panda");
}
