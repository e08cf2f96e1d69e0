//! The `run` and `check` jobs: a scene through the whole flow, from setup
//! to the summary (interface.md, "Output of run").

use crate::checkpoint::{self, Decoder, Encoder};
use crate::error::{Error, InputError};
use crate::output::summary::{Counts, ErrorEntry, Summary, TimeSplit};
use crate::output::{plot, series::SeriesWriter, snapshot, vtk};
use crate::probe;
use crate::reference::Reference;
use crate::scene::Scene;
use crate::simulation::Simulation;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How a run is carried out.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// The output folder.
    pub out: PathBuf,
    /// Draw a progress bar (on a terminal only).
    pub progress: bool,
    /// Interval (s of simulated time) between checkpoints; overrides the
    /// scene's `checkpoint_every`.
    pub checkpoint_every: Option<f64>,
    /// Continue from the newest checkpoint in `out`.
    pub resume: bool,
    /// When this becomes true (Ctrl-C), the run stops after the step in
    /// progress: every output flushed, a final checkpoint written.
    pub stop: Option<&'static AtomicBool>,
}

/// How a run ended.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub summary: Summary,
    pub healthy: bool,
    /// Stopped by `RunOptions::stop` before its end (resumable).
    pub interrupted: bool,
    /// What `series.csv` holds: its columns and rows.
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

/// Where a run is in its schedule of outputs: with the simulation, what a
/// checkpoint holds.
#[derive(Default)]
struct Schedule {
    /// The next output instant, as a multiple of `output_every`.
    next_output: u64,
    /// The next snapshot, as an index into the sorted snapshot times.
    next_snapshot: u64,
    /// The next VTK frame, as a multiple of `vtk_every`.
    next_frame: u64,
    /// The next checkpoint, as a multiple of the checkpoint interval.
    next_checkpoint: u64,
    /// The frames written: reported time and file (relative to the run folder).
    frames: Vec<(f64, String)>,
    /// The step of the last frame (a snapshot and an output instant can
    /// fall on one step; it gets one frame).
    last_frame_step: Option<u64>,
    /// Every file written, in order.
    outputs: Vec<String>,
    output_time: Duration,
    /// Wall time of the sessions before this one (a resumed run).
    wall_before: Duration,
    checkpoints: u64,
}

impl Schedule {
    /// Writes the schedule into a checkpoint; `wall` is this session's
    /// wall time so far, saved added to the earlier sessions'.
    fn save(&self, e: &mut Encoder, wall: Duration) {
        for v in [
            self.next_output,
            self.next_snapshot,
            self.next_frame,
            self.next_checkpoint,
        ] {
            e.u64(v);
        }
        e.u64(self.frames.len() as u64);
        for (t, f) in &self.frames {
            e.f64(*t);
            e.str(f);
        }
        e.u64(self.last_frame_step.map_or(u64::MAX, |s| s));
        e.u64(self.outputs.len() as u64);
        for o in &self.outputs {
            e.str(o);
        }
        e.u64(self.output_time.as_nanos() as u64);
        e.u64((self.wall_before + wall).as_nanos() as u64);
        e.u64(self.checkpoints);
    }

    fn restore(d: &mut Decoder) -> Result<Schedule, String> {
        let mut s = Schedule {
            next_output: d.u64()?,
            next_snapshot: d.u64()?,
            next_frame: d.u64()?,
            next_checkpoint: d.u64()?,
            ..Schedule::default()
        };
        for _ in 0..d.u64()? {
            s.frames.push((d.f64()?, d.str()?));
        }
        s.last_frame_step = Some(d.u64()?).filter(|&v| v != u64::MAX);
        for _ in 0..d.u64()? {
            s.outputs.push(d.str()?);
        }
        s.output_time = Duration::from_nanos(d.u64()?);
        s.wall_before = Duration::from_nanos(d.u64()?);
        s.checkpoints = d.u64()?;
        Ok(s)
    }
}

/// What a run writes as it goes: the series, snapshots, VTK frames and
/// checkpoints.
struct Writer<'a> {
    scene: &'a Scene,
    dir: &'a Path,
    series: SeriesWriter,
    schedule: Schedule,
    /// The snapshot times from the start of the simulation, sorted.
    snapshots: Vec<f64>,
    /// The checkpoint interval (s), if any.
    checkpoint_every: Option<f64>,
}

