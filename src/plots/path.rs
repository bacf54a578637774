//! The spheres and the path (the paper's Figs. 7 and 9) in three orthographic views (XY, XZ,
//! YZ) and an isometric one, at equal scale on both axes, in mm. The optimiser's own path, the
//! returned (refined) path and, when there is a trajectory, the tool path the arm follows are
//! drawn over translucent spheres, so no path hides behind a sphere.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::PlotError;
use super::projection::View;
use super::style::{self, AXIS, CAPTION, LABEL, Swatch};
use crate::geometry::Sphere;
use crate::geometry::obstacle::Built;
use crate::math::Real;
use crate::pipeline::{Mode, PathReport, PlanResult};

/// Figure size (px).
const SIZE: (u32, u32) = (1300, 1400);
/// Height of the figure's legend strip (px).
const LEGEND_H: u32 = 70;
/// Margin around each panel's plot (px).
const MARGIN: u32 = 16;
/// Width of the vertical axis labels (px).
const Y_LABELS: u32 = 80;
/// Height of the horizontal axis labels (px).
const X_LABELS: u32 = 55;
/// Vertices of a sphere's outline polygon.
const OUTLINE_VERTICES: usize = 72;

/// The returned path's colour.
const RETURNED: RGBColor = style::PALETTE[0];
/// The optimiser's path colour.
const OPTIMISER: RGBColor = style::PALETTE[1];
/// The followed tool path's colour.
const FOLLOWED: RGBColor = style::PALETTE[3];

/// One polyline of the figure: a name for the legend, its colour and width, its points (mm),
/// dashed or solid, with or without a marker at each point.
struct Series<'a> {
    name: String,
    color: RGBColor,
    width: u32,
    points: &'a [[f64; 3]],
    dashed: bool,
    markers: bool,
}

impl<'a> Series<'a> {
    /// A solid polyline with a marker at every point.
    fn solid(name: String, color: RGBColor, width: u32, points: &'a [[f64; 3]]) -> Self {
        Self { name, color, width, points, dashed: false, markers: true }
    }
}

/// The series of `result`, drawn bottom to top. Point mode: the returned path wide and
/// underneath, the followed tool path, the optimiser's path thin and on top, so all stay
/// visible where they coincide. Arm mode: the paths are the tool at the joint waypoints, which
/// the arm does not join with straight lines, so they are dashed over the tool path the
/// trajectory really follows.
fn series(result: &PlanResult) -> Vec<Series<'_>> {
    if result.mode == Mode::Arm {
        return arm_series(result);
    }
    let same = result.optimizer_path.points == result.path.points;
    let mut out =
        vec![Series::solid(format!("returned path ({:.1} mm)", result.path.length), RETURNED, 6, &result.path.points)];
    if let Some(tool) = &result.tool_path {
        out.push(Series::solid("tool path of the trajectory".to_owned(), FOLLOWED, 3, tool));
    }
    let name = if same {
        format!("optimiser's path ({:.1} mm, not refined: the same points)", result.optimizer_path.length)
    } else {
        format!("optimiser's path ({:.1} mm)", result.optimizer_path.length)
    };
    out.push(Series::solid(name, OPTIMISER, 2, &result.optimizer_path.points));
    out
}

/// Arm mode's series: the followed tool path solid, then the tool at the returned joint
/// waypoints wide and at the optimiser's thin on top, dashed between markers.
fn arm_series<'a>(result: &'a PlanResult) -> Vec<Series<'a>> {
    let mut out = Vec::new();
    if let Some(tool) = &result.tool_path {
        let name = "tool path of the trajectory".to_owned();
        out.push(Series { markers: false, ..Series::solid(name, FOLLOWED, 5, tool) });
    }
    let waypoints = |what: &str, report: &'a PathReport, color, width| Series {
        dashed: true,
        ..Series::solid(
            format!("tool at the {what} joint waypoints ({:.1} mm)", report.length),
            color,
            width,
            &report.points,
        )
    };
    out.push(waypoints("returned", &result.path, RETURNED, 5));
    out.push(waypoints("optimiser's", &result.optimizer_path, OPTIMISER, 2));
    out
}

/// The figure's title: algorithm, spheres, length, verdict and the smallest clearance.
fn title(result: &PlanResult, spheres: usize) -> String {
    let report = &result.path;
    let verdict = if report.collision_free { "collision-free" } else { "COLLIDES" };
    let algorithm = result.algorithm.as_str().to_uppercase();
    match result.mode {
        Mode::Point => format!(
            "{algorithm} path among {spheres} sphere(s): {:.1} mm, {verdict}{}",
            report.length,
            clearance(report.min_clearance)
        ),
        Mode::Arm => format!(
            "{algorithm} arm-mode plan among {spheres} sphere(s): links {verdict}{}",
            clearance(report.min_clearance)
        ),
    }
}

/// The title's clearance part; nothing without obstacles.
fn clearance(min: Option<Real>) -> String {
    min.map(|c| format!(", min. clearance {c:.2} mm")).unwrap_or_default()
}

