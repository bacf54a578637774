//! `eyrie serve`: the HTTP service. Flags with environment fallbacks, tracing, graceful shutdown
//! on SIGTERM/SIGINT (stop accepting, let running work finish within the grace period, then
//! cancel what is left).

use std::net::SocketAddr;
use std::process::ExitCode;
use std::time::Duration;

use clap::ValueEnum;
use tracing_subscriber::EnvFilter;

use super::error::{CliError, from_flag_message};
use crate::api::http::server::{self, ConnectionLimits, DEFAULT_HEADER_TIMEOUT_SECS, DEFAULT_MAX_CONNECTIONS};
use crate::api::http::state::{
    DEFAULT_DEADLINE_MS, DEFAULT_JOB_TTL_SECS, DEFAULT_MAX_BODY_BYTES, DEFAULT_MAX_DEADLINE_MS, DEFAULT_MAX_JOBS,
    DEFAULT_MAX_ROBOT_UPLOAD_BYTES, DEFAULT_QUEUE, DEFAULT_SSE_KEEP_ALIVE_MS, MAX_SSE_KEEP_ALIVE_MS,
};
use crate::api::{AppState, ServiceConfig, app, openapi};
use crate::error_code::ErrorCode;
use crate::jobs::JobBackend;
use crate::jobs::redis::settings::default_replica_id;
use crate::jobs::redis::{RedisJobs, RedisSettings};

/// Exit code when work was cancelled because the grace period ran out.
pub const EXIT_CANCELLED: u8 = 3;
/// Exit code when a second signal stopped the process during the drain.
pub const EXIT_FORCED: u8 = 4;

/// Log line format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LogFormat {
    /// Human-readable lines.
    Text,
    /// One JSON object per line.
    Json,
}

