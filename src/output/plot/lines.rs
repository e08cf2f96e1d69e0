//! Line charts: several labelled curves against one x axis, linear or
//! log-log.

use super::axes::{check_drawable, linear_tick_formatter, log_tick_label, Span, TickFormatter};
use super::{draw_no_data, write_plot, Canvas, Curve, DrawResult, PlotError, Style, FONT};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use std::path::Path;

/// Size of a line plot in pixels.
pub(super) const LINE_PLOT_SIZE: (u32, u32) = (1024, 720);
/// Maximum number of ticks on each axis of a line plot.
pub(super) const LINE_PLOT_TICKS: usize = 10;
/// Fraction of the data range added on each side of a line plot's axes.
pub(super) const AXIS_MARGIN: f64 = 0.05;

/// Colours given to the curves of a line plot, in order (then repeated).
pub(super) const CURVE_COLOURS: [RGBColor; 8] = [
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

/// Position of `v` within a log-axis span, clamped to `0..=1`.
pub(super) fn log_fraction(span: Span, v: f64) -> f64 {
    ((v / span.lo).log10() / (span.hi / span.lo).log10()).clamp(0.0, 1.0)
}

/// The legend corner that covers the fewest data points. `to_unit` maps a data
/// point to its position in the chart as fractions `(0..=1, 0..=1)` of the axes.
pub(super) fn quietest_corner(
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
pub(super) fn draw_curves<X, Y>(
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::plot::testing::{assert_png, clean_up, scratch_dir};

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
}
