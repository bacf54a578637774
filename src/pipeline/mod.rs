//! The pipeline: plan request JSON → validated problem → optimiser → path → joint trajectory →
//! plan result. The only module that knows every stage.

pub mod answer_form;
pub mod arm_mode;
pub mod context;
pub mod drawing;
pub mod error;
pub mod execute;
pub mod limits;
pub mod lin_mode;
pub mod motion_step;
pub mod obstacles;
pub mod request;
pub mod result;
pub mod scene_arm;
pub mod segment;
pub mod segments_mode;
pub mod size;
pub mod spec;
pub mod validate;
pub mod validated;

pub use crate::vocabulary::{Endpoint, Mode, Warning};
pub use answer_form::apply_trajectory_form;
pub use error::PlanError;
pub use execute::{execute, execute_spec};
pub use limits::JointRateLimits;
pub use request::{Bounds, Motion, PlanRequest, Segment, TrajectoryForm};
pub use result::{PathReport, PlanResult, SegmentReport};
pub use spec::PlanSpec;
