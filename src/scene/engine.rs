//! The scene language: a sandboxed Rhai engine whose registered functions
//! fill a `Scene`.
//!
//! The engine has no file, network or module access of its own, and limits
//! on operations, call depth and data sizes, so a script can describe a
//! scene and nothing more. Every function records the script line it was
//! called from, so later validation points at the line to change.
//!
//! The functions are listed, each with its registration, in one table,
//! `TABLE`; `FUNCTIONS`, their names, is read from it. Their code is in
//! files by topic: `fluid`, `model`, `geometry`, `run_control`, `measure`,
//! `studies` and `param`, with `args` for the checks of their arguments.
//! `sandbox` makes the engine and loads a script, `arithmetic` keeps its
//! numbers finite, and `diagnostics` words its errors.

mod args;
mod arithmetic;
mod boundary;
mod diagnostics;
mod fluid;
mod geometry;
mod measure;
mod model;
mod motion;
mod param;
mod run_control;
mod sandbox;
mod studies;

pub use sandbox::{load, load_source};

use super::params::{Overrides, Param};
use super::study::{Case, Expect, SeriesBound, Sweep};
use super::{Block, Comparison, Fluid, HealthLimits, Line, Probe, SourceLines, Tank};
use crate::body::BodySpec;
use crate::kernel::KernelKind;
use crate::model::Model;
use rhai::Engine;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// What the script has said so far.
#[derive(Default)]
struct Builder {
    overrides: Overrides,
    params: Vec<Param>,
    dx: Option<(f64, Line)>,
    kernel: Option<(KernelKind, f64)>,
    fluid: Fluid,
    model: Model,
    boundary: Option<crate::boundary::Model>,
    no_penetration: Option<bool>,
    tank: Option<Tank>,
    tank_motion: Option<(crate::motion::Path, Line)>,
    blocks: Vec<Block>,
    bodies: Vec<BodySpec>,
    time_origin: f64,
    t_end: Option<f64>,
    output_every: Option<f64>,
    vtk_every: Option<f64>,
    checkpoint_every: Option<f64>,
    cfl: Option<f64>,
    integrator: crate::integrator::Integrator,
    skin_over_h: Option<f64>,
    snapshots: Vec<f64>,
    probes: Vec<Probe>,
    comparisons: Vec<Comparison>,
    frequency_checks: Vec<super::FrequencyCheck>,
    wave_height_checks: Vec<super::WaveHeightCheck>,
    health: HealthLimits,
    jitter: Option<(f64, u64)>,
    sweep: Option<Sweep>,
    expect: Expect,
    /// The line of the script's expect(), if it has one.
    expect_line: Option<Line>,
    series_bounds: Vec<SeriesBound>,
    cases: Vec<Case>,
    lines: SourceLines,
    /// The script's folder, which relative file names (reference data)
    /// are read from.
    dir: PathBuf,
}

type Shared = Arc<Mutex<Builder>>;

fn with<T>(b: &Shared, f: impl FnOnce(&mut Builder) -> T) -> T {
    let mut guard = b.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    f(&mut guard)
}