impl Writer<'_> {
    /// A row of `series.csv`, and a VTK frame if one is due.
    fn record(&mut self, sim: &Simulation) -> Result<(), Error> {
        let t0 = Instant::now();
        self.series.write(probe::sample(self.scene, sim))?;
        self.schedule.output_time += t0.elapsed();
        if let Some(every) = self.scene.run.vtk_every {
            let s = &mut self.schedule;
            if sim.t >= s.next_frame as f64 * every * (1.0 - 1e-12) {
                while s.next_frame as f64 * every <= sim.t * (1.0 + 1e-12) {
                    s.next_frame += 1;
                }
                self.frame(sim)?;
            }
        }
        Ok(())
    }

    /// A particle snapshot (CSV and PNG) and a VTK frame.
    fn snapshot(&mut self, sim: &Simulation) -> Result<(), Error> {
        let t0 = Instant::now();
        for p in snapshot::write(self.dir, self.scene, sim)? {
            self.schedule.outputs.push(file_name(&p));
        }
        self.schedule.output_time += t0.elapsed();
        self.frame(sim)
    }

    /// A VTK frame of the current state, and the collection rewritten.
    fn frame(&mut self, sim: &Simulation) -> Result<(), Error> {
        let s = &mut self.schedule;
        if s.last_frame_step == Some(sim.steps) {
            return Ok(());
        }
        let t0 = Instant::now();
        let t = self.scene.run.time_origin + sim.t;
        let index = s.frames.len();
        let title = format!("{} t = {t} s", self.scene.name);
        vtk::write(self.dir, index, &title, &sim.particles)?;
        s.frames.push((t, vtk::frame_name(index)));
        vtk::write_collection(self.dir, &s.frames)?;
        s.outputs.push(vtk::frame_name(index));
        if index == 0 {
            s.outputs.push(vtk::COLLECTION.into());
        }
        s.last_frame_step = Some(sim.steps);
        s.output_time += t0.elapsed();
        Ok(())
    }

    /// Writes a checkpoint if one is due (or `now`), after the last step.
    fn checkpoint(&mut self, sim: &Simulation, wall: Duration, now: bool) -> Result<(), Error> {
        let s = &mut self.schedule;
        let due = self
            .checkpoint_every
            .filter(|every| sim.t >= s.next_checkpoint as f64 * every * (1.0 - 1e-12));
        if let Some(every) = due {
            while s.next_checkpoint as f64 * every <= sim.t * (1.0 + 1e-12) {
                s.next_checkpoint += 1;
            }
        } else if !now {
            return Ok(());
        }
        let t0 = Instant::now();
        s.checkpoints += 1;
        let folder = checkpoint::folder(self.dir);
        let name = checkpoint::file_name(sim.steps);
        let mut e = Encoder::create(&folder, &name).map_err(|err| Error::io(&folder, err))?;
        e.u64(fingerprint(self.scene));
        e.u64(self.series.bytes()?);
        e.u64(self.series.rows.len() as u64);
        s.save(&mut e, wall);
        sim.save(&mut e);
        e.finish().map_err(|err| Error::io(&folder, err))?;
        checkpoint::prune(&folder);
        s.output_time += t0.elapsed();
        Ok(())
    }
}

/// A hash of what makes a run's results: the scene as validated, without
/// what only says where things are or when outputs are written (the
/// script's name and path as spelt on the command line, its line numbers,
/// the folders of the reference files, the frame and checkpoint intervals).
fn fingerprint(scene: &Scene) -> u64 {
    let mut s = scene.clone();
    s.run.checkpoint_every = None;
    s.run.vtk_every = None;
    s.file = PathBuf::new();
    s.name = String::new();
    s.lines = Default::default();
    for c in &mut s.comparisons {
        c.file = c.file.file_name().map(PathBuf::from).unwrap_or_default();
    }
    // Every `line: N` of the pieces of the scene, as Debug spells them.
    let text = format!("{s:?}");
    let mut kept = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(i) = rest.find("line: ") {
        kept += &rest[..i];
        rest = rest[i + 6..].trim_start_matches(|c: char| c.is_ascii_digit());
    }
    kept += rest;
    checkpoint::fnv1a(kept.as_bytes())
}

/// The state a run starts from: fresh, or a checkpoint's.
enum Start<'a> {
    Ready(Box<Simulation>, Writer<'a>, Option<String>),
    /// The initial state is unhealthy: the run ends before its first step.
    Unhealthy(Outcome),
}

