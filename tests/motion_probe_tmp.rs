use eyrie::kinematics::ArmSpec;
use eyrie::motion::arm_plan::{plan_arm, ArmSettings};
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
        let settings = ArmSettings { algorithm: alg, population: 50, iterations: 200, waypoints: 3, seed: 0, deadline: None, refine: true };
        let t = std::time::Instant::now();
        let r = plan_arm(&arm, &model, &start, &goal, &settings, &mut RunControl::none());
        let ms = t.elapsed().as_secs_f64() * 1e3;
        match r {
            Ok(p) => println!("{alg} {} ok {:.1} ms evals {} iters {} wp {} -> {} clr {:.1} len {:.0}", s.name, ms, p.evaluations, p.curve.len(), p.optimizer_joints.len(), p.joints.len(), p.min_clearance, p.optimizer_score.length),
            Err(e) => println!("{alg} {} ERR {:.1} ms {e}", s.name, ms),
        }
    }
    }
}
