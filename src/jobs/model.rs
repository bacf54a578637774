//! The job model: what a client sees of a job (status, progress, result or error).

use std::sync::Arc;

use futures_util::stream::BoxStream;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use uuid::Uuid;

use crate::benchmark::BenchReport;
use crate::kinematics::ArmSpec;
use crate::mbm::MbmReport;
use crate::optimize::optimizer::Progress;
use crate::pipeline::{PlanError, PlanResult};

/// A job id: a random UUIDv4.
pub type JobId = Uuid;

/// Where a job is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum JobStatus {
    /// Accepted, waiting for a worker.
    Queued,
    /// A worker is running it.
    Running,
    /// Finished with a result.
    Succeeded,
    /// Finished with an error.
    Failed,
    /// Stopped on request (or by shutdown) before it finished.
    Cancelled,
}

impl JobStatus {
    /// Every status, in life order.
    pub const ALL: [JobStatus; 5] =
        [JobStatus::Queued, JobStatus::Running, JobStatus::Succeeded, JobStatus::Failed, JobStatus::Cancelled];

    /// True for `succeeded`, `failed` and `cancelled`.
    pub fn is_finished(self) -> bool {
        matches!(self, JobStatus::Succeeded | JobStatus::Failed | JobStatus::Cancelled)
    }

    /// The status as it appears in JSON.
    pub fn as_str(self) -> &'static str {
        match self {
            JobStatus::Queued => "queued",
            JobStatus::Running => "running",
            JobStatus::Succeeded => "succeeded",
            JobStatus::Failed => "failed",
            JobStatus::Cancelled => "cancelled",
        }
    }
}

/// What a job computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum JobKind {
    /// One plan request (`POST /v1/jobs`).
    Plan,
    /// A Table 2 benchmark run (`POST /v1/benchmarks`).
    Benchmark,
    /// A MotionBenchMaker run (`POST /v1/benchmarks` with `problems`).
    Mbm,
}

/// Progress of a running job, from the optimiser's per-iteration observer.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, ToSchema)]
pub struct JobProgress {
    /// Iterations completed (1-based; 0 before the first).
    pub iteration: usize,
    /// Iterations planned.
    pub iterations: usize,
    /// Best objective value so far (mm for plans, eq. 28); `null` before the first finite one.
    pub best_fitness: Option<f64>,
    /// Objective evaluations so far.
    pub evaluations: u64,
    /// Time since the job started running (ms).
    pub elapsed_ms: f64,
}

impl JobProgress {
    /// The progress after an optimiser iteration, `elapsed_ms` since the job started.
    pub fn from_optimizer(p: &Progress, elapsed_ms: f64) -> Self {
        Self {
            iteration: p.iteration,
            iterations: p.iterations,
            best_fitness: p.best_fitness.is_finite().then_some(p.best_fitness),
            evaluations: p.evaluations,
            elapsed_ms,
        }
    }
}

pub use crate::error_code::{ErrorDetail, INTERNAL_MESSAGE};

impl From<&PlanError> for ErrorDetail {
    fn from(e: &PlanError) -> Self {
        match e {
            // The caller logs the detail (the API's middleware, the job runner).
            PlanError::Internal(detail) => Self::internal(detail),
            PlanError::InvalidRequest { message, .. } => {
                Self { code: e.code(), message: message.clone(), field: e.field().map(str::to_owned), details: None }
            }
            _ => Self {
                code: e.code(),
                message: e.to_string(),
                field: e.field().map(str::to_owned),
                details: e.details(),
            },
        }
    }
}

/// What a finished job produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(untagged)]
pub enum JobOutput {
    /// A plan job's result.
    Plan(Box<PlanResult>),
    /// A benchmark job's report (Table 2 and the convergence curves).
    Benchmark(Box<BenchReport>),
    /// A MotionBenchMaker job's table and rows.
    Mbm(Box<MbmReport>),
}

/// Links to a job's resources.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct JobLinks {
    /// `GET` this for the job (`/v1/jobs/{id}`).
    #[serde(rename = "self")]
    pub self_: String,
    /// `GET` this for Server-Sent Events.
    pub events: String,
    /// `DELETE` this to cancel.
    pub cancel: String,
}

impl JobLinks {
    /// The links of job `id`.
    pub fn of(id: JobId) -> Self {
        let base = format!("/v1/jobs/{id}");
        Self { events: format!("{base}/events"), cancel: base.clone(), self_: base }
    }
}

/// A job as `GET /v1/jobs/{id}` returns it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct JobView {
    /// Random UUIDv4.
    #[schema(value_type = String, format = Uuid)]
    pub id: JobId,
    /// What it computes.
    pub kind: JobKind,
    /// Where it is.
    pub status: JobStatus,
    /// When it was accepted (ms since the Unix epoch).
    pub created_at_ms: u64,
    /// When a worker started it (ms since the Unix epoch).
    pub started_at_ms: Option<u64>,
    /// When it finished (ms since the Unix epoch).
    pub finished_at_ms: Option<u64>,
    /// The latest progress report.
    pub progress: JobProgress,
    /// The result, once `succeeded`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub result: Option<JobOutput>,
    /// The error, once `failed` or `cancelled`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<ErrorDetail>,
    /// Where to follow or cancel it.
    pub links: JobLinks,
    /// The arm a plan job's request gave (absent for the paper's Table 1 arm), kept so that
    /// `/v1/jobs/{id}/plots/joints.svg` draws that arm's limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<ArmSpec>,
    /// The replica that runs or ran it (with a shared store; absent in a single process).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replica: Option<String>,
    /// Which run this is: 0 while never started, 1 for the first, 2 after a takeover or a
    /// hand-back, up to the server's maximum attempts.
    #[serde(default)]
    pub attempt: u32,
}

impl JobView {
    /// A freshly accepted job.
    pub fn queued(kind: JobKind) -> Self {
        let id = Uuid::new_v4();
        Self {
            id,
            kind,
            status: JobStatus::Queued,
            created_at_ms: now_ms(),
            started_at_ms: None,
            finished_at_ms: None,
            progress: JobProgress::default(),
            result: None,
            error: None,
            links: JobLinks::of(id),
            arm: None,
            replica: None,
            attempt: 0,
        }
    }

    /// The view without its result (or arm), for listings.
    pub fn summary(&self) -> JobView {
        JobView {
            id: self.id,
            kind: self.kind,
            status: self.status,
            created_at_ms: self.created_at_ms,
            started_at_ms: self.started_at_ms,
            finished_at_ms: self.finished_at_ms,
            progress: self.progress,
            result: None,
            error: self.error.clone(),
            links: self.links.clone(),
            arm: None,
            replica: self.replica.clone(),
            attempt: self.attempt,
        }
    }
}

/// The `202 Accepted` answer to a job submission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct JobAccepted {
    /// The new job's id.
    #[schema(value_type = String, format = Uuid)]
    pub id: JobId,
    /// Always `queued`.
    pub status: JobStatus,
    /// Where to follow or cancel it.
    pub links: JobLinks,
}

/// Milliseconds since the Unix epoch, now.
pub fn now_ms() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| u64::try_from(d.as_millis()).unwrap_or(u64::MAX))
}

/// A job's snapshots, for Server-Sent Events; ends after the final one.
pub type JobUpdates = BoxStream<'static, Arc<JobView>>;
