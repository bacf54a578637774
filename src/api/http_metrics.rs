//! The outermost metrics layer: every answer counted by method, route template and status, and
//! its latency observed by route template. The template comes from the request path matched
//! against the documented routes, so answers made before routing (413 from the body limit, 415,
//! 401, timeouts) carry their route, never the raw path; a path no route has is `unmatched`.

use std::sync::LazyLock;
use std::time::Instant;

use axum::extract::{Request, State};
use axum::middleware::Next;
use axum::response::Response;

use super::AppState;

/// The label of a path no route template matches.
pub const UNMATCHED: &str = "unmatched";

/// Templates whose last parameter takes the rest of the path (`paper/four`).
const CATCH_ALL: [&str; 1] = ["/v1/scenarios/{name}"];

/// Every route template (`/v1/jobs/{id}`), split into segments.
static TEMPLATES: LazyLock<Vec<(String, Vec<String>)>> = LazyLock::new(|| {
    let documented = super::openapi::document()["paths"].as_object().map(|p| p.keys().cloned().collect::<Vec<_>>());
    documented
        .unwrap_or_default()
        .into_iter()
        .map(|t| {
            let segments = t.split('/').map(str::to_owned).collect();
            (t, segments)
        })
        .collect()
});

/// The route template `path` falls under: among the templates whose segments match (a `{name}`
/// segment matches any one non-empty segment, the last one of a [`CATCH_ALL`] template the rest),
/// the one with the most literal segments; else [`UNMATCHED`].
pub fn route_template(path: &str) -> &'static str {
    let segments: Vec<&str> = path.split('/').collect();
    TEMPLATES
        .iter()
        .filter(|(template, t)| {
            let fits =
                t.len() == segments.len() || (CATCH_ALL.contains(&template.as_str()) && segments.len() > t.len());
            fits && t.iter().zip(&segments).all(|(t, s)| t == s || (t.starts_with('{') && !s.is_empty()))
        })
        .max_by_key(|(_, t)| t.iter().filter(|t| !t.starts_with('{')).count())
        .map_or(UNMATCHED, |(template, _)| template.as_str())
}

/// The methods counted under their own name; any other method token is counted as [`OTHER_METHOD`].
pub const METHODS: [&str; 7] = ["GET", "POST", "PUT", "DELETE", "HEAD", "OPTIONS", "PATCH"];
/// The label of a method outside [`METHODS`] (an invented token never becomes a label).
pub const OTHER_METHOD: &str = "other";

/// The method label of `method`: one of [`METHODS`], else [`OTHER_METHOD`] (a closed set).
pub fn method_label(method: &axum::http::Method) -> &'static str {
    METHODS.into_iter().find(|m| *m == method.as_str()).unwrap_or(OTHER_METHOD)
}

/// Counts the answer by method, route template and status and observes its latency (s).
/// Every label comes from a closed set: the method from [`method_label`], the route from the
/// documented templates, the status from the answer.
pub async fn record(State(state): State<AppState>, request: Request, next: Next) -> Response {
    let method = method_label(request.method());
    let route = route_template(request.uri().path());
    let started = Instant::now();
    let response = next.run(request).await;
    let seconds = started.elapsed().as_secs_f64();
    state.metrics.record_request(method, route, response.status().as_u16(), seconds);
    tracing::debug!(route, status = response.status().as_u16(), ms = seconds * 1e3, "answered");
    response
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_map_to_their_templates_and_literals_win_over_parameters() {
        assert_eq!(route_template("/v1/plan"), "/v1/plan");
        assert_eq!(route_template("/v1/plan/batch"), "/v1/plan/batch");
        let id = "6f1c1c4e-5b1a-4b36-9f0e-3c1f2a6d7e8f";
        assert_eq!(route_template(&format!("/v1/jobs/{id}")), "/v1/jobs/{id}");
        assert_eq!(route_template(&format!("/v1/jobs/{id}/events")), "/v1/jobs/{id}/events");
        assert_eq!(route_template("/v1/jobs/"), UNMATCHED);
        assert_eq!(route_template("/v1/nothing/here"), UNMATCHED);
        assert_eq!(route_template("/openapi.json"), "/openapi.json");
        assert_eq!(route_template("/v1/scenarios/paper/four"), "/v1/scenarios/{name}");
        assert_eq!(route_template("/v1/scenarios"), "/v1/scenarios");
    }

    #[test]
    fn invented_methods_share_one_label() {
        use axum::http::Method;
        assert_eq!(method_label(&Method::GET), "GET");
        assert_eq!(method_label(&Method::PATCH), "PATCH");
        for token in ["FOO", "get", "XYZZY1", "PROPFIND"] {
            assert_eq!(method_label(&Method::from_bytes(token.as_bytes()).unwrap()), OTHER_METHOD, "{token}");
        }
    }
}
