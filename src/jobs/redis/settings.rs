//! Settings of the Redis store, checked when the service starts.

use std::time::Duration;

/// Settings of the Redis store (`--store redis://…` and the lease flags).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RedisSettings {
    /// `redis://host:port/db`, `rediss://…` or `redis+unix:///path`.
    pub url: String,
    /// This process's consumer name, unique per process (a reused one blocks recovery).
    pub replica_id: String,
    /// How long a job's entry may go without a heartbeat before another replica takes it.
    pub lease: Duration,
    /// How often a running job's lease is renewed (and its cancel flag read).
    pub heartbeat: Duration,
    /// Most runs of one job (takeovers and hand-backs count); past it the job fails.
    pub max_attempts: u32,
    /// Most unfinished (queued + running) jobs in the store; beyond it submissions get 429.
    pub max_jobs: usize,
    /// How long finished jobs are kept.
    pub job_ttl: Duration,
}

/// Smallest heartbeat period accepted.
pub const MIN_HEARTBEAT: Duration = Duration::from_millis(50);

impl RedisSettings {
    /// Checks the settings: a Redis URL, a heartbeat of at least 50 ms, a lease of at least
    /// twice the heartbeat, at least one attempt, a non-empty replica id.
    pub fn check(&self) -> Result<(), String> {
        let url_ok = ["redis://", "rediss://", "redis+unix://", "unix://"].iter().any(|s| self.url.starts_with(s));
        if !url_ok {
            return Err(format!(
                "--store: `{}` is neither `memory` nor a redis://, rediss:// or redis+unix:// URL",
                self.url
            ));
        }
        if self.heartbeat < MIN_HEARTBEAT {
            return Err(format!("--heartbeat-ms: must be at least {} ms", MIN_HEARTBEAT.as_millis()));
        }
        if self.lease < self.heartbeat * 2 {
            return Err(format!(
                "--lease-ms: must be at least twice --heartbeat-ms ({} ms), got {} ms",
                self.heartbeat.as_millis(),
                self.lease.as_millis()
            ));
        }
        if self.max_attempts == 0 {
            return Err("--max-attempts: must be at least 1".to_owned());
        }
        if self.replica_id.trim().is_empty() {
            return Err("--replica-id: must not be empty".to_owned());
        }
        Ok(())
    }
}

/// The default replica id: the host name and the process id, unique per process.
pub fn default_replica_id() -> String {
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_owned())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "eyrie".to_owned());
    format!("{host}-{}", std::process::id())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> RedisSettings {
        RedisSettings {
            url: "redis://127.0.0.1:6379/0".to_owned(),
            replica_id: default_replica_id(),
            lease: Duration::from_millis(15_000),
            heartbeat: Duration::from_millis(5_000),
            max_attempts: 3,
            max_jobs: 1000,
            job_ttl: Duration::from_secs(3600),
        }
    }

    #[test]
    fn the_defaults_pass_and_each_bad_setting_is_named() {
        assert_eq!(settings().check(), Ok(()));
        let cases = [
            (RedisSettings { url: "http://x".to_owned(), ..settings() }, "--store"),
            (RedisSettings { heartbeat: Duration::from_millis(10), ..settings() }, "--heartbeat-ms"),
            (RedisSettings { lease: Duration::from_millis(9_000), ..settings() }, "--lease-ms"),
            (RedisSettings { max_attempts: 0, ..settings() }, "--max-attempts"),
            (RedisSettings { replica_id: " ".to_owned(), ..settings() }, "--replica-id"),
        ];
        for (bad, flag) in cases {
            assert!(bad.check().expect_err("refused").starts_with(flag), "{flag}");
        }
        assert!(default_replica_id().ends_with(&format!("-{}", std::process::id())));
    }
}
