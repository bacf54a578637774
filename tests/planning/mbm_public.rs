//! MotionBenchMaker's two public families (`benchmarks/mbm-ur5/`): every problem loads from the
//! spheres URDF and from the mesh URDF, equal to the test's own reading of the YAML; the runs
//! solve at least 99 % of the valid problems; every returned trajectory is collision-free
//! under an independent sphere checker (every sample, and densely between samples); validity
//! agrees with that checker; the same seed gives the same joints bit for bit. The checker is
//! #10's (`robot_support::mbm::margin`: the test's own URDF FK, sphere-to-box / cylinder
//! distances, the SRDF pairs).

use crate::robot_support;

use std::path::{Path, PathBuf};

use eyrie::kinematics::{ArmInput, RobotModel};
use eyrie::mbm::{MbmProblem, MbmSettings, load_family, run_problems, urdf_arm_from_files};
use eyrie::pipeline::{PlanError, PlanResult};
use robot_support::dense::{Proof, extensions, joint_rates, sphere_extents};
use robot_support::mbm::{JOINTS, Primitive, disabled_pairs, margin, margin_of, read, request, scene, scene_of};
use robot_support::{MBM, UrdfCheck};
use serde_json::Value;

const FAMILIES: [&str; 2] = ["table_pick_ur5", "bookshelf_small_ur5"];
/// Largest joint step (rad) of the dense check between two trajectory samples: about 1 mm of
/// motion at the UR5's reach.
const DENSE_STEP_RAD: f64 = 1e-3;

fn path(name: &str) -> PathBuf {
    Path::new(MBM).join(name)
}

/// The independent checker: the spheres URDF read by the test, and the SRDF's disabled pairs.
struct Checker {
    check: UrdfCheck,
    disabled: Vec<(usize, usize)>,
}

impl Checker {
    fn new() -> Self {
        let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
        let disabled = disabled_pairs(&check, &read("ur5.srdf"));
        Self { check, disabled }
    }

    /// Free: no sphere inside a primitive, no checked pair of links overlapping.
    fn free(&self, prims: &[Primitive], q: &[f64]) -> bool {
        margin(&self.check, &self.disabled, prims, q, true) >= 0.0
    }

    /// The joint rates of [`robot_support::dense`] for the UR5's spheres (no prismatic joint).
    fn rates(&self) -> Vec<f64> {
        joint_rates(&self.check, &JOINTS, &[0.0; 6], &sphere_extents(&self.check))
    }
}

/// The joint rates of the spheres of `check` for configurations `points` of `joints`.
fn rates_along(check: &UrdfCheck, joints: &[&str], points: &[&[f64]]) -> Vec<f64> {
    joint_rates(check, joints, &extensions(check, joints, points), &sphere_extents(check))
}

fn arm(urdf: &str) -> (ArmInput, RobotModel) {
    let arm = ArmInput::Urdf(urdf_arm_from_files(&path(urdf), Some(&path("ur5.srdf")), Some("manipulator")).unwrap());
    let robot = arm.robot().unwrap();
    assert_eq!(robot.joint_names(), JOINTS.map(str::to_owned));
    (arm, robot)
}

fn problems(robot: &RobotModel, limit: Option<usize>) -> Vec<MbmProblem> {
    FAMILIES
        .iter()
        .flat_map(|f| load_family(&path(f), &robot.joint_names(), Some("manipulator"), limit).unwrap())
        .collect()
}

/// JSON values equal, numbers compared as f64 (`0` and `0.0` alike).
fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same(x, y)),
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w)))
        }
        _ => a == b,
    }
}

