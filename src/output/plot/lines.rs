//! Line charts: several labelled curves against one x axis, linear or
//! log-log.

use super::axes::{
    check_drawable, linear_tick_formatter, log_ticks, vertical_ticks, Span, TickFormatter,
};
use super::{draw_no_data, write_plot, Canvas, Curve, DrawResult, PlotError, Style, FONT};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::error::Error;
use std::path::Path;

/// Size of a line plot in pixels.
pub(super) const LINE_PLOT_SIZE: (u32, u32) = (1024, 720);
/// Maximum number of ticks on each axis of a line plot.
pub(super) const LINE_PLOT_TICKS: usize = 10;
/// Fraction of the data range added on each side of a line plot's axes.
pub(super) const AXIS_MARGIN: f64 = 0.05;

/// Colours given to the curves of a line plot, in order (then repeated):
/// twelve, so the headline sweep's ten variants each have their own.
pub(super) const CURVE_COLOURS: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(0, 0, 0),
    RGBColor(0, 0, 128),
    RGBColor(127, 127, 127),
];

/// An x-y plot (PNG, 1024x720) of several curves with a legend, axis labels and a title.
/// Axis ranges fit all finite points with a 5% margin; non-finite points are skipped;
/// an empty or all-non-finite input still writes a valid PNG with the title (and "no data").
/// `log_log`: both axes logarithmic (only positive points used). Every axis
/// carries numbered ticks, a log axis spanning less than a decade included.
///
/// Skipped points are simply left out, so a line joins their neighbours. The legend
/// sits in its own band below the chart, so it never covers data; curves with an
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
        let root = BitMapBackend::new(path, LINE_PLOT_SIZE).into_drawing_area();
        let text = AxisText {
            title,
            x_label,
            y_label,
        };
        draw_line_plot(&root, &text, curves, log_log)?;
        root.present()?;
        Ok(())
    })
}

/// Draws a line plot on `root` (see [`line_plot`]).
fn draw_line_plot(root: &Canvas, text: &AxisText, curves: &[Curve], log_log: bool) -> DrawResult {
    let usable: Vec<Drawable> = curves
        .iter()
        .map(|c| Drawable {
            points: usable_points(&c.points, log_log),
            bars: (c.bars.iter())
                .map(|&(x, lo, hi)| usable_points(&[(x, lo), (x, hi)], log_log))
                .filter(|ends| ends.len() == 2)
                .collect(),
        })
        .collect();
    root.fill(&WHITE)?;
    let all_points =
        || (usable.iter()).flat_map(|d| d.points.iter().chain(d.bars.iter().flatten()));
    let x_data = Span::covering(all_points().map(|p| p.0));
    let y_data = Span::covering(all_points().map(|p| p.1));
    let (Some(x), Some(y)) = (x_data, y_data) else {
        return draw_no_data(root, text.title, 28.0, 60);
    };
    let chart = legend_below(root, curves)?;
    let y_max_ticks = vertical_ticks(chart.dim_in_pixel().1);
    if log_log {
        let (x, y) = (log_axis_span(x), log_axis_span(y));
        check_drawable(&[x, y])?;
        let (x_ticks, x_format) = log_ticks(x, LINE_PLOT_TICKS);
        let (y_ticks, y_format) = log_ticks(y, y_max_ticks);
        let axes = (
            (x.lo..x.hi).log_scale().with_key_points(x_ticks),
            (y.lo..y.hi).log_scale().with_key_points(y_ticks),
        );
        draw_curves(&chart, text, curves, &usable, axes, (&x_format, &y_format))
    } else {
        let x = x.unflattened_linear().with_margin(AXIS_MARGIN);
        let y = y.unflattened_linear().with_margin(AXIS_MARGIN);
        check_drawable(&[x, y])?;
        // Plotters spaces linear ticks as `tick_step` does, at most
        // LINE_PLOT_TICKS of them.
        let x_format = linear_tick_formatter(x, LINE_PLOT_TICKS);
        let y_format = linear_tick_formatter(y, LINE_PLOT_TICKS);
        let axes = (x.lo..x.hi, y.lo..y.hi);
        draw_curves(&chart, text, curves, &usable, axes, (&x_format, &y_format))
    }
}

