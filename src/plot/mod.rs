//! Charts as PNG files, drawn by our own small rasteriser (no system fonts or
//! libraries): a [`Chart`] has a title, two axes (linear or logarithmic, automatic
//! or fixed ranges) with tick numbers and labels, a legend, and any number of
//! [`Series`]: lines, scatter markers, error bars, shaded bands, filled rectangles,
//! histogram bars and text. [`tile`] puts several charts into one picture.
//!
//! ```no_run
//! use mesoshock::plot::{Chart, Series};
//! let chart = Chart::new(640, 480)
//!     .title("Hugoniot")
//!     .x_label("u_p (m/s)")
//!     .y_label("P (Pa)")
//!     .y_log()
//!     .add(Series::line(&[100.0, 500.0, 1000.0], &[1e8, 1e9, 3e9]).label("dunite"))
//!     .add(Series::rect(0.0, 300.0, 1e8, 1e10).label("elastic").alpha(0.2));
//! chart.save_png(std::path::Path::new("h.png")).unwrap();
//! ```
//!
//! Text uses an 8 × 8 pixel bitmap font, so labels stay legible at any chart size
//! but do not scale with it. Values that are not finite, or not positive on a log
//! axis, are skipped.

pub mod meteorites;
mod raster;
pub mod ticks;

pub use crate::output::png::Image;
pub use raster::Rgb;
use raster::{Clip, GLYPH};
use std::path::Path;

/// Distinct colours for series that do not set one (a colour-blind-safe set).
pub const PALETTE: [Rgb; 8] = [[0, 114, 178], [213, 94, 0], [0, 158, 115], [204, 121, 167], [230, 159, 0], [86, 180, 233], [120, 120, 120], [240, 228, 66]];

const BACKGROUND: Rgb = [255, 255, 255];
const INK: Rgb = [0, 0, 0];
const GRID: Rgb = [230, 230, 230];
const TICK_LEN: f64 = 5.0;

/// How an axis maps data to position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    Linear,
    Log,
}

/// One axis: its label, scale and, when fixed, its range.
#[derive(Clone, Debug)]
struct Axis {
    label: String,
    scale: Scale,
    range: Option<(f64, f64)>,
}

impl Default for Axis {
    fn default() -> Self {
        Self { label: String::new(), scale: Scale::Linear, range: None }
    }
}

/// What a series draws.
#[derive(Clone, Debug)]
enum Kind {
    Line {
        xs: Vec<f64>,
        ys: Vec<f64>,
    },
    Scatter {
        xs: Vec<f64>,
        ys: Vec<f64>,
    },
    /// Vertical bars from `lo` to `hi` at each `x`.
    ErrorBars {
        xs: Vec<f64>,
        lo: Vec<f64>,
        hi: Vec<f64>,
    },
    Band {
        xs: Vec<f64>,
        lo: Vec<f64>,
        hi: Vec<f64>,
    },
    Rect {
        x: (f64, f64),
        y: (f64, f64),
    },
    /// Bars over bins `edges[k]..edges[k+1]` of height `heights[k]`.
    Bars {
        edges: Vec<f64>,
        heights: Vec<f64>,
    },
    Text {
        x: f64,
        y: f64,
        text: String,
    },
}

/// Something drawn in a chart, made by one of the constructors and styled with the
/// builder methods.
#[derive(Clone, Debug)]
pub struct Series {
    kind: Kind,
    label: Option<String>,
    colour: Option<Rgb>,
    alpha: f64,
    width: usize,
    radius: f64,
}

