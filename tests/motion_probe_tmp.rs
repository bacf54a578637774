use eyrie::kinematics::ArmSpec;
use eyrie::motion::arm_plan::{ArmSettings, plan_arm};
use eyrie::motion::collision::CollisionModel;
use eyrie::planning::{Algorithm, RunControl};

#[test]
fn probe() {
    for alg in [Algorithm::Igeo] {
        for s in eyrie::scenarios::with_prefix("arm/") {
            let mut arm = ArmSpec::paper();
            arm.link_radius = s.link_radius.unwrap();
            let model = CollisionModel::new(&arm, &s.obstacles, 0.0);
            let start = s.start.joints.clone().unwrap();
            let goal = s.goal.joints.clone().unwrap();
            println!("{} start {:?} goal {:?}", s.name, model.closest_contact(&start), model.closest_contact(&goal));
            let settings = ArmSettings {
                algorithm: alg,
                population: 50,
                iterations: 200,
                waypoints: 3,
                seed: 0,
                deadline: None,
                refine: true,
            };
            let t = std::time::Instant::now();
            let r = plan_arm(&arm, &model, &start, &goal, &settings, &mut RunControl::none());
            let ms = t.elapsed().as_secs_f64() * 1e3;
            match r {
                Ok(p) => println!(
                    "{alg} {} ok {:.1} ms evals {} iters {} wp {} -> {} clr {:.1} len {:.0}",
                    s.name,
                    ms,
                    p.evaluations,
                    p.curve.len(),
                    p.optimizer_joints.len(),
                    p.joints.len(),
                    p.min_clearance,
                    p.optimizer_score.length
                ),
                Err(e) => println!("{alg} {} ERR {:.1} ms {e}", s.name, ms),
            }
        }
    }
}

#[test]
fn micro() {
    use eyrie::motion::certificate::MotionBound;
    use eyrie::motion::arm_objective::ArmObjective;
    use eyrie::planning::Objective;
    let s = eyrie::scenarios::find("arm/a7").unwrap();
    let arm = ArmSpec::paper();
    let model = CollisionModel::new(&arm, &s.obstacles, 0.0);
    let bound = MotionBound::new(&arm);
    let start = s.start.joints.clone().unwrap();
    let goal = s.goal.joints.clone().unwrap();
    let mut pts = Vec::new();
    let mut c = eyrie::motion::collision::Clearances::default();
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for k in 0..100000 { let mut q = start.clone(); q[0] += k as f64 * 1e-6; model.clearances_into(&q, &mut pts, &mut c); acc += c.capsule[2]; }
    println!("clearances_into {:.1} ns {acc}", t.elapsed().as_nanos() as f64 / 1e5);
    let obj = ArmObjective::new(&arm, &model, &bound, &start, &goal, 3);
    let x: Vec<f64> = obj.lower().iter().zip(obj.upper()).map(|(a,b)| 0.5*(a+b)).collect();
    let t = std::time::Instant::now();
    for _ in 0..10000 { acc += obj.value(&x); }
    println!("value {:.1} ns {acc}", t.elapsed().as_nanos() as f64 / 1e4);
}

#[test]
fn micro2() {
    let s = eyrie::scenarios::find("arm/a7").unwrap();
    let arm = ArmSpec::paper();
    let model = CollisionModel::new(&arm, &s.obstacles, 0.0);
    let start = s.start.joints.clone().unwrap();
    let mut pts = Vec::new();
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for k in 0..100000 { let mut q = start.clone(); q[0] += k as f64 * 1e-6; model.polyline_into(&q, &mut pts); acc += pts[5].x; }
    println!("polyline_into {:.1} ns {acc}", t.elapsed().as_nanos() as f64 / 1e5);
    let t = std::time::Instant::now();
    for k in 0..100000 { let mut q = start.clone(); q[0] += k as f64 * 1e-6; acc += eyrie::kinematics::link_polyline(&arm, &q)[5].x; }
    println!("link_polyline {:.1} ns {acc}", t.elapsed().as_nanos() as f64 / 1e5);
}
