//! PNG plots of simulation results, drawn with `plotters` on its bitmap backend.
//!
//! Two kinds of figure are produced:
//!
//! * [`line_plot`]: an x-y chart (1024x720 px) of several labelled curves — time
//!   histories such as slamming force, pressure probes or free-surface elevation,
//!   optionally on log-log axes (convergence studies). It has a title, axis labels,
//!   a light grid and a legend.
//! * [`particle_snapshot`]: a picture of the particles at one instant. Fluid
//!   particles are dots coloured by a scalar field (viridis colour map, with a
//!   vertical colour bar), wall particles are grey dots and rigid-body outlines are
//!   black closed polylines. Both axes are in metres and share one scale, so the
//!   geometry is never distorted.
//!
//! The text font (DejaVu Sans) is compiled into the binary and registered with
//! plotters as `"sans-serif"` the first time a plot is drawn; no system font
//! library is needed. Call [`register_embedded_font`] yourself if other code draws
//! text with plotters before any plot here has been made.
//!
//! Plotting never panics on bad data: non-finite values are skipped, empty inputs
//! produce a valid PNG saying "no data", and every failure (unwritable file,
//! drawing error) comes back as a [`PlotError`] naming the file.

use std::error::Error;
use std::fmt;
use std::panic::{self, AssertUnwindSafe};
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// How a curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// A solid line through the points.
    Line,
    /// A filled circle at each point, no connecting line.
    Markers,
    /// A dashed line through the points.
    Dashed,
    /// A solid line with a filled circle at each point.
    LineMarkers,
}

/// One labelled data series on a line plot.
#[derive(Clone, Debug)]
pub struct Curve {
    /// Legend entry; an empty label leaves the curve out of the legend.
    pub label: String,
    /// The (x, y) data, drawn in the given order.
    pub points: Vec<(f64, f64)>,
    /// How the curve is drawn.
    pub style: Style,
    /// Text written beside each point (empty: none), e.g. a resolution.
    pub point_labels: Vec<String>,
}

/// A plot failed to draw or write; the message names the file.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotError(pub String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PlotError {}

// ---------------------------------------------------------------------------
// Font
// ---------------------------------------------------------------------------

/// DejaVu Sans, embedded so that plotting works without any system fonts.
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Font family name under which the embedded font is registered.
const FONT: &str = "sans-serif";

/// Whether registering the embedded font succeeded (set once).
static FONT_REGISTERED: OnceLock<bool> = OnceLock::new();

/// Registers the embedded DejaVu Sans font with plotters as `"sans-serif"`.
///
/// Idempotent and thread-safe: only the first call does any work. The plotting
/// functions in this module call it themselves; call it directly only when other
/// code (e.g. criterion benches) draws text with plotters.
pub fn register_embedded_font() {
    font_is_registered();
}

/// Registers the font if that has not happened yet and reports whether it worked.
fn font_is_registered() -> bool {
    *FONT_REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok()
    })
}

// ---------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------

/// Errors from the drawing code before the file name is attached.
type DrawResult = Result<(), Box<dyn Error>>;

/// The bitmap drawing area every plot is drawn on.
type Canvas<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Runs `draw` (which renders and writes `path`), turning failures — including an
/// unexpected panic inside the plotting library — into a [`PlotError`].
fn write_plot(path: &Path, draw: impl FnOnce() -> DrawResult) -> Result<(), PlotError> {
    let fail = |why: String| PlotError(format!("could not write plot {}: {why}", path.display()));

    let is_png = path
        .extension()
        .and_then(|ext| ext.to_str())
        .is_some_and(|ext| ext.eq_ignore_ascii_case("png"));
    if !is_png {
        return Err(fail("the file name must end in .png".into()));
    }
    if !font_is_registered() {
        return Err(fail("the embedded font could not be loaded".into()));
    }
    match panic::catch_unwind(AssertUnwindSafe(draw)) {
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => Err(fail(e.to_string())),
        Err(_) => Err(fail("the plotting library panicked".into())),
    }
}

/// A closed interval `lo..=hi` of finite numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Span {
    lo: f64,
    hi: f64,
}

impl Span {
    /// The smallest span holding every finite value, or `None` if there are none.
    fn covering(values: impl IntoIterator<Item = f64>) -> Option<Span> {
        values.into_iter().filter(|v| v.is_finite()).fold(
            None,
            |span: Option<Span>, v| match span {
                None => Some(Span { lo: v, hi: v }),
                Some(s) => Some(Span {
                    lo: s.lo.min(v),
                    hi: s.hi.max(v),
                }),
            },
        )
    }

    fn width(self) -> f64 {
        self.hi - self.lo
    }