impl Series {
    fn of(kind: Kind, alpha: f64) -> Self {
        Self { kind, label: None, colour: None, alpha, width: 2, radius: 3.5 }
    }
    /// A polyline through (xs, ys); a non-finite point breaks it.
    pub fn line(xs: &[f64], ys: &[f64]) -> Self {
        Self::of(Kind::Line { xs: xs.to_vec(), ys: ys.to_vec() }, 1.0)
    }
    /// Filled circular markers at (xs, ys).
    pub fn scatter(xs: &[f64], ys: &[f64]) -> Self {
        Self::of(Kind::Scatter { xs: xs.to_vec(), ys: ys.to_vec() }, 1.0)
    }
    /// Error bars at `xs` spanning `ys ± err` (symmetric).
    pub fn error_bars(xs: &[f64], ys: &[f64], err: &[f64]) -> Self {
        let lo = ys.iter().zip(err).map(|(y, e)| y - e).collect();
        let hi = ys.iter().zip(err).map(|(y, e)| y + e).collect();
        Self::of(Kind::ErrorBars { xs: xs.to_vec(), lo, hi }, 1.0)
    }
    /// Error bars at `xs` from `lo` to `hi` (absolute values, e.g. asymmetric).
    pub fn error_range(xs: &[f64], lo: &[f64], hi: &[f64]) -> Self {
        Self::of(Kind::ErrorBars { xs: xs.to_vec(), lo: lo.to_vec(), hi: hi.to_vec() }, 1.0)
    }
    /// A shaded band between `lo` and `hi` over `xs` (sorted), 30 % opaque.
    pub fn band(xs: &[f64], lo: &[f64], hi: &[f64]) -> Self {
        Self::of(Kind::Band { xs: xs.to_vec(), lo: lo.to_vec(), hi: hi.to_vec() }, 0.3)
    }
    /// A filled rectangle [x0, x1] × [y0, y1] in data coordinates, 25 % opaque; an
    /// infinite bound reaches the edge of the plot and does not widen the axis.
    pub fn rect(x0: f64, x1: f64, y0: f64, y1: f64) -> Self {
        Self::of(Kind::Rect { x: (x0, x1), y: (y0, y1) }, 0.25)
    }
    /// Histogram bars: bin k spans `edges[k]..edges[k+1]` with height `heights[k]`
    /// (so `edges.len() == heights.len() + 1`), 80 % opaque.
    pub fn histogram(edges: &[f64], heights: &[f64]) -> Self {
        Self::of(Kind::Bars { edges: edges.to_vec(), heights: heights.to_vec() }, 0.8)
    }
    /// Text with its left end, vertically centred, at the data point (x, y).
    pub fn text(x: f64, y: f64, text: &str) -> Self {
        Self::of(Kind::Text { x, y, text: text.into() }, 1.0)
    }
    /// The legend entry (series without a label have none).
    pub fn label(mut self, label: &str) -> Self {
        self.label = Some(label.into());
        self
    }
    pub fn colour(mut self, c: Rgb) -> Self {
        self.colour = Some(c);
        self
    }
    /// Opacity of fills, 0–1.
    pub fn alpha(mut self, a: f64) -> Self {
        self.alpha = a.clamp(0.0, 1.0);
        self
    }
    /// Line width in pixels.
    pub fn width(mut self, px: usize) -> Self {
        self.width = px.max(1);
        self
    }
    /// Marker radius in pixels.
    pub fn radius(mut self, px: f64) -> Self {
        self.radius = px.max(0.5);
        self
    }

    /// All (x, y) points the series must show, for automatic ranges.
    fn extent(&self) -> (Vec<f64>, Vec<f64>) {
        match &self.kind {
            Kind::Line { xs, ys } | Kind::Scatter { xs, ys } => (xs.clone(), ys.clone()),
            Kind::ErrorBars { xs, lo, hi } | Kind::Band { xs, lo, hi } => (xs.iter().chain(xs).copied().collect(), lo.iter().chain(hi).copied().collect()),
            // Infinite bounds ("this range and beyond") are dropped by `resolve`.
            Kind::Rect { x, y } => (vec![x.0, x.1], vec![y.0, y.1]),
            Kind::Text { x, y, .. } => (vec![*x], vec![*y]),
            Kind::Bars { edges, heights } => (edges.clone(), heights.iter().copied().chain([0.0]).collect()),
        }
    }
}

/// The plot area of a rendered chart in pixels and its data ranges: maps data to
/// pixel coordinates (x to the right, y downwards, origin at the top-left corner).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Left and top pixel edges of the plot area.
    pub left: f64,
    pub top: f64,
    /// Width and height of the plot area in pixels.
    pub width: f64,
    pub height: f64,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub x_scale: Scale,
    pub y_scale: Scale,
}

