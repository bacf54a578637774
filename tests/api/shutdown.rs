//! The binary's shutdown on loopback: while draining `/readyz` answers 503, an open event stream
//! gets its final event, the exit code says whether work was cancelled, and a second signal
//! stops at once. `serve` refuses to start with zero limits. Every process started here is
//! stopped by its PID; every wait is bounded.

use std::net::TcpListener;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0").expect("a free port").local_addr().expect("bound").port()
}

/// Stops the child by PID when dropped (a failing test must not leave it running).
struct Server {
    child: Child,
    base: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Server {
    fn start(extra: &[&str]) -> Self {
        let port = free_port();
        let bind = format!("127.0.0.1:{port}");
        let child = Command::new(env!("CARGO_BIN_EXE_eyrie"))
            .args(["serve", "--bind", &bind, "--workers", "1"])
            .args(extra)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("the binary starts");
        Self { child, base: format!("http://{bind}") }
    }

    fn signal(&self, name: &str) {
        let status = Command::new("kill").args(["-s", name, &self.child.id().to_string()]).status().expect("kill runs");
        assert!(status.success());
    }

    fn wait_exit(&mut self, within: Duration) -> ExitStatus {
        let end = Instant::now() + within;
        loop {
            if let Some(status) = self.child.try_wait().expect("waits") {
                return status;
            }
            assert!(Instant::now() < end, "the server did not exit within {within:?}");
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

async fn wait_healthy(client: &reqwest::Client, base: &str) {
    let end = Instant::now() + Duration::from_secs(20);
    while client.get(format!("{base}/healthz")).send().await.is_err() {
        assert!(Instant::now() < end, "the server never answered /healthz");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

async fn submit_long(client: &reqwest::Client, base: &str) -> String {
    let body = json!({ "scenario": "paper/four", "population": 200, "iterations": 20000, "waypoints": 64 });
    let answer: Value =
        client.post(format!("{base}/v1/jobs")).json(&body).send().await.expect("sent").json().await.expect("JSON");
    answer["id"].as_str().expect("an id").to_owned()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn draining_keeps_readyz_at_503_ends_streams_with_their_final_event_and_exits_non_zero() {
    let mut server = Server::start(&["--shutdown-grace-secs", "2"]);
    let client = reqwest::Client::new();
    wait_healthy(&client, &server.base).await;
    let id = submit_long(&client, &server.base).await;
    let stream = client.get(format!("{}/v1/jobs/{id}/events", server.base)).send().await.expect("sent");
    assert_eq!(stream.status(), 200);
    server.signal("TERM");
    tokio::time::sleep(Duration::from_millis(300)).await;
    let ready = client.get(format!("{}/readyz", server.base)).send().await.expect("still listening while draining");
    assert_eq!(ready.status(), 503);
    let text =
        tokio::time::timeout(Duration::from_secs(15), stream.text()).await.expect("the stream ends").expect("reads");
    let last = text.lines().rev().find_map(|l| l.strip_prefix("event: "));
    assert_eq!(
        last,
        Some("cancelled"),
        "the stream ended without its final event: {}",
        &text[text.len().saturating_sub(300)..]
    );
    let status = server.wait_exit(Duration::from_secs(15));
    assert_eq!(status.code(), Some(3), "work was cancelled, so the exit code says so");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_clean_drain_exits_zero_and_a_second_signal_stops_at_once() {
    let mut clean = Server::start(&["--shutdown-grace-secs", "5"]);
    let client = reqwest::Client::new();
    wait_healthy(&client, &clean.base).await;
    clean.signal("TERM");
    assert_eq!(clean.wait_exit(Duration::from_secs(15)).code(), Some(0));

    let mut forced = Server::start(&["--shutdown-grace-secs", "60"]);
    wait_healthy(&client, &forced.base).await;
    submit_long(&client, &forced.base).await;
    forced.signal("TERM");
    tokio::time::sleep(Duration::from_millis(300)).await;
    let started = Instant::now();
    forced.signal("INT");
    assert_eq!(forced.wait_exit(Duration::from_secs(10)).code(), Some(4));
    assert!(started.elapsed() < Duration::from_secs(10));
}

#[test]
fn serve_refuses_zero_limits_and_a_default_deadline_above_the_maximum() {
    let cases: [&[&str]; 5] = [
        &["--max-deadline-ms", "0"],
        &["--default-deadline-ms", "0"],
        &["--max-body-bytes", "0"],
        &["--job-ttl-secs", "0"],
        &["--default-deadline-ms", "200000", "--max-deadline-ms", "100000"],
    ];
    for args in cases {
        let out = Command::new(env!("CARGO_BIN_EXE_eyrie"))
            .args(["serve", "--bind", &format!("127.0.0.1:{}", free_port())])
            .args(args)
            .stdin(Stdio::null())
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(2), "{args:?} started");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(args[args.len() - 2]) || stderr.contains(args[0]), "{args:?}: {stderr}");
    }
}
