//! The path figure: four views, both paths in each, spheres, start and goal, axes in mm.

#[path = "plots_support/mod.rs"]
mod support;

use eyrie::plots::path_svg;
use support::{count, plan_result, polylines, straight, texts};

/// Stroke colours the figure documents: the returned path blue, the optimiser's vermillion.
const RETURNED: &str = "#0072B2";
const OPTIMISER: &str = "#D55E00";

fn four_spheres() -> (Vec<eyrie::geometry::Sphere>, [f64; 3], [f64; 3]) {
    let s = eyrie::scenarios::all().iter().find(|s| s.name == "paper/four").expect("paper/four is built in");
    (s.obstacles.clone(), s.start.position.expect("start"), s.goal.position.expect("goal"))
}

#[test]
fn both_paths_appear_in_each_of_the_four_views_with_every_point() {
    let (spheres, start, goal) = four_spheres();
    let lifted = [start[0] + 100.0, start[1] + 300.0, start[2] + 250.0];
    let mut optimizer = straight(start, lifted, 3);
    optimizer.extend(straight(lifted, goal, 3).into_iter().skip(1)); // 5 points
    let returned = straight(start, goal, 11);
    let svg = path_svg(&plan_result(optimizer, returned, vec![1.0], None), &spheres).expect("drawn");
    let lines = polylines(&svg);
    assert_eq!(count(&lines, OPTIMISER, 5), 4, "optimiser's path once per view");
    assert_eq!(count(&lines, RETURNED, 11), 4, "returned path once per view");
    // Each sphere outline is a closed ring (72 vertices + the first again) in each view.
    assert_eq!(lines.iter().filter(|l| l.points.len() == 73).count(), 4 * spheres.len());
}

#[test]
fn the_views_carry_their_axis_names_in_mm_and_the_markers() {
    let (spheres, start, goal) = four_spheres();
    let svg = path_svg(&plan_result(straight(start, goal, 5), straight(start, goal, 5), vec![1.0], None), &spheres)
        .expect("drawn");
    let t = texts(&svg);
    for needed in [
        "Top view (XY)",
        "Front view (XZ)",
        "Side view (YZ)",
        "Isometric view",
        "x (mm)",
        "y (mm)",
        "z (mm)",
        "start",
        "goal",
        "sphere (numbered)",
    ] {
        assert!(t.iter().any(|s| s == needed), "missing text {needed:?} in {t:?}");
    }
    // The straight line is 821.58 mm (the paper's start and goal); the legend quotes it.
    assert!(t.iter().any(|s| s.contains("821.6 mm")), "{t:?}");
}

#[test]
fn the_top_view_keeps_equal_scale_so_a_sphere_is_round() {
    let (spheres, start, goal) = four_spheres();
    let svg = path_svg(&plan_result(straight(start, goal, 5), straight(start, goal, 5), vec![1.0], None), &spheres)
        .expect("drawn");
    for ring in polylines(&svg).iter().filter(|l| l.points.len() == 73) {
        let xs = ring.points.iter().map(|p| p.0);
        let ys = ring.points.iter().map(|p| p.1);
        let w = xs.clone().fold(f64::MIN, f64::max) - xs.fold(f64::MAX, f64::min);
        let h = ys.clone().fold(f64::MIN, f64::max) - ys.fold(f64::MAX, f64::min);
        assert!((w - h).abs() <= 2.0, "a sphere drawn {w} px wide and {h} px high");
    }
}

#[test]
fn when_the_paths_coincide_the_thin_optimiser_line_is_drawn_over_the_wide_returned_one() {
    let (spheres, start, goal) = four_spheres();
    let same = straight(start, goal, 7);
    let svg = path_svg(&plan_result(same.clone(), same, vec![1.0], None), &spheres).expect("drawn");
    let lines = polylines(&svg);
    let first = |color: &str| lines.iter().position(|l| l.stroke == color && l.points.len() == 7).expect("drawn");
    assert!(first(RETURNED) < first(OPTIMISER), "the optimiser's path must come later, on top");
    assert!(texts(&svg).iter().any(|t| t.contains("not refined: the same points")));
}

#[test]
fn a_path_without_points_is_an_error() {
    let result = plan_result(Vec::new(), Vec::new(), vec![1.0], None);
    assert!(path_svg(&result, &[]).is_err());
}

#[test]
fn in_arm_mode_the_followed_tool_path_is_solid_and_the_waypoint_joins_are_dashed() {
    // Arm mode's paths are tool positions at joint waypoints; the arm does not move straight
    // between them, so only the followed tool path may be a solid line.
    const FOLLOWED: &str = "#CC79A7";
    let (spheres, start, goal) = four_spheres();
    let mut result = plan_result(straight(start, goal, 4), straight(start, goal, 4), vec![1.0], None);
    result.mode = eyrie::pipeline::Mode::Arm;
    result.tool_path = Some(straight(start, goal, 50));
    let svg = path_svg(&result, &spheres).expect("drawn");
    let lines = polylines(&svg);
    assert_eq!(count(&lines, FOLLOWED, 50), 4, "the followed tool path once per view");
    assert_eq!(count(&lines, RETURNED, 4) + count(&lines, OPTIMISER, 4), 0, "no solid waypoint join");
    let dashes = |color| lines.iter().filter(|l| l.stroke == color && l.points.len() == 2).count();
    assert!(dashes(RETURNED) >= 4 * 3 && dashes(OPTIMISER) >= 4 * 3, "{} {}", dashes(RETURNED), dashes(OPTIMISER));
    let t = texts(&svg);
    assert!(t.iter().any(|s| s.contains("arm-mode") && s.contains("links collision-free")), "{t:?}");
}
