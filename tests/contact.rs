//! Contact between solids (docs/method.md §4.3): a body comes to rest on a
//! wall or on another body, under the weight it carries; friction stops a
//! sliding body where Coulomb's law says; a body in water sinks along a
//! wall into the corner instead of sticking to it.

mod common;

use common::{column, load, refusal, run_in, scene_from};
use splashdown::output::series;

const G: f64 = 9.81;

fn last(v: &[f64]) -> f64 {
    *v.last().unwrap()
}

/// A dry tank `width` x 0.5 m at dx = 1 cm (water's density and a sound
/// speed set the contact's stiffness, method.md eq. 4.5) holding `bodies`.
fn dry_tank(width: f64, bodies: &str, t_end: f64, every: f64) -> String {
    format!(
        r#"
        spacing(0.01);
        density(1000.0);
        gravity(0.0, -9.81);
        sound_speed(25.0);
        tank({width}, 0.5);
        {bodies}
        run_until({t_end});
        output_every({every});
        "#
    )
}

/// The stability case `box_on_floor`: a tilted box dropped in an empty
/// tank lands on a corner, rocks and comes to rest flat on the floor, its
/// centre half its height plus the film (dx/2) above it, carried by a
/// contact force equal to its weight; with no friction its centre falls
/// straight down; and the contact only takes energy away.
#[test]
fn a_box_dropped_on_a_dry_floor_comes_to_rest_flat_on_it() {
    let dir = tempfile::tempdir().unwrap();
    let scene = load("stability/box_on_floor.rhai", &[]);
    let out = run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let data = series::read(&dir.path().join("series.csv")).unwrap();
    let (dx, h, mass) = (0.01, 0.1, 500.0 * 0.2 * 0.1);
    let y = column(&data, "body_y");
    let rest = 0.5 * h + 0.5 * dx;
    // Sunk into the film by its weight over the face's stiffness
    // (method.md §4.3): M g / (k w), k = rho0 c0^2 / dx.
    let sink = mass * G / (1000.0 * 25.0 * 25.0 / dx * 0.2);
    assert!(
        (last(&y) - (rest - sink)).abs() < 1e-3 * dx,
        "rests at {} m, expected {} m",
        last(&y),
        rest - sink
    );
    assert!(last(&column(&data, "body_angle")).abs() < 1e-4);
    assert!(last(&column(&data, "body_vy")).abs() < 1e-4);
    let fy = last(&column(&data, "body_contact_fy"));
    assert!(
        (fy / (mass * G) - 1.0).abs() < 1e-3,
        "the floor carries {fy} N/m, the weight is {} N/m",
        mass * G
    );
    // It landed: the contact force was zero before and is not after.
    assert_eq!(column(&data, "body_contact_fy")[0], 0.0);
    for x in column(&data, "body_x") {
        assert!((x - 0.3).abs() < 1e-12, "frictionless, yet x = {x}");
    }
    let drift = column(&data, "energy_drift");
    let top = drift.iter().cloned().fold(f64::MIN, f64::max);
    assert!(top < 1e-9, "the energy grew by {top} of E0");
}

/// A box sliding on a dry floor with friction mu stops after
/// u0^2 / (2 mu g), in u0 / (mu g) (Coulomb's law, eq. 4.4).
#[test]
fn friction_stops_a_sliding_box_where_coulomb_says() {
    let dir = tempfile::tempdir().unwrap();
    let (u0, mu) = (1.0, 0.5);
    let body = format!(
        r#"body(#{{ shape: "rectangle", width: 0.2, height: 0.1, x: 0.2, y: 0.055,
                  density: 500.0, vx: {u0}, friction: {mu} }});"#
    );
    let scene = scene_from(&dry_tank(1.0, &body, 0.4, 0.001), dir.path());
    let out = run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let data = series::read(&dir.path().join("series.csv")).unwrap();
    let (t, x, vx) = (
        column(&data, "t"),
        column(&data, "body_x"),
        column(&data, "body_vx"),
    );
    let distance = last(&x) - 0.2;
    let expected = u0 * u0 / (2.0 * mu * G);
    assert!(
        (distance / expected - 1.0).abs() < 0.01,
        "slid {distance} m, Coulomb says {expected} m"
    );
    let stop = t[vx.iter().position(|v| v.abs() < 1e-3).unwrap()];
    assert!(
        (stop / (u0 / (mu * G)) - 1.0).abs() < 0.02,
        "stopped at {stop} s, Coulomb says {} s",
        u0 / (mu * G)
    );
    assert!(last(&column(&data, "body_angle")).abs() < 1e-3);
}

