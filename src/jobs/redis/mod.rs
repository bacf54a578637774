//! The Redis job store, shared by every replica: jobs are hashes, the queue is a stream with a
//! consumer group, leases are the entries' idle time (Redis's clock), every write is a
//! token-fenced Lua script, progress and cancel travel over pub/sub.

pub mod arms;
pub mod events;
mod hub;
pub mod keys;
mod replica;
mod running;
pub mod scripts;
pub mod settings;
pub mod worker;

use std::collections::HashMap;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use redis::AsyncCommands;
use redis::aio::{ConnectionManager, ConnectionManagerConfig};
use tokio::sync::watch;

use self::hub::Hub;
use self::keys::Record;
pub use self::replica::{RedisJobs, ReplicaStats};
use self::replica::{encode, unavailable};
use self::running::{Reason, Running};
pub use self::settings::RedisSettings;
use super::backend_error::BackendError;
use super::model::{ErrorDetail, JobId, JobKind, JobStatus, JobView, now_ms};
use super::pool::{SubmitError, WorkerPool};
use super::runner::EnqueueError;
use super::runner::Executor;
use super::spec::JobSpec;
use super::store::{JobPage, ListQuery, StatusCounts, StoreError};
use crate::error_code::ErrorCode;

/// How long a request to Redis may take before it counts as a failure.
pub const RESPONSE_TIMEOUT: Duration = Duration::from_secs(2);
/// How long `/readyz` waits for `PING`.
pub const PING_TIMEOUT: Duration = Duration::from_millis(500);
/// How long a replica keeps trying to reach Redis when it starts.
pub const START_TIMEOUT: Duration = Duration::from_secs(30);

/// Fields of a job hash that a listing or a progress event shows (no result, spec or arm).
const SUMMARY_FIELDS: [&str; 10] =
    ["status", "kind", "created", "started", "finished", "progress", "error", "replica", "attempt", "rev"];

async fn manager(client: &redis::Client, response: Duration) -> redis::RedisResult<ConnectionManager> {
    let config = ConnectionManagerConfig::new()
        .set_response_timeout(Some(response))
        .set_connection_timeout(Some(Duration::from_secs(1)))
        .set_number_of_retries(1)
        .set_max_delay(Duration::from_secs(1));
    ConnectionManager::new_with_config(client.clone(), config).await
}

impl RedisJobs {
    /// Connects (retrying for [`START_TIMEOUT`]) and creates the consumer group; jobs run on
    /// `pool` through `executor`. Call [`RedisJobs::start`] to begin taking work.
    pub async fn connect(
        settings: RedisSettings,
        pool: Arc<WorkerPool>,
        executor: Executor,
    ) -> Result<Arc<Self>, String> {
        let client = redis::Client::open(settings.url.as_str()).map_err(|e| format!("--store: {e}"))?;
        let started = std::time::Instant::now();
        let (conn, reader) = loop {
            let both = async {
                let conn = manager(&client, RESPONSE_TIMEOUT).await?;
                let reader = manager(&client, worker::READ_BLOCK + RESPONSE_TIMEOUT).await?;
                Ok::<_, redis::RedisError>((conn, reader))
            };
            match both.await {
                Ok(both) => break both,
                Err(e) if started.elapsed() < START_TIMEOUT => {
                    tracing::warn!(error = %e, "Redis is not reachable yet; retrying");
                    tokio::time::sleep(Duration::from_millis(500)).await;
                }
                Err(e) => return Err(format!("cannot reach Redis at the --store URL: {e}")),
            }
        };
        let jobs = Arc::new(Self {
            settings,
            client,
            conn,
            reader,
            pool,
            executor,
            running: Mutex::new(HashMap::new()),
            hub: Hub::default(),
            stats: ReplicaStats::default(),
            stopping: watch::channel(false).0,
        });
        jobs.ensure_group().await.map_err(|e| format!("cannot create the consumer group: {e}"))?;
        Ok(jobs)
    }

    /// Starts this replica's tasks: the consumer (with its reaper), the pub/sub listener and
    /// the index sweep.
    pub fn start(self: &Arc<Self>) {
        tokio::spawn(worker::consume(self.clone()));
        tokio::spawn(events::listen(self.clone()));
        tokio::spawn(worker::sweep(self.clone()));
    }