fn fresh<'a>(scene: &'a Scene, dir: &'a Path, every: Option<f64>) -> Result<Start<'a>, Error> {
    let series = SeriesWriter::create(&dir.join("series.csv"), scene.series_columns())?;
    let sim = match Simulation::new(scene) {
        Ok(sim) => sim,
        Err(unstable) => {
            let summary = Summary {
                status: "unstable".into(),
                reason: Some(format!("the initial state is unhealthy: {unstable}")),
                ..blank_summary(scene)
            };
            summary.write(&dir.join("summary.json"))?;
            return Ok(Start::Unhealthy(Outcome {
                summary,
                healthy: false,
                interrupted: false,
                columns: series.columns,
                rows: series.rows,
            }));
        }
    };
    let mut w = Writer {
        scene,
        dir,
        series,
        schedule: Schedule {
            next_output: 1,
            next_checkpoint: 1,
            outputs: vec!["series.csv".into()],
            ..Schedule::default()
        },
        snapshots: snapshot_times(scene),
        checkpoint_every: every,
    };
    w.record(&sim)?;
    Ok(Start::Ready(Box::new(sim), w, None))
}

/// The run in the state of the newest readable checkpoint in `dir`.
fn resume<'a>(scene: &'a Scene, dir: &'a Path, every: Option<f64>) -> Result<Start<'a>, Error> {
    let folder = checkpoint::folder(dir);
    let found = checkpoint::list(&folder);
    if found.is_empty() {
        return Err(InputError::new(
            dir,
            format!("--resume: no checkpoint in {}", folder.display()),
        )
        .hint("give the folder of a run that wrote checkpoints (--checkpoint-every SECONDS, checkpoint_every() in the scene, or a run stopped by Ctrl-C)")
        .into());
    }
    let mut problems = Vec::new();
    for (_, path) in &found {
        let read = |d: &mut Decoder| -> Result<_, String> {
            if d.u64()? != fingerprint(scene) {
                return Err("mismatch".into());
            }
            let bytes = d.u64()?;
            let rows = d.u64()?;
            let schedule = Schedule::restore(d)?;
            let sim = Simulation::restore(scene, d)?;
            if !d.is_done() {
                return Err("it has bytes after its last field".into());
            }
            Ok((bytes, rows, schedule, sim))
        };
        match Decoder::open(path).and_then(|mut d| read(&mut d)) {
            Ok((bytes, rows, schedule, sim)) => {
                let series =
                    SeriesWriter::resume(&dir.join("series.csv"), scene.series_columns(), bytes)?;
                if series.rows.len() as u64 != rows {
                    return Err(Error::Output(format!(
                        "{}: {} rows up to the checkpoint, which recorded {rows}",
                        dir.join("series.csv").display(),
                        series.rows.len()
                    )));
                }
                let w = Writer {
                    scene,
                    dir,
                    series,
                    schedule,
                    snapshots: snapshot_times(scene),
                    checkpoint_every: every,
                };
                if !w.schedule.frames.is_empty() {
                    vtk::write_collection(dir, &w.schedule.frames)?;
                }
                let name = file_name(path);
                return Ok(Start::Ready(Box::new(sim), w, Some(name)));
            }
            Err(e) if e == "mismatch" => {
                return Err(InputError::new(
                    &scene.file,
                    format!(
                        "--resume: {} was written by a different scene or different --set values",
                        path.display()
                    ),
                )
                .hint("resume with the scene file and --set values of the interrupted run, or start afresh without --resume")
                .into());
            }
            Err(e) => problems.push(format!("{}: {e}", path.display())),
        }
    }
    Err(Error::Output(format!(
        "--resume: no checkpoint in {} can be read ({})",
        folder.display(),
        problems.join("; ")
    )))
}

fn snapshot_times(scene: &Scene) -> Vec<f64> {
    let mut t: Vec<f64> = scene
        .run
        .snapshots
        .iter()
        .map(|t| t - scene.run.time_origin)
        .collect();
    t.sort_by(f64::total_cmp);
    t
}

