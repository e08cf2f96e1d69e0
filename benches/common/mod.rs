//! The scene the benchmarks share: a square block of still water in
//! hydrostatic balance in a tank with three layers of wall particles, built
//! through the scene language, with fluid positions jittered by up to 5 % of
//! dx and sorted by cell once.
#![allow(dead_code)]

use rayon::prelude::*;
use splashdown::neighbours::Grid;
use splashdown::particles::{Kind, Particles};
use splashdown::pipeline::Pipeline;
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

// The model: NS by default; the passes benchmark varies it.
let name = param("model", "ns");
if name == "lans" { model("lans", #{ form: param("lans_form", "paper") }); }
let diffusion = param("density_diffusion", "none");
if diffusion != "none" { density_diffusion(diffusion, 0.1); }
let alpha = param("alpha", 0.0);
if alpha > 0.0 { artificial_viscosity(alpha); }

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
/// and sorts them by cell once. Returns the particles (sorted), the grid on
/// them and the pipeline.
pub fn setup(target: usize, kernel: &str) -> (Particles, Grid, Pipeline) {
    setup_with(target, kernel, &[])
}

/// `setup` with more of the script's parameters set (the model's).
pub fn setup_with(
    target: usize,
    kernel: &str,
    set: &[(&str, &str)],
) -> (Particles, Grid, Pipeline) {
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
    let scene = splashdown::scene::load_source(SCRIPT, Path::new("bench.rhai"), &overrides)
        .unwrap_or_else(|e| panic!("benchmark scene: {e}"));
    let mut ps = splashdown::setup::particles(&scene);
    jitter_fluid(&mut ps, 0.05 * scene.dx);
    let pipeline = Pipeline::new(&scene);
    let (grid, order) = Grid::build(&ps.pos, pipeline.support());
    ps.permute(&order);
    (ps, grid, pipeline)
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

/// Number of ordered pairs (a, b) closer than the grid radius, self pairs
/// included, counted in parallel like the pipeline's passes.
pub fn count_pairs(ps: &Particles, grid: &Grid) -> usize {
    let radius2 = grid.radius() * grid.radius();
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

/// Prints the particle count and the mean number of neighbours per particle.
pub fn report(bench: &str, ps: &Particles, grid: &Grid) {
    let n = ps.len();
    let (fluid, wall, _) = ps.count_by_kind();
    let neighbours = (count_pairs(ps, grid) - n) as f64 / n as f64;
    eprintln!(
        "{bench}: {n} particles ({fluid} fluid, {wall} wall), \
         mean {neighbours:.2} neighbours per particle (self excluded)"
    );
}