fn fraction(v: f64, (lo, hi): (f64, f64), scale: Scale) -> f64 {
    match scale {
        Scale::Linear => (v - lo) / (hi - lo),
        Scale::Log => (v.log10() - lo.log10()) / (hi.log10() - lo.log10()),
    }
}

impl Frame {
    /// Pixel coordinates of the data point (x, y).
    pub fn to_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        (self.px(x), self.py(y))
    }
    pub fn px(&self, x: f64) -> f64 {
        self.left + self.width * fraction(x, self.x_range, self.x_scale)
    }
    pub fn py(&self, y: f64) -> f64 {
        self.top + self.height * (1.0 - fraction(y, self.y_range, self.y_scale))
    }
    fn clip(&self) -> Clip {
        Clip {
            x0: self.left.round() as i64,
            y0: self.top.round() as i64,
            x1: (self.left + self.width).round() as i64,
            y1: (self.top + self.height).round() as i64,
        }
    }
    /// The pixel x of a data x, with ±∞ at the plot's edges and other non-plottable
    /// values (≤ 0 on a log axis) at the left edge.
    fn px_edge(&self, x: f64) -> f64 {
        if x == f64::INFINITY {
            self.left + self.width
        } else if x == f64::NEG_INFINITY || (self.x_scale == Scale::Log && x <= 0.0) {
            self.left
        } else {
            self.px(x)
        }
    }
    fn py_edge(&self, y: f64) -> f64 {
        if y == f64::INFINITY {
            self.top
        } else if y == f64::NEG_INFINITY || (self.y_scale == Scale::Log && y <= 0.0) {
            self.top + self.height
        } else {
            self.py(y)
        }
    }
}

/// A chart, built with the methods below and written with [`Chart::save_png`].
#[derive(Clone, Debug)]
pub struct Chart {
    width: usize,
    height: usize,
    title: String,
    x: Axis,
    y: Axis,
    series: Vec<Series>,
    legend: bool,
}

/// Margins around the plot area (pixels): room for tick numbers and labels.
const MARGIN_LEFT: usize = 86;
const MARGIN_RIGHT: usize = 20;
const MARGIN_TOP: usize = 34;
const MARGIN_BOTTOM: usize = 46;

impl Chart {
    /// An empty chart of `width` × `height` pixels.
    pub fn new(width: usize, height: usize) -> Self {
        Self { width, height, title: String::new(), x: Axis::default(), y: Axis::default(), series: vec![], legend: true }
    }
    pub fn title(mut self, t: &str) -> Self {
        self.title = t.into();
        self
    }
    pub fn x_label(mut self, l: &str) -> Self {
        self.x.label = l.into();
        self
    }
    pub fn y_label(mut self, l: &str) -> Self {
        self.y.label = l.into();
        self
    }
    pub fn x_log(mut self) -> Self {
        self.x.scale = Scale::Log;
        self
    }
    pub fn y_log(mut self) -> Self {
        self.y.scale = Scale::Log;
        self
    }
    /// A fixed x range instead of the data's, padded, range.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x.range = Some((lo, hi));
        self
    }
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y.range = Some((lo, hi));
        self
    }
    /// Whether to draw the legend (default: yes, when any series has a label).
    pub fn legend(mut self, on: bool) -> Self {
        self.legend = on;
        self
    }
    /// Adds a series; they are drawn in the order added.
    pub fn add(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    /// Adds a series to a chart held by reference.
    pub fn push(&mut self, s: Series) {
        self.series.push(s);
    }

    /// The plot area and the resolved axis ranges, or why they cannot be drawn.
    pub fn frame(&self) -> Result<Frame, String> {
        if self.width < MARGIN_LEFT + MARGIN_RIGHT + 20 || self.height < MARGIN_TOP + MARGIN_BOTTOM + 20 {
            return Err(format!(
                "chart size {} × {} pixels is too small: at least {} × {} needed",
                self.width,
                self.height,
                MARGIN_LEFT + MARGIN_RIGHT + 20,
                MARGIN_TOP + MARGIN_BOTTOM + 20
            ));
        }
        let (xs, ys): (Vec<f64>, Vec<f64>) = self.series.iter().map(Series::extent).fold((vec![], vec![]), |(mut a, mut b), (x, y)| {
            a.extend(x);
            b.extend(y);
            (a, b)
        });
        Ok(Frame {
            left: MARGIN_LEFT as f64,
            top: MARGIN_TOP as f64,
            width: (self.width - MARGIN_LEFT - MARGIN_RIGHT) as f64,
            height: (self.height - MARGIN_TOP - MARGIN_BOTTOM) as f64,
            x_range: resolve(&self.x, &xs, "x")?,
            y_range: resolve(&self.y, &ys, "y")?,
            x_scale: self.x.scale,
            y_scale: self.y.scale,
        })
    }

    /// Draws the chart.
    pub fn render(&self) -> Result<Image, String> {
        let f = self.frame()?;
        let mut img = Image::new(self.width, self.height, BACKGROUND);
        draw_grid_and_ticks(&mut img, &f, &self.x, &self.y);
        for (k, s) in self.series.iter().enumerate() {
            draw_series(&mut img, &f, s, colour_of(s, k));
        }
        draw_frame_and_labels(&mut img, &f, &self.title, &self.x.label, &self.y.label);
        if self.legend {
            draw_legend(&mut img, &f, &self.series);
        }
        Ok(img)
    }

    /// Draws the chart and writes it as an 8-bit RGB PNG.
    pub fn save_png(&self, path: &Path) -> Result<(), String> {
        self.render()?.save(path)
    }
}

