#[test]
fn diag() {
    for s in eyrie::scenarios::with_prefix("arm/") {
        let request = eyrie::plan::PlanRequest { scenario: Some(s.name.clone()), ..Default::default() };
        let t = std::time::Instant::now();
        let r = eyrie::plan::execute(&request, &mut eyrie::planning::RunControl::none()).unwrap();
        println!("{} {:.1} ms evals {} iters {} wps {} -> {} dur {:.2}s pts {}", s.name, t.elapsed().as_secs_f64()*1e3, r.evaluations, r.convergence.len(), r.optimizer_path.points.len(), r.path.points.len(), r.trajectory.as_ref().unwrap().duration, r.trajectory.as_ref().unwrap().points.len());
    }
}
