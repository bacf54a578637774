//! Writing a plan's or a bench's figures into a folder, for `eyrie plan --plots DIR` and
//! `eyrie bench --plots DIR`: the same files the API serves.

use std::path::{Path, PathBuf};

use super::convergence::{bench_curves, bench_title};
use super::{PlotError, convergence_svg, joints_svg, path_svg, plan_curve};
use crate::geometry::Sphere;
use crate::kinematics::ArmSpec;
use crate::plan::PlanResult;
use crate::planning::bench::BenchReport;

/// Writes `svg` to `dir/name`, creating `dir` when missing.
fn write(dir: &Path, name: &str, svg: &str) -> Result<PathBuf, PlotError> {
    let io =
        |path: &Path, e: std::io::Error| PlotError::Io { path: path.display().to_string(), message: e.to_string() };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let path = dir.join(name);
    std::fs::write(&path, svg).map_err(|e| io(&path, e))?;
    Ok(path)
}

/// Writes `convergence.svg`, `path.svg` and, when the plan has a trajectory, `joints.svg` for
/// `result` (planned among `spheres` with `arm`) into `dir`; returns the files written.
pub fn write_plan_plots(
    dir: &Path,
    result: &PlanResult,
    spheres: &[Sphere],
    arm: &ArmSpec,
) -> Result<Vec<PathBuf>, PlotError> {
    let title = format!("Convergence of {} (seed {})", result.algorithm.as_str().to_uppercase(), result.seed);
    let mut written = vec![
        write(dir, "convergence.svg", &convergence_svg(&title, &[plan_curve(result)])?)?,
        write(dir, "path.svg", &path_svg(result, spheres)?)?,
    ];
    if let Some(trajectory) = &result.trajectory {
        written.push(write(dir, "joints.svg", &joints_svg(trajectory, arm)?)?);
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
