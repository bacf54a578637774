//! A bounded burst on loopback: with W workers and a queue of Q, 10 × (W + Q) job submissions
//! at once. Every `202` job finishes, the rest get `429`, nothing is lost.

use crate::api_support;

use std::time::{Duration, Instant};

use serde_json::{Value, json};

use api_support::{config, spawn_server};

const WORKERS: usize = 2;
const QUEUE: usize = 3;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_burst_of_ten_times_capacity_is_accepted_or_refused_and_nothing_is_lost() {
    let (base, state) = spawn_server(config(WORKERS, QUEUE)).await;
    let client = reqwest::Client::new();
    let body = json!({ "scenario": "paper/four", "population": 50, "iterations": 200 });
    let burst = 10 * (WORKERS + QUEUE);
    let sends = (0..burst).map(|seed| {
        let (client, url) = (client.clone(), format!("{base}/v1/jobs"));
        let mut body = body.clone();
        body["seed"] = json!(seed);
        tokio::spawn(async move {
            let response = client.post(url).json(&body).send().await.expect("sent");
            let status = response.status().as_u16();
            let retry = response.headers().get("retry-after").is_some();
            (status, retry, response.json::<Value>().await.expect("JSON"))
        })
    });
    let answers: Vec<(u16, bool, Value)> =
        futures_util::future::join_all(sends).await.into_iter().map(|r| r.expect("task ends")).collect();
    let accepted: Vec<String> = answers
        .iter()
        .filter(|(s, _, _)| *s == 202)
        .map(|(_, _, b)| b["id"].as_str().expect("id").to_owned())
        .collect();
    let refused =
        answers.iter().filter(|(s, retry, b)| *s == 429 && *retry && b["error"]["code"] == "OVERLOADED").count();
    assert_eq!(accepted.len() + refused, burst, "every answer is a 202 or a 429 OVERLOADED: {answers:?}");
    assert!(accepted.len() >= WORKERS + QUEUE, "the first W + Q always fit, accepted {}", accepted.len());
    assert!(refused > 0, "a burst of 10 × capacity overflows");
    let end = Instant::now() + Duration::from_secs(120);
    for id in &accepted {
        loop {
            let job: Value =
                client.get(format!("{base}/v1/jobs/{id}")).send().await.expect("sent").json().await.expect("JSON");
            if job["status"] == "succeeded" {
                break;
            }
            assert!(["queued", "running"].contains(&job["status"].as_str().unwrap_or("")), "job {id}: {job}");
            assert!(Instant::now() < end, "job {id} did not finish in time");
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }
    let page: Value =
        client.get(format!("{base}/v1/jobs?limit=100")).send().await.expect("sent").json().await.expect("JSON");
    assert_eq!(page["total"], json!(accepted.len()), "the store holds exactly the accepted jobs");
    assert_eq!(state.metrics.requests_with("/v1/jobs", 429), refused as u64);
}
