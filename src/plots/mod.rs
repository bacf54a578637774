//! Figures as SVG: convergence, path views, joint profiles (the paper's Figs. 7-12).
//!
//! Every figure is drawn with plotters' SVG backend, which writes text as `<text>` elements and
//! so needs no system fonts. Each entry point returns the whole SVG document as a `String`.

pub mod convergence;
pub mod files;
pub mod joints;
pub mod path;
mod projection;
mod style;

pub use convergence::{ConvergenceCurve, bench_curves, bench_title, convergence_svg, plan_convergence_svg, plan_curve};
pub use files::{write_bench_plots, write_plan_plots};
pub use joints::{figure_bounds, joints_svg};
pub use path::path_svg;

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The input holds nothing to draw (no iterations, no points, no samples).
    #[error("nothing to draw: {0}")]
    Empty(&'static str),
    /// The drawing backend failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// Writing a figure to disk failed.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file that could not be written.
        path: String,
        /// The operating system's reason.
        message: String,
    },
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        PlotError::Draw(e.to_string())
    }
}
