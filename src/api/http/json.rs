//! The JSON body extractor: checks the content type, reads the body within the limit and names
//! the field serde stumbled on, all in the API's error shape.

use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::{HeaderMap, StatusCode, header};
use serde::de::DeserializeOwned;

use super::server::{BodyTimeout, DEFAULT_BODY_TIMEOUT_SECS};
use crate::api::errors::api_error::ApiError;
use crate::error_code::ErrorCode;
use crate::jobs::ErrorDetail;

/// The body-read timeout of a request served without the accept loop (tests through the router).
const DEFAULT_BODY_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(DEFAULT_BODY_TIMEOUT_SECS);

/// A JSON request body of type `T`, read within the connection's body-read timeout (`408`
/// `INVALID_REQUEST` naming `body` after it); rejections are [`ApiError`]s.
#[derive(Debug, Clone)]
pub struct ApiJson<T>(pub T);

fn is_json(headers: &HeaderMap) -> bool {
    let Some(value) = headers.get(header::CONTENT_TYPE).and_then(|v| v.to_str().ok()) else {
        return false;
    };
    let essence = value.split(';').next().unwrap_or("").trim().to_ascii_lowercase();
    match essence.split_once('/') {
        Some(("application", sub)) => sub == "json" || sub.ends_with("+json"),
        _ => false,
    }
}

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        if !is_json(req.headers()) {
            return Err(ApiError::new(ErrorDetail::new(
                ErrorCode::UnsupportedMediaType,
                "the body must be JSON, sent with `Content-Type: application/json`",
            )));
        }
        let bytes = body_bytes(req, state).await?;
        parse(&bytes, "").map(ApiJson)
    }
}

/// The whole body, within the body limit (413 past it, 400 when it cannot be read).
pub async fn body_bytes<S: Send + Sync>(req: Request, state: &S) -> Result<Bytes, ApiError> {
    let limit = req.extensions().get::<BodyTimeout>().map_or(DEFAULT_BODY_TIMEOUT, |t| t.0);
    let read = tokio::time::timeout(limit, Bytes::from_request(req, state)).await.map_err(|_| {
        ApiError::with_status(
            StatusCode::REQUEST_TIMEOUT,
            ErrorDetail::invalid(
                "body",
                format!("the body did not arrive within {} s of the headers", limit.as_secs_f64()),
            ),
        )
    })?;
    read.map_err(|e| {
        if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::new(ErrorDetail::new(ErrorCode::PayloadTooLarge, "the body is larger than the limit"))
        } else {
            ApiError::with_status(StatusCode::BAD_REQUEST, ErrorDetail::new(ErrorCode::InvalidRequest, e.body_text()))
        }
    })
}

/// Parses `bytes` as `T`; a failure names the field, prefixed with `prefix` (e.g. `requests[2]`).
/// The one rule: bytes that are not JSON at all (syntax, truncated, a BOM, UTF-16) → 400;
/// valid JSON of the wrong shape (a wrong field, a wrong-length array, not an object) → 422,
/// the same inside a batch as at the top level.
pub fn parse<T: DeserializeOwned>(bytes: &[u8], prefix: &str) -> Result<T, ApiError> {
    let is_json = || serde_json::from_slice::<serde::de::IgnoredAny>(bytes).is_ok();
    if bytes.iter().find(|b| !b.is_ascii_whitespace()).is_some_and(|&b| b != b'{') {
        return Err(if is_json() { not_an_object(prefix) } else { not_json(prefix) });
    }
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let shaped = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| (e.path().to_string(), e.into_inner()))
        .and_then(|value| de.end().map(|()| value).map_err(|e| (".".to_owned(), e)));
    let shaped = match shaped {
        Err((_, ref inner)) if is_fraction_for_integer(inner) => match whole_numbers_read(bytes) {
            Some(value) => return from_value(value, prefix),
            None => shaped,
        },
        other => other,
    };
    shaped.map_err(|(path, inner)| {
        let mut e = rejection(&path, &inner, prefix);
        e.status = if is_json() { StatusCode::UNPROCESSABLE_ENTITY } else { StatusCode::BAD_REQUEST };
        if e.status == StatusCode::BAD_REQUEST || path.contains('?') {
            // Serde's path is a guess when the bytes end early; name no field then.
            e.detail.field = (!prefix.is_empty()).then(|| prefix.to_owned());
        }
        e
    })
}

