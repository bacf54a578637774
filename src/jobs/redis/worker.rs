//! A replica's side of the queue: read only with free workers, claim with a fencing token,
//! run on the pool, renew the lease on its own task, write progress and the result
//! token-checked, take over expired leases (`XAUTOCLAIM`), hand work back at shutdown.

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use redis::streams::{StreamAutoClaimReply, StreamReadReply};
use tokio::sync::{oneshot, watch};

use super::replica::{RedisJobs, unavailable};
use super::running::{Reason, Running};
use super::{keys, scripts};
use crate::error_code::ErrorCode;
use crate::jobs::backend_error::BackendError;
use crate::jobs::model::{ErrorDetail, JobId, JobOutput, JobProgress, JobStatus, now_ms};
use crate::jobs::runner::{JobContext, ProgressSink};
use crate::jobs::spec::JobSpec;

/// How long one `XREADGROUP` blocks.
pub const READ_BLOCK: Duration = Duration::from_millis(1000);
/// Shortest time between two progress writes of one job (the last report always goes).
pub const PROGRESS_WRITE: Duration = Duration::from_millis(200);
/// Longest back-off between two attempts to reach Redis.
const MAX_BACKOFF: Duration = Duration::from_secs(2);

fn job_of(entry: &redis::streams::StreamId) -> Option<JobId> {
    entry.get::<String>("id").and_then(|raw| uuid::Uuid::parse_str(&raw).ok())
}

impl RedisJobs {
    /// Workers with nothing to do (neither running nor queued on the pool).
    fn free_workers(&self) -> usize {
        let pool = self.pool.stats();
        pool.workers.saturating_sub(pool.busy + pool.queued)
    }

    async fn read(&self, count: usize) -> redis::RedisResult<Vec<(String, Option<JobId>)>> {
        let mut reader = self.reader.clone();
        let reply: Option<StreamReadReply> = redis::cmd("XREADGROUP")
            .arg("GROUP")
            .arg(keys::GROUP)
            .arg(&self.settings.replica_id)
            .arg("COUNT")
            .arg(count)
            .arg("BLOCK")
            .arg(READ_BLOCK.as_millis() as u64)
            .arg("STREAMS")
            .arg(keys::queue())
            .arg(">")
            .query_async(&mut reader)
            .await?;
        Ok(reply.into_iter().flat_map(|r| r.keys).flat_map(|k| k.ids).map(|e| (e.id.clone(), job_of(&e))).collect())
    }

    /// Takes over entries idle for a whole lease (their replica died or froze).
    async fn reap(self: &Arc<Self>, count: usize) -> redis::RedisResult<usize> {
        let mut conn = self.conn.clone();
        let reply: StreamAutoClaimReply = redis::cmd("XAUTOCLAIM")
            .arg(keys::queue())
            .arg(keys::GROUP)
            .arg(&self.settings.replica_id)
            .arg(self.settings.lease.as_millis() as u64)
            .arg("0-0")
            .arg("COUNT")
            .arg(count)
            .query_async(&mut conn)
            .await?;
        let mut taken = 0;
        for entry in reply.claimed {
            if self.take(&entry.id, job_of(&entry), true).await? {
                taken += 1;
            }
        }
        Ok(taken)
    }

