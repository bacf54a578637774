//! What a job does on its worker thread: a plan through the pipeline, a Table 2 bench through
//! its runner, a MotionBenchMaker run problem by problem; progress goes to the job's context.

use std::sync::Arc;

use super::model::{ErrorDetail, JobOutput};
use super::runner::Executor;
use super::runner::JobContext;
use super::spec::JobSpec;
use crate::benchmark::{BenchProgress, Threads, run_bench_on};
use crate::mbm::{MbmProgress, MbmSpec, run_problems};
use crate::optimize::{Progress, RunControl};
use crate::pipeline::{PlanError, execute_spec};

/// Runs a job's spec on a worker thread: a plan through the pipeline (its duration in s handed
/// to `observe_plan_seconds`), a benchmark through the Table 2 runner; progress goes to the
/// job's context.
pub fn executor(observe_plan_seconds: impl Fn(f64) + Send + Sync + 'static) -> Executor {
    Arc::new(move |spec, ctx| match spec {
        JobSpec::Plan(plan) => {
            let mut observer = |p: &Progress| ctx.report(p);
            let mut control = RunControl::new(Some(ctx.cancel_flag()), Some(&mut observer));
            let started = std::time::Instant::now();
            let outcome = execute_spec(plan, &mut control);
            observe_plan_seconds(started.elapsed().as_secs_f64());
            outcome.map(|r| JobOutput::Plan(Box::new(r))).map_err(|e| job_error(&e))
        }
        JobSpec::Benchmark(bench) => {
            let per_run = bench.evaluations_per_run();
            let progress = |p: BenchProgress| ctx.record(p.completed, p.total, f64::NAN, per_run * p.completed as u64);
            run_bench_on(Threads::Caller, bench, Some(ctx.cancel_flag()), &progress)
                .map(|report| JobOutput::Benchmark(Box::new(report)))
                .map_err(|e| job_error(&e))
        }
        JobSpec::Mbm(spec) => run(spec, ctx),
    })
}

/// A job's error; an internal one is logged here, where the job ends (no response carries it).
fn job_error(e: &PlanError) -> ErrorDetail {
    if let PlanError::Internal(detail) = e {
        tracing::error!(detail = %detail, "internal error in a job");
    }
    ErrorDetail::from(e)
}

/// A MotionBenchMaker job's work: every problem in turn, progress after each; the report is
/// the result.
fn run(spec: &MbmSpec, ctx: &JobContext) -> Result<JobOutput, ErrorDetail> {
    let robot = spec.validate().map_err(|e| ErrorDetail::from(&e))?;
    let progress = |p: MbmProgress| ctx.record(p.completed, p.total, f64::NAN, 0);
    run_problems(
        &spec.arm,
        &robot,
        &spec.problems,
        &spec.settings(),
        Some(ctx.cancel_flag()),
        &progress,
        &mut |_, _| {},
    )
    .map(|report| JobOutput::Mbm(Box::new(report)))
    .map_err(|e| ErrorDetail::from(&e))
}
