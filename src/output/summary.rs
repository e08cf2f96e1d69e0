//! `summary.json`: what a run was, how it ended, what it cost and how far
//! it is from the reference data (docs/interface.md).

use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct Counts {
    pub fluid: usize,
    pub wall: usize,
    pub body: usize,
}

/// One error of the run against one reference dataset.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ErrorEntry {
    /// The reference file's stem.
    pub reference: String,
    /// The series column compared.
    pub quantity: String,
    /// "rms" or "max_abs".
    pub metric: String,
    pub value: f64,
    pub unit: String,
    /// Reference points inside the run's time span (for a frequency, the
    /// whole periods measured).
    pub points: usize,
    /// A frequency check's measured and theoretical frequency (Hz) and the
    /// measured damping ratio (`compare_frequency`; absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measured: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theory: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
    /// Of an rms or max_abs entry: whether the run's series reached every
    /// point of the reference up to the scene's end (`t_end`), as a whole
    /// run does; a run that stopped early keeps its error in a sweep only
    /// then (absent for the checks against a theory).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub complete: Option<bool>,
}

impl ErrorEntry {
    /// A comparison with a theory: `metric` "relative", the value
    /// measured / theory - 1, over `points` (the reference named with the
    /// series column it reads).
    pub fn relative(
        reference: &str,
        column: &str,
        quantity: &str,
        measured: f64,
        theory: f64,
        points: usize,
    ) -> Self {
        ErrorEntry {
            reference: format!("{reference} ({column})"),
            quantity: quantity.into(),
            metric: "relative".into(),
            value: measured / theory - 1.0,
            unit: "1".into(),
            points,
            measured: Some(measured),
            theory: Some(theory),
            damping_ratio: None,
            complete: None,
        }
    }
}

/// The peak vertical force on one body over a run.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct BodyPeak {
    /// The body's number (1 for the first, as in `body<k>_pressure_*`).
    pub body: usize,
    /// Its `series.csv` column of the vertical force.
    pub column: String,
    /// The largest vertical force F_y (N/m) over the initial state and
    /// every step (not only the output instants), and the reported time
    /// (s) of the step that gave it.
    pub peak_vertical_force: f64,
    pub unit: String,
    pub t: f64,
}

/// Wall seconds per part of the step.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct TimeSplit {
    /// Grid builds, particle reordering and neighbour lists.
    pub neighbours: f64,
    /// The force passes: `continuity` + `momentum` (+ `filter`).
    pub forces: f64,
    /// The continuity pass (eq. 6, with density diffusion if any).
    pub continuity: f64,
    /// The equation of state and the momentum pass (eqs. 7, 8, 17).
    pub momentum: f64,
    /// The filter pass of LANS and XSPH (0 when the model has none).
    pub filter: f64,
    pub integrate: f64,
    pub bodies: f64,
    pub health: f64,
    pub output: f64,
}

/// What a reader needs to rerun a run: the program, the scene, the
/// parameters and the machine.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct Provenance {
    /// The program's version (Cargo.toml) and the git commit it was built
    /// from ("unknown" when built outside a git checkout).
    pub version: String,
    pub commit: String,
    /// The scene's fingerprint: a hash of the scene as validated (16 hex
    /// digits), the same for the same script and parameters wherever the
    /// script lies; `--resume` checks it.
    pub scene_fingerprint: String,
    /// Every parameter whose value is not the script's default, as `--set`
    /// gives it.
    pub set: std::collections::BTreeMap<String, String>,
    /// The worker threads of the run and the cores of the machine.
    pub threads: usize,
    pub cores: usize,
    /// The CPU's vector instructions found at run time, and what the
    /// binary was compiled for, e.g. "x86_64: avx512f avx2 fma (built for sse2)".
    pub instruction_set: String,
    /// The instructions the passes ran on: "avx2" or "portable"
    /// (`--isa`, `crate::lanes`).
    #[serde(default)]
    pub passes_path: String,
    /// How the continuity, momentum and filter passes summed pairs: "once" or
    /// "gather" (`--pairs`, `crate::pipeline`); absent before 17 December
    /// 2026, when every pass was a gather.
    #[serde(default)]
    pub pair_sums: String,
    /// The command that reruns it.
    pub rerun: String,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    pub scene: String,
    /// The scene script the run came from (as given on the command line).
    pub scene_file: String,
    /// "ok", "unstable", "interrupted" (stopped by Ctrl-C; resumable) or
    /// "failed" (an output could not be written; `reason` says which).
    pub status: String,
    pub reason: Option<String>,
    pub steps: u64,
    pub wall_seconds: f64,
    pub simulated_seconds: f64,
    pub particles: Counts,
    pub particle_steps_per_second: f64,
    /// The model solved, e.g. "ns" or "lans(difference, advect u) + XSPH 0.5".
    pub model: String,
    /// The boundary model(s), e.g. "dbc" or "adami (no_slip)".
    pub boundary: String,
    /// How the run advanced in time, e.g. "leapfrog" or "verlet (euler
    /// every 1000)" (empty in summaries written before it was reported).
    #[serde(default)]
    pub integrator: String,
    pub terms: Vec<String>,
    pub params: serde_json::Value,
    pub errors: Vec<ErrorEntry>,
    /// Per body, its peak vertical force (absent in scenes without bodies).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodyPeak>,
    /// Reported time at the end of the run (s).
    pub t_final: f64,
    pub threads: usize,
    pub kernel: String,
    pub dx: f64,
    pub h: f64,
    pub sound_speed: f64,
    /// The first step's stability limit and the smallest one seen (s).
    pub dt_first: f64,
    pub dt_min: f64,
    /// Which limit set dt_min: "acoustic", "force" or "viscous".
    pub dt_min_limit: String,
    /// Largest max |rho/rho0 - 1| over the output instants.
    pub max_density_deviation: f64,
    pub time_split_seconds: TimeSplit,
    /// How many times the neighbour list was built (once per step before
    /// the Verlet list; now when the skin is used up).
    pub neighbour_builds: u64,
    /// Fluid particle-steps whose approach to a tank face the kinematic
    /// condition of impermeable walls limited (docs/method.md eq. 8.10;
    /// 0 when the run does not impose it).
    #[serde(default)]
    pub wall_corrections: u64,
    /// Mean list length per particle (self included) at the last build,
    /// counted as a full list would hold them whichever way the list
    /// holds them, and the list's memory at that build (bytes).
    pub neighbours_per_particle: f64,
    pub neighbour_list_bytes: u64,
    /// How the list held its pairs: "each_pair_once" (only the b > a of
    /// each a, when every pass takes pairs once) or "full".
    pub neighbour_list: String,
    /// Restart checkpoints written by the run (all its sessions).
    pub checkpoints_written: u64,
    /// The checkpoint this session resumed from (`--resume`), if any.
    pub resumed_from: Option<String>,
    pub outputs: Vec<String>,
    /// What `Scene::warnings` found (a sound speed too low, a Courant
    /// number above 1).
    pub warnings: Vec<String>,
    pub provenance: Provenance,
}

impl Summary {
    pub fn write(&self, path: &Path) -> Result<(), Error> {
        let text = serde_json::to_string_pretty(self).map_err(|e| Error::file(path, e))?;
        std::fs::write(path, text + "\n").map_err(|e| Error::io(path, e))
    }
}
