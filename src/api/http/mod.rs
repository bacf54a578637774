//! The HTTP transport: the accept loop and its connections, the shared state, the JSON body
//! extractor, request ids, the bearer token and the metrics registry.

pub mod auth;
pub mod idle;
pub mod json;
pub mod metrics;
pub mod peer;
pub mod request_id;
pub mod server;
pub mod state;
