//! The Martin & Moyce dam break (scenarios/dam_break.rhai) at a coarse
//! resolution, dx = a/20: the surge front against their Table 2.

mod common;

#[test]
fn surge_front_follows_martin_moyce() {
    let a = 0.05715;
    let dx = format!("{}", a / 20.0);
    let scene = common::load("dam_break.rhai", &[("dx", &dx)]);
    let dir = tempfile::tempdir().unwrap();
    let outcome = common::run_in(&scene, dir.path());
    let s = &outcome.summary;
    assert!(outcome.healthy, "{:?}", s.reason);
    let err = |metric: &str| {
        s.errors
            .iter()
            .find(|e| e.quantity == "front" && e.metric == metric)
            .map(|e| e.value)
            .expect("a front error against Martin & Moyce")
    };
    // All 15 points of Table 2 (T <= 3.33) lie inside the run.
    assert_eq!(s.errors[0].points, 15);
    // Tolerance: rms within a/4 and every point within a/3. Simulations
    // of this case run ahead of the experiment (whose gate took time to
    // open); 0.16 a rms was measured at this resolution.
    assert!(err("rms") < 0.25 * a, "rms front error {} m", err("rms"));
    assert!(
        err("max_abs") < a / 3.0,
        "max front error {} m",
        err("max_abs")
    );
    // The density stays within the weakly compressible regime (c = 25 m/s).
    assert!(s.max_density_deviation < 0.05);
    for f in [
        "series.csv",
        "summary.json",
        "compare_front.png",
        "snapshot_t0.1000.png",
    ] {
        assert!(dir.path().join(f).exists(), "{f} missing");
    }
}