    /// Claims job `id` delivered as stream `entry` and starts it; true when it runs here.
    async fn take(self: &Arc<Self>, entry: &str, id: Option<JobId>, takeover: bool) -> redis::RedisResult<bool> {
        let mut conn = self.conn.clone();
        let Some(id) = id else {
            let _: () = redis::pipe()
                .xack(keys::queue(), keys::GROUP, &[entry])
                .xdel(keys::queue(), &[entry])
                .query_async(&mut conn)
                .await?;
            return Ok(false);
        };
        let max = self.settings.max_attempts;
        let gave_up = ErrorDetail::new(
            ErrorCode::Internal,
            format!("gave up after {max} attempts: every replica that ran this job stopped before it finished"),
        );
        let cancelled = ErrorDetail::new(ErrorCode::Cancelled, "cancelled");
        let json = |v: &ErrorDetail| serde_json::to_string(v).unwrap_or_default();
        let args = [
            id.to_string(),
            self.settings.replica_id.clone(),
            max.to_string(),
            now_ms().to_string(),
            entry.to_owned(),
            self.ttl_ms(),
            serde_json::to_string(&JobProgress::default()).unwrap_or_default(),
            json(&gave_up),
            json(&cancelled),
        ];
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let claim: Vec<i64> = scripts::invocation(&scripts::CLAIM, id, &args).invoke_async(&mut conn).await?;
        match claim.first().copied() {
            Some(-1) => {
                let _: () = redis::pipe()
                    .xack(keys::queue(), keys::GROUP, &[entry])
                    .xdel(keys::queue(), &[entry])
                    .query_async(&mut conn)
                    .await?;
                Ok(false)
            }
            Some(token) if token > 0 => {
                let attempt = claim.get(1).copied().unwrap_or(1);
                if takeover {
                    self.stats.taken_over.fetch_add(1, Ordering::Relaxed);
                }
                tracing::info!(job = %id, token, attempt, takeover, "claimed");
                let spec: Option<String> =
                    redis::cmd("HGET").arg(keys::job(id)).arg("spec").query_async(&mut conn).await?;
                let spec: Result<JobSpec, String> = spec
                    .ok_or_else(|| "no spec".to_owned())
                    .and_then(|s| serde_json::from_str(&s).map_err(|e| e.to_string()));
                let token = token.to_string();
                match spec {
                    Ok(spec) => self.launch(id, token, spec).await,
                    Err(e) => {
                        tracing::error!(job = %id, "internal error: stored spec unreadable: {e}");
                        let error = ErrorDetail::internal("stored spec unreadable");
                        self.finish(id, &token, Err(error), None).await;
                    }
                }
                Ok(true)
            }
            _ => Ok(false),
        }
    }

    /// Runs a claimed job on the pool and supervises it (lease, progress, result).
    async fn launch(self: &Arc<Self>, id: JobId, token: String, spec: JobSpec) {
        let run = Running::default();
        if *self.stopping.borrow() {
            self.release(id, &token).await;
            return;
        }
        self.running().insert(id, run.clone());
        let (progress_tx, progress_rx) = watch::channel(None::<JobProgress>);
        let (done_tx, done_rx) = oneshot::channel();
        let (executor, flag, began) = (self.executor.clone(), run.flag.clone(), run.began.clone());
        let task = Box::new(move || {
            began.store(true, Ordering::SeqCst);
            if flag.load(Ordering::SeqCst) {
                let _ = done_tx.send(Err(ErrorDetail::new(ErrorCode::Cancelled, "stopped before it started")));
                return;
            }
            let sink: ProgressSink = Box::new(move |p| {
                progress_tx.send_replace(Some(p));
            });
            let ctx = JobContext::with_sink(flag, sink);
            // The receiver is gone only if the supervisor was dropped (runtime shutting down).
            let _ = done_tx.send(executor(&spec, &ctx));
        });
        if self.pool.try_submit(run.flag.clone(), task).is_err() {
            self.running().remove(&id);
            self.release(id, &token).await;
            return;
        }
        tokio::spawn(self.clone().supervise(id, token, run, progress_rx, done_rx));
    }

