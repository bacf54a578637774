//! Jobs: job model, bounded store, bounded worker pool, cancellation; the Redis store shared by
//! replicas.

pub mod backend;
pub mod backend_error;
pub mod execute;
pub mod memory;
pub mod model;
pub mod pool;
pub mod redis;
pub mod runner;
pub mod spec;
pub mod store;

pub use backend::JobBackend;
pub use backend_error::BackendError;
pub use memory::MemoryStore;
pub use model::{
    ErrorDetail, JobAccepted, JobId, JobKind, JobLinks, JobOutput, JobProgress, JobStatus, JobUpdates, JobView,
};
pub use pool::{PoolStats, SubmitError, WorkerPool};
pub use runner::{EnqueueError, Executor, JobContext, JobRunner, JobWork, ProgressSink};
pub use spec::JobSpec;
pub use store::{JobPage, JobStore, ListQuery, StatusCounts, StoreError};