/// How a scene function is registered.
enum Forms {
    /// `name(value)`: one positive number, called `arg` in its errors, and
    /// what it sets (`set(builder, value, line)`).
    Positive {
        arg: &'static str,
        set: fn(&mut Builder, f64, Line),
    },
    /// A registration of its own, which registers every form of the
    /// function under the name it is given.
    Own(fn(&mut Engine, &Shared, &'static str)),
}

use Forms::{Own, Positive};

/// Every function of the scene language, and how it is registered: the
/// one list of them (for registration, suggestions and docs).
const TABLE: [(&str, Forms); 43] = [
    ("param", Own(param::param)),
    (
        "spacing",
        Positive {
            arg: "dx",
            set: |b, dx, line| {
                b.dx = Some((dx, line));
                b.lines.spacing = Some(line);
            },
        },
    ),
    ("kernel", Own(fluid::kernel)),
    (
        "density",
        Positive {
            arg: "rho0",
            set: |b, v, _| b.fluid.rho0 = v,
        },
    ),
    (
        "sound_speed",
        Positive {
            arg: "c",
            set: |b, v, line| {
                b.fluid.c = v;
                b.lines.sound_speed = Some(line);
            },
        },
    ),
    ("viscosity", Own(fluid::viscosity)),
    ("gravity", Own(fluid::gravity)),
    ("eos", Own(fluid::eos)),
    ("model", Own(model::model)),
    ("density_diffusion", Own(model::density_diffusion)),
    (
        "artificial_viscosity",
        Positive {
            arg: "alpha",
            set: |b, v, _| b.model.artificial_viscosity = Some(v),
        },
    ),
    ("xsph", Own(model::xsph)),
    (
        "shifting",
        Positive {
            arg: "coefficient",
            set: |b, v, _| b.model.shifting = Some(v),
        },
    ),
    ("boundary", Own(boundary::boundary)),
    ("tank", Own(geometry::tank)),
    ("tank_motion", Own(motion::tank_motion)),
    ("fluid_block", Own(geometry::fluid_block)),
    ("body", Own(geometry::body)),
    ("run_until", Own(run_control::run_until)),
    ("time_origin", Own(run_control::time_origin)),
    ("integrator", Own(run_control::integrator)),
    (
        "output_every",
        Positive {
            arg: "interval",
            set: |b, v, line| {
                b.output_every = Some(v);
                b.lines.output_every = Some(line);
            },
        },
    ),
    (
        "vtk_every",
        Positive {
            arg: "interval",
            set: |b, v, _| b.vtk_every = Some(v),
        },
    ),
    (
        "checkpoint_every",
        Positive {
            arg: "interval",
            set: |b, v, _| b.checkpoint_every = Some(v),
        },
    ),
    (
        "cfl",
        Positive {
            arg: "number",
            set: |b, v, line| {
                b.cfl = Some(v);
                b.lines.cfl = Some(line);
            },
        },
    ),
    ("neighbour_skin", Own(fluid::neighbour_skin)),
    ("snapshots", Own(run_control::snapshots)),
    ("probe", Own(measure::probe)),
    ("pressure_probe", Own(measure::pressure_probe)),
    ("surface_elevation", Own(measure::surface_elevation)),
    ("compare", Own(measure::compare)),
    ("compare_frequency", Own(measure::compare_frequency)),
    ("compare_wave_height", Own(measure::compare_wave_height)),
    (
        "max_density_deviation",
        Positive {
            arg: "limit",
            set: |b, v, _| b.health.max_density_deviation = v,
        },
    ),
    ("domain", Own(run_control::domain)),
    (
        "max_energy_drift",
        Positive {
            arg: "limit",
            set: |b, v, _| b.health.max_energy_drift = Some(v),
        },
    ),
    (
        "max_wall_penetration",
        Positive {
            arg: "depth",
            set: |b, v, line| {
                b.health.max_wall_penetration = Some(v);
                b.lines.max_wall_penetration = Some(line);
            },
        },
    ),
    ("jitter", Own(geometry::jitter)),
    ("sweep", Own(studies::sweep)),
    ("expect", Own(studies::expect)),
    ("expect_final", Own(studies::expect_final)),
    ("expect_max", Own(studies::expect_max)),
    ("variant", Own(studies::variant)),
];

/// Every function the scene language registers (for suggestions and docs):
/// the names of `TABLE`, in its order.
pub const FUNCTIONS: [&str; TABLE.len()] = {
    let mut names = [""; TABLE.len()];
    let mut i = 0;
    while i < TABLE.len() {
        names[i] = TABLE[i].0;
        i += 1;
    }
    names
};

/// Registers every function of `TABLE`, each filling the scene of `b`.
fn register(engine: &mut Engine, b: &Shared) {
    for (name, forms) in TABLE {
        match forms {
            Positive { arg, set } => args::register_positive(engine, b, name, arg, set),
            Own(register) => register(engine, b, name),
        }
    }
}
