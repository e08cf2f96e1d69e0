//! The `sweep` job (interface.md, "Output of sweep"): one scene run once per
//! variant and resolution, and what the accuracy cost: `sweep.csv`,
//! `error_vs_runtime.png` and `sweep.md` with the observed order of
//! convergence of each error and, from three spacings, its Richardson
//! extrapolation to dx -> 0.
//!
//! The runs go one after another, each on every thread of the pool, so the
//! wall times compare. Every run is loaded and validated before the first
//! starts, so bad input fails at once; `sweep.csv` is rewritten after each
//! run, so a sweep stopped midway keeps the rows it finished.

use crate::error::{Error, InputError};
use crate::output::plot;
use crate::run::{self, RunOptions};
use crate::scene::{self, params::Overrides, Scene, Sweep, Variant};
use std::path::{Path, PathBuf};

/// One run of a sweep, loaded and ready.
pub struct Planned {
    /// The run's folder name below the sweep's folder.
    pub name: String,
    /// The variant's label (the legend entry).
    pub variant: String,
    /// The value of every varied parameter, in column order.
    pub values: Vec<(String, String)>,
    pub scene: Scene,
}

/// One row of `sweep.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub run: String,
    pub variant: String,
    pub values: Vec<(String, String)>,
    pub model: String,
    pub dx: f64,
    pub status: String,
    pub steps: u64,
    pub wall_seconds: f64,
    pub particles_total: usize,
    pub particle_steps_per_second: f64,
    /// (column `err_<reference>_<metric>`, value, unit); NaN for a run that
    /// went unstable (an error over part of the run does not compare).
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

/// The sweep of `--vary NAME=V1,V2,...` lists: `dx` (when varied) is the
/// resolution axis and every other parameter makes the variants (their
/// product); without `dx` the last list is the axis.
pub fn from_vary(vary: &[(String, Vec<String>)]) -> Sweep {
    let axis = vary
        .iter()
        .position(|(n, _)| n == "dx")
        .unwrap_or(vary.len().saturating_sub(1));
    let mut variants = vec![Variant {
        label: String::new(),
        set: Overrides::new(),
    }];
    for (i, (name, values)) in vary.iter().enumerate() {
        if i == axis {
            continue;
        }
        variants = variants
            .iter()
            .flat_map(|v| {
                values.iter().map(move |value| {
                    let mut set = v.set.clone();
                    set.insert(name.clone(), value.clone());
                    let part = format!("{name}={value}");
                    let label = if v.label.is_empty() {
                        part
                    } else {
                        format!("{} {part}", v.label)
                    };
                    Variant { label, set }
                })
            })
            .collect();
    }
    Sweep {
        variants,
        axes: vary.get(axis).cloned().into_iter().collect(),
        line: 0,
    }
}

/// Parses `NAME=V1,V2,...`.
pub fn parse_vary(items: &[String]) -> Result<Vec<(String, Vec<String>)>, String> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for item in items {
        let Some((name, values)) = item.split_once('=') else {
            return Err(format!("--vary {item}: expected NAME=V1,V2,..."));
        };
        let name = name.trim().to_string();
        let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
        if name.is_empty() || values.iter().any(String::is_empty) {
            return Err(format!("--vary {item}: a name or a value is empty"));
        }
        if out.iter().any(|(n, _)| *n == name) {
            return Err(format!("--vary {name} is given twice"));
        }
        out.push((name, values));
    }
    Ok(out)
}

/// A folder name: lower-case letters, digits, '-', '_' and '.' in numbers.
fn folder_name(text: &str) -> String {
    let mut s = String::new();
    for c in text.chars() {
        // A '.' is kept inside numbers only (0.005), not after words (eq.).
        let in_number = c == '.' && s.ends_with(|p: char| p.is_ascii_digit());
        if c.is_ascii_alphanumeric() || c == '-' || in_number {
            s.push(c.to_ascii_lowercase());
        } else if !s.ends_with('_') {
            s.push('_');
        }
    }
    s.trim_matches('_').to_string()
}

