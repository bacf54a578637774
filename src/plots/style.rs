//! Shared look of every figure: palette, fonts, sizes, and padded axis ranges.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontFamily, FontStyle, RGBColor};

use super::PlotError;

/// A colour-blind-safe palette (Okabe-Ito, without yellow, which is unreadable on white).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(230, 159, 0),   // orange
    RGBColor(0, 0, 0),       // black
];

/// The `i`-th series colour, cycling.
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Mid grey, for limits and guides.
pub const GREY: RGBColor = RGBColor(120, 120, 120);
/// Sphere fill.
pub const SPHERE: RGBColor = RGBColor(190, 190, 190);
/// Start marker.
pub const START: RGBColor = RGBColor(0, 158, 115);
/// Goal marker.
pub const GOAL: RGBColor = RGBColor(213, 94, 0);

/// A sans-serif font of `size` px (the SVG viewer picks the face).
pub fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::SansSerif, size, FontStyle::Normal)
}

/// A bold sans-serif font of `size` px, for captions.
pub fn bold(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::SansSerif, size, FontStyle::Bold)
}

/// Caption size (px).
pub const CAPTION: f64 = 26.0;
/// Axis description size (px).
pub const AXIS: f64 = 20.0;
/// Tick label and legend size (px).
pub const LABEL: f64 = 17.0;

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
pub enum Swatch {
    /// A line sample of this colour and width (px).
    Line(RGBColor, u32),
    /// A dashed line sample.
    Dashed(RGBColor),
    /// A filled disc with a black rim.
    Disc(RGBColor),
    /// A translucent disc with a grey rim (a sphere).
    Sphere,
}

/// Draws `entries` left to right on a strip `area` outside the plots, so a legend never covers
/// data: in one centred row when it fits, else in as many centred rows as needed, spread evenly
/// over the strip's height.
pub fn legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(Swatch, String)],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    let widths: Vec<i32> = entries.iter().map(|(_, name)| 44 + text_width(name) + 22).collect();
    let room = w as i32 - 20;
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut used = 0;
    for (i, &width) in widths.iter().enumerate() {
        if rows.last().is_some_and(|row| !row.is_empty() && used + width > room) {
            rows.push(Vec::new());
            used = 0;
        }
        if let Some(row) = rows.last_mut() {
            row.push(i);
        }
        used += width;
    }
    let step = h as i32 / (rows.len() as i32 + 1);
    for (r, row) in rows.iter().enumerate() {
        let y = step * (r as i32 + 1);
        let mut x = ((w as i32 - row.iter().map(|&i| widths[i]).sum::<i32>()) / 2).max(10);
        for &i in row {
            legend_entry(area, &entries[i], (x, y))?;
            x += widths[i];
        }
    }
    Ok(())
}

/// Draws one legend entry, its swatch starting at `(x, y)` (px) and its name after it.
fn legend_entry<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (swatch, name): &(Swatch, String),
    (x, y): (i32, i32),
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    match *swatch {
        Swatch::Line(c, stroke) => area.draw(&PathElement::new(vec![(x, y), (x + 36, y)], c.stroke_width(stroke)))?,
        Swatch::Dashed(c) => {
            area.draw(&PathElement::new(vec![(x, y), (x + 14, y)], c.stroke_width(2)))?;
            area.draw(&PathElement::new(vec![(x + 22, y), (x + 36, y)], c.stroke_width(2)))?;
        }
        Swatch::Disc(c) => {
            area.draw(&Circle::new((x + 18, y), 8, c.filled()))?;
            area.draw(&Circle::new((x + 18, y), 8, BLACK.stroke_width(2)))?;
        }
        Swatch::Sphere => {
            area.draw(&Circle::new((x + 18, y), 11, SPHERE.mix(0.45).filled()))?;
            area.draw(&Circle::new((x + 18, y), 11, GREY.stroke_width(1)))?;
        }
    }
    let text = font(LABEL).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    area.draw(&Text::new(name.clone(), (x + 44, y), text))?;
    Ok(())
}

/// Estimated width (px) of `text` at the [`LABEL`] size (sans-serif averages about 0.5 em).
pub fn text_width(text: &str) -> i32 {
    (text.chars().count() as f64 * LABEL * 0.5).ceil() as i32
}

/// Tick labels without decimals, for mm and iteration axes.
pub fn whole(v: &f64) -> String {
    format!("{v:.0}")
}

/// The smallest and largest finite value of `values`, widened by `pad` of the span on each
/// side; a zero span is widened by 1 (or 5 % of the magnitude). `None` when nothing is finite.
pub fn padded_range(values: impl IntoIterator<Item = f64>, pad: f64) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo > hi {
        return None;
    }
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(1.0) {
        let w = (0.05 * hi.abs()).max(1.0);
        return Some((lo - w, hi + w));
    }
    Some((lo - pad * span, hi + pad * span))
}

/// Indices drawn of a series of `n` values: all of them up to `max`, else an even stride that
/// keeps the last, so a figure stays small however long the run.
pub fn kept_indices(n: usize, max: usize) -> Vec<usize> {
    let stride = n.div_ceil(max.max(1)).max(1);
    let mut kept: Vec<usize> = (0..n).step_by(stride).collect();
    if n > 0 && kept.last() != Some(&(n - 1)) {
        kept.push(n - 1);
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_padded_and_skip_non_finite_values() {
        assert_eq!(padded_range([0.0, 10.0, f64::NAN], 0.1), Some((-1.0, 11.0)));
        assert_eq!(padded_range([3.0, 3.0], 0.1), Some((2.0, 4.0)));
        assert_eq!(padded_range([f64::INFINITY], 0.1), None);
    }

    #[test]
    fn long_series_are_thinned_and_keep_their_last_point() {
        assert_eq!(kept_indices(5, 10), vec![0, 1, 2, 3, 4]);
        let kept = kept_indices(3001, 1000);
        assert!(kept.len() <= 1001);
        assert_eq!(kept.first(), Some(&0));
        assert_eq!(kept.last(), Some(&3000));
    }
}
