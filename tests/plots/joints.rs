//! The joints figure: three panels, a line per joint with every sample, dashed limits, units.

use crate::plots_support as support;

use eyrie::kinematics::ArmSpec;
use eyrie::kinematics::JointBounds;
use eyrie::plots::joints_svg;
use support::{polylines, quintic_trajectory, texts};

#[test]
fn every_joint_is_drawn_in_each_panel_with_every_sample() {
    let trajectory = quintic_trajectory(6, 101);
    let svg = joints_svg(&trajectory, &JointBounds::of_arm(&ArmSpec::paper())).expect("drawn");
    let lines = polylines(&svg);
    assert_eq!(lines.iter().filter(|l| l.points.len() == 101).count(), 3 * 6);
}

#[test]
fn the_panels_carry_quantities_with_units_joint_names_and_the_limits() {
    let svg = joints_svg(&quintic_trajectory(6, 51), &JointBounds::of_arm(&ArmSpec::paper())).expect("drawn");
    let t = texts(&svg);
    for needed in ["time (s)", "position (rad)", "velocity (rad/s)", "acceleration (rad/s²)", "limits (dashed)"] {
        assert!(t.iter().any(|s| s == needed), "missing {needed:?} in {t:?}");
    }
    for j in 1..=6 {
        assert!(t.iter().any(|s| s == &format!("joint_{j}")), "joint_{j} in {t:?}");
    }
    // The paper arm shares its limits across joints: one dashed grey pair per panel, drawn as
    // dash segments (two-point polylines) in grey.
    let dashes = polylines(&svg).into_iter().filter(|l| l.stroke == "#787878" && l.points.len() == 2).count();
    assert!(dashes >= 3 * 2 * 10, "only {dashes} dash segments");
}

#[test]
fn limits_set_the_range_so_the_velocity_limit_lines_sit_above_and_below_the_motion() {
    // Joint 6 peaks at 3 rad × 1.875 / 2 s = 2.81 rad/s, below the paper arm's 3 rad/s: the
    // highest dash must lie above (smaller y in px) the highest sample of the velocity panel.
    let svg = joints_svg(&quintic_trajectory(6, 101), &JointBounds::of_arm(&ArmSpec::paper())).expect("drawn");
    let lines = polylines(&svg);
    let velocity_lines: Vec<_> = lines.iter().filter(|l| l.points.len() == 101).skip(6).take(6).collect();
    let top_sample = velocity_lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)).fold(f64::MAX, f64::min);
    let bottom_sample = velocity_lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)).fold(f64::MIN, f64::max);
    let panel_dashes: Vec<f64> = lines
        .iter()
        .filter(|l| l.stroke == "#787878" && l.points.len() == 2)
        .map(|l| l.points[0].1)
        .filter(|&y| y > bottom_sample - 400.0 && y < bottom_sample + 200.0)
        .collect();
    assert!(panel_dashes.iter().any(|&y| y < top_sample), "no limit above the peak velocity");
    assert!(!panel_dashes.is_empty());
}

#[test]
fn an_empty_trajectory_is_an_error() {
    let mut trajectory = quintic_trajectory(6, 3);
    trajectory.points.clear();
    assert!(joints_svg(&trajectory, &JointBounds::of_arm(&ArmSpec::paper())).is_err());
}