/// Every run of the sweep, loaded with the base `--set` values, then the
/// variant's, then the axes'. With `vary` empty the scene's own `sweep(...)`
/// declaration is used.
pub fn plan(
    path: &Path,
    base: &Overrides,
    vary: &[(String, Vec<String>)],
) -> Result<Vec<Planned>, Error> {
    let sweep = if vary.is_empty() {
        let scene = scene::load(path, base)?;
        scene.sweep.ok_or_else(|| {
            InputError::new(path, "the scene declares no sweep and no --vary is given").hint(
                "give --vary NAME=V1,V2,... or declare sweep(#{ dx: [...], variants: [...] }) in the script",
            )
        })?
    } else {
        from_vary(vary)
    };
    let mut columns: Vec<String> = Vec::new();
    for name in sweep
        .variants
        .iter()
        .flat_map(|v| v.set.keys())
        .chain(sweep.axes.iter().map(|(n, _)| n))
    {
        if !columns.contains(name) {
            columns.push(name.clone());
        }
    }
    // The product of the axes, the first varying slowest.
    let mut points: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for (name, values) in &sweep.axes {
        points = points
            .iter()
            .flat_map(|p| {
                values.iter().map(move |v| {
                    let mut p = p.clone();
                    p.push((name.clone(), v.clone()));
                    p
                })
            })
            .collect();
    }
    let mut planned = Vec::new();
    for variant in &sweep.variants {
        for point in &points {
            let mut set = base.clone();
            set.extend(variant.set.clone());
            set.extend(point.iter().cloned());
            let scene = scene::load(path, &set).map_err(|mut e| {
                e.message = format!(
                    "{} (in the sweep's run {})",
                    e.message,
                    describe_point(&variant.label, point)
                );
                e
            })?;
            let mut name = folder_name(&variant.label);
            for (n, v) in point {
                if !name.is_empty() {
                    name.push('_');
                }
                name += &folder_name(&format!("{n}{v}"));
            }
            if name.is_empty() {
                name = "run".into();
            }
            let values = columns
                .iter()
                .map(|c| {
                    let v = scene
                        .params
                        .get(c)
                        .map(|v| v.to_string())
                        .unwrap_or_default();
                    (c.clone(), v)
                })
                .collect();
            planned.push(Planned {
                name,
                variant: variant.label.clone(),
                values,
                scene,
            });
        }
    }
    let mut names: Vec<&str> = planned.iter().map(|p| p.name.as_str()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(InputError::new(
            path,
            format!("two runs of the sweep would share the folder `{}`", w[0]),
        )
        .hint("give the variants labels that differ")
        .into());
    }
    Ok(planned)
}

fn describe_point(label: &str, point: &[(String, String)]) -> String {
    let mut parts: Vec<String> = Vec::new();
    if !label.is_empty() {
        parts.push(format!("\"{label}\""));
    }
    parts.extend(point.iter().map(|(n, v)| format!("{n}={v}")));
    parts.join(", ")
}

/// How a sweep ended.
pub struct Outcome {
    pub rows: Vec<Row>,
    /// Every run stayed healthy.
    pub healthy: bool,
}

