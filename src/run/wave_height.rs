//! A progressive wave's height against theory (`compare_wave_height`):
//! the mean zero-up-crossing height of a series column in a time window,
//! the error entry and the comparison plot.
//!
//! Over the samples with `from` <= t <= `to`, the mean level m is the
//! average of the samples between the first and the last upward crossing
//! of their plain average (whole waves only, so a part-wave at either end
//! does not bias it); the upward crossings of m cut the window into
//! waves, each wave's height is its largest sample minus its smallest,
//! and the measured height is the mean of those heights. The crest and
//! trough are samples, not interpolated: at 50 samples a period a peak
//! is read low by at most 1 - cos(pi / 50), 0.2 %.

use super::frequency::{column_plot, up_crossings};
use crate::error::Error;
use crate::output::plot;
use crate::output::summary::ErrorEntry;
use crate::scene::{Scene, WaveHeightCheck};
use std::path::Path;

/// What `analyse` measures.
#[derive(Clone, Debug, PartialEq)]
pub struct WaveHeights {
    /// The mean of the zero-up-crossing heights (m).
    pub mean_height: f64,
    /// Each whole wave's height, in order.
    pub heights: Vec<f64>,
    /// The mean level the crossings are taken of.
    pub mean: f64,
    /// The times of the first and last upward crossing.
    pub span: (f64, f64),
}

/// The waves of `points` (t, value) with `from` <= t <= `to`; `None`
/// without one whole wave there.
pub fn analyse(points: &[(f64, f64)], from: f64, to: f64) -> Option<WaveHeights> {
    let p: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|q| q.0 >= from && q.0 <= to)
        .collect();
    if p.len() < 4 {
        return None;
    }
    let average = |q: &[(f64, f64)]| q.iter().map(|v| v.1).sum::<f64>() / q.len() as f64;
    let first = up_crossings(&p, average(&p));
    if first.len() < 2 {
        return None;
    }
    let m = average(&p[first[0].0 + 1..=first[first.len() - 1].0]);
    let ups = up_crossings(&p, m);
    if ups.len() < 2 {
        return None;
    }
    // Wave j runs from the sample after crossing j to the sample before
    // crossing j + 1 (inclusive of the sample at or above m there).
    let heights: Vec<f64> = ups
        .windows(2)
        .map(|w| {
            let wave = &p[w[0].0 + 1..=w[1].0];
            let hi = wave.iter().map(|q| q.1).fold(f64::MIN, f64::max);
            let lo = wave.iter().map(|q| q.1).fold(f64::MAX, f64::min);
            hi - lo
        })
        .collect();
    Some(WaveHeights {
        mean_height: heights.iter().sum::<f64>() / heights.len() as f64,
        heights,
        mean: m,
        span: (ups[0].1, ups[ups.len() - 1].1),
    })
}

/// The error entry of one check: measured over theory, minus one.
fn entry(c: &WaveHeightCheck, w: &WaveHeights) -> ErrorEntry {
    ErrorEntry::relative(
        &c.reference,
        &c.column,
        &c.quantity,
        w.mean_height,
        c.theory_m,
        w.heights.len(),
    )
}

/// Every wave-height check of the scene: its error entry (none where the
/// run did not reach `to` or the window holds no whole wave) and
/// `compare_<column>.png`, the column against the theoretical crest and
/// trough, the measured mean level plus and minus half the theoretical
/// height, over the window.
pub(super) fn check(
    scene: &Scene,
    column: super::Columns,
    dir: &Path,
    outputs: &mut Vec<String>,
) -> Result<Vec<ErrorEntry>, Error> {
    let mut errors = Vec::new();
    for c in &scene.wave_height_checks {
        let Some(points) = column(&c.column) else {
            continue;
        };
        let reached = points.last().is_some_and(|q| q.0 >= c.to * (1.0 - 1e-12));
        let w = analyse(&points, c.from, c.to).filter(|_| reached);
        let mut curves = vec![plot::Curve {
            label: format!("{} (this run)", c.column),
            points: points.clone(),
            style: plot::Style::Line,
            point_labels: Vec::new(),
            bars: Vec::new(),
        }];
        let mean = w.as_ref().map_or(0.0, |w| w.mean);
        for (side, sign) in [("crest", 1.0), ("trough", -1.0)] {
            let level = mean + sign * 0.5 * c.theory_m;
            curves.push(plot::Curve {
                label: format!(
                    "{} {side}, H = {:.4} m (window {} to {} s)",
                    c.reference, c.theory_m, c.from, c.to
                ),
                points: vec![(c.from, level), (c.to, level)],
                style: plot::Style::Line,
                point_labels: Vec::new(),
                bars: Vec::new(),
            });
        }
        if let Some(w) = &w {
            errors.push(entry(c, w));
            curves[0].label = format!(
                "{} (this run, mean height {:.4} m over {} waves)",
                c.column,
                w.mean_height,
                w.heights.len()
            );
        }
        outputs.push(column_plot(scene, &c.column, &c.reference, &curves, dir)?);
    }
    Ok(errors)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sampled cosine on a level, with a bound second harmonic (which
    /// leaves crest-to-trough heights alone), gives back its height; a
    /// window shorter than a wave gives none.
    #[test]
    fn a_wave_train_is_measured() {
        let (h, period) = (0.03, 1.15);
        let w = 2.0 * std::f64::consts::PI / period;
        let points: Vec<(f64, f64)> = (0..4000)
            .map(|i| {
                let t = i as f64 * 0.002;
                let phase = w * t + 0.3;
                (
                    t,
                    0.01 + 0.5 * h * phase.cos() + 0.002 * (2.0 * phase).cos(),
                )
            })
            .collect();
        let m = analyse(&points, 2.0, 6.6).unwrap();
        assert!((m.mean_height / h - 1.0).abs() < 1e-3, "{m:?}");
        assert_eq!(m.heights.len(), 3, "{m:?}");
        assert!((m.mean - 0.01).abs() < 1e-3, "{m:?}");
        assert!(analyse(&points, 2.0, 2.0 + 0.9 * period).is_none());
    }
}
