//! The jobs this replica watches for event streams: one revision channel per job.

use std::collections::HashMap;
use std::sync::{Mutex, MutexGuard};

use tokio::sync::watch;

use crate::jobs::model::JobId;

/// The watched jobs of this replica: a revision channel per job with an open event stream.
#[derive(Default)]
pub struct Hub {
    watchers: Mutex<HashMap<JobId, watch::Sender<u64>>>,
}

impl Hub {
    fn lock(&self) -> MutexGuard<'_, HashMap<JobId, watch::Sender<u64>>> {
        self.watchers.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// A receiver woken by every published revision of job `id`.
    pub(super) fn watch(&self, id: JobId) -> watch::Receiver<u64> {
        let mut watchers = self.lock();
        watchers.retain(|_, tx| tx.receiver_count() > 0);
        watchers.entry(id).or_insert_with(|| watch::channel(0).0).subscribe()
    }

    pub(super) fn notify(&self, id: JobId, revision: u64) {
        if let Some(tx) = self.lock().get(&id) {
            tx.send_replace(revision);
        }
    }
}
