//! Scenes: the validated, plain-Rust description of one run.
//!
//! A scene script (Rhai, see `engine`) calls the functions of the scene
//! language; they fill a `Scene`, which `Scene::validate` checks as a whole
//! (a block inside its tank, a reference file that exists ...). After that
//! the script is gone: nothing of Rhai runs while the simulation steps.

pub mod engine;
pub mod params;
pub mod study;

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

/// The memory available to a new process (bytes): `MemAvailable` of
/// /proc/meminfo, or `None` where it cannot be read.
pub fn available_memory() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let mut words = line.split_whitespace().skip(1);
    let value: f64 = words.next()?.parse().ok()?;
    let scale = match words.next() {
        Some("kB") | None => 1024.0,
        Some(_) => return None,
    };
    Some(value * scale).filter(|b| b.is_finite() && *b > 0.0)
}

/// `x` above `limit`, or not a number at all.
fn exceeds(x: f64, limit: f64) -> bool {
    x.is_nan() || x > limit
}

/// A byte count for people: "550 GB", "22.1 GB", "310 MB".
fn bytes_text(b: f64) -> String {
    if !b.is_finite() {
        return "more than any machine has".into();
    }
    if b >= 1e15 {
        return format!("{b:.1e} bytes");
    }
    let (v, unit) = if b >= 1e12 {
        (b / 1e12, "TB")
    } else if b >= 1e9 {
        (b / 1e9, "GB")
    } else {
        (b / 1e6, "MB")
    };
    if v >= 100.0 {
        format!("{v:.0} {unit}")
    } else {
        format!("{v:.1} {unit}")
    }
}

/// A large count for people: "about 1.2e9", or "more than 1e308".
fn count_text(n: f64) -> String {
    if n.is_finite() {
        format!("about {n:.1e}")
    } else {
        "more than 1e308".into()
    }
}

