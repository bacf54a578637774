//! The browser viewer: `GET /` (recent jobs) and `GET /v1/jobs/{id}/view` (one job in 3D), with
//! their scripts and styles under `/viewer/{file}`, all inside the binary. The pages are static
//! and open without the token; their scripts ask for it and send it as the bearer header to the
//! data routes. A Content Security Policy allows only these scripts.

use axum::extract::Path;
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::jobs::job_id;
use crate::api::AppState;
use crate::api::errors::api_error::ApiError;

/// The policy of every viewer answer: scripts, styles and data from this server only, images
/// also as `blob:` (figures fetched with the token), no inline script, no framing.
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'none'; script-src 'self'; style-src 'self'; \
    img-src 'self' blob: data:; connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

/// Most bytes all embedded viewer files may have together (800 KiB).
pub const ASSET_BUDGET_BYTES: usize = 800 * 1024;

/// One embedded file: its name under `/viewer/`, content type and bytes.
struct Asset {
    name: &'static str,
    content_type: &'static str,
    body: &'static str,
}

/// Every embedded file; the pages are `index.html` and `view.html`.
const ASSETS: &[Asset] = &[
    Asset {
        name: "index.html",
        content_type: "text/html; charset=utf-8",
        body: include_str!("../../../assets/viewer/index.html"),
    },
    Asset {
        name: "view.html",
        content_type: "text/html; charset=utf-8",
        body: include_str!("../../../assets/viewer/view.html"),
    },
    Asset {
        name: "style.css",
        content_type: "text/css; charset=utf-8",
        body: include_str!("../../../assets/viewer/style.css"),
    },
    Asset {
        name: "api.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../../../assets/viewer/api.js"),
    },
    Asset {
        name: "index.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../../../assets/viewer/index.js"),
    },
    Asset {
        name: "app.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../../../assets/viewer/app.js"),
    },
    Asset {
        name: "charts.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../../../assets/viewer/charts.js"),
    },
    Asset {
        name: "scene3d.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../../../assets/viewer/scene3d.js"),
    },
    Asset {
        name: "three.min.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../../../assets/viewer/vendor/three.min.js"),
    },
    Asset {
        name: "three-LICENSE.txt",
        content_type: "text/plain; charset=utf-8",
        body: include_str!("../../../assets/viewer/vendor/LICENSE"),
    },
];

/// Total bytes of the embedded viewer files.
pub fn asset_bytes() -> usize {
    ASSETS.iter().map(|a| a.body.len()).sum()
}

/// The answer for embedded file `name`, with the policy; `None` when there is none.
fn serve(name: &str) -> Option<Response> {
    let asset = ASSETS.iter().find(|a| a.name == name)?;
    let mut response = asset.body.into_response();
    let headers = response.headers_mut();
    headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(asset.content_type));
    headers.insert(header::CONTENT_SECURITY_POLICY, HeaderValue::from_static(CONTENT_SECURITY_POLICY));
    headers.insert(header::X_CONTENT_TYPE_OPTIONS, HeaderValue::from_static("nosniff"));
    headers.insert(header::REFERRER_POLICY, HeaderValue::from_static("no-referrer"));
    headers.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    Some(response)
}

fn page(name: &str) -> Response {
    serve(name).unwrap_or_else(|| ApiError::internal(&format!("viewer asset {name} is not embedded")).into_response())
}

/// The index: recent jobs with status, links to their pages and figures (static HTML; its
/// script reads `/v1/jobs`).
#[utoipa::path(get, path = "/", tag = "viewer",
    responses((status = 200, description = "The page", content_type = "text/html", body = String)))]
pub async fn index() -> Response {
    page("index.html")
}

/// One job's page: the scene in 3D with a time slider, joint profiles and convergence (static
/// HTML, no token needed; its script reads `/v1/jobs/{id}/scene` with the token).
#[utoipa::path(get, path = "/v1/jobs/{id}/view", tag = "viewer",
    params(("id" = String, Path, description = "Job id (UUIDv4)")),
    responses(
        (status = 200, description = "The page", content_type = "text/html", body = String),
        crate::api::errors::responses::Page))]
pub async fn view(Path(raw): Path<String>) -> Result<Response, ApiError> {
    job_id(&raw)?;
    Ok(page("view.html"))
}

/// A script, style sheet or licence of the viewer.
#[utoipa::path(get, path = "/viewer/{file}", tag = "viewer",
    params(("file" = String, Path, description = "`app.js`, `api.js`, `charts.js`, `index.js`, `scene3d.js`, `style.css`, `three.min.js` or `three-LICENSE.txt`")),
    responses(
        (status = 200, description = "The file",
            content((String = "text/javascript"), (String = "text/css"), (String = "text/plain"))),
        crate::api::errors::responses::Page))]
pub async fn asset(Path(file): Path<String>) -> Result<Response, ApiError> {
    if file.ends_with(".html") {
        return Err(ApiError::not_found(format!("no viewer file `{file}`")));
    }
    serve(&file).ok_or_else(|| ApiError::not_found(format!("no viewer file `{file}`")))
}

/// True for the viewer's pages and files, which open without the token.
pub fn is_public(path: &str) -> bool {
    path == "/"
        || path.starts_with("/viewer/")
        || path
            .strip_prefix("/v1/jobs/")
            .and_then(|rest| rest.strip_suffix("/view"))
            .is_some_and(|id| !id.contains('/'))
}

/// The viewer's routes.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(index)).routes(routes!(view)).routes(routes!(asset))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_files_fit_the_budget() {
        let total = asset_bytes();
        assert!(total <= ASSET_BUDGET_BYTES, "the viewer's files are {total} bytes, over {ASSET_BUDGET_BYTES}");
        let three = ASSETS.iter().find(|a| a.name == "three.min.js").map_or(0, |a| a.body.len());
        assert!(three > 100_000, "three.min.js is {three} bytes: not the vendored build");
    }
}