/// Arguments of `eyrie serve`. Every flag has an environment fallback; log levels come from
/// `RUST_LOG` (default `info`).
#[derive(Debug, Clone, clap::Args)]
pub struct ServeArgs {
    /// Address to listen on.
    #[arg(long, env = "EYRIE_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,
    /// Worker threads for planning (default: the available cores).
    #[arg(long, env = "EYRIE_WORKERS", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub workers: Option<u16>,
    /// Tasks that may wait for a worker; beyond that requests get 429.
    #[arg(long, env = "EYRIE_QUEUE", default_value_t = DEFAULT_QUEUE)]
    pub queue: usize,
    /// How long finished jobs are kept (s).
    #[arg(long, env = "EYRIE_JOB_TTL_SECS", default_value_t = DEFAULT_JOB_TTL_SECS)]
    pub job_ttl_secs: u64,
    /// Most jobs kept in the store.
    #[arg(long, env = "EYRIE_MAX_JOBS", default_value_t = DEFAULT_MAX_JOBS)]
    pub max_jobs: usize,
    /// Largest request body (bytes).
    #[arg(long, env = "EYRIE_MAX_BODY_BYTES", default_value_t = DEFAULT_MAX_BODY_BYTES)]
    pub max_body_bytes: usize,
    /// Largest robot archive body of `PUT /v1/arms/{name}` (`.tar.gz` or `.zip`, bytes).
    #[arg(long, env = "EYRIE_MAX_ROBOT_UPLOAD_BYTES", default_value_t = DEFAULT_MAX_ROBOT_UPLOAD_BYTES)]
    pub max_robot_upload_bytes: usize,
    /// Deadline of `POST /v1/plan` without `deadline_ms` (ms).
    #[arg(long, env = "EYRIE_DEFAULT_DEADLINE_MS", default_value_t = DEFAULT_DEADLINE_MS)]
    pub default_deadline_ms: u64,
    /// Largest `deadline_ms` a request may ask for (ms).
    #[arg(long, env = "EYRIE_MAX_DEADLINE_MS", default_value_t = DEFAULT_MAX_DEADLINE_MS)]
    pub max_deadline_ms: u64,
    /// Log format.
    #[arg(long, env = "EYRIE_LOG_FORMAT", value_enum, default_value_t = LogFormat::Text)]
    pub log_format: LogFormat,
    /// Bearer token required on every `/v1` route (none: open).
    #[arg(long, env = "EYRIE_API_TOKEN", hide_env_values = true)]
    pub api_token: Option<String>,
    /// Comma-separated origins allowed by CORS (`*` for any); CORS is off when empty.
    #[arg(long, env = "EYRIE_CORS_ORIGINS", value_delimiter = ',')]
    pub cors_origins: Vec<String>,
    /// Time running work gets to finish after SIGTERM/SIGINT before it is cancelled (s).
    #[arg(long, env = "EYRIE_SHUTDOWN_GRACE_SECS", default_value_t = 30)]
    pub shutdown_grace_secs: u64,
    /// Time a client has to send a request's headers, from the connection's start or the end of
    /// the previous answer; also how long an idle keep-alive connection is kept (s).
    #[arg(long, env = "EYRIE_HEADER_TIMEOUT_SECS", default_value_t = DEFAULT_HEADER_TIMEOUT_SECS)]
    pub header_timeout_secs: u64,
    /// Time a client has to send a request's whole body once its headers arrived (s); `408` after.
    #[arg(long, env = "EYRIE_BODY_TIMEOUT_SECS", default_value_t = server::DEFAULT_BODY_TIMEOUT_SECS)]
    pub body_timeout_secs: u64,
    /// Most concurrent connections; a connection beyond that is closed at once.
    #[arg(long, env = "EYRIE_MAX_CONNECTIONS", default_value_t = DEFAULT_MAX_CONNECTIONS)]
    pub max_connections: usize,
    /// Job store: `memory` (this process only), or Redis shared by replicas
    /// (`redis://host:port/db`, `rediss://…`, `redis+unix:///path`).
    #[arg(long, env = "EYRIE_STORE", default_value = "memory")]
    pub store: String,
    /// This replica's unique name in the shared queue (default: host name + process id).
    #[arg(long, env = "EYRIE_REPLICA_ID")]
    pub replica_id: Option<String>,
    /// How long a running job may go without a heartbeat before another replica takes it (ms).
    #[arg(long, env = "EYRIE_LEASE_MS", default_value_t = 15_000)]
    pub lease_ms: u64,
    /// How often a running job's lease is renewed and its cancel flag read (ms).
    #[arg(long, env = "EYRIE_HEARTBEAT_MS", default_value_t = 5_000)]
    pub heartbeat_ms: u64,
    /// Most runs of one job (takeovers and hand-backs count); past it the job fails.
    #[arg(long, env = "EYRIE_MAX_ATTEMPTS", default_value_t = 3)]
    pub max_attempts: u32,
    /// Interval of keep-alive comments on an event stream while no event comes (ms, at most 15,000).
    #[arg(long, env = "EYRIE_SSE_KEEP_ALIVE_MS", default_value_t = DEFAULT_SSE_KEEP_ALIVE_MS)]
    pub sse_keep_alive_ms: u64,
    /// Print the OpenAPI document and exit.
    #[arg(long, hide = true)]
    pub print_openapi: bool,
}

impl ServeArgs {
    /// The service configuration these flags describe; a zero limit, or a default deadline above
    /// the maximum, is refused (the message names the flag).
    pub fn config(&self) -> Result<ServiceConfig, String> {
        let positive = [
            ("--queue", self.queue as u64),
            ("--job-ttl-secs", self.job_ttl_secs),
            ("--max-jobs", self.max_jobs as u64),
            ("--max-body-bytes", self.max_body_bytes as u64),
            ("--max-robot-upload-bytes", self.max_robot_upload_bytes as u64),
            ("--default-deadline-ms", self.default_deadline_ms),
            ("--max-deadline-ms", self.max_deadline_ms),
            ("--sse-keep-alive-ms", self.sse_keep_alive_ms),
        ];
        if let Some((flag, _)) = positive.iter().find(|(_, v)| *v == 0) {
            return Err(format!("{flag} must be at least 1"));
        }
        if self.default_deadline_ms > self.max_deadline_ms {
            return Err(format!(
                "--default-deadline-ms ({}) must not exceed --max-deadline-ms ({})",
                self.default_deadline_ms, self.max_deadline_ms
            ));
        }
        if self.sse_keep_alive_ms > MAX_SSE_KEEP_ALIVE_MS {
            return Err(format!("--sse-keep-alive-ms must be at most {MAX_SSE_KEEP_ALIVE_MS}"));
        }
        let defaults = ServiceConfig::default();
        Ok(ServiceConfig {
            workers: self.workers.map_or(defaults.workers, usize::from),
            queue: self.queue,
            job_ttl: Duration::from_secs(self.job_ttl_secs),
            max_jobs: self.max_jobs,
            max_body_bytes: self.max_body_bytes,
            max_robot_upload_bytes: self.max_robot_upload_bytes,
            default_deadline_ms: self.default_deadline_ms,
            max_deadline_ms: self.max_deadline_ms,
            api_token: self.api_token.clone().filter(|t| !t.is_empty()),
            cors_origins: self.cors_origins.iter().map(|o| o.trim().to_owned()).filter(|o| !o.is_empty()).collect(),
            sse_keep_alive: Duration::from_millis(self.sse_keep_alive_ms),
        })
    }