/// Several charts side by side, `columns` per row, each in a cell as large as the
/// largest chart.
pub fn tile(charts: &[Chart], columns: usize) -> Result<Image, String> {
    if charts.is_empty() || columns == 0 {
        return Err("nothing to tile: no charts or zero columns".into());
    }
    let images = charts.iter().map(Chart::render).collect::<Result<Vec<_>, _>>()?;
    let cw = images.iter().map(|i| i.width).max().unwrap_or(1);
    let ch = images.iter().map(|i| i.height).max().unwrap_or(1);
    let rows = images.len().div_ceil(columns);
    let mut out = Image::new(cw * columns.min(images.len()), ch * rows, BACKGROUND);
    for (k, im) in images.iter().enumerate() {
        let (ox, oy) = ((k % columns) * cw, (k / columns) * ch);
        for y in 0..im.height {
            for x in 0..im.width {
                out.put(ox + x, oy + y, im.get(x, y));
            }
        }
    }
    Ok(out)
}

/// [`tile`] written as a PNG.
pub fn save_tiled_png(path: &Path, charts: &[Chart], columns: usize) -> Result<(), String> {
    tile(charts, columns)?.save(path)
}

fn colour_of(s: &Series, k: usize) -> Rgb {
    s.colour.unwrap_or(PALETTE[k % PALETTE.len()])
}

/// The axis range: fixed (checked) or the padded range of the plottable data.
fn resolve(axis: &Axis, data: &[f64], name: &str) -> Result<(f64, f64), String> {
    let log = axis.scale == Scale::Log;
    if let Some((lo, hi)) = axis.range {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(format!("{name} range [{lo}, {hi}]: need finite bounds with lower < upper"));
        }
        if log && lo <= 0.0 {
            return Err(format!("{name} range [{lo}, {hi}] on a log axis: the lower bound must be > 0"));
        }
        return Ok((lo, hi));
    }
    let ok = data.iter().copied().filter(|v| v.is_finite() && (!log || *v > 0.0));
    let (lo, hi) = ok.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    Ok(ticks::padded(lo, hi, log))
}

/// Tick positions and their labels along one axis.
fn axis_ticks(range: (f64, f64), scale: Scale) -> Vec<(f64, String)> {
    match scale {
        Scale::Linear => {
            let (t, step) = ticks::linear(range.0, range.1);
            t.into_iter().map(|v| (v, ticks::label(v, step))).collect()
        }
        Scale::Log => ticks::log(range.0, range.1).into_iter().map(|v| (v, ticks::label(v, v))).collect(),
    }
}

