//! The colour map of particle pictures and its colour bar.

use super::axes::{linear_tick_formatter, tick_values, vertical_ticks, Span};
use super::particles::SNAP_MARGIN;
use super::{Canvas, DrawResult, FONT};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A continuous colour map, tabulated for fast lookup.
pub(super) struct ColourMap {
    pub(super) table: Vec<RGBColor>,
}

impl ColourMap {
    /// Matplotlib's viridis (dark blue → green → yellow), sampled at nine points
    /// and interpolated linearly into 256 entries.
    pub(super) fn viridis() -> ColourMap {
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
    pub(super) fn at(&self, t: f64) -> RGBColor {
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
pub(super) fn draw_colour_bar(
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