fn not_json(prefix: &str) -> ApiError {
    let detail = ErrorDetail::new(ErrorCode::InvalidRequest, "the body is not JSON (UTF-8, no byte-order mark)");
    ApiError::with_status(
        StatusCode::BAD_REQUEST,
        ErrorDetail { field: (!prefix.is_empty()).then(|| prefix.to_owned()), ..detail },
    )
}

/// Converts `value` to `T`, naming the field at fault under `prefix`.
pub fn from_value<T: DeserializeOwned>(mut value: serde_json::Value, prefix: &str) -> Result<T, ApiError> {
    if !value.is_object() {
        return Err(not_an_object(prefix));
    }
    match serde_path_to_error::deserialize(value.clone()) {
        Err(e) if is_fraction_for_integer(e.inner()) => {
            whole_numbers(&mut value);
            serde_path_to_error::deserialize(value).map_err(|e| rejection(&e.path().to_string(), e.inner(), prefix))
        }
        other => other.map_err(|e| rejection(&e.path().to_string(), e.inner(), prefix)),
    }
}

/// Serde refused a number written with a fraction or exponent where an integer goes.
fn is_fraction_for_integer(e: &serde_json::Error) -> bool {
    // Inside a nested value read on its own (an inline arm), the message starts with its path.
    e.is_data() && e.to_string().contains("invalid type: floating point")
}

/// `bytes` as a JSON value with every whole number written as a float (`5.0`, `1e3`) turned
/// into an integer, or `None` when they are not JSON.
fn whole_numbers_read(bytes: &[u8]) -> Option<serde_json::Value> {
    let mut value: serde_json::Value = serde_json::from_slice(bytes).ok()?;
    whole_numbers(&mut value);
    Some(value)
}

/// JSON Schema's `integer` is any number with a zero fractional part, so `537177629144245.0` is
/// an integer: every such float (read as an IEEE double, as JSON parsers do) within `u64` or
/// `i64` becomes that integer. A float field reads the integer back as the same double, bit
/// for bit; `-0.0` stays a float.
fn whole_numbers(value: &mut serde_json::Value) {
    use serde_json::Value;
    match value {
        Value::Number(n) if n.is_f64() => {
            let Some(f) = n.as_f64() else { return };
            if f.fract() != 0.0 || !f.is_finite() || (f == 0.0 && f.is_sign_negative()) {
                return;
            }
            // 2^64 and -2^63 are exact doubles; `as` is exact for whole numbers inside.
            if (0.0..18_446_744_073_709_551_616.0).contains(&f) {
                *value = Value::from(f as u64);
            } else if (-9_223_372_036_854_775_808.0..0.0).contains(&f) {
                *value = Value::from(f as i64);
            }
        }
        Value::Array(items) => items.iter_mut().for_each(whole_numbers),
        Value::Object(map) => map.values_mut().for_each(whole_numbers),
        _ => {}
    }
}

/// Serde would read a struct from a JSON array too; the API takes objects only.
fn not_an_object(prefix: &str) -> ApiError {
    let detail = ErrorDetail::new(ErrorCode::InvalidRequest, "must be a JSON object");
    ApiError::new(ErrorDetail { field: (!prefix.is_empty()).then(|| prefix.to_owned()), ..detail })
}

