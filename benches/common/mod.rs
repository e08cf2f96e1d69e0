//! The scene the benchmarks share: a square block of still water in
//! hydrostatic balance in a tank with three layers of wall particles, built
//! through the scene language, with fluid positions jittered by up to 5 % of
//! dx and sorted by cell once; and the naive loop the step is measured
//! against (`naive_step`).
#![allow(dead_code)]

use rayon::prelude::*;
use splashdown::neighbours::{Grid, Neighbours};
use splashdown::particles::{Kind, Particles};
use splashdown::pipeline::Pipeline;
use splashdown::scene::Scene;
use std::path::Path;

/// Target total particle counts (fluid plus walls).
pub const SIZES: [usize; 3] = [10_000, 40_000, 160_000];

/// The benchmark scene: a square block of still water, `n` spacings on a
/// side, in a tank as wide as the block and `MARGIN` spacings taller.
pub const SCRIPT: &str = r#"
let n = param("n", 100.0);             // block side, in particle spacings
let margin = param("margin", 10.0);    // tank height above the water, in spacings
let dx = 0.005;                        // m
let g = 9.81;
let side = n * dx;

spacing(dx);
kernel(param("kernel", "gaussian"), 1.2);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(10.0 * sqrt(2.0 * g * side));

// A disordered start for whole steps (`benches/step.rs`).
let jitter_fraction = param("jitter", 0.0);
if jitter_fraction > 0.0 { jitter(jitter_fraction); }

// A submerged cylinder touching the surface (the passes benchmark's body
// reduction).
if param("body", false) {
    body(#{ shape: "circle", radius: 0.1 * side, x: 0.5 * side, y: 0.9 * side, density: 500.0 });
}

// The model: NS by default; the passes benchmark varies it.
let name = param("model", "ns");
if name == "lans" { model("lans", #{ form: param("lans_form", "paper") }); }
let diffusion = param("density_diffusion", "none");
if diffusion != "none" { density_diffusion(diffusion, 0.1); }
let alpha = param("alpha", 0.0);
if alpha > 0.0 { artificial_viscosity(alpha); }

// The walls' model: DBC by default; the passes benchmark varies it.
boundary(param("boundary", "dbc"));
tank(side, side + margin * dx);
fluid_block(0.0, 0.0, side, side);
run_until(1.0);
"#;

/// Free board of the tank above the water, in particle spacings.
pub const MARGIN: usize = 10;

/// The block side (in spacings) whose scene holds about `target` particles:
/// n^2 fluid particles plus L layers of floor (n + 2L wide) and of two side
/// walls (n + MARGIN high), L = `boundary::LAYERS`.
pub fn block_side(target: usize) -> usize {
    let l = splashdown::boundary::LAYERS as f64;
    // n^2 + 3 L n + (2 L MARGIN + 2 L^2 - target) = 0
    let b = 3.0 * l;
    let c = 2.0 * l * MARGIN as f64 + 2.0 * l * l - target as f64;
    ((-b + (b * b - 4.0 * c).sqrt()) / 2.0).round() as usize
}

/// Builds the scene's particles with the given kernel, jitters the fluid,
/// and sorts them by cell once. Returns the particles (sorted), the
/// neighbour list on them (with a run's default skin) and the pipeline.
pub fn setup(target: usize, kernel: &str) -> (Particles, Neighbours, Pipeline) {
    setup_with(target, kernel, &[])
}

/// The benchmark scene at about `target` particles, with more of the
/// script's parameters set.
pub fn scene(target: usize, kernel: &str, set: &[(&str, &str)]) -> Scene {
    let mut overrides: splashdown::scene::params::Overrides = [
        ("n".to_string(), block_side(target).to_string()),
        ("margin".to_string(), MARGIN.to_string()),
        ("kernel".to_string(), kernel.to_string()),
    ]
    .into_iter()
    .collect();
    for (k, v) in set {
        overrides.insert(k.to_string(), v.to_string());
    }
    splashdown::scene::load_source(SCRIPT, Path::new("bench.rhai"), &overrides)
        .unwrap_or_else(|e| panic!("benchmark scene: {e}"))
}

/// `setup` with more of the script's parameters set (the model's).
pub fn setup_with(
    target: usize,
    kernel: &str,
    set: &[(&str, &str)],
) -> (Particles, Neighbours, Pipeline) {
    let scene = scene(target, kernel, set);
    let mut ps = splashdown::setup::particles(&scene);
    jitter_fluid(&mut ps, 0.05 * scene.dx);
    let pipeline = Pipeline::new(&scene);
    let skin = splashdown::kernel::SKIN_OVER_H * scene.h();
    let (list, _) = Neighbours::build(&mut ps, pipeline.support() + skin);
    (ps, list, pipeline)
}

/// A benchmark group of ten samples over 3 s each, for the benchmarks of
/// one core's passes at 40k and 160k particles.
pub fn one_core_group<'c>(
    c: &'c mut criterion::Criterion,
    name: &str,
) -> criterion::BenchmarkGroup<'c, criterion::measurement::WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .measurement_time(std::time::Duration::from_secs(3));
    group
}

/// A pool of one thread, for the benchmarks of one core's passes.
pub fn one_thread() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool")
}

/// `setup` with the list a run keeps (each pair once), on the same order
/// (the particles are sorted already), and velocities that vary in space,
/// (sin 7y, cos 5x), so that the sums are not zero.
pub fn setup_each_pair_once(target: usize) -> (Particles, Neighbours, Pipeline) {
    let (mut ps, mut list, pl) = setup(target, "gaussian");
    let radius = list.radius();
    list.set_after_only(true);
    list.rebuild(&mut ps, radius);
    for (u, x) in ps.vel_half.iter_mut().zip(&ps.pos) {
        *u = splashdown::dim::Vector::new((7.0 * x.y).sin(), (5.0 * x.x).cos());
    }
    (ps, list, pl)
}

