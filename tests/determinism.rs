//! The same scene gives the same numbers whatever the thread count.

mod common;

use std::process::Command;

fn run(scene: &str, set: &[&str], threads: &str, out: &std::path::Path) -> Vec<u8> {
    let scene = format!("{}/scenarios/{scene}", env!("CARGO_MANIFEST_DIR"));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_splashdown"));
    cmd.args(["run", &scene, "--quiet", "--threads", threads, "--out"])
        .arg(out);
    for s in set {
        cmd.args(["--set", s]);
    }
    assert!(cmd.status().unwrap().success());
    std::fs::read(out.join("series.csv")).unwrap()
}

fn same_for_one_and_two_threads(scene: &str, set: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let one = run(scene, set, "1", &dir.path().join("one"));
    let two = run(scene, set, "2", &dir.path().join("two"));
    assert!(one.len() > 1000);
    assert!(
        one == two,
        "{scene}: series.csv differs between 1 and 2 threads"
    );
}

#[test]
fn dam_break_is_identical_on_one_and_two_threads() {
    same_for_one_and_two_threads("dam_break.rhai", &["dx=0.0028575", "t_end=0.08"]);
}

/// With a body: its force and torque sums must not depend on the threads.
#[test]
fn water_entry_is_identical_on_one_and_two_threads() {
    same_for_one_and_two_threads(
        "water_entry_half_buoyant.rhai",
        &["dx=0.02", "t_end=0.33", "output_every=0.001"],
    );
}

/// The seed's SPH-LANS: the filter pass and the LANS term, thread-blind.
#[test]
fn lans_water_entry_is_identical_on_one_and_two_threads() {
    same_for_one_and_two_threads(
        "water_entry_half_buoyant.rhai",
        &["dx=0.02", "t_end=0.33", "output_every=0.001", "model=lans"],
    );
}

/// Every optional term at once: the difference form with a Shepard filter,
/// particles moving with ubar, delta-SPH, artificial viscosity, XSPH and
/// particle shifting.
#[test]
fn every_model_term_is_identical_on_one_and_two_threads() {
    same_for_one_and_two_threads(
        "water_entry_neutral.rhai",
        &[
            "dx=0.02",
            "t_end=0.33",
            "output_every=0.001",
            "model=lans",
            "lans_form=difference",
            "shepard=true",
            "advect=ubar",
            "density_diffusion=fourtakas",
            "alpha=0.01",
            "xsph=0.5",
            "shifting=2",
        ],
    );
}

/// The Verlet list's skin changes which steps rebuild it, and so the order
/// of the particles and of each sum, but nothing else: a dam break and a
/// water entry (body, walls) stepped with the default skin and with no skin
/// (a rebuild every step, as before the list) agree to round-off.
#[test]
fn the_neighbour_skin_changes_results_only_by_round_off() {
    use splashdown::simulation::Simulation;
    for (name, set, steps) in [
        ("dam_break.rhai", vec![("dx", "0.0028575")], 400),
        ("water_entry_half_buoyant.rhai", vec![("dx", "0.02")], 300),
    ] {
        let scene = common::load(name, &set);
        let mut with_skin = Simulation::new(&scene).unwrap();
        let mut no_skin = Simulation::new(&scene).unwrap();
        no_skin.set_skin(0.0);
        for _ in 0..steps {
            with_skin.step(f64::INFINITY).unwrap();
            no_skin.step(f64::INFINITY).unwrap();
        }
        assert_eq!(
            no_skin.rebuilds,
            steps as u64 + 1,
            "{name}: no skin rebuilds every step"
        );
        assert!(
            with_skin.rebuilds * 3 < no_skin.rebuilds,
            "{name}: the skin lets the list last ({} builds in {steps} steps)",
            with_skin.rebuilds
        );
        // Same particle, by identity: positions within 1e-9 dx, densities
        // within 1e-9 relative.
        let by_id = |sim: &Simulation| {
            let ps = &sim.particles;
            let mut v: Vec<_> = (0..ps.len())
                .map(|i| (ps.id[i], ps.pos[i], ps.rho[i]))
                .collect();
            v.sort_by_key(|e| e.0);
            v
        };
        let (a, b) = (by_id(&with_skin), by_id(&no_skin));
        let dx = scene.dx;
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x.1 - y.1).norm() < 1e-9 * dx,
                "{name}: particle {} moved apart",
                x.0
            );
            assert!(
                ((x.2 - y.2) / y.2).abs() < 1e-9,
                "{name}: density of {}",
                x.0
            );
        }
        assert!((with_skin.t - no_skin.t).abs() < 1e-12 * no_skin.t);
    }
}

/// The boundary models' pass (walls and a moving body), thread-blind.
#[test]
fn boundary_models_are_identical_on_one_and_two_threads() {
    for set in [
        &["boundary=adami"][..],
        &["boundary=mdbc", "density_diffusion=fourtakas"][..],
    ] {
        let mut set = set.to_vec();
        set.extend(["dx=0.02", "t_end=0.33", "output_every=0.001"]);
        same_for_one_and_two_threads("water_entry_half_buoyant.rhai", &set);
    }
}