    fn centre(self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    /// Grows the span by `amount` on each side.
    fn grown(self, amount: f64) -> Span {
        Span {
            lo: self.lo - amount,
            hi: self.hi + amount,
        }
    }

    /// A span of (next to) zero width becomes `±half_width` around its value.
    ///
    /// "Next to zero" is relative to the values' size: plotters cannot place ticks
    /// on an axis only a few floating-point steps wide.
    fn unflattened(self, half_width: f64) -> Span {
        if self.width() > 1e-12 * self.lo.abs().max(self.hi.abs()) {
            self
        } else {
            self.grown(half_width)
        }
    }

    /// Linear-axis rule for a flat span: ±10% of the value, or ±1 around zero.
    fn unflattened_linear(self) -> Span {
        let v = self.centre().abs();
        self.unflattened(if v > 0.0 { 0.1 * v } else { 1.0 })
    }

    /// Grows the span by `fraction` of its width on each side.
    fn with_margin(self, fraction: f64) -> Span {
        self.grown(fraction * self.width())
    }

    /// The span of the same centre widened to `width` (never narrowed).
    fn padded_to(self, width: f64) -> Span {
        if width <= self.width() {
            self
        } else {
            let c = self.centre();
            Span {
                lo: c - 0.5 * width,
                hi: c + 0.5 * width,
            }
        }
    }

    /// Whether plotters can use the span as an axis range.
    fn is_drawable(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite() && self.width().is_finite() && self.width() > 0.0
    }

    /// Position of `v` in the span, clamped to `0..=1`.
    fn fraction_of(self, v: f64) -> f64 {
        ((v - self.lo) / self.width()).clamp(0.0, 1.0)
    }
}

/// Rejects axis ranges plotters cannot draw (e.g. data near `f64::MAX`).
fn check_drawable(spans: &[Span]) -> DrawResult {
    if spans.iter().all(|s| s.is_drawable()) {
        Ok(())
    } else {
        Err("the data range is too large to plot".into())
    }
}

/// Turns a tick value into its label.
type TickFormatter = dyn Fn(&f64) -> String;

/// Indices `k` of the multiples `k * step` that lie in `span`, first and last.
/// The tolerance keeps 0.6 / 0.1 = 5.9999... from dropping the tick at 0.6.
fn tick_indices(span: Span, step: f64) -> (f64, f64) {
    (
        (span.lo / step - 1e-9).ceil(),
        (span.hi / step + 1e-9).floor(),
    )
}

/// The spacing plotters uses between ticks on a linear axis over `span` with at
/// most `max_ticks` ticks: the smallest 1, 2 or 5 times a power of ten that fits.
fn tick_step(span: Span, max_ticks: usize) -> f64 {
    let max_ticks = max_ticks.max(2) as f64;
    let fits = |step: f64| {
        let (first, last) = tick_indices(span, step);
        last - first + 1.0 <= max_ticks
    };
    // The answer lies within a couple of decades above width / max_ticks.
    let first_decade = (span.width() / max_ticks).log10().floor() - 1.0;
    (0..4)
        .flat_map(|d| [1.0, 2.0, 5.0].map(|m| m * 10f64.powf(first_decade + f64::from(d))))
        .find(|&step| fits(step))
        .unwrap_or(span.width())
}

/// Tick values on a linear axis, as [`tick_step`] spaces them.
fn tick_values(span: Span, max_ticks: usize) -> Vec<f64> {
    let step = tick_step(span, max_ticks);
    let (first, last) = tick_indices(span, step);
    (first as i64..=last as i64)
        .take(max_ticks.max(2))
        .map(|k| k as f64 * step)
        .collect()
}

/// Tick labels for a linear axis over `span` with at most `max_ticks` ticks, all
/// with the same number of decimals: just enough to tell neighbouring ticks apart.
/// Very large or very small magnitudes are written with one shared power of ten
/// (`0.95e5`, `1.00e5`, `1.05e5`) so the labels line up.
fn linear_tick_formatter(span: Span, max_ticks: usize) -> impl Fn(&f64) -> String {
    let step = tick_step(span, max_ticks);
    // The small offset keeps log10(0.1) = -0.99999... from costing a digit.
    let step_decade = (step.log10() + 1e-9).floor();
    let magnitude = span.lo.abs().max(span.hi.abs());
    let exponent = (magnitude.log10() + 1e-9).floor();
    let scientific = !(1e-3..1e6).contains(&magnitude);
    let digits = if scientific {
        exponent - step_decade
    } else {
        -step_decade
    };
    let digits = digits.clamp(0.0, 9.0) as usize;
    move |&v: &f64| {
        // Rounding noise such as -1e-17 must print as 0, never "-0.0".
        let v = if v.abs() < 1e-6 * step { 0.0 } else { v };
        if scientific && v != 0.0 {
            let mantissa = v / 10f64.powf(exponent);
            format!("{mantissa:.digits$}e{exponent}")
        } else {
            format!("{v:.digits$}")
        }
    }
}

/// Tick labels for a logarithmic axis: plain numbers for moderate values,
/// otherwise compact scientific notation such as `2e-5`.
fn log_tick_label(&v: &f64) -> String {
    if (1e-3..1e4).contains(&v) {
        let text = format!("{v:.3}");
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let text = format!("{v:.2e}");
        match text.split_once('e') {
            Some((mantissa, exponent)) => {
                let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
                format!("{mantissa}e{exponent}")
            }
            None => text,
        }
    }
}

/// Draws `text` centred on a pixel position of `area`.
fn draw_centred_text(area: &Canvas, text: &str, size: f64, at: (i32, i32)) -> DrawResult {
    let style = (FONT, size)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw_text(text, &style, at)?;
    Ok(())
}

/// Fills `root` with a title and a centred "no data" notice.
fn draw_no_data(root: &Canvas, title: &str, title_size: f64, title_height: u32) -> DrawResult {
    let (w, h) = root.dim_in_pixel();
    draw_centred_text(
        root,
        title,
        title_size,
        ((w / 2) as i32, (title_height / 2) as i32),
    )?;
    draw_centred_text(root, "no data", 24.0, ((w / 2) as i32, (h / 2) as i32))?;
    Ok(())
}

// ---------------------------------------------------------------------------
// Line plots
// ---------------------------------------------------------------------------

/// Size of a line plot in pixels.
const LINE_PLOT_SIZE: (u32, u32) = (1024, 720);
/// Maximum number of ticks on each axis of a line plot.
const LINE_PLOT_TICKS: usize = 10;
/// Fraction of the data range added on each side of a line plot's axes.
const AXIS_MARGIN: f64 = 0.05;

/// Colours given to the curves of a line plot, in order (then repeated).
const CURVE_COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// An x-y plot (PNG, 1024x720) of several curves with a legend, axis labels and a title.
/// Axis ranges fit all finite points with a 5% margin; non-finite points are skipped;
/// an empty or all-non-finite input still writes a valid PNG with the title (and "no data").
/// `log_log`: both axes logarithmic (only positive points used).
///
/// Skipped points are simply left out, so a line joins their neighbours. The legend
/// sits in whichever corner of the chart holds the fewest points; curves with an
/// empty label are not listed. `path` must end in `.png`.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    log_log: bool,
) -> Result<(), PlotError> {
    write_plot(path, || {
        let usable: Vec<Vec<(f64, f64)>> = curves
            .iter()
            .map(|c| usable_points(&c.points, log_log))
            .collect();
        let root = BitMapBackend::new(path, LINE_PLOT_SIZE).into_drawing_area();
        root.fill(&WHITE)?;

        let all_points = || usable.iter().flatten();
        let x_data = Span::covering(all_points().map(|p| p.0));
        let y_data = Span::covering(all_points().map(|p| p.1));
        let text = AxisText {
            title,
            x_label,
            y_label,
        };
        match (x_data, y_data) {
            (Some(x), Some(y)) if log_log => {
                let (x, y) = (log_axis_span(x), log_axis_span(y));
                check_drawable(&[x, y])?;
                let x_axis = (x.lo..x.hi).log_scale();
                let y_axis = (y.lo..y.hi).log_scale();
                let corner = quietest_corner(&usable, |(px, py)| {
                    (log_fraction(x, px), log_fraction(y, py))
                });
                let ticks = (
                    &log_tick_label as &TickFormatter,
                    &log_tick_label as &TickFormatter,
                );
                draw_curves(
                    &root,
                    &text,
                    curves,
                    &usable,
                    (x_axis, y_axis),
                    corner,
                    ticks,
                )?;
            }
            (Some(x), Some(y)) => {
                let x = x.unflattened_linear().with_margin(AXIS_MARGIN);
                let y = y.unflattened_linear().with_margin(AXIS_MARGIN);
                check_drawable(&[x, y])?;
                let (x_ticks, y_ticks) = (
                    linear_tick_formatter(x, LINE_PLOT_TICKS),
                    linear_tick_formatter(y, LINE_PLOT_TICKS),
                );
                let corner =
                    quietest_corner(&usable, |(px, py)| (x.fraction_of(px), y.fraction_of(py)));
                let ticks = (&x_ticks as &TickFormatter, &y_ticks as &TickFormatter);
                draw_curves(
                    &root,
                    &text,
                    curves,
                    &usable,
                    (x.lo..x.hi, y.lo..y.hi),
                    corner,
                    ticks,
                )?;
            }
            _ => draw_no_data(&root, title, 28.0, 60)?,
        }
        root.present()?;
        Ok(())
    })
}

