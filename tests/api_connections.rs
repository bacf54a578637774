//! Connection limits over raw loopback sockets: a client that stops mid-headers or idles on a
//! kept-alive connection is closed after the header timeout, connections beyond the cap are
//! closed at once (and counted), and a half-closed request still gets its answer. Bounded: a
//! handful of sockets, every wait under 10 s.

mod api_support;

use std::time::{Duration, Instant};

use eyrie::api::AppState;
use eyrie::api::http::server::{self, ConnectionLimits, Server};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

use api_support::config;

const HEALTHZ: &[u8] = b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";

async fn start(limits: ConnectionLimits) -> (std::net::SocketAddr, AppState, Server) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.expect("a free loopback port");
    let addr = listener.local_addr().expect("bound");
    let state = AppState::new(config(1, 2));
    let server = server::spawn(listener, eyrie::app(state.clone()), limits, state.metrics.clone());
    (addr, state, server)
}

/// Reads until the peer closes; the bytes read, or `None` when it stays open past `within`.
async fn read_to_close(stream: &mut TcpStream, within: Duration) -> Option<Vec<u8>> {
    let mut out = Vec::new();
    tokio::time::timeout(within, async {
        let mut buf = [0u8; 4096];
        loop {
            match stream.read(&mut buf).await {
                Ok(0) | Err(_) => return,
                Ok(n) => out.extend_from_slice(&buf[..n]),
            }
        }
    })
    .await
    .ok()
    .map(|()| out)
}

/// Reads one answer's head and body (`Content-Length` bodies only).
async fn read_answer(stream: &mut TcpStream) -> String {
    let mut out = Vec::new();
    let mut buf = [0u8; 4096];
    let end = Instant::now() + Duration::from_secs(5);
    loop {
        let text = String::from_utf8_lossy(&out).into_owned();
        if let Some(head_end) = text.find("\r\n\r\n") {
            let length = text[..head_end]
                .lines()
                .find_map(|l| l.to_ascii_lowercase().strip_prefix("content-length:").map(|v| v.trim().to_owned()))
                .and_then(|v| v.parse::<usize>().ok())
                .unwrap_or(0);
            if out.len() >= head_end + 4 + length {
                return text;
            }
        }
        assert!(Instant::now() < end, "no complete answer within 5 s: {text:?}");
        let n = tokio::time::timeout(Duration::from_secs(5), stream.read(&mut buf))
            .await
            .expect("the answer arrives")
            .expect("reads");
        assert!(n > 0, "closed before the answer was complete: {:?}", String::from_utf8_lossy(&out));
        out.extend_from_slice(&buf[..n]);
    }
}

fn limits(header_timeout: Duration, max_connections: usize) -> ConnectionLimits {
    ConnectionLimits { header_timeout, max_connections, ..ConnectionLimits::default() }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_stops_mid_headers_is_closed_after_the_header_timeout() {
    let (addr, _state, _server) = start(limits(Duration::from_millis(500), 16)).await;
    let mut stream = TcpStream::connect(addr).await.expect("connects");
    stream.write_all(b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ").await.expect("writes");
    let started = Instant::now();
    let closed = read_to_close(&mut stream, Duration::from_secs(5)).await;
    assert!(closed.is_some(), "a half-sent request head keeps its connection open past 5 s");
    assert!(started.elapsed() >= Duration::from_millis(400), "closed before the timeout: {:?}", started.elapsed());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_idle_keep_alive_connection_is_closed_after_the_header_timeout() {
    let (addr, _state, _server) = start(limits(Duration::from_millis(500), 16)).await;
    let mut stream = TcpStream::connect(addr).await.expect("connects");
    stream.write_all(HEALTHZ).await.expect("writes");
    let answer = read_answer(&mut stream).await;
    assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
    // Kept alive: a second request on the same connection is answered.
    stream.write_all(HEALTHZ).await.expect("writes");
    assert!(read_answer(&mut stream).await.starts_with("HTTP/1.1 200"));
    let closed = read_to_close(&mut stream, Duration::from_secs(5)).await;
    assert!(closed.is_some_and(|rest| rest.is_empty()), "an idle keep-alive connection stays open past 5 s");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn connections_beyond_the_cap_are_closed_at_once_and_counted() {
    let (addr, state, server) = start(limits(Duration::from_secs(10), 3)).await;
    let mut held = Vec::new();
    for _ in 0..3 {
        let mut s = TcpStream::connect(addr).await.expect("connects");
        s.write_all(HEALTHZ).await.expect("writes");
        assert!(read_answer(&mut s).await.starts_with("HTTP/1.1 200"));
        held.push(s);
    }
    assert_eq!(server.open_connections(), 3);
    let mut extra = TcpStream::connect(addr).await.expect("the kernel accepts");
    let _ = extra.write_all(HEALTHZ).await;
    let rest = read_to_close(&mut extra, Duration::from_secs(5)).await;
    assert!(rest.is_some_and(|r| r.is_empty()), "the fourth connection was served despite the cap of 3");
    assert_eq!(state.metrics.connections_refused(), 1);
    drop(held);
    // The slots come back once the held connections close.
    let end = Instant::now() + Duration::from_secs(5);
    while server.open_connections() > 0 {
        assert!(Instant::now() < end, "closed connections still hold their slots");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    let mut again = TcpStream::connect(addr).await.expect("connects");
    again.write_all(HEALTHZ).await.expect("writes");
    assert!(read_answer(&mut again).await.starts_with("HTTP/1.1 200"));
    let metrics = reqwest::get(format!("http://{addr}/metrics")).await.expect("sent").text().await.expect("text");
    assert!(metrics.contains("eyrie_connections_refused_total 1"), "{metrics}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_half_closed_request_still_gets_its_answer() {
    let (addr, _state, _server) = start(limits(Duration::from_secs(5), 16)).await;
    let mut stream = TcpStream::connect(addr).await.expect("connects");
    stream.write_all(b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n").await.expect("writes");
    stream.shutdown().await.expect("half-closes");
    let answer = read_to_close(&mut stream, Duration::from_secs(5)).await.expect("answered and closed");
    let text = String::from_utf8_lossy(&answer);
    assert!(text.starts_with("HTTP/1.1 200"), "{text:?}");
}
