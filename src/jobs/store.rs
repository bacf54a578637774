//! The job store behind a trait, so that a store shared by several replicas can replace the
//! in-memory default ([`super::MemoryStore`]) without touching the handlers.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use serde::{Deserialize, Serialize};
use tokio::sync::watch;
use utoipa::ToSchema;

use super::model::{JobId, JobStatus, JobView};
use super::spec::JobSpec;

/// Why a job could not be stored.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StoreError {
    /// Every slot holds an unfinished job.
    #[error("the job store is full: {capacity} unfinished jobs")]
    Full {
        /// Most jobs kept at once.
        capacity: usize,
    },
}

/// Which page of jobs to list, newest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ListQuery {
    /// Jobs to skip.
    pub offset: usize,
    /// Most jobs to return.
    pub limit: usize,
    /// Only jobs in this status.
    pub status: Option<JobStatus>,
}

/// One page of jobs (without their results).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct JobPage {
    /// The jobs, newest first, without `result`.
    pub items: Vec<JobView>,
    /// Jobs matching the filter in the store.
    pub total: usize,
    /// Jobs skipped.
    pub offset: usize,
    /// Page size asked for.
    pub limit: usize,
}

/// Jobs per status, for `/metrics`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StatusCounts {
    /// Indexed like [`JobStatus::ALL`].
    pub counts: [usize; 5],
}

impl StatusCounts {
    /// The count for `status`.
    pub fn get(&self, status: JobStatus) -> usize {
        JobStatus::ALL.iter().position(|&s| s == status).map_or(0, |i| self.counts[i])
    }
}

/// Where jobs live between submission and eviction. Every method is cheap and non-blocking
/// (no I/O on the async runtime in the default store).
pub trait JobStore: Send + Sync {
    /// Stores a new job with its cancellation flag; evicts finished jobs if the store is full.
    fn insert(&self, job: JobView, cancel: Arc<AtomicBool>) -> Result<(), StoreError>;
    /// The job, if known.
    fn get(&self, id: JobId) -> Option<Arc<JobView>>;
    /// Applies `change` to the job and notifies subscribers; `None` when unknown.
    fn update(&self, id: JobId, change: &mut dyn FnMut(&mut JobView)) -> Option<Arc<JobView>>;
    /// Forgets a job (used when the pool refuses it right after insertion).
    fn remove(&self, id: JobId);
    /// Keeps the spec a job was submitted with, for as long as the job is kept.
    fn keep_spec(&self, id: JobId, spec: Arc<JobSpec>);
    /// The spec a job was submitted with, when kept.
    fn spec(&self, id: JobId) -> Option<Arc<JobSpec>>;
    /// One page of jobs, newest first.
    fn list(&self, query: &ListQuery) -> JobPage;
    /// A receiver that sees every update of the job, for Server-Sent Events.
    fn subscribe(&self, id: JobId) -> Option<watch::Receiver<Arc<JobView>>>;
    /// The job's cancellation flag, raised by `DELETE`.
    fn cancel_flag(&self, id: JobId) -> Option<Arc<AtomicBool>>;
    /// Jobs per status.
    fn counts(&self) -> StatusCounts;
    /// Drops finished jobs older than the TTL; returns how many went.
    fn evict_expired(&self) -> usize;
}
