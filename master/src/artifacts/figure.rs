//! The figures of an output folder, drawn with `plotters` (SVG backend: text is SVG `<text>`,
//! no font files needed): line plots, scatter fronts of several series ([`Figure`]), heat maps
//! with a colour bar ([`Heatmap`]) and grouped bars ([`Bars`]), on linear or log axes.
//!
//! The rules every figure keeps (checked on a real run by `master/tests/figures.rs`):
//! - a value that is missing (not finite, or not positive on a log axis) is left out and said
//!   in a note under the legend, never drawn as a number; a figure with no value to draw is
//!   not drawn at all (the functions return `None`);
//! - ticks at 1-2-5 multiples of powers of ten, on log and linear axes alike;
//! - each axis covers the finite data with a small margin, and has a unit in its label;
//! - title, legend and notes inside the canvas: the legend and the notes sit in a band under
//!   the plot that is as tall as they need, wrapped to the canvas's width.
//!
//! The SVG has three groups: `frame` (background, grid, axes, ticks, title), `data` (the drawn
//! values, all inside the plot area, which a `<rect class="plot-area">` gives) and `legend`.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{Error, Result};

/// Canvas width (px).
pub const WIDTH: u32 = 760;
/// Height of the title, plot and axes (px); the legend band comes under it.
const PLOT_HEIGHT: u32 = 430;
/// Font sizes (SVG px) of the title, the axis labels and ticks, the legend and notes.
const TITLE_PX: f64 = 16.0;
const LABEL_PX: f64 = 13.0;
const LEGEND_PX: f64 = 12.0;
/// A conservative width of one character of a sans-serif font, in font sizes (the figure
/// checks use the same estimate).
pub const CHAR_WIDTH: f64 = 0.6;
const LINE_HEIGHT: u32 = 18;

/// Plotters' text size for an SVG font size (its SVG backend divides by 1.24).
fn font(px: f64) -> (&'static str, f64) {
    ("sans-serif", px * 1.24)
}

fn text_width(text: &str, px: f64) -> f64 {
    CHAR_WIDTH * px * text.chars().count() as f64
}

/// An axis: its label with the unit, as "name (unit)", and its scale.
#[derive(Clone, Debug)]
pub struct Axis {
    /// Label, unit included.
    pub label: String,
    /// Logarithmic.
    pub log: bool,
}

impl Axis {
    /// A linear axis `name (unit)`.
    pub fn linear(name: &str, unit: &str) -> Self {
        Axis {
            label: format!("{name} ({unit})"),
            log: false,
        }
    }

    /// A logarithmic axis `name (unit, log scale)`.
    pub fn log(name: &str, unit: &str) -> Self {
        Axis {
            label: format!("{name} ({unit}, log scale)"),
            log: true,
        }
    }

    /// A value's position on the axis (log10 on a log axis), `None` for a value the axis
    /// cannot show.
    fn position(&self, v: f64) -> Option<f64> {
        let p = if self.log {
            (v > 0.0).then(|| v.log10())?
        } else {
            v
        };
        p.is_finite().then_some(p)
    }
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mark {
    /// A line through the points, broken where a value is missing.
    Line,
    /// A line with a dot at each point (for a few points, where a single point between two
    /// missing ones must still show).
    LineDots,
    /// Filled dots.
    Dots,
    /// Rings (hollow dots).
    Rings,
    /// Crosses.
    Crosses,
    /// A large ring around a point that is chosen (e.g. a compromise).
    Highlight,
}

/// One series.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// x values.
    pub x: Vec<f64>,
    /// y values.
    pub y: Vec<f64>,
    /// How it is drawn.
    pub mark: Mark,
    /// Colour (`super::style`).
    pub colour: RGBColor,
    /// What the values left out mean (e.g. "no Ku_crit at alpha 0.50"); without it a count of
    /// the values left out is noted.
    pub missing: Option<String>,
}

impl Series {
    /// A series of `mark` in `colour`.
    pub fn new(
        label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
        mark: Mark,
        colour: RGBColor,
    ) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            mark,
            colour,
            missing: None,
        }
    }

    /// The series with `note` saying what its missing values mean.
    pub fn missing(mut self, note: impl Into<String>) -> Self {
        self.missing = Some(note.into());
        self
    }

    /// The points `(x, y)` the axes can show, as axis positions, with their indices.
    fn positions(&self, xa: &Axis, ya: &Axis) -> Vec<Option<(f64, f64)>> {
        self.x
            .iter()
            .zip(&self.y)
            .map(|(&x, &y)| Some((xa.position(x)?, ya.position(y)?)))
            .collect()
    }
}

/// A line or scatter figure of several series.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// x axis.
    pub x: Axis,
    /// y axis.
    pub y: Axis,
    /// Series, drawn in order (the last on top).
    pub series: Vec<Series>,
    /// A y range to draw on (data units), so that several figures share one scale; it is
    /// widened to the figure's own data if that reaches beyond.
    pub y_range: Option<(f64, f64)>,
    /// Notes under the legend.
    pub notes: Vec<String>,
}

