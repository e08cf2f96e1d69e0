//! The `stability` job (docs/interface.md, "Output of stability"): stiff and
//! extreme scenes, each with the verdict its script expects, and a table of
//! what each got: `stability.csv`, `stability.md`, `energy_drift.png`.
//!
//! A case is a scene script. It says what healthy means for it with the
//! health bounds that stop a run (`max_density_deviation`,
//! `max_energy_drift`, `max_wall_penetration`, the escape domain), bounds on
//! its series' last or largest values (`expect_final`, `expect_max`), and the verdict it must get
//! (`expect("ok")`, the default, or `expect("unstable", "reason text")`).
//! A script with `variant(...)` lines stands for one case per line instead,
//! each its parameters and its own verdict.

use super::cases::{self, Case, Finished, JobOptions};
use crate::error::{Error, InputError};
use crate::output::{plot, series};
use crate::run::Outcome;
use crate::scene::{self, params::Overrides, Expect, Scene};
use crate::workers::Workers;
use std::path::{Path, PathBuf};

/// One case, loaded and ready.
pub struct Planned {
    /// `<script stem>` or `<script stem>-<case name>`; also its folder.
    pub name: String,
    pub scene: Scene,
    pub expect: Expect,
}

/// The cases of the scripts given, or of `scenarios/stability/*.rhai`
/// (sorted by name) when none is given. Every case is loaded and validated
/// before any runs.
pub fn plan(scripts: &[PathBuf]) -> Result<Vec<Planned>, Error> {
    let scripts = if scripts.is_empty() {
        let dir = Path::new("scenarios/stability");
        let entries = std::fs::read_dir(dir).map_err(|e| {
            InputError::new(dir, format!("cannot list the stability suite: {e}"))
                .hint("run from the project's folder, or name the case scripts")
        })?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "rhai"))
            .collect();
        found.sort();
        if found.is_empty() {
            return Err(InputError::new(dir, "no .rhai case in the folder").into());
        }
        found
    } else {
        scripts.to_vec()
    };
    let mut planned = Vec::new();
    for path in &scripts {
        let scene = scene::load(path, &Overrides::new())?;
        if scene.cases.is_empty() {
            planned.push(Planned {
                name: scene.name.clone(),
                expect: scene.expect.clone(),
                scene,
            });
            continue;
        }
        for case in &scene.cases {
            let s = scene::load(path, &case.set).map_err(|mut e| {
                e.message = format!("{} (case \"{}\", line {})", e.message, case.name, case.line);
                e
            })?;
            planned.push(Planned {
                name: format!("{}-{}", scene.name, case.name),
                scene: s,
                expect: case.expect.clone(),
            });
        }
    }
    Ok(planned)
}

/// What one case got.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    pub case: String,
    pub expected: String,
    pub status: String,
    pub reason: String,
    pub steps: u64,
    pub simulated_seconds: f64,
    pub wall_seconds: f64,
    pub max_density_deviation: f64,
    /// (E - E0) / E0 at the last output row.
    pub energy_drift: f64,
    pub min_dt: f64,
    /// The limit that set min_dt.
    pub dt_limit: String,
    /// The series bounds that failed (empty: all held).
    pub bounds: Vec<String>,
    /// What the scene's check warned of (`Scene::warnings`).
    pub warnings: Vec<String>,
    pub as_expected: bool,
}

impl Case for Planned {
    type Row = Verdict;
    const TABLE: &'static str = "stability.csv";

    fn name(&self) -> &str {
        &self.name
    }

    fn scene(&self) -> &Scene {
        &self.scene
    }

    fn announce(&self) -> String {
        format!(" (expect {})", self.expect.verdict())
    }

    fn row(&self, outcome: &Outcome) -> Verdict {
        let s = &outcome.summary;
        let values = |name: &str| -> Vec<f64> {
            series::column(&outcome.columns, &outcome.rows, name)
                .map(|c| c.into_iter().map(|p| p.1).collect())
                .unwrap_or_default()
        };
        let bounds: Vec<String> = self
            .scene
            .series_bounds
            .iter()
            .filter_map(|b| b.violation(&values(&b.column)))
            .collect();
        let reason = s.reason.clone().unwrap_or_default();
        let as_expected = if self.expect.unstable {
            !outcome.healthy
                && self
                    .expect
                    .reason
                    .as_ref()
                    .is_none_or(|want| reason.contains(want.as_str()))
        } else {
            outcome.healthy && bounds.is_empty()
        };
        let expected = match &self.expect.reason {
            Some(r) => format!("unstable ({r})"),
            None => self.expect.verdict().to_string(),
        };
        Verdict {
            case: self.name.clone(),
            expected,
            status: s.status.clone(),
            reason,
            steps: s.steps,
            simulated_seconds: s.simulated_seconds,
            wall_seconds: s.wall_seconds,
            max_density_deviation: s.max_density_deviation,
            energy_drift: values("energy_drift").last().copied().unwrap_or(f64::NAN),
            min_dt: s.dt_min,
            dt_limit: s.dt_min_limit.clone(),
            bounds,
            warnings: s.warnings.clone(),
            as_expected,
        }
    }

    fn told(v: &Verdict) -> String {
        format!(
            "{}{} after {} steps, {:.1} s wall: {}",
            v.status,
            if v.reason.is_empty() {
                String::new()
            } else {
                format!(" ({})", v.reason)
            },
            v.steps,
            v.wall_seconds,
            if v.as_expected {
                "as expected"
            } else {
                "NOT as expected"
            }
        )
    }

