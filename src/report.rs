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

use std::ops::Range;

use ab_glyph::FontRef;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::experiment::curve::{Curve, Point};
use typeset::Typeset;

/// The font every chart's text is measured and (in PNG) drawn with.
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans-subset.ttf");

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
}

impl XAxis {
    /// The learning curve's axis: the object position, from 1.
    pub fn positions() -> Self {
        XAxis {
            label: "object position".into(),
            first: 1,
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

/// [`plot_svg`] over another x axis (a point's position p is drawn at `first + p - 1`).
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

/// A Markdown table of `series`: one row per object position, one column per series, each cell
/// `mean [ci95_low, ci95_high]` with two decimals (empty where a series has no such position).
pub fn markdown_table(series: &[Series]) -> String {
    let mut out = String::from("| position |");
    for s in series {
        out += &format!(" {} |", escape_markdown_cell(&s.label));
    }
    out += "\n| ---: |";
    for _ in series {
        out += " :--- |";
    }
    out.push('\n');
    for position in 1..=positions(series) {
        out += &format!("| {position} |");
        for s in series {
            match s.curve.points.iter().find(|p| p.position == position) {
                Some(p) => {
                    out += &format!(
                        " {} [{}, {}] |",
                        number(p.mean),
                        number(p.ci95_low),
                        number(p.ci95_high)
                    )
                }
                None => out += " |",
            }
        }
        out.push('\n');
    }
    out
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

/// The text-drawing backend wrapper.
mod typeset {
    use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
    use plotters::style::text_anchor::{HPos, VPos};
    use plotters_backend::{
        BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend,
        DrawingErrorKind,
    };

    use super::SIZE_PER_EM;

    /// A drawing backend that measures text with the embedded font and, when `rasterise` is set,
    /// draws it itself (each glyph at its own bearing and the baseline, antialiased); every other
    /// operation, and text when `rasterise` is unset (SVG `<text>`), goes to the backend inside.
    pub(super) struct Typeset<B> {
        inner: B,
        font: FontRef<'static>,
        rasterise: bool,
    }

    impl<B: DrawingBackend> Typeset<B> {
        pub(super) fn new(inner: B, font: FontRef<'static>, rasterise: bool) -> Self {
            Typeset {
                inner,
                font,
                rasterise,
            }
        }

        /// The font scaled for a plotters text size: one em is `size / 1.24` pixels, as in the SVG.
        fn scaled(&self, size: f64) -> ab_glyph::PxScaleFont<FontRef<'static>> {
            let em = (size / SIZE_PER_EM) as f32;
            let units_per_em = self.font.units_per_em().unwrap_or(2048.0);
            let height = em * self.font.height_unscaled() / units_per_em;
            self.font.clone().into_scaled(PxScale::from(height))
        }

        /// The caret position of each character of `text` and the advance after the last.
        fn layout<F: Font>(font: &impl ScaleFont<F>, text: &str) -> (Vec<f32>, f32) {
            let mut carets = Vec::with_capacity(text.len());
            let mut caret = 0.0;
            let mut previous = None;
            for c in text.chars() {
                let id = font.glyph_id(c);
                if let Some(previous) = previous {
                    caret += font.kern(previous, id);
                }
                carets.push(caret);
                caret += font.h_advance(id);
                previous = Some(id);
            }
            (carets, caret)
        }
    }

    impl<B: DrawingBackend> DrawingBackend for Typeset<B> {
        type ErrorType = B::ErrorType;

        fn get_size(&self) -> (u32, u32) {
            self.inner.get_size()
        }

        fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            self.inner.ensure_prepared()
        }

        fn present(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            self.inner.present()
        }

        fn draw_pixel(
            &mut self,
            point: BackendCoord,
            color: BackendColor,
        ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            self.inner.draw_pixel(point, color)
        }

        fn draw_line<S: BackendStyle>(
            &mut self,
            from: BackendCoord,
            to: BackendCoord,
            style: &S,
        ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            self.inner.draw_line(from, to, style)
        }

        fn draw_rect<S: BackendStyle>(
            &mut self,
            upper_left: BackendCoord,
            bottom_right: BackendCoord,
            style: &S,
            fill: bool,
        ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            self.inner.draw_rect(upper_left, bottom_right, style, fill)
        }

        fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
            &mut self,
            path: I,
            style: &S,
        ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            self.inner.draw_path(path, style)
        }

        fn draw_circle<S: BackendStyle>(
            &mut self,
            center: BackendCoord,
            radius: u32,
            style: &S,
            fill: bool,
        ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            self.inner.draw_circle(center, radius, style, fill)
        }

        fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
            &mut self,
            vert: I,
            style: &S,
        ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            self.inner.fill_polygon(vert, style)
        }

        fn blit_bitmap(
            &mut self,
            pos: BackendCoord,
            size: (u32, u32),
            src: &[u8],
        ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            self.inner.blit_bitmap(pos, size, src)
        }

        fn estimate_text_size<S: BackendTextStyle>(
            &self,
            text: &str,
            style: &S,
        ) -> Result<(u32, u32), DrawingErrorKind<B::ErrorType>> {
            let font = self.scaled(style.size());
            let (_, width) = Self::layout(&font, text);
            Ok((width.ceil() as u32, font.height().ceil() as u32))
        }

        fn draw_text<S: BackendTextStyle>(
            &mut self,
            text: &str,
            style: &S,
            pos: BackendCoord,
        ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
            if !self.rasterise {
                return self.inner.draw_text(text, style, pos);
            }
            let colour = style.color();
            if colour.alpha == 0.0 {
                return Ok(());
            }
            let font = self.scaled(style.size());
            let (carets, width) = Self::layout(&font, text);
            // The text box runs from the ascender (top) to the descender (bottom) line.
            let dx = match style.anchor().h_pos {
                HPos::Left => 0.0,
                HPos::Center => -width / 2.0,
                HPos::Right => -width,
            };
            let dy = match style.anchor().v_pos {
                VPos::Top => 0.0,
                VPos::Center => -font.height() / 2.0,
                VPos::Bottom => -font.height(),
            };
            let transform = style.transform();
            let (image_width, image_height) = self.inner.get_size();
            for (c, caret) in text.chars().zip(carets) {
                let glyph = font
                    .glyph_id(c)
                    .with_scale_and_position(font.scale(), point(dx + caret, dy + font.ascent()));
                let Some(outline) = font.outline_glyph(glyph) else {
                    continue;
                };
                let bounds = outline.px_bounds();
                let mut coverage = Vec::new();
                outline.draw(|x, y, c| coverage.push((x, y, c)));
                for (x, y, c) in coverage {
                    if c <= 0.0 {
                        continue;
                    }
                    let (x, y) = transform.transform(
                        bounds.min.x as i32 + x as i32,
                        bounds.min.y as i32 + y as i32,
                    );
                    let (x, y) = (pos.0 + x, pos.1 + y);
                    if x < 0 || y < 0 || x >= image_width as i32 || y >= image_height as i32 {
                        continue;
                    }
                    let pixel = BackendColor {
                        alpha: colour.alpha * f64::from(c.min(1.0)),
                        rgb: colour.rgb,
                    };
                    self.inner.draw_pixel((x, y), pixel)?;
                }
            }
            Ok(())
        }
    }
}