/// A time or length for people: "0.2", "1e9", "3.6e-303".
fn number_text(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:.2e}")
    }
}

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

    /// The series columns that reference data may be compared with.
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
            for q in ["x", "y", "vx", "vy", "omega", "fx", "fy"] {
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

    /// Checks the scene as a whole; every error names the script line to change.
    pub fn validate(&self) -> Result<(), InputError> {
        let err = |line: Line, msg: String| InputError::new(&self.file, msg).line(line);
        let at = SourceLines::or_first;
        let lines = &self.lines;
        // mDBC's first-order extrapolation feeds the fluid's density noise
        // back into the walls; without density diffusion still water in a
        // tank goes unstable within half a second (measured).
        let mdbc = self.boundary == crate::boundary::Model::Mdbc
            || self
                .bodies
                .iter()
                .any(|b| b.boundary == Some(crate::boundary::Model::Mdbc));
        if mdbc && self.model.density_diffusion.is_none() {
            let line = self
                .bodies
                .iter()
                .find(|b| b.boundary == Some(crate::boundary::Model::Mdbc))
                .map(|b| b.line)
                .unwrap_or(at(lines.boundary));
            return Err(err(
                line,
                "the \"mdbc\" boundary needs density diffusion: without it the extrapolated wall density amplifies the fluid's density noise and still water goes unstable".into(),
            )
            .hint("add density_diffusion(\"fourtakas\", 0.1), or choose boundary(\"adami\")"));
        }
        // A tank with a body and no water is a dry drop onto the floor,
        // and water without a tank a free blob; with neither fluid nor
        // body there is nothing to move.
        if self.blocks.is_empty() && self.bodies.is_empty() {
            let (line, what) = match &self.tank {
                Some(t) => (t.line, "the tank holds no water and no body"),
                None => (1, "the scene has no fluid and no body"),
            };
            return Err(err(line, format!("{what}: there is nothing to simulate"))
                .hint("add fluid_block(x0, y0, x1, y1) for water, or body(#{...}) for a body"));
        }
        if let Some(t) = &self.tank {
            let (tx1, ty1) = (t.x0 + t.width, t.y0 + t.height);
            let eps = 1e-9 * (t.width + t.height);
            let inside = |x0: f64, y0: f64, x1: f64, y1: f64| {
                x0 >= t.x0 - eps && y0 >= t.y0 - eps && x1 <= tx1 + eps && y1 <= ty1 + eps
            };
            let tank = format!("the tank [{}, {}] x [{}, {}]", t.x0, tx1, t.y0, ty1);
            for b in &self.blocks {
                if !inside(b.x0, b.y0, b.x1, b.y1) {
                    return Err(err(
                        b.line,
                        format!(
                            "fluid_block [{}, {}] x [{}, {}] is not inside {tank}",
                            b.x0, b.x1, b.y0, b.y1
                        ),
                    )
                    .hint("move the block inside the tank or enlarge the tank"));
                }
            }
            for b in &self.bodies {
                let (hx, hy) = b.shape.extent(b.angle);
                let [cx, cy] = b.centre;
                if !inside(cx - hx, cy - hy, cx + hx, cy + hy) {
                    return Err(err(
                        b.line,
                        format!(
                            "the body [{}, {}] x [{}, {}] is not inside {tank}",
                            cx - hx,
                            cx + hx,
                            cy - hy,
                            cy + hy
                        ),
                    )
                    .hint("move the body inside the tank or enlarge the tank"));
                }
            }
        }
        for (i, a) in self.bodies.iter().enumerate() {
            for b in &self.bodies[..i] {
                let d = ((a.centre[0] - b.centre[0]).powi(2) + (a.centre[1] - b.centre[1]).powi(2))
                    .sqrt();
                if d < a.shape.bounding_radius() + b.shape.bounding_radius() {
                    return Err(err(
                        a.line,
                        "this body may overlap an earlier one (their bounding circles intersect)"
                            .into(),
                    )
                    .hint("move the bodies apart"));
                }
            }
        }
        for b in &self.blocks {
            if b.x1 - b.x0 < self.dx || b.y1 - b.y0 < self.dx {
                return Err(err(
                    b.line,
                    format!(
                        "fluid_block is thinner than one particle spacing (dx = {} m)",
                        self.dx
                    ),
                )
                .hint("make the block larger or dx smaller"));
            }
        }
        // Two blocks that share area would put two particles on one
        // lattice site (or half a spacing apart): far too dense water.
        for (i, a) in self.blocks.iter().enumerate() {
            for b in &self.blocks[..i] {
                let wide = a.x1.min(b.x1) - a.x0.max(b.x0);
                let high = a.y1.min(b.y1) - a.y0.max(b.y0);
                if wide > 1e-9 * self.dx && high > 1e-9 * self.dx {
                    return Err(err(
                        a.line,
                        format!(
                            "this fluid_block overlaps the one at line {} ([{}, {}] x [{}, {}] m in common): the water there would be twice as dense",
                            b.line,
                            a.x0.max(b.x0),
                            a.x1.min(b.x1),
                            a.y0.max(b.y0),
                            a.y1.min(b.y1)
                        ),
                    )
                    .hint("make the blocks meet edge to edge (one's x1 the other's x0)"));
                }
            }
        }
        let (fluid, other) = self.estimate_particles();
        let particles = fluid + other;
        let bytes = self.estimate_bytes();
        let spacing_line = at(lines.spacing);
        let too_many = format!(
            "the scene would need {} particles, about {} of memory",
            count_text(particles),
            bytes_text(bytes)
        );
        let shrink = "increase dx (memory scales as 1/dx^2) or shrink the tank/fluid blocks";
        match available_memory() {
            Some(free) if exceeds(bytes, free) => {
                return Err(err(
                    spacing_line,
                    format!(
                        "{too_many}; this machine has {} available",
                        bytes_text(free)
                    ),
                )
                .hint(shrink));
            }
            None if exceeds(particles, MAX_PARTICLES as f64) => {
                return Err(err(
                    spacing_line,
                    format!(
                        "{too_many}, more than the limit of {:.0e} particles (the available memory cannot be read)",
                        MAX_PARTICLES as f64
                    ),
                )
                .hint(shrink));
            }
            _ => {}
        }
        if self.fluid.c <= 0.0 {
            return Err(err(1, "the sound speed is never set".into()).hint(
                "add sound_speed(C) with C at least ten times the largest flow speed (docs/method.md eq. 8)",
            ));
        }
        for (i, &t) in self.run.snapshots.iter().enumerate() {
            // Snapshots after t_end are allowed (a shorter run via --set
            // t_end skips them; `check` says so), before the start are not.
            if t.is_nan() || t < self.run.time_origin {
                let line = at(lines.snapshots.get(i).copied());
                return Err(err(
                    line,
                    format!(
                        "snapshot {} at t = {t} s is before the start of the run ({} s)",
                        i + 1,
                        self.run.time_origin
                    ),
                )
                .hint("list snapshot times from the time origin on"));
            }
        }
        let end_line = at(lines.run_until);
        if self.duration().is_nan() || self.duration() <= 0.0 {
            return Err(err(
                end_line,
                format!(
                    "t_end = {} s is not after the time origin {} s",
                    self.run.t_end, self.run.time_origin
                ),
            )
            .hint("set t_end later than the start of the run"));
        }
        let steps = self.estimate_steps();
        if exceeds(steps, MAX_STEPS) {
            let (dt, limit) = self.estimate_dt();
            let duration = self.duration();
            let (line, why, hint) = if self.run.output_every < dt {
                (
                    at(lines.output_every),
                    format!(
                        "every step ends at an output instant, and output_every = {} s is shorter than the time step, about {} s",
                        number_text(self.run.output_every),
                        number_text(dt)
                    ),
                    "output less often (output_every) or shorten the run (t_end)",
                )
            } else if limit == "viscous" {
                (
                    end_line,
                    format!(
                        "dt about {} s, the viscous limit cfl h^2 / (2 nu)",
                        number_text(dt)
                    ),
                    "shorten the run (t_end), lower the viscosity, or increase dx (the viscous limit scales as dx^2 / nu)",
                )
            } else {
                (
                    end_line,
                    format!(
                        "dt about {} s, the acoustic limit cfl h / (c + u)",
                        number_text(dt)
                    ),
                    "shorten the run (t_end), or increase dx (the acoustic limit scales as dx / c)",
                )
            };
            return Err(err(
                line,
                format!(
                    "the run would take {} time steps over {} s ({why}), more than the limit of {MAX_STEPS:.0e}",
                    count_text(steps),
                    number_text(duration)
                ),
            )
            .hint(hint));
        }
        let columns = self.series_columns();
        for c in &self.frequency_checks {
            if !columns.contains(&c.column) {
                return Err(err(
                    c.line,
                    format!(
                        "compare_frequency(): the run has no series column \"{}\" (it has: {})",
                        c.column,
                        columns.join(", ")
                    ),
                )
                .hint("add the probe that writes it, e.g. surface_elevation(\"eta_left\", x)"));
            }
            // After t_end is allowed (a run shortened by --set t_end has no
            // free oscillation to measure, and no entry), before the start not.
            if c.from < self.run.time_origin {
                return Err(err(
                    c.line,
                    format!(
                        "compare_frequency(): `from` = {} s is before the start of the run",
                        c.from
                    ),
                )
                .hint("give a time after the start"));
            }
        }
        for c in &self.comparisons {
            if !columns.contains(&c.quantity) {
                return Err(err(
                    c.line,
                    format!(
                        "compare(): the run has no series column \"{}\" (it has: {})",
                        c.quantity,
                        columns.join(", ")
                    ),
                )
                .hint("add the probe that writes it, e.g. probe(\"front\")"));
            }
        }
        for (i, p) in self.probes.iter().enumerate() {
            let name = p.column();
            let builtin = columns.iter().take(columns.len() - self.probes.len());
            let twice = self.probes[..i].iter().any(|q| q.column() == name);
            if twice || builtin.clone().any(|c| c == name) {
                return Err(err(
                    at(lines.probes.get(i).copied()),
                    format!("the series already has a column \"{name}\""),
                )
                .hint("give this probe another name, or drop the second one"));
            }
            if let Probe::SurfaceElevation { x, .. } = p {
                let inside = self
                    .tank
                    .as_ref()
                    .is_some_and(|t| (t.x0..=t.x0 + t.width).contains(x));
                if !inside {
                    return Err(err(
                        at(lines.probes.get(i).copied()),
                        format!("surface_elevation(): x = {x} m is not over a tank's floor"),
                    )
                    .hint("the probe reads the depth of water above the floor: add tank(...) and give an x inside it"));
                }
            }
            if *p == Probe::PenetrationDepth && self.bodies.is_empty() {
                return Err(err(
                    at(lines.probes.get(i).copied()),
                    "probe(\"penetration_depth\") needs a body".into(),
                )
                .hint("add body(#{...}) to the script"));
            }
        }
        Ok(())
    }
}
