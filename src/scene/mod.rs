//! Scenes: the validated, plain-Rust description of one run.
//!
//! A scene script (Rhai, see `engine`) calls the functions of the scene
//! language; they fill a `Scene`, which `Scene::validate` checks as a whole
//! (a block inside its tank, a reference file that exists ...). After that
//! the script is gone: nothing of Rhai runs while the simulation steps.

pub mod engine;
pub mod params;
pub mod study;
mod validate;

use crate::body::BodySpec;
use crate::dim::Vector;
use crate::error::InputError;
use crate::kernel::KernelKind;
use crate::model::Model;
use crate::physics::eos::Eos;
use std::path::PathBuf;

pub use engine::{load, load_source};
pub use params::{ParamValue, Params};
pub use study::{Case, Expect, SeriesBound, Sweep, Variant};
pub use validate::available_memory;

/// Where in the script a piece of the scene was declared (1-based line).
pub type Line = usize;

/// The fluid's physical and numerical constants.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Fluid {
    /// Reference density rho0 (kg/m^3).
    pub rho0: f64,
    /// Numerical sound speed c (m/s).
    pub c: f64,
    /// Dynamic viscosity mu (Pa s).
    pub mu: f64,
    /// Gravity (m/s^2).
    pub gravity: [f64; 2],
    pub eos: Eos,
}

impl Default for Fluid {
    fn default() -> Self {
        Fluid {
            rho0: 1000.0,
            c: 0.0,
            mu: 1.0e-3,
            gravity: [0.0, -9.81],
            eos: Eos::Linear,
        }
    }
}

impl Fluid {
    pub fn gravity(&self) -> Vector {
        Vector::new(self.gravity[0], self.gravity[1])
    }
}

/// A tank: a floor and two side walls of dynamic boundary particles around
/// the box [x0, x0 + width] x [y0, y0 + height] (open at the top).
#[derive(Clone, Debug, PartialEq)]
pub struct Tank {
    pub x0: f64,
    pub y0: f64,
    pub width: f64,
    pub height: f64,
    pub line: Line,
}

/// A rectangle of fluid [x0, x1] x [y0, y1], filled on a square lattice of
/// spacing dx (particles at cell centres) and set in hydrostatic balance
/// below the level `surface` (m).
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
    pub surface: f64,
    pub line: Line,
}

/// A quantity sampled at output instants into `series.csv`.
#[derive(Clone, Debug, PartialEq)]
pub enum Probe {
    /// Surge front (m): the largest x reached by the fluid (the leading
    /// particle's centre plus dx/2), measured from the tank's back wall.
    Front,
    /// Height of the bulk water column at the back wall (m), above the
    /// tank's floor: the top of the rows of height dx, within 4 dx of the
    /// wall, that hold at least 2 fluid particles, counted up from the
    /// floor without a gap (`probe::column_height`).
    ColumnHeight,
    /// How far the first body has moved down since the start (m): for a
    /// body that starts touching the surface, the depth of its lowest point
    /// below the undisturbed surface.
    PenetrationDepth,
    /// Pressure (Pa) at a point, the Shepard-normalised SPH interpolation
    /// over fluid particles.
    Pressure { name: String, x: f64, y: f64 },
    /// The height y (m, scene coordinates) of the free surface above x:
    /// the tank's floor plus the depth of water there
    /// (`probe::surface_elevation`).
    SurfaceElevation { name: String, x: f64 },
}

impl Probe {
    /// The series column the probe writes.
    pub fn column(&self) -> &str {
        match self {
            Probe::Front => "front",
            Probe::ColumnHeight => "column_height",
            Probe::PenetrationDepth => "penetration_depth",
            Probe::Pressure { name, .. } | Probe::SurfaceElevation { name, .. } => name,
        }
    }
}