/// The smallest and largest of `values`, `None` when there is none.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((f64::min(lo, v), f64::max(hi, v))),
        })
}

impl Figure {
    /// A figure without series.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Figure {
            title: title.into(),
            x,
            y,
            series: Vec::new(),
            y_range: None,
            notes: Vec::new(),
        }
    }

    /// Adds a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The extent of the values that are drawn, as axis positions: (x, y).
    fn data_extent(&self) -> Option<((f64, f64), (f64, f64))> {
        let points: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.positions(&self.x, &self.y))
            .flatten()
            .collect();
        let x = extent(points.iter().map(|p| p.0))?;
        let y = extent(points.iter().map(|p| p.1))?;
        Some((x, y))
    }

    /// The y extent (data units) of the values the figures draw, for [`Figure::y_range`].
    pub fn shared_y_range(figures: &[&Figure]) -> Option<(f64, f64)> {
        let ys = figures.iter().flat_map(|f| {
            f.series
                .iter()
                .flat_map(|s| s.positions(&f.x, &f.y))
                .flatten()
                .map(|p| p.1)
        });
        let (lo, hi) = extent(ys)?;
        let back = |p: f64| if figures[0].y.log { 10f64.powf(p) } else { p };
        Some((back(lo), back(hi)))
    }

    /// The legend entries and the notes: one note per series with values left out.
    fn legend(&self) -> (Vec<Entry>, Vec<String>) {
        let mut notes = Vec::new();
        let mut entries = Vec::new();
        for s in &self.series {
            let n = s.x.len().min(s.y.len());
            let drawn = s.positions(&self.x, &self.y).iter().flatten().count();
            if drawn < n {
                notes.push(match &s.missing {
                    Some(m) => format!("{}: {m} (not drawn)", s.label),
                    None => format!(
                        "{}: {} of {n} values missing or not drawable (not drawn)",
                        s.label,
                        n - drawn
                    ),
                });
            }
            if drawn > 0 || n == 0 {
                entries.push(Entry {
                    label: s.label.clone(),
                    colour: s.colour,
                    mark: s.mark,
                });
            } else {
                entries.push(Entry {
                    label: format!("{} (none drawn)", s.label),
                    colour: s.colour,
                    mark: s.mark,
                });
            }
        }
        notes.extend(self.notes.iter().cloned());
        (entries, notes)
    }

    /// The SVG text; `None` when no value can be drawn.
    pub fn svg(&self) -> Result<Option<String>> {
        let Some(((x0, x1), (mut y0, mut y1))) = self.data_extent() else {
            return Ok(None);
        };
        if let Some((lo, hi)) = self.y_range
            && let (Some(lo), Some(hi)) = (self.y.position(lo), self.y.position(hi))
        {
            y0 = y0.min(lo);
            y1 = y1.max(hi);
        }
        let xt = Ticks::new(x0, x1, self.x.log);
        let yt = Ticks::new(y0, y1, self.y.log);
        let (entries, notes) = self.legend();
        let band = Band::new(&entries, &notes);
        let height = PLOT_HEIGHT + band.height();
        let frame = layer(height, |root| {
            root.fill(&WHITE).map_err(draw_error)?;
            title(root, &self.title)?;
            let mut chart = self.chart(root, &xt, &yt)?;
            mesh(&mut chart, &self.x, &xt, &self.y, &yt)?;
            Ok(None)
        })?;
        let data = layer(height, |root| {
            let mut chart = self.chart(root, &xt, &yt)?;
            for s in &self.series {
                draw_series(&mut chart, s, &s.positions(&self.x, &self.y))?;
            }
            Ok(Some(plot_area(&chart)))
        })?;
        let legend = layer(height, |root| {
            band.draw(root)?;
            Ok(None)
        })?;
        Ok(Some(assemble(height, frame, data, legend)))
    }

    fn chart<'a, 'b>(
        &self,
        root: &'a DrawingArea<SVGBackend<'b>, Shift>,
        xt: &Ticks,
        yt: &Ticks,
    ) -> Result<Chart<'a, 'b>> {
        build_chart(root, xt, yt, yt.area(), 28, 52)
    }
}

