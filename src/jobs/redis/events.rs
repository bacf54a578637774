//! Progress and cancel across replicas: one pub/sub connection per replica (job updates by
//! pattern, cancel requests), a hub that wakes the event streams of the jobs being watched, and
//! the streams themselves (subscribe first, then the snapshot, drop older revisions, poll as a
//! fallback because pub/sub may drop messages).

use std::sync::Arc;
use std::time::Duration;

use futures_util::StreamExt;
use tokio::sync::watch;

use super::keys::{self, Record};
use super::replica::RedisJobs;
use super::running::Reason;
use crate::jobs::backend_error::BackendError;
use crate::jobs::model::JobId;
use crate::jobs::model::JobUpdates;

/// How often an event stream reads the job even without a notification.
pub const POLL: Duration = Duration::from_millis(500);

impl RedisJobs {
    fn on_message(&self, msg: &redis::Msg) {
        let channel = msg.get_channel_name();
        let Ok(payload) = msg.get_payload::<String>() else { return };
        if channel == keys::CANCEL_CHANNEL {
            if let Ok(id) = uuid::Uuid::parse_str(&payload)
                && let Some(run) = self.running().get(&id)
            {
                run.stop(Reason::Cancel);
            }
        } else if let Some(raw) = channel.strip_prefix(keys::EVENTS_PREFIX)
            && let Ok(id) = uuid::Uuid::parse_str(raw)
        {
            self.hub.notify(id, payload.parse().unwrap_or(0));
        }
    }

    /// The job's snapshots, from the current one to the final one, whichever replica runs it.
    pub async fn updates(self: &Arc<Self>, id: JobId) -> Result<Option<JobUpdates>, BackendError> {
        let rx = self.hub.watch(id);
        let Some(first) = self.record(id, true).await? else { return Ok(None) };
        let state = Follow { jobs: self.clone(), id, rx, alive: true, last: 0, next: Some(first), done: false };
        Ok(Some(futures_util::stream::unfold(state, Follow::step).boxed()))
    }
}

struct Follow {
    jobs: Arc<RedisJobs>,
    id: JobId,
    rx: watch::Receiver<u64>,
    alive: bool,
    last: u64,
    next: Option<Record>,
    done: bool,
}

impl Follow {
    async fn step(mut self) -> Option<(Arc<crate::jobs::JobView>, Self)> {
        loop {
            if let Some(record) = self.next.take() {
                self.last = record.revision;
                self.done = record.view.status.is_finished();
                return Some((Arc::new(record.view), self));
            }
            if self.done {
                return None;
            }
            if self.alive {
                tokio::select! {
                    changed = self.rx.changed() => self.alive = changed.is_ok(),
                    () = tokio::time::sleep(POLL) => {}
                }
            } else {
                tokio::time::sleep(POLL).await;
            }
            match self.jobs.record(self.id, false).await {
                Ok(Some(r)) if r.revision > self.last => {
                    self.next = if r.view.status.is_finished() {
                        match self.jobs.record(self.id, true).await {
                            Ok(Some(whole)) => Some(whole),
                            _ => Some(r),
                        }
                    } else {
                        Some(r)
                    };
                }
                Ok(Some(_)) | Err(_) => {}
                Ok(None) => return None,
            }
        }
    }
}

/// The pub/sub listener: reconnects with back-off and never exits.
pub async fn listen(jobs: Arc<RedisJobs>) {
    loop {
        match jobs.client.get_async_pubsub().await {
            Ok(mut pubsub) => {
                let subscribed =
                    pubsub.psubscribe(keys::EVENTS_PATTERN).await.and(pubsub.subscribe(keys::CANCEL_CHANNEL).await);
                match subscribed {
                    Ok(()) => {
                        tracing::debug!("subscribed to job events and cancels");
                        let mut messages = pubsub.into_on_message();
                        while let Some(msg) = messages.next().await {
                            jobs.on_message(&msg);
                        }
                        tracing::warn!("pub/sub connection lost; reconnecting");
                    }
                    Err(e) => tracing::warn!(error = %e, "cannot subscribe"),
                }
            }
            Err(e) => tracing::debug!(error = %e, "pub/sub: Redis not reachable"),
        }
        tokio::time::sleep(Duration::from_millis(500)).await;
    }
}
