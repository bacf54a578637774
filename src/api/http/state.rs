//! The service's configuration and the state every handler shares.

use std::sync::Arc;
use std::time::Duration;

use tokio::sync::watch;

use super::metrics::Metrics;
use crate::api::errors::api_error::ApiError;
use crate::jobs::redis::RedisJobs;
use crate::jobs::{Executor, JobBackend, JobRunner, JobStore, MemoryStore, WorkerPool};

/// Default queue capacity of the worker pool (tasks waiting for a worker).
pub const DEFAULT_QUEUE: usize = 64;
/// Default time finished jobs are kept (s).
pub const DEFAULT_JOB_TTL_SECS: u64 = 3600;
/// Default most jobs kept in the store.
pub const DEFAULT_MAX_JOBS: usize = 1000;
/// Default request body limit (bytes): 1 MiB.
pub const DEFAULT_MAX_BODY_BYTES: usize = 1 << 20;
/// Default limit of a robot archive body (`PUT /v1/arms/{name}` as `.tar.gz` or `.zip`): 64 MiB.
pub const DEFAULT_MAX_ROBOT_UPLOAD_BYTES: usize = 64 << 20;
/// Default deadline of a synchronous plan (ms).
pub const DEFAULT_DEADLINE_MS: u64 = 30_000;
/// Default largest `deadline_ms` a request may ask for (ms).
pub const DEFAULT_MAX_DEADLINE_MS: u64 = 120_000;
/// Default interval of keep-alive comments on an event stream (ms).
pub const DEFAULT_SSE_KEEP_ALIVE_MS: u64 = 10_000;
/// Longest keep-alive interval of an event stream `eyrie serve` accepts (ms).
pub const MAX_SSE_KEEP_ALIVE_MS: u64 = 15_000;

/// How the service runs. Every field has a flag and an environment variable in `eyrie serve`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ServiceConfig {
    /// Worker threads (default: the available cores).
    pub workers: usize,
    /// Tasks that may wait for a worker.
    pub queue: usize,
    /// How long finished jobs are kept.
    pub job_ttl: Duration,
    /// Most jobs kept in the store.
    pub max_jobs: usize,
    /// Largest request body (bytes).
    pub max_body_bytes: usize,
    /// Largest robot archive body of `PUT /v1/arms/{name}` (bytes).
    pub max_robot_upload_bytes: usize,
    /// Deadline of a synchronous plan without `deadline_ms` (ms).
    pub default_deadline_ms: u64,
    /// Largest `deadline_ms` accepted (ms).
    pub max_deadline_ms: u64,
    /// When set, every `/v1` route needs `Authorization: Bearer <token>`.
    pub api_token: Option<String>,
    /// Origins allowed by CORS; empty turns CORS off.
    pub cors_origins: Vec<String>,
    /// Interval of the keep-alive comments an event stream sends from its start while no event
    /// comes (a queued job's stream included), so proxies and clients do not time it out.
    pub sse_keep_alive: Duration,
}

impl Default for ServiceConfig {
    fn default() -> Self {
        Self {
            workers: std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
            queue: DEFAULT_QUEUE,
            job_ttl: Duration::from_secs(DEFAULT_JOB_TTL_SECS),
            max_jobs: DEFAULT_MAX_JOBS,
            max_body_bytes: DEFAULT_MAX_BODY_BYTES,
            max_robot_upload_bytes: DEFAULT_MAX_ROBOT_UPLOAD_BYTES,
            default_deadline_ms: DEFAULT_DEADLINE_MS,
            max_deadline_ms: DEFAULT_MAX_DEADLINE_MS,
            api_token: None,
            cors_origins: Vec::new(),
            sse_keep_alive: Duration::from_millis(DEFAULT_SSE_KEEP_ALIVE_MS),
        }
    }
}

impl ServiceConfig {
    /// The deadline a synchronous request gets (ms): its own, or the default; above the
    /// maximum, or zero, is refused.
    pub fn deadline_ms(&self, requested: Option<u64>) -> Result<u64, ApiError> {
        match requested {
            None => Ok(self.default_deadline_ms.min(self.max_deadline_ms)),
            Some(0) => Err(ApiError::invalid("deadline_ms", "must be at least 1 ms")),
            Some(ms) if ms > self.max_deadline_ms => Err(ApiError::invalid(
                "deadline_ms",
                format!("must be at most {} ms (the server's maximum), got {ms}", self.max_deadline_ms),
            )),
            Some(ms) => Ok(ms),
        }
    }

    /// The whole-request timeout of the HTTP layer: the maximum deadline plus 10 s.
    pub fn request_timeout(&self) -> Duration {
        Duration::from_millis(self.max_deadline_ms) + Duration::from_secs(10)
    }
}

/// What every handler shares: configuration, jobs (store + pool), metrics, shutdown signal.
#[derive(Clone)]
pub struct AppState {
    /// The configuration.
    pub config: Arc<ServiceConfig>,
    /// The job store and the worker pool.
    pub jobs: Arc<JobRunner>,
    /// Request and planning counters.
    pub metrics: Arc<Metrics>,
    shutdown: Arc<watch::Sender<bool>>,
    /// Where jobs live and run: this process (the default) or Redis, shared by replicas.
    pub backend: JobBackend,
    /// Runs a job's spec on a worker (plans and benchmarks), whichever backend holds it.
    pub executor: Executor,
    /// Arms registered with `PUT /v1/arms/{name}`.
    pub arms: Arc<crate::api::arm_store::ArmStore>,
    /// Permits of [`AppState::off_runtime`]: validations running at once.
    validators: Arc<tokio::sync::Semaphore>,
}