/// A plotting error as a [`ReportError`].
fn draw_error<E: std::error::Error + Send + Sync>(error: DrawingAreaErrorKind<E>) -> ReportError {
    ReportError::Draw(error.to_string())
}

/// Sizes in pixels for a drawing area, scaled from the design size.
struct Layout {
    scale: f64,
}

impl Layout {
    fn new((width, height): (u32, u32)) -> Self {
        let scale = (f64::from(width) / DESIGN_SIZE.0).min(f64::from(height) / DESIGN_SIZE.1);
        Layout { scale }
    }

    /// A length of `design` pixels at the design size, at least one pixel.
    fn px(&self, design: f64) -> u32 {
        (design * self.scale).round().max(1.0) as u32
    }

    /// [`Layout::px`] as a signed backend offset.
    fn offset(&self, design: f64) -> i32 {
        self.px(design) as i32
    }

    /// A font of `design` pixels at the design size.
    fn font(&self, design: f64) -> FontDesc<'static> {
        (FAMILY, (design * self.scale).max(6.0)).into_font()
    }
}

/// A linear axis over `range` with tick marks, labels and grid lines at `ticks` only.
struct Axis {
    range: Range<f64>,
    ticks: Vec<f64>,
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, (low, high): (i32, i32)) -> i32 {
        let fraction = (value - self.range.start) / (self.range.end - self.range.start);
        low + (fraction * f64::from(high - low)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// The number of positions on the x axis: the longest curve's.
fn positions(series: &[Series]) -> usize {
    series
        .iter()
        .flat_map(|s| s.curve.points.iter().map(|p| p.position))
        .max()
        .unwrap_or(0)
}

/// The points of a curve that can be drawn (finite mean and interval, position from 1).
fn drawable(curve: &Curve) -> impl Iterator<Item = &Point> {
    curve.points.iter().filter(|p| {
        p.position >= 1 && p.mean.is_finite() && p.ci95_low.is_finite() && p.ci95_high.is_finite()
    })
}

/// The x ticks: every position, or 1 and the multiples of a round step when there are too many
/// positions to label each.
fn x_ticks(n: usize) -> Vec<f64> {
    const MOST_LABELS: usize = 15;
    if n <= MOST_LABELS {
        return (1..=n).map(|t| t as f64).collect();
    }
    let mut magnitude = 1;
    let step = loop {
        if let Some(step) = [1, 2, 5]
            .into_iter()
            .map(|m| m * magnitude)
            .find(|&s| s >= 2 && n / s <= 12)
        {
            break step;
        }
        magnitude *= 10;
    };
    std::iter::once(1)
        .chain((step..=n).step_by(step))
        .map(|t| t as f64)
        .collect()
}

/// The top of the y axis: a little above the highest mean or interval end, at least 1.
fn y_top(series: &[Series]) -> f64 {
    let highest = series
        .iter()
        .flat_map(|s| drawable(&s.curve))
        .map(|p| p.mean.max(p.ci95_high))
        .fold(1.0, f64::max);
    highest * 1.08
}

/// The y-tick label: as few decimals as the tick needs.
fn y_label(y: &f64) -> String {
    let rounded = format!("{y:.2}");
    rounded
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_string()
}

/// Draws the whole chart on `root`.
fn draw_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    axis: &XAxis,
    series: &[Series],
) -> Result<(), ReportError> {
    let layout = Layout::new(root.dim_in_pixel());
    root.fill(&WHITE).map_err(draw_error)?;
    let margin = layout.px(14.0);
    let framed = root.margin(margin, margin, margin, margin);
    let body = framed
        .titled(title, layout.font(21.0).color(&BLACK))
        .map_err(draw_error)?;

    let legend_width = legend_width(&body, series, &layout)?;
    let (body_width, _) = body.dim_in_pixel();
    let (plot, legend) = body.split_horizontally(body_width.saturating_sub(legend_width));

    let n = positions(series).max(1);
    let top = y_top(series);
    let mut chart = ChartBuilder::on(&plot)
        .margin_top(layout.px(6.0))
        .margin_right(layout.px(6.0))
        .x_label_area_size(layout.px(50.0))
        .y_label_area_size(layout.px(56.0))
        .build_cartesian_2d(
            Axis {
                range: 0.5..n as f64 + 0.5,
                ticks: x_ticks(n),
            },
            Axis {
                range: 0.0..top,
                ticks: y_ticks(top),
            },
        )
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc(axis.label.as_str())
        .y_desc("mean attempts")
        .axis_desc_style(layout.font(15.0).color(&BLACK))
        .label_style(layout.font(13.0).color(&BLACK))
        .x_label_formatter(&|x| format!("{:.0}", x - 1.0 + axis.first as f64))
        .y_label_formatter(&y_label)
        .bold_line_style(BLACK.mix(0.1).stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.mix(0.75).stroke_width(layout.px(1.2)))
        .set_all_tick_mark_size(layout.px(5.0))
        .draw()
        .map_err(draw_error)?;

    let stroke = layout.px(2.2);
    let radius = layout.offset(4.0);
    for (index, s) in series.iter().enumerate() {
        let band: Vec<(f64, f64)> = drawable(&s.curve)
            .map(|p| (p.position as f64, p.ci95_high.clamp(0.0, top)))
            .chain(
                drawable(&s.curve)
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .map(|p| (p.position as f64, p.ci95_low.clamp(0.0, top))),
            )
            .collect();
        if band.len() >= 4 {
            chart
                .draw_series(std::iter::once(Polygon::new(
                    band,
                    colour(index).mix(BAND_OPACITY).filled(),
                )))
                .map_err(draw_error)?;
        }
    }
    for (index, s) in series.iter().enumerate() {
        let style = colour(index).stroke_width(stroke);
        chart
            .draw_series(LineSeries::new(
                drawable(&s.curve).map(|p| (p.position as f64, p.mean)),
                style,
            ))
            .map_err(draw_error)?;
        if n > MAX_MARKED_POSITIONS {
            continue;
        }
        chart
            .draw_series(drawable(&s.curve).map(|p| {
                EmptyElement::at((p.position as f64, p.mean))
                    + Polygon::new(marker_shape(index, radius), colour(index).filled())
            }))
            .map_err(draw_error)?;
    }

    draw_legend(&legend, series, &layout, n <= MAX_MARKED_POSITIONS)
}

/// The y ticks: about eight round steps from 0 to `top`.
fn y_ticks(top: f64) -> Vec<f64> {
    let rough = top / 8.0;
    let magnitude = 10f64.powf(rough.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * magnitude)
        .find(|&s| s >= rough)
        .unwrap_or(10.0 * magnitude);
    (0..)
        .map(|i| f64::from(i) * step)
        .take_while(|&y| y <= top + 1e-9)
        .collect()
}

/// The colour of the `index`-th series.
fn colour(index: usize) -> RGBColor {
    COLOURS[index % COLOURS.len()]
}

/// The outline of the `index`-th series' marker around (0, 0): a disc, triangle, square or
/// diamond of about `radius` pixels.
fn marker_shape(index: usize, radius: i32) -> Vec<(i32, i32)> {
    let r = radius;
    match index % 4 {
        0 => {
            const SIDES: usize = 20;
            (0..SIDES)
                .map(|k| {
                    let angle = std::f64::consts::TAU * k as f64 / SIDES as f64;
                    let r = f64::from(r);
                    (
                        (r * angle.cos()).round() as i32,
                        (r * angle.sin()).round() as i32,
                    )
                })
                .collect()
        }
        1 => {
            let t = r + r / 3;
            vec![(0, -t), (t, t * 3 / 4), (-t, t * 3 / 4)]
        }
        2 => {
            let s = r - r / 8;
            vec![(-s, -s), (s, -s), (s, s), (-s, s)]
        }
        _ => {
            let d = r + r / 4;
            vec![(0, -d), (d, 0), (0, d), (-d, 0)]
        }
    }
}

/// The width of the legend column: the longest label and its swatch, or nothing without series.
fn legend_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[Series],
    layout: &Layout,
) -> Result<u32, ReportError> {
    if series.is_empty() {
        return Ok(0);
    }
    let font = TextStyle::from(layout.font(14.0));
    let mut widest = 0;
    for s in series {
        let (width, _) = area
            .estimate_text_size(&s.label, &font)
            .map_err(draw_error)?;
        widest = widest.max(width);
    }
    let (area_width, _) = area.dim_in_pixel();
    let width = layout.px(LEGEND_GAP + 2.0 * LEGEND_PAD + SWATCH + SWATCH_GAP) + widest;
    Ok(width.min(area_width * 2 / 5))
}