    /// The Redis settings when `--store` names Redis (checked), `None` for `memory`.
    pub fn redis_settings(&self) -> Result<Option<RedisSettings>, String> {
        if self.store == "memory" {
            return Ok(None);
        }
        let settings = RedisSettings {
            url: self.store.clone(),
            replica_id: self.replica_id.clone().unwrap_or_else(default_replica_id),
            lease: Duration::from_millis(self.lease_ms),
            heartbeat: Duration::from_millis(self.heartbeat_ms),
            max_attempts: self.max_attempts,
            max_jobs: self.max_jobs,
            job_ttl: Duration::from_secs(self.job_ttl_secs),
        };
        settings.check()?;
        Ok(Some(settings))
    }

    /// The connection limits these flags describe; zero is refused.
    pub fn connection_limits(&self) -> Result<ConnectionLimits, String> {
        if self.header_timeout_secs == 0 {
            return Err("--header-timeout-secs must be at least 1".to_owned());
        }
        if self.body_timeout_secs == 0 {
            return Err("--body-timeout-secs must be at least 1".to_owned());
        }
        if self.max_connections == 0 {
            return Err("--max-connections must be at least 1".to_owned());
        }
        Ok(ConnectionLimits {
            header_timeout: Duration::from_secs(self.header_timeout_secs),
            max_connections: self.max_connections,
            body_timeout: Duration::from_secs(self.body_timeout_secs),
        })
    }
}

/// Logs go to stderr, coloured only when it is a terminal and the format is text.
fn init_tracing(format: LogFormat) {
    use std::io::IsTerminal;
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info"));
    let ansi = format == LogFormat::Text && std::io::stderr().is_terminal();
    let builder = tracing_subscriber::fmt().with_env_filter(filter).with_writer(std::io::stderr).with_ansi(ansi);
    // A second initialisation (tests) is harmless; ignore it.
    let _ = match format {
        LogFormat::Text => builder.try_init(),
        LogFormat::Json => builder.json().try_init(),
    };
}

/// SIGINT and SIGTERM, registered once so that a second signal is never missed.
struct Signals {
    #[cfg(unix)]
    terminate: Option<tokio::signal::unix::Signal>,
}

impl Signals {
    fn new() -> Self {
        Self {
            #[cfg(unix)]
            terminate: tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()).ok(),
        }
    }

    /// Resolves at the next SIGINT or SIGTERM.
    async fn next(&mut self) {
        let interrupt = async {
            if tokio::signal::ctrl_c().await.is_err() {
                std::future::pending::<()>().await;
            }
        };
        #[cfg(unix)]
        let terminate = async {
            match self.terminate.as_mut() {
                Some(s) => drop(s.recv().await),
                None => std::future::pending::<()>().await,
            }
        };
        #[cfg(not(unix))]
        let terminate = std::future::pending::<()>();
        tokio::select! {
            () = interrupt => tracing::info!("SIGINT received"),
            () = terminate => tracing::info!("SIGTERM received"),
        }
    }
}

/// Lets the pool finish within `grace`, then cancels what is left; true when nothing was cut.
async fn drain(state: &AppState, grace: Duration) -> bool {
    let pool = state.jobs.pool().clone();
    let drained = tokio::task::spawn_blocking(move || {
        if pool.wait_idle(grace) {
            return true;
        }
        let cancelled = pool.cancel_all();
        tracing::warn!(cancelled, "grace period over; cancelling the remaining work");
        pool.wait_idle(Duration::from_secs(5));
        false
    });
    drained.await.unwrap_or(false)
}

/// How `serve` ended.
enum Stopped {
    /// Every piece of work finished within the grace period.
    Clean,
    /// Work was cancelled when the grace period ran out.
    Cancelled,
    /// A second signal stopped the process at once.
    Forced,
}

/// Time connections get to finish their answers after the pool drained.
const CLOSE_GRACE: Duration = Duration::from_secs(5);

