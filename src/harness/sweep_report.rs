//! What a sweep reports: `sweep.csv` (written after every run, read back
//! for `plot DIR`), `error_vs_runtime*.png` and `sweep.md`.

use super::convergence::{observed_order, richardson};
use super::replicas::{error_spread, groups, mean_wall, replicated};
use super::sweep::Row;
use crate::error::Error;
use crate::output::plot;
use crate::output::series::{mm, quantity_name};
use crate::scene::Scene;
use crate::workers::Workers;
use std::path::{Path, PathBuf};

/// The error columns of a set of rows, in order of first appearance.
fn error_columns(rows: &[Row]) -> Vec<(String, String)> {
    let mut cols: Vec<(String, String)> = Vec::new();
    for r in rows {
        for (c, _, unit) in &r.errors {
            if !cols.iter().any(|(n, _)| n == c) {
                cols.push((c.clone(), unit.clone()));
            }
        }
    }
    cols
}

/// The columns of `sweep.csv` after the varied parameters (`dx` only when
/// it is not one of them) and before the errors.
const RUN_COLUMNS: [&str; 8] = [
    "model_label",
    "dx",
    "replica",
    "status",
    "steps",
    "wall_seconds",
    "particles_total",
    "particle_steps_per_second",
];

/// Writes `sweep.csv`.
pub fn write_csv(rows: &[Row], path: &Path) -> Result<(), Error> {
    let mut w = csv::Writer::from_path(path).map_err(|e| Error::csv(path, e))?;
    let errors = error_columns(rows);
    let params: Vec<&str> = rows
        .first()
        .map(|r| r.values.iter().map(|(n, _)| n.as_str()).collect())
        .unwrap_or_default();
    let mut header: Vec<String> = vec!["run".into(), "variant".into()];
    header.extend(params.iter().map(|p| p.to_string()));
    for c in RUN_COLUMNS {
        if !header.iter().any(|h| h == c) {
            header.push(c.into());
        }
    }
    header.extend(errors.iter().map(|(c, _)| c.clone()));
    header.push("reason".into());
    w.write_record(&header).map_err(|e| Error::csv(path, e))?;
    for r in rows {
        let mut rec: Vec<String> = Vec::new();
        for h in &header {
            let cell = match h.as_str() {
                "run" => r.run.clone(),
                "variant" => r.variant.clone(),
                "model_label" => r.model.clone(),
                "dx" if !r.values.iter().any(|(n, _)| n == "dx") => format!("{}", r.dx),
                "replica" => r.replica.to_string(),
                "status" => r.status.clone(),
                "steps" => r.steps.to_string(),
                "wall_seconds" => format!("{:.3}", r.wall_seconds),
                "particles_total" => r.particles_total.to_string(),
                "particle_steps_per_second" => format!("{:.4e}", r.particle_steps_per_second),
                "reason" => r.reason.clone(),
                other => {
                    if let Some((_, v)) = r.values.iter().find(|(n, _)| n == other) {
                        v.clone()
                    } else {
                        r.error(other).map(|v| format!("{v:e}")).unwrap_or_default()
                    }
                }
            };
            rec.push(cell);
        }
        w.write_record(&rec).map_err(|e| Error::csv(path, e))?;
    }
    w.flush().map_err(|e| Error::io(path, e))
}