/// Title and axis labels of a chart.
struct AxisText<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
}

/// The points of a curve that can be drawn: finite, and positive on log axes.
fn usable_points(points: &[(f64, f64)], log_log: bool) -> Vec<(f64, f64)> {
    points
        .iter()
        .copied()
        .filter(|&(x, y)| x.is_finite() && y.is_finite())
        .filter(|&(x, y)| !log_log || (x > 0.0 && y > 0.0))
        .collect()
}

/// Axis range for positive data on a log axis: the 5% margin (and the widening of
/// a single value to one decade) are applied to the logarithms.
fn log_axis_span(data: Span) -> Span {
    // Keep clear of the ends of the f64 range so 10^x stays finite and nonzero.
    let decades = Span {
        lo: data.lo.log10(),
        hi: data.hi.log10(),
    }
    .unflattened(0.5)
    .with_margin(AXIS_MARGIN);
    Span {
        lo: 10f64.powf(decades.lo.clamp(-300.0, 300.0)),
        hi: 10f64.powf(decades.hi.clamp(-300.0, 300.0)),
    }
}

/// Position of `v` within a log-axis span, clamped to `0..=1`.
fn log_fraction(span: Span, v: f64) -> f64 {
    ((v / span.lo).log10() / (span.hi / span.lo).log10()).clamp(0.0, 1.0)
}

/// The legend corner that covers the fewest data points. `to_unit` maps a data
/// point to its position in the chart as fractions `(0..=1, 0..=1)` of the axes.
fn quietest_corner(
    curves: &[Vec<(f64, f64)>],
    to_unit: impl Fn((f64, f64)) -> (f64, f64),
) -> SeriesLabelPosition {
    // Roughly the fraction of the chart a legend of a few entries covers.
    const LEGEND_W: f64 = 0.4;
    const LEGEND_H: f64 = 0.3;
    let mut counts = [0usize; 4]; // upper right, upper left, lower right, lower left
    for &p in curves.iter().flatten() {
        let (u, v) = to_unit(p);
        let (left, right) = (u <= LEGEND_W, u >= 1.0 - LEGEND_W);
        let (bottom, top) = (v <= LEGEND_H, v >= 1.0 - LEGEND_H);
        counts[0] += usize::from(top && right);
        counts[1] += usize::from(top && left);
        counts[2] += usize::from(bottom && right);
        counts[3] += usize::from(bottom && left);
    }
    let corners = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ];
    // `min_by_key` keeps the first minimum, so ties favour the upper right.
    let best = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
    corners[best].clone()
}