/// Moves every fluid particle by a deterministic pseudo-random offset of at
/// most `amplitude` in each coordinate (a 64-bit LCG), so that the lattice
/// is not perfectly regular.
pub fn jitter_fluid(ps: &mut Particles, amplitude: f64) {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        // The top 53 bits as a number in [-1, 1).
        (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    for (x, kind) in ps.pos.iter_mut().zip(&ps.kind) {
        if *kind == Kind::Fluid {
            x.x += amplitude * uniform();
            x.y += amplitude * uniform();
        }
    }
}

/// Number of ordered pairs (a, b) closer than `radius`, self pairs
/// included, found through the cell grid's candidates and counted in
/// parallel like the pipeline's passes.
pub fn count_pairs(ps: &Particles, grid: &Grid, radius: f64) -> usize {
    let radius2 = radius * radius;
    let pos = &ps.pos;
    (0..ps.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|a| {
            let xa = pos[a];
            let mut count = 0;
            for range in grid.candidates(a) {
                for b in range {
                    if (xa - pos[b]).norm_squared() < radius2 {
                        count += 1;
                    }
                }
            }
            count
        })
        .sum()
}

/// Prints the particle count, the mean number of neighbours per particle
/// within the kernel support, and the mean list length (support + skin).
pub fn report(bench: &str, ps: &Particles, list: &Neighbours, support: f64) {
    let n = ps.len();
    let (fluid, wall, body) = ps.count_by_kind();
    let neighbours = (count_pairs(ps, &list.grid, support) - n) as f64 / n as f64;
    let listed = (list.pairs() - n) as f64 / n as f64;
    eprintln!(
        "{bench}: {n} particles ({fluid} fluid, {wall} wall, {body} body), \
         mean {neighbours:.2} neighbours per particle within the support \
         and {listed:.2} in the list (self excluded)"
    );
}

/// The yardstick: one step of a naive weakly compressible SPH loop, as one
/// would first write it. A cell grid rebuilt (and the particles sorted) every
/// step; one fused gather pass per particle over the candidates of its nine
/// cells, testing each distance, with the Gaussian cut at 3h evaluated by
/// the C library's exp; the continuity and momentum sums of eqs. 6 and 7
/// (pressure, Morris viscosity, gravity) in that one pass; then a
/// explicit Euler update (one evaluation per step, where the project's
/// leapfrog needs two; explicit Euler grows sound waves, so it is timed from
/// a fresh state each step). Same particles, kernel, h and constants as the
/// pipeline: it is the loop to beat, not a reference for results.
pub struct Naive {
    pub h: f64,
    pub rho0: f64,
    pub c: f64,
    pub mu: f64,
    pub g: f64,
    p_rho2: Vec<f64>,
}

impl Naive {
    pub fn new(pl: &Pipeline) -> Self {
        Naive {
            h: pl.h,
            rho0: pl.rho0,
            c: pl.c,
            mu: pl.mu,
            g: pl.gravity.y,
            p_rho2: Vec::new(),
        }
    }

    pub fn step(&mut self, ps: &mut Particles, dt: f64) {
        use std::f64::consts::PI;
        let support = 3.0 * self.h;
        let (grid, order) = Grid::build(&ps.pos, support);
        ps.permute(&order);
        let (rho0, c2) = (self.rho0, self.c * self.c);
        self.p_rho2 = ps.rho.iter().map(|&r| c2 * (r - rho0) / (r * r)).collect();
        let inv_h2 = 1.0 / (self.h * self.h);
        let norm = 1.0 / (PI * self.h * self.h);
        let (eta2, mu, g, s2) = (0.01 * self.h * self.h, self.mu, self.g, support * support);
        let (pos, vel, mass, rho, kind, pr2) =
            (&ps.pos, &ps.vel, &ps.mass, &ps.rho, &ps.kind, &self.p_rho2);
        let rates: Vec<(f64, [f64; 2])> = (0..ps.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|a| {
                let (xa, ua) = (pos[a], vel[a]);
                let (mut drho, mut acc) = (0.0, [0.0, 0.0]);
                for range in grid.candidates(a) {
                    for b in range {
                        let r = xa - pos[b];
                        let r2 = r.norm_squared();
                        if r2 >= s2 || b == a {
                            continue;
                        }
                        let f = -2.0 * inv_h2 * norm * (-r2 * inv_h2).exp();
                        let (gx, gy) = (r.x * f, r.y * f);
                        let u = ua - vel[b];
                        drho += mass[b] * (u.x * gx + u.y * gy);
                        let p = -mass[b] * (pr2[a] + pr2[b]);
                        let v = 2.0 * mu * mass[b] * (r.x * gx + r.y * gy)
                            / (rho[a] * rho[b] * (r2 + eta2));
                        acc[0] += p * gx + v * u.x;
                        acc[1] += p * gy + v * u.y;
                    }
                }
                if kind[a] == Kind::Fluid {
                    acc[1] += g;
                }
                (drho, acc)
            })
            .collect();
        for (i, (drho, acc)) in rates.into_iter().enumerate() {
            ps.rho[i] += dt * drho;
            if ps.kind[i] == Kind::Fluid {
                ps.vel[i].x += dt * acc[0];
                ps.vel[i].y += dt * acc[1];
                let u = ps.vel[i];
                ps.pos[i] += u * dt;
            }
        }
    }
}
