//! Joint position, velocity and acceleration against time (the paper's Figs. 10-12): three
//! stacked panels, one line per joint, the arm's limits as dashed lines. A jerk-limited
//! trajectory (the arm has `max_jerk`) gets a fourth panel: the sample-to-sample jerk
//! `(a_{k+1} − a_k)/Δt`.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::PlotError;
use super::style::{self, AXIS, CAPTION, LABEL, Swatch};
use crate::kinematics::{ArmSpec, JointBounds, JointLimit};
use crate::motion::Trajectory;

/// Figure size (px).
const SIZE: (u32, u32) = (1100, 1300);
/// Height of the legend strip under the title (px).
const LEGEND_H: u32 = 44;
/// Most samples drawn per joint; longer trajectories are thinned.
pub const MAX_POINTS: usize = 4000;

/// Which quantity a panel shows.
#[derive(Debug, Clone, Copy)]
enum Quantity {
    Position,
    Velocity,
    Acceleration,
    Jerk,
}

impl Quantity {
    /// Axis description with the unit.
    fn axis(self) -> &'static str {
        match self {
            Quantity::Position => "position (rad)",
            Quantity::Velocity => "velocity (rad/s)",
            Quantity::Acceleration => "acceleration (rad/s²)",
            Quantity::Jerk => "jerk (rad/s³)",
        }
    }

    /// The value of joint `j` at sample `i` (the jerk: the forward difference to sample `i + 1`,
    /// NaN at the last sample).
    fn value(self, points: &crate::motion::trajectory::Samples, i: usize, j: usize) -> f64 {
        let Some(p) = points.get(i) else { return f64::NAN };
        let v = match self {
            Quantity::Position => p.positions,
            Quantity::Velocity => p.velocities,
            Quantity::Acceleration => p.accelerations,
            Quantity::Jerk => {
                let Some(next) = points.get(i + 1) else { return f64::NAN };
                let (a0, a1) = (p.accelerations.get(j), next.accelerations.get(j));
                let dt = next.time_from_start - p.time_from_start;
                return a0.zip(a1).map_or(f64::NAN, |(a0, a1)| (a1 - a0) / dt);
            }
        };
        v.get(j).copied().unwrap_or(f64::NAN)
    }

    /// Lower and upper limit of joint `j` in `bounds`, when there is one.
    fn limits(self, bounds: &JointBounds, j: usize) -> Option<(f64, f64)> {
        match self {
            Quantity::Position => bounds.position.get(j).map(|l| (l.min, l.max)),
            Quantity::Velocity => bounds.velocity.get(j).map(|&v| (-v, v)),
            Quantity::Acceleration => bounds.acceleration.get(j).map(|&a| (-a, a)),
            Quantity::Jerk => bounds.jerk.as_ref().and_then(|m| m.get(j)).map(|&a| (-a, a)),
        }
    }
}

/// The bounds the joints figure draws for a trajectory of `dof` joints: those of `arm` (the
/// paper's Table 1 arm when `None`) when it has `dof` joints, else none (every bound infinite,
/// so none is drawn).
pub fn figure_bounds(arm: Option<&ArmSpec>, dof: usize) -> JointBounds {
    let bounds = JointBounds::of_arm(arm.unwrap_or(&ArmSpec::paper()));
    if bounds.dof() == dof {
        return bounds;
    }
    JointBounds {
        position: vec![JointLimit { min: f64::NEG_INFINITY, max: f64::INFINITY }; dof],
        velocity: vec![f64::INFINITY; dof],
        acceleration: vec![f64::INFINITY; dof],
        jerk: bounds.jerk.as_ref().map(|_| vec![f64::INFINITY; dof]),
        ..bounds
    }
}

/// Draws `trajectory`'s joint profiles with `bounds`, as SVG.
pub fn joints_svg(trajectory: &Trajectory, bounds: &JointBounds) -> Result<String, PlotError> {
    if trajectory.points.is_empty() || trajectory.joint_names.is_empty() {
        return Err(PlotError::Empty("the trajectory has no samples"));
    }
    let title = format!(
        "Joint trajectory: {} joints, {:.2} s, {} samples",
        trajectory.joint_names.len(),
        trajectory.duration,
        trajectory.points.len()
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let body = root.titled(&title, style::bold(CAPTION))?;
        let (legend, plots) = body.split_vertically(LEGEND_H);
        let mut quantities = vec![Quantity::Position, Quantity::Velocity, Quantity::Acceleration];
        if bounds.jerk.is_some() {
            quantities.push(Quantity::Jerk);
        }
        let mut shared = true;
        for (panel, q) in plots.split_evenly((quantities.len(), 1)).iter().zip(quantities) {
            shared &= draw_panel(panel, q, trajectory, bounds)?;
        }
        let mut entries: Vec<(Swatch, String)> = trajectory
            .joint_names
            .iter()
            .enumerate()
            .map(|(j, name)| (Swatch::Line(style::color(j), 3), name.clone()))
            .collect();
        let limit = if shared { "limits (dashed)" } else { "limits (dashed, joint colour)" };
        entries.push((Swatch::Dashed(if shared { style::GREY } else { BLACK }), limit.to_owned()));
        style::legend_strip(&legend, &entries)?;
        root.present()?;
    }
    Ok(svg)
}

/// Draws one quantity for every joint, with limits; true when every joint shares its limits
/// (drawn once, in grey).
fn draw_panel<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    q: Quantity,
    trajectory: &Trajectory,
    bounds: &JointBounds,
) -> Result<bool, PlotError>
where
    DB::ErrorType: 'static,
{
    let n = trajectory.joint_names.len();
    let kept = style::kept_indices(trajectory.points.len(), MAX_POINTS);
    let all = &trajectory.points;
    let samples: Vec<usize> = kept.into_iter().filter(|&i| i < all.len()).collect();
    let limits: Vec<Option<(f64, f64)>> =
        (0..n).map(|j| q.limits(bounds, j).filter(|(lo, hi)| lo.is_finite() && hi.is_finite())).collect();
    let values = samples.iter().flat_map(|&i| (0..n).map(move |j| q.value(all, i, j))).filter(|v| v.is_finite());
    let bounds = limits.iter().flatten().flat_map(|&(lo, hi)| [lo, hi]);
    let (y0, y1) = style::padded_range(values.chain(bounds), 0.06).unwrap_or((-1.0, 1.0));
    let t_end = samples.last().and_then(|&i| all.get(i)).map_or(1.0, |p| p.time_from_start).max(1e-6);
    let mut chart = ChartBuilder::on(panel)
        .margin(14)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(0.0..t_end, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(q.axis())
        .axis_desc_style(style::font(AXIS))
        .label_style(style::font(LABEL))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()?;
    let shared = limits.windows(2).all(|w| w[0] == w[1]);
    for (j, limit) in limits.iter().enumerate() {
        let Some((lo, hi)) = *limit else { continue };
        if shared && j > 0 {
            break;
        }
        let color = if shared { style::GREY } else { style::color(j) };
        for level in [lo, hi] {
            chart.draw_series(DashedLineSeries::new([(0.0, level), (t_end, level)], 10, 7, color.stroke_width(2)))?;
        }
    }
    for j in 0..n {
        let color = style::color(j);
        let pts = samples
            .iter()
            .filter_map(|&i| Some((all.get(i)?.time_from_start, q.value(all, i, j))))
            .filter(|p| p.1.is_finite());
        chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))?;
    }
    Ok(shared)
}