fn rejection(path: &str, inner: &serde_json::Error, prefix: &str) -> ApiError {
    let field = match (prefix, path) {
        ("", ".") => None,
        (p, ".") => Some(p.to_owned()),
        ("", f) => Some(f.to_owned()),
        (p, f) => Some(format!("{p}.{f}")),
    };
    let status = if inner.is_data() { StatusCode::UNPROCESSABLE_ENTITY } else { StatusCode::BAD_REQUEST };
    let message = if inner.is_data() || inner.is_syntax() || inner.is_eof() {
        inner.to_string()
    } else {
        format!("the body could not be read: {inner}")
    };
    ApiError::with_status(status, ErrorDetail { field, ..ErrorDetail::new(ErrorCode::InvalidRequest, message) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::PlanRequest;

    #[test]
    fn names_the_nested_field_and_picks_400_or_422() {
        let e = parse::<PlanRequest>(br#"{"obstacles": [{"center": [0, 0, 0], "radius": "big"}]}"#, "")
            .expect_err("a string radius is refused");
        assert_eq!(
            (e.status, e.detail.field.as_deref()),
            (StatusCode::UNPROCESSABLE_ENTITY, Some("obstacles[0].radius"))
        );
        let e = parse::<PlanRequest>(b"{\"seed\": ", "").expect_err("truncated JSON is refused");
        assert_eq!(e.status, StatusCode::BAD_REQUEST);
        let e = parse::<PlanRequest>(br#"{"colour": 1}"#, "requests[3]").expect_err("unknown field");
        assert_eq!(e.status, StatusCode::UNPROCESSABLE_ENTITY);
        assert!(e.detail.message.contains("colour"), "{}", e.detail.message);
        assert!(e.detail.field.is_some_and(|f| f.starts_with("requests[3]")));
        let e = parse::<PlanRequest>(b" [null, null]", "").expect_err("an array is not a request");
        assert_eq!(e.status, StatusCode::UNPROCESSABLE_ENTITY);
        for not_json in [&b"hello"[..], b"\xef\xbb\xbf{}", b"\xff\xfe{\x00}\x00"] {
            let e = parse::<PlanRequest>(not_json, "").expect_err("not JSON");
            assert_eq!(e.status, StatusCode::BAD_REQUEST, "{not_json:?}");
        }
        let e = parse::<PlanRequest>(br#"{"seed": 1, "start": {"position": [1, 2"#, "").expect_err("truncated");
        assert_eq!((e.status, e.detail.field), (StatusCode::BAD_REQUEST, None));
        let body = br#"{"start": {"position": [1, 2, 3, 4]}, "goal": {"position": [1, 2, 3]}}"#;
        let e = parse::<PlanRequest>(body, "").expect_err("a wrong-length array");
        assert_eq!(e.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", e.detail.message);
    }

    #[test]
    fn a_whole_number_written_as_a_float_is_an_integer() {
        let r = parse::<PlanRequest>(br#"{"seed": 537177629144245.0, "population": 5e1, "clearance": 2.0}"#, "")
            .expect("whole floats are integers");
        assert_eq!((r.seed, r.population), (537_177_629_144_245, 50));
        assert_eq!(r.clearance.to_bits(), 2.0_f64.to_bits());
        let e = parse::<PlanRequest>(br#"{"seed": 1.5}"#, "").expect_err("a fraction is not an integer");
        assert_eq!((e.status, e.detail.field.as_deref()), (StatusCode::UNPROCESSABLE_ENTITY, Some("seed")));
        let e = parse::<PlanRequest>(br#"{"seed": -0.0}"#, "").expect_err("-0.0 stays a float");
        assert_eq!(e.detail.field.as_deref(), Some("seed"));
        let r: PlanRequest = from_value(serde_json::json!({"seed": 7.0, "clearance": -0.0}), "requests[0]")
            .expect("the batch path agrees");
        assert_eq!(r.seed, 7);
        assert!(r.clearance == 0.0 && r.clearance.is_sign_negative());
    }

    #[test]
    fn json_content_types_are_recognised() {
        let mut h = HeaderMap::new();
        assert!(!is_json(&h));
        h.insert(header::CONTENT_TYPE, "application/json; charset=utf-8".parse().expect("valid header"));
        assert!(is_json(&h));
        h.insert(header::CONTENT_TYPE, "application/problem+json".parse().expect("valid header"));
        assert!(is_json(&h));
        h.insert(header::CONTENT_TYPE, "text/plain".parse().expect("valid header"));
        assert!(!is_json(&h));
    }
}

/// A JSON response serialised into a buffer of the given capacity (bytes), reserved up front,
/// so a large answer (a plan with its trajectory) is written without regrowing and copying.
#[derive(Debug, Clone)]
pub struct PresizedJson<T>(pub T, pub usize);

impl<T: serde::Serialize> axum::response::IntoResponse for PresizedJson<T> {
    fn into_response(self) -> axum::response::Response {
        let mut body = Vec::with_capacity(self.1);
        match serde_json::to_writer(&mut body, &self.0) {
            Ok(()) => {
                ([(header::CONTENT_TYPE, header::HeaderValue::from_static("application/json"))], body).into_response()
            }
            Err(e) => ApiError::new(ErrorDetail::new(
                ErrorCode::Internal,
                format!("the answer could not be written as JSON: {e}"),
            ))
            .into_response(),
        }
    }
}
