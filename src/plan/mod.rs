//! The pipeline: plan request JSON → validated problem → optimiser → path → joint trajectory →
//! plan result. The only module that knows every stage.

pub mod error;
pub mod request;
pub mod result;

pub use error::PlanError;
pub use request::{Bounds, Endpoint, Mode, PlanRequest};
pub use result::{PathReport, PlanResult, Warning};
