//! The boundary models (docs/method.md §3, §8): still water stays
//! hydrostatic next to the walls with each of them, and a box released at
//! its draft stays there.

mod common;

use common::{column, scene_from};
use splashdown::output::series;

const MODELS: [&str; 3] = ["dbc", "adami", "mdbc"];

/// What a scene adds for `model`: mDBC is refused without density
/// diffusion (`Scene::validate`), so its scenes get delta-SPH.
fn extra(model: &str) -> &'static str {
    if model == "mdbc" {
        "density_diffusion(\"fourtakas\", 0.1);"
    } else {
        ""
    }
}

/// Water at dx = 1 cm, c = 25 m/s, with the walls and bodies of `model`:
/// the opening of the scenes of the box and the submerged cylinder.
fn still_water(model: &str) -> String {
    format!(
        r#"spacing(0.01);
        density(1000.0);
        viscosity(1.0e-3);
        gravity(0.0, -9.81);
        sound_speed(25.0);
        boundary("{model}");"#
    )
}

/// Mean of `v` over the rows where `t >= from`.
fn late_mean(t: &[f64], v: &[f64], from: f64) -> f64 {
    let late: Vec<f64> = t
        .iter()
        .zip(v)
        .filter(|(t, _)| **t >= from)
        .map(|(_, v)| *v)
        .collect();
    late.iter().sum::<f64>() / late.len() as f64
}

/// Still water, 0.3 m deep, dx = 1 cm, 2 s: with every model the pressure
/// of the fluid is rho0 g (H - y), in the interior and within two
/// spacings of the walls and the floor (rms 1 %, every particle 3 % of
/// rho0 g H), and the water stays still.
#[test]
fn still_water_is_hydrostatic_next_to_the_walls_with_every_model() {
    let (rho0, g, depth, width, dx) = (1000.0, 9.81, 0.3, 0.4, 0.01);
    let p_scale = rho0 * g * depth;
    for model in MODELS {
        let diffusion = if model == "mdbc" { "fourtakas" } else { "none" };
        let scene = common::load(
            "hydrostatic.rhai",
            &[("boundary", model), ("density_diffusion", diffusion)],
        );
        let dir = tempfile::tempdir().unwrap();
        let out = common::run_in(&scene, dir.path());
        assert!(out.healthy, "{model}: {:?}", out.summary.reason);
        let rows = common::read_snapshot(&dir.path().join("snapshot_t2.0000.csv"));
        let (mut n, mut sum2, mut worst, mut worst_near): (usize, f64, f64, f64) =
            (0, 0.0, 0.0, 0.0);
        let mut speed: f64 = 0.0;
        for [x, y, vx, vy, _, p] in rows.iter().filter(|(k, _)| k == "fluid").map(|r| r.1) {
            let err = (p - rho0 * g * (depth - y)).abs();
            n += 1;
            sum2 += err * err;
            worst = worst.max(err);
            if x < 2.0 * dx || x > width - 2.0 * dx || y < 2.0 * dx {
                worst_near = worst_near.max(err);
            }
            speed = speed.max((vx * vx + vy * vy).sqrt());
        }
        let rms = (sum2 / n as f64).sqrt();
        println!(
            "{model}: rms {:.3} %, max {:.3} %, max near walls {:.3} % of rho0 g H; speed {speed:.2e} m/s",
            100.0 * rms / p_scale,
            100.0 * worst / p_scale,
            100.0 * worst_near / p_scale
        );
        assert!(rms < 0.01 * p_scale, "{model}: rms pressure error {rms} Pa");
        assert!(
            worst < 0.03 * p_scale,
            "{model}: max pressure error {worst} Pa"
        );
        assert!(
            worst_near < 0.03 * p_scale,
            "{model}: max pressure error next to the walls {worst_near} Pa"
        );
        assert!(
            speed < 0.01 * (g * depth).sqrt(),
            "{model}: speed {speed} m/s"
        );
    }
}

/// A box of half the water's density (0.2 m x 0.1 m) released at its
/// Archimedes draft (half its height) stays there: the mean of its centre
/// over the last half second of 1 s within a quarter of dx of the draft
/// position, with every model (DBC's too, since the lattice keeps its row
/// beneath the box: `setup::SURFACE_TIE`; it rode 0.47 dx high without).
#[test]
fn a_box_released_at_its_draft_stays_there() {
    let dx = 0.01;
    for model in MODELS {
        let dir = tempfile::tempdir().unwrap();
        let scene = scene_from(
            &format!(
                r#"
                {}
                {}
                tank(0.8, 0.5);
                fluid_block(0.0, 0.0, 0.8, 0.3);
                body(#{{ shape: "rectangle", width: 0.2, height: 0.1, x: 0.4, y: 0.3,
                        density: 500.0, rotation: "fixed" }});
                run_until(1.0);
                output_every(0.01);
                "#,
                still_water(model),
                extra(model)
            ),
            dir.path(),
        );
        let out = common::run_in(&scene, dir.path());
        assert!(out.healthy, "{model}: {:?}", out.summary.reason);
        let data = series::read(&dir.path().join("series.csv")).unwrap();
        let y = late_mean(&column(&data, "t"), &column(&data, "body_y"), 0.5);
        println!(
            "{model}: box centre {y:.5} m, draft position 0.3 m ({:+.2} dx)",
            (y - 0.3) / dx
        );
        assert!((y - 0.3).abs() < 0.25 * dx, "{model}: box centre at {y} m");
    }
}

/// A fixed cylinder (R = 5 cm) fully submerged in still water 0.3 m deep,
/// dx = 1 cm, with Fourtakas delta-SPH: the fluid's force on it, the sum
/// over its particles (eqs. 19-20), averaged over 0.3-0.6 s, is Archimedes' rho0 g
/// pi R^2 upward within 1 % with Adami and mDBC. (DBC, whose gap makes the
/// body act larger, gives +9.4 % here; docs/method.md §8.)
#[test]
fn a_submerged_cylinder_feels_archimedes_buoyancy() {
    let (rho0, g, r) = (1000.0, 9.81, 0.05);
    let archimedes = rho0 * g * std::f64::consts::PI * r * r;
    for model in ["adami", "mdbc"] {
        let dir = tempfile::tempdir().unwrap();
        let scene = scene_from(
            &format!(
                r#"
                {}
                density_diffusion("fourtakas", 0.1);
                tank(0.4, 0.4);
                fluid_block(0.0, 0.0, 0.4, 0.3);
                body(#{{ shape: "circle", radius: {r}, x: 0.2, y: 0.15, density: 1000.0,
                        translation: "fixed", rotation: "fixed" }});
                run_until(0.6);
                output_every(0.01);
                "#,
                still_water(model)
            ),
            dir.path(),
        );
        let out = common::run_in(&scene, dir.path());
        assert!(out.healthy, "{model}: {:?}", out.summary.reason);
        let data = series::read(&dir.path().join("series.csv")).unwrap();
        let t = column(&data, "t");
        let fy = late_mean(&t, &column(&data, "body_fy"), 0.3);
        let fx = late_mean(&t, &column(&data, "body_fx"), 0.3);
        let relative = fy / archimedes - 1.0;
        println!(
            "{model}: mean force ({fx:.3}, {fy:.3}) N/m against rho0 g pi R^2 = {archimedes:.3} N/m ({:+.2} %)",
            100.0 * relative
        );
        assert!(
            relative.abs() < 0.01,
            "{model}: buoyancy off by {relative:+.4}"
        );
        assert!(fx.abs() < 0.01 * archimedes, "{model}: side force {fx} N/m");
    }
}
