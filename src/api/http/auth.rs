//! The optional bearer token on every `/v1` route, compared in constant time.

use axum::extract::{Request, State};
use axum::http::header;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use subtle::ConstantTimeEq;

use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::error_code::ErrorCode;
use crate::jobs::ErrorDetail;

/// True when `path` is under `/v1` and not a viewer page.
fn protected(path: &str) -> bool {
    (path == "/v1" || path.starts_with("/v1/")) && !viewer_page(path)
}

/// True for a job's viewer page, `/v1/jobs/{id}/view`: static, it opens without the token.
fn viewer_page(path: &str) -> bool {
    path.strip_prefix("/v1/jobs/").and_then(|rest| rest.strip_suffix("/view")).is_some_and(|id| !id.contains('/'))
}

/// True when the `Authorization` header carries `Bearer <expected>`; the scheme is
/// case-insensitive (RFC 9110 §11.1), the token is compared exactly, in constant time.
pub fn token_matches(header_value: Option<&[u8]>, expected: &str) -> bool {
    let Some(value) = header_value else {
        return false;
    };
    let Some(space) = value.iter().position(|&b| b == b' ') else {
        return false;
    };
    let (scheme, rest) = value.split_at(space);
    if !scheme.eq_ignore_ascii_case(b"bearer") {
        return false;
    }
    let given = rest.trim_ascii_start();
    bool::from(given.ct_eq(expected.as_bytes()))
}

/// Middleware: with a configured token, `/v1` requests without the right one get
/// `401 UNAUTHORIZED`. Health, readiness, metrics, the document and the viewer's static pages
/// stay open.
pub async fn require_token(State(state): State<AppState>, request: Request, next: Next) -> Response {
    if let Some(expected) = state.config.api_token.as_deref()
        && protected(request.uri().path())
    {
        let mut given = request.headers().get_all(header::AUTHORIZATION).iter();
        let (first, second) = (given.next(), given.next());
        if second.is_some() {
            let detail = ErrorDetail::new(ErrorCode::Unauthorized, "send one `Authorization` header, not several");
            return ApiError::new(detail).into_response();
        }
        if !token_matches(first.map(axum::http::HeaderValue::as_bytes), expected) {
            let detail =
                ErrorDetail::new(ErrorCode::Unauthorized, "a valid `Authorization: Bearer <token>` is required");
            return ApiError::new(detail).into_response();
        }
    }
    next.run(request).await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_exact_bearer_token_passes_and_the_scheme_ignores_case() {
        assert!(token_matches(Some(b"Bearer s3cret"), "s3cret"));
        assert!(token_matches(Some(b"bearer s3cret"), "s3cret"));
        assert!(token_matches(Some(b"BEARER  s3cret"), "s3cret"));
        assert!(!token_matches(Some(b"Bearer s3cre"), "s3cret"));
        assert!(!token_matches(Some(b"Bearer S3cret"), "s3cret"));
        assert!(!token_matches(Some(b"Basic s3cret"), "s3cret"));
        assert!(!token_matches(Some(b"Bearers3cret"), "s3cret"));
        assert!(!token_matches(Some(b"s3cret"), "s3cret"));
        assert!(!token_matches(None, "s3cret"));
        assert!(protected("/v1/plan") && !protected("/healthz") && !protected("/v10"));
        assert!(!protected("/v1/jobs/00000000-0000-4000-8000-000000000000/view") && !protected("/viewer/app.js"));
        assert!(protected("/v1/jobs/00000000-0000-4000-8000-000000000000/scene") && protected("/v1/jobs/a/b/view"));
    }
}
