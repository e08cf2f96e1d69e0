//! The one-sweep integrator (`integrator("verlet")`, docs/method.md eq.
//! 1.7): its joint sweep gives the continuity and momentum passes' very
//! bits; still water stays still under it; the seed case follows the
//! leapfrog's; its runs are the same on one thread and on two and after a
//! restart, with and without density diffusion (applied a step late, eq.
//! 1.8); and what it cannot run is refused at the line that asks for it.

mod common;

use splashdown::dim::Vector;
use splashdown::scene::{self, params::Overrides};
use splashdown::simulation::Simulation;
use std::path::Path;

/// The density rates and accelerations of the state of `sim`: from the
/// leapfrog's passes (filter, momentum, continuity) if `joint` is false,
/// else from the filter pass and the joint sweep, with the diffusive rate
/// it keeps apart (if any) added back as the continuity pass adds it.
fn rates(sim: &mut Simulation, joint: bool, each_pair_once: bool) -> (Vec<f64>, Vec<Vector>) {
    sim.set_each_pair_once(each_pair_once);
    let (ps, nb) = (&mut sim.particles, &sim.neighbours);
    sim.pipeline.filter(ps, nb);
    if joint {
        sim.pipeline.joint(ps, nb);
        if let Some(d) = sim.pipeline.lagged_diffusion() {
            let drho = ps.drho.iter().zip(d).map(|(c, d)| c + d).collect();
            return (drho, ps.acc.clone());
        }
    } else {
        // The momentum pass first: its boundary pass sets the walls'
        // densities the continuity pass reads, as the joint sweep's does.
        sim.pipeline.momentum(ps, nb);
        sim.pipeline.continuity(ps, nb);
    }
    (ps.drho.clone(), ps.acc.clone())
}

/// The joint sweep sums each equation's terms in the order and with the
/// arithmetic of its own pass: the same bits as the two passes, with
/// walls and a body under each boundary model, LANS in both forms with
/// the filtered drift, artificial viscosity, each pair once and the
/// gather. With density diffusion, eq. 6's rate and the diffusive one it
/// keeps apart add up to the continuity pass's very bits; under the
/// gather, whose diffusive rate is a difference of two continuity passes,
/// to round-off (1e-12 of the largest rate).
#[test]
fn the_joint_sweep_gives_the_two_passes_bits() {
    type Case<'a> = (&'a str, &'a [(&'a str, &'a str)], usize);
    let cases: [Case; 7] = [
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("boundary", "adami"),
                ("density_diffusion", "fourtakas"),
            ],
            300,
        ),
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("boundary", "mdbc"),
                ("density_diffusion", "fourtakas"),
            ],
            300,
        ),
        ("water_entry_half_buoyant.rhai", &[("dx", "0.02")], 300),
        (
            "water_entry_half_buoyant.rhai",
            &[("dx", "0.02"), ("boundary", "adami"), ("slip", "free_slip")],
            300,
        ),
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("model", "lans"),
                ("lans_form", "difference"),
                ("advect", "ubar"),
                ("alpha", "0.01"),
            ],
            300,
        ),
        (
            "water_entry_half_buoyant.rhai",
            &[("dx", "0.02"), ("model", "lans"), ("kernel", "wendland")],
            300,
        ),
        ("dam_break.rhai", &[("dx", "0.004")], 400),
    ];
    for (name, set, steps) in cases {
        for once in [true, false] {
            let mut sim = common::advanced(name, set, steps);
            let (drho, acc) = rates(&mut sim, false, once);
            let (drho_j, acc_j) = rates(&mut sim, true, once);
            assert!(drho.iter().any(|d| *d != 0.0), "{name} {set:?}: no flow");
            let diffused = set.iter().any(|(k, _)| *k == "density_diffusion");
            let largest = drho.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            for i in 0..drho.len() {
                if diffused && !once {
                    assert!(
                        (drho[i] - drho_j[i]).abs() <= 1e-12 * largest,
                        "{name} {set:?} gather: d rho/dt of particle {i}: {} against {}",
                        drho[i],
                        drho_j[i]
                    );
                } else {
                    assert_eq!(
                        drho[i].to_bits(),
                        drho_j[i].to_bits(),
                        "{name} {set:?} once={once}: d rho/dt of particle {i}"
                    );
                }
                assert_eq!(acc[i], acc_j[i], "{name} {set:?} once={once}: du/dt of {i}");
            }
        }
    }
}