fn draw_grid_and_ticks(img: &mut Image, f: &Frame, x: &Axis, y: &Axis) {
    let whole = Clip::whole(img);
    let clip = f.clip();
    let (bottom, right) = (f.top + f.height, f.left + f.width);
    for (v, text) in axis_ticks(f.x_range, x.scale) {
        let px = f.px(v);
        raster::line(img, &clip, (px, f.top), (px, bottom), 1, GRID);
        raster::line(img, &whole, (px, bottom), (px, bottom + TICK_LEN), 1, INK);
        let w = raster::text_width(&text, 1) as f64;
        raster::text(img, &whole, (px - w / 2.0).round() as i64, (bottom + TICK_LEN + 3.0) as i64, &text, 1, INK, false);
    }
    for (v, text) in axis_ticks(f.y_range, y.scale) {
        let py = f.py(v);
        raster::line(img, &clip, (f.left, py), (right, py), 1, GRID);
        raster::line(img, &whole, (f.left - TICK_LEN, py), (f.left, py), 1, INK);
        let w = raster::text_width(&text, 1) as f64;
        let tx = (f.left - TICK_LEN - 3.0 - w).round() as i64;
        raster::text(img, &whole, tx, (py - GLYPH as f64 / 2.0).round() as i64, &text, 1, INK, false);
    }
}

fn draw_frame_and_labels(img: &mut Image, f: &Frame, title: &str, xl: &str, yl: &str) {
    let whole = Clip::whole(img);
    let (l, t, r, b) = (f.left - 1.0, f.top - 1.0, f.left + f.width, f.top + f.height);
    for (p, q) in [((l, t), (r, t)), ((r, t), (r, b)), ((r, b), (l, b)), ((l, b), (l, t))] {
        raster::line(img, &whole, p, q, 1, INK);
    }
    let centre_x = f.left + f.width / 2.0;
    let tw = raster::text_width(title, 2) as f64;
    raster::text(img, &whole, (centre_x - tw / 2.0).round() as i64, 8, title, 2, INK, false);
    let xw = raster::text_width(xl, 1) as f64;
    raster::text(img, &whole, (centre_x - xw / 2.0).round() as i64, (b + TICK_LEN + 20.0) as i64, xl, 1, INK, false);
    let yw = raster::text_width(yl, 1) as f64;
    let centre_y = f.top + f.height / 2.0;
    raster::text(img, &whole, 6, (centre_y + yw / 2.0).round() as i64, yl, 1, INK, true);
}

fn draw_series(img: &mut Image, f: &Frame, s: &Series, c: Rgb) {
    let clip = f.clip();
    match &s.kind {
        Kind::Line { xs, ys } => {
            let pts: Vec<(f64, f64)> = xs.iter().zip(ys).map(|(&x, &y)| f.to_pixel(x, y)).collect();
            for w in pts.windows(2) {
                raster::line(img, &clip, w[0], w[1], s.width, c);
            }
        }
        Kind::Scatter { xs, ys } => {
            for (&x, &y) in xs.iter().zip(ys) {
                let (px, py) = f.to_pixel(x, y);
                raster::disc(img, &clip, px, py, s.radius, c);
            }
        }
        Kind::ErrorBars { xs, lo, hi } => draw_error_bars(img, f, xs, lo, hi, s.width.min(2).max(1), c),
        Kind::Band { xs, lo, hi } => draw_band(img, f, xs, lo, hi, c, s.alpha),
        Kind::Rect { x, y } => {
            raster::fill_rect(img, &clip, f.px_edge(x.0), f.py_edge(y.0), f.px_edge(x.1), f.py_edge(y.1), c, s.alpha);
        }
        Kind::Bars { edges, heights } => {
            let base = if f.y_scale == Scale::Log { f.top + f.height } else { f.py_edge(0.0) };
            for (k, &h) in heights.iter().enumerate().filter(|(k, _)| k + 1 < edges.len()) {
                if h.is_finite() && h != 0.0 {
                    let (x0, x1) = (f.px_edge(edges[k]), f.px_edge(edges[k + 1]));
                    raster::fill_rect(img, &clip, x0, base, x1, f.py_edge(h), c, s.alpha);
                }
            }
        }
        Kind::Text { x, y, text } => {
            let (px, py) = f.to_pixel(*x, *y);
            if px.is_finite() && py.is_finite() {
                raster::text(img, &clip, px.round() as i64, (py - GLYPH as f64 / 2.0).round() as i64, text, 1, c, false);
            }
        }
    }
}

