//! Energy accounting (`splashdown::energy`) and the health bounds the
//! stability suite relies on: the energy bound, the wall-penetration bound
//! and the jittered start.

use splashdown::particles::Kind;
use splashdown::physics::eos::Eos;
use splashdown::scene::{self, params::Overrides};
use splashdown::simulation::Simulation;
use splashdown::Scene;
use std::path::Path;

fn scene(source: &str) -> Scene {
    scene::load_source(source, Path::new("test.rhai"), &Overrides::new())
        .unwrap_or_else(|e| panic!("{e}"))
}

/// A 0.4 m x 0.3 m tank at dx = 1 cm, c = 20 m/s, with `rest` added.
fn in_tank(rest: &str) -> Scene {
    scene(&format!(
        "spacing(0.01);\nsound_speed(20.0);\ngravity(0.0, -9.81);\ntank(0.4, 0.3);\n{rest}"
    ))
}

#[test]
fn elastic_energy_is_the_work_of_compression() {
    // e(rho) = int_rho0^rho P(r) / r^2 dr, by Simpson's rule on 2000 panels.
    let (rho0, c) = (1000.0, 30.0);
    for eos in [Eos::Linear, Eos::Tait] {
        for rho in [950.0, 990.0, 1000.0, 1003.0, 1050.0] {
            let n = 2000;
            let h = (rho - rho0) / n as f64;
            let f = |r: f64| eos.pressure(r, rho0, c) / (r * r);
            let mut sum = f(rho0) + f(rho);
            for k in 1..n {
                let w = if k % 2 == 1 { 4.0 } else { 2.0 };
                sum += w * f(rho0 + k as f64 * h);
            }
            let quadrature = sum * h / 3.0;
            let e = eos.elastic_energy(rho, rho0, c);
            assert!(
                (e - quadrature).abs() <= 1e-9 * quadrature.abs().max(1e-12),
                "{eos:?} at {rho}: {e} vs {quadrature}"
            );
            assert!(e >= 0.0, "compression or expansion costs energy");
        }
    }
}

#[test]
fn a_body_in_free_flight_keeps_its_energy_to_round_off() {
    // No fluid, no walls: the leapfrog is exact under constant gravity, so
    // kinetic (translation and rotation) plus potential energy is constant.
    let s = scene(
        r#"
        spacing(0.01);
        sound_speed(10.0);
        gravity(0.0, -9.81);
        body(#{ shape: "circle", radius: 0.05, x: 0.0, y: 1.0, density: 500.0, vx: 1.0, vy: 2.0, omega: 3.0 });
        domain(-10.0, -10.0, 10.0, 10.0);
        run_until(0.5);
        "#,
    );
    let mut sim = Simulation::new(&s).unwrap();
    let e0 = sim.energy();
    // The datum is the body's lowest particle: its centre is above it.
    assert!(e0.kinetic > 0.0 && e0.potential > 0.0, "{e0:?}");
    while sim.t < 0.5 {
        sim.step(0.5 - sim.t).unwrap();
        let drift = sim.energy_drift();
        assert!(drift.abs() < 1e-12, "drift {drift:e} at t = {}", sim.t);
    }
    let e = sim.energy();
    // It rose and fell: energy moved between kinetic and potential.
    assert!(
        (e.kinetic - e0.kinetic).abs() > 1e-3 * e0.kinetic,
        "{e:?} vs {e0:?}"
    );
}

#[test]
fn water_falling_in_a_tank_never_gains_energy() {
    // A dam break: potential energy turns into motion and viscosity and the
    // impact dissipate it; nothing supplies energy, so E(t) <= E(0).
    // A 0.1 m column: u ~ sqrt(2 g 0.1) = 1.4 m/s, c = 14 u.
    let s = in_tank("fluid_block(0.0, 0.0, 0.1, 0.1);\nrun_until(0.4);");
    let mut sim = Simulation::new(&s).unwrap();
    let mut largest: f64 = f64::NEG_INFINITY;
    while sim.t < 0.4 {
        sim.step(0.4 - sim.t).unwrap();
        largest = largest.max(sim.energy_drift());
    }
    let end = sim.energy_drift();
    assert!(largest <= 1e-3, "the energy grew by {largest:e}");
    assert!(end < -1e-3, "the collapse dissipated only {end:e}");
}

#[test]
fn the_energy_bound_stops_a_body_that_pushes_water() {
    // A body driven sideways through the water at 1 m/s (prescribed: its
    // own energy stays constant) does work on it: E grows, and the bound
    // stops the run with the figure.
    let s = in_tank(
        r#"fluid_block(0.0, 0.0, 0.4, 0.2);
        body(#{ shape: "circle", radius: 0.04, x: 0.1, y: 0.1, density: 1000.0, vx: 1.0, translation: "prescribed", rotation: "fixed" });
        max_energy_drift(1e-4);
        run_until(0.1);"#,
    );
    let mut sim = Simulation::new(&s).unwrap();
    let err = loop {
        match sim.step(0.1 - sim.t) {
            Ok(_) if sim.t < 0.1 => continue,
            Ok(_) => panic!(
                "the body pushed water for 0.1 s and E grew by {:e}",
                sim.energy_drift()
            ),
            Err(e) => break e,
        }
    };
    assert!(err.reason.contains("total energy grew"), "{}", err.reason);
    assert!(sim.energy_drift() > 1e-4);
}

#[test]
fn the_wall_bound_stops_a_particle_beyond_a_wall() {
    let s =
        in_tank("fluid_block(0.0, 0.0, 0.4, 0.2);\nmax_wall_penetration(0.005);\nrun_until(0.1);");
    let mut sim = Simulation::new(&s).unwrap();
    sim.step(1.0).unwrap();
    let i = (0..sim.particles.len())
        .find(|&i| sim.particles.kind[i] == Kind::Fluid)
        .unwrap();
    // Into the floor by 8 mm: beyond the 5 mm allowed.
    sim.particles.pos[i].y = -0.008;
    let err = sim.step(1.0).unwrap_err();
    assert!(
        err.reason.contains("deep in the tank's walls"),
        "{}",
        err.reason
    );
}

#[test]
fn a_jittered_start_moves_particles_off_their_sites_by_at_most_the_fraction() {
    let base = "fluid_block(0.0, 0.0, 0.4, 0.2);\nrun_until(0.1);\n";
    let lattice = splashdown::setup::particles(&in_tank(base));
    let jittered = splashdown::setup::particles(&in_tank(&format!("{base}jitter(0.2, 3);")));
    let again = splashdown::setup::particles(&in_tank(&format!("{base}jitter(0.2, 3);")));
    assert_eq!(lattice.len(), jittered.len());
    let mut largest: f64 = 0.0;
    let mut moved = 0;
    for i in 0..lattice.len() {
        let d = jittered.pos[i] - lattice.pos[i];
        if lattice.kind[i] != Kind::Fluid {
            assert_eq!(d.norm(), 0.0, "walls stay on their sites");
            continue;
        }
        largest = largest.max(d.x.abs()).max(d.y.abs());
        moved += usize::from(d.norm() > 1e-4);
        assert_eq!(
            jittered.rho[i], lattice.rho[i],
            "densities stay hydrostatic"
        );
        assert_eq!(
            jittered.pos[i], again.pos[i],
            "the same seed, the same start"
        );
    }
    assert!(
        largest <= 0.2 * 0.01 && largest > 0.19 * 0.01,
        "largest offset {largest}"
    );
    assert!(moved > lattice.len() / 2);
}
