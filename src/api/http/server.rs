//! The accept loop: every connection under a header-read timeout, an idle timeout (HTTP/1 and
//! HTTP/2: a connection with no request in flight for the header timeout is closed, an h2
//! client that only answers pings included), a body-read timeout, a bound on concurrent h2
//! streams and a cap on concurrent connections, so that slow or idle clients cannot exhaust
//! file descriptors or memory.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use axum::Router;
use hyper_util::rt::{TokioExecutor, TokioIo, TokioTimer};
use hyper_util::server::conn::auto;
use hyper_util::service::TowerToHyperService;
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{Semaphore, watch};
use tower::ServiceExt;

use super::idle::{Activity, hold_until_sent};
use super::metrics::Metrics;
use super::peer;
use crate::api::errors::http::{ErrorBodies, limit_uri};
use crate::limits::MAX_HEADER_BYTES;

/// Default time a client has to send a request's complete headers (s), counted from the
/// connection's start or from the end of the previous answer on a kept-alive connection.
pub const DEFAULT_HEADER_TIMEOUT_SECS: u64 = 10;
/// Default time a client has to send a request's whole body (s), counted from its headers.
pub const DEFAULT_BODY_TIMEOUT_SECS: u64 = 30;
/// Most concurrent HTTP/2 streams on one connection.
pub const MAX_H2_STREAMS: u32 = 64;
/// How long a connection closed for idleness may take to say goodbye (h2 `GOAWAY`).
const IDLE_CLOSE_GRACE: Duration = Duration::from_secs(1);
/// Default most concurrent connections; beyond that a new connection is closed at once.
pub const DEFAULT_MAX_CONNECTIONS: usize = 1024;
/// Pause after a failed `accept` (for example out of file descriptors), so the loop does not spin.
const ACCEPT_BACKOFF: Duration = Duration::from_millis(50);

/// Limits on connections.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConnectionLimits {
    /// Time to receive a request's headers: bounds slow clients and idle keep-alive connections.
    pub header_timeout: Duration,
    /// Most concurrent connections.
    pub max_connections: usize,
    /// Time to receive a request's whole body once its headers arrived (`408` after it).
    pub body_timeout: Duration,
}

/// The body-read timeout of the connection a request came on, as a request extension read by
/// the JSON extractor ([`super::json::ApiJson`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BodyTimeout(pub Duration);

impl Default for ConnectionLimits {
    fn default() -> Self {
        Self {
            header_timeout: Duration::from_secs(DEFAULT_HEADER_TIMEOUT_SECS),
            max_connections: DEFAULT_MAX_CONNECTIONS,
            body_timeout: Duration::from_secs(DEFAULT_BODY_TIMEOUT_SECS),
        }
    }
}

/// A running accept loop: tell it to stop accepting, then to close its connections.
pub struct Server {
    stop_accepting: watch::Sender<bool>,
    close_connections: watch::Sender<bool>,
    open: Arc<AtomicUsize>,
    task: tokio::task::JoinHandle<()>,
}

impl Server {
    /// Stops accepting new connections; open ones keep being served.
    pub fn stop_accepting(&self) {
        self.stop_accepting.send_replace(true);
    }

    /// Connections currently open.
    pub fn open_connections(&self) -> usize {
        self.open.load(Ordering::Relaxed)
    }

