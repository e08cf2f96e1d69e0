//! Benchmarks of the neighbour search, at about 10k, 40k and 160k particles.
//!
//! Two cases per size, each reported as particle-steps per second (one
//! element = one particle processed by one call):
//!
//! - `grid_build_permute`: `Grid::build` on the positions plus
//!   `Particles::permute` with the order it returns, i.e. the neighbour
//!   rebuild a step starts with. The particles were sorted once before
//!   timing, as they are after the previous step's rebuild; since they do not
//!   move between calls, this is the steady state of a run in which few
//!   particles change cell per step.
//! - `neighbour_sweep`: one parallel gather over all particles that walks the
//!   three candidate ranges of `Grid::candidates` and counts the pairs
//!   closer than the kernel support, the loop skeleton of every pass without
//!   any pair physics.
//!
//! The particles are those of a scene: a square block of still water in
//! hydrostatic balance in a tank with three layers of wall particles, built
//! through the scene language with the project's default Gaussian kernel at
//! h/dx = 1.2 (support 3h), with fluid positions jittered by up to 5 % of
//! dx. The particle count and the mean number of neighbours per particle are
//! printed to stderr once per size.
//!
//! Run with `cargo bench --bench neighbours` (add `-- --quick` for a short run).

mod common;

use common::{count_pairs, report, setup, SIZES};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use splashdown::neighbours::Grid;
use std::hint::black_box;
use std::time::Duration;

fn neighbours(c: &mut Criterion) {
    let cases: Vec<_> = SIZES
        .iter()
        .map(|&target| {
            let (ps, grid, _) = setup(target, "gaussian");
            report("neighbours", &ps, &grid);
            (ps, grid)
        })
        .collect();

    let mut group = c.benchmark_group("grid_build_permute");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    for (ps, grid) in &cases {
        let radius = grid.radius();
        let mut ps = ps.clone();
        group.throughput(Throughput::Elements(ps.len() as u64));
        group.bench_function(BenchmarkId::from_parameter(ps.len()), |b| {
            b.iter(|| {
                let (grid, order) = Grid::build(black_box(&ps.pos), radius);
                ps.permute(&order);
                grid
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("neighbour_sweep");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    for (ps, grid) in &cases {
        group.throughput(Throughput::Elements(ps.len() as u64));
        group.bench_function(BenchmarkId::from_parameter(ps.len()), |b| {
            b.iter(|| count_pairs(black_box(ps), black_box(grid)))
        });
    }
    group.finish();
}

criterion_group!(benches, neighbours);
criterion_main!(benches);
