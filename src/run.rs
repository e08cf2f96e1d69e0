//! The `run` and `check` jobs: a scene through the whole flow, from setup
//! to the summary (interface.md, "Output of run").

use crate::error::Error;
use crate::output::summary::{Counts, ErrorEntry, Summary, TimeSplit};
use crate::output::{plot, series::SeriesWriter, snapshot};
use crate::probe;
use crate::reference::Reference;
use crate::scene::Scene;
use crate::simulation::Simulation;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How a run is carried out.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// The output folder.
    pub out: PathBuf,
    /// Draw a progress bar (on a terminal only).
    pub progress: bool,
}

/// How a run ended.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub summary: Summary,
    pub healthy: bool,
    /// What `series.csv` holds: its columns and rows.
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

/// Runs a scene to its end or until it goes unstable, writing every output
/// as it goes. An unstable run keeps what it wrote and still writes its
/// summary and plots; only an output failure is an `Err`.
pub fn run(scene: &Scene, opts: &RunOptions) -> Result<Outcome, Error> {
    let wall = Instant::now();
    let dir = &opts.out;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut series = SeriesWriter::create(&dir.join("series.csv"), scene.series_columns())?;
    let mut outputs = vec!["series.csv".to_string()];
    let mut output_time = Duration::ZERO;

    let mut sim = match Simulation::new(scene) {
        Ok(sim) => sim,
        Err(unstable) => {
            let summary = Summary {
                status: "unstable".into(),
                reason: Some(format!("the initial state is unhealthy: {unstable}")),
                ..blank_summary(scene)
            };
            summary.write(&dir.join("summary.json"))?;
            return Ok(Outcome {
                summary,
                healthy: false,
                columns: series.columns,
                rows: series.rows,
            });
        }
    };
    let duration = scene.duration();
    let every = scene.run.output_every;
    let mut snapshots: Vec<f64> = scene
        .run
        .snapshots
        .iter()
        .map(|t| t - scene.run.time_origin)
        .collect();
    snapshots.sort_by(f64::total_cmp);
    let mut next_snapshot = 0;
    let mut next_output = 1;
    let bar = progress_bar(opts.progress);

    let record = |sim: &Simulation, series: &mut SeriesWriter| -> Result<Duration, Error> {
        let t0 = Instant::now();
        series.write(probe::sample(scene, sim))?;
        Ok(t0.elapsed())
    };
    output_time += record(&sim, &mut series)?;
    let mut failure = None;
    // Each step is clipped so that output instants, snapshots and the end
    // are hit exactly.
    loop {
        while next_snapshot < snapshots.len() && snapshots[next_snapshot] <= sim.t + 1e-12 {
            let t0 = Instant::now();
            for p in snapshot::write(dir, scene, &sim)? {
                outputs.push(file_name(&p));
            }
            output_time += t0.elapsed();
            next_snapshot += 1;
        }
        if sim.t >= duration * (1.0 - 1e-12) {
            break;
        }
        let mut target = (next_output as f64 * every).min(duration);
        if next_snapshot < snapshots.len() {
            target = target.min(snapshots[next_snapshot]);
        }
        if let Err(unstable) = sim.step(target - sim.t) {
            // The state it stopped in, for the diagnosis.
            output_time += record(&sim, &mut series)?;
            let t0 = Instant::now();
            for p in snapshot::write(dir, scene, &sim)? {
                outputs.push(file_name(&p));
            }
            output_time += t0.elapsed();
            failure = Some(unstable.reason);
            break;
        }
        if sim.t >= next_output as f64 * every * (1.0 - 1e-12) || sim.t >= duration * (1.0 - 1e-12)
        {
            output_time += record(&sim, &mut series)?;
            while next_output as f64 * every <= sim.t * (1.0 + 1e-12) {
                next_output += 1;
            }
            if let Some(bar) = &bar {
                let done = (sim.t / duration).clamp(0.0, 1.0);
                bar.set_position((done * 1000.0) as u64);
                let rate = sim.steps as f64 / wall.elapsed().as_secs_f64().max(1e-9);
                bar.set_message(format!(
                    "t = {:.4} s  {:.0} steps/s",
                    scene.run.time_origin + sim.t,
                    rate
                ));
            }
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }

    let t0 = Instant::now();
    let errors = compare(scene, &series, dir, &mut outputs)?;
    if !scene.bodies.is_empty() {
        outputs.push(body_force_plot(scene, &series, dir)?);
    }
    output_time += t0.elapsed();
    let wall_seconds = wall.elapsed().as_secs_f64();
    let (fluid, wall_n, body) = sim.particles.count_by_kind();
    let max_dev = series
        .column("max_density_deviation")
        .map(|c| c.iter().map(|p| p.1).fold(0.0, f64::max))
        .unwrap_or(0.0);
    let timings = sim.timings;
    let healthy = failure.is_none();
    let summary = Summary {
        status: if healthy { "ok" } else { "unstable" }.into(),
        reason: failure,
        steps: sim.steps,
        wall_seconds,
        simulated_seconds: sim.t,
        particles: Counts {
            fluid,
            wall: wall_n,
            body,
        },
        particle_steps_per_second: sim.particles.len() as f64 * sim.steps as f64
            / wall_seconds.max(1e-9),
        errors,
        t_final: scene.run.time_origin + sim.t,
        dt_first: sim.dt_first,
        dt_min: sim.dt_min,
        dt_min_limit: sim.dt_min_limit.into(),
        max_density_deviation: max_dev,
        time_split_seconds: TimeSplit {
            neighbours: timings.neighbours.as_secs_f64(),
            forces: (timings.continuity + timings.momentum + timings.filter).as_secs_f64(),
            continuity: timings.continuity.as_secs_f64(),
            momentum: timings.momentum.as_secs_f64(),
            filter: timings.filter.as_secs_f64(),
            integrate: timings.integrate.as_secs_f64(),
            bodies: timings.bodies.as_secs_f64(),
            health: timings.health.as_secs_f64(),
            output: output_time.as_secs_f64(),
        },
        neighbour_builds: sim.rebuilds,
        neighbours_per_particle: sim.neighbours.pairs() as f64 / sim.neighbours.len().max(1) as f64,
        neighbour_list_bytes: sim.neighbours.bytes() as u64,
        outputs: {
            outputs.push("summary.json".into());
            outputs
        },
        ..blank_summary(scene)
    };
    summary.write(&dir.join("summary.json"))?;
    Ok(Outcome {
        summary,
        healthy,
        columns: series.columns,
        rows: series.rows,
    })
}

fn blank_summary(scene: &Scene) -> Summary {
    Summary {
        scene: scene.name.clone(),
        scene_file: scene.file.display().to_string(),
        status: String::new(),
        reason: None,
        steps: 0,
        wall_seconds: 0.0,
        simulated_seconds: 0.0,
        particles: Counts::default(),
        particle_steps_per_second: 0.0,
        model: scene.model.label(),
        terms: crate::pipeline::Pipeline::new(scene)
            .terms()
            .iter()
            .map(|s| s.to_string())
            .collect(),
        params: scene.params.to_json(),
        errors: Vec::new(),
        t_final: scene.run.time_origin,
        threads: rayon::current_num_threads(),
        kernel: scene.kernel.name().into(),
        dx: scene.dx,
        h: scene.h(),
        sound_speed: scene.fluid.c,
        dt_first: 0.0,
        dt_min: 0.0,
        dt_min_limit: String::new(),
        max_density_deviation: 0.0,
        time_split_seconds: TimeSplit::default(),
        neighbour_builds: 0,
        neighbours_per_particle: 0.0,
        neighbour_list_bytes: 0,
        outputs: Vec::new(),
        warnings: scene.warnings(),
    }
}

/// A run's series column by name, as (t, value) pairs.
pub type Columns<'a> = &'a dyn Fn(&str) -> Option<Vec<(f64, f64)>>;

/// Errors against every reference dataset, and one comparison plot per
/// compared quantity.
fn compare(
    scene: &Scene,
    series: &SeriesWriter,
    dir: &Path,
    outputs: &mut Vec<String>,
) -> Result<Vec<ErrorEntry>, Error> {
    let column = |q: &str| series.column(q);
    let errors = comparison_errors(scene, &column)?;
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

/// The rms and largest error of a run against every reference dataset.
pub fn comparison_errors(scene: &Scene, run: Columns) -> Result<Vec<ErrorEntry>, Error> {
    let mut errors = Vec::new();
    for c in &scene.comparisons {
        let Some(points) = run(&c.quantity) else {
            continue;
        };
        let r = Reference::load(c).map_err(|e| Error::Output(e.to_string()))?;
        if let Some(m) = r.metrics(&points) {
            for (metric, value) in [("rms", m.rms), ("max_abs", m.max_abs)] {
                errors.push(ErrorEntry {
                    reference: r.name.clone(),
                    quantity: c.quantity.clone(),
                    metric: metric.into(),
                    value,
                    unit: c.unit.clone(),
                    points: m.points,
                });
            }
        }
    }
    Ok(errors)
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
                });
            }
        }
        if lines.is_empty() {
            continue;
        }
        lines.append(&mut curves);
        let (xl, yl) = if c.plot_reference_axes {
            (c.t_column.clone(), c.value_column.clone())
        } else {
            ("t (s)".to_string(), format!("{q} ({})", c.unit))
        };
        let name = format!("compare_{q}.png");
        plot::line_plot(
            &dir.join(&name),
            &format!("{}: {q} against reference data", scene.name),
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
fn body_force_plot(scene: &Scene, series: &SeriesWriter, dir: &Path) -> Result<String, Error> {
    let name = "body_force.png";
    let curves: Vec<plot::Curve> = ["body_fx", "body_fy"]
        .iter()
        .filter_map(|q| {
            series.column(q).map(|points| plot::Curve {
                label: q.to_string(),
                points,
                style: plot::Style::Line,
                point_labels: Vec::new(),
            })
        })
        .collect();
    plot::line_plot(
        &dir.join(name),
        &format!("{}: fluid force on the body (unfiltered)", scene.name),
        "t (s)",
        "force (N/m)",
        &curves,
        false,
    )
    .map_err(|e| Error::Output(e.to_string()))?;
    Ok(name.into())
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn progress_bar(enabled: bool) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !enabled || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(1000);
    let style = indicatif::ProgressStyle::with_template(
        "{bar:40} {percent:>3}%  {msg}  elapsed {elapsed}  left {eta}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    Some(bar)
}

/// What `check` prints: what would run, without running it.
pub fn describe(scene: &Scene) -> String {
    let mut s = String::new();
    let (fluid, wall, body) = crate::setup::particles(scene).count_by_kind();
    let pipeline = crate::pipeline::Pipeline::new(scene);
    s += &format!("scene        {} ({})\n", scene.name, scene.file.display());
    s += &format!("particles    fluid {fluid}, wall {wall}, body {body}\n");
    for (i, b) in scene.bodies.iter().enumerate() {
        s += &format!(
            "body {}       {:?} at ({}, {}), mass {:.4} kg/m, inertia {:.4e} kg m, velocity ({}, {}) m/s\n",
            i + 1,
            b.shape,
            b.centre[0],
            b.centre[1],
            b.mass,
            b.inertia,
            b.velocity[0],
            b.velocity[1]
        );
    }
    s += &format!(
        "resolution   dx = {} m, kernel {} with h = {} dx = {:.6} m (support {:.6} m)\n",
        scene.dx,
        scene.kernel.name(),
        scene.h_over_dx,
        scene.h(),
        pipeline.support()
    );
    s += &format!(
        "fluid        rho0 = {} kg/m^3, c = {} m/s, mu = {} Pa s, eos {}, gravity ({}, {}) m/s^2\n",
        scene.fluid.rho0,
        scene.fluid.c,
        scene.fluid.mu,
        scene.fluid.eos.name(),
        scene.fluid.gravity[0],
        scene.fluid.gravity[1]
    );
    match Simulation::new(scene) {
        Ok(sim) => {
            s += &format!(
                "first dt     {:.4e} s (CFL {})\n",
                sim.dt_first, scene.run.cfl
            )
        }
        Err(e) => s += &format!("first dt     none: the initial state is unhealthy: {e}\n"),
    }
    s += &format!(
        "time         {} s to {} s, output every {} s\n",
        scene.run.time_origin, scene.run.t_end, scene.run.output_every
    );
    s += &format!("model        {}\n", scene.model.label());
    for w in scene.warnings() {
        s += &format!("warning      {w}\n");
    }
    s += &format!("passes       {}\n", pipeline.terms().join(", "));
    s += &format!("series       {}\n", scene.series_columns().join(", "));
    for c in &scene.comparisons {
        s += &format!("reference    {} vs {}\n", c.quantity, c.file.display());
    }
    if !scene.run.snapshots.is_empty() {
        let ts: Vec<String> = scene
            .run
            .snapshots
            .iter()
            .map(|&t| {
                if t > scene.run.t_end {
                    format!("{t} (after t_end: not taken)")
                } else {
                    format!("{t}")
                }
            })
            .collect();
        s += &format!("snapshots    at t = {} s\n", ts.join(", "));
    }
    s += "params      ";
    for p in &scene.params.0 {
        s += &format!(" {}={}", p.name, p.value);
    }
    s.push('\n');
    s
}