    /// The settings.
    pub fn settings(&self) -> &RedisSettings {
        &self.settings
    }

    /// This replica's counters.
    pub fn stats(&self) -> &ReplicaStats {
        &self.stats
    }

    fn running(&self) -> MutexGuard<'_, HashMap<JobId, Running>> {
        // Every change is one insert or remove, so a poisoned lock is still consistent.
        self.running.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    async fn ensure_group(&self) -> redis::RedisResult<()> {
        let mut conn = self.conn.clone();
        let created: redis::RedisResult<()> = redis::cmd("XGROUP")
            .arg("CREATE")
            .arg(keys::queue())
            .arg(keys::GROUP)
            .arg("0")
            .arg("MKSTREAM")
            .query_async(&mut conn)
            .await;
        match created {
            Err(e) if e.code() == Some("BUSYGROUP") => Ok(()),
            other => other,
        }
    }

    /// Queues a job: one script writes the hash, indexes it and adds it to the stream. Past
    /// `max_jobs` unfinished jobs it is refused (`429`); Redis down is `503`.
    pub async fn submit(&self, view: JobView, spec: &JobSpec) -> Result<JobView, BackendError> {
        if *self.stopping.borrow() {
            return Err(EnqueueError::Pool(SubmitError::ShuttingDown).into());
        }
        let id = view.id.to_string();
        let kind = match view.kind {
            JobKind::Plan => "plan",
            JobKind::Benchmark => "benchmark",
            JobKind::Mbm => "mbm",
        };
        let arm = view.arm.as_ref().map(encode).transpose()?.unwrap_or_default();
        let args = [
            id.as_str(),
            &self.settings.max_jobs.to_string(),
            kind,
            &view.created_at_ms.to_string(),
            &encode(spec)?,
            &arm,
            &encode(&view.progress)?,
        ];
        let mut conn = self.conn.clone();
        let queued: i64 = scripts::invocation(&scripts::SUBMIT, view.id, &args)
            .invoke_async(&mut conn)
            .await
            .map_err(|e| unavailable(&e))?;
        if queued == 0 {
            return Err(EnqueueError::Store(StoreError::Full { capacity: self.settings.max_jobs }).into());
        }
        Ok(view)
    }

    /// The stored record of job `id`, whole or as a summary (no result, arm or spec).
    async fn record(&self, id: JobId, whole: bool) -> Result<Option<Record>, BackendError> {
        let mut conn = self.conn.clone();
        let fields: HashMap<String, String> = if whole {
            conn.hgetall(keys::job(id)).await.map_err(|e| unavailable(&e))?
        } else {
            let values: Vec<Option<String>> = redis::cmd("HMGET")
                .arg(keys::job(id))
                .arg(&SUMMARY_FIELDS[..])
                .query_async(&mut conn)
                .await
                .map_err(|e| unavailable(&e))?;
            SUMMARY_FIELDS.iter().zip(values).filter_map(|(k, v)| v.map(|v| ((*k).to_owned(), v))).collect()
        };
        keys::parse(id, &fields, whole).map_err(|e| BackendError::Internal(format!("job {id}: {e}")))
    }

    /// The job, whichever replica created or runs it.
    pub async fn get(&self, id: JobId) -> Result<Option<JobView>, BackendError> {
        Ok(self.record(id, true).await?.map(|r| r.view))
    }

    /// The spec job `id` was submitted with, whichever replica took it.
    pub async fn spec(&self, id: JobId) -> Result<Option<JobSpec>, BackendError> {
        let mut conn = self.conn.clone();
        let text: Option<String> = redis::cmd("HGET")
            .arg(keys::job(id))
            .arg("spec")
            .query_async(&mut conn)
            .await
            .map_err(|e| unavailable(&e))?;
        text.map(|t| serde_json::from_str(&t).map_err(|e| BackendError::Internal(format!("job {id}: spec: {e}"))))
            .transpose()
    }