/// Draws `result`'s paths among `spheres` as SVG: four panels and a legend.
pub fn path_svg(result: &PlanResult, spheres: &[Sphere]) -> Result<String, PlotError> {
    let series = series(result);
    let path = &result.path.points;
    let (Some(&start), Some(&goal)) = (path.first(), path.last()) else {
        return Err(PlotError::Empty("the path has no points"));
    };
    // Each end's label goes to the side away from the path's next point, off the line.
    let ends = [
        End { at: start, toward: path.get(1).copied().unwrap_or(goal), color: style::START, name: "start" },
        End { at: goal, toward: path.iter().rev().nth(1).copied().unwrap_or(start), color: style::GOAL, name: "goal" },
    ];
    let title = title(result, spheres.len() + result.shapes.len());
    let wires = wires(result);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let body = root.titled(&title, style::bold(CAPTION))?;
        let (grid, legend) = body.split_vertically(body.dim_in_pixel().1 - LEGEND_H);
        for (panel, view) in grid.split_evenly((2, 2)).iter().zip(View::ALL) {
            draw_panel(panel, view, &series, spheres, &wires, &ends)?;
        }
        let mut entries: Vec<(Swatch, String)> = series.iter().map(|s| (swatch(s), s.name.clone())).collect();
        entries.push((Swatch::Disc(style::START), "start".to_owned()));
        entries.push((Swatch::Disc(style::GOAL), "goal".to_owned()));
        entries.push((Swatch::Sphere, "sphere (numbered)".to_owned()));
        if !wires.is_empty() {
            entries.push((Swatch::Line(style::GREY, 1), "box, cylinder, capsule, convex, mesh (numbered)".to_owned()));
        }
        style::legend_strip(&legend, &entries)?;
        root.present()?;
    }
    Ok(svg)
}

/// One drawn solid: its number in the figure (after the spheres), its id and wireframe (mm).
struct Wire {
    number: usize,
    id: Option<String>,
    lines: Vec<Vec<[f64; 3]>>,
}

/// The wireframes of `result.shapes`, numbered after the spheres.
fn wires(result: &PlanResult) -> Vec<Wire> {
    let first = result.obstacles.len();
    result
        .shapes
        .iter()
        .enumerate()
        .filter_map(|(k, o)| match o.build("shape", first + k, crate::limits::MAX_COORDINATE_MM) {
            Ok(Built::Solid(s)) => Some(Wire { number: first + k + 1, id: o.id.clone(), lines: s.wireframe() }),
            _ => None,
        })
        .collect()
}

/// The legend swatch of `s`.
fn swatch(s: &Series) -> Swatch {
    if s.dashed { Swatch::Dashed(s.color) } else { Swatch::Line(s.color, s.width) }
}

/// Panel ranges (mm) that hold every sphere and point with equal scale on both axes, for a plot
/// area of `pixels` (width, height).
fn equal_scale_ranges(
    view: View,
    series: &[Series],
    spheres: &[Sphere],
    wires: &[Wire],
    pixels: (u32, u32),
) -> [(f64, f64); 2] {
    let mut us = Vec::new();
    let mut vs = Vec::new();
    for p in wires.iter().flat_map(|w| w.lines.iter().flatten()) {
        let (u, v) = view.project(*p);
        us.push(u);
        vs.push(v);
    }
    for p in series.iter().flat_map(|s| s.points.iter()) {
        let (u, v) = view.project(*p);
        us.push(u);
        vs.push(v);
    }
    for s in spheres {
        let (u, v) = view.project(s.center);
        us.extend([u - s.radius, u + s.radius]);
        vs.extend([v - s.radius, v + s.radius]);
    }
    let (u0, u1) = style::padded_range(us, 0.06).unwrap_or((-1.0, 1.0));
    let (v0, v1) = style::padded_range(vs, 0.06).unwrap_or((-1.0, 1.0));
    let (w, h) = (f64::from(pixels.0.max(1)), f64::from(pixels.1.max(1)));
    let mm_per_px = ((u1 - u0) / w).max((v1 - v0) / h);
    let (uc, vc) = ((u0 + u1) / 2.0, (v0 + v1) / 2.0);
    [(uc - mm_per_px * w / 2.0, uc + mm_per_px * w / 2.0), (vc - mm_per_px * h / 2.0, vc + mm_per_px * h / 2.0)]
}

/// A path end to mark: where it is, the path point next to it (mm), its colour and name.
struct End {
    at: [f64; 3],
    toward: [f64; 3],
    color: RGBColor,
    name: &'static str,
}

