//! Where jobs live and run: this process (memory store + worker pool) or Redis, shared by every
//! replica. The handlers call this and do not care which.

use std::sync::Arc;

use futures_util::StreamExt;

use super::backend_error::BackendError;
use super::model::{JobId, JobUpdates, JobView};
use super::redis::RedisJobs;
use super::runner::Executor;
use super::runner::JobRunner;
use super::spec::JobSpec;
use super::store::{JobPage, ListQuery, StatusCounts};

/// The job backend.
#[derive(Clone)]
pub enum JobBackend {
    /// This process only.
    Memory(Arc<JobRunner>),
    /// Redis, shared by every replica.
    Redis(Arc<RedisJobs>),
}

impl JobBackend {
    /// Accepts `view` (queued) to run `spec`; in memory the work runs through `executor`.
    pub async fn submit(&self, view: JobView, spec: JobSpec, executor: &Executor) -> Result<JobView, BackendError> {
        match self {
            JobBackend::Memory(runner) => {
                let executor = executor.clone();
                let spec = Arc::new(spec);
                let kept = spec.clone();
                let accepted = runner.submit_view(view, Box::new(move |ctx| executor(&spec, ctx)))?;
                runner.store().keep_spec(accepted.id, kept);
                Ok(JobView::clone(&accepted))
            }
            JobBackend::Redis(redis) => redis.submit(view, &spec).await,
        }
    }

    /// The job, if known.
    pub async fn get(&self, id: JobId) -> Result<Option<JobView>, BackendError> {
        match self {
            JobBackend::Memory(runner) => Ok(runner.store().get(id).map(|v| JobView::clone(&v))),
            JobBackend::Redis(redis) => redis.get(id).await,
        }
    }

    /// The spec job `id` was submitted with, when the job is known.
    pub async fn spec(&self, id: JobId) -> Result<Option<Arc<JobSpec>>, BackendError> {
        match self {
            JobBackend::Memory(runner) => Ok(runner.store().spec(id)),
            JobBackend::Redis(redis) => Ok(redis.spec(id).await?.map(Arc::new)),
        }
    }

    /// One page of jobs, newest first.
    pub async fn list(&self, query: &ListQuery) -> Result<JobPage, BackendError> {
        match self {
            JobBackend::Memory(runner) => Ok(runner.store().list(query)),
            JobBackend::Redis(redis) => redis.list(query).await,
        }
    }

    /// Cancels a job (a queued one at once, a running one on the replica that runs it);
    /// `None` for an unknown id.
    pub async fn cancel(&self, id: JobId) -> Result<Option<JobView>, BackendError> {
        match self {
            JobBackend::Memory(runner) => Ok(runner.cancel(id).map(|v| JobView::clone(&v))),
            JobBackend::Redis(redis) => redis.cancel(id).await,
        }
    }

    /// The job's snapshots as it changes, ending after its final state; `None` when unknown.
    pub async fn updates(&self, id: JobId) -> Result<Option<JobUpdates>, BackendError> {
        match self {
            JobBackend::Memory(runner) => Ok(runner.store().subscribe(id).map(|rx| watch_updates(rx).boxed())),
            JobBackend::Redis(redis) => redis.updates(id).await,
        }
    }

    /// Jobs per status.
    pub async fn counts(&self) -> Result<StatusCounts, BackendError> {
        match self {
            JobBackend::Memory(runner) => Ok(runner.store().counts()),
            JobBackend::Redis(redis) => redis.counts().await,
        }
    }

    /// True when the store answers (always in memory; a `PING` with a short timeout on Redis).
    pub async fn store_ready(&self) -> bool {
        match self {
            JobBackend::Memory(_) => true,
            JobBackend::Redis(redis) => redis.ping().await,
        }
    }
}

/// The snapshots a watch channel carries, from the current one to the final one.
fn watch_updates(rx: tokio::sync::watch::Receiver<Arc<JobView>>) -> impl futures_util::Stream<Item = Arc<JobView>> {
    futures_util::stream::unfold(Some((rx, true)), |state| async move {
        let (mut rx, first) = state?;
        if !first && rx.changed().await.is_err() {
            return None;
        }
        let view = rx.borrow_and_update().clone();
        let next = (!view.status.is_finished()).then_some((rx, false));
        Some((view, next))
    })
}
