//! The Table 2 runner through its public API: determinism whatever the thread count, replay of a
//! run as a plan request, cancellation and spec validation.

use std::sync::atomic::{AtomicBool, Ordering};

use eyrie::benchmark::{BenchReport, BenchRow, BenchSpec, run_bench};
use eyrie::optimize::{Algorithm, RunControl};
use eyrie::pipeline::{PlanError, PlanRequest, execute};

fn small(scenarios: &[&str], algorithms: &[Algorithm], runs: usize) -> BenchSpec {
    BenchSpec {
        scenarios: scenarios.iter().map(|s| s.to_string()).collect(),
        algorithms: algorithms.to_vec(),
        runs,
        population: 20,
        iterations: 40,
        ..BenchSpec::default()
    }
}

fn in_pool(threads: usize, spec: &BenchSpec) -> BenchReport {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| run_bench(spec, None, &|_| {})).unwrap()
}

/// The rows with the timing column cleared (the only thing allowed to vary).
fn untimed(rows: &[BenchRow]) -> Vec<BenchRow> {
    rows.iter().cloned().map(|r| BenchRow { mean_ms: 0.0, ..r }).collect()
}

#[test]
fn the_table_is_the_same_on_one_thread_and_on_three() {
    let spec = small(&["paper/two", "paper/four"], &Algorithm::ALL, 3);
    let one = in_pool(1, &spec);
    let three = in_pool(3, &spec);
    assert_eq!(untimed(&one.rows), untimed(&three.rows));
    assert_eq!(one.curves, three.curves);
    assert_eq!(one.rows.len(), 2 * 6);
    let order: Vec<(&str, Algorithm)> = one.rows.iter().map(|r| (r.scenario.as_str(), r.algorithm)).collect();
    assert_eq!(order[0], ("paper/two", Algorithm::Igeo));
    assert_eq!(order[11], ("paper/four", Algorithm::Pso));
    for (row, curve) in one.rows.iter().zip(&one.curves) {
        assert_eq!((row.scenario.as_str(), row.algorithm), (curve.scenario.as_str(), curve.algorithm));
        assert_eq!(curve.mean.len(), 40);
        assert!(curve.best.iter().zip(&curve.mean).zip(&curve.worst).all(|((b, m), w)| b <= m && m <= w));
    }
}

#[test]
fn a_run_replays_as_a_plan_request_with_its_seed() {
    for algorithm in [Algorithm::De, Algorithm::Pso] {
        let spec = BenchSpec { seed: 7, ..small(&["paper/one"], &[algorithm], 1) };
        let row = &in_pool(2, &spec).rows[0];
        let request = PlanRequest {
            scenario: Some("paper/one".into()),
            algorithm,
            population: 20,
            iterations: 40,
            seed: 7,
            ..PlanRequest::default()
        };
        match execute(&request, &mut RunControl::none()) {
            Ok(result) => {
                assert_eq!(result.fitness, row.best, "{algorithm}");
                assert_eq!(result.optimizer_path.length, row.mean_length, "{algorithm}");
                assert_eq!(row.success_rate, 1.0);
            }
            Err(PlanError::PlanningFailed { .. }) => assert_eq!(row.success_rate, 0.0, "{algorithm}"),
            Err(e) => panic!("{algorithm}: {e}"),
        }
    }
}

#[test]
fn a_raised_flag_cancels_the_bench() {
    let spec = small(&["paper/one"], &[Algorithm::Sa, Algorithm::Ga], 4);
    let flag = AtomicBool::new(true);
    assert_eq!(run_bench(&spec, Some(&flag), &|_| {}), Err(PlanError::Cancelled));
    let flag = AtomicBool::new(false);
    let result = run_bench(&spec, Some(&flag), &|p| {
        assert!(p.completed >= 1 && p.completed <= p.total && p.total == 8);
        flag.store(true, Ordering::Relaxed);
    });
    assert_eq!(result, Err(PlanError::Cancelled));
}

#[test]
fn progress_counts_every_run_once() {
    let spec = small(&["paper/one"], &[Algorithm::Pso], 5);
    let seen = std::sync::Mutex::new(Vec::new());
    run_bench(&spec, None, &|p| seen.lock().unwrap().push(p.completed)).unwrap();
    let mut seen = seen.into_inner().unwrap();
    seen.sort_unstable();
    assert_eq!(seen, vec![1, 2, 3, 4, 5]);
}