/// A reference dataset to compare a series column with.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The series column compared (a probe's column).
    pub quantity: String,
    /// The reference CSV file (resolved against the script's folder).
    pub file: PathBuf,
    /// The file's time column and how it maps to the reported time axis:
    /// t = t_scale * T + t_offset (s).
    pub t_column: String,
    pub t_scale: f64,
    pub t_offset: f64,
    /// The file's value column and its scale: value = value_scale * V.
    pub value_column: String,
    pub value_scale: f64,
    /// Unit of the compared quantity (for the error report).
    pub unit: String,
    /// Plot on the file's own (scaled) axes rather than in SI units.
    pub plot_reference_axes: bool,
    /// Values of the file's time column whose rows are left out (outliers
    /// the data's source marks), and the dataset's name in reports
    /// (default: the file stem).
    pub exclude: Vec<f64>,
    pub name: Option<String>,
    /// The axis labels of a plot on the file's own axes, with symbol and
    /// meaning (default: the column names).
    pub t_label: Option<String>,
    pub value_label: Option<String>,
    /// Draw the dataset as a line (a computed curve) rather than markers.
    pub line_style: bool,
    pub line: Line,
}

/// The frequency of a series column's free oscillation against theory
/// (`compare_frequency`): over the reported times from `from` on, the
/// measured frequency over `theory_hz`, minus one, and the damping.
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyCheck {
    pub column: String,
    /// The quantity the error entry names, e.g. "first_mode_frequency".
    pub quantity: String,
    pub from: f64,
    pub theory_hz: f64,
    /// Where the theory comes from, for the error entry's `reference`.
    pub reference: String,
    pub line: Line,
}

/// The mean wave height of a series column against a theoretical height
/// (`compare_wave_height`): over the reported times from `from` to `to`,
/// the mean zero-up-crossing height over `theory_m`, minus one.
#[derive(Clone, Debug, PartialEq)]
pub struct WaveHeightCheck {
    pub column: String,
    /// The quantity the error entry names, e.g. "wave_height".
    pub quantity: String,
    pub from: f64,
    pub to: f64,
    pub theory_m: f64,
    /// Where the theory comes from, for the error entry's `reference`.
    pub reference: String,
    pub line: Line,
}

/// Run control: the reported time axis, the end and the output cadence.
#[derive(Clone, Debug, PartialEq)]
pub struct RunControl {
    /// Reported time at the start of the simulation (s).
    pub time_origin: f64,
    /// Reported time at which the run ends (s).
    pub t_end: f64,
    /// Interval between rows of `series.csv` (s).
    pub output_every: f64,
    /// Courant number of the time-step limits.
    pub cfl: f64,
    /// How the run advances in time (`integrator(...)`; the leapfrog
    /// unless the scene says).
    pub integrator: crate::integrator::Integrator,
    /// The neighbour list's skin beyond the kernel support, in smoothing
    /// lengths (`neighbour_skin`).
    pub skin_over_h: f64,
    /// Interval (s) between VTK frames (`vtk_every`), taken at the first
    /// output instant at or after each multiple; frames are also written at
    /// the snapshot instants.
    pub vtk_every: Option<f64>,
    /// Interval (s of simulated time) between restart checkpoints
    /// (`checkpoint_every`, or `--checkpoint-every`).
    pub checkpoint_every: Option<f64>,
    /// Reported times of particle snapshots (s).
    pub snapshots: Vec<f64>,
}

/// What makes a run unhealthy (docs/method.md §1: density varies by less than 1 %
/// in a healthy weakly compressible run; the default limit is looser, a
/// sign of breakdown rather than of inaccuracy).
#[derive(Clone, Debug, PartialEq)]
pub struct HealthLimits {
    /// Stop when max |rho/rho0 - 1| over fluid particles exceeds this.
    pub max_density_deviation: f64,
    /// Stop when dt falls below this (s); `None` means 1e-6 of the first dt.
    pub min_dt: Option<f64>,
    /// Particles outside this box [x0, y0, x1, y1] have escaped; `None`
    /// means the tank widened by its own size on every side.
    pub domain: Option<[f64; 4]>,
    /// Stop when the total energy (see `crate::energy`) has grown by more
    /// than this fraction of its initial value; checked every step.
    pub max_energy_drift: Option<f64>,
    /// Stop when a fluid or body particle is further than this (m) beyond
    /// the tank's inner faces (floor and side walls); checked every step.
    pub max_wall_penetration: Option<f64>,
}

