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

/// The deepest any fluid particle of `scene` gets into the tank's walls
/// over its run (m, `Faces::depth_in_walls`; negative outside), and how many particle-steps the
/// kinematic condition of eq. 8.10 held.
fn deepest_past_walls(scene: &splashdown::Scene) -> (f64, u64) {
    let faces = scene.tank_faces().unwrap();
    // Measured here over the whole run, not stopped at the case's limit.
    let mut scene = scene.clone();
    scene.health.max_wall_penetration = None;
    let mut sim = splashdown::simulation::Simulation::new(&scene).unwrap();
    let mut deepest = f64::NEG_INFINITY;
    let duration = scene.run.t_end - scene.run.time_origin;
    while sim.t < duration - 1e-12 {
        sim.step(duration - sim.t).unwrap();
        let ps = &sim.particles;
        for i in 0..ps.len() {
            if ps.kind[i] == splashdown::particles::Kind::Fluid {
                deepest = deepest.max(faces.depth_in_walls(&ps.pos[i]));
            }
        }
    }
    (deepest, sim.wall_corrections)
}

/// A dam break striking a wall (scenarios/stability/dam_break_impact.rhai
/// at dx = 1 cm, through the impact at t = 0.2 s and the run-up to
/// 0.35 s): with Adami's and mDBC's walls no fluid particle gets past a
/// face (but for the round-off of a drift onto it), because the faces
/// are impermeable on the velocity (eq. 8.10).
/// Without that condition the run-up sheet, at a pressure near zero,
/// passes through the far wall: the control shows the check can fail.
#[test]
fn no_fluid_particle_crosses_a_wall_in_a_dam_break_impact() {
    for model in ["adami", "mdbc"] {
        let set = [("dx", "0.01"), ("t_end", "0.35"), ("boundary", model)];
        let scene = common::load("stability/dam_break_impact.rhai", &set);
        let (deepest, held) = deepest_past_walls(&scene);
        // At the face, a drift leaves a particle within round-off of it.
        assert!(
            deepest < 1e-12,
            "{model}: a particle {deepest} m past a face"
        );
        assert!(held > 0, "{model}: the impact never reached a face");
        let mut control = scene.clone();
        control.no_penetration = Some(false);
        let (deepest, held) = deepest_past_walls(&control);
        assert_eq!(held, 0);
        assert!(
            deepest > 0.0,
            "{model} without eq. 8.10: no particle crossed ({deepest} m)"
        );
    }
}
