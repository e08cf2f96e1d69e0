//! The continuity and momentum passes over each pair of the list once
//! (`Pipeline::each_pair_once`, the default) against the gather over every
//! particle's full list: the same density rates and accelerations to
//! round-off, for every term that takes pairs once (eq. 6, Fourtakas and
//! Molteni diffusion, eq. 7's pressure and Morris viscosity, Monaghan's
//! artificial viscosity, the LANS filter of eq. 15 and term of eq. 17 in
//! both forms, XSPH), with
//! walls, bodies and each boundary model; and
//! the same bits on one thread and on two.

mod common;

use splashdown::dim::Vector;
use splashdown::simulation::Simulation;

/// The density rates, the filtered velocities (with the drift
/// corrections, where the model has a filter pass) and the accelerations
/// of one continuity, one filter and one momentum pass on `sim`'s state,
/// each pair once or not.
fn rates(sim: &mut Simulation, each_pair_once: bool) -> (Vec<f64>, Vec<Vector>, Vec<Vector>) {
    sim.set_each_pair_once(each_pair_once);
    let (ps, nb) = (&mut sim.particles, &sim.neighbours);
    sim.pipeline.continuity(ps, nb);
    sim.pipeline.filter(ps, nb);
    sim.pipeline.momentum(ps, nb);
    let mut filtered = sim.pipeline.ubar.clone();
    filtered.extend_from_slice(sim.pipeline.drift_correction().unwrap_or(&[]));
    (ps.drho.clone(), filtered, ps.acc.clone())
}

/// The largest difference between `x` and `y`, over the largest |x|.
fn relative_difference(x: &[f64], y: &[f64]) -> f64 {
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = x
        .iter()
        .zip(y)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    diff / scale
}

/// A scene, its settings and how many steps to advance it.
type Case<'a> = (&'a str, &'a [(&'a str, &'a str)], usize);

#[test]
fn each_pair_once_gives_the_full_gathers_sums_to_round_off() {
    let cases: [Case; 9] = [
        // A body in the water, DBC, the seed's terms.
        ("water_entry_half_buoyant.rhai", &[("dx", "0.02")], 400),
        // With Fourtakas diffusion and artificial viscosity.
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("density_diffusion", "fourtakas"),
                ("alpha", "0.02"),
            ],
            400,
        ),
        // Adami walls and body, Wendland C2 (the most accurate configuration).
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("boundary", "adami"),
                ("kernel", "wendland_c2"),
                ("h_over_dx", "1.5"),
                ("density_diffusion", "fourtakas"),
            ],
            400,
        ),
        // mDBC walls and body, Molteni diffusion.
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("boundary", "mdbc"),
                ("density_diffusion", "molteni"),
            ],
            400,
        ),
        // LANS, both forms of eq. 17 (with the filter pass).
        (
            "water_entry_half_buoyant.rhai",
            &[("dx", "0.02"), ("model", "lans")],
            400,
        ),
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("model", "lans"),
                ("lans_form", "difference"),
            ],
            400,
        ),
        // The filter Shepard-normalised, particles moving with ubar, and
        // XSPH and shifting in the same pass.
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("model", "lans"),
                ("shepard", "true"),
                ("advect", "ubar"),
                ("xsph", "0.5"),
                ("shifting", "2"),
            ],
            400,
        ),
        // Particle shifting (the filter pass with the kernel's gradient),
        // with the Wendland kernel and Adami walls.
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("shifting", "2"),
                ("kernel", "wendland"),
                ("h_over_dx", "1.5"),
                ("boundary", "adami"),
            ],
            400,
        ),
        // Adami no-slip walls in a dam break.
        (
            "dam_break.rhai",
            &[("dx", "0.005"), ("boundary", "adami")],
            300,
        ),
    ];
    for (name, set, steps) in cases {
        let mut sim = common::advanced(name, set, steps);
        let (drho_full, ubar_full, acc_full) = rates(&mut sim, false);
        let (drho_once, ubar_once, acc_once) = rates(&mut sim, true);
        let d = relative_difference(&drho_full, &drho_once);
        let flat = |v: &[Vector]| -> Vec<f64> { v.iter().flat_map(|u| [u.x, u.y]).collect() };
        assert_eq!(ubar_full.len(), ubar_once.len());
        if !ubar_full.is_empty() {
            let u = relative_difference(&flat(&ubar_full), &flat(&ubar_once));
            eprintln!("{name} {set:?}: ubar and drift correction {u:.1e} of the largest");
            assert!(
                u < 1e-10,
                "{name} {set:?}: the filter pass differs by {u:e}"
            );
        }
        let ax: Vec<f64> = acc_full.iter().flat_map(|a| [a.x, a.y]).collect();
        let ay: Vec<f64> = acc_once.iter().flat_map(|a| [a.x, a.y]).collect();
        let a = relative_difference(&ax, &ay);
        eprintln!("{name} {set:?}: drho {d:.1e}, acc {a:.1e} of the largest");
        // A missing or doubled pair would differ by about 1e-2 of the
        // largest value; round-off over ~45 summands by about 1e-14.
        assert!(d < 1e-10, "{name} {set:?}: density rates differ by {d:e}");
        assert!(a < 1e-10, "{name} {set:?}: accelerations differ by {a:e}");
        // Wall particles get no acceleration either way.
        for (i, k) in sim.particles.kind.iter().enumerate() {
            if splashdown::boundary::is_fixed(*k) {
                assert_eq!(acc_once[i], Vector::zeros());
            }
        }
    }
}