#[test]
fn every_problem_loads_from_the_spheres_and_the_mesh_urdf() {
    for urdf in ["ur5_spherized.urdf", "ur5.urdf"] {
        let (_, robot) = arm(urdf);
        let all = problems(&robot, None);
        assert_eq!(all.len(), 200, "{urdf}");
        for p in &all {
            let family = p.family.as_deref().unwrap();
            let k = p.index.unwrap();
            let [start, goal] = request(&format!("{family}/request{k:04}.yaml"));
            assert_eq!((&p.start, &p.goal), (&start, &goal), "{urdf} {family} {k}");
            let theirs = robot_support::yaml(&read(&format!("{family}/scene{k:04}.yaml")));
            assert!(same(&p.planning_scene, &theirs), "{urdf} {family} {k}: the scene differs");
        }
        assert_eq!(all.iter().filter(|p| p.family.as_deref() == Some(FAMILIES[1])).count(), 100);
    }
    // --limit keeps the first problems of each family.
    let (_, robot) = arm("ur5_spherized.urdf");
    let few = problems(&robot, Some(3));
    assert_eq!(few.iter().map(|p| p.index.unwrap()).collect::<Vec<_>>(), [1, 2, 3, 1, 2, 3]);
}

/// Every sample of `result`'s trajectory, and the straight joint motion between consecutive
/// samples at most [`DENSE_STEP_RAD`] apart, is free under the independent checker (measured,
/// or proven free by the last measurement's margin, `robot_support::dense`).
fn assert_trajectory_free(checker: &Checker, objects: &[Primitive], result: &PlanResult, what: &str) -> usize {
    let trajectory = result.trajectory.as_ref().expect("a solved problem has a trajectory");
    let points = &trajectory.points.to_points();
    let measure = |q: &[f64]| margin(&checker.check, &checker.disabled, objects, q, true);
    let mut proof = Proof::new(checker.rates());
    let mut checked = 0;
    for (k, w) in points.windows(2).enumerate() {
        let (a, b) = (&w[0].positions, &w[1].positions);
        let largest = a.iter().zip(b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max);
        let steps = ((largest / DENSE_STEP_RAD).ceil() as usize).max(1);
        for s in 0..steps {
            let t = s as f64 / steps as f64;
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
            if let Some(m) = proof.margin_unless_above(&q, 0.0, measure) {
                assert!(m >= 0.0, "{what}: in collision between samples {k} and {} (t = {t}): {q:?}", k + 1);
            }
            checked += 1;
        }
    }
    let last = &points.last().unwrap().positions;
    assert!(checker.free(objects, last), "{what}: the last sample is in collision");
    checked + 1
}