/// Draws the chart frame, grid, curves and legend of a line plot.
///
/// Generic over the axis types so linear and logarithmic plots share one body;
/// `tick_labels` formats the x and y tick values.
fn draw_curves<X, Y>(
    root: &Canvas,
    text: &AxisText,
    curves: &[Curve],
    usable: &[Vec<(f64, f64)>],
    axes: (X, Y),
    legend_corner: SeriesLabelPosition,
    tick_labels: (&TickFormatter, &TickFormatter),
) -> DrawResult
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(root)
        .caption(text.title, (FONT, 28))
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(90)
        .build_cartesian_2d(axes.0, axes.1)?;

    chart
        .configure_mesh()
        .x_desc(text.x_label)
        .y_desc(text.y_label)
        .x_labels(LINE_PLOT_TICKS)
        .y_labels(LINE_PLOT_TICKS)
        .x_label_formatter(tick_labels.0)
        .y_label_formatter(tick_labels.1)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 20))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;

    for (index, (curve, drawable)) in curves.iter().zip(usable).enumerate() {
        let colour = CURVE_COLOURS[index % CURVE_COLOURS.len()];
        let line = colour.stroke_width(2);
        let points = drawable.iter().copied();
        let series = match curve.style {
            Style::Line => chart.draw_series(LineSeries::new(points, line))?,
            Style::Dashed => chart.draw_series(DashedLineSeries::new(points, 10, 6, line))?,
            Style::Markers => {
                chart.draw_series(points.map(|p| Circle::new(p, 4, colour.filled())))?
            }
            Style::LineMarkers => {
                chart.draw_series(points.clone().map(|p| Circle::new(p, 4, colour.filled())))?;
                chart.draw_series(LineSeries::new(points, line))?
            }
        };
        if curve.label.is_empty() {
            continue;
        }
        series.label(curve.label.as_str());
        match curve.style {
            Style::Line => series.legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
            }),
            Style::Dashed => series.legend(move |(x, y)| {
                let style = colour.stroke_width(2);
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (9, 0)], style)
                    + PathElement::new(vec![(15, 0), (24, 0)], style)
            }),
            Style::Markers => {
                series.legend(move |(x, y)| Circle::new((x + 12, y), 4, colour.filled()))
            }
            Style::LineMarkers => series.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (24, 0)], colour.stroke_width(2))
                    + Circle::new((12, 0), 4, colour.filled())
            }),
        };
    }

    // Point labels pair with the points only when none was skipped.
    for (index, (curve, drawable)) in curves.iter().zip(usable).enumerate() {
        if curve.point_labels.is_empty() || curve.point_labels.len() != drawable.len() {
            continue;
        }
        let colour = CURVE_COLOURS[index % CURVE_COLOURS.len()];
        let font = (FONT, 14).into_font().color(&colour);
        chart.draw_series(drawable.iter().zip(&curve.point_labels).map(|(&p, text)| {
            EmptyElement::at(p) + Text::new(text.clone(), (6, -18), font.clone())
        }))?;
    }

    if curves.iter().any(|c| !c.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(legend_corner)
            .margin(12)
            .label_font((FONT, 18))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(120, 120, 120))
            .draw()?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Particle snapshots
// ---------------------------------------------------------------------------

/// Total image width of a snapshot.
const SNAP_WIDTH: u32 = 1200;
/// Allowed total image heights of a snapshot.
const SNAP_HEIGHTS: (u32, u32) = (300, 1200);
/// Height of the title strip at the top.
const SNAP_TITLE_HEIGHT: u32 = 50;
/// Width of the strip on the right holding the colour bar and its labels.
const SNAP_BAR_STRIP: u32 = 170;
/// Margin around the particle chart.
const SNAP_MARGIN: u32 = 15;
/// Height of the x-axis label area below the particle chart.
const SNAP_X_LABELS: u32 = 55;
/// Width of the y-axis label area left of the particle chart.
const SNAP_Y_LABELS: u32 = 85;
/// Most ticks on the x axis of a snapshot.
const SNAP_X_TICKS: usize = 8;
/// Largest dot radius in pixels, whatever the particle spacing.
const MAX_DOT_RADIUS: f64 = 40.0;
/// Wall particle colour.
const WALL_GREY: RGBColor = RGBColor(150, 150, 150);
/// Colour of particles whose value is NaN or infinite.
const BAD_VALUE: RGBColor = RGBColor(255, 0, 255);

/// Most ticks on a vertical axis `height` pixels tall: about one per 45 px.
fn vertical_ticks(height: u32) -> usize {
    (height / 45).clamp(3, 10) as usize
}