/// What of a curve can be drawn: its usable points, and its bars whose
/// two ends are usable (`usable_points`).
pub(super) struct Drawable {
    points: Vec<(f64, f64)>,
    bars: Vec<Vec<(f64, f64)>>,
}

/// Title and axis labels of a chart.
pub(super) struct AxisText<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
}

/// The points of a curve that can be drawn: finite, and positive on log axes.
pub(super) fn usable_points(points: &[(f64, f64)], log_log: bool) -> Vec<(f64, f64)> {
    points
        .iter()
        .copied()
        .filter(|&(x, y)| x.is_finite() && y.is_finite())
        .filter(|&(x, y)| !log_log || (x > 0.0 && y > 0.0))
        .collect()
}

/// Axis range for positive data on a log axis: the 5% margin (and the widening of
/// a single value to one decade) are applied to the logarithms.
pub(super) fn log_axis_span(data: Span) -> Span {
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

/// Height of one legend row (px) and the legend's font size.
const LEGEND_ROW: u32 = 26;
const LEGEND_FONT: f64 = 18.0;
/// Width of a legend entry's line sample and the gaps around it (px).
const LEGEND_SAMPLE: i32 = 28;
const LEGEND_GAP: i32 = 10;

/// Draws the legend of the labelled curves in a band at the bottom of
/// `root`, in as many columns as fit, and returns the area above it for
/// the chart (all of `root` when no curve has a label).
fn legend_below<'a>(root: &Canvas<'a>, curves: &[Curve]) -> Result<Canvas<'a>, Box<dyn Error>> {
    let entries: Vec<(usize, &Curve)> = curves
        .iter()
        .enumerate()
        .filter(|(_, c)| !c.label.is_empty())
        .collect();
    if entries.is_empty() {
        return Ok(root.clone());
    }
    let font = (FONT, LEGEND_FONT).into_font().color(&BLACK);
    let mut widest = 0;
    for (_, c) in &entries {
        widest = widest.max(root.estimate_text_size(&c.label, &font)?.0 as i32);
    }
    let (width, height) = root.dim_in_pixel();
    let column = LEGEND_SAMPLE + 2 * LEGEND_GAP + widest + 2 * LEGEND_GAP;
    let columns = ((width as i32 - 2 * LEGEND_GAP) / column).max(1) as usize;
    // The legend takes at most half the picture; entries beyond are
    // counted in a last one.
    let max_rows = ((height / 2) / LEGEND_ROW).max(1) as usize;
    let mut entries = entries;
    let mut more = 0;
    if entries.len() > max_rows * columns {
        let kept = max_rows * columns - 1;
        more = entries.len() - kept;
        entries.truncate(kept);
    }
    let rows = (entries.len() + usize::from(more > 0)).div_ceil(columns) as u32;
    let band = rows * LEGEND_ROW + 2 * LEGEND_GAP as u32;
    let (chart, legend) = root.split_vertically(height.saturating_sub(band));
    if more > 0 {
        let k = entries.len();
        let x = LEGEND_GAP + (k % columns) as i32 * column;
        let y = LEGEND_GAP + (k / columns) as i32 * LEGEND_ROW as i32 + LEGEND_ROW as i32 / 2;
        let style = font.clone().pos(Pos::new(HPos::Left, VPos::Center));
        legend.draw_text(&format!("and {more} more curves"), &style, (x, y))?;
    }
    for (k, (index, curve)) in entries.into_iter().enumerate() {
        let colour = CURVE_COLOURS[index % CURVE_COLOURS.len()];
        let x = LEGEND_GAP + (k % columns) as i32 * column;
        let y = LEGEND_GAP + (k / columns) as i32 * LEGEND_ROW as i32 + LEGEND_ROW as i32 / 2;
        let line = colour.stroke_width(2);
        let (a, b) = ((x, y), (x + LEGEND_SAMPLE, y));
        match curve.style {
            Style::Line => legend.draw(&PathElement::new(vec![a, b], line))?,
            Style::Dashed => {
                let third = LEGEND_SAMPLE / 3;
                legend.draw(&PathElement::new(vec![a, (x + third, y)], line))?;
                legend.draw(&PathElement::new(vec![(x + 2 * third, y), b], line))?;
            }
            Style::Markers => {
                legend.draw(&Circle::new((x + LEGEND_SAMPLE / 2, y), 4, colour.filled()))?
            }
            Style::LineMarkers => {
                legend.draw(&PathElement::new(vec![a, b], line))?;
                legend.draw(&Circle::new((x + LEGEND_SAMPLE / 2, y), 4, colour.filled()))?;
            }
        }
        let style = font.clone().pos(Pos::new(HPos::Left, VPos::Center));
        legend.draw_text(&curve.label, &style, (x + LEGEND_SAMPLE + LEGEND_GAP, y))?;
    }
    Ok(chart)
}

