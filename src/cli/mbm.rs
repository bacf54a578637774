//! `eyrie mbm DIR...`: MotionBenchMaker problem families (folders of `sceneNNNN.yaml` +
//! `requestNNNN.yaml`), each valid problem planned in arm mode as `POST /v1/plan` would plan it,
//! printed as VAMP's table (Markdown) or as JSON with one row per problem.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};

use crate::kinematics::ArmInput;
use crate::mbm::{
    DEFAULT_PROBLEM_DEADLINE_MS, MbmError, MbmProblem, MbmProgress, MbmSettings, benchmark_robot_files, load_family,
    run_problems, urdf_arm_from_files,
};

/// How `eyrie mbm` prints its report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum MbmFormat {
    /// The table, per family and overall (default).
    #[default]
    Markdown,
    /// `{"seed", "table": [...], "rows": [...]}`.
    Json,
}

/// Arguments of `eyrie mbm`.
#[derive(Debug, clap::Args)]
pub struct MbmArgs {
    /// Family folders, each holding `sceneNNNN.yaml` + `requestNNNN.yaml` pairs.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// The robot's URDF (default: the `*_spherized.urdf` of the first folder's parent).
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// The robot's SRDF (default: the `*.srdf` of the first folder's parent).
    #[arg(long, value_name = "FILE")]
    pub srdf: Option<PathBuf>,
    /// The SRDF planning group; each request's `group_name` must equal it.
    #[arg(long, default_value = "manipulator")]
    pub group: String,
    /// Output format.
    #[arg(long, value_enum, default_value_t = MbmFormat::Markdown)]
    pub format: MbmFormat,
    /// Only the first N problems of each folder.
    #[arg(long, value_name = "N")]
    pub limit: Option<usize>,
    /// Seed of every plan.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Deadline of each plan (ms).
    #[arg(long, default_value_t = DEFAULT_PROBLEM_DEADLINE_MS)]
    pub deadline_ms: u64,
}

/// The arm these arguments name: the given URDF/SRDF, or the benchmark folder's.
pub fn arm_of(args: &MbmArgs) -> Result<ArmInput, MbmError> {
    let folder = args.dirs[0].parent().map_or_else(|| PathBuf::from(".."), Path::to_path_buf);
    let (found_urdf, found_srdf) = benchmark_robot_files(&folder);
    let urdf = args.urdf.clone().or(found_urdf).ok_or_else(|| MbmError::Io {
        file: folder.display().to_string(),
        message: "holds no *_spherized.urdf (or single *.urdf); name one with --urdf".into(),
    })?;
    let srdf = args.srdf.clone().or(if args.urdf.is_none() { found_srdf } else { None });
    Ok(ArmInput::Urdf(urdf_arm_from_files(&urdf, srdf.as_deref(), Some(&args.group))?))
}

fn progress_bar(total: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} problems, {elapsed} elapsed, ~{eta} left") {
        bar.set_style(style);
    }
    bar
}

/// Runs `eyrie mbm`.
pub fn run(args: &MbmArgs) -> ExitCode {
    let arm = match arm_of(args) {
        Ok(arm) => arm,
        Err(e) => {
            return super::CliError::invalid(if args.urdf.is_some() { "urdf" } else { "dirs" }, e.to_string()).report();
        }
    };
    let robot = match arm.robot() {
        Ok(robot) => robot,
        Err(e) => return super::CliError::from(crate::pipeline::PlanError::from(e)).report(),
    };
    let joints = robot.joint_names();
    let mut problems: Vec<MbmProblem> = Vec::new();
    for dir in &args.dirs {
        match load_family(dir, &joints, Some(&args.group), args.limit) {
            Ok(mut family) => problems.append(&mut family),
            Err(e) => return super::CliError::invalid("dirs", e.to_string()).report(),
        }
    }
    let settings = MbmSettings { seed: args.seed, problem_deadline_ms: args.deadline_ms, deadline_ms: None };
    let bar = progress_bar(problems.len());
    let report = run_problems(
        &arm,
        &robot,
        &problems,
        &settings,
        None,
        &|p: MbmProgress| bar.set_position(p.completed as u64),
        &mut |_, _| {},
    );
    bar.finish_and_clear();
    let report = match report {
        Ok(report) => report,
        Err(e) => return super::CliError::from(e).report(),
    };
    match args.format {
        MbmFormat::Markdown => super::output::print_text(report.to_markdown().trim_end()),
        MbmFormat::Json => super::output::print_json(&report),
    }
}
