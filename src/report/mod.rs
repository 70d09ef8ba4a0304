//! Reporting: learning-curve charts (SVG and PNG) and Markdown tables of [`Curve`]s.
//!
//! A chart is the view of the paper's Fig. 4 and Fig. 7: the object position (1..n) on the x axis,
//! the mean number of attempts on the y axis, one coloured line with markers per series (a disc,
//! triangle, square or diamond, left out past 30 positions where they would touch) and its 95%
//! confidence interval as a shaded band, a legend to the right of the plot and the title above.
//!
//! Text is measured (both formats) and drawn (PNG) with a subset of DejaVu Sans embedded in the
//! library (`assets/fonts/DejaVuSans-subset.ttf`, licence beside it), so charts need no system
//! font and every machine draws the same pixels; the SVG names the generic `sans-serif` family
//! and leaves the glyphs to the viewer. The same input always gives the same bytes.

use ab_glyph::FontRef;
use plotters::prelude::*;

mod chart;
mod markdown;
#[cfg(test)]
mod tests;
mod typeset;

use crate::experiment::curve::Curve;
use chart::draw_chart;
pub use markdown::markdown_table;
use typeset::Typeset;

/// The font every chart's text is measured and (in PNG) drawn with.
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");

/// The family name the SVG gives its text.
const FAMILY: &str = "sans-serif";

/// Plotters' font sizes are this many times the em (its SVG backend writes `size / 1.24`).
const SIZE_PER_EM: f64 = 1.24;

/// The size of an SVG chart, in user units.
const SVG_SIZE: (u32, u32) = (800, 500);

/// The size the chart's proportions are designed for; other sizes scale fonts and strokes.
const DESIGN_SIZE: (f64, f64) = (800.0, 500.0);

/// The smallest PNG drawn: below it the axes, labels and legend no longer fit.
const MIN_PNG_SIZE: (u32, u32) = (200, 125);

/// The largest PNG side drawn.
const MAX_PNG_SIDE: u32 = 16_384;

/// Series colours: the Okabe–Ito palette, distinguishable with the common colour-vision
/// deficiencies (its yellow, hard to see on white, last).
const COLOURS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

/// Above this many positions the markers would touch: the curves are drawn as lines only.
const MAX_MARKED_POSITIONS: usize = 30;

/// Opacity of a confidence band.
const BAND_OPACITY: f64 = 0.18;

/// What the x axis of a chart counts: its label, and the value of the first point (position 1).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct XAxis {
    /// The axis label.
    pub label: String,
    /// The value shown at position 1 (the next positions count up from it).
    pub first: usize,
    /// How much each next position adds (1: positions; a window's width: windows of visits).
    pub step: usize,
}

impl XAxis {
    /// The learning curve's axis: the object position, from 1.
    pub fn positions() -> Self {
        XAxis {
            label: "object position".into(),
            first: 1,
            step: 1,
        }
    }
}

/// One curve of a chart or table, with the name its legend and column show.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The name shown in the legend and as the table's column header.
    pub label: String,
    /// The learning curve.
    pub curve: Curve,
}

/// What can go wrong while drawing a chart.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The requested image size cannot hold a chart.
    #[error("cannot draw a {width}x{height} chart: {reason}")]
    Size {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// Why the size is refused.
        reason: String,
    },
    /// The embedded font could not be loaded.
    #[error("the embedded chart font (assets/fonts/DejaVuSans-subset.ttf) cannot be loaded")]
    Font,
    /// The plotting library failed to draw the chart.
    #[error("cannot draw the chart: {0}")]
    Draw(String),
    /// The pixels could not be encoded as PNG.
    #[error("cannot encode the chart as PNG: {0}")]
    Encode(#[from] png::EncodingError),
}

/// The learning-curve chart of `series` as an 800 × 500 SVG document.
///
/// Drawing into a string cannot fail once the embedded font is loaded; should the plotting
/// library still report an error, the document returned is a blank chart holding the title and
/// the error message instead.
pub fn plot_svg(title: &str, series: &[Series]) -> String {
    plot_svg_with(title, &XAxis::positions(), series)
}

