//! Whether a connection's client has stopped sending (its FIN arrived), for work that waits in
//! the queue. hyper answers half-closed requests (`half_close(true)`), so it never drops a
//! handler when the client goes; at the TCP level a hang-up and a half-close look the same. The
//! accept loop watches each socket ([`watch_socket`]) and runs each request in a scope carrying
//! the connection's flag ([`scope`]); a handler whose work is still *queued* when the flag rises
//! gives up ([`closed_while_queued`]), which frees its queue slot at once. Work that has started,
//! and answers that need no worker, are still sent to a half-closed client.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use tokio::net::TcpStream;

/// How often a watcher or a queued request looks at the flag.
pub const POLL: Duration = Duration::from_millis(10);

tokio::task_local! {
    static PEER_CLOSED: Arc<AtomicBool>;
}

/// Runs `f` (one request) with its connection's flag.
pub async fn scope<F: Future>(flag: Arc<AtomicBool>, f: F) -> F::Output {
    PEER_CLOSED.scope(flag, f).await
}

/// Raises `flag` once the peer of `socket` (a second handle of a served connection) has sent
/// its FIN and every byte before it was read by the server; ends then or on a socket error.
pub async fn watch_socket(socket: TcpStream, flag: Arc<AtomicBool>) {
    let mut byte = [0u8; 1];
    loop {
        match socket.peek(&mut byte).await {
            Ok(0) | Err(_) => {
                flag.store(true, Ordering::Relaxed);
                return;
            }
            // Bytes not yet read by hyper (a body, a pipelined request): look again later.
            Ok(_) => tokio::time::sleep(POLL).await,
        }
    }
}

/// Resolves when the current request's client has closed its side while `started` is still
/// false (the work waits in the queue); never outside a connection scope or once started.
pub async fn closed_while_queued(started: &AtomicBool) {
    let Ok(flag) = PEER_CLOSED.try_with(Arc::clone) else {
        return std::future::pending().await;
    };
    loop {
        // Looked at after a poll, not before: work handed to an idle worker (after its
        // validation off the runtime) starts within it, so a half-closed request that never
        // waits is still answered.
        tokio::time::sleep(POLL).await;
        if started.load(Ordering::Relaxed) {
            return std::future::pending().await;
        }
        if flag.load(Ordering::Relaxed) {
            return;
        }
    }
}

/// Raises a cancellation flag when dropped: a client that goes away cancels its work.
pub struct CancelOnDrop(pub Arc<AtomicBool>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}