/// A linear coordinate over [lo, hi] with the ticks of [`Ticks`] as its key points.
struct Coord {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Coord {
    fn of(t: &Ticks) -> Self {
        Coord {
            lo: t.lo,
            hi: t.hi,
            ticks: t.values.clone(),
        }
    }
}

impl Ranged for Coord {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let u = (v - self.lo) / (self.hi - self.lo);
        (limit.0 as f64 + u * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Coord, Coord>>;

fn draw_error<E: std::fmt::Debug>(e: E) -> Error {
    Error::config("figure", format!("drawing failed: {e:?}"))
}

/// The chart on the upper part of `root` (plot area and axes, room above for the title):
/// `y_area` px left of it for the y ticks and label, `x_area` under it, `right` px right of it.
fn build_chart<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, Shift>,
    xt: &Ticks,
    yt: &Ticks,
    y_area: u32,
    right: i32,
    x_area: u32,
) -> Result<Chart<'a, 'b>> {
    let (x, y) = (Coord::of(xt), Coord::of(yt));
    // The title is the frame's alone (see `title`): the chart leaves room for it.
    ChartBuilder::on(root)
        .margin_top(40)
        .margin_left(12)
        .margin_right(right)
        .margin_bottom((root.dim_in_pixel().1 - PLOT_HEIGHT) as i32)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area as i32)
        .build_cartesian_2d(x, y)
        .map_err(draw_error)
}

/// The title, centred at the top of the canvas, smaller where it is long.
fn title(root: &DrawingArea<SVGBackend, Shift>, text: &str) -> Result<()> {
    let px = TITLE_PX.min((WIDTH as f64 - 24.0) / (CHAR_WIDTH * text.chars().count() as f64));
    let style = TextStyle::from(font(px)).pos(Pos::new(HPos::Center, VPos::Top));
    root.draw(&Text::new(text.to_string(), (WIDTH as i32 / 2, 10), style))
        .map_err(draw_error)
}

/// Grid, axes, tick labels and axis labels.
fn mesh(chart: &mut Chart, xa: &Axis, xt: &Ticks, ya: &Axis, yt: &Ticks) -> Result<()> {
    let fx = |v: &f64| xt.label(*v);
    let fy = |v: &f64| yt.label(*v);
    chart
        .configure_mesh()
        .x_desc(xa.label.as_str())
        .y_desc(ya.label.as_str())
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(font(LABEL_PX))
        .axis_desc_style(font(LABEL_PX))
        .bold_line_style(RGBColor(0xe0, 0xe0, 0xe0))
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(draw_error)
}

/// The plot area's rectangle (x0, y0, x1, y1) in px.
fn plot_area(chart: &Chart) -> (i32, i32, i32, i32) {
    let (x, y) = chart.plotting_area().get_pixel_range();
    (x.start, y.start, x.end, y.end)
}

/// Draws series `s` at `points` (axis positions, `None` where missing).
fn draw_series(chart: &mut Chart, s: &Series, points: &[Option<(f64, f64)>]) -> Result<()> {
    let c = s.colour;
    let finite = || points.iter().flatten().copied();
    match s.mark {
        Mark::Line | Mark::LineDots => {
            for run in points.split(Option::is_none) {
                let run: Vec<(f64, f64)> = run.iter().flatten().copied().collect();
                if run.len() > 1 {
                    chart
                        .draw_series(LineSeries::new(thin(&run), c.stroke_width(2)))
                        .map_err(draw_error)?;
                }
            }
            if s.mark == Mark::LineDots {
                chart
                    .draw_series(finite().map(|p| Circle::new(p, 3, c.filled())))
                    .map_err(draw_error)?;
            }
        }
        Mark::Dots => {
            chart
                .draw_series(finite().map(|p| Circle::new(p, 3, c.filled())))
                .map_err(draw_error)?;
        }
        Mark::Rings => {
            chart
                .draw_series(finite().map(|p| Circle::new(p, 4, c.stroke_width(1))))
                .map_err(draw_error)?;
        }
        Mark::Crosses => {
            chart
                .draw_series(finite().map(|p| Cross::new(p, 4, c.stroke_width(2))))
                .map_err(draw_error)?;
        }
        Mark::Highlight => {
            chart
                .draw_series(finite().map(|p| Circle::new(p, 8, c.stroke_width(2))))
                .map_err(draw_error)?;
        }
    }
    Ok(())
}

/// At most about 2000 points of a long line (every k-th, the last kept), so that a response
/// of several thousand samples stays a small file; the plot is 640 px wide.
fn thin(run: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let k = run.len().div_ceil(2000).max(1);
    let mut out: Vec<(f64, f64)> = run.iter().step_by(k).copied().collect();
    if let Some(&last) = run.last()
        && out.last() != Some(&last)
    {
        out.push(last);
    }
    out
}

/// Ticks of an axis: its range and tick positions (log10 on a log axis) and their labels.
#[derive(Clone, Debug)]
pub struct Ticks {
    /// Lower end of the axis (axis position).
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Tick positions.
    pub values: Vec<f64>,
    /// Their labels.
    pub labels: Vec<String>,
}

/// Ticks at multiples of the 1-2-5 step that gives at most `max` of them in [lo, hi]:
/// (multiplier, power of ten, integer multiples).
fn linear_steps(lo: f64, hi: f64, max: i64) -> (i64, i32, Vec<i64>) {
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let mut e = span.log10().floor() as i32 - 2;
    loop {
        for m in [1i64, 2, 5] {
            let step = m as f64 * 10f64.powi(e);
            let first = (lo / step).ceil() as i64;
            let last = (hi / step).floor() as i64;
            if last - first < max {
                return (m, e, (first..=last).map(|i| i * m).collect());
            }
        }
        e += 1;
    }
}

/// `n` times 10^e as a correctly rounded f64.
fn decimal(n: i64, e: i32) -> f64 {
    if e >= 0 {
        n as f64 * 10f64.powi(e)
    } else {
        n as f64 / 10f64.powi(-e)
    }
}

/// A label for `n` times 10^e: plain decimals for the usual magnitudes, `2e-5` beyond.
fn decimal_label(n: i64, e: i32, decimals: i32) -> String {
    let v = decimal(n, e);
    if n == 0 {
        return "0".into();
    }
    if v.abs() >= 1e5 || v.abs() < 1e-3 {
        return format!("{v:e}");
    }
    format!("{v:.*}", decimals.max(0) as usize)
}

impl Ticks {
    /// The ticks of an axis over the data extent [lo, hi] (axis positions), with a margin.
    pub fn new(lo: f64, hi: f64, log: bool) -> Self {
        let (lo, hi) = padded(lo, hi, log);
        if log {
            Self::log(lo, hi)
        } else {
            let (_, e, multiples) = linear_steps(lo, hi, 7);
            let values = multiples.iter().map(|&n| decimal(n, e)).collect();
            let labels = multiples.iter().map(|&n| decimal_label(n, e, -e)).collect();
            Ticks {
                lo,
                hi,
                values,
                labels,
            }
        }
    }

