//! The arm-mode planner on the narrow-passage problems of `tests/fixtures/narrow_passages.json`
//! (ur5 into a shelf compartment, into a cage through a window): the whole `plan::execute`
//! call (RRT-Connect, shortcutting, IGEO polish, trajectory, verification), and its hot loop
//! alone: one configuration's clearance query and one edge's certificate in the shelf scene.

use criterion::{Criterion, criterion_group, criterion_main};
use eyrie::collision::certificate::{MotionBound, Scratch, certify_edge};
use eyrie::collision::model::{Clearances, CollisionModel};
use eyrie::geometry::Obstacle;
use eyrie::geometry::solids::Split;
use eyrie::kinematics::{ArmInput, ArmSpec, ToolTransform, builtin};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{PlanRequest, execute};
use serde_json::{Value, json};

const FIXTURE: &str = include_str!("../tests/fixtures/narrow_passages.json");

fn arm(doc: &Value) -> ArmSpec {
    let mut arm = builtin("ur5").expect("ur5");
    arm.link_radius = doc["arm"]["link_radius"].as_f64().expect("radius");
    arm.link_radii = None;
    let p = &doc["arm"]["tool_position"];
    let p = [0, 1, 2].map(|k| p[k].as_f64().expect("tool"));
    arm.tool = Some(ToolTransform { position: p, quaternion: [0.0, 0.0, 0.0, 1.0] });
    arm
}

fn joints(v: &Value) -> Vec<f64> {
    serde_json::from_value(v.clone()).expect("joints")
}

fn narrow_plans(c: &mut Criterion) {
    let doc: Value = serde_json::from_str(FIXTURE).expect("fixture");
    let mut group = c.benchmark_group("arm_narrow");
    group.sample_size(10);
    for problem in doc["problems"].as_array().expect("problems") {
        let mut request: PlanRequest = serde_json::from_value(json!({
            "mode": "arm",
            "start": { "joints": problem["start"] },
            "goal": { "joints": problem["goal"] },
            "obstacles": problem["obstacles"],
        }))
        .expect("request");
        request.arm = Some(ArmInput::Dh(arm(&doc)));
        let once = execute(&request, &mut RunControl::none()).expect("solved");
        eprintln!("{}: {}", problem["name"], once.details.unwrap_or_default());
        group.bench_function(problem["name"].as_str().expect("name"), |b| {
            b.iter(|| execute(&request, &mut RunControl::none()).expect("solved"))
        });
    }
    group.finish();
}

fn hot_loop(c: &mut Criterion) {
    let doc: Value = serde_json::from_str(FIXTURE).expect("fixture");
    let shelf = &doc["problems"][0];
    let arm = arm(&doc);
    let obstacles: Vec<(String, Obstacle)> = shelf["obstacles"]
        .as_array()
        .expect("obstacles")
        .iter()
        .enumerate()
        .map(|(i, o)| (format!("obstacles[{i}]"), serde_json::from_value(o.clone()).expect("obstacle")))
        .collect();
    let split = Split::build(&obstacles, 1e6).expect("valid shapes");
    let model = CollisionModel::new(&arm, &split.spheres, 0.0).with_solids(split.solids);
    let bound = MotionBound::new(&arm);
    let (start, goal) = (joints(&shelf["start"]), joints(&shelf["goal"]));
    // An edge of RRT-Connect's size (0.6 rad) ending at the goal, inside the compartment.
    let norm = start.iter().zip(&goal).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
    let near: Vec<f64> = goal.iter().zip(&start).map(|(g, s)| g + 0.6 / norm * (s - g)).collect();
    let mut group = c.benchmark_group("arm_hot_loop");
    let (mut pts, mut clear) = (Vec::new(), Clearances::default());
    group.bench_function("config_clearance_shelf", |b| {
        b.iter(|| {
            model.clearances_into(&goal, &mut pts, &mut clear);
            clear.min()
        })
    });
    let mut scratch = Scratch::default();
    group.bench_function("edge_certificate_shelf", |b| {
        b.iter(|| certify_edge(&model, &bound, &near, &goal, &mut scratch))
    });
    group.finish();
}

criterion_group!(benches, hot_loop, narrow_plans);
criterion_main!(benches);
