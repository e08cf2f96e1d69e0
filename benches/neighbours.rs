//! Benchmarks of the neighbour search, at about 10k, 40k and 160k particles.
//!
//! Cases per size, each reported as particles per second (one element = one
//! particle processed by one call):
//!
//! - `grid_build_permute`: `Grid::build` on the positions plus
//!   `Particles::permute` with the order it returns. The particles were
//!   sorted once before timing, as they are after the previous rebuild.
//! - `list_build`: `Neighbours::on_sorted`, the Verlet list (support plus a
//!   run's default skin) of every particle from the grid's candidates. A
//!   rebuild is `grid_build_permute` plus `list_build`; a run does one every
//!   few steps (`summary.json` reports how many).
//! - `list_rebuild`: `Neighbours::rebuild`, what a run pays per rebuild:
//!   the grid, the permutation and the list, into the storage of the last
//!   build.
//! - `list_rebuild_each_pair_once`: the same, for a list that holds each
//!   pair once (`Neighbours::set_after_only`: the b > a of each a, which
//!   is all a run reads when every pass takes each pair once).
//! - `cell_sweep`: one parallel gather over the three candidate ranges of
//!   `Grid::candidates`, testing every distance and counting the pairs
//!   within the kernel support: the loop skeleton of a pass that searches
//!   the cells itself (as the passes did before the list).
//! - `list_sweep`: the same count through the list (`Neighbours::for_each`),
//!   the loop skeleton of every pass now, without pair physics.
//!
//! The scene is the still-water block of `benches/common` (Gaussian kernel,
//! h/dx = 1.2, support 3h). Run with `cargo bench --bench neighbours`
//! (add `-- --quick` for a short run).

mod common;

use common::{count_pairs, report, setup, SIZES};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rayon::prelude::*;
use splashdown::neighbours::{Grid, Neighbours};
use std::hint::black_box;
use std::time::Duration;

fn neighbours(c: &mut Criterion) {
    let cases: Vec<_> = SIZES
        .iter()
        .map(|&target| {
            let (ps, list, pl) = setup(target, "gaussian");
            report("neighbours", &ps, &list, pl.support());
            (ps, list, pl.support())
        })
        .collect();
    let mut group = c.benchmark_group("neighbours");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    for (ps, list, support) in &cases {
        let n = ps.len();
        let radius = list.radius();
        group.throughput(Throughput::Elements(n as u64));
        let mut sorted = ps.clone();
        group.bench_function(BenchmarkId::new("grid_build_permute", n), |b| {
            b.iter(|| {
                let (grid, order) = Grid::build(black_box(&sorted.pos), radius);
                sorted.permute(&order);
                grid
            })
        });
        group.bench_function(BenchmarkId::new("list_build", n), |b| {
            b.iter(|| Neighbours::on_sorted(list.grid.clone(), black_box(&ps.pos)))
        });
        // What a run pays per rebuild: sort, permute and list into the
        // storage of the last build.
        let (mut again, mut reused) = (ps.clone(), list.clone());
        group.bench_function(BenchmarkId::new("list_rebuild", n), |b| {
            b.iter(|| reused.rebuild(black_box(&mut again), radius))
        });
        let (mut again, mut once) = (ps.clone(), Neighbours::default());
        once.set_after_only(true);
        group.bench_function(BenchmarkId::new("list_rebuild_each_pair_once", n), |b| {
            b.iter(|| once.rebuild(black_box(&mut again), radius))
        });
        group.bench_function(BenchmarkId::new("cell_sweep", n), |b| {
            b.iter(|| count_pairs(black_box(ps), &list.grid, *support))
        });
        let support2 = support * support;
        group.bench_function(BenchmarkId::new("list_sweep", n), |b| {
            b.iter(|| {
                (0..n)
                    .into_par_iter()
                    .with_min_len(256)
                    .map(|a| {
                        let mut count = 0usize;
                        list.for_each(a, &ps.pos, |_, _, r2| count += (r2 < support2) as usize);
                        count
                    })
                    .sum::<usize>()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, neighbours);
criterion_main!(benches);
