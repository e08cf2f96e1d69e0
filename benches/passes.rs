//! What each pass of a step costs, and what each optional term adds to its
//! pass, at about 10k, 40k and 160k particles with the seed's Gaussian
//! kernel (h/dx = 1.2, cut at 3h; about 38 neighbours per particle).
//!
//! Group `passes`, one benchmark per pass and model, per size:
//! - `continuity_ns`: eq. 6 alone;
//! - `continuity_delta_sph`: eq. 6 with Fourtakas et al.'s density diffusion;
//! - `eos`: the equation of state (eq. 8) alone;
//! - `filter_lans`: the LANS filter pass of eq. 15 (ubar of every particle);
//! - `momentum_ns`: the equation of state and eq. 7;
//! - `momentum_lans_paper`, `momentum_lans_difference`: eq. 7 plus the LANS
//!   term of eq. 17 (its cost is these less `momentum_ns`);
//! - `momentum_artificial_viscosity`: eq. 7 plus Monaghan's term;
//! - `joint_ns`: the equation of state and eqs. 6 and 7 in one sweep, as
//!   the one-sweep integrator runs them (`integrator("verlet")`,
//!   `Pipeline::joint`): what it saves is `continuity_ns` plus
//!   `momentum_ns` less this;
//! - `integrate`: the leapfrog's kicks, drifts and density update of one
//!   step (`integrator`), no neighbour sweep;
//! - `boundary_adami`, `boundary_mdbc`: the boundary pass of each model
//!   (docs/method.md §8) over the tank's wall particles (DBC has none);
//!   mDBC with the density diffusion it requires;
//! - `body_reduction`: the force and torque sums of eqs. 19 and 20 over a
//!   submerged cylinder's particles (the scene with `body = true`).
//!
//! A LANS step runs `filter_lans` and a LANS momentum pass where an NS step
//! runs `momentum_ns`. Throughput of a neighbour pass (continuity, filter,
//! momentum, boundary) is in ordered pairs (a, b) summed per second: one
//! element = one entry of the full neighbour list (self pair and skin
//! included; for the boundary passes, the entries of the wall particles),
//! so the distance to the cores' arithmetic limit is visible. The
//! continuity and momentum passes take each pair once (`*_gather`: the
//! gather over every particle's full list, `--pairs gather`), so they
//! evaluate a pair's kernel once for two elements: their pair evaluations
//! per second are half the throughput shown. Throughput of
//! `eos`, `integrate` and `body_reduction` is in particles per second (one
//! element = one particle through the pass). The scene is the still-water block of
//! `benches/common`, with velocities at rest: the passes have no
//! data-dependent branch, so their cost does not depend on the values.
//!
//! Run with `cargo bench --bench passes` (add `-- --quick` for a short run).

mod common;

use common::{report, setup_with, SIZES};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use splashdown::{body, integrator};
use std::hint::black_box;
use std::time::Duration;

fn passes(c: &mut Criterion) {
    let mut group = c.benchmark_group("passes");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    for target in SIZES {
        let (mut ps, list, mut pl) = setup_with(target, "gaussian", &[]);
        report("passes", &ps, &list, pl.support());
        let n = ps.len();
        let per_particle = Throughput::Elements(n as u64);
        let per_pair = Throughput::Elements(list.pairs() as u64);
        let id = |name: &str| BenchmarkId::new(name, n);
        group.throughput(per_pair.clone());
        group.bench_function(id("continuity_ns"), |b| {
            b.iter(|| pl.continuity(&mut ps, black_box(&list)))
        });
        pl.each_pair_once = false;
        group.bench_function(id("continuity_ns_gather"), |b| {
            b.iter(|| pl.continuity(&mut ps, black_box(&list)))
        });
        pl.each_pair_once = true;
        group.throughput(per_particle.clone());
        group.bench_function(id("eos"), |b| b.iter(|| pl.eos_pass(black_box(&mut ps))));
        group.bench_function(id("integrate"), |b| {
            b.iter(|| {
                let dt = 1e-9;
                integrator::first_kick(&mut ps, dt, None);
                integrator::drift(&mut ps, 0.5 * dt);
                integrator::advance_density(&mut ps, dt);
                integrator::drift(&mut ps, 0.5 * dt);
                integrator::second_kick(&mut ps, dt);
            })
        });
        let (mut ps, list, mut pl) =
            setup_with(target, "gaussian", &[("density_diffusion", "fourtakas")]);
        group.throughput(per_pair.clone());
        group.bench_function(id("continuity_delta_sph"), |b| {
            b.iter(|| pl.continuity(&mut ps, black_box(&list)))
        });
        let (ps, list, mut pl) = setup_with(target, "gaussian", &[("model", "lans")]);
        group.bench_function(id("filter_lans"), |b| {
            b.iter(|| {
                pl.filter(&ps, black_box(&list));
                black_box(&pl.ubar);
            })
        });
        let momentum_cases: [(&str, &[(&str, &str)]); 5] = [
            ("momentum_ns", &[]),
            ("momentum_ns_gather", &[]),
            ("momentum_lans_paper", &[("model", "lans")]),
            (
                "momentum_lans_difference",
                &[("model", "lans"), ("lans_form", "difference")],
            ),
            ("momentum_artificial_viscosity", &[("alpha", "0.01")]),
        ];
        for (name, set) in momentum_cases {
            let (mut ps, list, mut pl) = setup_with(target, "gaussian", set);
            pl.each_pair_once = !name.ends_with("_gather");
            // LANS reads ubar from a filter pass on the same state.
            pl.filter(&ps, &list);
            group.bench_function(id(name), |b| {
                b.iter(|| {
                    pl.momentum(&mut ps, black_box(&list));
                    black_box(&ps.acc);
                })
            });
        }
        let (mut ps, list, mut pl) = setup_with(target, "gaussian", &[]);
        group.bench_function(id("joint_ns"), |b| {
            b.iter(|| {
                pl.joint(&mut ps, black_box(&list));
                black_box((&ps.drho, &ps.acc));
            })
        });
        let boundary_cases: [(&str, &[(&str, &str)]); 2] = [
            ("boundary_adami", &[("boundary", "adami")]),
            (
                "boundary_mdbc",
                &[("boundary", "mdbc"), ("density_diffusion", "fourtakas")],
            ),
        ];
        for (name, set) in boundary_cases {
            let (mut ps, list, mut pl) = setup_with(target, "gaussian", set);
            pl.eos_pass(&mut ps);
            let wall_pairs: usize = (0..ps.len())
                .filter(|&a| ps.kind[a] == splashdown::particles::Kind::Wall)
                .map(|a| list.of(a).len())
                .sum();
            group.throughput(Throughput::Elements(wall_pairs as u64));
            group.bench_function(id(name), |b| {
                b.iter(|| {
                    pl.boundary_pass(&mut ps, black_box(&list));
                    black_box(&ps.p);
                })
            });
        }
        group.throughput(per_particle.clone());
        let scene = common::scene(target, "gaussian", &[("body", "true")]);
        let mut sim = splashdown::simulation::Simulation::new(&scene).expect("body scene");
        let members = body::Members::of(&sim.particles);
        group.bench_function(id("body_reduction"), |b| {
            b.iter(|| body::reduce_forces(black_box(&sim.particles), &mut sim.bodies, &members))
        });
    }
    group.finish();
}

criterion_group!(benches, passes);
criterion_main!(benches);
