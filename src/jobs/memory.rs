//! The in-memory job store: bounded in count, finished jobs evicted after a TTL.

use std::collections::HashMap;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use tokio::sync::watch;

use super::model::{JobId, JobStatus, JobView};
use super::spec::JobSpec;
use super::store::{JobPage, JobStore, ListQuery, StatusCounts, StoreError};

struct Record {
    view: watch::Sender<Arc<JobView>>,
    cancel: Arc<AtomicBool>,
    inserted: u64,
    finished: Option<Instant>,
    spec: Option<Arc<JobSpec>>,
}

struct Inner {
    jobs: HashMap<JobId, Record>,
    next_seq: u64,
}

/// The default [`JobStore`]: a map behind a mutex, at most `capacity` jobs, finished jobs kept
/// for `ttl`.
pub struct MemoryStore {
    inner: Mutex<Inner>,
    capacity: usize,
    ttl: Duration,
}

impl MemoryStore {
    /// A store of at most `capacity` jobs (at least 1), finished jobs kept for `ttl`.
    pub fn new(capacity: usize, ttl: Duration) -> Self {
        Self { inner: Mutex::new(Inner { jobs: HashMap::new(), next_seq: 0 }), capacity: capacity.max(1), ttl }
    }

    fn lock(&self) -> MutexGuard<'_, Inner> {
        // A panic while holding the lock cannot leave a record half-written (every change is one
        // assignment), so a poisoned lock is still usable.
        self.inner.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    fn evict_locked(&self, inner: &mut Inner, now: Instant) -> usize {
        let before = inner.jobs.len();
        inner.jobs.retain(|_, r| r.finished.is_none_or(|t| now.duration_since(t) < self.ttl));
        before - inner.jobs.len()
    }

    fn evict_oldest_finished(inner: &mut Inner) -> bool {
        let oldest = inner.jobs.iter().filter(|(_, r)| r.finished.is_some()).min_by_key(|(_, r)| r.finished);
        match oldest.map(|(id, _)| *id) {
            Some(id) => inner.jobs.remove(&id).is_some(),
            None => false,
        }
    }
}

impl JobStore for MemoryStore {
    fn insert(&self, job: JobView, cancel: Arc<AtomicBool>) -> Result<(), StoreError> {
        let mut inner = self.lock();
        if inner.jobs.len() >= self.capacity {
            self.evict_locked(&mut inner, Instant::now());
        }
        while inner.jobs.len() >= self.capacity {
            if !Self::evict_oldest_finished(&mut inner) {
                return Err(StoreError::Full { capacity: self.capacity });
            }
        }
        let seq = inner.next_seq;
        inner.next_seq += 1;
        let finished = job.status.is_finished().then(Instant::now);
        let (view, _) = watch::channel(Arc::new(job));
        let id = view.borrow().id;
        inner.jobs.insert(id, Record { view, cancel, inserted: seq, finished, spec: None });
        Ok(())
    }

    fn get(&self, id: JobId) -> Option<Arc<JobView>> {
        self.lock().jobs.get(&id).map(|r| r.view.borrow().clone())
    }

    fn update(&self, id: JobId, change: &mut dyn FnMut(&mut JobView)) -> Option<Arc<JobView>> {
        let mut inner = self.lock();
        let record = inner.jobs.get_mut(&id)?;
        let mut view = JobView::clone(&record.view.borrow());
        change(&mut view);
        if view.status.is_finished() && record.finished.is_none() {
            record.finished = Some(Instant::now());
        }
        let view = Arc::new(view);
        record.view.send_replace(view.clone());
        Some(view)
    }

    fn remove(&self, id: JobId) {
        self.lock().jobs.remove(&id);
    }

    fn keep_spec(&self, id: JobId, spec: Arc<JobSpec>) {
        if let Some(record) = self.lock().jobs.get_mut(&id) {
            record.spec = Some(spec);
        }
    }

