//! The pipeline: plan request JSON → validated problem → optimiser → path → joint trajectory →
//! plan result. The only module that knows every stage.

pub mod arm;
pub mod error;
pub mod execute;
pub mod motion_step;
pub mod obstacles;
pub mod request;
pub mod result;
pub mod validate;

pub use error::PlanError;
pub use execute::execute;
pub use request::{Bounds, Endpoint, Mode, PlanRequest};
pub use result::{PathReport, PlanResult, Warning};
