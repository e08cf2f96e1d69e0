//! Benchmarks of the force loop, at about 10k, 40k and 160k particles.
//!
//! Each call evaluates every rate of one step: `Pipeline::continuity`
//! (the density-rate sweep) then `Pipeline::momentum` (the equation of state
//! and the sweep summing pressure, viscosity with mu = 1e-3 Pa s, and
//! gravity), i.e. the force loop of `Simulation::step` without the
//! neighbour rebuild and the integrator. Throughput is reported as particle-steps per
//! second (one element = one particle taken through both passes by one
//! call). Two groups:
//!
//! - `forces_gaussian`: the project's default Gaussian kernel at h/dx = 1.2,
//!   cut at 3h;
//! - `forces_wendland_c2`: the Wendland C2 kernel at h/dx = 1.2 (support 2h).
//!
//! The particles are those of a scene: a square block of still water in
//! hydrostatic balance in a tank with three layers of wall particles, built
//! through the scene language, with fluid positions jittered by up to 5 % of
//! dx, then sorted by cell once before timing, with the neighbour list a
//! run builds (support plus the default skin; the evaluation moves no
//! particle). The particle count and the mean number of
//! neighbours per particle are printed to stderr once per size and kernel.
//! The scene is built in `benches/common`, shared with `benches/neighbours.rs`.
//!
//! Run with `cargo bench --bench forces` (add `-- --quick` for a short run).

mod common;

use common::{report, setup, SIZES};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;

/// One benchmark group: the continuity and momentum passes with `kernel`,
/// at every size.
fn forces_with(c: &mut Criterion, kernel: &str) {
    let mut group = c.benchmark_group(format!("forces_{kernel}"));
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    for &target in &SIZES {
        let (mut ps, list, mut pipeline) = setup(target, kernel);
        assert!(
            pipeline.viscous(),
            "the benchmark scene must run the viscous term"
        );
        report(&format!("forces_{kernel}"), &ps, &list, pipeline.support());
        group.throughput(Throughput::Elements(ps.len() as u64));
        group.bench_function(BenchmarkId::from_parameter(ps.len()), |b| {
            b.iter(|| {
                pipeline.continuity(&mut ps, black_box(&list));
                pipeline.momentum(&mut ps, black_box(&list));
                black_box(&ps.acc);
                black_box(&ps.drho);
            })
        });
    }
    group.finish();
}

fn forces(c: &mut Criterion) {
    forces_with(c, "gaussian");
    forces_with(c, "wendland_c2");
}

criterion_group!(benches, forces);
criterion_main!(benches);
