//! Particle pictures: fluid dots coloured by a field, walls grey, body
//! outlines black, on axes of equal scale.

use super::axes::{check_drawable, linear_tick_formatter, vertical_ticks, Span};
use super::colour::{draw_colour_bar, ColourMap};
use super::{draw_centred_text, draw_no_data, write_plot, Canvas, DrawResult, PlotError, FONT};
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::error::Error;
use std::path::Path;

/// Total image width of a snapshot.
pub(super) const SNAP_WIDTH: u32 = 1200;
/// Allowed total image heights of a snapshot.
pub(super) const SNAP_HEIGHTS: (u32, u32) = (300, 1200);
/// Height of the title strip at the top.
pub(super) const SNAP_TITLE_HEIGHT: u32 = 50;
/// Width of the strip on the right holding the colour bar and its labels.
pub(super) const SNAP_BAR_STRIP: u32 = 170;
/// Margin around the particle chart.
pub(super) const SNAP_MARGIN: u32 = 15;
/// Height of the x-axis label area below the particle chart.
pub(super) const SNAP_X_LABELS: u32 = 55;
/// Width of the y-axis label area left of the particle chart.
pub(super) const SNAP_Y_LABELS: u32 = 85;
/// Most ticks on the x axis of a snapshot.
pub(super) const SNAP_X_TICKS: usize = 8;
/// Largest dot radius in pixels, whatever the particle spacing.
pub(super) const MAX_DOT_RADIUS: f64 = 40.0;
/// Wall particle colour.
pub(super) const WALL_GREY: RGBColor = RGBColor(150, 150, 150);
/// Colour of particles whose value is NaN or infinite.
pub(super) const BAD_VALUE: RGBColor = RGBColor(255, 0, 255);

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
///
/// The points are taken as iterators (walked once for the extent, once for
/// the values' span and once to draw), so a caller need not copy its
/// particles into a list first.
#[allow(clippy::too_many_arguments)]
pub fn particle_snapshot<C, G>(
    path: &Path,
    title: &str,
    coloured: C,
    value_label: &str,
    range: Option<(f64, f64)>,
    grey: G,
    outlines: &[Vec<(f64, f64)>],
    dot_spacing: f64,
) -> Result<(), PlotError>
where
    C: IntoIterator<Item = (f64, f64, f64)> + Clone,
    G: IntoIterator<Item = (f64, f64)> + Clone,
{
    write_plot(path, || {
        let spacing = if dot_spacing.is_finite() && dot_spacing > 0.0 {
            dot_spacing
        } else {
            0.0
        };
        let Some((x, y)) = particle_extent(coloured.clone(), grey.clone(), outlines, spacing)
        else {
            let root = BitMapBackend::new(path, (SNAP_WIDTH, 600)).into_drawing_area();
            root.fill(&WHITE)?;
            draw_no_data(&root, title, 26.0, SNAP_TITLE_HEIGHT)?;
            root.present()?;
            return Ok(());
        };
        check_drawable(&[x, y])?;
        let frame = SnapshotFrame::fit(x, y);
        let values = value_span(coloured.clone(), range);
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
        let walls = (grey.clone().into_iter())
            .filter(finite_xy)
            .map(|p| (p, WALL_GREY));
        dot.draw_all(&mut chart, walls)?;
        let fluid = (coloured.clone().into_iter())
            .filter(|(x, y, _)| finite_xy(&(*x, *y)))
            .map(|(x, y, value)| {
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
pub(super) fn particle_extent(
    coloured: impl IntoIterator<Item = (f64, f64, f64)> + Clone,
    grey: impl IntoIterator<Item = (f64, f64)> + Clone,
    outlines: &[Vec<(f64, f64)>],
    spacing: f64,
) -> Option<(Span, Span)> {
    let positions = || {
        (coloured.clone().into_iter())
            .map(|(x, y, _)| (x, y))
            .chain(grey.clone())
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
pub(super) fn value_span(
    coloured: impl IntoIterator<Item = (f64, f64, f64)>,
    range: Option<(f64, f64)>,
) -> Option<Span> {
    let given = range
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| Span {
            lo: a.min(b),
            hi: a.max(b),
        });
    given
        .or_else(|| {
            // Only particles that are actually drawn count.
            let drawn = (coloured.into_iter()).filter(|p| p.0.is_finite() && p.1.is_finite());
            Span::covering(drawn.map(|p| p.2))
        })
        .map(Span::unflattened_linear)
}

/// Image height and axis ranges of a snapshot with equal metres-per-pixel on both axes.
pub(super) struct SnapshotFrame {
    /// Total image height.
    pub(super) height: u32,
    /// Height of the plotting area inside the axes.
    pub(super) plot_height: u32,
    pub(super) x: Span,
    pub(super) y: Span,
    pub(super) px_per_m: f64,
}

impl SnapshotFrame {
    /// Chooses the image height for the data's aspect ratio and pads the axis
    /// ranges so both have the same scale.
    pub(super) fn fit(x: Span, y: Span) -> SnapshotFrame {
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
    pub(super) fn regions<'a>(root: &Canvas<'a>) -> (Canvas<'a>, Canvas<'a>, Canvas<'a>) {
        let (title_strip, body) = root.split_vertically(SNAP_TITLE_HEIGHT);
        let (chart_area, bar_area) = body.split_horizontally(SNAP_WIDTH - SNAP_BAR_STRIP);
        (title_strip, chart_area, bar_area)
    }

    /// The particle chart (axes not yet drawn) on the area from [`Self::regions`];
    /// its plotting area is exactly the size [`Self::fit`] planned for.
    pub(super) fn particle_chart<'a, 'b>(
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
pub(super) type ParticleChart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// How particles are marked, chosen from their spacing in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Dot {
    /// A filled square `side` pixels wide: at a few pixels it looks like a dot and,
    /// unlike a tiny circle, tiles a particle lattice without gaps.
    Square { side: i32 },
    /// A filled circle of the given pixel radius.
    Disc { radius: u32 },
}

impl Dot {
    /// A dot about `diameter` pixels across (neighbouring particles touch), at
    /// least 2 px (radius 1 px) and at most `2 * MAX_DOT_RADIUS`.
    pub(super) fn for_diameter(diameter: f64) -> Dot {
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
    pub(super) fn draw_all(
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::plot::testing::{assert_png, clean_up, scratch_dir};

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
            fluid.iter().copied(),
            "pressure (Pa)",
            None,
            walls.iter().copied(),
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
        particle_snapshot(
            &empty,
            "empty",
            std::iter::empty(),
            "p",
            None,
            std::iter::empty(),
            &[],
            0.01,
        )
        .unwrap();
        assert_png(&empty);

        // Constant values, a single column of particles, a flat given range.
        let column: Vec<_> = (0..10).map(|i| (0.0, i as f64 * 0.1, 3.0)).collect();
        let constant = dir.join("constant.png");
        let column = || column.iter().copied();
        particle_snapshot(
            &constant,
            "constant",
            column(),
            "p",
            None,
            std::iter::empty(),
            &[],
            0.1,
        )
        .unwrap();
        assert_png(&constant);
        let flat_range = dir.join("flat-range.png");
        particle_snapshot(
            &flat_range,
            "flat",
            column(),
            "p",
            Some((2.0, 2.0)),
            std::iter::empty(),
            &[],
            0.1,
        )
        .unwrap();
        assert_png(&flat_range);

        let untitled = dir.join("untitled.png");
        let line = [(0.0, 0.0, 1.0), (1.0, 0.0, 2.0)];
        particle_snapshot(
            &untitled,
            "",
            line.iter().copied(),
            "",
            Some((f64::NAN, 1.0)),
            std::iter::empty(),
            &[],
            -1.0,
        )
        .unwrap();
        assert_png(&untitled);

        let lone = dir.join("lone.png");
        let bad = [(1.0, 1.0, f64::NAN), (f64::NAN, 0.0, 1.0)];
        let bad = bad.iter().copied();
        particle_snapshot(
            &lone,
            "lone",
            bad,
            "p",
            None,
            std::iter::empty(),
            &[vec![]],
            f64::NAN,
        )
        .unwrap();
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
}
