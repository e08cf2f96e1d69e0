//! The `plot` job: several finished runs of one scene (NS and LANS, two
//! resolutions ...) drawn on one set of comparison plots, with their errors
//! against the scene's reference data side by side.
//!
//! Each run folder holds the `summary.json` and `series.csv` that `run`
//! wrote. The scene script named in the first summary is loaded again with
//! that run's parameters, for its reference datasets and plot axes.

use crate::error::{Error, InputError};
use crate::output::series;
use crate::output::summary::ErrorEntry;
use crate::run::{comparison_errors, comparison_plots, Columns};
use crate::scene::{self, params::Overrides};
use std::path::{Path, PathBuf};

/// One finished run, read back from its folder.
pub struct FinishedRun {
    pub dir: PathBuf,
    /// The legend entry: the model label and the resolution.
    pub label: String,
    pub scene_file: PathBuf,
    pub overrides: Overrides,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl FinishedRun {
    pub fn read(dir: &Path) -> Result<Self, Error> {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path).map_err(|e| {
            Error::Input(
                InputError::new(&path, format!("cannot read it: {e}"))
                    .hint("give a folder that `splashdown run` wrote"),
            )
        })?;
        let bad = |what: &str| {
            Error::Input(InputError::new(
                &path,
                format!("not a splashdown summary: {what}"),
            ))
        };
        let summary: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| bad(&e.to_string()))?;
        let scene_file = summary["scene_file"]
            .as_str()
            .ok_or_else(|| bad("no `scene_file`"))?;
        let mut overrides = Overrides::new();
        if let Some(params) = summary["params"].as_object() {
            for (name, value) in params {
                let text = match value {
                    serde_json::Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                overrides.insert(name.clone(), text);
            }
        }
        let model = summary["model"].as_str().unwrap_or("ns");
        let dx = summary["dx"].as_f64().unwrap_or(f64::NAN);
        let (columns, rows) = series::read(&dir.join("series.csv"))?;
        Ok(FinishedRun {
            dir: dir.to_path_buf(),
            label: format!("{model}, dx = {} mm", dx * 1000.0),
            scene_file: PathBuf::from(scene_file),
            overrides,
            columns,
            rows,
        })
    }

    /// The (t, value) pairs of one series column.
    pub fn column(&self, name: &str) -> Option<Vec<(f64, f64)>> {
        series::column(&self.columns, &self.rows, name)
    }
}

/// Draws the runs in `dirs` on one comparison plot per compared quantity
/// in `out`, and returns each run's errors against the reference data.
pub fn plot(dirs: &[PathBuf], out: &Path) -> Result<Vec<(FinishedRun, Vec<ErrorEntry>)>, Error> {
    let runs = dirs
        .iter()
        .map(|d| FinishedRun::read(d))
        .collect::<Result<Vec<_>, _>>()?;
    let Some(first) = runs.first() else {
        return Err(Error::Output("plot: give at least one run folder".into()));
    };
    let scene = scene::load(&first.scene_file, &first.overrides)?;
    std::fs::create_dir_all(out).map_err(|e| Error::folder(out, e))?;
    let columns: Vec<_> = runs.iter().map(|r| move |q: &str| r.column(q)).collect();
    let labelled: Vec<(String, Columns)> = runs
        .iter()
        .zip(&columns)
        .map(|(r, c)| (r.label.clone(), c as Columns))
        .collect();
    comparison_plots(&scene, &labelled, out)?;
    let mut result = Vec::new();
    for column in &columns {
        result.push(comparison_errors(&scene, column)?);
    }
    Ok(runs.into_iter().zip(result).collect())
}

/// `plot DIR`: redraws the plots of one folder in place, from its CSV
/// files. A sweep's folder gets `error_vs_runtime*.png` and every run's
/// plots, a stability folder `energy_drift.png` and every case's plots, a
/// run's folder its comparison plots. Returns what it drew.
pub fn redraw(dir: &Path) -> Result<Vec<String>, Error> {
    let mut drawn = Vec::new();
    let mut runs: Vec<PathBuf> = Vec::new();
    if dir.join("sweep.csv").is_file() {
        let rows = super::sweep_report::read_csv(dir)?;
        for p in super::sweep_report::plots(&rows, dir)? {
            drawn.push(p.display().to_string());
        }
        runs.extend(rows.iter().map(|r| dir.join(&r.run)));
    } else if dir.join("stability.csv").is_file() {
        let cases = super::stability::read_cases(dir)?;
        let p = super::stability::energy_plot(dir, &cases)?;
        drawn.push(p.display().to_string());
        runs.extend(cases.iter().map(|c| dir.join(c)));
    } else {
        runs.push(dir.to_path_buf());
    }
    for run in runs {
        if !run.join("summary.json").is_file() && run != dir {
            drawn.push(format!("{}: no summary.json, skipped", run.display()));
            continue;
        }
        plot(std::slice::from_ref(&run), &run)?;
        drawn.push(format!("{}: comparison plots", run.display()));
    }
    Ok(drawn)
}
