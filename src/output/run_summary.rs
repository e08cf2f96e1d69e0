//! The summary of a run (`summary.json`), built from the scene and the
//! simulation's state when the run ends.

use crate::output::summary::{BodyPeak, Counts, ErrorEntry, Provenance, Summary, TimeSplit};
use crate::scene::Scene;
use crate::simulation::Simulation;
use std::time::Duration;

/// How a run ended, beside the simulation's state: what its summary says
/// that the simulation does not know.
pub struct Ending {
    pub status: &'static str,
    pub reason: Option<String>,
    pub errors: Vec<ErrorEntry>,
    /// Wall time of every session of the run.
    pub wall_seconds: f64,
    /// Wall time spent writing outputs.
    pub output_time: Duration,
    pub max_density_deviation: f64,
    pub checkpoints_written: u64,
    /// Per body, its largest vertical force (N/m) and the reported time
    /// (s) it came at, over every step.
    pub peak_fy: Vec<(f64, f64)>,
    pub resumed_from: Option<String>,
    /// Every file written, in order.
    pub outputs: Vec<String>,
}

/// The summary of a run of `scene` that ended in the state `sim`.
pub fn finished(scene: &Scene, sim: &Simulation, end: Ending) -> Summary {
    let (fluid, wall_n, body) = sim.particles.count_by_kind();
    let timings = sim.timings;
    let wall_seconds = end.wall_seconds;
    let output_time = end.output_time;
    Summary {
        status: end.status.into(),
        reason: end.reason,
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
        errors: end.errors,
        bodies: end
            .peak_fy
            .iter()
            .enumerate()
            .map(|(k, &(f, t))| BodyPeak {
                body: k + 1,
                column: crate::scene::body_column(k, "fy"),
                peak_vertical_force: f,
                unit: "N/m".into(),
                t,
            })
            .collect(),
        t_final: scene.run.time_origin + sim.t,
        dt_first: sim.dt_first,
        dt_min: sim.dt_min,
        dt_min_limit: sim.dt_min_limit.into(),
        max_density_deviation: end.max_density_deviation,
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
        wall_corrections: sim.wall_corrections,
        neighbours_per_particle: sim.neighbours.ordered_pairs() as f64
            / sim.neighbours.len().max(1) as f64,
        neighbour_list_bytes: sim.neighbours.bytes() as u64,
        neighbour_list: list_kind(sim.neighbours.after_only()),
        checkpoints_written: end.checkpoints_written,
        resumed_from: end.resumed_from,
        outputs: end.outputs,
        // The path the run's passes took, not the one a new pipeline would.
        provenance: Provenance {
            passes_path: sim.pipeline.isa.name().into(),
            pair_sums: sim.pipeline.pair_sums().into(),
            ..provenance(scene)
        },
        ..blank(scene)
    }
}

/// `Summary::neighbour_list` of a list that holds each pair once or not.
fn list_kind(after_only: bool) -> String {
    if after_only { "each_pair_once" } else { "full" }.into()
}

/// The summary of a run of `scene` that has not taken a step: what the
/// scene says, every count and time zero.
pub fn blank(scene: &Scene) -> Summary {
    let pipeline = crate::pipeline::Pipeline::new(scene);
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
        boundary: crate::boundary::Boundary::new(scene).label(),
        integrator: scene.run.integrator.label(),
        terms: pipeline.terms().iter().map(|s| s.to_string()).collect(),
        params: scene.params.to_json(),
        errors: Vec::new(),
        bodies: Vec::new(),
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
        wall_corrections: 0,
        neighbours_per_particle: 0.0,
        neighbour_list_bytes: 0,
        neighbour_list: list_kind(pipeline.reads_each_pair_once()),
        checkpoints_written: 0,
        resumed_from: None,
        outputs: Vec::new(),
        warnings: scene.warnings(),
        provenance: provenance(scene),
    }
}

/// The provenance of a run of `scene` on the current thread pool.
fn provenance(scene: &Scene) -> Provenance {
    let set: std::collections::BTreeMap<String, String> = scene
        .params
        .0
        .iter()
        .filter(|p| p.value != p.default)
        .map(|p| (p.name.clone(), p.value.to_string()))
        .collect();
    let mut rerun = format!("splashdown run {}", scene.file.display());
    for (name, value) in &set {
        rerun += &format!(" --set {name}={value}");
    }
    // The gather's sums differ by round-off: a rerun must ask for it.
    let pair_sums = crate::pipeline::chosen_pair_sums();
    if pair_sums != "once" {
        rerun += &format!(" --pairs {pair_sums}");
    }
    Provenance {
        version: env!("CARGO_PKG_VERSION").into(),
        commit: env!("SPLASHDOWN_COMMIT").into(),
        scene_fingerprint: format!("{:016x}", crate::run::fingerprint(scene)),
        set,
        threads: rayon::current_num_threads(),
        cores: crate::workers::cores(),
        instruction_set: instruction_set(),
        passes_path: crate::lanes::Isa::chosen().name().into(),
        pair_sums: crate::pipeline::chosen_pair_sums().into(),
        rerun,
    }
}

/// The vector instructions of the CPU (found at run time) and of the build.
fn instruction_set() -> String {
    #[cfg(target_arch = "x86_64")]
    {
        let mut found = Vec::new();
        macro_rules! detect {
            ($($f:tt),*) => {$(
                if std::arch::is_x86_feature_detected!($f) {
                    found.push($f);
                }
            )*};
        }
        detect!("avx512f", "avx2", "fma", "sse4.2");
        let built = if cfg!(target_feature = "avx512f") {
            "avx512f"
        } else if cfg!(target_feature = "avx2") {
            "avx2"
        } else {
            "sse2"
        };
        format!("x86_64: {} (built for {built})", found.join(" "))
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        std::env::consts::ARCH.to_string()
    }
}