    fn spec(&self, id: JobId) -> Option<Arc<JobSpec>> {
        self.lock().jobs.get(&id).and_then(|r| r.spec.clone())
    }

    fn list(&self, query: &ListQuery) -> JobPage {
        let inner = self.lock();
        let mut matching: Vec<(&u64, Arc<JobView>)> = inner
            .jobs
            .values()
            .map(|r| (&r.inserted, r.view.borrow().clone()))
            .filter(|(_, v)| query.status.is_none_or(|s| v.status == s))
            .collect();
        matching.sort_by(|a, b| b.0.cmp(a.0));
        let total = matching.len();
        let items = matching.iter().skip(query.offset).take(query.limit).map(|(_, v)| v.summary()).collect();
        JobPage { items, total, offset: query.offset, limit: query.limit }
    }

    fn subscribe(&self, id: JobId) -> Option<watch::Receiver<Arc<JobView>>> {
        self.lock().jobs.get(&id).map(|r| r.view.subscribe())
    }

    fn cancel_flag(&self, id: JobId) -> Option<Arc<AtomicBool>> {
        self.lock().jobs.get(&id).map(|r| r.cancel.clone())
    }

    fn counts(&self) -> StatusCounts {
        let mut counts = StatusCounts::default();
        for r in self.lock().jobs.values() {
            let status = r.view.borrow().status;
            if let Some(i) = JobStatus::ALL.iter().position(|&s| s == status) {
                counts.counts[i] += 1;
            }
        }
        counts
    }

    fn evict_expired(&self) -> usize {
        let mut inner = self.lock();
        self.evict_locked(&mut inner, Instant::now())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jobs::model::JobKind;

    fn finished(store: &MemoryStore) -> JobId {
        let job = JobView::queued(JobKind::Plan);
        let id = job.id;
        store.insert(job, Arc::default()).expect("room");
        store.update(id, &mut |v| v.status = JobStatus::Succeeded);
        id
    }

    #[test]
    fn finished_jobs_expire_after_the_ttl_and_running_ones_stay() {
        let store = MemoryStore::new(10, Duration::from_millis(30));
        let done = finished(&store);
        let running = JobView::queued(JobKind::Plan);
        let running_id = running.id;
        store.insert(running, Arc::default()).expect("room");
        assert_eq!(store.evict_expired(), 0);
        std::thread::sleep(Duration::from_millis(40));
        assert_eq!(store.evict_expired(), 1);
        assert!(store.get(done).is_none());
        assert!(store.get(running_id).is_some());
    }

    #[test]
    fn a_full_store_drops_the_oldest_finished_job_and_refuses_when_all_are_unfinished() {
        let store = MemoryStore::new(2, Duration::from_secs(3600));
        let first = finished(&store);
        let second = finished(&store);
        let third = finished(&store);
        assert!(store.get(first).is_none());
        assert!(store.get(second).is_some() && store.get(third).is_some());
        let store = MemoryStore::new(1, Duration::from_secs(3600));
        store.insert(JobView::queued(JobKind::Plan), Arc::default()).expect("room");
        assert_eq!(store.insert(JobView::queued(JobKind::Plan), Arc::default()), Err(StoreError::Full { capacity: 1 }));
    }

    #[test]
    fn lists_newest_first_with_paging_and_a_status_filter() {
        let store = MemoryStore::new(10, Duration::from_secs(3600));
        let ids: Vec<JobId> = (0..3).map(|_| finished(&store)).collect();
        store.insert(JobView::queued(JobKind::Plan), Arc::default()).expect("room");
        let page = store.list(&ListQuery { offset: 1, limit: 2, status: Some(JobStatus::Succeeded) });
        assert_eq!(page.total, 3);
        assert_eq!(page.items.iter().map(|v| v.id).collect::<Vec<_>>(), vec![ids[1], ids[0]]);
        assert_eq!(store.counts().get(JobStatus::Queued), 1);
    }
}
