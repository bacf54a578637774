//! HTTP benchmarks over a real loopback socket: (1) throughput of the default paper request
//! (`{"scenario": "paper/four"}`: IGEO, 50 × 200, 3 waypoints) against the ideal
//! workers ÷ single-run time, and (2) the latency of `429 OVERLOADED` answers while every worker
//! is busy and the queue is full (median from criterion, p99 printed), and (3) the latency of
//! the cheap calls (FK, closed-form IK) while every worker runs a long plan, through the real
//! accept loop (median from criterion, p50/p95/p99 printed). `cargo bench --bench http`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use eyrie::api::{AppState, ServiceConfig};
use eyrie::optimize::RunControl;
use eyrie::pipeline::PlanRequest;
use serde_json::{Value, json};

fn paper_request() -> Value {
    json!({ "scenario": "paper/four" })
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_multi_thread().enable_all().build().expect("a runtime")
}

async fn serve(config: ServiceConfig) -> (String, AppState) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.expect("a free port");
    let base = format!("http://{}", listener.local_addr().expect("bound"));
    let state = AppState::new(config);
    let app = eyrie::app(state.clone());
    tokio::spawn(async move { axum::serve(listener, app).await.expect("serves") });
    (base, state)
}

/// Median wall-clock time (s) of one in-process plan of the paper request.
fn single_run_seconds(request: &PlanRequest, runs: usize) -> f64 {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            let result = eyrie::pipeline::execute::execute(request, &mut RunControl::none());
            black_box(result.is_ok());
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

/// Sends `n` plan requests, `concurrency` at a time; returns (plans per second, all 200).
async fn throughput(client: &reqwest::Client, base: &str, n: usize, concurrency: usize) -> (f64, bool) {
    let started = Instant::now();
    let url = format!("{base}/v1/plan");
    let oks = futures_util::future::join_all((0..concurrency).map(|worker| {
        let (client, url) = (client.clone(), url.clone());
        async move {
            let mut ok = true;
            for _ in (worker..n).step_by(concurrency) {
                let response = client.post(&url).json(&paper_request()).send().await.expect("sent");
                ok &= response.status() == 200;
                black_box(response.bytes().await.expect("read"));
            }
            ok
        }
    }))
    .await;
    (n as f64 / started.elapsed().as_secs_f64(), oks.into_iter().all(|ok| ok))
}

fn http_throughput(c: &mut Criterion) {
    let rt = runtime();
    let workers = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let (base, _state) = rt.block_on(serve(ServiceConfig { workers, queue: 256, ..ServiceConfig::default() }));
    let client = reqwest::Client::new();
    let request: PlanRequest = serde_json::from_value(paper_request()).expect("valid request");
    let single = single_run_seconds(&request, 21);
    let ideal = workers as f64 / single;
    let (measured, all_ok) = rt.block_on(throughput(&client, &base, 40 * workers, 2 * workers));
    eprintln!(
        "http/throughput: single run {:.2} ms, {workers} workers, ideal {ideal:.1} plans/s, measured {measured:.1} plans/s \
         = {:.0}% of ideal (all 200: {all_ok})",
        single * 1e3,
        100.0 * measured / ideal
    );
    let mut group = c.benchmark_group("http");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    group.bench_function("single_run_in_process", |b| {
        b.iter(|| eyrie::pipeline::execute::execute(black_box(&request), &mut RunControl::none()).is_ok())
    });
    group.bench_function(format!("plan_batch_of_{}_over_http", 4 * workers), |b| {
        b.iter(|| rt.block_on(throughput(&client, &base, 4 * workers, 2 * workers)))
    });
    group.finish();
}

fn overload_latency(c: &mut Criterion) {
    let rt = runtime();
    let workers = 1;
    let (base, state) = rt.block_on(serve(ServiceConfig { workers, queue: 0, ..ServiceConfig::default() }));
    let client = reqwest::Client::new();
    // Occupy the only worker with a task that waits on a gate, so every plan request is refused.
    let (gate, wait) = std::sync::mpsc::channel::<()>();
    let occupy = Box::new(move || {
        let _ = wait.recv();
    });
    state.jobs.pool().try_submit(std::sync::Arc::default(), occupy).expect("an idle pool takes a task");
    while state.jobs.pool().stats().busy < workers {
        std::thread::sleep(Duration::from_millis(5));
    }
    let url = format!("{base}/v1/plan");
    let one = || async {
        let t = Instant::now();
        let response = client.post(&url).json(&paper_request()).send().await.expect("sent");
        assert_eq!(response.status(), 429, "the pool is full");
        black_box(response.bytes().await.expect("read"));
        t.elapsed()
    };
    let mut samples: Vec<Duration> = rt.block_on(async {
        let mut v = Vec::with_capacity(2000);
        for _ in 0..2000 {
            v.push(one().await);
        }
        v
    });
    samples.sort();
    let pct = |p: f64| samples[((samples.len() as f64 * p) as usize).min(samples.len() - 1)].as_secs_f64() * 1e6;
    eprintln!(
        "http/overloaded_429: {} answers, p50 {:.0} µs, p99 {:.0} µs, max {:.0} µs",
        samples.len(),
        pct(0.5),
        pct(0.99),
        pct(1.0)
    );
    let mut group = c.benchmark_group("http");
    group.bench_function("overloaded_429", |b| b.iter(|| rt.block_on(one())));
    group.finish();
    drop(gate);
}

/// Percentiles (µs) of `samples`, sorted in place.
fn percentiles(samples: &mut [Duration], ps: &[f64]) -> Vec<f64> {
    samples.sort();
    let at = |p: f64| samples[((samples.len() as f64 * p) as usize).min(samples.len() - 1)].as_secs_f64() * 1e6;
    ps.iter().map(|&p| at(p)).collect()
}

fn cheap_calls_under_load(c: &mut Criterion) {
    let rt = runtime();
    let workers = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let (base, state) = rt.block_on(async {
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.expect("a free port");
        let base = format!("http://{}", listener.local_addr().expect("bound"));
        let state = AppState::new(ServiceConfig { workers, queue: 64, ..ServiceConfig::default() });
        let server = eyrie::api::http::server::spawn(
            listener,
            eyrie::app(state.clone()),
            eyrie::api::http::server::ConnectionLimits::default(),
            state.metrics.clone(),
        );
        std::mem::forget(server);
        (base, state)
    });
    let client = reqwest::Client::new();
    // Saturate: every worker runs a long plan (as a job) and as many wait in the queue.
    let long = json!({ "scenario": "paper/four", "population": 200, "iterations": 20000 });
    let jobs: Vec<String> = rt.block_on(async {
        let mut ids = Vec::new();
        for _ in 0..2 * workers {
            let job: Value = client
                .post(format!("{base}/v1/jobs"))
                .json(&long)
                .send()
                .await
                .expect("sent")
                .json()
                .await
                .expect("JSON");
            ids.push(job["id"].as_str().expect("an id").to_owned());
        }
        ids
    });
    while state.jobs.pool().stats().busy < workers {
        std::thread::sleep(Duration::from_millis(5));
    }
    let fk_url = format!("{base}/v1/kinematics/fk");
    let ik_url = format!("{base}/v1/kinematics/ik");
    let fk_body = json!({ "arm": "ur5", "joints": [0.3, -1.2, 1.4, -0.5, 1.1, 0.2] });
    let pose: Value = rt.block_on(async {
        let fk: Value = client.post(&fk_url).json(&fk_body).send().await.expect("sent").json().await.expect("JSON");
        fk["pose"].clone()
    });
    let ik_body = json!({ "arm": "ur5", "method": "analytic",
        "pose": { "position": pose["position"], "quaternion": pose["quaternion"] } });
    let call = |url: &str, body: &Value| {
        let (client, url, body) = (client.clone(), url.to_owned(), body.clone());
        async move {
            let t = Instant::now();
            let response = client.post(&url).json(&body).send().await.expect("sent");
            assert_eq!(response.status(), 200, "a cheap call failed under load");
            black_box(response.bytes().await.expect("read"));
            t.elapsed()
        }
    };
    for (name, url, body) in [("fk", &fk_url, &fk_body), ("ik_closed_form", &ik_url, &ik_body)] {
        let mut samples: Vec<Duration> = rt.block_on(async {
            let mut v = Vec::with_capacity(1000);
            for _ in 0..1000 {
                v.push(call(url, body).await);
            }
            v
        });
        let busy = state.jobs.pool().stats().busy;
        let p = percentiles(&mut samples, &[0.5, 0.95, 0.99, 1.0]);
        eprintln!(
            "http/{name}_while_saturated: {} calls, {busy} of {workers} workers busy, p50 {:.0} µs, p95 {:.0} µs, \
             p99 {:.0} µs, max {:.0} µs",
            samples.len(),
            p[0],
            p[1],
            p[2],
            p[3]
        );
        let mut group = c.benchmark_group("http");
        group.bench_function(format!("{name}_while_saturated"), |b| b.iter(|| rt.block_on(call(url, body))));
        group.finish();
    }
    rt.block_on(async {
        for id in jobs {
            let _ = client.delete(format!("{base}/v1/jobs/{id}")).send().await;
        }
    });
}

criterion_group!(benches, http_throughput, overload_latency, cheap_calls_under_load);
criterion_main!(benches);