/// Reads `sweep.csv` back (for `plot DIR`); error units come from the
/// first run's `summary.json` where it is still there.
pub fn read_csv(dir: &Path) -> Result<Vec<Row>, Error> {
    let path = dir.join("sweep.csv");
    let mut r = csv::Reader::from_path(&path).map_err(|e| Error::file(&path, e))?;
    let header: Vec<String> = r
        .headers()
        .map_err(|e| Error::file(&path, e))?
        .iter()
        .map(String::from)
        .collect();
    // The varied parameters stand between `variant` and `model_label`
    // (`dx` among them when it is varied).
    let first_run_column = header
        .iter()
        .position(|h| h == "model_label")
        .unwrap_or(header.len());
    let is_value = |i: usize| i >= 2 && i < first_run_column;
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| Error::file(&path, e))?;
        let get = |name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .and_then(|i| rec.get(i))
                .unwrap_or("")
                .to_string()
        };
        let f = |name: &str| get(name).parse::<f64>().unwrap_or(f64::NAN);
        let run = get("run");
        let units = unit_of(&dir.join(&run));
        let mut values = Vec::new();
        let mut errors = Vec::new();
        for (i, h) in header.iter().enumerate() {
            let cell = rec.get(i).unwrap_or("");
            if let Some(rest) = h.strip_prefix("err_") {
                let unit = units
                    .iter()
                    .find(|(k, _)| k == rest)
                    .map(|(_, u)| u.clone())
                    .unwrap_or_default();
                errors.push((h.clone(), cell.parse().unwrap_or(f64::NAN), unit));
            } else if is_value(i) {
                values.push((h.clone(), cell.to_string()));
            }
        }
        rows.push(Row {
            run,
            variant: get("variant"),
            values,
            model: get("model_label"),
            dx: f("dx"),
            // A sweep.csv written before replicas ran each run once.
            replica: get("replica").parse().unwrap_or(1),
            status: get("status"),
            steps: get("steps").parse().unwrap_or(0),
            wall_seconds: f("wall_seconds"),
            particles_total: get("particles_total").parse().unwrap_or(0),
            particle_steps_per_second: f("particle_steps_per_second"),
            errors,
            reason: get("reason"),
        });
    }
    Ok(rows)
}

/// What a run's summary says of one error: the quantity compared, the
/// reference, the metric and the unit.
#[derive(Clone, Debug, Default)]
struct ErrorMeta {
    quantity: String,
    reference: String,
    metric: String,
    unit: String,
}

/// The scene of a run folder's summary, and its errors' meta, each under
/// "<reference>_<metric>" and "<reference>_<quantity>_<metric>" (the
/// column names of sweep.csv without `err_`).
fn summary_meta(dir: &Path) -> (Option<String>, Vec<(String, ErrorMeta)>) {
    let Ok(text) = std::fs::read_to_string(dir.join("summary.json")) else {
        return (None, Vec::new());
    };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
        return (None, Vec::new());
    };
    let text = |v: &serde_json::Value| v.as_str().unwrap_or("").to_string();
    let mut out = Vec::new();
    for e in v["errors"].as_array().into_iter().flatten() {
        let meta = ErrorMeta {
            quantity: text(&e["quantity"]),
            reference: text(&e["reference"]),
            metric: text(&e["metric"]),
            unit: text(&e["unit"]),
        };
        let (r, q, m) = (&meta.reference, &meta.quantity, &meta.metric);
        out.push((format!("{r}_{m}"), meta.clone()));
        out.push((format!("{r}_{q}_{m}"), meta));
    }
    (v["scene"].as_str().map(String::from), out)
}

/// ("<reference>_<metric>" and "<reference>_<quantity>_<metric>", unit) of
/// a run folder's summary.
fn unit_of(dir: &Path) -> Vec<(String, String)> {
    summary_meta(dir)
        .1
        .into_iter()
        .map(|(k, m)| (k, m.unit))
        .collect()
}

/// A value in its unit, in mm when the unit is m.
fn shown(value: f64, unit: &str) -> (f64, String) {
    if unit == "m" {
        (value * 1e3, "mm".into())
    } else {
        (value, unit.to_string())
    }
}

/// The label of a run's point on the chart: its resolution.
fn point_label(r: &Row) -> String {
    format!("{} mm", mm(r.dx))
}

/// The variants of a set of rows, in order of first appearance.
fn variants(rows: &[Row]) -> Vec<&str> {
    let mut v: Vec<&str> = Vec::new();
    for r in rows {
        if !v.contains(&r.variant.as_str()) {
            v.push(&r.variant);
        }
    }
    v
}