    /// Stops accepting and asks every connection to finish its answers in flight and close;
    /// waits up to `grace` for them. True when every connection closed in time.
    pub async fn close(self, grace: Duration) -> bool {
        self.stop_accepting.send_replace(true);
        self.close_connections.send_replace(true);
        let _ = self.task.await;
        let end = tokio::time::Instant::now() + grace;
        while self.open.load(Ordering::Relaxed) > 0 {
            if tokio::time::Instant::now() >= end {
                return false;
            }
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        true
    }
}

/// `stream` and a second handle of its socket (for [`peer::watch_socket`]); `None` (the
/// connection is dropped) if the descriptor cannot be duplicated.
fn with_second_handle(stream: TcpStream) -> Option<(TcpStream, TcpStream)> {
    let std = stream.into_std().ok()?;
    let second = std.try_clone().ok()?;
    Some((TcpStream::from_std(std).ok()?, TcpStream::from_std(second).ok()?))
}

/// Resolves once the flag behind `rx` is true (or its sender is gone).
async fn raised(rx: &mut watch::Receiver<bool>) {
    let _ = rx.wait_for(|&flag| flag).await;
}

/// Starts serving `app` on `listener` under `limits`; refused connections are counted in `metrics`.
pub fn spawn(listener: TcpListener, app: Router, limits: ConnectionLimits, metrics: Arc<Metrics>) -> Server {
    let (stop_accepting, mut stop_rx) = watch::channel(false);
    let (close_connections, close_rx) = watch::channel(false);
    let open = Arc::new(AtomicUsize::new(0));
    let mut builder = auto::Builder::new(TokioExecutor::new());
    builder
        .http1()
        .timer(TokioTimer::new())
        .header_read_timeout(limits.header_timeout)
        .max_buf_size(MAX_HEADER_BYTES.max(8192))
        .half_close(true);
    builder
        .http2()
        .timer(TokioTimer::new())
        .keep_alive_interval(limits.header_timeout)
        .keep_alive_timeout(limits.header_timeout)
        .max_concurrent_streams(MAX_H2_STREAMS)
        .max_pending_accept_reset_streams(MAX_H2_STREAMS as usize)
        .max_header_list_size(u32::try_from(MAX_HEADER_BYTES).unwrap_or(u32::MAX));
    let builder = Arc::new(builder);
    // Before the router: a request target over the limit is 414 with the error shape.
    let app = app.layer(axum::middleware::from_fn(limit_uri));
    let permits = Arc::new(Semaphore::new(limits.max_connections.max(1)));
    let counter = open.clone();
    let task = tokio::spawn(async move {
        loop {
            let accepted = tokio::select! {
                () = raised(&mut stop_rx) => break,
                accepted = listener.accept() => accepted,
            };
            let stream = match accepted {
                Ok((stream, _peer)) => stream,
                Err(e) => {
                    tracing::warn!(error = %e, "accept failed");
                    tokio::time::sleep(ACCEPT_BACKOFF).await;
                    continue;
                }
            };
            let Ok(permit) = permits.clone().try_acquire_owned() else {
                metrics.count_connection_refused();
                drop(stream);
                continue;
            };
            let _ = stream.set_nodelay(true);
            let Some((stream, second)) = with_second_handle(stream) else { continue };
            let (builder, app, mut close_rx, counter) =
                (builder.clone(), app.clone(), close_rx.clone(), counter.clone());
            counter.fetch_add(1, Ordering::Relaxed);
            tokio::spawn(async move {
                let closed = Arc::new(AtomicBool::new(false));
                let watcher = tokio::spawn(peer::watch_socket(second, closed.clone()));
                let activity = Activity::new();
                let in_service = activity.clone();
                let service =
                    TowerToHyperService::new(tower::service_fn(move |mut request: axum::http::Request<_>| {
                        let (app, closed, guard) = (app.clone(), closed.clone(), in_service.begin());
                        request.extensions_mut().insert(BodyTimeout(limits.body_timeout));
                        async move {
                            let response = peer::scope(closed, app.oneshot(request)).await?;
                            Ok::<_, std::convert::Infallible>(hold_until_sent(response, guard))
                        }
                    }));
                let connection =
                    builder.serve_connection_with_upgrades(TokioIo::new(ErrorBodies::new(stream)), service);
                tokio::pin!(connection);
                let idle_limit = limits.header_timeout;
                let check_every = (idle_limit / 4).max(Duration::from_millis(10));
                loop {
                    tokio::select! {
                        _ = connection.as_mut() => break,
                        () = raised(&mut close_rx) => {
                            connection.as_mut().graceful_shutdown();
                            let _ = connection.as_mut().await;
                            break;
                        }
                        () = tokio::time::sleep(check_every) => {
                            if activity.idle_for() >= idle_limit {
                                connection.as_mut().graceful_shutdown();
                                let _ = tokio::time::timeout(IDLE_CLOSE_GRACE, connection.as_mut()).await;
                                break;
                            }
                        }
                    }
                }
                // The watcher's handle keeps the socket open: close it with the connection.
                watcher.abort();
                let _ = watcher.await;
                counter.fetch_sub(1, Ordering::Relaxed);
                drop(permit);
            });
        }
    });
    Server { stop_accepting, close_connections, open, task }
}