impl AppState {
    /// State with the in-memory job store.
    pub fn new(config: ServiceConfig) -> Self {
        let store = Arc::new(MemoryStore::new(config.max_jobs, config.job_ttl));
        Self::with_store(config, store)
    }

    /// State with any job store.
    pub fn with_store(config: ServiceConfig, store: Arc<dyn JobStore>) -> Self {
        let workers = config.workers;
        let pool = Arc::new(WorkerPool::new(config.workers, config.queue));
        let jobs = Arc::new(JobRunner::new(store, pool));
        let metrics = Arc::new(Metrics::default());
        Self {
            config: Arc::new(config),
            backend: JobBackend::Memory(jobs.clone()),
            executor: crate::jobs::execute::executor({
                let metrics = metrics.clone();
                move |seconds| metrics.observe_plan_seconds(seconds)
            }),
            jobs,
            metrics,
            shutdown: Arc::new(watch::channel(false).0),
            arms: Arc::new(crate::api::arm_store::ArmStore::default()),
            validators: Arc::new(tokio::sync::Semaphore::new(workers.max(1))),
        }
    }

    /// The same state with jobs in Redis (the pool stays this process's).
    pub fn with_redis(self, redis: Arc<RedisJobs>) -> Self {
        Self { backend: JobBackend::Redis(redis), ..self }
    }

    /// The same state with registered arms in `arms` (Redis, shared by the replicas).
    pub fn with_arms(self, arms: crate::api::arm_store::ArmStore) -> Self {
        Self { arms: Arc::new(arms), ..self }
    }

    /// Runs a request's validation `f` (parsing and building a URDF arm, resolving a scene) on
    /// tokio's blocking threads, as many at once as there are workers: off the async runtime
    /// (`/healthz` keeps answering) and outside the worker pool, so that a request that can
    /// never succeed gets its `422` even when every worker is busy and the queue is full. Given
    /// up after the default deadline (`TIMED_OUT`); a panic is `INTERNAL`.
    pub async fn off_runtime<T: Send + 'static>(&self, f: impl FnOnce() -> T + Send + 'static) -> Result<T, ApiError> {
        let deadline_ms = self.config.default_deadline_ms.min(self.config.max_deadline_ms);
        let work = async {
            let permit =
                self.validators.clone().acquire_owned().await.map_err(|_| ApiError::internal("validators closed"))?;
            // The permit is held until the work ends, even when the answer was given up.
            tokio::task::spawn_blocking(move || {
                let _permit = permit;
                f()
            })
            .await
            .map_err(|_| ApiError::internal("a validation panicked"))
        };
        tokio::time::timeout(Duration::from_millis(deadline_ms), work)
            .await
            .unwrap_or_else(|_| Err(ApiError::timed_out(deadline_ms)))
    }

    /// Runs `f` on the worker pool (CPU work never runs on the async runtime) and awaits it;
    /// a full pool is `OVERLOADED`, a panic `INTERNAL`, no answer
    /// within the default deadline `TIMED_OUT`. Dropping the future raises the flag.
    pub async fn on_pool<T: Send + 'static>(&self, f: impl FnOnce() -> T + Send + 'static) -> Result<T, ApiError> {
        self.on_pool_with(move |_| f()).await
    }

    /// [`AppState::on_pool`] for work that watches the flag raised when the answer is given up
    /// (deadline passed or client gone), so it stops instead of holding its worker.
    pub async fn on_pool_with<T: Send + 'static>(
        &self,
        f: impl FnOnce(&std::sync::atomic::AtomicBool) -> T + Send + 'static,
    ) -> Result<T, ApiError> {
        let cancel = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let _cancel_on_drop = super::peer::CancelOnDrop(cancel.clone());
        let (flag, started) = (cancel.clone(), Arc::new(std::sync::atomic::AtomicBool::new(false)));
        let started_here = started.clone();
        let answer = self.jobs.run_sync(cancel, move || {
            started_here.store(true, std::sync::atomic::Ordering::Relaxed);
            f(&flag)
        })?;
        let deadline_ms = self.config.default_deadline_ms.min(self.config.max_deadline_ms);
        let outcome = tokio::select! {
            outcome = tokio::time::timeout(Duration::from_millis(deadline_ms), answer) => outcome,
            () = super::peer::closed_while_queued(&started) => return Err(ApiError::client_gone()),
        };
        match outcome {
            Ok(done) => done.map_err(|_| ApiError::internal("a pool task panicked")),
            Err(_) => Err(ApiError::timed_out(deadline_ms)),
        }
    }

    /// The job store.
    pub fn store(&self) -> &Arc<dyn JobStore> {
        self.jobs.store()
    }

    /// Starts shutting down: `/readyz` turns 503, event streams end, the pool refuses new work.
    pub fn begin_shutdown(&self) {
        self.shutdown.send_replace(true);
        self.jobs.pool().close();
    }

    /// True once [`AppState::begin_shutdown`] was called.
    pub fn shutting_down(&self) -> bool {
        *self.shutdown.borrow()
    }

    /// Resolves when shutdown begins.
    pub fn shutdown_signal(&self) -> impl Future<Output = ()> + Send + 'static {
        let mut rx = self.shutdown.subscribe();
        async move {
            // An error means the sender is gone, which also ends the wait.
            let _ = rx.wait_for(|&down| down).await;
        }
    }
}
