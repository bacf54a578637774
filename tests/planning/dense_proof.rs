//! The dense checks' proof (`robot_support::dense`) holds: between random nearby
//! configurations of the MBM UR5 and of the Fetch (whose torso slides), no sphere centre of the
//! test's own FK moves farther than the joint rates allow, and the independent margin against a
//! scene changes by at most twice that.

use crate::robot_support;

use std::path::Path;

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use robot_support::UrdfCheck;
use robot_support::dense::{extensions, joint_rates, sphere_extents};
use robot_support::mbm::{JOINTS, disabled_pairs, margin_of, read, scene};

/// Checks `pairs` random pairs of `joints` configurations (prismatic joints within `travel` m).
fn check_rates(check: &UrdfCheck, disabled: &[(usize, usize)], joints: &[&str], travel: f64, pairs: usize) {
    let objects = scene("table_pick_ur5/scene0001.yaml");
    let prismatic: Vec<bool> =
        joints.iter().map(|n| check.joints.iter().any(|j| j.0 == *n && j.1 == "prismatic")).collect();
    let mut rng = StdRng::seed_from_u64(7);
    let mut worst: f64 = 0.0;
    for _ in 0..pairs {
        let q0: Vec<f64> = prismatic
            .iter()
            .map(|&p| if p { rng.random_range(0.0..travel) } else { rng.random_range(-3.2..3.2) })
            .collect();
        let step = rng.random_range(1e-4..0.1);
        let q: Vec<f64> = q0
            .iter()
            .zip(&prismatic)
            .map(|(x, &p)| {
                if p {
                    (x + rng.random_range(-step..step)).clamp(0.0, travel)
                } else {
                    x + rng.random_range(-step..step)
                }
            })
            .collect();
        let rates = joint_rates(check, joints, &extensions(check, joints, &[&q0, &q]), &sphere_extents(check));
        let allowed: f64 = q.iter().zip(&q0).zip(&rates).map(|((a, b), r)| r * (a - b).abs()).sum();
        let poses = |q: &[f64]| {
            let values: Vec<(&str, f64)> = joints.iter().copied().zip(q.iter().copied()).collect();
            check.poses(&values)
        };
        let (p0, p1) = (poses(&q0), poses(&q));
        let mut moved: f64 = 0.0;
        for (l, spheres) in check.spheres.iter().enumerate() {
            for (c, _) in spheres {
                let (a, b) = (p0[l] * nalgebra::Point3::from(*c), p1[l] * nalgebra::Point3::from(*c));
                moved = moved.max((a - b).norm());
            }
        }
        assert!(moved <= allowed + 1e-9, "a sphere moved {moved} mm, the rates allow {allowed} mm: {q0:?} → {q:?}");
        let change = (margin_of(check, disabled, &objects, joints, &q, true)
            - margin_of(check, disabled, &objects, joints, &q0, true))
        .abs();
        assert!(change <= 2.0 * allowed + 1e-9, "the margin changed {change} mm, the proof allows {}", 2.0 * allowed);
        worst = worst.max(moved / allowed.max(1e-12));
    }
    eprintln!("the largest move used {:.1} % of what the rates allow", 100.0 * worst);
}

#[test]
fn the_dense_proof_bounds_every_move_of_the_ur5_and_the_fetch() {
    let ur5 = UrdfCheck::new(&read("ur5_spherized.urdf"));
    check_rates(&ur5, &disabled_pairs(&ur5, &read("ur5.srdf")), &JOINTS, 0.0, 2000);
    let fetch_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/mbm-fetch");
    let Ok(urdf) = std::fs::read_to_string(fetch_dir.join("fetch_spherized.urdf")) else {
        assert!(std::env::var("CI").as_deref() != Ok("true"), "CI=true but the Fetch is absent");
        return;
    };
    let fetch = UrdfCheck::new(&urdf);
    let disabled = disabled_pairs(&fetch, &std::fs::read_to_string(fetch_dir.join("fetch.srdf")).unwrap());
    let joints = [
        "torso_lift_joint",
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "upperarm_roll_joint",
        "elbow_flex_joint",
        "forearm_roll_joint",
        "wrist_flex_joint",
        "wrist_roll_joint",
    ];
    check_rates(&fetch, &disabled, &joints, 0.386, 2000);
}
