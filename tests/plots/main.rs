//! Plot and export tests: SVG figures and trajectory exports through the API, the CLI and the library.

#[path = "../api_support/mod.rs"]
mod api_support;
mod plots_support;

mod api;
mod cli;
mod convergence;
mod joints;
mod path;
mod trajectory_exports;
