//! Planning tests: the optimisers, their quality against references, the benchmark runners.

mod planning_support;
#[path = "../robot_support/mod.rs"]
mod robot_support;

mod ablation;
mod baselines_paper;
mod batch_core;
mod bench_runner;
mod bvh_equivalence;
mod contract;
mod dense_proof;
mod execute;
mod mbm_mesh;
mod mbm_public;
mod quality;
mod refine;
mod shapes_quality;
mod unseen;