/// [`plot_svg`] over another x axis (a point's position p is labelled `first + (p - 1) × step`).
pub fn plot_svg_with(title: &str, axis: &XAxis, series: &[Series]) -> String {
    try_plot_svg(title, axis, series).unwrap_or_else(|error| error_svg(title, &error))
}

/// The learning-curve chart of `series` as a `width` × `height` PNG (8-bit RGB), fonts and
/// strokes scaled from the 800 × 500 design.
pub fn plot_png(
    title: &str,
    series: &[Series],
    width: u32,
    height: u32,
) -> Result<Vec<u8>, ReportError> {
    plot_png_with(title, &XAxis::positions(), series, width, height)
}

/// [`plot_png`] over another x axis.
pub fn plot_png_with(
    title: &str,
    axis: &XAxis,
    series: &[Series],
    width: u32,
    height: u32,
) -> Result<Vec<u8>, ReportError> {
    let refuse = |reason: String| ReportError::Size {
        width,
        height,
        reason,
    };
    if width < MIN_PNG_SIZE.0 || height < MIN_PNG_SIZE.1 {
        return Err(refuse(format!(
            "the smallest chart is {}x{}",
            MIN_PNG_SIZE.0, MIN_PNG_SIZE.1
        )));
    }
    if width > MAX_PNG_SIDE || height > MAX_PNG_SIDE {
        return Err(refuse(format!(
            "a side may be at most {MAX_PNG_SIDE} pixels"
        )));
    }
    let font = load_font()?;
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    {
        let backend = BitMapBackend::with_buffer(&mut pixels, (width, height));
        let root = Typeset::new(backend, font, true).into_drawing_area();
        draw_chart(&root, title, axis, series)?;
        root.present().map_err(draw_error)?;
    }
    let mut png_bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut png_bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&pixels)?;
    writer.finish()?;
    Ok(png_bytes)
}

/// [`plot_svg`], with its error.
fn try_plot_svg(title: &str, axis: &XAxis, series: &[Series]) -> Result<String, ReportError> {
    let font = load_font()?;
    let mut svg = String::new();
    {
        let backend = SVGBackend::with_string(&mut svg, SVG_SIZE);
        let root = Typeset::new(backend, font, false).into_drawing_area();
        draw_chart(&root, title, axis, series)?;
        root.present().map_err(draw_error)?;
    }
    Ok(svg)
}

/// A blank SVG chart that says why the real one could not be drawn.
fn error_svg(title: &str, error: &ReportError) -> String {
    let (width, height) = SVG_SIZE;
    format!(
        "<svg width=\"{width}\" height=\"{height}\" viewBox=\"0 0 {width} {height}\" \
         xmlns=\"http://www.w3.org/2000/svg\">\n\
         <rect width=\"{width}\" height=\"{height}\" fill=\"#FFFFFF\"/>\n\
         <text x=\"{x}\" y=\"40\" text-anchor=\"middle\" font-family=\"{FAMILY}\" \
         font-size=\"18\">{title}</text>\n\
         <text x=\"{x}\" y=\"{y}\" text-anchor=\"middle\" font-family=\"{FAMILY}\" \
         font-size=\"14\">{message}</text>\n</svg>\n",
        x = width / 2,
        y = height / 2,
        title = escape_xml(title),
        message = escape_xml(&error.to_string()),
    )
}

/// The embedded font.
fn load_font() -> Result<FontRef<'static>, ReportError> {
    FontRef::try_from_slice(FONT).map_err(|_| ReportError::Font)
}

/// A plotting error as a [`ReportError`].
fn draw_error<E: std::error::Error + Send + Sync>(error: DrawingAreaErrorKind<E>) -> ReportError {
    ReportError::Draw(error.to_string())
}

/// Text as XML character data or attribute value.
fn escape_xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            other => out.push(other),
        }
    }
    out
}