#[test]
fn the_public_families_are_solved_collision_free_and_deterministically() {
    let (arm, robot) = arm("ur5_spherized.urdf");
    let checker = Checker::new();
    let all = problems(&robot, None);
    let settings = MbmSettings { seed: 0, problem_deadline_ms: 10_000, deadline_ms: None };
    let mut results: Vec<(MbmProblem, Result<PlanResult, PlanError>)> = Vec::new();
    let report = run_problems(&arm, &robot, &all, &settings, None, &|_| {}, &mut |p, r| {
        results.push((p.clone(), r.clone()));
    })
    .unwrap();
    eprintln!("{}", report.to_markdown());
    // Validity is the independent checker's verdict on start and goal.
    for (p, row) in all.iter().zip(&report.rows) {
        let objects = scene(&format!("{}/scene{:04}.yaml", row.family, row.index));
        let want = checker.free(&objects, &p.start) && checker.free(&objects, &p.goal);
        assert_eq!(row.valid, want, "{} {}: {:?}", row.family, row.index, row.error);
    }
    let overall = report.table.last().unwrap();
    assert_eq!(overall.family, "overall");
    assert_eq!(overall.problems, 200);
    assert!(overall.valid >= 150, "{} valid", overall.valid);
    assert!(
        overall.solved as f64 >= 0.99 * overall.valid as f64,
        "{} of {} valid problems solved; the first failures: {:?}",
        overall.solved,
        overall.valid,
        report
            .rows
            .iter()
            .filter(|r| r.valid && !r.solved)
            .take(5)
            .map(|r| (&r.family, r.index, &r.error))
            .collect::<Vec<_>>()
    );
    // Every returned trajectory: from start to goal, collision-free densely; its clearance
    // bound below the dense minimum, and close to it.
    let mut configurations = 0;
    let mut gaps = Vec::new();
    for (p, outcome) in &results {
        let Ok(result) = outcome else { continue };
        let what = format!("{} {}", p.family_name(), p.index.unwrap());
        let joints = result.path.joints.as_ref().expect("arm mode returns joints");
        for (got, want) in [(joints.first().unwrap(), &p.start), (joints.last().unwrap(), &p.goal)] {
            assert!(got.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9), "{what}: {got:?} vs {want:?}");
        }
        let objects = scene(&format!("{}/scene{:04}.yaml", p.family_name(), p.index.unwrap()));
        configurations += assert_trajectory_free(&checker, &objects, result, &what);
        let margin = |q: &[f64]| margin(&checker.check, &checker.disabled, &objects, q, true);
        gaps.push(bound_gap(&margin, checker.rates(), result, &what));
    }
    assert_bound_tight(&mut gaps, "ur5_spherized.urdf");
    eprintln!("{configurations} configurations checked along {} trajectories", results.len());
    // The same seed twice: the same joints, bit for bit (the first ten problems of each family).
    let few: Vec<MbmProblem> = problems(&robot, Some(10));
    let mut again: Vec<Option<Vec<Vec<f64>>>> = Vec::new();
    run_problems(&arm, &robot, &few, &settings, None, &|_| {}, &mut |_, r| {
        again.push(r.as_ref().ok().and_then(|r| r.path.joints.clone()));
    })
    .unwrap();
    let first: Vec<Option<Vec<Vec<f64>>>> = results
        .iter()
        .filter(|(p, _)| p.index.unwrap() <= 10)
        .map(|(_, r)| r.as_ref().ok().and_then(|r| r.path.joints.clone()))
        .collect();
    assert_eq!(first.len(), again.len());
    for (a, b) in first.iter().zip(&again) {
        let bits =
            |j: &Option<Vec<Vec<f64>>>| j.as_ref().map(|j| j.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>());
        assert_eq!(bits(a), bits(b));
    }
}

/// The shared MotionBenchMaker folders beside the repository (`../shared/benchmarks/`), or
/// `None` with a message (a failure under `CI=true`).
fn shared(robot: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks").join(robot);
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(std::env::var("CI").as_deref() != Ok("true"), "CI=true but {} is absent", dir.display());
    eprintln!("skipped: {} is absent", dir.display());
    None
}

/// A problem with its plan's outcome.
type Outcome = (MbmProblem, Result<PlanResult, PlanError>);