async fn serve(args: ServeArgs) -> Result<Stopped, String> {
    let config = args.config()?;
    let limits = args.connection_limits()?;
    let redis = args.redis_settings()?;
    let mut signals = Signals::new();
    let listener =
        tokio::net::TcpListener::bind(args.bind).await.map_err(|e| format!("cannot bind {}: {e}", args.bind))?;
    let local = listener.local_addr().map_err(|e| e.to_string())?;
    tracing::info!(addr = %local, workers = config.workers, queue = config.queue, auth = config.api_token.is_some(),
        max_connections = limits.max_connections, header_timeout_s = limits.header_timeout.as_secs(), "listening");
    let mut state = AppState::new(config);
    if let Some(settings) = redis {
        let replica = settings.replica_id.clone();
        let jobs = RedisJobs::connect(settings, state.jobs.pool().clone(), state.executor.clone()).await?;
        jobs.start();
        let arms = crate::jobs::redis::arms::RedisArms::connect(&jobs.settings().url).await?;
        tracing::info!(replica, "jobs and registered arms live in Redis, shared with the other replicas");
        state = state.with_redis(jobs).with_arms(crate::api::arm_store::ArmStore::redis(arms));
    }
    let evict_every = (state.config.job_ttl / 10).clamp(Duration::from_secs(1), Duration::from_secs(60));
    let store = state.store().clone();
    tokio::spawn(async move {
        let mut tick = tokio::time::interval(evict_every);
        loop {
            tick.tick().await;
            store.evict_expired();
        }
    });
    let server = server::spawn(listener, app(state.clone()), limits, state.metrics.clone());
    signals.next().await;
    // Draining: the listener stays open so `/readyz` answers 503, the pool takes no new work,
    // running work gets the grace period, and event streams end with their final event.
    tracing::info!("shutting down: no new work; draining");
    state.begin_shutdown();
    let grace = Duration::from_secs(args.shutdown_grace_secs);
    if let JobBackend::Redis(jobs) = &state.backend {
        // Unstarted jobs go back to the queue at once; running ones get the grace period.
        jobs.shutdown(grace).await;
    }
    let stopped = tokio::select! {
        clean = drain(&state, grace) => {
            if clean { Stopped::Clean } else { Stopped::Cancelled }
        }
        () = signals.next() => return Ok(Stopped::Forced),
    };
    tokio::select! {
        closed = server.close(CLOSE_GRACE) => if !closed {
            tracing::warn!("connections still open after the drain; closing them");
        },
        () = signals.next() => return Ok(Stopped::Forced),
    }
    tracing::info!(clean = matches!(stopped, Stopped::Clean), "stopped");
    Ok(stopped)
}

/// A start-up failure: a refused flag (`--queue must …`) or an unusable address names its
/// field; anything else (the runtime, the Redis connection) is `INTERNAL` with its reason.
fn startup_error(message: &str) -> CliError {
    if message.starts_with("--") {
        return from_flag_message(message);
    }
    if message.starts_with("cannot bind") {
        return CliError::invalid("bind", message);
    }
    CliError::new(ErrorCode::Internal, message)
}

/// Runs `eyrie serve`.
#[allow(clippy::needless_pass_by_value)]
pub fn run(args: ServeArgs) -> ExitCode {
    if args.print_openapi {
        print!("{}", openapi::document_text());
        return ExitCode::SUCCESS;
    }
    init_tracing(args.log_format);
    let runtime = match tokio::runtime::Builder::new_multi_thread().enable_all().thread_name("eyrie-http").build() {
        Ok(rt) => rt,
        Err(e) => {
            return CliError::new(ErrorCode::Internal, format!("cannot start the async runtime: {e}")).report();
        }
    };
    let outcome = runtime.block_on(serve(args));
    // Worker threads still busy (a forced stop) are not waited for.
    runtime.shutdown_background();
    match outcome {
        Ok(Stopped::Clean) => ExitCode::SUCCESS,
        Ok(Stopped::Cancelled) => {
            CliError::new(ErrorCode::Cancelled, "work was cancelled at shutdown (grace period over)")
                .with_exit(EXIT_CANCELLED)
                .report()
        }
        Ok(Stopped::Forced) => {
            CliError::new(ErrorCode::Cancelled, "second signal; stopped at once").with_exit(EXIT_FORCED).report()
        }
        Err(e) => startup_error(&e).report(),
    }
}
