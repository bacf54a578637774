//! One replica's Redis job backend: its connections, its pool and the jobs it runs or
//! watches.

use std::collections::HashMap;
use std::sync::atomic::AtomicU64;
use std::sync::{Arc, Mutex};

use redis::aio::ConnectionManager;
use tokio::sync::watch;

use super::hub::Hub;
use super::running::Running;
use super::settings::RedisSettings;
use crate::jobs::backend_error::BackendError;
use crate::jobs::model::JobId;
use crate::jobs::pool::WorkerPool;
use crate::jobs::runner::Executor;

/// Counters of this replica, for `/metrics`.
#[derive(Debug, Default)]
pub struct ReplicaStats {
    /// Runs stopped because their lease was lost (token stale, or no heartbeat for a lease).
    pub leases_lost: AtomicU64,
    /// Jobs this replica took over from another (reaped after their lease expired).
    pub taken_over: AtomicU64,
    /// Jobs handed back to the queue at shutdown.
    pub handed_back: AtomicU64,
}

/// The Redis job backend of one replica.
pub struct RedisJobs {
    pub(super) settings: RedisSettings,
    pub(super) client: redis::Client,
    pub(super) conn: ConnectionManager,
    pub(super) reader: ConnectionManager,
    pub(super) pool: Arc<WorkerPool>,
    pub(super) executor: Executor,
    pub(super) running: Mutex<HashMap<JobId, Running>>,
    pub(super) hub: Hub,
    pub(super) stats: ReplicaStats,
    pub(super) stopping: watch::Sender<bool>,
}

pub(super) fn unavailable(e: &redis::RedisError) -> BackendError {
    BackendError::Unavailable(e.to_string())
}

pub(super) fn encode<T: serde::Serialize>(value: &T) -> Result<String, BackendError> {
    serde_json::to_string(value).map_err(|e| BackendError::Internal(format!("encode: {e}")))
}