/// Space between the plot and the legend box.
const LEGEND_GAP: f64 = 12.0;
/// Padding inside the legend box.
const LEGEND_PAD: f64 = 10.0;
/// Length of a legend's line sample.
const SWATCH: f64 = 30.0;
/// Space between the line sample and the label.
const SWATCH_GAP: f64 = 8.0;
/// Height of a legend row.
const LEGEND_ROW: f64 = 22.0;

/// Draws the legend box in its column: one row per series, line sample (with its marker when the
/// plot has markers) and label.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[Series],
    layout: &Layout,
    marked: bool,
) -> Result<(), ReportError> {
    if series.is_empty() {
        return Ok(());
    }
    let (width, _) = area.dim_in_pixel();
    let left = layout.offset(LEGEND_GAP);
    let top = layout.offset(6.0);
    let pad = layout.offset(LEGEND_PAD);
    let row = layout.offset(LEGEND_ROW);
    let right = width as i32 - 1;
    let bottom = top + 2 * pad + row * series.len() as i32 - layout.offset(4.0);
    area.draw(&Rectangle::new(
        [(left, top), (right, bottom)],
        WHITE.filled(),
    ))
    .map_err(draw_error)?;
    area.draw(&Rectangle::new(
        [(left, top), (right, bottom)],
        BLACK.mix(0.35).stroke_width(1),
    ))
    .map_err(draw_error)?;

    let text = TextStyle::from(layout.font(14.0))
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let stroke = layout.px(2.2);
    let radius = layout.offset(4.0);
    let swatch = layout.offset(SWATCH);
    for (index, s) in series.iter().enumerate() {
        let x = left + pad;
        let y = top + pad + row * index as i32 + (row - layout.offset(4.0)) / 2;
        area.draw(&PathElement::new(
            vec![(x, y), (x + swatch, y)],
            colour(index).stroke_width(stroke),
        ))
        .map_err(draw_error)?;
        if marked {
            area.draw(
                &(EmptyElement::at((x + swatch / 2, y))
                    + Polygon::new(marker_shape(index, radius), colour(index).filled())),
            )
            .map_err(draw_error)?;
        }
        area.draw(&Text::new(
            s.label.clone(),
            (x + swatch + layout.offset(SWATCH_GAP), y),
            text.clone(),
        ))
        .map_err(draw_error)?;
    }
    Ok(())
}