impl Default for HealthLimits {
    fn default() -> Self {
        HealthLimits {
            max_density_deviation: 0.1,
            min_dt: None,
            domain: None,
            max_energy_drift: None,
            max_wall_penetration: None,
        }
    }
}

/// A validated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The script's file stem.
    pub name: String,
    /// The script file.
    pub file: PathBuf,
    /// Every declared parameter with the value used.
    pub params: Params,
    /// Initial particle spacing dx (m).
    pub dx: f64,
    pub kernel: KernelKind,
    /// Smoothing length over spacing, h/dx.
    pub h_over_dx: f64,
    pub fluid: Fluid,
    /// The equations solved (NS or LANS) and the stabilisers.
    pub model: Model,
    /// The boundary model of the tank, and of every body without its own
    /// (`boundary(...)`; default DBC).
    pub boundary: crate::boundary::Model,
    /// Whether the tank's faces hold the fluid kinematically (eq. 8.10,
    /// `boundary(name, #{ no_penetration })`); unset, they do with the
    /// extrapolating models (`Scene::no_penetration`).
    pub no_penetration: Option<bool>,
    pub tank: Option<Tank>,
    /// The tank's prescribed translation (`tank_motion`): the run is
    /// computed in the tank's frame (`crate::simulation`).
    pub tank_motion: Option<crate::motion::Path>,
    pub blocks: Vec<Block>,
    pub bodies: Vec<BodySpec>,
    pub run: RunControl,
    pub probes: Vec<Probe>,
    pub comparisons: Vec<Comparison>,
    pub frequency_checks: Vec<FrequencyCheck>,
    pub wave_height_checks: Vec<WaveHeightCheck>,
    pub health: HealthLimits,
    /// Displace each fluid particle from its lattice site by a uniform
    /// random offset of up to this fraction of dx in x and y (fraction,
    /// seed); the density stays that of the site.
    pub jitter: Option<(f64, u64)>,
    /// The sweep this scene stands for, if it declares one.
    pub sweep: Option<Sweep>,
    /// As a stability case: the verdict it must get, and the bounds on the
    /// last values of its series.
    pub expect: Expect,
    pub series_bounds: Vec<SeriesBound>,
    /// As a stability script: the cases it stands for (none: one case, the
    /// scene itself).
    pub cases: Vec<Case>,
    /// The script lines of the statements validation may refuse.
    pub lines: SourceLines,
}

/// Where the script said what `Scene::validate` checks as a whole, so that
/// each refusal names the statement to change. A statement the script
/// never made has no line; refusals about it name line 1.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SourceLines {
    /// `spacing(dx)`.
    pub spacing: Option<Line>,
    /// `sound_speed(c)`.
    pub sound_speed: Option<Line>,
    /// `run_until(t_end)`.
    pub run_until: Option<Line>,
    /// `output_every(interval)`.
    pub output_every: Option<Line>,
    /// `cfl(number)`.
    pub cfl: Option<Line>,
    /// The `snapshots([...])` call of each entry of `RunControl::snapshots`.
    pub snapshots: Vec<Line>,
    /// The `probe`/`pressure_probe` call of each entry of `Scene::probes`.
    pub probes: Vec<Line>,
    /// `max_wall_penetration(depth)`.
    pub max_wall_penetration: Option<Line>,
    /// `boundary(name)`.
    pub boundary: Option<Line>,
    /// `integrator(name)`.
    pub integrator: Option<Line>,
}

impl SourceLines {
    /// The line of a statement, or line 1 for one the script never made.
    pub fn or_first(line: Option<Line>) -> Line {
        line.filter(|&l| l > 0).unwrap_or(1)
    }
}

/// The largest particle count a scene may ask for where the machine's
/// available memory cannot be read (about 9 GB at `BYTES_PER_PARTICLE`).
pub const MAX_PARTICLES: usize = 20_000_000;

/// Memory per particle (bytes) of a run, with its neighbour list: measured
/// on this code at 456 B/particle with 163k particles and 403 B/particle
/// with 643k; the larger, rounded up, so that the estimate errs high.
pub const BYTES_PER_PARTICLE: f64 = 460.0;

/// The most time steps a scene may ask for: at a few microseconds per
/// particle-step, 1e9 steps of even a small scene take months.
pub const MAX_STEPS: f64 = 1.0e9;

