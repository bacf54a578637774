//! The answer's trajectory in the form the request asks (`"trajectory"`, [`TrajectoryForm`]):
//! every sample, only the samples at the path's waypoints, or none.

use super::request::TrajectoryForm;
use super::result::PlanResult;
use crate::motion::delivery::waypoint_samples::waypoint_samples;

/// Shapes `result`'s trajectory and tool path to `form`. `waypoints` keeps the samples of
/// [`waypoint_samples`] and each segment's start and end sample (values unchanged); `none`
/// drops the trajectory and the tool path.
pub fn apply_trajectory_form(result: &mut PlanResult, form: TrajectoryForm) {
    match form {
        TrajectoryForm::Samples => {}
        TrajectoryForm::None => {
            result.trajectory = None;
            result.tool_path = None;
        }
        TrajectoryForm::Waypoints => {
            let Some(trajectory) = result.trajectory.as_mut() else { return };
            let joints = result.path.joints.as_deref().unwrap_or_default();
            let mut kept = waypoint_samples(&trajectory.points, joints);
            let segment_ends = result.segments.iter().flatten().flat_map(|s| [s.start_sample, s.end_sample]);
            kept.extend(segment_ends.filter(|&k| k < trajectory.points.len()));
            kept.sort_unstable();
            kept.dedup();
            trajectory.points = trajectory.points.select(&kept);
            if let Some(tool) = result.tool_path.as_mut() {
                *tool = kept.iter().filter_map(|&k| tool.get(k).copied()).collect();
            }
        }
    }
}