fn draw_error_bars(img: &mut Image, f: &Frame, xs: &[f64], lo: &[f64], hi: &[f64], w: usize, c: Rgb) {
    let clip = f.clip();
    for ((&x, &a), &b) in xs.iter().zip(lo).zip(hi) {
        let (px, pa, pb) = (f.px(x), f.py_edge(a), f.py_edge(b));
        raster::line(img, &clip, (px, pa), (px, pb), w, c);
        for p in [pa, pb] {
            raster::line(img, &clip, (px - 4.0, p), (px + 4.0, p), 1, c);
        }
    }
}

/// Fills each pixel column between the band's edges, interpolated linearly in
/// pixel space between data points; each column is painted once.
fn draw_band(img: &mut Image, f: &Frame, xs: &[f64], lo: &[f64], hi: &[f64], c: Rgb, alpha: f64) {
    let clip = f.clip();
    let pts: Vec<(f64, f64, f64)> = xs.iter().zip(lo).zip(hi).map(|((&x, &a), &b)| (f.px(x), f.py_edge(a), f.py_edge(b))).collect();
    for w in pts.windows(2) {
        let ((x0, a0, b0), (x1, a1, b1)) = (w[0], w[1]);
        if !(x0.is_finite() && x1.is_finite() && a0.is_finite() && a1.is_finite() && b0.is_finite() && b1.is_finite()) || x1 <= x0 {
            continue;
        }
        let first = ((x0 - 0.5).ceil() as i64).max(clip.x0);
        let last = ((x1 - 0.5).ceil() as i64).min(clip.x1);
        for px in first..last {
            let t = ((px as f64 + 0.5 - x0) / (x1 - x0)).clamp(0.0, 1.0);
            let (ya, yb) = (a0 + t * (a1 - a0), b0 + t * (b1 - b0));
            raster::fill_rect(img, &clip, px as f64, ya, px as f64 + 1.0, yb, c, alpha);
        }
    }
}

/// The legend: one row per labelled series, with a swatch of how it is drawn, in
/// the plot area's top-right corner on a white box.
fn draw_legend(img: &mut Image, f: &Frame, series: &[Series]) {
    let entries: Vec<(usize, &Series, &str)> = series.iter().enumerate().filter_map(|(k, s)| s.label.as_deref().map(|l| (k, s, l))).collect();
    if entries.is_empty() {
        return;
    }
    let clip = Clip::whole(img);
    let row = 14.0;
    let text_w = entries.iter().map(|(_, _, l)| raster::text_width(l, 1)).max().unwrap_or(0) as f64;
    let (w, h) = (text_w + 36.0, row * entries.len() as f64 + 8.0);
    let (x0, y0) = (f.left + f.width - w - 6.0, f.top + 6.0);
    raster::fill_rect(img, &clip, x0, y0, x0 + w, y0 + h, BACKGROUND, 0.85);
    for (p, q) in [((x0, y0), (x0 + w, y0)), ((x0 + w, y0), (x0 + w, y0 + h)), ((x0 + w, y0 + h), (x0, y0 + h)), ((x0, y0 + h), (x0, y0))] {
        raster::line(img, &clip, p, q, 1, GRID);
    }
    for (n, (k, s, label)) in entries.iter().enumerate() {
        let c = colour_of(s, *k);
        let cy = y0 + 4.0 + row * n as f64 + row / 2.0;
        let sx = x0 + 6.0;
        match s.kind {
            Kind::Line { .. } => raster::line(img, &clip, (sx, cy), (sx + 18.0, cy), s.width, c),
            Kind::Scatter { .. } | Kind::ErrorBars { .. } | Kind::Text { .. } => raster::disc(img, &clip, sx + 9.0, cy, s.radius.min(5.0), c),
            _ => raster::fill_rect(img, &clip, sx, cy - 5.0, sx + 18.0, cy + 5.0, c, s.alpha.max(0.35)),
        }
        raster::text(img, &clip, (sx + 24.0) as i64, (cy - GLYPH as f64 / 2.0).round() as i64, label, 1, INK, false);
    }
}
