//! What each pass of the pipeline costs, and what each optional term adds
//! to its pass, at about 40k particles with the seed's Gaussian kernel
//! (h/dx = 1.2, cut at 3h; about 38 neighbours per particle).
//!
//! Group `passes_40k`, one benchmark per pass and model:
//! - `continuity_ns`: eq. 6 alone;
//! - `continuity_delta_sph`: eq. 6 with Fourtakas et al.'s density diffusion;
//! - `filter_lans`: the filter pass of eq. 15 (ubar of every particle);
//! - `momentum_ns`: the equation of state and eq. 7;
//! - `momentum_lans_paper`, `momentum_lans_difference`: eq. 7 plus eq. 17;
//! - `momentum_artificial_viscosity`: eq. 7 plus Monaghan's term.
//!
//! A LANS step runs `filter_lans` and a LANS momentum pass where an NS step
//! runs `momentum_ns`: the ratio of the sums is what LANS costs per step.
//! Throughput is in particles per second (one element = one particle
//! through the pass). The scene is the still-water block of
//! `benches/common`, with velocities at rest: the passes have no
//! data-dependent branch, so their cost does not depend on the values.
//!
//! Run with `cargo bench --bench passes` (add `-- --quick` for a short run).

mod common;

use common::{report, setup_with};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;

const TARGET: usize = 40_000;

fn passes(c: &mut Criterion) {
    let mut group = c.benchmark_group("passes_40k");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));

    let (mut ps, grid, mut pl) = setup_with(TARGET, "gaussian", &[]);
    report("passes_40k", &ps, &grid);
    group.throughput(Throughput::Elements(ps.len() as u64));
    group.bench_function("continuity_ns", |b| {
        b.iter(|| pl.continuity(&mut ps, black_box(&grid)))
    });
    let (mut ps, grid, mut pl) =
        setup_with(TARGET, "gaussian", &[("density_diffusion", "fourtakas")]);
    group.bench_function("continuity_delta_sph", |b| {
        b.iter(|| pl.continuity(&mut ps, black_box(&grid)))
    });

    let (ps, grid, mut pl) = setup_with(TARGET, "gaussian", &[("model", "lans")]);
    group.bench_function("filter_lans", |b| {
        b.iter(|| {
            pl.filter(&ps, black_box(&grid));
            black_box(&pl.ubar);
        })
    });

    let momentum_cases: [(&str, &[(&str, &str)]); 4] = [
        ("momentum_ns", &[]),
        ("momentum_lans_paper", &[("model", "lans")]),
        (
            "momentum_lans_difference",
            &[("model", "lans"), ("lans_form", "difference")],
        ),
        ("momentum_artificial_viscosity", &[("alpha", "0.01")]),
    ];
    for (name, set) in momentum_cases {
        let (mut ps, grid, mut pl) = setup_with(TARGET, "gaussian", set);
        // LANS reads ubar from a filter pass on the same state.
        pl.filter(&ps, &grid);
        group.bench_function(name, |b| {
            b.iter(|| {
                pl.momentum(&mut ps, black_box(&grid));
                black_box(&ps.acc);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, passes);
criterion_main!(benches);