/// Still water in a tank (0.4 m x 0.3 m deep, dx = 15 mm, c = 10 sqrt(2 g
/// H)), 2 s under the Verlet step, without and with Fourtakas density
/// diffusion (applied a step late, eq. 1.8; applied at the step's own
/// state it grew the odd-even mode until the seed case went unstable
/// within 161 steps at dx = 1 cm): it stays still (rms speed below 1
/// cm/s, as the stability case `hydrostatic_long` asks of the leapfrog),
/// its energy within 1e-4 of the start, and the floor's pressure rho0 g H
/// within 3 %.
#[test]
fn still_water_stays_still_under_the_verlet_step() {
    for diffusion in ["", "density_diffusion(\"fourtakas\", 0.1);"] {
        still_water_under_verlet(diffusion);
    }
}

fn still_water_under_verlet(diffusion: &str) {
    let source = r#"
        let depth = 0.3; let width = 0.4; let g = 9.81;
        spacing(0.015);
        density(1000.0);
        viscosity(1.0e-3);
        gravity(0.0, -g);
        sound_speed(10.0 * sqrt(2.0 * g * depth));
        tank(width, depth + 0.1);
        fluid_block(0.0, 0.0, width, depth);
        integrator("verlet");
        run_until(2.0);
    "#;
    let source = format!("{source}{diffusion}");
    let scene = scene::load_source(&source, Path::new("still.rhai"), &Overrides::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let mut sim = Simulation::new(&scene).unwrap();
    while sim.t < 2.0 {
        sim.step(2.0 - sim.t).unwrap();
    }
    let ps = &sim.particles;
    let fluid: Vec<usize> = (0..ps.len())
        .filter(|&i| ps.kind[i] == splashdown::particles::Kind::Fluid)
        .collect();
    let (m, ke) = fluid.iter().fold((0.0, 0.0), |(m, ke), &i| {
        (
            m + ps.mass[i],
            ke + 0.5 * ps.mass[i] * ps.vel[i].norm_squared(),
        )
    });
    let rms_speed = (2.0 * ke / m).sqrt();
    assert!(
        rms_speed < 0.01,
        "{diffusion}: rms speed {rms_speed} m/s after 2 s"
    );
    let drift = sim.energy_drift();
    assert!(drift.abs() < 1e-4, "{diffusion}: energy drift {drift}");
    // The pressure of the fluid particles of the lowest row, against
    // hydrostatics at their depth.
    let (mut p, mut p_exact, mut n) = (0.0, 0.0, 0);
    for &i in &fluid {
        if ps.pos[i].y < 0.015 {
            p += ps.p[i];
            p_exact += 1000.0 * 9.81 * (0.3 - ps.pos[i].y);
            n += 1;
        }
    }
    assert!(n > 20, "{n} particles in the lowest row");
    let ratio = p / p_exact;
    assert!(
        (ratio - 1.0).abs() < 0.03,
        "{diffusion}: floor pressure {ratio} of rho0 g (H - y)"
    );
}

/// The seed case at dx = 20 mm (5.5 particles per diameter): the Verlet
/// step's penetration depth stays within 2 mm of the leapfrog's at every
/// output instant of the descent, to the leapfrog's deepest point, and
/// its deepest point within 2 mm of the leapfrog's (measured: 1.3 mm and
/// 1.4 mm; in the rebound that follows, which so coarse a cylinder
/// resolves poorly, the two part by up to 5.3 mm at 0.55 s).
#[test]
fn the_seed_case_under_verlet_follows_the_leapfrog() {
    let depth = |integrator: &str| {
        let scene = common::load(
            "water_entry_half_buoyant.rhai",
            &[("dx", "0.02"), ("integrator", integrator)],
        );
        let dir = tempfile::tempdir().unwrap();
        common::run_in(&scene, dir.path());
        let mut r = csv::Reader::from_path(dir.path().join("series.csv")).unwrap();
        let col = r
            .headers()
            .unwrap()
            .iter()
            .position(|h| h == "penetration_depth")
            .unwrap();
        r.records()
            .map(|rec| rec.unwrap()[col].parse::<f64>().unwrap())
            .collect::<Vec<f64>>()
    };
    let (leapfrog, verlet) = (depth("leapfrog"), depth("verlet"));
    assert_eq!(leapfrog.len(), verlet.len());
    let deepest = |d: &[f64]| d.iter().copied().fold(0.0, f64::max);
    let bottom = leapfrog
        .iter()
        .position(|d| *d == deepest(&leapfrog))
        .unwrap();
    assert!(deepest(&leapfrog) > 0.05, "the cylinder did not sink");
    for (i, (a, b)) in leapfrog.iter().zip(&verlet).enumerate().take(bottom + 1) {
        assert!((a - b).abs() < 2e-3, "output {i}: {a} m against {b} m");
    }
    let (a, b) = (deepest(&leapfrog), deepest(&verlet));
    assert!((a - b).abs() < 2e-3, "deepest {a} m against {b} m");
}

/// Positions, velocities and densities by particle identity.
fn state(sim: &Simulation) -> Vec<(u32, Vector, Vector, f64)> {
    let ps = &sim.particles;
    let mut v: Vec<_> = (0..ps.len())
        .map(|i| (ps.id[i], ps.pos[i], ps.vel[i], ps.rho[i]))
        .collect();
    v.sort_by_key(|e| e.0);
    v
}

fn assert_same(x: &[(u32, Vector, Vector, f64)], y: &[(u32, Vector, Vector, f64)], what: &str) {
    for (a, b) in x.iter().zip(y) {
        assert_eq!(a.0, b.0);
        assert_eq!((a.1, a.2), (b.1, b.2), "{what}: particle {}", a.0);
        assert_eq!(a.3.to_bits(), b.3.to_bits(), "{what}: density of {}", a.0);
    }
}

/// With Euler steps every 7 steps (so that both kinds of step, and list
/// rebuilds, fall on either side of the checkpoint), the seed case with
/// the LANS filter's drift, and with Adami's walls and density diffusion
/// (whose rates of this state and the one before a restart must carry):
/// the same bits on one thread and on two, and a run restored from a
/// checkpoint takes the very same steps.
#[test]
fn verlet_runs_are_the_same_on_any_thread_count_and_after_a_restart() {
    let common = [
        ("dx", "0.02"),
        ("integrator", "verlet"),
        ("euler_every", "7"),
    ];
    let lans = [
        ("model", "lans"),
        ("lans_form", "difference"),
        ("advect", "ubar"),
    ];
    let diffusion = [("boundary", "adami"), ("density_diffusion", "fourtakas")];
    for extra in [&lans[..], &diffusion[..]] {
        let set: Vec<(&str, &str)> = common.iter().chain(extra).copied().collect();
        same_on_any_thread_count_and_after_a_restart(&set);
    }
}

fn same_on_any_thread_count_and_after_a_restart(set: &[(&str, &str)]) {
    use splashdown::checkpoint::{Decoder, Encoder};
    let scene = common::load("water_entry_half_buoyant.rhai", set);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| state(&common::advanced("water_entry_half_buoyant.rhai", set, 300)))
    };
    assert_same(&run(1), &run(2), "one thread against two");

    let dir = tempfile::tempdir().unwrap();
    let mut sim = common::advanced("water_entry_half_buoyant.rhai", set, 150);
    let mut e = Encoder::create(dir.path(), "ckpt").unwrap();
    sim.save(&mut e);
    let path = e.finish().unwrap();
    let mut back = Simulation::restore(&scene, &mut Decoder::open(&path).unwrap()).unwrap();
    let rebuilds = sim.rebuilds;
    for _ in 0..150 {
        sim.step(f64::INFINITY).unwrap();
        back.step(f64::INFINITY).unwrap();
    }
    assert!(
        sim.rebuilds > rebuilds,
        "no list rebuild after the checkpoint"
    );
    assert_same(
        &state(&sim),
        &state(&back),
        "restored against uninterrupted",
    );
    assert_eq!(sim.t.to_bits(), back.t.to_bits());
}

