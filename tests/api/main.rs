//! HTTP API tests: every route through the router (`oneshot`) or a loopback socket, the
//! OpenAPI document, limits, errors, load, shutdown.

#[path = "../api_support/mod.rs"]
mod api_support;
#[path = "../robot_support/mod.rs"]
mod robot_support;

mod arms;
mod connections;
mod endpoints;
mod errors;
mod hardening;
mod hardening_more;
mod hardening_third;
mod load;
mod mbm;
mod openapi;
mod robot_upload;
mod robots_bad_input;
mod runtime;
mod shutdown;
mod socket;
mod trajectory_forms;
mod viewer;