/// The pairs-once passes add each slot's shares in an order the list
/// fixes: one thread and two give the same bits (a body, delta-SPH, a
/// boundary pass).
#[test]
fn each_pair_once_is_identical_on_one_and_two_threads() {
    let set: &[(&str, &str)] = &[
        ("dx", "0.02"),
        ("boundary", "adami"),
        ("density_diffusion", "fourtakas"),
    ];
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let sim = common::advanced("water_entry_half_buoyant.rhai", set, 300);
            let ps = &sim.particles;
            let mut v: Vec<_> = (0..ps.len())
                .map(|i| (ps.id[i], ps.pos[i], ps.rho[i].to_bits()))
                .collect();
            v.sort_by_key(|e| e.0);
            let b = &sim.bodies[0];
            (v, format!("{:?} {:?}", b.centre, b.vel))
        })
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.1, two.1, "the body");
    for (x, y) in one.0.iter().zip(&two.0) {
        assert_eq!(x, y, "particle {}", x.0);
    }
}

/// `--pairs` takes once or gather; anything else is refused with exit
/// status 2 and the names it takes. The way that ran is in summary.json
/// and in `check`; the two ways give the same run to round-off.
#[test]
fn the_command_line_chooses_and_reports_how_pairs_are_summed() {
    let bin = env!("CARGO_BIN_EXE_splashdown");
    let scene = common::scenario("hydrostatic.rhai");
    let out = std::process::Command::new(bin)
        .args(["--pairs", "twice", "check"])
        .arg(&scene)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("once, gather"), "{err}");
    let summary = |how: &str| -> serde_json::Value {
        let dir = tempfile::tempdir().unwrap();
        let status = std::process::Command::new(bin)
            .args(["run", "--quiet", "--pairs", how, "--set", "t_end=0.05"])
            .arg("--out")
            .arg(dir.path())
            .arg(&scene)
            .status()
            .unwrap();
        assert!(status.success());
        let text = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
        serde_json::from_str(&text).unwrap()
    };
    let (once, gather) = (summary("once"), summary("gather"));
    assert_eq!(once["provenance"]["pair_sums"], "once");
    assert_eq!(gather["provenance"]["pair_sums"], "gather");
    // NS with DBC walls: taken once, the list holds each pair once; the
    // gather reads whole rows. Either counts the full list's pairs.
    assert_eq!(once["neighbour_list"], "each_pair_once");
    assert_eq!(gather["neighbour_list"], "full");
    assert_eq!(
        once["neighbours_per_particle"],
        gather["neighbours_per_particle"]
    );
    let bytes = |s: &serde_json::Value| s["neighbour_list_bytes"].as_f64().unwrap();
    assert!(
        bytes(&once) < 0.6 * bytes(&gather),
        "{} {}",
        bytes(&once),
        bytes(&gather)
    );
    let rerun = |s: &serde_json::Value| s["provenance"]["rerun"].as_str().unwrap().to_string();
    assert!(
        rerun(&gather).ends_with(" --pairs gather"),
        "{}",
        rerun(&gather)
    );
    assert!(!rerun(&once).contains("--pairs"), "{}", rerun(&once));
    assert_eq!(once["steps"], gather["steps"]);
    let deviation = |s: &serde_json::Value| s["max_density_deviation"].as_f64().unwrap();
    assert!((deviation(&once) - deviation(&gather)).abs() < 1e-12);
    let check = std::process::Command::new(bin)
        .args(["--pairs", "gather", "check"])
        .arg(&scene)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&check.stdout);
    assert!(text.contains("pairs: gather"), "{text}");
}

/// Each particle's list is in increasing index order, so the part after
/// the particle itself (`Neighbours::after`) is exactly its neighbours
/// b > a: every pair of the list once (in a dam break, with walls).
#[test]
fn the_neighbours_after_a_particle_are_those_of_higher_index() {
    let mut sim = common::advanced("dam_break.rhai", &[("dx", "0.005")], 50);
    // The gather's full list, rebuilt on the positions the run's list of
    // each pair once was built on.
    sim.set_each_pair_once(false);
    let nb = &sim.neighbours;
    assert!(!nb.after_only());
    let mut once = 0;
    for a in 0..nb.len() {
        let list = nb.of(a).to_vec();
        assert!(list.windows(2).all(|w| w[0] < w[1]), "list of {a}");
        let higher: Vec<u32> = list.iter().copied().filter(|&b| b as usize > a).collect();
        assert_eq!(nb.after(a).to_vec(), higher, "after {a}");
        once += higher.len();
    }
    // Self pairs aside, the list holds each pair twice.
    assert_eq!(2 * once + nb.len(), nb.pairs());
}
