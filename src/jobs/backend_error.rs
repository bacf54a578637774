//! Why a job backend (memory or Redis) could not answer.

use super::runner::EnqueueError;

/// Why the backend could not answer.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BackendError {
    /// The job was refused (full store or pool, shutting down).
    #[error(transparent)]
    Enqueue(#[from] EnqueueError),
    /// The shared store is unreachable; the client should retry.
    #[error("the job store is unreachable: {0}")]
    Unavailable(String),
    /// A stored job could not be read or written (a bug, not the client's fault).
    #[error("job store: {0}")]
    Internal(String),
}
