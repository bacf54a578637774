//! Eyrie: a headless HTTP motion-planning service for 6-axis arms.
//!
//! The data path is request JSON → validated problem ([`pipeline`]) → optimiser ([`optimize`])
//! → path → joint trajectory ([`motion`]) → response ([`api`]). The world model
//! ([`collision`]), kinematics ([`kinematics`]) and geometry ([`geometry`]) serve every stage;
//! jobs ([`jobs`]) run the pipeline off the request. `docs/architecture.md` states which folder
//! may import which.

pub mod api;
pub mod benchmark;
pub mod bounded_text;
pub mod cli;
pub mod collision;
pub mod error_code;
pub mod geometry;
pub mod jobs;
pub mod kinematics;
pub mod limits;
pub mod math;
pub mod mbm;
pub mod motion;
pub mod optimize;
pub mod pipeline;
pub mod plots;
pub mod scenarios;
pub mod view;
pub mod vocabulary;

pub use api::app;