/// The largest title size from 26 down to 12 px at which `title` fits the
/// width of `root` (a long title is shrunk, never cut).
fn title_size(root: &Canvas, title: &str) -> Result<f64, Box<dyn Error>> {
    let width = root.dim_in_pixel().0.saturating_sub(40);
    for size in (12..=26).rev().step_by(2) {
        let font = (FONT, f64::from(size)).into_font().color(&BLACK);
        if root.estimate_text_size(title, &font)?.0 <= width {
            return Ok(f64::from(size));
        }
    }
    Ok(12.0)
}

/// Draws the chart frame, grid and curves of a line plot, each axis with
/// its own ticks (bound to the axis) and their labels' formatter.
///
/// Generic over the axis types so linear and logarithmic plots share one body.
pub(super) fn draw_curves<X, Y>(
    root: &Canvas,
    text: &AxisText,
    curves: &[Curve],
    usable: &[Drawable],
    axes: (X, Y),
    tick_labels: (&TickFormatter, &TickFormatter),
) -> DrawResult
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(root)
        .caption(text.title, (FONT, title_size(root, text.title)?))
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

    for (index, drawable) in usable.iter().enumerate() {
        let colour = CURVE_COLOURS[index % CURVE_COLOURS.len()];
        let line = colour.stroke_width(2);
        let points = drawable.points.iter().copied();
        match curves[index].style {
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
    }

    for (index, drawable) in usable.iter().enumerate() {
        let colour = CURVE_COLOURS[index % CURVE_COLOURS.len()];
        for ends in &drawable.bars {
            chart.draw_series(LineSeries::new(
                ends.iter().copied(),
                colour.stroke_width(2),
            ))?;
        }
    }

    // Point labels pair with the points only when none was skipped.
    for (index, (curve, drawable)) in curves.iter().zip(usable).enumerate() {
        let drawable = &drawable.points;
        if curve.point_labels.is_empty() || curve.point_labels.len() != drawable.len() {
            continue;
        }
        let colour = CURVE_COLOURS[index % CURVE_COLOURS.len()];
        let font = (FONT, 14).into_font().color(&colour);
        chart.draw_series(drawable.iter().zip(&curve.point_labels).map(|(&p, text)| {
            EmptyElement::at(p) + Text::new(text.clone(), (6, -18), font.clone())
        }))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::plot::testing::{assert_png, clean_up, scratch_dir};

    /// The sweep's variants are told apart by colour: no two of the
    /// palette's colours are the same.
    #[test]
    fn the_curve_colours_differ() {
        for (i, a) in CURVE_COLOURS.iter().enumerate() {
            for b in &CURVE_COLOURS[i + 1..] {
                assert_ne!(a, b);
            }
        }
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
                bars: Vec::new(),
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
                bars: Vec::new(),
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
            bars: Vec::new(),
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
            bars: Vec::new(),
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
            bars: Vec::new(),
        }];
        // More curves than the legend has room for: still a chart.
        let many: Vec<Curve> = (0..200)
            .map(|i| Curve {
                label: format!("a rather long label for curve number {i}"),
                points: vec![(0.0, f64::from(i)), (1.0, f64::from(i) + 1.0)],
                style: Style::Line,
                point_labels: Vec::new(),
                bars: Vec::new(),
            })
            .collect();
        let many_path = dir.join("many.png");
        line_plot(&many_path, "Many", "x", "y", &many, false).unwrap();
        assert_png(&many_path);

        let constant_path = dir.join("constant.png");
        line_plot(&constant_path, "Constant", "x", "p", &constant, false).unwrap();
        assert_png(&constant_path);
        clean_up(&dir);
    }
}
