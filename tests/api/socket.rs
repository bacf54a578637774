//! Over a real loopback socket: Server-Sent Events, cancel, and a client that hangs up.

use crate::api_support;

use std::time::{Duration, Instant};

use futures_util::StreamExt;
use serde_json::{Value, json};

use api_support::{config, long_plan, quick_plan, spawn_server};

/// Reads events (`(name, data)`) from an SSE response until it ends or `until` says stop.
async fn read_events(response: reqwest::Response, mut until: impl FnMut(&str, &Value) -> bool) -> Vec<(String, Value)> {
    let mut stream = response.bytes_stream();
    let mut buffer = String::new();
    let mut events = Vec::new();
    while let Some(chunk) = stream.next().await {
        buffer.push_str(&String::from_utf8_lossy(&chunk.expect("the stream reads")));
        while let Some(end) = buffer.find("\n\n") {
            let block: String = buffer.drain(..end + 2).collect();
            let name = block.lines().find_map(|l| l.strip_prefix("event: ")).unwrap_or("").to_owned();
            let data = block.lines().find_map(|l| l.strip_prefix("data: ")).unwrap_or("null");
            let data: Value = serde_json::from_str(data).unwrap_or(Value::Null);
            if name.is_empty() {
                continue;
            }
            let stop = until(&name, &data);
            events.push((name, data));
            if stop {
                return events;
            }
        }
    }
    events
}

async fn submit(client: &reqwest::Client, base: &str, body: &Value) -> String {
    let answer: Value =
        client.post(format!("{base}/v1/jobs")).json(body).send().await.expect("sent").json().await.expect("JSON");
    answer["id"].as_str().expect("an id").to_owned()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn events_stream_progress_then_the_result_and_end() {
    let (base, _state) = spawn_server(config(1, 2)).await;
    let client = reqwest::Client::new();
    let mut body = quick_plan("paper/four", 4);
    body["iterations"] = json!(400);
    let id = submit(&client, &base, &body).await;
    let response = client.get(format!("{base}/v1/jobs/{id}/events")).send().await.expect("sent");
    assert_eq!(response.status(), 200);
    assert_eq!(response.headers()["content-type"], "text/event-stream");
    let events = tokio::time::timeout(Duration::from_secs(60), read_events(response, |_, _| false))
        .await
        .expect("the stream ends");
    let (last, body) = events.last().expect("at least the final event");
    assert_eq!(last, "succeeded");
    assert_eq!(body["result"]["path"]["collision_free"], json!(true));
    let iterations: Vec<u64> = events
        .iter()
        .filter(|(n, _)| n == "progress")
        .filter_map(|(_, d)| d["progress"]["iteration"].as_u64())
        .collect();
    assert!(iterations.windows(2).all(|w| w[0] <= w[1]), "progress never goes back: {iterations:?}");
    assert!(events.iter().all(|(n, _)| n == "progress" || n == "succeeded"));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn delete_stops_a_running_job_within_an_iteration_and_the_stream_says_cancelled() {
    let (base, _state) = spawn_server(config(1, 2)).await;
    let client = reqwest::Client::new();
    let id = submit(&client, &base, &long_plan()).await;
    let response = client.get(format!("{base}/v1/jobs/{id}/events")).send().await.expect("sent");
    let running = read_events(response, |_, d| d["progress"]["iteration"].as_u64().is_some_and(|i| i >= 2)).await;
    let seen = running.last().and_then(|(_, d)| d["progress"]["iteration"].as_u64()).expect("progress arrived");
    let response = client.get(format!("{base}/v1/jobs/{id}/events")).send().await.expect("sent");
    let started = Instant::now();
    let delete = client.delete(format!("{base}/v1/jobs/{id}")).send().await.expect("sent");
    assert_eq!(delete.status(), 202);
    let events = tokio::time::timeout(Duration::from_secs(10), read_events(response, |_, _| false))
        .await
        .expect("the stream ends");
    let (last, body) = events.last().expect("a final event");
    assert_eq!(last, "cancelled");
    assert_eq!(body["error"]["code"], json!("CANCELLED"));
    let stopped_at = body["progress"]["iteration"].as_u64().expect("progress kept");
    assert!(stopped_at >= seen && stopped_at < 20_000, "stopped at iteration {stopped_at} of 20000");
    assert!(started.elapsed() < Duration::from_secs(5), "cancel took {:?}", started.elapsed());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_hangs_up_cancels_its_synchronous_plan() {
    let (base, state) = spawn_server(config(1, 2)).await;
    let client = reqwest::Client::builder().timeout(Duration::from_millis(400)).build().expect("client");
    let outcome = client.post(format!("{base}/v1/plan")).json(&long_plan()).send().await;
    assert!(outcome.is_err_and(|e| e.is_timeout()), "the long plan cannot be done in 400 ms");
    let end = Instant::now() + Duration::from_secs(5);
    while state.jobs.pool().stats().busy > 0 {
        assert!(Instant::now() < end, "the worker still runs the abandoned plan");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
}
