//! A run against the scene's reference data: its errors and the
//! comparison plots.

use crate::error::Error;
use crate::output::plot;
use crate::output::series::{axis_label, mm, quantity_name, SeriesWriter};
use crate::output::summary::ErrorEntry;
use crate::reference::{Metrics, PointError, Reference};
use crate::scene::Comparison;
use crate::scene::Scene;
use std::path::Path;

/// A run's series column by name, as (t, value) pairs.
pub type Columns<'a> = &'a dyn Fn(&str) -> Option<Vec<(f64, f64)>>;

/// Errors against every reference dataset, and one comparison plot per
/// compared quantity.
pub(super) fn compare(
    scene: &Scene,
    series: &SeriesWriter,
    dir: &Path,
    outputs: &mut Vec<String>,
) -> Result<Vec<ErrorEntry>, Error> {
    let column = |q: &str| series.column(q);
    let compared = compared(scene, &column)?;
    let mut errors = errors_of(&compared);
    outputs.extend(pointwise_tables(scene, &compared, dir)?);
    errors.extend(super::frequency::check(scene, &column, dir, outputs)?);
    errors.extend(super::wave_height::check(scene, &column, dir, outputs)?);
    let label = format!("{} (this run, {})", scene.name, scene.model.label());
    outputs.extend(comparison_plots(scene, &[(label, &column)], dir)?);
    Ok(errors)
}

/// The quantities a scene compares, in the order it first names them.
fn compared_quantities(scene: &Scene) -> Vec<&str> {
    let mut quantities: Vec<&str> = Vec::new();
    for c in &scene.comparisons {
        if !quantities.contains(&c.quantity.as_str()) {
            quantities.push(&c.quantity);
        }
    }
    quantities
}

/// A comparison of the scene whose quantity the run has: its reference
/// data and the run at each of their points.
struct Compared<'a> {
    comparison: &'a Comparison,
    reference: Reference,
    points: Vec<PointError>,
    /// Whether the run reached every reference point up to the scene's
    /// end (`ErrorEntry::complete`).
    complete: bool,
}

/// Every comparison of the scene whose quantity the run has, in scene
/// order, each reference file read once.
fn compared<'a>(scene: &'a Scene, run: Columns) -> Result<Vec<Compared<'a>>, Error> {
    let mut out = Vec::new();
    for c in &scene.comparisons {
        let Some(series) = run(&c.quantity) else {
            continue;
        };
        let reference = Reference::load(c).map_err(|e| Error::Output(e.to_string()))?;
        let points = reference.pointwise(&series);
        let complete = reference.met_up_to(&series, scene.run.t_end);
        out.push(Compared {
            comparison: c,
            reference,
            points,
            complete,
        });
    }
    Ok(out)
}

/// The rms and largest error of a run against every reference dataset.
pub fn comparison_errors(scene: &Scene, run: Columns) -> Result<Vec<ErrorEntry>, Error> {
    Ok(errors_of(&compared(scene, run)?))
}

/// The rms and largest error of each comparison with points in the run's span.
fn errors_of(compared: &[Compared]) -> Vec<ErrorEntry> {
    let mut errors = Vec::new();
    for k in compared {
        let Some(m) = Metrics::of(&k.points) else {
            continue;
        };
        for (metric, value) in [("rms", m.rms), ("max_abs", m.max_abs)] {
            errors.push(ErrorEntry {
                reference: k.reference.name.clone(),
                quantity: k.comparison.quantity.clone(),
                metric: metric.into(),
                value,
                unit: k.comparison.unit.clone(),
                points: m.points,
                measured: None,
                theory: None,
                damping_ratio: None,
                complete: Some(k.complete),
            });
        }
    }
    errors
}

/// One table per compared quantity the run has, `compare_<quantity>.csv`
/// in `dir`: every reference point inside the run's span, of every dataset
/// the quantity is compared with, and the run there (the points of
/// `errors_of`). Returns the files written.
fn pointwise_tables(
    scene: &Scene,
    compared: &[Compared],
    dir: &Path,
) -> Result<Vec<String>, Error> {
    let mut written = Vec::new();
    for q in compared_quantities(scene) {
        let mut of_q = compared
            .iter()
            .filter(|k| k.comparison.quantity == q)
            .peekable();
        if of_q.peek().is_none() {
            continue;
        }
        let name = format!("compare_{q}.csv");
        let path = dir.join(&name);
        let mut w = csv::Writer::from_path(&path).map_err(|e| Error::csv(&path, e))?;
        w.write_record([
            "reference",
            "t",
            "reference_value",
            "run_value",
            "difference",
            "unit",
        ])
        .map_err(|e| Error::csv(&path, e))?;
        for k in of_q {
            for p in &k.points {
                let numbers = [p.t, p.reference, p.run, p.difference()].map(|x| format!("{x:e}"));
                w.write_record(
                    std::iter::once(k.reference.name.as_str())
                        .chain(numbers.iter().map(String::as_str))
                        .chain([k.comparison.unit.as_str()]),
                )
                .map_err(|e| Error::csv(&path, e))?;
            }
        }
        w.flush().map_err(|e| Error::io(&path, e))?;
        written.push(name);
    }
    Ok(written)
}