/// A particle snapshot (PNG) with the `title` (e.g. "t = 0.350 s") at the top.
///
/// * `coloured` points `(x, y, value)` are filled dots coloured by value with the
///   viridis colour map over `range`, or over the min..max of the finite values if
///   `range` is `None`. A vertical colour bar on the right has ticks and the caption
///   `value_label` (e.g. "pressure (Pa)"). Values outside the range take the end
///   colours; a non-finite value is drawn magenta.
/// * `grey` points `(x, y)`, e.g. wall particles, are grey dots (drawn first, so
///   fluid particles are on top).
/// * each polyline in `outlines` (a rigid body's outline) is drawn as a black
///   closed line.
///
/// Both axes are in metres with equal scales: 1 m in x is as many pixels as 1 m in
/// y. The image is 1200 px wide and its height (300..=1200 px) follows the data's
/// aspect ratio; the shorter axis range is padded when the height hits a limit.
///
/// A dot is `dot_spacing` metres across, so neighbouring particles touch, but at
/// least 2 px (radius 1 px) and at most 81 px. Dots under ~4.5 px are small
/// squares, which tile a particle lattice without gaps; a non-positive or
/// non-finite spacing gives the smallest dots.
///
/// Points with a non-finite position are skipped; a `range` with a non-finite end
/// is ignored, and a zero-width value range is widened. With no coloured points
/// and no `range` the colour bar is left out; with no finite positions at all the
/// PNG shows the title and "no data". `path` must end in `.png`.
#[allow(clippy::too_many_arguments)]
pub fn particle_snapshot(
    path: &Path,
    title: &str,
    coloured: &[(f64, f64, f64)],
    value_label: &str,
    range: Option<(f64, f64)>,
    grey: &[(f64, f64)],
    outlines: &[Vec<(f64, f64)>],
    dot_spacing: f64,
) -> Result<(), PlotError> {
    write_plot(path, || {
        let spacing = if dot_spacing.is_finite() && dot_spacing > 0.0 {
            dot_spacing
        } else {
            0.0
        };
        let Some((x, y)) = particle_extent(coloured, grey, outlines, spacing) else {
            let root = BitMapBackend::new(path, (SNAP_WIDTH, 600)).into_drawing_area();
            root.fill(&WHITE)?;
            draw_no_data(&root, title, 26.0, SNAP_TITLE_HEIGHT)?;
            root.present()?;
            return Ok(());
        };
        check_drawable(&[x, y])?;
        let frame = SnapshotFrame::fit(x, y);
        let values = value_span(coloured, range);
        if let Some(v) = values {
            check_drawable(&[v])?;
        }

        let root = BitMapBackend::new(path, (SNAP_WIDTH, frame.height)).into_drawing_area();
        root.fill(&WHITE)?;
        let (title_strip, chart_area, bar_area) = SnapshotFrame::regions(&root);
        draw_centred_text(
            &title_strip,
            title,
            26.0,
            ((SNAP_WIDTH / 2) as i32, (SNAP_TITLE_HEIGHT / 2) as i32),
        )?;
        let mut chart = frame.particle_chart(&chart_area)?;
        let y_ticks_max = vertical_ticks(frame.plot_height);
        let (x_ticks, y_ticks) = (
            linear_tick_formatter(frame.x, SNAP_X_TICKS),
            linear_tick_formatter(frame.y, y_ticks_max),
        );
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(SNAP_X_TICKS)
            .y_labels(y_ticks_max)
            .x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 18))
            .draw()?;

        let colour_map = ColourMap::viridis();
        let finite_xy = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
        let dot = Dot::for_diameter(spacing * frame.px_per_m);
        let walls = grey
            .iter()
            .copied()
            .filter(finite_xy)
            .map(|p| (p, WALL_GREY));
        dot.draw_all(&mut chart, walls)?;
        let fluid = coloured
            .iter()
            .filter(|(x, y, _)| finite_xy(&(*x, *y)))
            .map(|&(x, y, value)| {
                let colour = match values {
                    Some(span) if value.is_finite() => colour_map.at(span.fraction_of(value)),
                    _ => BAD_VALUE,
                };
                ((x, y), colour)
            });
        dot.draw_all(&mut chart, fluid)?;
        for outline in outlines {
            let mut ring: Vec<(f64, f64)> = outline.iter().copied().filter(finite_xy).collect();
            if let Some(&first) = ring.first() {
                ring.push(first);
            }
            chart.draw_series(std::iter::once(PathElement::new(
                ring,
                BLACK.stroke_width(2),
            )))?;
        }

        if let Some(values) = values {
            draw_colour_bar(
                &bar_area,
                values,
                value_label,
                &colour_map,
                frame.plot_height,
            )?;
        }
        root.present()?;
        Ok(())
    })
}

/// Bounding box of all finite particle and outline positions, padded by half a
/// particle spacing plus 3% so edge dots are not clipped.
fn particle_extent(
    coloured: &[(f64, f64, f64)],
    grey: &[(f64, f64)],
    outlines: &[Vec<(f64, f64)>],
    spacing: f64,
) -> Option<(Span, Span)> {
    let positions = || {
        coloured
            .iter()
            .map(|&(x, y, _)| (x, y))
            .chain(grey.iter().copied())
            .chain(outlines.iter().flatten().copied())
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    };
    let x = Span::covering(positions().map(|p| p.0))?;
    let y = Span::covering(positions().map(|p| p.1))?;
    // A lone particle (or a line of them) gets a box a few spacings wide; the
    // equal-scale fitting later pads the other axis as needed.
    let flat_half_width = if spacing > 0.0 { 5.0 * spacing } else { 0.5 };
    let pad = |s: Span| {
        let s = s.unflattened(flat_half_width);
        s.grown(0.5 * spacing + 0.03 * s.width())
    };
    Some((pad(x), pad(y)))
}

/// The colour scale's range: `range` if usable, else the extent of the finite
/// values of the drawn particles.
fn value_span(coloured: &[(f64, f64, f64)], range: Option<(f64, f64)>) -> Option<Span> {
    let given = range
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| Span {
            lo: a.min(b),
            hi: a.max(b),
        });
    given
        .or_else(|| {
            // Only particles that are actually drawn count.
            let drawn = coloured
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite());
            Span::covering(drawn.map(|p| p.2))
        })
        .map(Span::unflattened_linear)
}

/// Image height and axis ranges of a snapshot with equal metres-per-pixel on both axes.
struct SnapshotFrame {
    /// Total image height.
    height: u32,
    /// Height of the plotting area inside the axes.
    plot_height: u32,
    x: Span,
    y: Span,
    px_per_m: f64,
}