/// A body's quantities in `series.csv`, in column order: centre (m),
/// velocity (m/s), angular velocity (rad/s), angle (rad), the fluid's force
/// (eqs. 19, 20) and the contact force (eqs. 4.3-4.5), N/m.
pub const BODY_QUANTITIES: [&str; 10] = [
    "x",
    "y",
    "vx",
    "vy",
    "omega",
    "angle",
    "fx",
    "fy",
    "contact_fx",
    "contact_fy",
];

/// The `series.csv` column of quantity `q` of body `i` (from 0):
/// `body_<q>` for the first, `body<i+1>_<q>` for the others.
pub fn body_column(i: usize, q: &str) -> String {
    if i == 0 {
        format!("body_{q}")
    } else {
        format!("body{}_{q}", i + 1)
    }
}

impl Scene {
    /// The impermeable tank faces of eq. 8.10, if the run holds the fluid
    /// kinematically at them: by default with the extrapolating models
    /// (Adami, mDBC), whose wall pressure cannot hold a sheet at p = 0;
    /// not with DBC, the seed's, unless the scene asks.
    pub fn impermeable_walls(&self) -> Option<crate::boundary::kinematic::Impermeable> {
        let on = self
            .no_penetration
            .unwrap_or(self.boundary != crate::boundary::Model::Dbc);
        let faces = self.tank_faces().filter(|_| on)?;
        Some(crate::boundary::kinematic::Impermeable {
            faces,
            slack: 1e-9 * self.dx,
        })
    }

    /// The tank's inner faces and the solid of its wall layers behind
    /// them, `LAYERS` dx deep (`boundary::faces`); none without a tank.
    pub fn tank_faces(&self) -> Option<crate::boundary::Faces> {
        self.tank.as_ref().map(|t| crate::boundary::Faces {
            x0: t.x0,
            y0: t.y0,
            x1: t.x0 + t.width,
            top: t.y0 + t.height,
            thickness: crate::boundary::LAYERS as f64 * self.dx,
        })
    }

    /// dx, h, the kernel support and the neighbour skin, computed once.
    pub fn resolution(&self) -> crate::kernel::Resolution {
        crate::kernel::Resolution::new(self.kernel, self.dx, self.h_over_dx, self.run.skin_over_h)
    }

    /// The smoothing length h (m).
    pub fn h(&self) -> f64 {
        self.resolution().h
    }

    /// The box outside which a particle has escaped: [x0, y0, x1, y1].
    pub fn domain(&self) -> [f64; 4] {
        if let Some(d) = self.health.domain {
            return d;
        }
        match &self.tank {
            Some(t) => [
                t.x0 - t.width,
                t.y0 - t.height,
                t.x0 + 2.0 * t.width,
                t.y0 + 2.0 * t.height,
            ],
            None => {
                let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
                for b in &self.blocks {
                    x0 = x0.min(b.x0);
                    y0 = y0.min(b.y0);
                    x1 = x1.max(b.x1);
                    y1 = y1.max(b.y1);
                }
                for b in &self.bodies {
                    let (hx, hy) = b.shape.extent(b.angle);
                    x0 = x0.min(b.centre[0] - hx);
                    y0 = y0.min(b.centre[1] - hy);
                    x1 = x1.max(b.centre[0] + hx);
                    y1 = y1.max(b.centre[1] + hy);
                }
                let (w, h) = (x1 - x0, y1 - y0);
                [x0 - w, y0 - h, x1 + w, y1 + h]
            }
        }
    }

    /// The flow speed the scene can reach (m/s): the larger of free fall
    /// through the height of its water, sqrt(2 |g| H) (H from the lowest
    /// block bottom to the highest block top), and the fastest body's
    /// initial speed.
    pub fn speed_scale(&self) -> f64 {
        let g = self.fluid.gravity().norm();
        let bottom = self
            .blocks
            .iter()
            .map(|b| b.y0)
            .fold(f64::INFINITY, f64::min);
        let top = self
            .blocks
            .iter()
            .map(|b| b.y1)
            .fold(f64::NEG_INFINITY, f64::max);
        let fall = if top > bottom {
            (2.0 * g * (top - bottom)).sqrt()
        } else {
            0.0
        };
        let body = self
            .bodies
            .iter()
            .map(|b| (b.velocity[0].powi(2) + b.velocity[1].powi(2)).sqrt())
            .fold(0.0, f64::max);
        fall.max(body)
    }

