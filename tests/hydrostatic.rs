//! Still water in a tank (scenarios/hydrostatic.rhai, its defaults: 0.3 m
//! deep, dx = 1 cm, 2 s): the pressure stays hydrostatic and the water still.

mod common;

#[test]
fn still_water_stays_hydrostatic() {
    let scene = common::load("hydrostatic.rhai", &[]);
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
