//! The API's JSON error shape for answers the HTTP layer gives before any handler runs: hyper
//! answers a malformed request with a bare `400`, and a request head over its buffer with a
//! bare `431`, then closes the connection. [`ErrorBodies`] wraps a connection's socket and
//! replaces exactly those answers (a 400, 414 or 431 head with no `content-type` and no body,
//! which the router never sends: its errors are all JSON) by the same status with an
//! [`ErrorBody`]. A URI longer than [`MAX_URI_BYTES`] gets its `414` from [`limit_uri`].

use std::io;
use std::pin::Pin;
use std::task::{Context, Poll, ready};

use axum::extract::Request;
use axum::http::StatusCode;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};

use crate::api::errors::api_error::{ApiError, ErrorBody};
use crate::error_code::ErrorCode;
use crate::jobs::ErrorDetail;
use crate::limits::MAX_HEADER_BYTES;

/// Longest request target (path and query) accepted, in bytes; longer is `414`.
pub const MAX_URI_BYTES: usize = 8 * 1024;

/// Answers `414 URI_TOO_LONG` with the error shape when the request target is longer than
/// [`MAX_URI_BYTES`].
pub async fn limit_uri(request: Request, next: Next) -> Response {
    let length = request.uri().path_and_query().map_or(0, |p| p.as_str().len());
    if length <= MAX_URI_BYTES {
        return next.run(request).await;
    }
    let detail = ErrorDetail::new(
        ErrorCode::InvalidRequest,
        format!("the request target is {length} bytes; at most {MAX_URI_BYTES} are allowed"),
    );
    ApiError::with_status(StatusCode::URI_TOO_LONG, ErrorDetail { field: Some("uri".to_owned()), ..detail })
        .into_response()
}

/// The body and field for a bare error answer of the HTTP layer with `status`, or `None` for a
/// status the router answers itself.
fn detail_for(status: u16) -> Option<ErrorDetail> {
    let (message, field) = match status {
        400 => ("the request is not valid HTTP: malformed request line or headers".to_owned(), None),
        414 => (format!("the request target is longer than {MAX_URI_BYTES} bytes"), Some("uri")),
        431 => (format!("the request line and headers are larger than {MAX_HEADER_BYTES} bytes"), Some("headers")),
        _ => return None,
    };
    let detail = ErrorDetail::new(ErrorCode::InvalidRequest, message);
    Some(ErrorDetail { field: field.map(str::to_owned), ..detail })
}

/// When `buf` is exactly one bodiless error answer head from hyper (status 400, 414 or 431, no
/// `content-type`, `content-length: 0` or none), the same answer with a JSON error body.
pub fn rewrite_bare_error(buf: &[u8]) -> Option<Vec<u8>> {
    let text = std::str::from_utf8(buf).ok()?;
    let head = text.strip_suffix("\r\n\r\n")?;
    if head.contains("\r\n\r\n") {
        return None;
    }
    let mut lines = head.split("\r\n");
    let status_line = lines.next()?;
    let rest = status_line.strip_prefix("HTTP/1.1 ").or_else(|| status_line.strip_prefix("HTTP/1.0 "))?;
    let detail = detail_for(rest.get(..3)?.parse().ok()?)?;
    let mut kept = Vec::new();
    for line in lines {
        let name = line.split(':').next().unwrap_or("").trim().to_ascii_lowercase();
        match name.as_str() {
            "content-type" | "transfer-encoding" => return None,
            "content-length" if line.split(':').nth(1).map(str::trim) != Some("0") => return None,
            "content-length" | "connection" => {}
            _ => kept.push(line),
        }
    }
    let body = serde_json::to_vec(&ErrorBody { error: detail }).ok()?;
    let mut out = format!(
        "{status_line}\r\ncontent-type: application/json\r\ncontent-length: {}\r\nconnection: close\r\n",
        body.len()
    );
    for line in kept {
        out.push_str(line);
        out.push_str("\r\n");
    }
    out.push_str("\r\n");
    let mut out = out.into_bytes();
    out.extend_from_slice(&body);
    Some(out)
}

/// A connection's socket whose bare HTTP-layer error answers get the JSON error body.
pub struct ErrorBodies<IO> {
    inner: IO,
    pending: Vec<u8>,
    sent: usize,
}

impl<IO> ErrorBodies<IO> {
    /// Wraps `inner`.
    pub fn new(inner: IO) -> Self {
        Self { inner, pending: Vec::new(), sent: 0 }
    }
}

impl<IO: AsyncWrite + Unpin> ErrorBodies<IO> {
    /// Writes out a replaced answer still pending.
    fn poll_pending(&mut self, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        while self.sent < self.pending.len() {
            let n = ready!(Pin::new(&mut self.inner).poll_write(cx, &self.pending[self.sent..]))?;
            if n == 0 {
                return Poll::Ready(Err(io::ErrorKind::WriteZero.into()));
            }
            self.sent += n;
        }
        self.pending.clear();
        self.sent = 0;
        Poll::Ready(Ok(()))
    }
}

impl<IO: AsyncRead + Unpin> AsyncRead for ErrorBodies<IO> {
    fn poll_read(mut self: Pin<&mut Self>, cx: &mut Context<'_>, buf: &mut ReadBuf<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.inner).poll_read(cx, buf)
    }
}

impl<IO: AsyncWrite + Unpin> AsyncWrite for ErrorBodies<IO> {
    fn poll_write(mut self: Pin<&mut Self>, cx: &mut Context<'_>, buf: &[u8]) -> Poll<io::Result<usize>> {
        ready!(self.poll_pending(cx))?;
        if let Some(replacement) = rewrite_bare_error(buf) {
            self.pending = replacement;
            // The rest goes out on the next write, flush or shutdown if the socket is full now.
            if let Poll::Ready(Err(e)) = self.poll_pending(cx) {
                return Poll::Ready(Err(e));
            }
            return Poll::Ready(Ok(buf.len()));
        }
        Pin::new(&mut self.inner).poll_write(cx, buf)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        ready!(self.poll_pending(cx))?;
        Pin::new(&mut self.inner).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        ready!(self.poll_pending(cx))?;
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bare_431_gets_the_error_body_and_a_json_answer_is_left_alone() {
        let bare = b"HTTP/1.1 431 Request Header Fields Too Large\r\ncontent-length: 0\r\ndate: x\r\n\r\n";
        let out = String::from_utf8(rewrite_bare_error(bare).expect("rewritten")).expect("text");
        let (head, body) = out.split_once("\r\n\r\n").expect("a head");
        assert!(head.starts_with("HTTP/1.1 431 ") && head.contains("content-type: application/json"));
        assert!(head.contains(&format!("content-length: {}", body.len())) && head.contains("date: x"));
        let json: serde_json::Value = serde_json::from_str(body).expect("JSON");
        assert_eq!(json["error"]["code"], "INVALID_REQUEST");
        assert_eq!(json["error"]["field"], "headers");
        let ours = b"HTTP/1.1 400 Bad Request\r\ncontent-type: application/json\r\ncontent-length: 0\r\n\r\n";
        assert_eq!(rewrite_bare_error(ours), None);
        assert_eq!(rewrite_bare_error(b"HTTP/1.1 404 Not Found\r\ncontent-length: 0\r\n\r\n"), None);
        assert_eq!(rewrite_bare_error(b"HTTP/1.1 400 Bad Request\r\ncontent-length: 5\r\n\r\n"), None);
    }
}