/// A shared robot's families run and checked: every valid problem's trajectory is free under
/// the independent sphere checker (from `spheres`, densely), and validity agrees with it.
/// Returns the overall row and the results.
fn run_shared(
    dir: &Path,
    urdf: &str,
    spheres: Option<&str>,
    srdf: &str,
    group: &str,
    families: &[&str],
) -> (eyrie::mbm::MbmSummary, Vec<Outcome>, RobotModel) {
    let arm = ArmInput::Urdf(urdf_arm_from_files(&dir.join(urdf), Some(&dir.join(srdf)), Some(group)).unwrap());
    let robot = arm.robot().unwrap();
    let names = robot.joint_names();
    let all: Vec<MbmProblem> =
        families.iter().flat_map(|f| load_family(&dir.join(f), &names, Some(group), None).unwrap()).collect();
    let settings = MbmSettings { seed: 0, problem_deadline_ms: 10_000, deadline_ms: None };
    let mut results = Vec::new();
    let report = run_problems(&arm, &robot, &all, &settings, None, &|_| {}, &mut |p, r| {
        results.push((p.clone(), r.clone()));
    })
    .unwrap();
    eprintln!("{urdf}:\n{}", report.to_markdown());
    for r in report.rows.iter().filter(|r| r.valid && !r.solved) {
        eprintln!("{urdf}: {} {} not solved: {:?}", r.family, r.index, r.error);
    }
    if let Some(spheres) = spheres {
        let check = UrdfCheck::new(&std::fs::read_to_string(dir.join(spheres)).unwrap());
        let disabled = disabled_pairs(&check, &std::fs::read_to_string(dir.join(srdf)).unwrap());
        let joints: Vec<&str> = names.iter().map(String::as_str).collect();
        let free = |objects: &[Primitive], q: &[f64]| margin_of(&check, &disabled, objects, &joints, q, true) >= 0.0;
        let objects_of = |p: &MbmProblem| {
            let file = dir.join(p.family_name()).join(format!("scene{:04}.yaml", p.index.unwrap()));
            scene_of(&std::fs::read_to_string(file).unwrap())
        };
        for (p, row) in all.iter().zip(&report.rows) {
            let objects = objects_of(p);
            let want = free(&objects, &p.start) && free(&objects, &p.goal);
            assert_eq!(row.valid, want, "{urdf} {} {}: {:?}", row.family, row.index, row.error);
        }
        let mut gaps = Vec::new();
        for (p, outcome) in &results {
            let Ok(result) = outcome else { continue };
            let what = format!("{urdf} {} {}", p.family_name(), p.index.unwrap());
            let points = &result.trajectory.as_ref().expect("a trajectory").points.to_points();
            let objects = objects_of(p);
            let margin = |q: &[f64]| margin_of(&check, &disabled, &objects, &joints, q, true);
            let path: Vec<&[f64]> = result.path.joints.iter().flatten().map(Vec::as_slice).collect();
            gaps.push(bound_gap(&margin, rates_along(&check, &joints, &path), result, &what));
            let samples: Vec<&[f64]> = points.iter().map(|p| p.positions.as_slice()).collect();
            let mut proof = Proof::new(rates_along(&check, &joints, &samples));
            for (k, w) in points.windows(2).enumerate() {
                let (a, b) = (&w[0].positions, &w[1].positions);
                let steps = ((a.iter().zip(b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max) / DENSE_STEP_RAD).ceil()
                    as usize)
                    .max(1);
                for s in 0..=steps {
                    let t = s as f64 / steps as f64;
                    let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
                    if let Some(m) = proof.margin_unless_above(&q, 0.0, margin) {
                        assert!(m >= 0.0, "{what}: in collision between samples {k} and {} (t = {t})", k + 1);
                    }
                }
            }
        }
        assert_bound_tight(&mut gaps, urdf);
    }
    (report.table.last().unwrap().clone(), results, robot)
}

/// How far (mm) `result`'s `path.min_clearance` sits below the smallest independent `margin`
/// along its straight joint motions, sampled at most [`DENSE_STEP_RAD`] apart; fails when the
/// bound is above that minimum, so not a lower bound. The minimum is exact: a sample is only
/// skipped when the last measurement (with the joint `rates`, `robot_support::dense`) proves
/// it no smaller than the smallest margin measured so far, first at the path's own points.
fn bound_gap(margin: &dyn Fn(&[f64]) -> f64, rates: Vec<f64>, result: &PlanResult, what: &str) -> f64 {
    let joints = result.path.joints.as_ref().expect("arm mode returns joints");
    let mut dense = joints.iter().map(|q| margin(q)).fold(f64::INFINITY, f64::min);
    let mut proof = Proof::new(rates);
    for w in joints.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let steps =
            ((a.iter().zip(b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max) / DENSE_STEP_RAD).ceil() as usize).max(1);
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
            if let Some(m) = proof.margin_unless_above(&q, dense, margin) {
                dense = dense.min(m);
            }
        }
    }
    let bound = result.path.min_clearance.expect("a clearance bound");
    assert!(bound <= dense + 1e-6, "{what}: path.min_clearance {bound} mm above the dense minimum {dense} mm");
    dense - bound
}