/// Runs every planned run into `dir/<name>/` and writes the sweep's report.
pub fn sweep(planned: &[Planned], dir: &Path, progress: bool) -> Result<Outcome, Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut rows = Vec::new();
    for (i, p) in planned.iter().enumerate() {
        if progress {
            eprintln!(
                "[{}/{}] {}: {} particles ...",
                i + 1,
                planned.len(),
                p.name,
                {
                    let (f, w) = p.scene.estimate_particles();
                    format!("about {:.0}", f + w)
                }
            );
        }
        let opts = RunOptions {
            out: dir.join(&p.name),
            progress: false,
            ..RunOptions::default()
        };
        let outcome = run::run(&p.scene, &opts)?;
        let s = &outcome.summary;
        let multi = {
            let mut q: Vec<&str> = p
                .scene
                .comparisons
                .iter()
                .map(|c| c.quantity.as_str())
                .collect();
            q.sort_unstable();
            q.dedup();
            q.len() > 1
        };
        let errors = s
            .errors
            .iter()
            .map(|e| {
                let column = if multi {
                    format!("err_{}_{}_{}", e.reference, e.quantity, e.metric)
                } else {
                    format!("err_{}_{}", e.reference, e.metric)
                };
                let value = if outcome.healthy { e.value } else { f64::NAN };
                (column, value, e.unit.clone())
            })
            .collect();
        let row = Row {
            run: p.name.clone(),
            variant: p.variant.clone(),
            values: p.values.clone(),
            model: s.model.clone(),
            dx: s.dx,
            status: s.status.clone(),
            steps: s.steps,
            wall_seconds: s.wall_seconds,
            particles_total: s.particles.fluid + s.particles.wall + s.particles.body,
            particle_steps_per_second: s.particle_steps_per_second,
            errors,
            reason: s.reason.clone().unwrap_or_default(),
        };
        if progress {
            let first = match row.errors.first() {
                _ if !row.healthy() => format!(": {}", row.reason),
                Some(e) => format!(", {} = {:.4e} {}", e.0, e.1, e.2),
                None => String::new(),
            };
            eprintln!(
                "      {} after {} steps, {:.1} s wall{first}",
                row.status, row.steps, row.wall_seconds
            );
        }
        rows.push(row);
        write_csv(&rows, &dir.join("sweep.csv"))?;
    }
    plots(&rows, dir)?;
    let md = report(&rows, planned.first().map(|p| &p.scene));
    let path = dir.join("sweep.md");
    std::fs::write(&path, md).map_err(|e| Error::io(&path, e))?;
    let healthy = rows.iter().all(Row::healthy);
    Ok(Outcome { rows, healthy })
}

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
const RUN_COLUMNS: [&str; 7] = [
    "model_label",
    "dx",
    "status",
    "steps",
    "wall_seconds",
    "particles_total",
    "particle_steps_per_second",
];

