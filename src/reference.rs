//! Reference data: loading the digitized experiments of `reference_data/`
//! and measuring a run's distance from them.
//!
//! A reference file is a CSV whose first lines are `#` comments (the
//! source), then a header, then numbers. A comparison maps the file's
//! columns to the run's axes: t = t_scale T + t_offset, value = value_scale V.

use crate::scene::Comparison;
use std::fmt;
use std::path::{Path, PathBuf};

/// A reference curve on the run's axes (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// The file stem, used as the dataset's name in reports.
    pub name: String,
    pub file: PathBuf,
    /// (t, value) in SI units, in file order.
    pub points: Vec<(f64, f64)>,
    /// The file's `#` lines (its source).
    pub source: String,
}

/// Why a reference file could not be used.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceError {
    pub file: PathBuf,
    pub line: Option<usize>,
    pub message: String,
}

impl fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "reference file {}", self.file.display())?;
        if let Some(l) = self.line {
            write!(f, " line {l}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for ReferenceError {}

/// Error of a run against one reference dataset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// Root mean square of run - reference over the points compared.
    pub rms: f64,
    /// Largest |run - reference|.
    pub max_abs: f64,
    /// How many reference points lay inside the run's time span.
    pub points: usize,
}

impl Reference {
    /// Loads the file a comparison names and maps it to the run's axes.
    pub fn load(c: &Comparison) -> Result<Reference, ReferenceError> {
        let err = |line: Option<usize>, message: String| ReferenceError {
            file: c.file.clone(),
            line,
            message,
        };
        let text = std::fs::read_to_string(&c.file).map_err(|e| {
            err(
                None,
                format!("cannot be read ({e}); the path is relative to the scene script's folder"),
            )
        })?;
        let mut source = String::new();
        let mut body_start = 0;
        for (i, l) in text.lines().enumerate() {
            if let Some(comment) = l.strip_prefix('#') {
                source.push_str(comment.trim());
                source.push('\n');
            } else {
                body_start = i;
                break;
            }
        }
        let body: String = text.lines().skip(body_start).collect::<Vec<_>>().join("\n");
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(body.as_bytes());
        let headers = reader
            .headers()
            .map_err(|e| err(Some(body_start + 1), format!("bad header: {e}")))?
            .clone();
        let column = |name: &str| -> Result<usize, ReferenceError> {
            headers.iter().position(|h| h == name).ok_or_else(|| {
                err(
                    Some(body_start + 1),
                    format!(
                        "has no column \"{name}\" (columns: {})",
                        headers.iter().collect::<Vec<_>>().join(", ")
                    ),
                )
            })
        };
        let (ti, vi) = (column(&c.t_column)?, column(&c.value_column)?);
        let mut raw = Vec::new();
        for (k, record) in reader.records().enumerate() {
            let line = body_start + k + 2;
            let record = record.map_err(|e| err(Some(line), e.to_string()))?;
            let parse = |i: usize| -> Result<f64, ReferenceError> {
                let s = record.get(i).unwrap_or("");
                s.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| err(Some(line), format!("\"{s}\" is not a number")))
            };
            raw.push((parse(ti)?, parse(vi)?));
        }
        if raw.is_empty() {
            return Err(err(None, "holds no data rows".into()));
        }
        for &t in &c.exclude {
            if !raw
                .iter()
                .any(|p| (p.0 - t).abs() <= 1e-9 * t.abs().max(1.0))
            {
                return Err(err(
                    None,
                    format!("has no row at {} = {t} to exclude", c.t_column),
                ));
            }
        }
        let points = raw
            .iter()
            .filter(|p| {
                !c.exclude
                    .iter()
                    .any(|&t| (p.0 - t).abs() <= 1e-9 * t.abs().max(1.0))
            })
            .map(|&(t, v)| (c.t_scale * t + c.t_offset, c.value_scale * v))
            .collect();
        Ok(Reference {
            name: c.name.clone().unwrap_or_else(|| stem(&c.file)),
            file: c.file.clone(),
            points,
            source,
        })
    }

    /// The run against this reference point by point: the run's series
    /// (t, value), linearly interpolated at every reference time inside
    /// its span (non-finite samples left out), in file order.
    pub fn pointwise(&self, run: &[(f64, f64)]) -> Vec<PointError> {
        let finite = finite(run);
        let (Some(first), Some(last)) = (finite.first(), finite.last()) else {
            return Vec::new();
        };
        let span = first.0..=last.0;
        (self.points.iter())
            .filter(|(t, _)| span.contains(t))
            .map(|&(t, reference)| PointError {
                t,
                reference,
                run: interpolate(&finite, t),
            })
            .collect()
    }

    /// Whether `run` reaches every point of the reference up to `t_end`:
    /// none lies after its last finite value and at or before `t_end`. A
    /// run that stopped early has then met every point a whole run would
    /// have, and its error is the error of the run as far as the
    /// reference goes.
    pub fn met_up_to(&self, run: &[(f64, f64)], t_end: f64) -> bool {
        let last = finite(run).last().map_or(f64::NEG_INFINITY, |p| p.0);
        !(self.points.iter()).any(|&(t, _)| t > last && t <= t_end)
    }
}

/// The points of a run whose time and value are both finite.
fn finite(run: &[(f64, f64)]) -> Vec<(f64, f64)> {
    (run.iter().copied())
        .filter(|(t, v)| t.is_finite() && v.is_finite())
        .collect()
}

impl Metrics {
    /// The error over the points of `Reference::pointwise`; `None` when
    /// no reference point lay inside the run's span.
    pub fn of(points: &[PointError]) -> Option<Metrics> {
        let sum2: f64 = (points.iter())
            .map(|p| p.difference() * p.difference())
            .sum();
        let max_abs = (points.iter()).fold(0.0f64, |m, p| m.max(p.difference().abs()));
        (!points.is_empty()).then(|| Metrics {
            rms: (sum2 / points.len() as f64).sqrt(),
            max_abs,
            points: points.len(),
        })
    }
}

/// One reference point and the run there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointError {
    /// The reference point's time on the run's axis (s).
    pub t: f64,
    /// The reference value (SI).
    pub reference: f64,
    /// The run's value at t, interpolated linearly in its series.
    pub run: f64,
}

impl PointError {
    /// run - reference.
    pub fn difference(&self) -> f64 {
        self.run - self.reference
    }
}

/// Linear interpolation in a series sorted by t (clamped at its ends).
pub fn interpolate(series: &[(f64, f64)], t: f64) -> f64 {
    let i = series.partition_point(|p| p.0 < t);
    if i == 0 {
        return series[0].1;
    }
    if i >= series.len() {
        return series[series.len() - 1].1;
    }
    let (t0, v0) = series[i - 1];
    let (t1, v1) = series[i];
    if t1 == t0 {
        return v1;
    }
    v0 + (v1 - v0) * (t - t0) / (t1 - t0)
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}
