//! MotionBenchMaker's two public families (`benchmarks/mbm-ur5/`): every problem loads from the
//! spheres URDF and from the mesh URDF, equal to the test's own reading of the YAML; the runs
//! solve at least 99 % of the valid problems; every returned trajectory is collision-free
//! under an independent sphere checker (every sample, and densely between samples); validity
//! agrees with that checker; the same seed gives the same joints bit for bit. The checker is
//! #10's (`robot_support::mbm::margin`: the test's own URDF FK, sphere-to-box / cylinder
//! distances, the SRDF pairs).

mod robot_support;

use std::path::{Path, PathBuf};

use eyrie::kinematics::{ArmInput, RobotModel};
use eyrie::mbm::{MbmProblem, MbmSettings, load_family, run_problems, urdf_arm_from_files};
use eyrie::pipeline::{PlanError, PlanResult};
use robot_support::mbm::{JOINTS, Primitive, disabled_pairs, margin, read, request, scene};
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
/// samples at most [`DENSE_STEP_RAD`] apart, is free under the independent checker.
fn assert_trajectory_free(checker: &Checker, objects: &[Primitive], result: &PlanResult, what: &str) -> usize {
    let trajectory = result.trajectory.as_ref().expect("a solved problem has a trajectory");
    let points = &trajectory.points;
    let mut checked = 0;
    for (k, w) in points.windows(2).enumerate() {
        let (a, b) = (&w[0].positions, &w[1].positions);
        let largest = a.iter().zip(b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max);
        let steps = ((largest / DENSE_STEP_RAD).ceil() as usize).max(1);
        for s in 0..steps {
            let t = s as f64 / steps as f64;
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
            assert!(
                checker.free(objects, &q),
                "{what}: in collision between samples {k} and {} (t = {t}): {q:?}",
                k + 1
            );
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
    // Every returned trajectory: from start to goal, collision-free densely.
    let mut configurations = 0;
    for (p, outcome) in &results {
        let Ok(result) = outcome else { continue };
        let what = format!("{} {}", p.family_name(), p.index.unwrap());
        let joints = result.path.joints.as_ref().expect("arm mode returns joints");
        for (got, want) in [(joints.first().unwrap(), &p.start), (joints.last().unwrap(), &p.goal)] {
            assert!(got.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9), "{what}: {got:?} vs {want:?}");
        }
        let objects = scene(&format!("{}/scene{:04}.yaml", p.family_name(), p.index.unwrap()));
        configurations += assert_trajectory_free(&checker, &objects, result, &what);
    }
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