    /// Log ticks over [lo, hi] (log10): powers of ten (every 2nd, 5th, 10th, ... on a long
    /// axis), or 1, 2, 5 times powers of ten on a short one, or on a very short one the linear
    /// 1-2-5 ticks of its values.
    fn log(lo: f64, hi: f64) -> Self {
        let decades: Vec<i32> = (lo.ceil() as i32..=hi.floor() as i32).collect();
        if decades.len() >= 3 {
            let every = [1usize, 2, 5, 10, 20, 50, 100]
                .into_iter()
                .find(|k| decades.len().div_ceil(*k) <= 8)
                .unwrap_or(100);
            let kept: Vec<i32> = decades
                .into_iter()
                .filter(|d| d.rem_euclid(every as i32) == 0)
                .collect();
            return Ticks {
                lo,
                hi,
                values: kept.iter().map(|&d| d as f64).collect(),
                labels: kept.iter().map(|&d| decimal_label(1, d, -d)).collect(),
            };
        }
        let mut one_two_five = Vec::new();
        for d in (lo.floor() as i32)..=(hi.ceil() as i32) {
            for m in [1i64, 2, 5] {
                let p = (m as f64).log10() + d as f64;
                if p >= lo && p <= hi {
                    one_two_five.push((p, decimal_label(m, d, -d)));
                }
            }
        }
        if one_two_five.len() >= 3 {
            return Ticks {
                lo,
                hi,
                values: one_two_five.iter().map(|t| t.0).collect(),
                labels: one_two_five.into_iter().map(|t| t.1).collect(),
            };
        }
        let (_, e, multiples) = linear_steps(10f64.powf(lo), 10f64.powf(hi), 6);
        let multiples: Vec<i64> = multiples.into_iter().filter(|&n| n > 0).collect();
        Ticks {
            lo,
            hi,
            values: multiples.iter().map(|&n| decimal(n, e).log10()).collect(),
            labels: multiples.iter().map(|&n| decimal_label(n, e, -e)).collect(),
        }
    }

    /// The width (px) of the area left of a y axis with these ticks: the longest label, a gap,
    /// and the axis label beside it.
    fn area(&self) -> u32 {
        let longest = self
            .labels
            .iter()
            .map(|l| l.chars().count())
            .max()
            .unwrap_or(1);
        (text_width(&"0".repeat(longest), LABEL_PX) + 14.0 + 2.0 * LABEL_PX).ceil() as u32
    }

    /// The label of the tick at position `v`.
    fn label(&self, v: f64) -> String {
        self.values
            .iter()
            .zip(&self.labels)
            .min_by(|a, b| (a.0 - v).abs().total_cmp(&(b.0 - v).abs()))
            .map(|(_, l)| l.clone())
            .unwrap_or_default()
    }
}

/// [lo, hi] (axis positions) with a margin of 4 % of the span on each side; a single value
/// gets a span of its own (5 % of it, 0.3 decade on a log axis, 1 at zero).
fn padded(lo: f64, hi: f64, log: bool) -> (f64, f64) {
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let half = if log {
            0.15
        } else if lo == 0.0 {
            0.5
        } else {
            0.05 * lo.abs()
        };
        (lo - half, hi + half)
    } else {
        (lo - 0.04 * span, hi + 0.04 * span)
    }
}

/// A legend entry.
struct Entry {
    label: String,
    colour: RGBColor,
    mark: Mark,
}

/// The legend band under the plot: entries in rows, then notes, wrapped to the canvas.
struct Band {
    rows: Vec<Vec<(i32, Entry)>>,
    notes: Vec<String>,
}

const BAND_LEFT: i32 = 16;
const GLYPH: i32 = 26;