/// A run's point on the error-against-wall-time chart: the means over
/// its healthy replicas, and their range of the error when there are
/// several.
struct ChartPoint {
    wall: f64,
    error: f64,
    label: String,
    range: Option<(f64, f64)>,
}

/// `error_vs_runtime.png` for the first error column and
/// `error_vs_runtime_<column>.png` for every other one: error against wall
/// time, log-log, one line per variant through its healthy runs, each point
/// labelled with its resolution. Returns the files written.
pub fn plots(rows: &[Row], dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    // The case and what each error is, from the first run that says.
    let (scene, meta) = rows
        .iter()
        .map(|r| summary_meta(&dir.join(&r.run)))
        .find(|m| m.0.is_some())
        .unwrap_or_default();
    let case = scene.unwrap_or_else(|| {
        dir.file_name()
            .map_or("sweep".into(), |n| n.to_string_lossy().into_owned())
    });
    for (k, (column, unit)) in error_columns(rows).iter().enumerate() {
        let name = if k == 0 {
            "error_vs_runtime.png".to_string()
        } else {
            format!("error_vs_runtime_{}.png", column.trim_start_matches("err_"))
        };
        let mut curves = Vec::new();
        let mut shown_unit = unit.clone();
        for v in variants(rows) {
            // One point per run: the mean over its healthy replicas, with
            // their range as a bar when there are several.
            let mut pts: Vec<ChartPoint> = groups(rows)
                .iter()
                .filter(|g| g[0].variant == v)
                .filter_map(|g| {
                    let e = error_spread(g, column)?;
                    let (mean, u) = shown(e.mean, unit);
                    shown_unit = u;
                    Some(ChartPoint {
                        wall: mean_wall(g)?,
                        error: mean,
                        label: point_label(g[0]),
                        range: (e.n > 1).then(|| (shown(e.min, unit).0, shown(e.max, unit).0)),
                    })
                })
                .collect();
            pts.sort_by(|a, b| a.wall.total_cmp(&b.wall));
            let unstable = rows
                .iter()
                .filter(|r| r.variant == v && !r.healthy())
                .count();
            let label = match (v.is_empty(), unstable) {
                (true, 0) => "runs".to_string(),
                (true, n) => format!("runs ({n} unstable, not shown)"),
                (false, 0) => v.to_string(),
                (false, n) => format!("{v} ({n} unstable, not shown)"),
            };
            curves.push(plot::Curve {
                label,
                points: pts.iter().map(|p| (p.wall, p.error)).collect(),
                style: plot::Style::LineMarkers,
                bars: (pts.iter())
                    .filter_map(|p| p.range.map(|(lo, hi)| (p.wall, lo, hi)))
                    .collect(),
                point_labels: pts.into_iter().map(|p| p.label).collect(),
            });
        }
        let key = column.trim_start_matches("err_");
        let (what, against) = match meta.iter().find(|(k, _)| k == key) {
            Some((_, m)) => (
                format!(
                    "{} error of the {}",
                    if m.metric == "rms" { "rms" } else { "largest" },
                    quantity_name(&m.quantity)
                ),
                format!(" vs {}", m.reference),
            ),
            None => (format!("error {key}"), String::new()),
        };
        let title = format!("{case}: {what}{against}, against wall time");
        plot::line_plot(
            &dir.join(&name),
            &title,
            "wall time of the run t_wall (s)",
            &if shown_unit.is_empty() {
                format!("{what} e")
            } else {
                format!("{what} e ({shown_unit})")
            },
            &curves,
            true,
        )
        .map_err(|e| Error::Output(e.to_string()))?;
        written.push(dir.join(name));
    }
    Ok(written)
}

/// `sweep.md`: the table of runs, and per variant and error the observed
/// order and the Richardson estimate.
/// The scene a sweep ran (name and script) and how its runs were spread,
/// for `sweep.md`.
pub struct About {
    pub scene: String,
    pub file: String,
    /// "2 at a time, each on 1 thread", "in 2 shards", ...
    pub how: String,
}

