//! Jobs: job model, bounded store, bounded worker pool, cancellation.

pub mod memory;
pub mod model;
pub mod pool;
pub mod runner;
pub mod store;

pub use memory::MemoryStore;
pub use model::{ErrorDetail, JobAccepted, JobId, JobKind, JobLinks, JobOutput, JobProgress, JobStatus, JobView};
pub use pool::{PoolStats, SubmitError, WorkerPool};
pub use runner::{EnqueueError, JobContext, JobRunner, JobWork};
pub use store::{JobPage, JobStore, ListQuery, StatusCounts, StoreError};