impl Band {
    fn new(entries: &[Entry], notes: &[String]) -> Self {
        let right = WIDTH as i32 - 16;
        let mut rows: Vec<Vec<(i32, Entry)>> = vec![Vec::new()];
        let mut x = BAND_LEFT;
        for e in entries {
            let w = GLYPH + text_width(&e.label, LEGEND_PX).ceil() as i32 + 18;
            if x + w > right && x > BAND_LEFT {
                rows.push(Vec::new());
                x = BAND_LEFT;
            }
            rows.last_mut().expect("a row").push((
                x,
                Entry {
                    label: e.label.clone(),
                    colour: e.colour,
                    mark: e.mark,
                },
            ));
            x += w;
        }
        rows.retain(|r| !r.is_empty());
        let chars = ((right - BAND_LEFT) as f64 / (CHAR_WIDTH * LEGEND_PX)).floor() as usize;
        let notes = notes.iter().flat_map(|n| wrap(n, chars)).collect();
        Band { rows, notes }
    }

    fn height(&self) -> u32 {
        (self.rows.len() + self.notes.len()) as u32 * LINE_HEIGHT + 12
    }

    fn draw(&self, root: &DrawingArea<SVGBackend, Shift>) -> Result<()> {
        let mut y = PLOT_HEIGHT as i32 + 6;
        let style = TextStyle::from(font(LEGEND_PX)).pos(Pos::new(HPos::Left, VPos::Center));
        for row in &self.rows {
            let cy = y + LINE_HEIGHT as i32 / 2;
            for (x, e) in row {
                let gx = x + GLYPH / 2 - 2;
                let c = e.colour;
                match e.mark {
                    Mark::Line => root.draw(&PathElement::new(
                        vec![(x + 2, cy), (x + GLYPH - 6, cy)],
                        c.stroke_width(2),
                    )),
                    Mark::LineDots => root
                        .draw(&PathElement::new(
                            vec![(x + 2, cy), (x + GLYPH - 6, cy)],
                            c.stroke_width(2),
                        ))
                        .and_then(|_| root.draw(&Circle::new((gx, cy), 3, c.filled()))),
                    Mark::Dots => root.draw(&Circle::new((gx, cy), 3, c.filled())),
                    Mark::Rings => root.draw(&Circle::new((gx, cy), 4, c.stroke_width(1))),
                    Mark::Crosses => root.draw(&Cross::new((gx, cy), 4, c.stroke_width(2))),
                    Mark::Highlight => root.draw(&Circle::new((gx, cy), 7, c.stroke_width(2))),
                }
                .map_err(draw_error)?;
                root.draw(&Text::new(e.label.clone(), (x + GLYPH, cy), style.clone()))
                    .map_err(draw_error)?;
            }
            y += LINE_HEIGHT as i32;
        }
        for note in &self.notes {
            let cy = y + LINE_HEIGHT as i32 / 2;
            root.draw(&Text::new(note.clone(), (BAND_LEFT, cy), style.clone()))
                .map_err(draw_error)?;
            y += LINE_HEIGHT as i32;
        }
        Ok(())
    }
}

/// `text` in lines of at most `chars` characters, broken at spaces.
fn wrap(text: &str, chars: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let line = lines.last_mut().expect("a line");
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > chars {
            lines.push(word.to_string());
        } else {
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
    }
    lines
}

/// One layer of a figure: what `draw` puts on a canvas of `height`, without the `<svg>`
/// element around it, and the plot area `draw` returns.
fn layer(
    height: u32,
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<Option<Area>>,
) -> Result<Layer> {
    let mut buf = String::new();
    let area = {
        let root = SVGBackend::with_string(&mut buf, (WIDTH, height)).into_drawing_area();
        let area = draw(&root)?;
        root.present().map_err(draw_error)?;
        area
    };
    let body = buf
        .split_once('\n')
        .map_or("", |(_, rest)| rest)
        .trim_end()
        .trim_end_matches("</svg>")
        .to_string();
    Ok((body, area))
}

/// A plot area (x0, y0, x1, y1) in px.
type Area = (i32, i32, i32, i32);
/// A layer's SVG body and the plot area it drew into.
type Layer = (String, Option<Area>);

/// The figure's SVG from its three layers.
fn assemble(height: u32, frame: Layer, data: Layer, legend: Layer) -> String {
    let (x0, y0, x1, y1) = data.1.or(frame.1).unwrap_or((0, 0, 0, 0));
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{height}\" \
         viewBox=\"0 0 {WIDTH} {height}\" font-family=\"sans-serif\">\n\
         <g class=\"frame\">\n{}</g>\n\
         <rect class=\"plot-area\" x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"none\"/>\n\
         <g class=\"data\">\n{}</g>\n\
         <g class=\"legend\">\n{}</g>\n</svg>\n",
        frame.0,
        x1 - x0,
        y1 - y0,
        data.0,
        legend.0
    )
}