/// One plot per compared quantity, `compare_<quantity>.png` in `dir`:
/// every run given (label, columns) as a line, every reference dataset of
/// the scene as markers or a line. Returns the files written.
pub fn comparison_plots(
    scene: &Scene,
    runs: &[(String, Columns)],
    dir: &Path,
) -> Result<Vec<String>, Error> {
    let mut written = Vec::new();
    for q in compared_quantities(scene) {
        let mut curves = Vec::new();
        let mut axes = None;
        for c in scene.comparisons.iter().filter(|c| c.quantity == q) {
            let r = Reference::load(c).map_err(|e| Error::Output(e.to_string()))?;
            let scale = if c.plot_reference_axes {
                (c.t_scale, c.t_offset, c.value_scale)
            } else {
                (1.0, 0.0, 1.0)
            };
            if axes.is_none() {
                axes = Some((c.clone(), scale));
            }
            curves.push(plot::Curve {
                label: r.name.clone(),
                points: r
                    .points
                    .iter()
                    .map(|&(t, v)| ((t - scale.1) / scale.0, v / scale.2))
                    .collect(),
                style: if c.line_style {
                    plot::Style::Line
                } else {
                    plot::Style::Markers
                },
                point_labels: Vec::new(),
                bars: Vec::new(),
            });
        }
        let Some((c, (ts, t0, vs))) = axes else {
            continue;
        };
        let mut lines = Vec::new();
        for (label, run) in runs {
            if let Some(points) = run(q) {
                lines.push(plot::Curve {
                    label: label.clone(),
                    points: points
                        .iter()
                        .map(|&(t, v)| ((t - t0) / ts, v / vs))
                        .collect(),
                    style: plot::Style::Line,
                    point_labels: Vec::new(),
                    bars: Vec::new(),
                });
            }
        }
        if lines.is_empty() {
            continue;
        }
        lines.append(&mut curves);
        let (xl, yl) = if c.plot_reference_axes {
            (
                c.t_label.clone().unwrap_or_else(|| c.t_column.clone()),
                c.value_label
                    .clone()
                    .unwrap_or_else(|| c.value_column.clone()),
            )
        } else {
            (axis_label("t", "s"), axis_label(q, &c.unit))
        };
        let name = format!("compare_{q}.png");
        // One run: the title names its model and dx; several: the legend does.
        let case = if runs.len() == 1 {
            case_title(scene)
        } else {
            scene.name.clone()
        };
        plot::line_plot(
            &dir.join(&name),
            &format!("{case}: {} against reference data", quantity_name(q)),
            &xl,
            &yl,
            &lines,
            false,
        )
        .map_err(|e| Error::Output(e.to_string()))?;
        written.push(name);
    }
    Ok(written)
}

/// `body_force.png`: the fluid force on the first body against time.
pub(super) fn body_force_plot(
    scene: &Scene,
    series: &SeriesWriter,
    dir: &Path,
) -> Result<String, Error> {
    let name = "body_force.png";
    let curves: Vec<plot::Curve> = ["body_fx", "body_fy"]
        .iter()
        .filter_map(|q| {
            series.column(q).map(|points| plot::Curve {
                label: if *q == "body_fx" { "F_x" } else { "F_y" }.to_string(),
                points,
                style: plot::Style::Line,
                point_labels: Vec::new(),
                bars: Vec::new(),
            })
        })
        .collect();
    plot::line_plot(
        &dir.join(name),
        &format!(
            "{}: fluid force on the body (unfiltered)",
            case_title(scene)
        ),
        &axis_label("t", "s"),
        "force per metre of span F (N/m)",
        &curves,
        false,
    )
    .map_err(|e| Error::Output(e.to_string()))?;
    Ok(name.into())
}

/// A run's case as a plot title names it: the scene, its model and dx.
fn case_title(scene: &Scene) -> String {
    format!(
        "{} ({}, dx = {} mm)",
        scene.name,
        scene.model.label(),
        mm(scene.dx)
    )
}
