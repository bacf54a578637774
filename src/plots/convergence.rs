//! Best fitness against iteration (the paper's Fig. 8): one line per algorithm, the mean over
//! runs, with a shaded band from the best run to the worst when there are several runs.

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::PlotError;
use super::style::{self, AXIS, CAPTION, LABEL};
use crate::benchmark::BenchReport;
use crate::pipeline::PlanResult;

/// Figure size (px).
const SIZE: (u32, u32) = (1100, 1000);
/// Longest curve drawn point for point; longer ones are thinned to about this many points.
pub const MAX_POINTS: usize = 4000;

/// One algorithm's convergence: best objective value after each iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceCurve {
    /// Legend text, e.g. `IGEO (mean of 10 runs)`.
    pub label: String,
    /// The line: the mean over runs of the best value after each iteration (mm).
    pub mean: Vec<f64>,
    /// The band: the best and the worst run after each iteration (mm), when there are runs.
    pub band: Option<(Vec<f64>, Vec<f64>)>,
}

/// The single curve of one plan: its optimiser's best value after each iteration.
pub fn plan_curve(result: &PlanResult) -> ConvergenceCurve {
    ConvergenceCurve { label: result.algorithm.as_str().to_uppercase(), mean: result.convergence.clone(), band: None }
}

/// The convergence figure of one plan: its optimiser's best fitness after each iteration.
pub fn plan_convergence_svg(result: &PlanResult) -> Result<String, PlotError> {
    let title = format!("Convergence of {} (seed {})", result.algorithm.as_str().to_uppercase(), result.seed);
    convergence_svg(&title, &[plan_curve(result)])
}

/// A bench's curves grouped by scenario, in the report's order: for each scenario, one curve
/// per algorithm with its mean over runs and the best-to-worst band.
pub fn bench_curves(report: &BenchReport) -> Vec<(String, Vec<ConvergenceCurve>)> {
    let mut grouped: Vec<(String, Vec<ConvergenceCurve>)> = Vec::new();
    for c in &report.curves {
        let curve = ConvergenceCurve {
            label: format!("{} (mean of {} runs)", c.algorithm.as_str().to_uppercase(), report.spec.runs),
            mean: c.mean.clone(),
            band: (report.spec.runs > 1).then(|| (c.best.clone(), c.worst.clone())),
        };
        match grouped.iter_mut().find(|(s, _)| *s == c.scenario) {
            Some((_, curves)) => curves.push(curve),
            None => grouped.push((c.scenario.clone(), vec![curve])),
        }
    }
    grouped
}

/// The title of a bench's convergence figure for `scenario`.
pub fn bench_title(scenario: &str) -> String {
    format!("Convergence on {scenario}: mean over runs, band from best to worst run")
}

/// `(iteration, value)` pairs of `values` at `kept`, iterations counted from 1.
fn points(values: &[f64], kept: &[usize]) -> Vec<(f64, f64)> {
    kept.iter().filter_map(|&i| values.get(i).map(|&v| ((i + 1) as f64, v))).filter(|p| p.1.is_finite()).collect()
}

/// Draws `curves` (best fitness against iteration, all overlaid) under `title`, as SVG.
/// The fitness axis is logarithmic when the values span more than a factor of 20.
pub fn convergence_svg(title: &str, curves: &[ConvergenceCurve]) -> Result<String, PlotError> {
    let iterations = curves.iter().map(|c| c.mean.len()).max().unwrap_or(0);
    let all = curves.iter().flat_map(|c| {
        let band = c.band.iter().flat_map(|(b, w)| b.iter().chain(w.iter()));
        c.mean.iter().chain(band).copied()
    });
    let values: Vec<f64> = all.filter(|v| v.is_finite()).collect();
    if iterations == 0 || values.is_empty() {
        return Err(PlotError::Empty("no convergence values"));
    }
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let x = 0.0..(iterations as f64 + 1.0).max(2.0);
    let tail_from = iterations / 4;
    let tail: Vec<f64> = curves
        .iter()
        .flat_map(|c| {
            let band = c.band.iter().flat_map(|(b, w)| b.iter().skip(tail_from).chain(w.iter().skip(tail_from)));
            c.mean.iter().skip(tail_from).chain(band).copied()
        })
        .filter(|v| v.is_finite())
        .collect();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(title, style::bold(CAPTION))?;
        let (full, zoom) = root.split_vertically(root.dim_in_pixel().1 * 3 / 5);
        if lo > 0.0 && hi / lo > 20.0 {
            draw(
                &full,
                curves,
                0,
                x.clone(),
                (lo / 1.2..hi * 1.2).log_scale(),
                "best objective (mm, log scale)",
                true,
            )?;
        } else {
            let (y0, y1) = style::padded_range([lo, hi], 0.05).unwrap_or((lo - 1.0, hi + 1.0));
            draw(&full, curves, 0, x.clone(), y0..y1, "best objective (mm)", true)?;
        }
        let (z0, z1) = style::padded_range(tail, 0.08).unwrap_or((lo, hi));
        let zx = tail_from as f64..x.end;
        draw(&zoom, curves, tail_from, zx, z0..z1, "best objective (mm), last 3/4", false)?;
        root.present()?;
    }
    Ok(svg)
}

/// Draws the curves from index `from` on `root` with fitness axis `y` described by `y_desc`;
/// the legend only when `legend`.
fn draw<DB, Y>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    curves: &[ConvergenceCurve],
    from: usize,
    x: std::ops::Range<f64>,
    y: Y,
    y_desc: &str,
    legend: bool,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart =
        ChartBuilder::on(root).margin(20).x_label_area_size(60).y_label_area_size(100).build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc("iteration")
        .y_labels(12)
        .x_label_formatter(&|v| style::whole(v))
        .y_label_formatter(&|v| style::whole(v))
        .y_desc(y_desc)
        .axis_desc_style(style::font(AXIS))
        .label_style(style::font(LABEL))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (i, curve) in curves.iter().enumerate() {
        let color = style::color(i);
        let kept: Vec<usize> =
            style::kept_indices(curve.mean.len(), MAX_POINTS).into_iter().filter(|&i| i >= from).collect();
        if let Some((best, worst)) = &curve.band {
            let mut outline = points(best, &kept);
            outline.extend(points(worst, &kept).into_iter().rev());
            if outline.len() >= 3 {
                chart.draw_series(std::iter::once(Polygon::new(outline, color.mix(0.15).filled())))?;
            }
        }
        let line = chart.draw_series(LineSeries::new(points(&curve.mean, &kept), color.stroke_width(3)))?;
        if !legend {
            continue;
        }
        line.label(match curve.mean.last() {
            Some(last) => format!("{}: final {last:.1} mm", curve.label),
            None => curve.label.clone(),
        })
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], color.stroke_width(3)));
    }
    if !legend {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(style::font(LABEL))
        .background_style(WHITE.mix(0.9))
        .border_style(style::GREY)
        .margin(14)
        .legend_area_size(44)
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_curve_set_is_an_error() {
        assert!(matches!(convergence_svg("t", &[]), Err(PlotError::Empty(_))));
    }
}
