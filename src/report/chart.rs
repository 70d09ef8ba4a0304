//! The chart itself: axes fitted to the data, one line with markers and a shaded 95% band per
//! series, and the legend.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    BAND_OPACITY, COLOURS, DESIGN_SIZE, FAMILY, MAX_MARKED_POSITIONS, ReportError, Series, XAxis,
    draw_error,
};
use crate::experiment::curve::{Curve, Point};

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
pub(super) fn positions(series: &[Series]) -> usize {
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
pub(super) fn x_ticks(n: usize) -> Vec<f64> {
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

/// The y axis: fitted to the means and interval ends drawn (a researcher reads the curves, not
/// an empty band from 0), with a margin of 8 % of the span, and never below 0.
pub(super) fn y_range(series: &[Series]) -> Range<f64> {
    let values = || {
        series
            .iter()
            .flat_map(|s| drawable(&s.curve))
            .flat_map(|p| [p.mean, p.ci95_low, p.ci95_high])
    };
    let low = values().fold(f64::INFINITY, f64::min);
    let high = values().fold(f64::NEG_INFINITY, f64::max);
    if !low.is_finite() || !high.is_finite() {
        return 0.0..1.0;
    }
    // A flat curve (the oracle at 1) still gets an axis of some height.
    let span = (high - low).max(0.1 * high.abs().max(1.0));
    let margin = 0.08 * span;
    (low - margin).max(0.0)..high + margin
}

/// The y-tick label: as few decimals as the tick needs.
pub(super) fn y_label(y: &f64) -> String {
    let rounded = format!("{y:.2}");
    rounded
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_string()
}

/// Draws the whole chart on `root`.
pub(super) fn draw_chart<DB: DrawingBackend>(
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
    let y = y_range(series);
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
                ticks: y_ticks(&y),
                range: y.clone(),
            },
        )
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc(axis.label.as_str())
        .y_desc("mean attempts")
        .axis_desc_style(layout.font(15.0).color(&BLACK))
        .label_style(layout.font(13.0).color(&BLACK))
        .x_label_formatter(&|x| format!("{:.0}", (x - 1.0) * axis.step as f64 + axis.first as f64))
        .y_label_formatter(&y_label)
        .bold_line_style(BLACK.mix(0.1).stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.mix(0.75).stroke_width(layout.px(1.2)))
        .set_all_tick_mark_size(layout.px(5.0))
        .draw()
        .map_err(draw_error)?;

    let stroke = layout.px(2.2);
    let radius = layout.offset(4.0);
    // Many overlapping bands would stack into mud: each gets lighter as their number grows.
    let band_opacity = BAND_OPACITY * (2.0 / series.len().max(2) as f64).sqrt();
    for (index, s) in series.iter().enumerate() {
        let dodge = |position: usize| dodged(position, index, series.len(), n);
        let band: Vec<(f64, f64)> = drawable(&s.curve)
            .map(|p| (dodge(p.position), p.ci95_high.clamp(y.start, y.end)))
            .chain(
                drawable(&s.curve)
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .map(|p| (dodge(p.position), p.ci95_low.clamp(y.start, y.end))),
            )
            .collect();
        if band.len() >= 4 {
            chart
                .draw_series(std::iter::once(Polygon::new(
                    band,
                    colour(index).mix(band_opacity).filled(),
                )))
                .map_err(draw_error)?;
        }
    }
    for (index, s) in series.iter().enumerate() {
        let dodge = |position: usize| dodged(position, index, series.len(), n);
        let style = colour(index).stroke_width(stroke);
        chart
            .draw_series(LineSeries::new(
                drawable(&s.curve).map(|p| (dodge(p.position), p.mean)),
                style,
            ))
            .map_err(draw_error)?;
        if n > MAX_MARKED_POSITIONS {
            continue;
        }
        chart
            .draw_series(drawable(&s.curve).map(|p| {
                EmptyElement::at((dodge(p.position), p.mean))
                    + Polygon::new(marker_shape(index, radius), colour(index).filled())
            }))
            .map_err(draw_error)?;
    }

    draw_legend(&legend, series, &layout, n <= MAX_MARKED_POSITIONS)
}

/// The y ticks: about six round steps within `range`.
pub(super) fn y_ticks(range: &Range<f64>) -> Vec<f64> {
    let rough = (range.end - range.start) / 6.0;
    if !(rough.is_finite() && rough > 0.0) {
        return vec![range.start];
    }
    let magnitude = 10f64.powf(rough.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * magnitude)
        .find(|&s| s >= rough)
        .unwrap_or(10.0 * magnitude);
    let first = (range.start / step - 1e-9).ceil() as i64;
    // Rounded so that 6 × 0.2 is the tick 1.2, not 1.2000000000000002.
    (first..)
        .map(|i| (i as f64 * step * 1e9).round() / 1e9)
        .take_while(|&y| y <= range.end + 1e-9)
        .collect()
}

/// Where series `index` of `count` draws position `position`: shifted sideways by a little (at
/// most a fifth of a position in all) so that curves lying on each other stay apart; with
/// more positions than can carry markers, not at all.
fn dodged(position: usize, index: usize, count: usize, positions: usize) -> f64 {
    if count < 2 || positions > MAX_MARKED_POSITIONS {
        return position as f64;
    }
    let step = 0.2 / (count - 1) as f64;
    position as f64 + (index as f64 - (count - 1) as f64 / 2.0) * step
}

/// The colour of the `index`-th series.
pub(super) fn colour(index: usize) -> RGBColor {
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
    for label in series.iter().map(|s| s.label.as_str()).chain([BAND_LABEL]) {
        let (width, _) = area.estimate_text_size(label, &font).map_err(draw_error)?;
        widest = widest.max(width);
    }
    let (area_width, _) = area.dim_in_pixel();
    let width = layout.px(LEGEND_GAP + 2.0 * LEGEND_PAD + SWATCH + SWATCH_GAP) + widest;
    Ok(width.min(area_width * 2 / 5))
}

/// The legend's last row, naming what the shaded bands are.
pub(super) const BAND_LABEL: &str = "shaded: 95% interval";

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
    // One row per series and one for the bands.
    let bottom = top + 2 * pad + row * (series.len() as i32 + 1) - layout.offset(4.0);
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
    let x = left + pad;
    let y = top + pad + row * series.len() as i32 + (row - layout.offset(4.0)) / 2;
    let half = layout.offset(6.0);
    area.draw(&Rectangle::new(
        [(x, y - half), (x + swatch, y + half)],
        BLACK.mix(BAND_OPACITY).filled(),
    ))
    .map_err(draw_error)?;
    area.draw(&Text::new(
        BAND_LABEL,
        (x + swatch + layout.offset(SWATCH_GAP), y),
        text,
    ))
    .map_err(draw_error)?;
    Ok(())
}