    /// The lease task of one run: heartbeats, throttled progress writes, then the result.
    async fn supervise(
        self: Arc<Self>,
        id: JobId,
        token: String,
        run: Running,
        mut progress: watch::Receiver<Option<JobProgress>>,
        mut done: oneshot::Receiver<Result<JobOutput, ErrorDetail>>,
    ) {
        let mut beat = tokio::time::interval(self.settings.heartbeat);
        beat.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
        beat.tick().await;
        let mut last_ok = Instant::now();
        let mut last_write = Instant::now() - PROGRESS_WRITE;
        let (mut pending, mut open) = (false, true);
        let outcome = loop {
            let due = tokio::time::Instant::from_std(last_write + PROGRESS_WRITE);
            tokio::select! {
                out = &mut done => {
                    break out.unwrap_or_else(|_| {
                        tracing::error!(job = %id, "internal error: the job panicked");
                        Err(ErrorDetail::internal("the job panicked"))
                    });
                }
                _ = beat.tick() => match self.heartbeat(id, &token).await {
                    Ok(-1) => run.stop(Reason::Lost),
                    Ok(flag) => {
                        last_ok = Instant::now();
                        if flag == 1 {
                            run.stop(Reason::Cancel);
                        }
                    }
                    Err(e) => {
                        tracing::warn!(job = %id, error = %e, "heartbeat failed");
                        if last_ok.elapsed() >= self.settings.lease {
                            run.stop(Reason::Lost);
                        }
                    }
                },
                changed = progress.changed(), if open && !pending => match changed {
                    Ok(()) => pending = true,
                    Err(_) => open = false,
                },
                () = tokio::time::sleep_until(due), if pending => {
                    pending = false;
                    last_write = Instant::now();
                    let latest = *progress.borrow_and_update();
                    if let Some(p) = latest
                        && matches!(self.write_progress(id, &token, &p).await, Ok(-1))
                    {
                        run.stop(Reason::Lost);
                    }
                }
            }
        };
        self.running().remove(&id);
        let last = *progress.borrow();
        match run.reason() {
            Reason::Lost => {
                self.stats.leases_lost.fetch_add(1, Ordering::Relaxed);
                tracing::warn!(job = %id, "lease lost: this run writes nothing");
            }
            Reason::HandBack => {
                self.release(id, &token).await;
            }
            Reason::Cancel | Reason::None => self.finish(id, &token, outcome, last).await,
        }
    }

    async fn heartbeat(&self, id: JobId, token: &str) -> redis::RedisResult<i64> {
        let mut conn = self.conn.clone();
        scripts::invocation(&scripts::HEARTBEAT, id, &[token, &self.settings.replica_id]).invoke_async(&mut conn).await
    }

    async fn write_progress(&self, id: JobId, token: &str, p: &JobProgress) -> redis::RedisResult<i64> {
        let json = serde_json::to_string(p).unwrap_or_default();
        let mut conn = self.conn.clone();
        scripts::invocation(&scripts::PROGRESS, id, &[&id.to_string(), token, &json]).invoke_async(&mut conn).await
    }

    /// Writes the final state, token-checked, retrying while Redis is down for up to a lease.
    async fn finish(&self, id: JobId, token: &str, outcome: Result<JobOutput, ErrorDetail>, last: Option<JobProgress>) {
        let encoded = match &outcome {
            Ok(output) => serde_json::to_string(output).map(|r| (JobStatus::Succeeded, r, String::new())),
            Err(e) => {
                let status = if e.code == ErrorCode::Cancelled { JobStatus::Cancelled } else { JobStatus::Failed };
                serde_json::to_string(e).map(|e| (status, String::new(), e))
            }
        };
        let (status, result, error) = match encoded {
            Ok(parts) => parts,
            Err(e) => {
                tracing::error!(job = %id, "internal error: result does not encode: {e}");
                let error = ErrorDetail::internal("result does not encode");
                (JobStatus::Failed, String::new(), serde_json::to_string(&error).unwrap_or_default())
            }
        };
        let progress = serde_json::to_string(&last.unwrap_or_default()).unwrap_or_default();
        let started = Instant::now();
        loop {
            let args = [
                id.to_string(),
                token.to_owned(),
                status.as_str().to_owned(),
                result.clone(),
                error.clone(),
                now_ms().to_string(),
                self.ttl_ms(),
                progress.clone(),
            ];
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let mut conn = self.conn.clone();
            let written: redis::RedisResult<i64> =
                scripts::invocation(&scripts::FINISH, id, &args).invoke_async(&mut conn).await;
            match written {
                Ok(1) => return tracing::info!(job = %id, status = status.as_str(), "finished"),
                Ok(0) => return tracing::info!(job = %id, "already final: nothing written"),
                Ok(_) => {
                    self.stats.leases_lost.fetch_add(1, Ordering::Relaxed);
                    return tracing::warn!(job = %id, "token stale at finish: nothing written");
                }
                Err(e) if started.elapsed() < self.settings.lease => {
                    tracing::warn!(job = %id, error = %e, "cannot write the result yet; retrying");
                    tokio::time::sleep(Duration::from_millis(250)).await;
                }
                Err(e) => return tracing::error!(job = %id, error = %e, "result lost; another replica will rerun it"),
            }
        }
    }