    fn write_table(verdicts: &[&Verdict], path: &Path) -> Result<(), Error> {
        let verdicts: Vec<Verdict> = verdicts.iter().map(|&v| v.clone()).collect();
        write_csv(&verdicts, path)
    }
}

/// Runs every case into `dir/<case>/` (up to `opts.workers.jobs` at once)
/// and writes the verdict table.
pub fn stability(
    cases: &[Planned],
    dir: &Path,
    opts: &JobOptions,
) -> Result<Finished<Verdict>, Error> {
    let done = cases::run_all(cases, dir, opts)?;
    cases::write_report(dir, "stability.md", report(&done.rows, opts.workers))?;
    energy_plot(
        dir,
        &done.rows.iter().map(|v| v.case.clone()).collect::<Vec<_>>(),
    )?;
    Ok(done)
}

const COLUMNS: [&str; 14] = [
    "case",
    "expected",
    "status",
    "as_expected",
    "reason",
    "steps",
    "simulated_seconds",
    "wall_seconds",
    "max_density_deviation",
    "energy_drift",
    "min_dt",
    "dt_limit",
    "bounds",
    "warnings",
];

/// Writes `stability.csv`.
pub fn write_csv(verdicts: &[Verdict], path: &Path) -> Result<(), Error> {
    let mut w = csv::Writer::from_path(path).map_err(|e| Error::csv(path, e))?;
    w.write_record(COLUMNS).map_err(|e| Error::csv(path, e))?;
    for v in verdicts {
        w.write_record([
            v.case.clone(),
            v.expected.clone(),
            v.status.clone(),
            v.as_expected.to_string(),
            v.reason.clone(),
            v.steps.to_string(),
            format!("{:e}", v.simulated_seconds),
            format!("{:.3}", v.wall_seconds),
            format!("{:e}", v.max_density_deviation),
            format!("{:e}", v.energy_drift),
            format!("{:e}", v.min_dt),
            v.dt_limit.clone(),
            v.bounds.join("; "),
            v.warnings.join("; "),
        ])
        .map_err(|e| Error::csv(path, e))?;
    }
    w.flush().map_err(|e| Error::io(path, e))
}

/// Reads the case names of a `stability.csv` back (for `plot DIR`).
pub fn read_cases(dir: &Path) -> Result<Vec<String>, Error> {
    let path = dir.join("stability.csv");
    let mut r = csv::Reader::from_path(&path).map_err(|e| Error::file(&path, e))?;
    let mut cases = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| Error::file(&path, e))?;
        if let Some(c) = rec.get(0) {
            cases.push(c.to_string());
        }
    }
    Ok(cases)
}

/// `stability.md`: the verdict table.
pub fn report(verdicts: &[Verdict], workers: Workers) -> String {
    let mut s = String::from("# Stability suite\n\n");
    let good = verdicts.iter().filter(|v| v.as_expected).count();
    s += &format!(
        "{good} of {} cases got the verdict their script expects; {} at a time, {} threads each.\n\n",
        verdicts.len(),
        workers.jobs,
        workers.threads
    );
    s += "Energy drift: (E - E0) / E0 at the end, with E kinetic + potential + elastic energy of fluid and bodies (negative: dissipated).\n\n";
    s += "| case | expected | status | as expected | steps | simulated (s) | wall (s) | max density dev | energy drift | min dt (s) | dt set by | reason / failed bounds | warned |\n";
    s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for v in verdicts {
        let mut why = v.reason.clone();
        if !v.bounds.is_empty() {
            if !why.is_empty() {
                why += "; ";
            }
            why += &v.bounds.join("; ");
        }
        s += &format!(
            "| {} | {} | {} | {} | {} | {:.4} | {:.1} | {:.2e} | {:+.2e} | {:.2e} | {} | {} | {} |\n",
            v.case,
            v.expected,
            v.status,
            if v.as_expected { "yes" } else { "**no**" },
            v.steps,
            v.simulated_seconds,
            v.wall_seconds,
            v.max_density_deviation,
            v.energy_drift,
            v.min_dt,
            v.dt_limit,
            why.replace('|', "/"),
            v.warnings.join("; ").replace('|', "/")
        );
    }
    s
}

/// `energy_drift.png`: (E - E0) / E0 against time for every case.
pub fn energy_plot(dir: &Path, cases: &[String]) -> Result<PathBuf, Error> {
    let mut curves = Vec::new();
    for c in cases {
        let Ok((columns, rows)) = series::read(&dir.join(c).join("series.csv")) else {
            continue;
        };
        if let Some(points) = series::column(&columns, &rows, "energy_drift") {
            // Each case on its own clock: time since its start.
            let t0 = points.first().map_or(0.0, |p| p.0);
            curves.push(plot::Curve {
                label: c.clone(),
                points: points.iter().map(|&(t, e)| (t - t0, e)).collect(),
                style: plot::Style::Line,
                point_labels: Vec::new(),
                bars: Vec::new(),
            });
        }
    }
    let path = dir.join("energy_drift.png");
    plot::line_plot(
        &path,
        "Energy drift of every stability case",
        "time since the case's start t (s)",
        "energy drift (E - E0)/E0 (-)",
        &curves,
        false,
    )
    .map_err(|e| Error::Output(e.to_string()))?;
    Ok(path)
}