    /// One page of jobs, newest first: the same list on every replica.
    pub async fn list(&self, query: &ListQuery) -> Result<JobPage, BackendError> {
        let key = query.status.map_or_else(keys::all, keys::status_set);
        let mut conn = self.conn.clone();
        let total: usize = conn.zcard(&key).await.map_err(|e| unavailable(&e))?;
        let mut items = Vec::new();
        if query.offset < total && query.limit > 0 {
            let last = query.offset + query.limit - 1;
            let ids: Vec<String> = redis::cmd("ZREVRANGE")
                .arg(&key)
                .arg(query.offset)
                .arg(last)
                .query_async(&mut conn)
                .await
                .map_err(|e| unavailable(&e))?;
            for raw in ids {
                let Ok(id) = uuid::Uuid::parse_str(&raw) else { continue };
                if let Some(record) = self.record(id, false).await? {
                    items.push(record.view);
                }
            }
        }
        Ok(JobPage { items, total, offset: query.offset, limit: query.limit })
    }

    /// Cancels a job: a queued one at once; a running one gets the flag and a broadcast, so the
    /// replica running it stops within one heartbeat even if it missed the broadcast.
    pub async fn cancel(&self, id: JobId) -> Result<Option<JobView>, BackendError> {
        let error = encode(&ErrorDetail::new(ErrorCode::Cancelled, "cancelled before it started"))?;
        let args = [id.to_string(), now_ms().to_string(), self.ttl_ms(), error];
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let mut conn = self.conn.clone();
        let outcome: i64 = scripts::invocation(&scripts::CANCEL, id, &args)
            .invoke_async(&mut conn)
            .await
            .map_err(|e| unavailable(&e))?;
        if outcome < 0 {
            return Ok(None);
        }
        if let Some(run) = self.running().get(&id) {
            run.stop(Reason::Cancel);
        }
        self.get(id).await
    }

    /// Jobs per status, over every replica.
    pub async fn counts(&self) -> Result<StatusCounts, BackendError> {
        let mut pipe = redis::pipe();
        for status in JobStatus::ALL {
            pipe.zcard(keys::status_set(status));
        }
        let mut conn = self.conn.clone();
        let counts: Vec<usize> = pipe.query_async(&mut conn).await.map_err(|e| unavailable(&e))?;
        let mut out = StatusCounts::default();
        for (slot, n) in out.counts.iter_mut().zip(counts) {
            *slot = n;
        }
        Ok(out)
    }

    /// True when Redis answers `PING` within [`PING_TIMEOUT`].
    pub async fn ping(&self) -> bool {
        let mut conn = self.conn.clone();
        let ping = redis::cmd("PING");
        matches!(tokio::time::timeout(PING_TIMEOUT, ping.query_async::<String>(&mut conn)).await, Ok(Ok(_)))
    }

    /// `/metrics` figures of this replica: shared queue depth (NaN when Redis is unreachable),
    /// jobs running here, leases lost, jobs taken over and handed back.
    pub async fn metrics_figures(&self) -> Vec<ReplicaFigure> {
        let depth = match self.counts().await {
            Ok(c) => c.get(JobStatus::Queued) as f64,
            Err(_) => f64::NAN,
        };
        let running = self.running().len() as f64;
        let count = |n: &std::sync::atomic::AtomicU64| n.load(Ordering::Relaxed) as f64;
        let figures = [
            ("eyrie_replica_queue_depth", false, "Jobs queued in the shared store", depth),
            ("eyrie_replica_running", false, "Jobs running on this replica", running),
            (
                "eyrie_replica_leases_lost",
                true,
                "Runs this replica stopped because it lost their lease",
                count(&self.stats.leases_lost),
            ),
            (
                "eyrie_replica_jobs_taken_over",
                true,
                "Jobs this replica took over after another's lease expired",
                count(&self.stats.taken_over),
            ),
            (
                "eyrie_replica_jobs_handed_back",
                true,
                "Jobs this replica handed back to the queue at shutdown",
                count(&self.stats.handed_back),
            ),
        ];
        figures
            .into_iter()
            .map(|(name, counter, help, value)| ReplicaFigure {
                name,
                help,
                counter,
                value,
                replica: self.settings.replica_id.clone(),
            })
            .collect()
    }

    fn ttl_ms(&self) -> String {
        self.settings.job_ttl.as_millis().max(1).to_string()
    }
}

/// One figure of a replica for `/metrics`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplicaFigure {
    /// Metric name; for a counter without the `_total` suffix the exposition adds.
    pub name: &'static str,
    /// One line of help.
    pub help: &'static str,
    /// A counter (else a gauge).
    pub counter: bool,
    /// The value (NaN when unknown).
    pub value: f64,
    /// This replica's id (the `replica` label).
    pub replica: String,
}
