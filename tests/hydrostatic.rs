//! Still water in a tank (scenarios/hydrostatic.rhai, its defaults: 0.3 m
//! deep, dx = 1 cm, 2 s): the pressure stays hydrostatic and the water still,
//! with the seed's Gaussian and DBC walls, and with the quintic spline at the
//! scenes' default h = 1.2 dx, Adami walls and delta-SPH.
//!
//! Measured on this scene, and why the quintic case is not the PySPH
//! peer's h = dx: at h = dx the pressure passes (6 Pa rms) but the water
//! does not stay still (2.5 cm/s at 2 s, mid-depth, where the bound below
//! is 1.7 cm/s; 5.4 cm/s at h = 1.5 dx, next to the walls; 1.0 cm/s at
//! 1.2 dx). Without density diffusion the compact kernels keep an acoustic
//! noise of about 2 % of rho0 g H rms (65 Pa with the quintic at h = dx,
//! 55 Pa with Wendland C2 at h = 1.5 dx, against 8 Pa with the Gaussian).

mod common;

#[test]
fn still_water_stays_hydrostatic() {
    stays_hydrostatic(&[]);
}

#[test]
fn still_water_stays_hydrostatic_with_the_quintic_spline() {
    stays_hydrostatic(&[
        ("kernel", "quintic_spline"),
        ("h_over_dx", "1.2"),
        ("boundary", "adami"),
        ("density_diffusion", "fourtakas"),
    ]);
}

fn stays_hydrostatic(set: &[(&str, &str)]) {
    let scene = common::load("hydrostatic.rhai", set);
    let dir = tempfile::tempdir().unwrap();
    let outcome = common::run_in(&scene, dir.path());
    assert!(outcome.healthy, "{:?}", outcome.summary.reason);
    assert!((outcome.summary.simulated_seconds - 2.0).abs() < 1e-9);

    let (rho0, g, depth) = (1000.0, 9.81, 0.3);
    let p_scale = rho0 * g * depth;
    let rows = common::read_snapshot(&dir.path().join("snapshot_t2.0000.csv"));
    let fluid: Vec<[f64; 6]> = rows
        .iter()
        .filter(|(k, _)| k == "fluid")
        .map(|r| r.1)
        .collect();
    assert_eq!(fluid.len(), 1200);
    let mut sum2 = 0.0;
    let mut max_err: f64 = 0.0;
    let mut max_speed: f64 = 0.0;
    for [_, y, vx, vy, _, p] in &fluid {
        let err = (p - rho0 * g * (depth - y)).abs();
        sum2 += err * err;
        max_err = max_err.max(err);
        max_speed = max_speed.max((vx * vx + vy * vy).sqrt());
    }
    let rms = (sum2 / fluid.len() as f64).sqrt();
    // Tolerances: rms within 1 % and every particle within 3 % of the
    // bottom pressure rho0 g H; speeds below 1 % of sqrt(g H).
    assert!(rms < 0.01 * p_scale, "rms pressure error {rms} Pa");
    assert!(max_err < 0.03 * p_scale, "max pressure error {max_err} Pa");
    assert!(
        max_speed < 0.01 * (g * depth).sqrt(),
        "max speed {max_speed} m/s"
    );

    // The probes' time series: the mean over the last second matches the
    // hydrostatic pressure at each probe within 1 %, and no sloshing builds
    // up (kinetic energy stays below 1e-6 of the water's potential energy
    // scale m g H).
    let (cols, data) = splashdown::output::series::read(&dir.path().join("series.csv")).unwrap();
    let col = |name: &str| cols.iter().position(|c| c == name).unwrap();
    let late: Vec<&Vec<f64>> = data.iter().filter(|r| r[0] >= 1.0).collect();
    for (name, y) in [("p_bottom", 0.015), ("p_middle", 0.15), ("p_top", 0.27)] {
        let mean = late.iter().map(|r| r[col(name)]).sum::<f64>() / late.len() as f64;
        let expected = rho0 * g * (depth - y);
        assert!(
            (mean - expected).abs() < 0.01 * p_scale,
            "{name}: mean {mean} Pa, hydrostatic {expected} Pa"
        );
    }
    let mass = rho0 * 0.4 * depth;
    let ke_max = data
        .iter()
        .map(|r| r[col("kinetic_energy")])
        .fold(0.0, f64::max);
    assert!(
        ke_max < 1e-6 * mass * g * depth,
        "kinetic energy reached {ke_max} J/m"
    );
}
