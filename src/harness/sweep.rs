//! The `sweep` job (docs/interface.md, "Output of sweep"): one scene run once per
//! variant and resolution, and what the accuracy cost: `sweep.csv`,
//! `error_vs_runtime.png` and `sweep.md` with the observed order of
//! convergence of each error and, from three spacings, its Richardson
//! extrapolation to dx -> 0.
//!
//! The runs go one after another, each on every core, so the wall times
//! compare; or, with `--jobs N`, N at once, the cores shared out among them. Every run is loaded and validated before the first
//! starts, so bad input fails at once; `sweep.csv` is rewritten after each
//! run, so a sweep stopped midway keeps the rows it finished.

use super::cases::{self, Case, JobOptions};
use super::plan::Planned;
use super::sweep_report::{plots, report, write_csv, About};
use crate::error::Error;
use crate::run::Outcome as RunOutcome;
use std::path::Path;

/// One row of `sweep.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub run: String,
    pub variant: String,
    pub values: Vec<(String, String)>,
    pub model: String,
    pub dx: f64,
    /// Which replica of its run (1-based; `super::replicas`).
    pub replica: u32,
    pub status: String,
    pub steps: u64,
    pub wall_seconds: f64,
    pub particles_total: usize,
    pub particle_steps_per_second: f64,
    /// (column `err_<reference>_<metric>`, value, unit); NaN for a run that
    /// went unstable (an error over part of the run does not compare),
    /// unless it stopped after the reference's last point up to the
    /// scene's end (complete over it: `ErrorEntry::complete`). The plots
    /// and the convergence fits take healthy runs only.
    pub errors: Vec<(String, f64, String)>,
    pub reason: String,
}

impl Row {
    pub fn healthy(&self) -> bool {
        self.status == "ok"
    }

    pub fn error(&self, column: &str) -> Option<f64> {
        self.errors
            .iter()
            .find(|e| e.0 == column)
            .map(|e| e.1)
            .filter(|v| v.is_finite())
    }
}

/// How a sweep ended.
pub struct Outcome {
    pub rows: Vec<Row>,
    /// Every run stayed healthy.
    pub healthy: bool,
    /// Stopped by Ctrl-C: a run interrupted (resumable), or some not run.
    pub interrupted: bool,
}

impl Case for Planned {
    type Row = Row;
    const TABLE: &'static str = "sweep.csv";

    fn name(&self) -> &str {
        &self.name
    }

    fn scene(&self) -> &crate::scene::Scene {
        &self.scene
    }

    fn announce(&self) -> String {
        let (f, w) = self.scene.estimate_particles();
        format!(": about {:.0} particles", f + w)
    }

    fn row(&self, outcome: &RunOutcome) -> Row {
        let s = &outcome.summary;
        let multi = {
            let mut q: Vec<&str> = self
                .scene
                .comparisons
                .iter()
                .map(|c| c.quantity.as_str())
                .collect();
            q.sort_unstable();
            q.dedup();
            q.len() > 1
        };
        // A run that stopped keeps the errors over references it met in
        // full (`ErrorEntry::complete`); the others do not compare.
        let errors = s
            .errors
            .iter()
            .map(|e| {
                let column = if multi {
                    format!("err_{}_{}_{}", e.reference, e.quantity, e.metric)
                } else {
                    format!("err_{}_{}", e.reference, e.metric)
                };
                let kept = outcome.healthy || e.complete == Some(true);
                let value = if kept { e.value } else { f64::NAN };
                (column, value, e.unit.clone())
            })
            .collect();
        Row {
            run: self.name.clone(),
            variant: self.variant.clone(),
            values: self.values.clone(),
            model: s.model.clone(),
            dx: s.dx,
            replica: self.replica,
            status: s.status.clone(),
            steps: s.steps,
            wall_seconds: s.wall_seconds,
            particles_total: s.particles.fluid + s.particles.wall + s.particles.body,
            particle_steps_per_second: s.particle_steps_per_second,
            errors,
            reason: s.reason.clone().unwrap_or_default(),
        }
    }

    fn told(row: &Row) -> String {
        let first = match row.errors.first() {
            _ if !row.healthy() => format!(": {}", row.reason),
            Some(e) => format!(", {} = {:.4e} {}", e.0, e.1, e.2),
            None => String::new(),
        };
        format!(
            "{} after {} steps, {:.1} s wall{first}",
            row.status, row.steps, row.wall_seconds
        )
    }

    fn write_table(rows: &[&Row], path: &Path) -> Result<(), Error> {
        let rows: Vec<Row> = rows.iter().map(|&r| r.clone()).collect();
        write_csv(&rows, path)
    }
}

/// Runs every planned run into `dir/<name>/` (up to `opts.workers.jobs` at
/// once) and writes the sweep's report.
pub fn sweep(planned: &[Planned], dir: &Path, opts: &JobOptions) -> Result<Outcome, Error> {
    let done = cases::run_all(planned, dir, opts)?;
    let rows = done.rows;
    plots(&rows, dir)?;
    cases::write_report(
        dir,
        "sweep.md",
        report(
            &rows,
            &About::new(planned.first().map(|p| &p.scene), opts.workers),
            dir,
        ),
    )?;
    let healthy = rows.iter().all(Row::healthy);
    Ok(Outcome {
        rows,
        healthy,
        interrupted: done.interrupted,
    })
}
