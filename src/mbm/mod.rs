//! MotionBenchMaker (Chamzas et al., RA-L 2022): reads MoveIt's `sceneNNNN.yaml` +
//! `requestNNNN.yaml` problem pairs, plans every valid problem in arm mode through the same
//! pipeline as `POST /v1/plan`, and summarises the runs as VAMP's table (problems, valid,
//! solved, planning time, joint-space path length). `eyrie mbm` runs it on folders,
//! `POST /v1/benchmarks` on problems sent as JSON.

mod error;
mod load;
mod problem;
mod robot_files;
mod run;
mod spec;
mod stats;
mod table;
mod validity;

pub use error::MbmError;
pub use load::{family_group, is_family, load_family, read_request, read_scene};
pub use problem::MbmProblem;
pub use robot_files::{benchmark_robot_files, urdf_arm_from_files};
pub use run::{MbmProgress, MbmSettings, run_problems};
pub use spec::{DEFAULT_PROBLEM_DEADLINE_MS, MbmSpec};
pub use stats::{MbmReport, MbmRow, MbmSummary, joint_path_length, summarise};
pub use validity::configuration_free;