/// An unknown integrator or a bad `euler_every` is refused at its line,
/// with what to change; density diffusion with the Verlet step, refused
/// until it was applied a step late (eq. 1.8), is accepted.
#[test]
fn what_the_verlet_step_cannot_run_is_refused_at_its_line() {
    let base = "spacing(0.02);\nsound_speed(20.0);\ntank(0.4, 0.4);\nfluid_block(0.0, 0.0, 0.4, 0.2);\nrun_until(0.1);\n";
    let load = |extra: &str| {
        let source = format!("{base}{extra}");
        scene::load_source(&source, Path::new("s.rhai"), &Overrides::default())
    };
    assert!(load("integrator(\"verlet\");\n").is_ok());
    assert!(load("density_diffusion(\"fourtakas\", 0.1);\n").is_ok());
    assert!(load("density_diffusion(\"fourtakas\", 0.1);\nintegrator(\"verlet\");\n").is_ok());
    let refused = |extra: &str| {
        let source = format!("{base}{extra}");
        let e = scene::load_source(&source, Path::new("s.rhai"), &Overrides::default())
            .err()
            .unwrap_or_else(|| panic!("{extra:?} was accepted"));
        e.to_string()
    };
    let e = refused("integrator(\"verlett\");\n");
    assert!(
        e.contains("s.rhai:6") && e.contains("did you mean \"verlet\""),
        "{e}"
    );
    let e = refused("integrator(\"verlet\", #{ euler_every: 0 });\n");
    assert!(e.contains("s.rhai:6") && e.contains("euler_every"), "{e}");
    let e = refused("integrator(\"leapfrog\", #{ euler_every: 10 });\n");
    assert!(e.contains("unknown key `euler_every`"), "{e}");
}