/// A heat map of `z[i][j]` over `xs[j]` (columns) and `ys[i]` (rows), with a colour bar.
#[derive(Clone, Debug)]
pub struct Heatmap {
    /// Title.
    pub title: String,
    /// x axis (linear).
    pub x: Axis,
    /// y axis (linear).
    pub y: Axis,
    /// Label of the colour bar, unit included.
    pub z_label: String,
    /// Column centres (equally spaced).
    pub xs: Vec<f64>,
    /// Row centres (equally spaced).
    pub ys: Vec<f64>,
    /// Values, one row per `ys`.
    pub z: Vec<Vec<f64>>,
}

/// Blue - white - red, for `u` in [0, 1].
fn diverging(u: f64) -> RGBColor {
    let u = u.clamp(0.0, 1.0);
    let (r, g, b) = if u < 0.5 {
        let a = u / 0.5;
        (40.0 + 215.0 * a, 80.0 + 175.0 * a, 200.0 + 55.0 * a)
    } else {
        let a = (u - 0.5) / 0.5;
        (255.0, 255.0 - 175.0 * a, 255.0 - 215.0 * a)
    };
    RGBColor(r as u8, g as u8, b as u8)
}

/// The edges of cells centred on equally spaced `c`.
fn edges(c: &[f64]) -> Option<(f64, f64, f64)> {
    let first = *c.first()?;
    let last = *c.last()?;
    let d = if c.len() > 1 {
        (last - first) / (c.len() - 1) as f64
    } else {
        1.0
    };
    (first.is_finite() && last.is_finite() && d > 0.0).then_some((
        first - d / 2.0,
        last + d / 2.0,
        d,
    ))
}

impl Heatmap {
    /// The SVG text; `None` when no value is finite.
    pub fn svg(&self) -> Result<Option<String>> {
        let (Some((x0, x1, dx)), Some((y0, y1, dy))) = (edges(&self.xs), edges(&self.ys)) else {
            return Ok(None);
        };
        let Some((z0, z1)) = extent(self.z.iter().flatten().copied()) else {
            return Ok(None);
        };
        let zt = Ticks::new(z0, z1, false);
        let scale = |v: f64| {
            if zt.hi > zt.lo {
                (v - zt.lo) / (zt.hi - zt.lo)
            } else {
                0.5
            }
        };
        let xt = Ticks::fixed(x0, x1);
        let yt = Ticks::fixed(y0, y1);
        let missing = self.z.iter().flatten().filter(|v| !v.is_finite()).count();
        let notes = if missing > 0 {
            vec![format!(
                "{missing} cells without a finite value (left white)"
            )]
        } else {
            Vec::new()
        };
        let band = Band::new(&[], &notes);
        let height = PLOT_HEIGHT + band.height();
        let right = BAR_COLUMN as i32 + 12;
        let frame = layer(height, |root| {
            root.fill(&WHITE).map_err(draw_error)?;
            title(root, &self.title)?;
            let mut c = build_chart(root, &xt, &yt, yt.area(), right, 52)?;
            mesh(&mut c, &self.x, &xt, &self.y, &yt)?;
            colour_bar(root, plot_area(&c), &zt, &self.z_label, &|v| {
                diverging(scale(v))
            })?;
            Ok(None)
        })?;
        let data = layer(height, |root| {
            let mut c = build_chart(root, &xt, &yt, yt.area(), right, 52)?;
            let cells = self.z.iter().enumerate().flat_map(|(i, row)| {
                row.iter()
                    .enumerate()
                    .filter(|(_, v)| v.is_finite())
                    .map(move |(j, &v)| {
                        let (cx, cy) = (self.xs[j], self.ys[i]);
                        Rectangle::new(
                            [
                                (cx - dx / 2.0, cy - dy / 2.0),
                                (cx + dx / 2.0, cy + dy / 2.0),
                            ],
                            diverging(scale(v)).filled(),
                        )
                    })
            });
            c.draw_series(cells).map_err(draw_error)?;
            Ok(Some(plot_area(&c)))
        })?;
        let legend = layer(height, |root| {
            band.draw(root)?;
            Ok(None)
        })?;
        Ok(Some(assemble(height, frame, data, legend)))
    }
}

impl Ticks {
    /// 1-2-5 ticks over exactly [lo, hi] (no margin: the cells of a heat map fill its axes).
    fn fixed(lo: f64, hi: f64) -> Self {
        let (_, e, multiples) = linear_steps(lo, hi, 7);
        Ticks {
            lo,
            hi,
            values: multiples.iter().map(|&n| decimal(n, e)).collect(),
            labels: multiples.iter().map(|&n| decimal_label(n, e, -e)).collect(),
        }
    }
}

/// The width of the colour bar's column at the right of a heat map.
const BAR_COLUMN: u32 = 120;

