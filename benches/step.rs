//! One whole step, against the naive loop, at 10k to 640k particles.
//!
//! Group `step`, per size (about 10k, 40k, 160k and 640k particles), in
//! particle-steps per second (one element = one particle advanced by one
//! step):
//! - `splashdown`: `Simulation::step` of the NS model (eqs. 6-8, Morris
//!   viscosity, gravity; the Gaussian at h/dx = 1.2 cut at 3h): the
//!   leapfrog's kicks and drifts, the neighbour list checked (and rebuilt
//!   when the skin is used up), the continuity and momentum passes, the
//!   health checks;
//! - `naive`: the yardstick of `common::Naive` on the same particles, kernel
//!   and h: a cell grid rebuilt every step and one fused gather pass testing
//!   every candidate's distance and calling the C library's exp, each
//!   timed step from the same initial state. The ratio of the two,
//!   measured in the same run, is what the design buys.
//!
//! Group `threads`, at about 40k particles: `Simulation::step` on a rayon
//! pool of one thread and of two; their ratio is the parallel speed-up.
//!
//! Group `skin`, at about 40k particles: `Simulation::step` with the list's
//! skin at 0 (a rebuild every step), 0.1, 0.25 (the default) and 0.5 h: a
//! wider skin means fewer rebuilds and more pairs per pass.
//!
//! The scene is the still-water block of `benches/common`, jittered by 5 %
//! of dx: the water is not at rest, so the list is rebuilt from time to
//! time as in a run. Cost per step over particle count shows the scaling.
//!
//! Run with `cargo bench --bench step` (add `-- --quick` for a short run).

mod common;

use common::{report, setup, Naive};
use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use splashdown::simulation::Simulation;
use std::hint::black_box;
use std::time::Duration;

/// The sizes of the scaling series.
const SCALING: [usize; 4] = [10_000, 40_000, 160_000, 640_000];

/// A simulation of the benchmark scene, its fluid jittered by up to 5 % of
/// dx (the scene's `jitter`).
fn simulation(target: usize) -> Simulation {
    let scene = common::scene(target, "gaussian", &[("jitter", "0.05")]);
    Simulation::new(&scene).expect("benchmark scene")
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    for target in SCALING {
        let mut sim = simulation(target);
        let n = sim.particles.len();
        {
            let (ps, list, pl) = setup(target, "gaussian");
            report("step", &ps, &list, pl.support());
        }
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::new("splashdown", n), |b| {
            b.iter(|| black_box(sim.step(f64::INFINITY).expect("still water stays healthy")))
        });
        eprintln!(
            "step: {n} particles, {} steps taken, {} list builds",
            sim.steps, sim.rebuilds
        );
        // The naive update is forward Euler on the density-velocity
        // exchange, which grows sound waves step after step: every timed
        // step starts from the same state (the copy is not timed).
        let (ps, _, pl) = setup(target, "gaussian");
        let mut naive = Naive::new(&pl);
        let dt = sim.dt;
        group.bench_function(BenchmarkId::new("naive", n), |b| {
            b.iter_batched_ref(
                || ps.clone(),
                |ps| naive.step(black_box(ps), dt),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();

    let mut group = c.benchmark_group("threads");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    let mut sim = simulation(40_000);
    group.throughput(Throughput::Elements(sim.particles.len() as u64));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        group.bench_function(BenchmarkId::new("splashdown", threads), |b| {
            b.iter(|| pool.install(|| black_box(sim.step(f64::INFINITY).expect("healthy"))))
        });
    }
    group.finish();

    let mut group = c.benchmark_group("skin");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    for skin_over_h in [0.0, 0.1, 0.25, 0.5] {
        let mut sim = simulation(40_000);
        sim.set_skin(skin_over_h * sim.pipeline.h);
        group.throughput(Throughput::Elements(sim.particles.len() as u64));
        group.bench_function(BenchmarkId::new("splashdown", skin_over_h), |b| {
            b.iter(|| black_box(sim.step(f64::INFINITY).expect("healthy")))
        });
        eprintln!(
            "skin {skin_over_h} h: {} list builds in {} steps",
            sim.rebuilds, sim.steps
        );
    }
    group.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