impl SnapshotFrame {
    /// Chooses the image height for the data's aspect ratio and pads the axis
    /// ranges so both have the same scale.
    fn fit(x: Span, y: Span) -> SnapshotFrame {
        let plot_w = SNAP_WIDTH - SNAP_BAR_STRIP - 2 * SNAP_MARGIN - SNAP_Y_LABELS;
        let overhead_h = SNAP_TITLE_HEIGHT + 2 * SNAP_MARGIN + SNAP_X_LABELS;
        let min_plot_h = SNAP_HEIGHTS.0 - overhead_h;
        let max_plot_h = SNAP_HEIGHTS.1 - overhead_h;

        // Plotters maps an axis range onto (pixels - 1) pixel steps.
        let steps_w = f64::from(plot_w - 1);
        let wanted_steps_h = y.width() * steps_w / x.width();
        let plot_h =
            (wanted_steps_h.round() + 1.0).clamp(f64::from(min_plot_h), f64::from(max_plot_h));
        let steps_h = plot_h - 1.0;

        let px_per_m = (steps_w / x.width()).min(steps_h / y.width());
        SnapshotFrame {
            height: plot_h as u32 + overhead_h,
            plot_height: plot_h as u32,
            x: x.padded_to(steps_w / px_per_m),
            y: y.padded_to(steps_h / px_per_m),
            px_per_m,
        }
    }

    /// Splits a snapshot image into the title strip, the particle chart's area
    /// and the colour bar's strip.
    fn regions<'a>(root: &Canvas<'a>) -> (Canvas<'a>, Canvas<'a>, Canvas<'a>) {
        let (title_strip, body) = root.split_vertically(SNAP_TITLE_HEIGHT);
        let (chart_area, bar_area) = body.split_horizontally(SNAP_WIDTH - SNAP_BAR_STRIP);
        (title_strip, chart_area, bar_area)
    }

    /// The particle chart (axes not yet drawn) on the area from [`Self::regions`];
    /// its plotting area is exactly the size [`Self::fit`] planned for.
    fn particle_chart<'a, 'b>(
        &self,
        chart_area: &'a Canvas<'b>,
    ) -> Result<ParticleChart<'a, 'b>, Box<dyn Error>> {
        let chart = ChartBuilder::on(chart_area)
            .margin(SNAP_MARGIN)
            .x_label_area_size(SNAP_X_LABELS)
            .y_label_area_size(SNAP_Y_LABELS)
            .build_cartesian_2d(self.x.lo..self.x.hi, self.y.lo..self.y.hi)?;
        Ok(chart)
    }
}

/// The particle chart of a snapshot.
type ParticleChart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// How particles are marked, chosen from their spacing in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Dot {
    /// A filled square `side` pixels wide: at a few pixels it looks like a dot and,
    /// unlike a tiny circle, tiles a particle lattice without gaps.
    Square { side: i32 },
    /// A filled circle of the given pixel radius.
    Disc { radius: u32 },
}

impl Dot {
    /// A dot about `diameter` pixels across (neighbouring particles touch), at
    /// least 2 px (radius 1 px) and at most `2 * MAX_DOT_RADIUS`.
    fn for_diameter(diameter: f64) -> Dot {
        let diameter = if diameter.is_finite() { diameter } else { 0.0 };
        if diameter < 4.5 {
            // Rounding up makes neighbours overlap by under a pixel instead of
            // leaving gaps.
            Dot::Square {
                side: diameter.ceil().max(2.0) as i32,
            }
        } else {
            // Plotters' circle of radius r covers 2r + 1 pixels.
            Dot::Disc {
                radius: ((diameter - 1.0) / 2.0).round().min(MAX_DOT_RADIUS) as u32,
            }
        }
    }

    /// Draws one dot of the given colour at each position.
    fn draw_all(
        self,
        chart: &mut ParticleChart,
        dots: impl Iterator<Item = ((f64, f64), RGBColor)>,
    ) -> DrawResult {
        match self {
            Dot::Square { side } => {
                // The bitmap backend fills a rectangle up to, not including, its
                // bottom-right corner.
                let (from, to) = (-(side / 2), side - side / 2);
                chart.draw_series(dots.map(|(at, colour)| {
                    EmptyElement::at(at) + Rectangle::new([(from, from), (to, to)], colour.filled())
                }))?;
            }
            Dot::Disc { radius } => {
                chart.draw_series(
                    dots.map(|(at, colour)| Circle::new(at, radius, colour.filled())),
                )?;
            }
        }
        Ok(())
    }
}

/// A continuous colour map, tabulated for fast lookup.
struct ColourMap {
    table: Vec<RGBColor>,
}

impl ColourMap {
    /// Matplotlib's viridis (dark blue → green → yellow), sampled at nine points
    /// and interpolated linearly into 256 entries.
    fn viridis() -> ColourMap {
        const STOPS: [(f64, f64, f64); 9] = [
            (68.0, 1.0, 84.0),
            (71.0, 44.0, 122.0),
            (59.0, 81.0, 139.0),
            (44.0, 113.0, 142.0),
            (33.0, 144.0, 141.0),
            (39.0, 173.0, 129.0),
            (92.0, 200.0, 99.0),
            (170.0, 220.0, 50.0),
            (253.0, 231.0, 37.0),
        ];
        let segments = (STOPS.len() - 1) as f64;
        let table = (0..256)
            .map(|i| {
                let t = f64::from(i) / 255.0 * segments;
                let k = (t.floor() as usize).min(STOPS.len() - 2);
                let f = t - k as f64;
                let (a, b) = (STOPS[k], STOPS[k + 1]);
                let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
                RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
            })
            .collect();
        ColourMap { table }
    }

