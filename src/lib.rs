//! Eyrie: a headless HTTP motion-planning service for 6-axis arms.
//!
//! The data path is request JSON → validated problem ([`plan`]) → optimiser ([`planning`]) →
//! path → joint trajectory ([`motion`]) → response ([`api`]). Kinematics ([`kinematics`]) and
//! geometry ([`geometry`]) serve every stage.

pub mod api;
pub mod benchmark;
pub mod cli;
pub mod error_code;
pub mod geometry;
pub mod jobs;
pub mod kinematics;
pub mod limits;
pub mod math;
pub mod mbm;
pub mod motion;
pub mod plan;
pub mod planning;
pub mod plots;
pub mod scenarios;
pub mod view;
pub mod vocabulary;

pub use api::app;
