//! The `run` and `check` jobs: a scene through the whole flow, from setup
//! to the summary (docs/interface.md, "Output of run").

mod compare;
mod describe;
mod frequency;
mod restart;
mod wave_height;
mod writer;

pub use compare::{comparison_errors, comparison_plots, Columns};
pub use describe::describe;
pub use restart::{fingerprint, previous, Previous};

use crate::error::Error;
use crate::output::run_summary::{self, Ending};
use crate::output::summary::Summary;
use crate::scene::Scene;
use compare::{body_force_plot, compare};
use restart::{fresh, resume, Start};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use writer::progress_bar;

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

/// Runs a scene to its end or until it goes unstable, writing every output
/// as it goes. An unstable run keeps what it wrote and still writes its
/// summary and plots; only an output failure is an `Err`. With
/// `opts.resume`, continues from the newest checkpoint in `opts.out`.
///
/// A failure to write leaves what was written and, where it can still be
/// written, a `summary.json` with status `failed` saying why.
pub fn run(scene: &Scene, opts: &RunOptions) -> Result<Outcome, Error> {
    let dir = &opts.out;
    std::fs::create_dir_all(dir).map_err(|e| Error::folder(dir, e))?;
    run_in(scene, opts).inspect_err(|e| {
        let summary = Summary {
            status: "failed".into(),
            reason: Some(e.to_string()),
            ..run_summary::blank(scene)
        };
        // Best effort: on a full disk this may fail too, and then leaves
        // no half-written summary.
        let path = dir.join("summary.json");
        if summary.write(&path).is_err() {
            std::fs::remove_file(&path).ok();
        }
    })
}

fn run_in(scene: &Scene, opts: &RunOptions) -> Result<Outcome, Error> {
    let wall = Instant::now();
    let dir = &opts.out;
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
        let stepped = sim.step(target - sim.t);
        // Every step's force, for the peak in the summary (a slam's peak
        // may last fewer steps than lie between output instants).
        w.schedule.track_peaks(&sim, scene.run.time_origin);
        if let Err(unstable) = stepped {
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
    let series = w.series;
    let max_dev = series
        .column("max_density_deviation")
        .map(|c| c.iter().map(|p| p.1).fold(0.0, f64::max))
        .unwrap_or(0.0);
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
    outputs.push("summary.json".into());
    let summary = run_summary::finished(
        scene,
        &sim,
        Ending {
            status,
            reason,
            errors,
            wall_seconds,
            output_time,
            max_density_deviation: max_dev,
            checkpoints_written: w.schedule.checkpoints,
            peak_fy: w.schedule.peak_fy.clone(),
            resumed_from,
            outputs,
        },
    );
    summary.write(&dir.join("summary.json"))?;
    Ok(Outcome {
        summary,
        healthy,
        interrupted,
        columns: series.columns,
        rows: series.rows,
    })
}
