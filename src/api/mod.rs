//! HTTP API: one file per resource ([`routes`]), merged once in [`app`] over the transport
//! ([`http`]) and the one error shape ([`errors`]), under the tower-http layers (request id, tracing, metrics, error shape, CORS, compression,
//! timeout, body limit, bearer token).

pub mod arm_store;
pub mod arm_summary;
pub mod errors;
pub mod http;
pub mod http_metrics;
pub mod openapi;
pub mod openapi_exact;
pub mod routes;

use axum::Router;
use axum::extract::{DefaultBodyLimit, Request, State};
use axum::http::{HeaderValue, Method, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use tower_http::compression::CompressionLayer;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::decompression::RequestDecompressionLayer;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::TraceLayer;
use utoipa_axum::router::OpenApiRouter;

pub use errors::api_error::{ApiError, ErrorBody};
pub use http::state::{AppState, ServiceConfig};

use crate::error_code::ErrorCode;
use crate::jobs::ErrorDetail;

async fn no_route(request: Request) -> ApiError {
    ApiError::not_found(format!("no route for {} {}", request.method(), request.uri().path()))
}

async fn wrong_method(request: Request) -> ApiError {
    let message = format!("{} is not allowed on {}", request.method(), request.uri().path());
    ApiError::with_status(
        StatusCode::METHOD_NOT_ALLOWED,
        ErrorDetail::new(crate::error_code::ErrorCode::InvalidRequest, message),
    )
}

/// Gives the answers that layers produce on their own (body limit, timeout) the API's JSON
/// error shape.
async fn json_errors(request: Request, next: Next) -> Response {
    let response = next.run(request).await;
    let status = response.status();
    let is_json = response
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.starts_with("application/json"));
    if !(status.is_client_error() || status.is_server_error()) || is_json {
        return response;
    }
    let code = errors::api_error::code_for_status(status);
    let message = match status {
        StatusCode::PAYLOAD_TOO_LARGE => "the body is larger than the limit".to_owned(),
        StatusCode::GATEWAY_TIMEOUT | StatusCode::REQUEST_TIMEOUT => {
            "the request took longer than the server allows".to_owned()
        }
        s => s.canonical_reason().unwrap_or("error").to_owned(),
    };
    let mut fresh = ApiError::with_status(status, ErrorDetail::new(code, message)).into_response();
    if let Some(allow) = response.headers().get(header::ALLOW) {
        fresh.headers_mut().insert(header::ALLOW, allow.clone());
    }
    fresh
}

fn cors(origins: &[String]) -> Option<CorsLayer> {
    if origins.is_empty() {
        return None;
    }
    let allow = if origins.iter().any(|o| o == "*") {
        AllowOrigin::any()
    } else {
        AllowOrigin::list(origins.iter().filter_map(|o| HeaderValue::from_str(o).ok()))
    };
    Some(
        CorsLayer::new()
            .allow_origin(allow)
            .allow_methods([Method::GET, Method::POST, Method::DELETE])
            .allow_headers([header::CONTENT_TYPE, header::AUTHORIZATION]),
    )
}

/// Bounds the body: `--max-robot-upload-bytes` for a robot archive (`PUT /v1/arms/{name}` with
/// an archive type), `--max-body-bytes` for every other request; a declared length past the
/// limit is refused before the body is read.
async fn body_limit(State(state): State<AppState>, request: Request, next: Next) -> Response {
    let archive = request.method() == Method::PUT
        && request.uri().path().starts_with("/v1/arms/")
        && routes::arms::archive_format(request.headers()).is_some();
    let limit = if archive { state.config.max_robot_upload_bytes } else { state.config.max_body_bytes };
    let declared = request.headers().get(header::CONTENT_LENGTH).and_then(|v| v.to_str().ok()?.parse::<u64>().ok());
    if declared.is_some_and(|n| n > limit as u64) {
        return ApiError::new(ErrorDetail::new(
            ErrorCode::PayloadTooLarge,
            format!("the body is larger than the limit ({limit} bytes)"),
        ))
        .into_response();
    }
    next.run(request.map(|b| axum::body::Body::new(http_body_util::Limited::new(b, limit)))).await
}

/// Every route: the resource routers and the OpenAPI document's own, the list that both the
/// router and the document come from ([`openapi::document`]).
pub fn routes() -> OpenApiRouter<AppState> {
    routes::resources().merge(openapi::router())
}

/// The whole service: every route under every layer, with `state`.
pub fn app(state: AppState) -> Router {
    let config = state.config.clone();
    let (router, _) = routes().split_for_parts();
    let mut router = router
        .fallback(no_route)
        .method_not_allowed_fallback(wrong_method)
        .layer(middleware::from_fn_with_state(state.clone(), http::auth::require_token))
        .layer(DefaultBodyLimit::disable())
        .layer(middleware::from_fn_with_state(state.clone(), body_limit))
        // Outside the limit, so the limit bounds the inflated size; another encoding is 415.
        .layer(RequestDecompressionLayer::new().gzip(true).deflate(true))
        .layer(TimeoutLayer::with_status_code(StatusCode::GATEWAY_TIMEOUT, config.request_timeout()))
        .layer(CompressionLayer::new());
    if let Some(cors) = cors(&config.cors_origins) {
        router = router.layer(cors);
    }
    router
        .layer(middleware::from_fn(errors::api_error::log_internal))
        .layer(middleware::from_fn(json_errors))
        .layer(middleware::from_fn_with_state(state.clone(), http_metrics::record))
        .layer(PropagateRequestIdLayer::x_request_id())
        .layer(TraceLayer::new_for_http().make_span_with(|request: &Request| {
            let id = request.headers().get("x-request-id").and_then(|v| v.to_str().ok()).unwrap_or("-");
            tracing::info_span!("request", method = %request.method(), uri = %request.uri(), request_id = %id)
        }))
        .layer(SetRequestIdLayer::x_request_id(MakeRequestUuid))
        // Before the id is set: an unusable client id is dropped and replaced by a UUID.
        .layer(middleware::from_fn(http::request_id::sanitize))
        .with_state(state)
}
