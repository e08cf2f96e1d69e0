//! A free oscillation against its theoretical frequency
//! (`compare_frequency`): the measured frequency and damping of a series
//! column, the error entry and the comparison plot.
//!
//! Over the samples from `from` on, the mean level m is the average
//! between the first and the last upward crossing of the plain average;
//! the upward crossings of m (linearly interpolated) give the frequency,
//! f = (n - 1) / (t_n - t_1) over n crossings; the crests between them
//! (the largest sample of each cycle) give the decay rate sigma, the
//! least-squares slope of ln(crest - m) against time, and the damping
//! ratio zeta = sigma / (2 pi f).

use crate::error::Error;
use crate::output::plot;
use crate::output::summary::ErrorEntry;
use crate::scene::{FrequencyCheck, Scene};
use std::path::Path;

/// What `analyse` measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oscillation {
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    /// Whole periods between the first and last crossing.
    pub periods: usize,
    pub mean: f64,
    /// The first crest: its time and height above the mean.
    pub first_crest: (f64, f64),
    /// The decay rate sigma (1/s).
    pub decay: f64,
}

/// The upward crossings of the level m: (index of the sample before,
/// linearly interpolated time).
pub(super) fn up_crossings(points: &[(f64, f64)], m: f64) -> Vec<(usize, f64)> {
    points
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].1 < m && w[1].1 >= m)
        .map(|(i, w)| {
            let s = (m - w[0].1) / (w[1].1 - w[0].1);
            (i, w[0].0 + s * (w[1].0 - w[0].0))
        })
        .collect()
}

/// The oscillation of `points` (t, value) from `from` on; `None` with
/// fewer than two whole periods.
pub fn analyse(points: &[(f64, f64)], from: f64) -> Option<Oscillation> {
    let p: Vec<(f64, f64)> = points.iter().copied().filter(|q| q.0 >= from).collect();
    if p.len() < 4 {
        return None;
    }
    let average = |q: &[(f64, f64)]| q.iter().map(|v| v.1).sum::<f64>() / q.len() as f64;
    let first = up_crossings(&p, average(&p));
    if first.len() < 3 {
        return None;
    }
    let m = average(&p[first[0].0..=first[first.len() - 1].0]);
    let ups = up_crossings(&p, m);
    if ups.len() < 3 {
        return None;
    }
    let n = ups.len();
    let frequency_hz = (n - 1) as f64 / (ups[n - 1].1 - ups[0].1);
    let crests: Vec<(f64, f64)> = ups
        .windows(2)
        .filter_map(|w| {
            p[w[0].0..=w[1].0]
                .iter()
                .copied()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(t, v)| (t, v - m))
        })
        .filter(|c| c.1 > 0.0)
        .collect();
    let decay = if crests.len() >= 2 {
        let k = crests.len() as f64;
        let (st, sl) = crests
            .iter()
            .fold((0.0, 0.0), |(a, b), c| (a + c.0, b + c.1.ln()));
        let (mt, ml) = (st / k, sl / k);
        let (num, den) = crests.iter().fold((0.0, 0.0), |(a, b), c| {
            (a + (c.0 - mt) * (c.1.ln() - ml), b + (c.0 - mt).powi(2))
        });
        -num / den
    } else {
        0.0
    };
    Some(Oscillation {
        frequency_hz,
        damping_ratio: decay / (2.0 * std::f64::consts::PI * frequency_hz),
        periods: n - 1,
        mean: m,
        first_crest: crests.first().copied().unwrap_or((ups[0].1, 0.0)),
        decay,
    })
}

/// The error entry of one check: measured over theory, minus one.
fn entry(c: &FrequencyCheck, o: &Oscillation) -> ErrorEntry {
    ErrorEntry {
        damping_ratio: Some(o.damping_ratio),
        ..ErrorEntry::relative(
            &c.reference,
            &c.column,
            &c.quantity,
            o.frequency_hz,
            c.theory_hz,
            o.periods,
        )
    }
}

/// Every frequency check of the scene: its error entry (none where the
/// column oscillates less than two periods) and `compare_<column>.png`,
/// the column against the theoretical oscillation started at its first
/// crest with the measured decay.
pub(super) fn check(
    scene: &Scene,
    column: super::Columns,
    dir: &Path,
    outputs: &mut Vec<String>,
) -> Result<Vec<ErrorEntry>, Error> {
    let mut errors = Vec::new();
    for c in &scene.frequency_checks {
        let Some(points) = column(&c.column) else {
            continue;
        };
        let o = analyse(&points, c.from);
        let mut curves = vec![plot::Curve {
            label: format!("{} (this run)", c.column),
            points: points.clone(),
            style: plot::Style::Line,
            point_labels: Vec::new(),
            bars: Vec::new(),
        }];
        if let Some(o) = &o {
            errors.push(entry(c, o));
            let (tc, a) = o.first_crest;
            let w = 2.0 * std::f64::consts::PI * c.theory_hz;
            let theory = points
                .iter()
                .filter(|q| q.0 >= tc)
                .map(|q| {
                    let s = q.0 - tc;
                    (q.0, o.mean + a * (-o.decay * s).exp() * (w * s).cos())
                })
                .collect();
            curves.push(plot::Curve {
                label: format!(
                    "{} at {:.4} Hz (measured {:.4} Hz, damping ratio {:.4})",
                    c.reference, c.theory_hz, o.frequency_hz, o.damping_ratio
                ),
                points: theory,
                style: plot::Style::Line,
                point_labels: Vec::new(),
                bars: Vec::new(),
            });
        }
        outputs.push(column_plot(scene, &c.column, &c.reference, &curves, dir)?);
    }
    Ok(errors)
}

/// `compare_<column>.png` in `dir`: a series column against a theory
/// (`compare_frequency`, `compare_wave_height`). Returns the file's name.
pub(super) fn column_plot(
    scene: &Scene,
    column: &str,
    reference: &str,
    curves: &[plot::Curve],
    dir: &Path,
) -> Result<String, Error> {
    let name = format!("compare_{column}.png");
    plot::line_plot(
        &dir.join(&name),
        &format!("{}: {column} against {reference}", scene.name),
        "t (s)",
        column,
        curves,
        false,
    )
    .map_err(|e| Error::Output(e.to_string()))?;
    Ok(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sampled damped cosine gives back its frequency and damping ratio.
    #[test]
    fn a_damped_cosine_is_measured() {
        let (f, zeta) = (0.8461, 0.01);
        let w = 2.0 * std::f64::consts::PI * f;
        let points: Vec<(f64, f64)> = (0..4000)
            .map(|i| {
                let t = i as f64 * 0.0025;
                (t, 0.3 + 0.02 * (-zeta * w * t).exp() * (w * t + 0.4).cos())
            })
            .collect();
        let o = analyse(&points, 0.5).unwrap();
        assert!((o.frequency_hz / f - 1.0).abs() < 1e-3, "{o:?}");
        assert!((o.damping_ratio / zeta - 1.0).abs() < 0.05, "{o:?}");
        assert!(o.periods >= 6);
    }
}
