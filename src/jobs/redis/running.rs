//! A job running (or waiting for a worker) on this replica, and why it was stopped from
//! outside its worker thread.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};

/// Why a run was stopped from outside its worker thread.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Reason {
    /// Nothing stopped it.
    None = 0,
    /// A client cancelled it.
    Cancel = 1,
    /// Its lease is gone: another replica may run it, so it writes nothing.
    Lost = 2,
    /// Shutdown: it goes back to the queue.
    HandBack = 3,
}

/// A job running (or waiting for a worker) on this replica.
#[derive(Clone, Default)]
pub struct Running {
    pub(super) flag: Arc<AtomicBool>,
    reason: Arc<AtomicU8>,
    pub(super) began: Arc<AtomicBool>,
}

impl Running {
    /// Raises the cancel flag; the first reason given sticks.
    pub fn stop(&self, reason: Reason) {
        let _ = self.reason.compare_exchange(Reason::None as u8, reason as u8, Ordering::SeqCst, Ordering::SeqCst);
        self.flag.store(true, Ordering::SeqCst);
    }

    pub(super) fn reason(&self) -> Reason {
        match self.reason.load(Ordering::SeqCst) {
            1 => Reason::Cancel,
            2 => Reason::Lost,
            3 => Reason::HandBack,
            _ => Reason::None,
        }
    }
}