impl About {
    pub fn new(scene: Option<&Scene>, workers: Workers) -> About {
        About {
            scene: scene.map_or("sweep".into(), |s| s.name.clone()),
            file: scene.map_or(String::new(), |s| s.file.display().to_string()),
            how: format!(
                "{} at a time, each on {} threads",
                workers.jobs, workers.threads
            ),
        }
    }
}

/// `sweep.md`, from the rows and the run folders under `dir` (each run's
/// `compare_<quantity>.csv`).
pub fn report(rows: &[Row], about: &About, dir: &Path) -> String {
    let mut s = String::new();
    s += &format!("# Sweep of {}\n\n", about.scene);
    if !about.file.is_empty() {
        s += &format!("Scene file: `{}`.\n\n", about.file);
    }
    s += &format!(
        "{} runs, {}; wall times include output, and compare only among runs that shared the machine alike.\n",
        rows.len(),
        about.how
    );
    s += "Errors of runs that went unstable are left out (an error over part of a run does not compare).\n\n";
    let cols = error_columns(rows);
    let params: Vec<&str> = rows
        .first()
        .map(|r| r.values.iter().map(|(n, _)| n.as_str()).collect())
        .unwrap_or_default();
    let replicated = replicated(rows);
    s += "| variant | ";
    for p in &params {
        s += &format!("{p} | ");
    }
    if replicated {
        s += "replica | ";
    }
    s += "status | steps | wall (s) | particles | particle-steps/s |";
    for (c, u) in &cols {
        s += &format!(" {} ({}) |", c.trim_start_matches("err_"), shown(0.0, u).1);
    }
    s += "\n|---|";
    for _ in 0..params.len() + replicated as usize + 5 + cols.len() {
        s += "---|";
    }
    s += "\n";
    for r in rows {
        s += &format!("| {} | ", r.variant);
        for (_, v) in &r.values {
            s += &format!("{v} | ");
        }
        if replicated {
            s += &format!("{} | ", r.replica);
        }
        s += &format!(
            "{} | {} | {:.1} | {} | {:.3e} |",
            r.status, r.steps, r.wall_seconds, r.particles_total, r.particle_steps_per_second
        );
        let mark = if r.healthy() { "" } else { " *" };
        for (c, u) in &cols {
            match r.error(c) {
                Some(v) => s += &format!(" {:.2}{mark} |", shown(v, u).0),
                None => s += " — |",
            }
        }
        s += "\n";
    }
    let unstable: Vec<&Row> = rows.iter().filter(|r| !r.healthy()).collect();
    if !unstable.is_empty() {
        s += "\nUnstable runs (an error marked * is that of a run that stopped after the reference's last point, complete over it; the plots and the convergence fits leave it out):\n\n";
        for r in unstable {
            s += &format!("- `{}`: {}\n", r.run, r.reason);
        }
    }
    if replicated {
        s += &replicas_table(rows, &cols);
    }
    s += "\n## Convergence with dx\n\n";
    s += "Observed order: the least-squares slope of ln(error) against ln(dx) over a variant's healthy runs (with replicas, their mean at each dx). ";
    s += "Richardson: e(dx) = e0 + C dx^p through the three finest healthy spacings; e0 is the error left at dx -> 0 ";
    s += "(the model's own error against the reference), shown only when the three are monotone with 0.05 <= p <= 8, and flagged when it comes out below zero.\n\n";
    s += "| variant | error | runs | observed order | Richardson p | Richardson e0 | finest dx (mm) | error there |\n";
    s += "|---|---|---|---|---|---|---|---|\n";
    for v in variants(rows) {
        for (c, u) in &cols {
            let mut pts: Vec<(f64, f64)> = groups(rows)
                .iter()
                .filter(|g| g[0].variant == v)
                .filter_map(|g| Some((g[0].dx, error_spread(g, c)?.mean)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            pts.dedup_by(|a, b| a.0 == b.0);
            let order = observed_order(&pts)
                .map(|p| format!("{p:.2}"))
                .unwrap_or_else(|| "—".into());
            let rich = if pts.len() >= 3 {
                richardson(&[pts[0], pts[1], pts[2]])
            } else {
                None
            };
            // An rms or largest error is not negative: an e0 below zero
            // says the three are not yet in the asymptotic range.
            let (rp, re) = match rich {
                Some(r) if r.converged < 0.0 => (
                    format!("{:.2}", r.order),
                    format!("{:.2} (< 0: not asymptotic)", shown(r.converged, u).0),
                ),
                Some(r) => (
                    format!("{:.2}", r.order),
                    format!("{:.2}", shown(r.converged, u).0),
                ),
                None if pts.len() >= 3 => ("not asymptotic".into(), "—".into()),
                None => ("—".into(), "—".into()),
            };
            let (fdx, fe) = pts
                .first()
                .map(|p| (mm(p.0), format!("{:.2}", shown(p.1, u).0)))
                .unwrap_or_else(|| ("—".into(), "—".into()));
            s += &format!(
                "| {} | {} ({}) | {} | {order} | {rp} | {re} | {fdx} | {fe} |\n",
                if v.is_empty() { "runs" } else { v },
                c.trim_start_matches("err_"),
                shown(0.0, u).1,
                pts.len()
            );
        }
    }
    s += &point_by_point(rows, dir);
    s
}

/// The replicas section of `sweep.md`: per run (variant and dx), how many
/// replicas stayed healthy, their mean wall time, and each error's mean,
/// sample standard deviation and range over the healthy ones.
fn replicas_table(rows: &[Row], cols: &[(String, String)]) -> String {
    let mut s = String::from("\n## Replicas\n\n");
    s += "Each run repeated from starts whose fluid particles sit up to a small fraction of dx off the lattice ";
    s += "(`sweep --replicas`, `--replica-jitter`; replica 1 as the scene gives it). ";
    s += "Per run: the healthy replicas, their mean wall time, and each error as mean ± standard deviation [smallest, largest] over them. ";
    s += "A difference between two runs within that spread is not one the sweep can tell.\n\n";
    s += "| variant | dx (mm) | healthy | mean wall (s) |";
    for (c, u) in cols {
        s += &format!(" {} ({}) |", c.trim_start_matches("err_"), shown(0.0, u).1);
    }
    s += "\n|---|---|---|---|";
    for _ in cols {
        s += "---|";
    }
    s += "\n";
    for g in groups(rows) {
        let v = g[0].variant.as_str();
        let healthy = g.iter().filter(|r| r.healthy()).count();
        let wall = mean_wall(&g).map_or("—".into(), |w| format!("{w:.1}"));
        s += &format!(
            "| {} | {} | {healthy} of {} | {wall} |",
            if v.is_empty() { "runs" } else { v },
            mm(g[0].dx),
            g.len()
        );
        for (c, u) in cols {
            match error_spread(&g, c) {
                Some(e) => {
                    let f = |x: f64| shown(x, u).0;
                    s += &format!(
                        " {:.2} ± {:.2} [{:.2}, {:.2}] |",
                        f(e.mean),
                        f(e.sd),
                        f(e.min),
                        f(e.max)
                    )
                }
                None => s += " — |",
            }
        }
        s += "\n";
    }
    s
}

/// One reference dataset's points and every run's difference there.
struct PointTable {
    /// "compare_<quantity>.csv" and the dataset's name.
    file: String,
    reference: String,
    unit: String,
    /// The reference times (s), in the order of the first run that has them.
    t: Vec<f64>,
    /// Per run (variant and dx), run - reference at each of `t` (None where
    /// the run's span did not reach it).
    runs: Vec<(String, f64, Vec<Option<f64>>)>,
}

/// The point-by-point section of `sweep.md`: for every dataset compared,
/// run - reference at each of its points, per healthy run, read from the
/// run folders' `compare_<quantity>.csv`. Which points an rms comes from
/// is what tells a model's error from the data's scatter. Empty when no
/// run folder has such a table.
fn point_by_point(rows: &[Row], dir: &Path) -> String {
    let mut tables: Vec<PointTable> = Vec::new();
    for r in rows.iter().filter(|r| r.healthy()) {
        for (file, points) in run_point_tables(&dir.join(&r.run)) {
            for PointRow {
                reference,
                unit,
                t,
                difference,
            } in points
            {
                let k = match (tables.iter())
                    .position(|x| x.file == file && x.reference == reference)
                {
                    Some(k) => k,
                    None => {
                        tables.push(PointTable {
                            file: file.clone(),
                            reference: reference.clone(),
                            unit,
                            t: Vec::new(),
                            runs: Vec::new(),
                        });
                        tables.len() - 1
                    }
                };
                let table = &mut tables[k];
                let label = match (r.replica, r.variant.as_str()) {
                    (1, v) => v.to_string(),
                    (k, "") => format!("runs (replica {k})"),
                    (k, v) => format!("{v} (replica {k})"),
                };
                if (table.runs.last()).is_none_or(|(run, dx, _)| *run != label || *dx != r.dx) {
                    table.runs.push((label, r.dx, Vec::new()));
                }
                let i = match table.t.iter().position(|&x| x == t) {
                    Some(i) => i,
                    None => {
                        table.t.push(t);
                        table.t.len() - 1
                    }
                };
                let diffs = &mut table.runs.last_mut().expect("pushed above").2;
                if diffs.len() <= i {
                    diffs.resize(i + 1, None);
                }
                diffs[i] = Some(difference);
            }
        }
    }
    if tables.is_empty() {
        return String::new();
    }
    let mut s = String::from("\n## Point by point\n\n");
    s += "Run minus reference at each reference point inside the run's span (healthy runs; from each run's `compare_<quantity>.csv`). ";
    s += "A point every run misses alike is more likely the data's scatter than a model's error.\n";
    for table in &tables {
        let unit = shown(0.0, &table.unit).1;
        s += &format!(
            "\n### {} against {} ({unit})\n\n| variant | dx (mm) |",
            table
                .file
                .trim_start_matches("compare_")
                .trim_end_matches(".csv"),
            table.reference
        );
        for t in &table.t {
            s += &format!(" t = {t} s |");
        }
        s += "\n|---|---|";
        for _ in &table.t {
            s += "---|";
        }
        s += "\n";
        for (variant, dx, diffs) in &table.runs {
            s += &format!(
                "| {} | {} |",
                if variant.is_empty() { "runs" } else { variant },
                mm(*dx)
            );
            for i in 0..table.t.len() {
                match diffs.get(i).copied().flatten() {
                    Some(d) => s += &format!(" {:+.2} |", shown(d, &table.unit).0),
                    None => s += " — |",
                }
            }
            s += "\n";
        }
    }
    s
}

/// One row of a run's `compare_<quantity>.csv`, as `sweep.md` shows it.
struct PointRow {
    reference: String,
    unit: String,
    t: f64,
    /// run - reference.
    difference: f64,
}

/// The rows of every `compare_*.csv` of a run folder, per file, files in
/// name order; a file that cannot be read is left out (the run's own
/// outputs, written by `run::compare`).
fn run_point_tables(run: &Path) -> Vec<(String, Vec<PointRow>)> {
    let Ok(entries) = std::fs::read_dir(run) else {
        return Vec::new();
    };
    let mut files: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with("compare_") && n.ends_with(".csv"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for file in files {
        let Ok(mut r) = csv::Reader::from_path(run.join(&file)) else {
            continue;
        };
        let mut points = Vec::new();
        for rec in r.records().map_while(Result::ok) {
            let number = |i: usize| rec.get(i).and_then(|v| v.parse::<f64>().ok());
            if let (Some(reference), Some(t), Some(difference), Some(unit)) =
                (rec.get(0), number(1), number(4), rec.get(5))
            {
                points.push(PointRow {
                    reference: reference.to_string(),
                    unit: unit.to_string(),
                    t,
                    difference,
                });
            }
        }
        out.push((file, points));
    }
    out
}