/// Draws one view: spheres, then the series, then start and goal.
fn draw_panel<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    view: View,
    series: &[Series],
    spheres: &[Sphere],
    wires: &[Wire],
    ends: &[End; 2],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let area = panel.titled(view.caption(), style::bold(AXIS))?;
    let (w, h) = area.dim_in_pixel();
    let plot_px = (w.saturating_sub(2 * MARGIN + Y_LABELS), h.saturating_sub(2 * MARGIN + X_LABELS));
    let [(u0, u1), (v0, v1)] = equal_scale_ranges(view, series, spheres, wires, plot_px);
    let mut chart = ChartBuilder::on(&area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(u0..u1, v0..v1)?;
    let (x_desc, y_desc) = view.axis_names();
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&style::whole)
        .y_label_formatter(&style::whole)
        .axis_desc_style(style::font(AXIS))
        .label_style(style::font(LABEL))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    for (k, s) in spheres.iter().enumerate() {
        let (cu, cv) = view.project(s.center);
        let outline: Vec<(f64, f64)> = (0..OUTLINE_VERTICES)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / OUTLINE_VERTICES as f64;
                (cu + s.radius * t.cos(), cv + s.radius * t.sin())
            })
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(outline.clone(), style::SPHERE.mix(0.45).filled())))?;
        let mut ring = outline;
        ring.push(ring[0]);
        chart.draw_series(std::iter::once(PathElement::new(ring, style::GREY.stroke_width(1))))?;
        let number = style::font(LABEL).color(&style::GREY).pos(Pos::new(HPos::Center, VPos::Center));
        chart.draw_series(std::iter::once(Text::new(format!("{}", k + 1), (cu, cv), number)))?;
    }
    for w in wires {
        for line in &w.lines {
            let pts: Vec<(f64, f64)> = line.iter().map(|&p| view.project(p)).collect();
            chart.draw_series(std::iter::once(PathElement::new(pts, style::GREY.stroke_width(1))))?;
        }
        let all: Vec<(f64, f64)> = w.lines.iter().flatten().map(|&p| view.project(p)).collect();
        let n = all.len().max(1) as f64;
        let centre = (all.iter().map(|p| p.0).sum::<f64>() / n, all.iter().map(|p| p.1).sum::<f64>() / n);
        let label = match &w.id {
            Some(id) => format!("{} {id}", w.number),
            None => format!("{}", w.number),
        };
        let number = style::font(LABEL).color(&style::GREY).pos(Pos::new(HPos::Center, VPos::Center));
        chart.draw_series(std::iter::once(Text::new(label, centre, number)))?;
    }
    for s in series {
        let pts: Vec<(f64, f64)> = s.points.iter().map(|&p| view.project(p)).collect();
        let stroke = s.color.stroke_width(s.width);
        if s.dashed {
            let dash = f64::from(s.width) * 5.0;
            let (size, spacing) = (dash.round() as i32, (dash * 0.6).round() as i32);
            chart.draw_series(DashedLineSeries::new(pts.iter().copied(), size, spacing, stroke))?;
        } else {
            chart.draw_series(LineSeries::new(pts.iter().copied(), stroke))?;
        }
        if s.markers {
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, s.width + 1, s.color.filled())))?;
        }
    }
    for end in ends {
        let at = view.project(end.at);
        let toward = view.project(end.toward);
        chart.draw_series(std::iter::once(Circle::new(at, 9, end.color.filled())))?;
        chart.draw_series(std::iter::once(Circle::new(at, 9, BLACK.stroke_width(2))))?;
        // Plot v grows upwards, pixels downwards: a path going up gets its label below.
        // ... unless that side has no room for it inside the plot.
        let needed = f64::from(style::text_width(end.name) + 16) * (u1 - u0) / f64::from(plot_px.0.max(1));
        let left = toward.0 > at.0 && at.0 - needed > u0 || at.0 + needed > u1;
        let (h, dx) = if left { (HPos::Right, -12) } else { (HPos::Left, 12) };
        let (v, dy) = if toward.1 > at.1 { (VPos::Top, 8) } else { (VPos::Bottom, -8) };
        let label = style::bold(LABEL).color(&BLACK).pos(Pos::new(h, v));
        chart.draw_series(std::iter::once(EmptyElement::at(at) + Text::new(end.name, (dx, dy), label)))?;
    }
    if view == View::Isometric {
        draw_axis_triad(&chart.plotting_area().strip_coord_spec(), view)?;
    }
    Ok(())
}

/// Draws small x, y, z arrows in the lower-left corner of an isometric panel, so the reader
/// can tell the world axes apart.
fn draw_axis_triad<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, view: View) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (_, h) = area.dim_in_pixel();
    let origin = (40i32, h as i32 - 40);
    for (axis, name) in [([1.0, 0.0, 0.0], "x"), ([0.0, 1.0, 0.0], "y"), ([0.0, 0.0, 1.0], "z")] {
        let (du, dv) = view.project(axis);
        let tip = (origin.0 + (du * 32.0).round() as i32, origin.1 - (dv * 32.0).round() as i32);
        area.draw(&PathElement::new(vec![origin, tip], BLACK.stroke_width(2)))?;
        let text = (origin.0 + (du * 44.0).round() as i32, origin.1 - (dv * 44.0).round() as i32);
        let style = style::bold(LABEL).color(&BLACK).pos(Pos::new(HPos::Center, VPos::Center));
        area.draw(&Text::new(name, text, style))?;
    }
    Ok(())
}