#[test]
fn a_bad_spec_names_its_field() {
    let field = |spec: BenchSpec| run_bench(&spec, None, &|_| {}).unwrap_err().field().map(str::to_owned);
    let base = small(&["paper/one"], &[Algorithm::De], 2);
    assert_eq!(field(BenchSpec { runs: 0, ..base.clone() }).as_deref(), Some("runs"));
    assert_eq!(field(BenchSpec { runs: 101, ..base.clone() }).as_deref(), Some("runs"));
    assert_eq!(field(BenchSpec { waypoints: 65, ..base.clone() }).as_deref(), Some("waypoints"));
    assert_eq!(field(BenchSpec { population: 10_001, ..base.clone() }).as_deref(), Some("population"));
    assert_eq!(
        field(BenchSpec { scenarios: vec!["paper/five".into()], ..base.clone() }).as_deref(),
        Some("scenarios[0]")
    );
    let arm = eyrie::scenarios::with_prefix("arm/").next().unwrap().name.clone();
    assert_eq!(
        field(BenchSpec { scenarios: vec!["paper/one".into(), arm], ..base.clone() }).as_deref(),
        Some("scenarios[1]")
    );
    let twice = BenchSpec { algorithms: vec![Algorithm::De, Algorithm::De], ..base.clone() };
    assert_eq!(field(twice).as_deref(), Some("algorithms[1]"));
    assert_eq!(field(BenchSpec { algorithms: vec![], ..base }).as_deref(), Some("algorithms"));
    // 4 × 6 × 100 runs of 200 × 201 = 96,480,000 evaluations: over the bench cap.
    let huge = BenchSpec { runs: 100, iterations: 200, population: 200, ..BenchSpec::default() };
    assert!(huge.total_runs() as u64 * huge.evaluations_per_run() > eyrie::limits::MAX_BENCH_EVALUATIONS);
    assert_eq!(field(huge).as_deref(), Some("runs"));
}

#[test]
fn the_default_spec_is_the_papers_experiment() {
    let spec = BenchSpec::default();
    assert_eq!(spec.scenarios, ["paper/one", "paper/two", "paper/three", "paper/four"]);
    assert_eq!(spec.algorithms, Algorithm::ALL);
    assert_eq!((spec.runs, spec.population, spec.iterations, spec.waypoints), (30, 50, 200, 3));
    assert_eq!(spec.evaluations_per_run(), 50 * 201);
    let parsed: BenchSpec = serde_json::from_str(r#"{"runs": 5}"#).unwrap();
    assert_eq!(parsed, BenchSpec { runs: 5, ..BenchSpec::default() });
    assert!(serde_json::from_str::<BenchSpec>(r#"{"rnus": 5}"#).is_err());
}

#[test]
fn on_the_caller_every_run_happens_on_the_calling_thread_with_the_same_table() {
    use eyrie::benchmark::{Threads, run_bench_on};
    let spec = small(&["paper/two"], &[Algorithm::Pso, Algorithm::De], 3);
    let caller = std::thread::current().id();
    let threads = std::sync::Mutex::new(Vec::new());
    let report =
        run_bench_on(Threads::Caller, &spec, None, &|_| threads.lock().unwrap().push(std::thread::current().id()))
            .unwrap();
    let threads = threads.into_inner().unwrap();
    assert_eq!(threads.len(), 6);
    assert!(threads.iter().all(|&t| t == caller), "a run left the calling thread");
    assert_eq!(untimed(&report.rows), untimed(&in_pool(3, &spec).rows));
}

#[test]
fn a_passed_deadline_stops_the_bench_with_timed_out() {
    // 100 runs of 50 × 200 take seconds; 1 ms passes during the first run.
    let spec = BenchSpec { deadline_ms: Some(1), ..small(&["paper/four"], &[Algorithm::Igeo], 100) };
    let spec = BenchSpec { population: 50, iterations: 200, ..spec };
    assert_eq!(run_bench(&spec, None, &|_| {}), Err(PlanError::TimedOut { deadline_ms: 1 }));
    let zero = BenchSpec { deadline_ms: Some(0), ..spec };
    assert!(matches!(zero.validate(), Err(PlanError::InvalidRequest { ref field, .. }) if field == "deadline_ms"));
}