/// A vertical colour bar right of the plot area `plot` (px), over the ticks `zt`, with its
/// label above it.
fn colour_bar(
    root: &DrawingArea<SVGBackend, Shift>,
    plot: (i32, i32, i32, i32),
    zt: &Ticks,
    label: &str,
    colour: &dyn Fn(f64) -> RGBColor,
) -> Result<()> {
    let (_, top, right, bottom) = plot;
    let (x0, x1) = (right + 24, right + 44);
    let py = |v: f64| bottom as f64 - (v - zt.lo) / (zt.hi - zt.lo) * (bottom - top) as f64;
    let n = 60;
    for k in 0..n {
        let a = zt.lo + (zt.hi - zt.lo) * k as f64 / n as f64;
        let b = zt.lo + (zt.hi - zt.lo) * (k + 1) as f64 / n as f64;
        root.draw(&Rectangle::new(
            [(x0, py(b).floor() as i32), (x1, py(a).ceil() as i32)],
            colour(0.5 * (a + b)).filled(),
        ))
        .map_err(draw_error)?;
    }
    root.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))
    .map_err(draw_error)?;
    let style = TextStyle::from(font(LABEL_PX)).pos(Pos::new(HPos::Left, VPos::Center));
    for (v, l) in zt.values.iter().zip(&zt.labels) {
        let y = py(*v).round() as i32;
        root.draw(&PathElement::new(
            vec![(x1, y), (x1 + 4, y)],
            BLACK.stroke_width(1),
        ))
        .map_err(draw_error)?;
        root.draw(&Text::new(l.clone(), (x1 + 7, y), style.clone()))
            .map_err(draw_error)?;
    }
    let end = TextStyle::from(font(LABEL_PX)).pos(Pos::new(HPos::Right, VPos::Bottom));
    root.draw(&Text::new(
        label.to_string(),
        (WIDTH as i32 - 8, top - 6),
        end,
    ))
    .map_err(draw_error)?;
    Ok(())
}

/// Grouped bars on a log y axis, drawn from `baseline` (e.g. a ratio of 1): one group per
/// category, one bar per series. A value that is not finite and positive is no bar and is
/// said in a note (e.g. a failed run).
#[derive(Clone, Debug)]
pub struct Bars {
    /// Title.
    pub title: String,
    /// Label of the x axis (the categories).
    pub x_label: String,
    /// y axis (log).
    pub y: Axis,
    /// Categories.
    pub categories: Vec<String>,
    /// Series: label, colour, one value per category.
    pub groups: Vec<(String, RGBColor, Vec<f64>)>,
    /// The value bars start from.
    pub baseline: f64,
    /// What a value left out means (e.g. "run failed").
    pub missing: String,
}

impl Bars {
    /// The SVG text; `None` when no value is finite and positive.
    pub fn svg(&self) -> Result<Option<String>> {
        let ok = |v: f64| self.y.position(v);
        let values = self
            .groups
            .iter()
            .flat_map(|g| g.2.iter().copied())
            .chain(std::iter::once(self.baseline))
            .filter_map(ok);
        if !self
            .groups
            .iter()
            .flat_map(|g| &g.2)
            .any(|&v| ok(v).is_some())
        {
            return Ok(None);
        }
        let Some((y0, y1)) = extent(values) else {
            return Ok(None);
        };
        let n = self.categories.len().max(1) as f64;
        let xt = Ticks {
            lo: 0.0,
            hi: n,
            values: Vec::new(),
            labels: Vec::new(),
        };
        let yt = Ticks::new(y0, y1, self.y.log);
        let mut notes = Vec::new();
        for (label, _, v) in &self.groups {
            let left: Vec<&str> = self
                .categories
                .iter()
                .zip(v.iter().copied().chain(std::iter::repeat(f64::NAN)))
                .filter(|(_, v)| ok(*v).is_none())
                .map(|(c, _)| c.as_str())
                .collect();
            if !left.is_empty() {
                notes.push(format!(
                    "no bar for {label} in {} ({})",
                    left.join(", "),
                    self.missing
                ));
            }
        }
        let entries: Vec<Entry> = self
            .groups
            .iter()
            .map(|(l, c, _)| Entry {
                label: l.clone(),
                colour: *c,
                mark: Mark::Dots,
            })
            .collect();
        let band = Band::new(&entries, &notes);
        let height = PLOT_HEIGHT + band.height();
        let x_axis = Axis {
            label: self.x_label.clone(),
            log: false,
        };
        let base = ok(self.baseline).unwrap_or(yt.lo);
        let frame = layer(height, |root| {
            root.fill(&WHITE).map_err(draw_error)?;
            title(root, &self.title)?;
            let mut chart = build_chart(root, &xt, &yt, yt.area(), 28, 84)?;
            mesh(&mut chart, &x_axis, &xt, &self.y, &yt)?;
            chart
                .draw_series(LineSeries::new(
                    [(0.0, base), (n, base)],
                    BLACK.stroke_width(1),
                ))
                .map_err(draw_error)?;
            // The category names under their groups, on two lines where one is too wide.
            let width = 640.0 / n;
            let style = TextStyle::from(font(LEGEND_PX)).pos(Pos::new(HPos::Center, VPos::Top));
            for (c, name) in self.categories.iter().enumerate() {
                let (px, py) = chart.backend_coord(&(c as f64 + 0.5, yt.lo));
                let chars = (width / (CHAR_WIDTH * LEGEND_PX)).floor().max(4.0) as usize;
                for (k, line) in wrap(name, chars).iter().enumerate() {
                    root.draw(&Text::new(
                        line.clone(),
                        (px, py + 6 + 15 * k as i32),
                        style.clone(),
                    ))
                    .map_err(draw_error)?;
                }
            }
            Ok(None)
        })?;
        let data = layer(height, |root| {
            let mut chart = build_chart(root, &xt, &yt, yt.area(), 28, 84)?;
            let g = self.groups.len().max(1) as f64;
            let w = 0.8 / g;
            for (k, (_, colour, v)) in self.groups.iter().enumerate() {
                // Each drawn bar's left edge, right edge and value.
                let drawn: Vec<(f64, f64, f64)> = v
                    .iter()
                    .enumerate()
                    .filter_map(|(c, &v)| {
                        let x = c as f64 + 0.1 + k as f64 * w;
                        Some((x + 0.05 * w, x + 0.95 * w, ok(v)?))
                    })
                    .collect();
                let bars = drawn
                    .iter()
                    .map(|&(l, r, top)| Rectangle::new([(l, base), (r, top)], colour.filled()));
                chart.draw_series(bars).map_err(draw_error)?;
                // A line at each bar's value, so that a value at the baseline (a ratio of
                // exactly 1) is seen, not a bar of no height.
                let tops = drawn.iter().map(|&(l, r, top)| {
                    PathElement::new(vec![(l, top), (r, top)], colour.stroke_width(3))
                });
                chart.draw_series(tops).map_err(draw_error)?;
            }
            Ok(Some(plot_area(&chart)))
        })?;
        let legend = layer(height, |root| {
            band.draw(root)?;
            Ok(None)
        })?;
        Ok(Some(assemble(height, frame, data, legend)))
    }
}

