//! What a job computes, as data: the validated plan spec or the benchmark spec. Stored with the
//! job, so that any replica rebuilds the work from it.

use serde::{Deserialize, Serialize};

use super::model::JobKind;
use crate::benchmark::BenchSpec;
use crate::mbm::MbmSpec;
use crate::pipeline::PlanSpec;

/// A job's work as data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "spec", rename_all = "snake_case")]
pub enum JobSpec {
    /// A plan request, validated once when it was submitted.
    Plan(Box<PlanSpec>),
    /// A Table 2 benchmark run, validated when it was submitted.
    Benchmark(Box<BenchSpec>),
    /// A MotionBenchMaker run (`POST /v1/benchmarks` with `problems`), validated when submitted.
    Mbm(Box<MbmSpec>),
}

impl JobSpec {
    /// The kind of job this spec makes.
    pub fn kind(&self) -> JobKind {
        match self {
            JobSpec::Plan(_) => JobKind::Plan,
            JobSpec::Benchmark(_) => JobKind::Benchmark,
            JobSpec::Mbm(_) => JobKind::Mbm,
        }
    }
}
