//! What a run writes as it goes (the series, snapshots, VTK frames and
//! checkpoints) and where it is in its schedule of outputs.

use super::restart::fingerprint;
use crate::checkpoint::{self, Decoder, Encoder};
use crate::error::Error;
use crate::output::{series::SeriesWriter, snapshot, surface, vtk};
use crate::probe;
use crate::scene::Scene;
use crate::simulation::Simulation;
use std::path::Path;
use std::time::{Duration, Instant};

/// Where a run is in its schedule of outputs: with the simulation, what a
/// checkpoint holds.
#[derive(Default)]
pub(super) struct Schedule {
    /// The next output instant, as a multiple of `output_every`.
    pub(super) next_output: u64,
    /// The next snapshot, as an index into the sorted snapshot times.
    pub(super) next_snapshot: u64,
    /// The next VTK frame, as a multiple of `vtk_every`.
    pub(super) next_frame: u64,
    /// The next checkpoint, as a multiple of the checkpoint interval.
    pub(super) next_checkpoint: u64,
    /// The frames written: reported time and file (relative to the run folder).
    pub(super) frames: Vec<(f64, String)>,
    /// The step of the last frame (a snapshot and an output instant can
    /// fall on one step; it gets one frame).
    pub(super) last_frame_step: Option<u64>,
    /// Every file written, in order.
    pub(super) outputs: Vec<String>,
    pub(super) output_time: Duration,
    /// Wall time of the sessions before this one (a resumed run).
    pub(super) wall_before: Duration,
    pub(super) checkpoints: u64,
    /// For each body, the largest vertical force (N/m) over the initial
    /// state and every step since, and the reported time (s) it came at.
    pub(super) peak_fy: Vec<(f64, f64)>,
}

impl Schedule {
    /// Writes the schedule into a checkpoint; `wall` is this session's
    /// wall time so far, saved added to the earlier sessions'.
    pub(super) fn save(&self, e: &mut Encoder, wall: Duration) {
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
        e.u64(self.peak_fy.len() as u64);
        for (f, t) in &self.peak_fy {
            e.f64(*f);
            e.f64(*t);
        }
    }

    /// Takes the force on each body of the current state into the peaks
    /// (a non-finite force never counts).
    pub(super) fn track_peaks(&mut self, sim: &Simulation, time_origin: f64) {
        self.peak_fy
            .resize(sim.bodies.len(), (f64::NEG_INFINITY, f64::NAN));
        for (peak, b) in self.peak_fy.iter_mut().zip(&sim.bodies) {
            if b.force.y > peak.0 {
                *peak = (b.force.y, time_origin + sim.t);
            }
        }
    }

    pub(super) fn restore(d: &mut Decoder) -> Result<Schedule, String> {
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
        for _ in 0..d.u64()? {
            s.peak_fy.push((d.f64()?, d.f64()?));
        }
        Ok(s)
    }
}

/// What a run writes as it goes: the series, snapshots, VTK frames and
/// checkpoints.
pub(super) struct Writer<'a> {
    pub(super) scene: &'a Scene,
    pub(super) dir: &'a Path,
    pub(super) series: SeriesWriter,
    pub(super) schedule: Schedule,
    /// The snapshot times from the start of the simulation, sorted.
    pub(super) snapshots: Vec<f64>,
    /// The checkpoint interval (s), if any.
    pub(super) checkpoint_every: Option<f64>,
}

impl Writer<'_> {
    /// A row of `series.csv`, and a VTK frame if one is due.
    pub(super) fn record(&mut self, sim: &Simulation) -> Result<(), Error> {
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
    pub(super) fn snapshot(&mut self, sim: &Simulation) -> Result<(), Error> {
        let t0 = Instant::now();
        for p in snapshot::write(self.dir, self.scene, sim)? {
            self.schedule.outputs.push(file_name(&p));
        }
        for p in surface::write(self.dir, self.scene, sim)? {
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
    pub(super) fn checkpoint(
        &mut self,
        sim: &Simulation,
        wall: Duration,
        now: bool,
    ) -> Result<(), Error> {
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
        // How the passes summed pairs (`--pairs`): a resume must sum them
        // the same way to continue bit for bit.
        e.str(sim.pipeline.pair_sums());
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

pub(super) fn snapshot_times(scene: &Scene) -> Vec<f64> {
    let mut t: Vec<f64> = scene
        .run
        .snapshots
        .iter()
        .map(|t| t - scene.run.time_origin)
        .collect();
    t.sort_by(f64::total_cmp);
    t
}

pub(super) fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

pub(super) fn progress_bar(enabled: bool) -> Option<indicatif::ProgressBar> {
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