/// Writes `sweep.csv`.
pub fn write_csv(rows: &[Row], path: &Path) -> Result<(), Error> {
    let mut w = csv::Writer::from_path(path).map_err(|e| Error::file(path, e))?;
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
    w.write_record(&header).map_err(|e| Error::file(path, e))?;
    for r in rows {
        let mut rec: Vec<String> = Vec::new();
        for h in &header {
            let cell = match h.as_str() {
                "run" => r.run.clone(),
                "variant" => r.variant.clone(),
                "model_label" => r.model.clone(),
                "dx" if !r.values.iter().any(|(n, _)| n == "dx") => format!("{}", r.dx),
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
        w.write_record(&rec).map_err(|e| Error::file(path, e))?;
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
    let fixed = |h: &str| ["run", "variant", "reason"].contains(&h) || RUN_COLUMNS.contains(&h);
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
            } else if !fixed(h) {
                values.push((h.clone(), cell.to_string()));
            }
        }
        rows.push(Row {
            run,
            variant: get("variant"),
            values,
            model: get("model_label"),
            dx: f("dx"),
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

/// ("<reference>_<metric>" and "<reference>_<quantity>_<metric>", unit) of
/// a run folder's summary.
fn unit_of(dir: &Path) -> Vec<(String, String)> {
    let Ok(text) = std::fs::read_to_string(dir.join("summary.json")) else {
        return Vec::new();
    };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for e in v["errors"].as_array().into_iter().flatten() {
        let (r, q, m, u) = (
            e["reference"].as_str().unwrap_or(""),
            e["quantity"].as_str().unwrap_or(""),
            e["metric"].as_str().unwrap_or(""),
            e["unit"].as_str().unwrap_or("").to_string(),
        );
        out.push((format!("{r}_{m}"), u.clone()));
        out.push((format!("{r}_{q}_{m}"), u));
    }
    out
}

/// A value in its unit, in mm when the unit is m.
fn shown(value: f64, unit: &str) -> (f64, String) {
    if unit == "m" {
        (value * 1e3, "mm".into())
    } else {
        (value, unit.to_string())
    }
}

/// A spacing (m) in mm, without trailing zeros.
fn mm(dx: f64) -> String {
    let t = format!("{:.3}", dx * 1e3);
    t.trim_end_matches('0').trim_end_matches('.').to_string()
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

/// `error_vs_runtime.png` for the first error column and
/// `error_vs_runtime_<column>.png` for every other one: error against wall
/// time, log-log, one line per variant through its healthy runs, each point
/// labelled with its resolution. Returns the files written.
pub fn plots(rows: &[Row], dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    for (k, (column, unit)) in error_columns(rows).iter().enumerate() {
        let name = if k == 0 {
            "error_vs_runtime.png".to_string()
        } else {
            format!("error_vs_runtime_{}.png", column.trim_start_matches("err_"))
        };
        let mut curves = Vec::new();
        let mut shown_unit = unit.clone();
        for v in variants(rows) {
            let mut pts: Vec<(f64, f64, String)> = rows
                .iter()
                .filter(|r| r.variant == v && r.healthy())
                .filter_map(|r| {
                    let (e, u) = shown(r.error(column)?, unit);
                    shown_unit = u;
                    Some((r.wall_seconds, e, point_label(r)))
                })
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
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
                points: pts.iter().map(|p| (p.0, p.1)).collect(),
                style: plot::Style::LineMarkers,
                point_labels: pts.into_iter().map(|p| p.2).collect(),
            });
        }
        let title = format!(
            "{}: error against wall time",
            column.trim_start_matches("err_")
        );
        plot::line_plot(
            &dir.join(&name),
            &title,
            "wall time (s)",
            &format!("{} ({shown_unit})", column.trim_start_matches("err_")),
            &curves,
            true,
        )
        .map_err(|e| Error::Output(e.to_string()))?;
        written.push(dir.join(name));
    }
    Ok(written)
}

/// Least-squares slope of ln e against ln dx: the observed order.
pub fn observed_order(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(h, e)| *h > 0.0 && *e > 0.0)
        .map(|(h, e)| (h.ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// A Richardson extrapolation from three spacings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Richardson {
    /// The order p of e(dx) = e0 + C dx^p through the three points.
    pub order: f64,
    /// e0, the value extrapolated to dx -> 0.
    pub converged: f64,
}

/// Fits e(dx) = e0 + C dx^p exactly through three (dx, e) points of
/// distinct spacings (any ratios). None when the three are not monotone in
/// dx, or need p outside [0.05, 8]: not in the asymptotic range.
pub fn richardson(points: &[(f64, f64); 3]) -> Option<Richardson> {
    let mut p = *points;
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    let [(h1, e1), (h2, e2), (h3, e3)] = p;
    if !(h1 > 0.0 && h1 < h2 && h2 < h3) || e3 == e2 {
        return None;
    }
    let r = (e2 - e1) / (e3 - e2);
    // f(q) = (h2^q - h1^q) / (h3^q - h2^q) falls from ln(h2/h1)/ln(h3/h2)
    // (q -> 0) towards 0 as q grows.
    let f = |q: f64| (h2.powf(q) - h1.powf(q)) / (h3.powf(q) - h2.powf(q));
    let (mut lo, mut hi) = (0.05, 8.0);
    if !(r <= f(lo) && r >= f(hi)) {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let order = 0.5 * (lo + hi);
    let c = (e2 - e1) / (h2.powf(order) - h1.powf(order));
    Some(Richardson {
        order,
        converged: e1 - c * h1.powf(order),
    })
}

/// `sweep.md`: the table of runs, and per variant and error the observed
/// order and the Richardson estimate.
pub fn report(rows: &[Row], scene: Option<&Scene>) -> String {
    let mut s = String::new();
    let name = scene.map_or("sweep".to_string(), |sc| sc.name.clone());
    s += &format!("# Sweep of {name}\n\n");
    if let Some(sc) = scene {
        s += &format!("Scene file: `{}`.\n\n", sc.file.display());
    }
    s += &format!(
        "{} runs, one after another, each on {} threads; wall times include output.\n",
        rows.len(),
        rayon::current_num_threads()
    );
    s += "Errors of runs that went unstable are left out (an error over part of a run does not compare).\n\n";
    let cols = error_columns(rows);
    let params: Vec<&str> = rows
        .first()
        .map(|r| r.values.iter().map(|(n, _)| n.as_str()).collect())
        .unwrap_or_default();
    s += "| variant | ";
    for p in &params {
        s += &format!("{p} | ");
    }
    s += "status | steps | wall (s) | particles | particle-steps/s |";
    for (c, u) in &cols {
        s += &format!(" {} ({}) |", c.trim_start_matches("err_"), shown(0.0, u).1);
    }
    s += "\n|---|";
    for _ in 0..params.len() + 5 + cols.len() {
        s += "---|";
    }
    s += "\n";
    for r in rows {
        s += &format!("| {} | ", r.variant);
        for (_, v) in &r.values {
            s += &format!("{v} | ");
        }
        s += &format!(
            "{} | {} | {:.1} | {} | {:.3e} |",
            r.status, r.steps, r.wall_seconds, r.particles_total, r.particle_steps_per_second
        );
        for (c, u) in &cols {
            match r.error(c) {
                Some(v) => s += &format!(" {:.2} |", shown(v, u).0),
                None => s += " — |",
            }
        }
        s += "\n";
    }
    let unstable: Vec<&Row> = rows.iter().filter(|r| !r.healthy()).collect();
    if !unstable.is_empty() {
        s += "\nUnstable runs:\n\n";
        for r in unstable {
            s += &format!("- `{}`: {}\n", r.run, r.reason);
        }
    }
    s += "\n## Convergence with dx\n\n";
    s += "Observed order: the least-squares slope of ln(error) against ln(dx) over a variant's healthy runs. ";
    s += "Richardson: e(dx) = e0 + C dx^p through the three finest healthy spacings; e0 is the error left at dx -> 0 ";
    s += "(the model's own error against the reference), shown only when the three are monotone with 0.05 <= p <= 8, and flagged when it comes out below zero.\n\n";
    s += "| variant | error | runs | observed order | Richardson p | Richardson e0 | finest dx (mm) | error there |\n";
    s += "|---|---|---|---|---|---|---|---|\n";
    for v in variants(rows) {
        for (c, u) in &cols {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.variant == v && r.healthy())
                .filter_map(|r| Some((r.dx, r.error(c)?)))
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
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn observed_order_of_a_power_law_is_its_exponent() {
        let pts: Vec<(f64, f64)> = [0.02, 0.014, 0.01, 0.005]
            .iter()
            .map(|&h: &f64| (h, 3.0 * h.powf(1.7)))
            .collect();
        assert!((observed_order(&pts).unwrap() - 1.7).abs() < 1e-12);
        assert_eq!(observed_order(&pts[..1]), None);
    }

    #[test]
    fn richardson_recovers_the_limit_and_order_at_uneven_ratios() {
        for (e0, c, p) in [(0.01, 2.0, 1.0), (0.004, -0.5, 2.3), (0.0, 1.0, 0.5)] {
            let e = |h: f64| e0 + c * h.powf(p);
            let pts = [(0.005, e(0.005)), (0.0071, e(0.0071)), (0.0137, e(0.0137))];
            let r = richardson(&pts).unwrap();
            assert!((r.order - p).abs() < 1e-9, "{r:?} vs p = {p}");
            assert!(
                (r.converged - e0).abs() < 1e-9 * c.abs(),
                "{r:?} vs e0 = {e0}"
            );
        }
        // Not monotone in dx: no estimate.
        assert_eq!(richardson(&[(0.005, 1.0), (0.01, 0.5), (0.02, 2.0)]), None);
        // Equal spacings: no estimate.
        assert_eq!(richardson(&[(0.01, 1.0), (0.01, 0.5), (0.02, 2.0)]), None);
    }

    #[test]
    fn vary_lists_make_variants_and_the_dx_axis() {
        let vary = parse_vary(&[
            "model=ns,lans".to_string(),
            "dx=0.02,0.01".to_string(),
            "c=30,40".to_string(),
        ])
        .unwrap();
        let s = from_vary(&vary);
        assert_eq!(
            s.axes,
            vec![("dx".to_string(), vec!["0.02".into(), "0.01".into()])]
        );
        let labels: Vec<&str> = s.variants.iter().map(|v| v.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "model=ns c=30",
                "model=ns c=40",
                "model=lans c=30",
                "model=lans c=40"
            ]
        );
        assert!(parse_vary(&["dx=0.1,".to_string()]).is_err());
        assert!(parse_vary(&["dx=0.1".to_string(), "dx=0.2".to_string()]).is_err());
        assert_eq!(
            folder_name("NS + delta-SPH (Fourtakas)"),
            "ns_delta-sph_fourtakas"
        );
        assert_eq!(folder_name("NS (eq. 7)"), "ns_eq_7");
        assert_eq!(folder_name("dx0.005"), "dx0.005");
    }
}