    /// The colour at position `t` (clamped to `0..=1`; NaN gives the low end).
    fn at(&self, t: f64) -> RGBColor {
        let last = self.table.len() - 1;
        let index = (t.clamp(0.0, 1.0) * last as f64).round() as usize;
        self.table[index.min(last)]
    }
}

/// Draws a vertical colour bar for `values` in the strip `area`, its top and bottom
/// level with the particle chart's plotting area (`plot_height` pixels tall), with
/// ticks and labels on its right and `value_label` written alongside.
///
/// Drawn in pixel coordinates rather than as a plotters chart, so the labels can
/// be placed exactly.
fn draw_colour_bar(
    area: &Canvas,
    values: Span,
    value_label: &str,
    map: &ColourMap,
    plot_height: u32,
) -> DrawResult {
    const BAR_LEFT: i32 = 20;
    const BAR_WIDTH: i32 = 26;
    const TICK_LENGTH: i32 = 6;
    let top = SNAP_MARGIN as i32;
    let bottom = top + plot_height as i32 - 1;
    let right = BAR_LEFT + BAR_WIDTH - 1;
    let rows = (bottom - top).max(1);

    // The gradient, one pixel row at a time, low values at the bottom.
    for y in top..=bottom {
        let colour = map.at(f64::from(bottom - y) / f64::from(rows));
        area.draw(&PathElement::new(vec![(BAR_LEFT, y), (right, y)], colour))?;
    }
    area.draw(&Rectangle::new([(BAR_LEFT, top), (right, bottom)], BLACK))?;

    let max_ticks = vertical_ticks(plot_height);
    let label = linear_tick_formatter(values, max_ticks);
    let text = (FONT, 15)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for v in tick_values(values, max_ticks) {
        let y = bottom - (values.fraction_of(v) * f64::from(rows)).round() as i32;
        area.draw(&PathElement::new(
            vec![(right, y), (right + TICK_LENGTH, y)],
            BLACK,
        ))?;
        area.draw_text(&label(&v), &text, (right + TICK_LENGTH + 4, y))?;
    }

    let (width, _) = area.dim_in_pixel();
    let caption = (FONT, 18)
        .into_font()
        .transform(FontTransform::Rotate270)
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw_text(
        value_label,
        &caption,
        (width as i32 - 22, (top + bottom) / 2),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

    /// A fresh directory for one test's output.
    fn scratch_dir(test: &str) -> PathBuf {
        let dir = std::env::temp_dir()
            .join(format!("splashdown-plot-tests-{}", std::process::id()))
            .join(test);
        std::fs::create_dir_all(&dir).expect("create scratch directory");
        dir
    }

    /// Removes a passing test's output (a failing test leaves it for inspection).
    fn clean_up(dir: &Path) {
        std::fs::remove_dir_all(dir).ok();
        // The per-process parent goes once the last test has emptied it.
        if let Some(parent) = dir.parent() {
            std::fs::remove_dir(parent).ok();
        }
    }

    fn assert_png(path: &Path) {
        let bytes = std::fs::read(path).expect("plot file was written");
        assert!(
            bytes.starts_with(&PNG_SIGNATURE),
            "{} is not a PNG",
            path.display()
        );
    }

    #[test]
    fn line_plots_are_written() {
        let dir = scratch_dir("line");
        let sine: Vec<_> = (0..200)
            .map(|i| (i as f64 * 0.05, (i as f64 * 0.05).sin()))
            .collect();
        let curves = vec![
            Curve {
                label: "sin t".into(),
                points: sine,
                style: Style::Line,
                point_labels: Vec::new(),
            },
            Curve {
                label: "with gaps".into(),
                points: vec![
                    (0.0, 0.5),
                    (f64::NAN, 1.0),
                    (5.0, f64::INFINITY),
                    (9.0, -0.5),
                ],
                style: Style::Markers,
                point_labels: Vec::new(),
            },
        ];
        for (name, log_log) in [("linear.png", false), ("loglog.png", true)] {
            let path = dir.join(name);
            line_plot(&path, "Test", "t (s)", "y", &curves, log_log).unwrap();
            assert_png(&path);
        }
        clean_up(&dir);
    }

    #[test]
    fn empty_and_flat_line_plots_are_written() {
        let dir = scratch_dir("line-degenerate");
        let nothing = dir.join("empty.png");
        line_plot(&nothing, "Empty", "x", "y", &[], false).unwrap();
        assert_png(&nothing);

        let all_nan = vec![Curve {
            label: "nan".into(),
            points: vec![(f64::NAN, 1.0), (2.0, f64::NAN)],
            style: Style::Dashed,
            point_labels: Vec::new(),
        }];
        let nan_path = dir.join("nan.png");
        line_plot(&nan_path, "All NaN", "x", "y", &all_nan, true).unwrap();
        assert_png(&nan_path);

        let single: Vec<_> = [
            Style::Line,
            Style::Dashed,
            Style::Markers,
            Style::LineMarkers,
        ]
        .into_iter()
        .map(|style| Curve {
            label: format!("{style:?}"),
            points: vec![(1.0, 2.0)],
            style,
            point_labels: vec!["a point".into()],
        })
        .collect();
        for log_log in [false, true] {
            let path = dir.join(format!("single-{log_log}.png"));
            line_plot(&path, "One point", "x", "y", &single, log_log).unwrap();
            assert_png(&path);
        }

        let constant = vec![Curve {
            label: "constant".into(),
            points: (0..10).map(|i| (f64::from(i), 1e5)).collect(),
            style: Style::Line,
            point_labels: Vec::new(),
        }];
        let constant_path = dir.join("constant.png");
        line_plot(&constant_path, "Constant", "x", "p", &constant, false).unwrap();
        assert_png(&constant_path);
        clean_up(&dir);
    }

    #[test]
    fn particle_snapshots_are_written() {
        let dir = scratch_dir("snapshot");
        let fluid: Vec<_> = (0..400)
            .map(|i| {
                let (x, y) = ((i % 20) as f64 * 0.01, (i / 20) as f64 * 0.01);
                (x, y, 1000.0 * 9.81 * (0.2 - y))
            })
            .collect();
        let walls: Vec<_> = (0..30).map(|i| (i as f64 * 0.01 - 0.05, -0.02)).collect();
        let body = vec![vec![(0.05, 0.25), (0.15, 0.25), (0.10, 0.30)]];
        let path = dir.join("tank.png");
        particle_snapshot(
            &path,
            "t = 0.350 s",
            &fluid,
            "pressure (Pa)",
            None,
            &walls,
            &body,
            0.01,
        )
        .unwrap();
        assert_png(&path);
        clean_up(&dir);
    }

    #[test]
    fn degenerate_snapshots_are_written() {
        let dir = scratch_dir("snapshot-degenerate");
        let empty = dir.join("empty.png");
        particle_snapshot(&empty, "empty", &[], "p", None, &[], &[], 0.01).unwrap();
        assert_png(&empty);

        // Constant values, a single column of particles, a flat given range.
        let column: Vec<_> = (0..10).map(|i| (0.0, i as f64 * 0.1, 3.0)).collect();
        let constant = dir.join("constant.png");
        particle_snapshot(&constant, "constant", &column, "p", None, &[], &[], 0.1).unwrap();
        assert_png(&constant);
        let flat_range = dir.join("flat-range.png");
        particle_snapshot(
            &flat_range,
            "flat",
            &column,
            "p",
            Some((2.0, 2.0)),
            &[],
            &[],
            0.1,
        )
        .unwrap();
        assert_png(&flat_range);

        let untitled = dir.join("untitled.png");
        let line = vec![(0.0, 0.0, 1.0), (1.0, 0.0, 2.0)];
        particle_snapshot(
            &untitled,
            "",
            &line,
            "",
            Some((f64::NAN, 1.0)),
            &[],
            &[],
            -1.0,
        )
        .unwrap();
        assert_png(&untitled);

        let lone = dir.join("lone.png");
        let bad = [(1.0, 1.0, f64::NAN), (f64::NAN, 0.0, 1.0)];
        particle_snapshot(&lone, "lone", &bad, "p", None, &[], &[vec![]], f64::NAN).unwrap();
        assert_png(&lone);
        clean_up(&dir);
    }

    #[test]
    fn snapshot_axes_have_equal_scales() {
        for (w, h) in [(1.0, 0.5), (0.2, 3.0), (5.0, 0.01), (1.0, 1.0), (3.2, 1.8)] {
            let frame = SnapshotFrame::fit(Span { lo: 0.0, hi: w }, Span { lo: 0.0, hi: h });
            assert!((SNAP_HEIGHTS.0..=SNAP_HEIGHTS.1).contains(&frame.height));
            assert!(frame.x.width() >= w && frame.y.width() >= h);

            // Build the real chart in memory and measure its pixels per metre.
            let mut pixels = vec![0u8; (SNAP_WIDTH * frame.height * 3) as usize];
            let root = BitMapBackend::with_buffer(&mut pixels, (SNAP_WIDTH, frame.height))
                .into_drawing_area();
            let (_, chart_area, _) = SnapshotFrame::regions(&root);
            let chart = frame.particle_chart(&chart_area).unwrap();
            assert_eq!(chart.plotting_area().dim_in_pixel().1, frame.plot_height);
            let (x0, y0) = chart.backend_coord(&(frame.x.lo, frame.y.lo));
            let (x1, y1) = chart.backend_coord(&(frame.x.hi, frame.y.hi));
            let px_per_m_x = f64::from(x1 - x0) / frame.x.width();
            let px_per_m_y = f64::from(y0 - y1) / frame.y.width();
            assert!(
                (px_per_m_x / px_per_m_y - 1.0).abs() < 1e-3,
                "{w} x {h} m: {px_per_m_x} vs {px_per_m_y} px/m"
            );
            assert!((px_per_m_x / frame.px_per_m - 1.0).abs() < 1e-3);
        }
    }

    #[test]
    fn tick_labels_are_tidy() {
        let unit = linear_tick_formatter(
            Span {
                lo: -0.05,
                hi: 1.05,
            },
            10,
        );
        assert_eq!(unit(&0.5), "0.5");
        assert_eq!(unit(&-1e-17), "0.0");
        let pressure = linear_tick_formatter(Span { lo: 9e4, hi: 1.1e6 }, 10);
        assert_eq!(pressure(&1e6), "1.0e6");
        assert_eq!(pressure(&5e5), "0.5e6");
        assert_eq!(log_tick_label(&0.01), "0.01");
        assert_eq!(log_tick_label(&2e-5), "2e-5");
        let values = tick_values(Span { lo: 0.0, hi: 0.6 }, 8);
        assert_eq!(values.len(), 7);
    }

    #[test]
    fn failures_name_the_file() {
        let path = scratch_dir("errors").join("no-such-dir").join("plot.png");
        let err = line_plot(&path, "t", "x", "y", &[], false).unwrap_err();
        assert!(err.to_string().contains("plot.png"), "{err}");
        let not_png = scratch_dir("errors").join("plot.svg");
        assert!(particle_snapshot(&not_png, "t", &[], "p", None, &[], &[], 0.1).is_err());
        clean_up(&scratch_dir("errors"));
    }
}
