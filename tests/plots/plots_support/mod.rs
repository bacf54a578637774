//! Shared helpers of the `plots_*` tests: SVG parsing and fixtures built from hand-computed
//! values (straight lines, a quintic blend), never from the code under test.

#![allow(dead_code)]

use eyrie::motion::trajectory::Samples;
use eyrie::motion::{Trajectory, TrajectoryPoint};
use eyrie::optimize::Algorithm;
use eyrie::pipeline::{Mode, PathReport, PlanResult};

/// One `<polyline>` of a figure: its stroke colour (`#RRGGBB`) and its points (px).
#[derive(Debug)]
pub struct Polyline {
    /// Stroke colour.
    pub stroke: String,
    /// Points in pixel coordinates.
    pub points: Vec<(f64, f64)>,
}

/// Parses `svg` as XML (failing the test when it is not) and returns every polyline.
pub fn polylines(svg: &str) -> Vec<Polyline> {
    let doc = roxmltree::Document::parse(svg).expect("the figure is well-formed XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| Polyline {
            stroke: n.attribute("stroke").unwrap_or_default().to_uppercase(),
            points: n
                .attribute("points")
                .unwrap_or_default()
                .split_whitespace()
                .map(|pair| {
                    let (x, y) = pair.split_once(',').expect("x,y");
                    (x.parse().expect("x"), y.parse().expect("y"))
                })
                .collect(),
        })
        .collect()
}

/// Every `<text>` of `svg`, in document order.
pub fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("the figure is well-formed XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or_default().trim().to_owned())
        .collect()
}

/// Number of polylines stroked in `color` with exactly `n` points.
pub fn count(lines: &[Polyline], color: &str, n: usize) -> usize {
    lines.iter().filter(|l| l.stroke == color && l.points.len() == n).count()
}

/// Points evenly spaced on the straight line from `a` to `b`, `n` of them, ends included.
pub fn straight(a: [f64; 3], b: [f64; 3], n: usize) -> Vec<[f64; 3]> {
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])]
        })
        .collect()
}

/// Length of a polyline (mm), by hand.
pub fn length(points: &[[f64; 3]]) -> f64 {
    points
        .windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2) + (w[1][2] - w[0][2]).powi(2)).sqrt())
        .sum()
}

/// A plan result with the given paths, convergence curve and trajectory.
pub fn plan_result(
    optimizer: Vec<[f64; 3]>,
    returned: Vec<[f64; 3]>,
    convergence: Vec<f64>,
    trajectory: Option<Trajectory>,
) -> PlanResult {
    let report = |points: Vec<[f64; 3]>| PathReport {
        length: length(&points),
        points,
        min_clearance: Some(5.0),
        collision_free: true,
        joints: None,
    };
    PlanResult {
        algorithm: Algorithm::Igeo,
        seed: 7,
        mode: Mode::Point,
        fitness: length(&optimizer),
        optimizer_path: report(optimizer),
        path: report(returned),
        convergence,
        evaluations: 1000,
        elapsed_ms: 1.0,
        trajectory,
        tool_path: None,
        warnings: Vec::new(),
        obstacles: Vec::new(),
        jerk_limit: None,
        refine_evaluations: 0,
        details: None,
        shapes: Vec::new(),
        segments: None,
    }
}

/// A rest-to-rest quintic blend of every joint `j` from 0 to `(j + 1) * 0.5` rad over 2 s,
/// sampled `samples` times: s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its derivatives.
pub fn quintic_trajectory(joints: usize, samples: usize) -> Trajectory {
    let duration = 2.0;
    let points: Vec<TrajectoryPoint> = (0..samples)
        .map(|i| {
            let t = duration * i as f64 / (samples - 1) as f64;
            let tau = t / duration;
            let s = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
            let ds = (30.0 * tau.powi(2) - 60.0 * tau.powi(3) + 30.0 * tau.powi(4)) / duration;
            let dds = (60.0 * tau - 180.0 * tau.powi(2) + 120.0 * tau.powi(3)) / (duration * duration);
            let amp = |j: usize| (j + 1) as f64 * 0.5;
            TrajectoryPoint {
                time_from_start: t,
                positions: (0..joints).map(|j| amp(j) * s).collect(),
                velocities: (0..joints).map(|j| amp(j) * ds).collect(),
                accelerations: (0..joints).map(|j| amp(j) * dds).collect(),
            }
        })
        .collect();
    Trajectory {
        joint_names: (1..=joints).map(|j| format!("joint_{j}")).collect(),
        points: Samples::from_points(&points).expect("one joint count"),
        duration,
        min_clearance: Some(10.0),
    }
}