/// The bound is tight: its median gap to the dense minimum is under half a millimetre.
fn assert_bound_tight(gaps: &mut [f64], what: &str) {
    gaps.sort_by(f64::total_cmp);
    let median = gaps.get(gaps.len() / 2).copied().unwrap_or(0.0);
    eprintln!(
        "{what}: path.min_clearance below the dense minimum by a median {median:.3} mm, at most {:.3} mm",
        gaps.last().copied().unwrap_or(0.0)
    );
    assert!(median < 0.5, "{what}: the bound sits a median {median} mm below the dense minimum");
}

#[test]
fn the_mbm_panda_is_solved_collision_free_from_its_spheres_and_its_meshes() {
    let Some(dir) = shared("mbm-panda") else { return };
    let families = ["table_pick_panda", "bookshelf_small_panda"];
    let (overall, _, robot) =
        run_shared(&dir, "panda_spherized.urdf", Some("panda_spherized.urdf"), "panda.srdf", "panda_arm", &families);
    assert_eq!(robot.dof(), 7);
    assert!(overall.valid >= 150, "{} valid", overall.valid);
    assert!(overall.solved as f64 >= 0.99 * overall.valid as f64, "{} of {} solved", overall.solved, overall.valid);
    eprintln!(
        "panda spheres: {} of {} valid solved, median {:?} ms, mean path length {:?} rad (VAMP: 5.18)",
        overall.solved, overall.valid, overall.median_ms, overall.mean_path_length
    );
    let (meshes, _, _) = run_shared(&dir, "panda.urdf", None, "panda.srdf", "panda_arm", &families);
    eprintln!(
        "panda meshes (hulls): {} of {} valid solved ({:.1} %), median {:?} ms, mean path length {:?} rad",
        meshes.solved,
        meshes.valid,
        100.0 * meshes.solved as f64 / meshes.valid.max(1) as f64,
        meshes.median_ms,
        meshes.mean_path_length
    );
    // The hulls are coarser than the spheres: the rate is reported, the problems must load.
    assert!(meshes.problems == 200, "{} problems", meshes.problems);
}

#[test]
fn the_mbm_fetch_plans_its_prismatic_torso_within_its_speed_and_limits() {
    let Some(dir) = shared("mbm-fetch") else { return };
    let (overall, results, robot) = run_shared(
        &dir,
        "fetch_spherized.urdf",
        Some("fetch_spherized.urdf"),
        "fetch.srdf",
        "arm_with_torso",
        &["table_pick_fetch"],
    );
    assert_eq!(robot.joint_names()[0], "torso_lift_joint");
    assert!(robot.chain.prismatic[0]);
    assert!(overall.valid >= 50, "{} valid", overall.valid);
    assert!(overall.solved as f64 >= 0.99 * overall.valid as f64, "{} of {} solved", overall.solved, overall.valid);
    // The URDF's torso: 0 to 0.38615 m at 0.1 m/s.
    let (lo, hi, vmax) = (0.0, 0.38615, 0.1);
    let mut moved = 0.0_f64;
    for (p, outcome) in &results {
        let Ok(result) = outcome else { continue };
        for pt in &result.trajectory.as_ref().expect("a trajectory").points {
            let (x, v) = (pt.positions[0], pt.velocities[0]);
            assert!((lo - 1e-9..=hi + 1e-9).contains(&x), "{} {}: torso at {x} m", p.family_name(), p.index.unwrap());
            assert!(v.abs() <= vmax * (1.0 + 1e-6), "{} {}: torso at {v} m/s", p.family_name(), p.index.unwrap());
        }
        moved = moved.max((p.goal[0] - p.start[0]).abs());
    }
    eprintln!(
        "fetch arm_with_torso: {} of {} valid solved, median {:?} ms, mean path length {:?}, largest torso move \
         {moved:.3} m",
        overall.solved, overall.valid, overall.median_ms, overall.mean_path_length
    );
}