/// A cylinder dropped on a box lying on the floor comes to rest on top of
/// it: each stands one film above what it rests on, and at rest the floor
/// carries both weights (the reaction of the cylinder on the box goes
/// through the box to the floor).
#[test]
fn a_cylinder_comes_to_rest_on_a_box_on_the_floor() {
    let dir = tempfile::tempdir().unwrap();
    let dx = 0.01;
    let bodies = r#"
        body(#{ shape: "rectangle", width: 0.3, height: 0.1, x: 0.3, y: 0.055, density: 500.0 });
        body(#{ shape: "circle", radius: 0.05, x: 0.3, y: 0.3, density: 800.0 });"#;
    let scene = scene_from(&dry_tank(0.6, bodies, 2.5, 0.01), dir.path());
    let out = run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let data = series::read(&dir.path().join("series.csv")).unwrap();
    let (box_mass, disc_mass) = (500.0 * 0.3 * 0.1, 800.0 * std::f64::consts::PI * 0.0025);
    let top = last(&column(&data, "body_y")) + 0.05;
    let y = last(&column(&data, "body2_y"));
    assert!(
        (y - (top + 0.5 * dx + 0.05)).abs() < 0.05 * dx,
        "the cylinder rests at {y} m, the box's top is at {top} m"
    );
    assert!(last(&column(&data, "body2_vy")).abs() < 1e-3);
    let floor = last(&column(&data, "body_contact_fy")) + last(&column(&data, "body2_contact_fy"));
    let weight = (box_mass + disc_mass) * G;
    assert!(
        (floor / weight - 1.0).abs() < 1e-3,
        "contact forces sum to {floor} N/m, the weights to {weight} N/m"
    );
    let disc = last(&column(&data, "body2_contact_fy"));
    assert!(
        (disc / (disc_mass * G) - 1.0).abs() < 1e-3,
        "the box carries {disc} N/m of the cylinder's {} N/m",
        disc_mass * G
    );
}

/// The stability case `body_at_wall`: a cylinder released against a wall
/// in water sinks into the corner instead of sticking to the wall's
/// lattice, and comes to rest on the floor (the case's own bounds).
#[test]
fn a_cylinder_against_a_wall_sinks_into_the_corner() {
    let dir = tempfile::tempdir().unwrap();
    let scene = load("stability/body_at_wall.rhai", &[]);
    let out = run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let data = series::read(&dir.path().join("series.csv")).unwrap();
    let (r, dx) = (0.04, 0.01);
    let y = last(&column(&data, "body_y"));
    assert!(
        (r - 0.5 * dx..r + 2.0 * dx).contains(&y),
        "ends at y = {y} m"
    );
    assert!(last(&column(&data, "body_vy")).abs() < 0.05);
}

#[test]
fn a_free_body_inside_the_contact_film_is_refused() {
    let e = refusal(
        r#"
        spacing(0.01);
        density(1000.0);
        gravity(0.0, -9.81);
        sound_speed(20.0);
        tank(1.0, 1.0);
        fluid_block(0.0, 0.0, 1.0, 0.5);
        body(#{ shape: "circle", radius: 0.1, x: 0.102, y: 0.5, density: 500.0 });
        run_until(0.1);
        "#,
    );
    let text = e.to_string();
    for w in [
        "scene.rhai:8",
        "0.002 m from the tank's left wall",
        "contact film",
        "at least 0.003 m",
    ] {
        assert!(text.contains(w), "no `{w}` in {text}");
    }
}

/// A run checkpointed while the box rocks on the floor (t = 0.5 s, in
/// contact) and restored takes the very same steps: the contact force, the
/// kicks' input, is carried across.
#[test]
fn a_restart_in_contact_takes_the_same_steps() {
    use splashdown::checkpoint::{Decoder, Encoder};
    use splashdown::simulation::Simulation;
    let dir = tempfile::tempdir().unwrap();
    let scene = load("stability/box_on_floor.rhai", &[]);
    let mut sim = Simulation::new(&scene).unwrap();
    while sim.t < 0.5 {
        sim.step(1.0).unwrap();
    }
    assert!(
        sim.bodies[0].contact_force.y > 0.0,
        "not in contact at 0.5 s"
    );
    let mut e = Encoder::create(dir.path(), "ckpt").unwrap();
    sim.save(&mut e);
    let path = e.finish().unwrap();
    let mut back = Simulation::restore(&scene, &mut Decoder::open(&path).unwrap()).unwrap();
    for _ in 0..2000 {
        sim.step(1.0).unwrap();
        back.step(1.0).unwrap();
    }
    for (a, b) in sim.bodies.iter().zip(&back.bodies) {
        for (x, y) in [
            (a.centre.x, b.centre.x),
            (a.centre.y, b.centre.y),
            (a.angle, b.angle),
            (a.vel.y, b.vel.y),
            (a.omega, b.omega),
            (a.contact_force.y, b.contact_force.y),
        ] {
            assert_eq!(x.to_bits(), y.to_bits());
        }
    }
}
