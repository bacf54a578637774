//! `x-request-id`: a client's id is kept when usable (1 to 128 visible ASCII characters from
//! `[A-Za-z0-9._:-]`), otherwise dropped so the next layer issues a fresh UUID.

use axum::extract::Request;
use axum::middleware::Next;
use axum::response::Response;

/// The longest client request id kept.
pub const MAX_REQUEST_ID_LEN: usize = 128;

/// True when `id` may be logged and echoed as is.
pub fn usable(id: &[u8]) -> bool {
    (1..=MAX_REQUEST_ID_LEN).contains(&id.len())
        && id.iter().all(|&b| b.is_ascii_alphanumeric() || matches!(b, b'.' | b'_' | b':' | b'-'))
}

/// Removes every `x-request-id` unless there is exactly one and it is usable.
pub async fn sanitize(mut request: Request, next: Next) -> Response {
    let ids = request.headers().get_all("x-request-id");
    let mut iter = ids.iter();
    let keep = matches!((iter.next(), iter.next()), (Some(id), None) if usable(id.as_bytes()));
    if !keep {
        request.headers_mut().remove("x-request-id");
    }
    next.run(request).await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_short_plain_ids_are_usable() {
        assert!(usable(b"abc-123_x.y:z"));
        assert!(usable(&[b'a'; MAX_REQUEST_ID_LEN]));
        assert!(!usable(&[b'a'; MAX_REQUEST_ID_LEN + 1]));
        assert!(!usable(b""));
        assert!(!usable(b"a b"));
        assert!(!usable(b"a\"<script>"));
    }
}