/// A number for the table: two decimals, `n/a` when not finite.
fn number(value: f64) -> String {
    if value.is_finite() {
        format!("{value:.2}")
    } else {
        "n/a".to_string()
    }
}

/// A label as a Markdown table cell: pipes escaped, line breaks as spaces.
fn escape_markdown_cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A decreasing curve of `n` positions, like an ontology learner's.
    fn curve(n: usize, start: f64, slope: f64) -> Curve {
        let points = (1..=n)
            .map(|position| {
                let mean = (start - slope * (position as f64 - 1.0)).max(1.0);
                let half = 0.1 * mean;
                Point {
                    position,
                    mean,
                    ci95_low: mean - half,
                    ci95_high: mean + half,
                    trials: 1000,
                    cap_hits: 0,
                }
            })
            .collect();
        Curve { points, cap: 16 }
    }

    fn two_series() -> Vec<Series> {
        vec![
            Series {
                label: "Approach II (ontology)".to_string(),
                curve: curve(9, 6.0, 0.55),
            },
            Series {
                label: "Approach I (voting) & <random>".to_string(),
                curve: curve(9, 8.0, 0.4),
            },
        ]
    }

    /// The `points` attribute of the polyline drawn in `colour`.
    fn polyline_points(svg: &str, colour: RGBColor) -> Vec<String> {
        let stroke = format!(
            "stroke=\"#{:02X}{:02X}{:02X}\"",
            colour.0, colour.1, colour.2
        );
        let line = svg
            .lines()
            .find(|l| l.starts_with("<polyline") && l.contains(&stroke))
            .expect("a polyline in the series colour");
        let start = line.find("points=\"").expect("points") + "points=\"".len();
        let end = start + line[start..].find('"').expect("end of points");
        line[start..end]
            .split_whitespace()
            .map(str::to_string)
            .collect()
    }

    #[test]
    fn svg_has_title_labels_axes_and_every_point() {
        let series = two_series();
        let svg = plot_svg("Fig. 7: attempts per object", &series);
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("Fig. 7: attempts per object"));
        assert!(svg.contains("Approach II (ontology)"));
        assert!(svg.contains("Approach I (voting) &amp; &lt;random&gt;"));
        assert!(svg.contains("object position"));
        assert!(svg.contains("mean attempts"));
        for (index, s) in series.iter().enumerate() {
            assert_eq!(
                polyline_points(&svg, colour(index)).len(),
                s.curve.points.len()
            );
        }
        // Markers: n on the plot plus one in the legend, per series.
        for index in 0..series.len() {
            let c = colour(index);
            let fill = format!("fill=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
            let markers = svg
                .lines()
                .filter(|l| {
                    l.starts_with("<polygon") && l.contains(&fill) && l.contains("opacity=\"1\"")
                })
                .count();
            assert_eq!(markers, 9 + 1, "markers of series {index}");
        }
        // One confidence band per series, translucent.
        let bands = svg
            .lines()
            .filter(|l| l.starts_with("<polygon") && l.contains("opacity=\"0.18\""))
            .count();
        assert_eq!(bands, 2);
        // The x axis labels every position.
        for position in 1..=9 {
            assert!(
                svg.contains(&format!(">\n{position}\n</text>")),
                "tick {position}"
            );
        }
    }

    #[test]
    fn png_has_signature_and_requested_size() {
        let bytes = plot_png("Fig. 7", &two_series(), 640, 400).expect("png");
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let reader = decoder.read_info().expect("decodes");
        let info = reader.info();
        assert_eq!((info.width, info.height), (640, 400));
    }

    #[test]
    fn png_draws_text() {
        // The title's band above the plot holds dark pixels only if text is drawn.
        let bytes = plot_png("Learning curve", &[], 800, 500).expect("png");
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().expect("decodes");
        let mut pixels = vec![0; reader.output_buffer_size().expect("size")];
        reader.next_frame(&mut pixels).expect("frame");
        let dark_in_title = pixels[..800 * 3 * 40]
            .chunks(3)
            .filter(|p| p.iter().all(|&c| c < 128))
            .count();
        assert!(
            dark_in_title > 50,
            "{dark_in_title} dark pixels in the title band"
        );
    }

    #[test]
    fn png_refuses_sizes_it_cannot_draw() {
        assert!(matches!(
            plot_png("t", &two_series(), 0, 400),
            Err(ReportError::Size { .. })
        ));
        assert!(matches!(
            plot_png("t", &two_series(), 100_000, 400),
            Err(ReportError::Size { .. })
        ));
        assert!(plot_png("t", &two_series(), MIN_PNG_SIZE.0, MIN_PNG_SIZE.1).is_ok());
    }

    #[test]
    fn output_is_deterministic() {
        let series = two_series();
        assert_eq!(plot_svg("t", &series), plot_svg("t", &series));
        assert_eq!(
            plot_png("t", &series, 400, 250).expect("png"),
            plot_png("t", &series, 400, 250).expect("png")
        );
        assert_eq!(markdown_table(&series), markdown_table(&series));
    }

    #[test]
    fn empty_and_degenerate_inputs_draw() {
        let svg = plot_svg("nothing yet", &[]);
        assert!(svg.contains("nothing yet") && svg.contains("object position"));
        let mut odd = curve(3, 2.0, 0.5);
        odd.points[1].mean = f64::NAN;
        let series = [Series {
            label: "one".into(),
            curve: odd,
        }];
        assert_eq!(polyline_points(&plot_svg("t", &series), colour(0)).len(), 2);
        assert!(plot_png("t", &series, 300, 200).is_ok());
        let table = markdown_table(&series);
        assert!(table.contains("| 2 | n/a [1.35, 1.65] |"), "{table}");
    }

    #[test]
    fn markdown_table_rows_and_columns() {
        let series = vec![
            Series {
                label: "A|B".into(),
                curve: curve(3, 3.0, 1.0),
            },
            Series {
                label: "short".into(),
                curve: curve(2, 2.0, 0.0),
            },
        ];
        let table = markdown_table(&series);
        let expected = "\
| position | A\\|B | short |
| ---: | :--- | :--- |
| 1 | 3.00 [2.70, 3.30] | 2.00 [1.80, 2.20] |
| 2 | 2.00 [1.80, 2.20] | 2.00 [1.80, 2.20] |
| 3 | 1.00 [0.90, 1.10] | |
";
        assert_eq!(table, expected);
    }

    #[test]
    fn ticks() {
        assert_eq!(x_ticks(9), (1..=9).map(f64::from).collect::<Vec<_>>());
        assert_eq!(x_ticks(1), vec![1.0]);
        let many = x_ticks(100);
        assert!(many.len() <= 16 && many[0] == 1.0 && *many.last().unwrap() == 100.0);
        assert_eq!(y_ticks(6.48), vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(y_label(&2.5), "2.5");
        assert_eq!(y_label(&3.0), "3");
    }
}
