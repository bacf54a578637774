//! Jobs on the pool: submission (store first, then pool), the run with progress and
//! cancellation, and the guarantee that an accepted job always ends in a final state.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use tokio::sync::oneshot;

use super::model::{ErrorDetail, JobId, JobKind, JobOutput, JobProgress, JobStatus, JobView, now_ms};
use super::pool::{SubmitError, WorkerPool};
use super::spec::JobSpec;
use super::store::{JobStore, StoreError};
use crate::error_code::ErrorCode;
use crate::optimize::optimizer::Progress;

/// Shortest time between two progress updates written to the store (the last one always is).
pub const PROGRESS_INTERVAL: Duration = Duration::from_millis(20);

/// Runs a job's spec on a worker thread, reporting through the context. The service provides
/// it (it also records the plan-duration metric).
pub type Executor = Arc<dyn Fn(&JobSpec, &JobContext) -> Result<JobOutput, ErrorDetail> + Send + Sync>;

/// The work of one job: runs on a worker thread, reports through the context.
pub type JobWork = Box<dyn FnOnce(&JobContext) -> Result<JobOutput, ErrorDetail> + Send>;

/// Why a job was not accepted.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EnqueueError {
    /// The pool refused it.
    #[error(transparent)]
    Pool(#[from] SubmitError),
    /// The store has no room.
    #[error(transparent)]
    Store(#[from] StoreError),
}

/// Where a job's progress reports go (the store, or a channel to the lease task).
pub type ProgressSink = Box<dyn Fn(JobProgress) + Send + Sync>;

/// What a running job sees: its cancellation flag and a progress reporter.
pub struct JobContext {
    sink: ProgressSink,
    cancel: Arc<AtomicBool>,
    started: Instant,
    last_report: Mutex<Option<Instant>>,
}

impl JobContext {
    /// A context whose progress goes to `sink` (throttled to [`PROGRESS_INTERVAL`]); the run
    /// starts now.
    pub fn with_sink(cancel: Arc<AtomicBool>, sink: ProgressSink) -> Self {
        Self { sink, cancel, started: Instant::now(), last_report: Mutex::new(None) }
    }

    /// The job's cancellation flag (raised by `DELETE /v1/jobs/{id}` or at shutdown).
    pub fn cancel_flag(&self) -> &AtomicBool {
        &self.cancel
    }

    /// Records an optimiser iteration as the job's progress, at most every
    /// [`PROGRESS_INTERVAL`] except the final iteration.
    pub fn report(&self, p: &Progress) {
        self.record(p.iteration, p.iterations, p.best_fitness, p.evaluations);
    }

    /// Records progress in any unit of work (`done` of `total`: iterations, benchmark runs),
    /// throttled like [`JobContext::report`]. A non-finite `best_fitness` is reported as `null`.
    pub fn record(&self, done: usize, total: usize, best_fitness: f64, evaluations: u64) {
        let now = Instant::now();
        {
            let mut last = self.last_report.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
            let due = last.is_none_or(|t| now.duration_since(t) >= PROGRESS_INTERVAL) || done >= total;
            if !due {
                return;
            }
            *last = Some(now);
        }
        let p = Progress { iteration: done, iterations: total, best_fitness, evaluations };
        (self.sink)(JobProgress::from_optimizer(&p, self.started.elapsed().as_secs_f64() * 1e3));
    }
}

/// Marks the job failed (it panicked) or cancelled (it never ran) unless it finished normally.
struct Finisher {
    id: JobId,
    store: Arc<dyn JobStore>,
    started: bool,
    done: bool,
}

impl Drop for Finisher {
    fn drop(&mut self) {
        if self.done {
            return;
        }
        let (status, error) = if self.started {
            tracing::error!(job = %self.id, "internal error: the job panicked");
            (JobStatus::Failed, ErrorDetail::internal("the job panicked"))
        } else {
            (JobStatus::Cancelled, ErrorDetail::new(ErrorCode::Cancelled, "the server stopped before the job ran"))
        };
        finish(self.store.as_ref(), self.id, status, None, Some(error));
    }
}

fn finish(store: &dyn JobStore, id: JobId, status: JobStatus, result: Option<JobOutput>, error: Option<ErrorDetail>) {
    let mut pending = Some((result, error));
    store.update(id, &mut |v| {
        if let Some((result, error)) = pending.take() {
            v.status = status;
            v.finished_at_ms = Some(now_ms());
            v.result = result;
            v.error = error;
        }
    });
}

/// The job store and the worker pool, together.
pub struct JobRunner {
    store: Arc<dyn JobStore>,
    pool: Arc<WorkerPool>,
}

impl JobRunner {
    /// Jobs kept in `store`, run on `pool`.
    pub fn new(store: Arc<dyn JobStore>, pool: Arc<WorkerPool>) -> Self {
        Self { store, pool }
    }

    /// The store.
    pub fn store(&self) -> &Arc<dyn JobStore> {
        &self.store
    }

    /// The pool.
    pub fn pool(&self) -> &Arc<WorkerPool> {
        &self.pool
    }

    /// Accepts a job: stores it as `queued`, then queues `work`. On refusal nothing is kept.
    pub fn submit(&self, kind: JobKind, work: JobWork) -> Result<Arc<JobView>, EnqueueError> {
        self.submit_view(JobView::queued(kind), work)
    }

    /// Like [`JobRunner::submit`], for a `queued` view the caller prepared (e.g. with its `arm`).
    pub fn submit_view(&self, view: JobView, work: JobWork) -> Result<Arc<JobView>, EnqueueError> {
        let id = view.id;
        let cancel = Arc::new(AtomicBool::new(false));
        self.store.insert(view, cancel.clone())?;
        let Some(accepted) = self.store.get(id) else {
            return Err(EnqueueError::Store(StoreError::Full { capacity: 0 }));
        };
        let finisher = Finisher { id, store: self.store.clone(), started: false, done: false };
        let sink_store = self.store.clone();
        let sink: ProgressSink = Box::new(move |progress| {
            sink_store.update(id, &mut |v| {
                if v.status == JobStatus::Running {
                    v.progress = progress;
                }
            });
        });
        let ctx = JobContext::with_sink(cancel.clone(), sink);
        let task = Box::new(move || {
            let mut finisher = finisher;
            let store = finisher.store.clone();
            let already_finished = store.get(id).is_none_or(|v| v.status.is_finished());
            if already_finished || ctx.cancel.load(Ordering::Relaxed) {
                if !already_finished {
                    let error = ErrorDetail::new(ErrorCode::Cancelled, "cancelled before it started");
                    finish(store.as_ref(), id, JobStatus::Cancelled, None, Some(error));
                }
                finisher.done = true;
                return;
            }
            finisher.started = true;
            let ctx = JobContext { started: Instant::now(), ..ctx };
            store.update(id, &mut |v| {
                v.status = JobStatus::Running;
                v.started_at_ms = Some(now_ms());
                v.attempt = 1;
            });
            let outcome = work(&ctx);
            match outcome {
                Ok(output) => finish(store.as_ref(), id, JobStatus::Succeeded, Some(output), None),
                Err(e) if e.code == ErrorCode::Cancelled => {
                    finish(store.as_ref(), id, JobStatus::Cancelled, None, Some(e))
                }
                Err(e) => finish(store.as_ref(), id, JobStatus::Failed, None, Some(e)),
            }
            finisher.done = true;
        });
        if let Err(e) = self.pool.try_submit(cancel, task) {
            self.store.remove(id);
            return Err(e.into());
        }
        Ok(accepted)
    }

    /// Cancels a job: a queued one ends at once, a running one at its next iteration.
    /// `None` for an unknown id; a finished job is returned unchanged.
    pub fn cancel(&self, id: JobId) -> Option<Arc<JobView>> {
        let flag = self.store.cancel_flag(id)?;
        flag.store(true, Ordering::Relaxed);
        self.store.update(id, &mut |v| {
            if v.status == JobStatus::Queued {
                v.status = JobStatus::Cancelled;
                v.finished_at_ms = Some(now_ms());
                v.error = Some(ErrorDetail::new(ErrorCode::Cancelled, "cancelled before it started"));
            }
        })
    }

    /// Runs `f` on the pool for a synchronous request; the receiver errs if `f` panicked, or
    /// if `cancel` was raised (the client hung up) while `f` waited, which frees its slot at once.
    pub fn run_sync<T: Send + 'static>(
        &self,
        cancel: Arc<AtomicBool>,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Result<oneshot::Receiver<T>, SubmitError> {
        let (tx, rx) = oneshot::channel();
        self.pool.try_submit_droppable(
            cancel,
            Box::new(move || {
                // The receiver may be gone (client disconnected); the result is then dropped.
                let _ = tx.send(f());
            }),
        )?;
        Ok(rx)
    }
}