    /// Hands a job back to the queue (new token, new entry), retrying briefly.
    async fn release(&self, id: JobId, token: &str) {
        for _ in 0..8 {
            let mut conn = self.conn.clone();
            let released: redis::RedisResult<i64> =
                scripts::invocation(&scripts::RELEASE, id, &[&id.to_string(), token]).invoke_async(&mut conn).await;
            match released {
                Ok(1) => {
                    self.stats.handed_back.fetch_add(1, Ordering::Relaxed);
                    return tracing::info!(job = %id, "handed back to the queue");
                }
                Ok(_) => return,
                Err(e) => {
                    tracing::warn!(job = %id, error = %e, "cannot hand the job back yet");
                    tokio::time::sleep(Duration::from_millis(250)).await;
                }
            }
        }
    }

    /// Stops taking jobs; hands back at once what has not started; lets running jobs finish
    /// within `grace`, then hands them back too.
    pub async fn shutdown(&self, grace: Duration) {
        self.stopping.send_replace(true);
        for run in self.running().values() {
            if !run.began.load(Ordering::SeqCst) {
                run.stop(Reason::HandBack);
            }
        }
        let deadline = Instant::now() + grace;
        while !self.running().is_empty() && Instant::now() < deadline {
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        for run in self.running().values() {
            run.stop(Reason::HandBack);
        }
        let deadline = Instant::now() + Duration::from_secs(5);
        while !self.running().is_empty() && Instant::now() < deadline {
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }
}

/// The consumer loop: reap, then read with the free workers; reconnects with back-off and
/// never exits before shutdown.
pub async fn consume(jobs: Arc<RedisJobs>) {
    let mut stopping = jobs.stopping.subscribe();
    let mut backoff = Duration::from_millis(100);
    let reap_every = jobs.settings.heartbeat.min(jobs.settings.lease / 3);
    let mut last_reap: Option<Instant> = None;
    loop {
        if *stopping.borrow() {
            return;
        }
        let free = jobs.free_workers();
        if free == 0 {
            tokio::select! {
                () = tokio::time::sleep(Duration::from_millis(20)) => {}
                _ = stopping.changed() => {}
            }
            continue;
        }
        if last_reap.is_none_or(|t| t.elapsed() >= reap_every) {
            last_reap = Some(Instant::now());
            match jobs.reap(free).await {
                Ok(0) => {}
                Ok(taken) => {
                    tracing::info!(taken, "took over jobs whose lease expired");
                    continue;
                }
                Err(e) => tracing::debug!(error = %e, "reaper"),
            }
        }
        match jobs.read(free).await {
            Ok(entries) => {
                backoff = Duration::from_millis(100);
                for (entry, id) in entries {
                    if let Err(e) = jobs.take(&entry, id, false).await {
                        tracing::warn!(error = %e, entry, "claim failed; the reaper will retry it");
                    }
                }
            }
            Err(e) => {
                if e.code() == Some("NOGROUP") {
                    let _ = jobs.ensure_group().await;
                } else {
                    tracing::warn!(error = %e, "cannot read the job queue; retrying");
                }
                tokio::select! {
                    () = tokio::time::sleep(backoff) => {}
                    _ = stopping.changed() => {}
                }
                backoff = (backoff * 2).min(MAX_BACKOFF);
            }
        }
    }
}

/// Drops the index entries of jobs past their TTL, on every replica (the script is idempotent).
pub async fn sweep(jobs: Arc<RedisJobs>) {
    let every = (jobs.settings.job_ttl / 10).clamp(Duration::from_secs(1), Duration::from_secs(60));
    let mut tick = tokio::time::interval(every);
    loop {
        tick.tick().await;
        let cutoff = now_ms().saturating_sub(u64::try_from(jobs.settings.job_ttl.as_millis()).unwrap_or(u64::MAX));
        let mut conn = jobs.conn.clone();
        let swept: Result<i64, BackendError> =
            scripts::invocation(&scripts::EVICT, uuid::Uuid::nil(), &[&cutoff.to_string()])
                .invoke_async(&mut conn)
                .await
                .map_err(|e| unavailable(&e));
        if let Err(e) = swept {
            tracing::debug!(error = %e, "sweep");
        }
    }
}