/// Runs a scene to its end or until it goes unstable, writing every output
/// as it goes. An unstable run keeps what it wrote and still writes its
/// summary and plots; only an output failure is an `Err`. With
/// `opts.resume`, continues from the newest checkpoint in `opts.out`.
pub fn run(scene: &Scene, opts: &RunOptions) -> Result<Outcome, Error> {
    let wall = Instant::now();
    let dir = &opts.out;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let every = opts.checkpoint_every.or(scene.run.checkpoint_every);
    let start = if opts.resume {
        resume(scene, dir, every)?
    } else {
        fresh(scene, dir, every)?
    };
    let (mut sim, mut w, resumed_from) = match start {
        Start::Ready(sim, w, from) => (sim, w, from),
        Start::Unhealthy(outcome) => return Ok(outcome),
    };
    let duration = scene.duration();
    let output_every = scene.run.output_every;
    let steps_before = sim.steps;
    let bar = progress_bar(opts.progress);
    let mut failure = None;
    let mut interrupted = false;
    // Each step is clipped so that output instants, snapshots and the end
    // are hit exactly (checkpoints are not: they come after the first step
    // at or after their instant, and change nothing).
    loop {
        let snaps = w.snapshots.len() as u64;
        while w.schedule.next_snapshot < snaps
            && w.snapshots[w.schedule.next_snapshot as usize] <= sim.t + 1e-12
        {
            w.snapshot(&sim)?;
            w.schedule.next_snapshot += 1;
        }
        if sim.t >= duration * (1.0 - 1e-12) {
            break;
        }
        if opts.stop.is_some_and(|s| s.load(Ordering::SeqCst)) {
            w.checkpoint(&sim, wall.elapsed(), true)?;
            interrupted = true;
            break;
        }
        w.checkpoint(&sim, wall.elapsed(), false)?;
        let s = &w.schedule;
        let mut target = (s.next_output as f64 * output_every).min(duration);
        if s.next_snapshot < snaps {
            target = target.min(w.snapshots[s.next_snapshot as usize]);
        }
        if let Err(unstable) = sim.step(target - sim.t) {
            // The state it stopped in, for the diagnosis.
            w.record(&sim)?;
            w.snapshot(&sim)?;
            failure = Some(unstable.reason);
            break;
        }
        let next = w.schedule.next_output as f64 * output_every;
        if sim.t >= next * (1.0 - 1e-12) || sim.t >= duration * (1.0 - 1e-12) {
            w.record(&sim)?;
            while w.schedule.next_output as f64 * output_every <= sim.t * (1.0 + 1e-12) {
                w.schedule.next_output += 1;
            }
            if let Some(bar) = &bar {
                let done = (sim.t / duration).clamp(0.0, 1.0);
                bar.set_position((done * 1000.0) as u64);
                let rate =
                    (sim.steps - steps_before) as f64 / wall.elapsed().as_secs_f64().max(1e-9);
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
    let mut outputs = std::mem::take(&mut w.schedule.outputs);
    let errors = compare(scene, &w.series, dir, &mut outputs)?;
    if !scene.bodies.is_empty() {
        outputs.push(body_force_plot(scene, &w.series, dir)?);
    }
    let output_time = w.schedule.output_time + t0.elapsed();
    let wall_seconds = (w.schedule.wall_before + wall.elapsed()).as_secs_f64();
    let (fluid, wall_n, body) = sim.particles.count_by_kind();
    let series = w.series;
    let max_dev = series
        .column("max_density_deviation")
        .map(|c| c.iter().map(|p| p.1).fold(0.0, f64::max))
        .unwrap_or(0.0);
    let timings = sim.timings;
    let healthy = failure.is_none() && !interrupted;
    let (status, reason) = if interrupted {
        (
            "interrupted",
            Some(format!(
                "stopped at t = {:.6} s (step {}); resume with: splashdown run {} --resume {} (and the same --set values)",
                scene.run.time_origin + sim.t,
                sim.steps,
                scene.file.display(),
                dir.display()
            )),
        )
    } else if healthy {
        ("ok", None)
    } else {
        ("unstable", failure)
    };
    let summary = Summary {
        status: status.into(),
        reason,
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
        checkpoints_written: w.schedule.checkpoints,
        resumed_from,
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
        interrupted,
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
        checkpoints_written: 0,
        resumed_from: None,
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
    s += &format!(
        "estimate     about {:.2e} steps, {:.3} GB of memory\n",
        scene.estimate_steps(),
        scene.estimate_bytes() / 1e9
    );
    s += &match scene.run.vtk_every {
        Some(every) => format!(
            "frames       ParaView frames (frames.pvd) every {every} s and at the snapshots\n"
        ),
        None => "frames       ParaView frames (frames.pvd) at the snapshots\n".to_string(),
    };
    if let Some(every) = scene.run.checkpoint_every {
        s += &format!(
            "checkpoints  every {every} s of simulated time (--checkpoint-every overrides)\n"
        );
    }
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
