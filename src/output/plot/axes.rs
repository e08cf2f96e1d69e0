//! Axis ranges, tick positions and tick labels.

use super::DrawResult;

/// A closed interval `lo..=hi` of finite numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Span {
    pub(super) lo: f64,
    pub(super) hi: f64,
}

impl Span {
    /// The smallest span holding every finite value, or `None` if there are none.
    pub(super) fn covering(values: impl IntoIterator<Item = f64>) -> Option<Span> {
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

    pub(super) fn width(self) -> f64 {
        self.hi - self.lo
    }

    pub(super) fn centre(self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    /// Grows the span by `amount` on each side.
    pub(super) fn grown(self, amount: f64) -> Span {
        Span {
            lo: self.lo - amount,
            hi: self.hi + amount,
        }
    }

    /// A span of (next to) zero width becomes `±half_width` around its value.
    ///
    /// "Next to zero" is relative to the values' size: plotters cannot place ticks
    /// on an axis only a few floating-point steps wide.
    pub(super) fn unflattened(self, half_width: f64) -> Span {
        if self.width() > 1e-12 * self.lo.abs().max(self.hi.abs()) {
            self
        } else {
            self.grown(half_width)
        }
    }

    /// Linear-axis rule for a flat span: ±10% of the value, or ±1 around zero.
    pub(super) fn unflattened_linear(self) -> Span {
        let v = self.centre().abs();
        self.unflattened(if v > 0.0 { 0.1 * v } else { 1.0 })
    }

    /// Grows the span by `fraction` of its width on each side.
    pub(super) fn with_margin(self, fraction: f64) -> Span {
        self.grown(fraction * self.width())
    }

    /// The span of the same centre widened to `width` (never narrowed).
    pub(super) fn padded_to(self, width: f64) -> Span {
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
    pub(super) fn is_drawable(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite() && self.width().is_finite() && self.width() > 0.0
    }

    /// Position of `v` in the span, clamped to `0..=1`.
    pub(super) fn fraction_of(self, v: f64) -> f64 {
        ((v - self.lo) / self.width()).clamp(0.0, 1.0)
    }
}

/// Rejects axis ranges plotters cannot draw (e.g. data near `f64::MAX`).
pub(super) fn check_drawable(spans: &[Span]) -> DrawResult {
    if spans.iter().all(|s| s.is_drawable()) {
        Ok(())
    } else {
        Err("the data range is too large to plot".into())
    }
}

/// Turns a tick value into its label.
pub(super) type TickFormatter = dyn Fn(&f64) -> String;

/// Indices `k` of the multiples `k * step` that lie in `span`, first and last.
/// The tolerance keeps 0.6 / 0.1 = 5.9999... from dropping the tick at 0.6.
pub(super) fn tick_indices(span: Span, step: f64) -> (f64, f64) {
    (
        (span.lo / step - 1e-9).ceil(),
        (span.hi / step + 1e-9).floor(),
    )
}

/// The spacing plotters uses between ticks on a linear axis over `span` with at
/// most `max_ticks` ticks: the smallest 1, 2 or 5 times a power of ten that fits.
pub(super) fn tick_step(span: Span, max_ticks: usize) -> f64 {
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
pub(super) fn tick_values(span: Span, max_ticks: usize) -> Vec<f64> {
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
pub(super) fn linear_tick_formatter(span: Span, max_ticks: usize) -> impl Fn(&f64) -> String {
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
pub(super) fn log_tick_label(&v: &f64) -> String {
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

/// Ticks on a logarithmic axis over `span` (both ends positive), and the
/// labels' formatter: the densest of 1..9, 1-2-5 or 1 per decade that
/// gives at least three ticks and at most `max_ticks` (every k-th power of
/// ten over too many decades); a span too narrow for any (under about a
/// decade, e.g. errors of 26 to 31 mm) gets linear ticks, so every axis
/// carries numbers whatever its span.
pub(super) fn log_ticks(span: Span, max_ticks: usize) -> (Vec<f64>, Box<TickFormatter>) {
    let max_ticks = max_ticks.max(3);
    let (first, last) = (
        span.lo.log10().floor() as i32,
        span.hi.log10().ceil() as i32,
    );
    let inside = |v: &f64| *v >= span.lo * (1.0 - 1e-9) && *v <= span.hi * (1.0 + 1e-9);
    let per_decade = |mantissas: &[f64]| -> Vec<f64> {
        (first..=last)
            .flat_map(|d| mantissas.iter().map(move |m| m * 10f64.powi(d)))
            .filter(inside)
            .collect()
    };
    let powers = per_decade(&[1.0]);
    if powers.len() > max_ticks {
        let stride = powers.len().div_ceil(max_ticks) as i32;
        let kept = (first..=last)
            .filter(|d| d.rem_euclid(stride) == 0)
            .map(|d| 10f64.powi(d))
            .filter(inside)
            .collect();
        return (kept, Box::new(log_tick_label));
    }
    let ones = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    for mantissas in [&ones[..], &[1.0, 2.0, 5.0], &[1.0]] {
        let ticks = per_decade(mantissas);
        if (3..=max_ticks).contains(&ticks.len()) {
            return (ticks, Box::new(log_tick_label));
        }
    }
    let ticks = tick_values(span, max_ticks)
        .into_iter()
        .filter(|v| *v > 0.0 && inside(v))
        .collect();
    (ticks, Box::new(linear_tick_formatter(span, max_ticks)))
}

/// Most ticks on a vertical axis `height` pixels tall: about one per 45 px.
pub(super) fn vertical_ticks(height: u32) -> usize {
    (height / 45).clamp(3, 10) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// The labels of the ticks `log_ticks` puts on a span.
    fn log_labels(lo: f64, hi: f64, max: usize) -> Vec<String> {
        let (ticks, label) = log_ticks(Span { lo, hi }, max);
        for t in &ticks {
            assert!(
                *t >= lo * (1.0 - 1e-9) && *t <= hi * (1.0 + 1e-9),
                "{t} outside {lo}..{hi}"
            );
        }
        ticks.iter().map(label).collect()
    }

    #[test]
    fn log_axes_get_numbered_ticks_whatever_their_span() {
        // The headline chart: errors of 26-31 mm, wall times of 1.7-8.5 s.
        assert_eq!(
            log_labels(25.8, 31.3, 10),
            ["26", "27", "28", "29", "30", "31"]
        );
        assert_eq!(
            log_labels(1.6, 9.1, 10),
            ["2", "3", "4", "5", "6", "7", "8", "9"]
        );
        // A few decades: 1-2-5; many: powers of ten, thinned to fit.
        assert_eq!(
            log_labels(0.8e-3, 0.3, 10),
            ["0.001", "0.002", "0.005", "0.01", "0.02", "0.05", "0.1", "0.2"]
        );
        let wide = log_labels(1e-12, 1e6, 10);
        assert!((3..=10).contains(&wide.len()), "{wide:?}");
        assert_eq!(
            (
                wide.first().unwrap().as_str(),
                wide.last().unwrap().as_str()
            ),
            ("1e-12", "1e6")
        );
        // A sliver of a decade still gets distinct labels.
        let sliver = log_labels(1.2345, 1.2351, 10);
        assert!(sliver.len() >= 3, "{sliver:?}");
        let mut distinct = sliver.clone();
        distinct.dedup();
        assert_eq!(distinct, sliver);
    }
}
