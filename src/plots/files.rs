//! Writing a plan's or a bench's figures into a folder, for `eyrie plan --plots DIR` and
//! `eyrie bench --plots DIR`: the same files the API serves.

use std::path::{Path, PathBuf};

use super::convergence::{bench_curves, bench_title};
use super::{PlotError, convergence_svg, figure_bounds, joints_svg, path_svg, plan_convergence_svg};
use crate::benchmark::BenchReport;
use crate::kinematics::ArmSpec;
use crate::pipeline::PlanResult;

/// Writes `svg` to `dir/name`, creating `dir` when missing.
fn write(dir: &Path, name: &str, svg: &str) -> Result<PathBuf, PlotError> {
    let io =
        |path: &Path, e: std::io::Error| PlotError::Io { path: path.display().to_string(), message: e.to_string() };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let path = dir.join(name);
    std::fs::write(&path, svg).map_err(|e| io(&path, e))?;
    Ok(path)
}

/// Writes `convergence.svg`, `path.svg` (among `result.obstacles`) and, when the plan has a
/// trajectory, `joints.svg` (with the limits of `arm`, the request's arm; the paper's when
/// `None`) for `result` into `dir`; returns the files written.
pub fn write_plan_plots(dir: &Path, result: &PlanResult, arm: Option<&ArmSpec>) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = vec![
        write(dir, "convergence.svg", &plan_convergence_svg(result)?)?,
        write(dir, "path.svg", &path_svg(result, &result.obstacles)?)?,
    ];
    if let Some(trajectory) = &result.trajectory {
        let mut bounds = figure_bounds(arm, trajectory.joint_names.len());
        bounds.jerk.clone_from(&result.jerk_limit);
        written.push(write(dir, "joints.svg", &joints_svg(trajectory, &bounds)?)?);
    }
    Ok(written)
}

/// Writes one convergence figure per scenario of `report` into `dir`: `convergence.svg` when
/// there is one scenario, else `convergence-<scenario>.svg` (`/` replaced by `-`) for each.
pub fn write_bench_plots(dir: &Path, report: &BenchReport) -> Result<Vec<PathBuf>, PlotError> {
    let scenarios = bench_curves(report);
    let mut written = Vec::new();
    for (scenario, curves) in &scenarios {
        let name = if scenarios.len() == 1 {
            "convergence.svg".to_owned()
        } else {
            format!("convergence-{}.svg", scenario.replace(['/', '\\', ' '], "-"))
        };
        written.push(write(dir, &name, &convergence_svg(&bench_title(scenario), curves)?)?);
    }
    Ok(written)
}