/// Writes `svg` to `path` and says so; with no figure (`None`: no data) removes a figure an
/// earlier run left there, and says it was not drawn.
pub fn write(path: &std::path::Path, svg: Option<String>) -> Result<bool> {
    match svg {
        Some(svg) => {
            crate::output::write_atomic(path, svg.as_bytes())?;
            Ok(true)
        }
        None => {
            let _ = std::fs::remove_file(path);
            Ok(false)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn is_125(v: f64) -> bool {
        let e = v.abs().log10().floor();
        let m = v.abs() / 10f64.powf(e);
        [1.0, 2.0, 5.0, 10.0].iter().any(|x| (m - x).abs() < 1e-9)
    }

    #[test]
    fn linear_ticks_are_multiples_of_a_1_2_5_step() {
        for (lo, hi) in [
            (0.0, 1.0),
            (-0.0031, 0.0027),
            (270.0, 5000.0),
            (11.6, 11.9),
            (-3.0, 3.0),
        ] {
            let t = Ticks::new(lo, hi, false);
            assert!(t.values.len() >= 3, "{lo} {hi}: {:?}", t.labels);
            let step = t.values[1] - t.values[0];
            assert!(is_125(step), "{step}");
            for v in &t.values {
                assert!((v / step - (v / step).round()).abs() < 1e-6);
                assert!(*v >= t.lo && *v <= t.hi);
            }
            assert!(t.lo < lo && t.hi > hi && t.hi - t.lo < 1.2 * (hi - lo));
        }
    }

    #[test]
    fn log_ticks_are_1_2_5_values() {
        for (lo, hi) in [(270.0f64, 5000.0f64), (0.5, 40.0), (1e-4, 10.0), (2.1, 4.5)] {
            let t = Ticks::new(lo.log10(), hi.log10(), true);
            assert!(t.values.len() >= 2, "{lo} {hi}: {:?}", t.labels);
            for l in &t.labels {
                let v: f64 = l.parse().unwrap();
                assert!(v >= lo * 0.8 && v <= hi * 1.25, "{l} outside {lo} {hi}");
            }
            if hi / lo > 3.0 {
                for l in &t.labels {
                    assert!(is_125(l.parse().unwrap()), "{l}");
                }
            }
        }
    }

    #[test]
    fn a_figure_without_values_is_not_drawn() {
        let f = Figure::new("t", Axis::linear("x", "s"), Axis::log("y", "N")).with(Series::new(
            "a",
            vec![1.0, 2.0],
            vec![f64::NAN, -1.0],
            Mark::Line,
            RED,
        ));
        assert!(f.svg().unwrap().is_none());
    }

    #[test]
    fn a_missing_value_is_said_not_drawn() {
        let f = Figure::new("t", Axis::linear("x", "s"), Axis::log("y", "N")).with(
            Series::new(
                "a",
                vec![1.0, 2.0, 3.0],
                vec![300.0, f64::NAN, 5000.0],
                Mark::LineDots,
                RED,
            )
            .missing("none at x = 2"),
        );
        let svg = f.svg().unwrap().unwrap();
        assert!(svg.contains("a: none at x = 2 (not drawn)"));
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
    }
}