    /// What is legal but likely to fail: a sound speed under ten times the
    /// flow speed (docs/method.md eq. 8 and §1: density then varies by more than
    /// about 1 %), a Courant number above 1.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        let u = self.speed_scale();
        if u > 0.0 && self.fluid.c < 10.0 * u {
            w.push(format!(
                "the sound speed c = {} m/s is only {:.1} times the flow speed scale {:.3} m/s (free fall through the water's height, or the fastest body); weak compressibility needs about 10 times (density then varies by about 1 %)",
                self.fluid.c,
                self.fluid.c / u,
                u
            ));
        }
        if self.run.cfl > 1.0 {
            w.push(format!(
                "cfl = {} is above 1: the time step exceeds the acoustic limit h / c and the leapfrog is expected to go unstable",
                self.run.cfl
            ));
        }
        w
    }

    /// Simulated duration (s): the reported span from the origin to t_end.
    pub fn duration(&self) -> f64 {
        self.run.t_end - self.run.time_origin
    }

    /// The series columns that reference data may be compared with (a
    /// body's, `BODY_QUANTITIES`, with `body_column`'s prefix).
    pub fn series_columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = [
            "t",
            "dt",
            "kinetic_energy",
            "max_density_deviation",
            "potential_energy",
            "elastic_energy",
            "total_energy",
            "energy_drift",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for i in 0..self.bodies.len() {
            for q in BODY_QUANTITIES {
                cols.push(body_column(i, q));
            }
        }
        cols.extend(self.probes.iter().map(|p| p.column().to_string()));
        cols
    }

    /// Estimated particle count (fluid, wall) before anything is allocated.
    pub fn estimate_particles(&self) -> (f64, f64) {
        let dx = self.dx;
        let fluid: f64 = self
            .blocks
            .iter()
            .map(|b| ((b.x1 - b.x0) / dx).max(0.0).ceil() * ((b.y1 - b.y0) / dx).max(0.0).ceil())
            .sum();
        let wall = self.tank.as_ref().map_or(0.0, |t| {
            let layers = crate::boundary::LAYERS as f64;
            layers * ((t.width / dx).ceil() + 2.0 * (t.height / dx).ceil() + 2.0 * layers)
        });
        let body: f64 = self
            .bodies
            .iter()
            .map(|b| crate::body::LAYERS as f64 * 4.0 * b.shape.bounding_radius() / dx)
            .sum();
        (fluid, wall + body)
    }

    /// Estimated memory of a run (bytes): every particle at
    /// `BYTES_PER_PARTICLE`.
    pub fn estimate_bytes(&self) -> f64 {
        let (fluid, other) = self.estimate_particles();
        (fluid + other) * BYTES_PER_PARTICLE
    }

    /// Estimated time step (s) before the run starts, and which limit sets
    /// it: the acoustic limit cfl h / (c + u), u the flow speed scale, or
    /// the viscous one cfl h^2 / (2 nu) (`integrator::StepLimits`; the
    /// force limit depends on the accelerations and is left out).
    pub fn estimate_dt(&self) -> (f64, &'static str) {
        self.step_limits().limit(self.speed_scale(), 0.0)
    }

    /// The constants of the time-step limits (CFL, force, viscous; docs/method.md §1).
    pub fn step_limits(&self) -> crate::integrator::StepLimits {
        crate::integrator::StepLimits {
            cfl: self.run.cfl,
            h: self.h(),
            c: self.fluid.c,
            nu: self.fluid.mu / self.fluid.rho0,
        }
    }

    /// Estimated step count: the duration over the smaller of the time
    /// step and the output interval (each step ends at the next output
    /// instant at the latest).
    pub fn estimate_steps(&self) -> f64 {
        let (dt, _) = self.estimate_dt();
        self.duration() / dt.min(self.run.output_every)
    }
}
