//! The two instruction paths of the passes (`splashdown::lanes`): the AVX2
//! copy and the portable one give the same bits, and each is
//! deterministic across thread counts. CI's machine has AVX2, so these
//! tests force the portable path beside it; on a CPU without AVX2 the
//! comparisons are skipped (and said so) and the portable path is tested
//! alone. (The AVX2 path exists on x86-64 only, and so do these tests.)
#![cfg(target_arch = "x86_64")]

mod common;

use splashdown::kernel::{Gaussian, Kernel, WendlandC2};
use splashdown::lanes::{Avx2, Isa, Path, Portable, LANES};
use splashdown::simulation::Simulation;

fn have_avx2() -> bool {
    let yes = Isa::detect() == Isa::Avx2;
    if !yes {
        eprintln!("this CPU has no AVX2: the vector path is not compared");
    }
    yes
}

/// Asserts that two kernel factors of the lanes at `r2` have the same
/// bits, lane by lane.
fn same_bits(a: &[f64; LANES], b: &[f64; LANES], r2: &[f64; LANES], what: &str) {
    for j in 0..LANES {
        assert_eq!(a[j].to_bits(), b[j].to_bits(), "{what} at r2 = {}", r2[j]);
    }
}

/// `w_grad_lanes` (the filter pass's kernel where particle shifting reads
/// the gradient) of kernel `k` on path `P`: the very bits of `w_lanes` and
/// `grad_factor_lanes`, over the support and beyond.
fn combined_gives_the_separate_bits<K: Kernel, P: Path>(k: &K, name: &str) {
    let n = 4_000;
    for i in (0..n).step_by(LANES) {
        let r2: [f64; LANES] = std::array::from_fn(|j| {
            let r = 1.1 * k.support() * (i + j) as f64 / n as f64;
            r * r
        });
        let (w, g) = k.w_grad_lanes::<P, LANES>(&r2);
        let (w1, g1) = (
            k.w_lanes::<P, LANES>(&r2),
            k.grad_factor_lanes::<P, LANES>(&r2),
        );
        same_bits(&w, &w1, &r2, &format!("{name} w"));
        same_bits(&g, &g1, &r2, &format!("{name} grad"));
    }
}

#[test]
fn the_kernel_value_and_gradient_together_give_their_separate_bits() {
    let h = 0.006;
    let (g, w) = (Gaussian::new(h), WendlandC2::new(h));
    combined_gives_the_separate_bits::<_, Portable>(&g, "gaussian, portable");
    combined_gives_the_separate_bits::<_, Portable>(&w, "wendland, portable");
    if have_avx2() {
        combined_gives_the_separate_bits::<_, Avx2>(&g, "gaussian, avx2");
        combined_gives_the_separate_bits::<_, Avx2>(&w, "wendland, avx2");
    }
}

/// The lane-wise Gaussian on each path against the scalar kernel, over
/// the whole support and beyond the cut: the same bits (the vector
/// exponential does the scalar one's operations in its order), and
/// exactly zero beyond 3h.
#[test]
fn the_vector_gaussian_gives_the_scalar_bits() {
    let h = 0.006;
    let k = Gaussian::new(h);
    let n = 40_000;
    for i in (0..n).step_by(LANES) {
        let r2: [f64; LANES] = std::array::from_fn(|j| {
            let r = 3.2 * h * (i + j) as f64 / n as f64;
            r * r
        });
        let scalar: [f64; LANES] = std::array::from_fn(|j| k.grad_factor_sq(r2[j]));
        let w_scalar: [f64; LANES] = std::array::from_fn(|j| k.w_sq(r2[j]));
        let mut paths = vec![(
            "portable",
            k.grad_factor_lanes::<Portable, LANES>(&r2),
            k.w_lanes::<Portable, LANES>(&r2),
        )];
        if have_avx2() {
            paths.push((
                "avx2",
                k.grad_factor_lanes::<Avx2, LANES>(&r2),
                k.w_lanes::<Avx2, LANES>(&r2),
            ));
        }
        for (name, g, w) in paths {
            same_bits(&g, &scalar, &r2, &format!("{name} grad"));
            same_bits(&w, &w_scalar, &r2, &format!("{name} w"));
            for j in 0..LANES {
                if r2[j] >= 9.0 * h * h {
                    assert_eq!(g[j], 0.0);
                }
            }
        }
    }
    // The exponential itself, over the range the kernel uses and beyond
    // (clamped at -700 and 700), against the standard library's: within
    // 2 units in the last place.
    for i in 0..20_000 {
        // Two groups of `LANES` values (two AVX2 registers at once, which
        // `Avx2::exp` interleaves; the passes take one group).
        const N: usize = 2 * LANES;
        let x: [f64; N] = std::array::from_fn(|j| -40.0 + (i * N + j) as f64 * 5e-4);
        let mut paths = vec![Portable::exp(x)];
        if have_avx2() {
            paths.push(Avx2::exp(x));
        }
        for e in paths {
            for j in 0..N {
                assert_eq!(e[j].to_bits(), splashdown::kernel::exp(x[j]).to_bits());
                let ulps = ((e[j] - x[j].exp()) / x[j].exp()).abs() / f64::EPSILON;
                assert!(ulps <= 2.0, "exp({}): {ulps} ulp", x[j]);
            }
        }
    }
}

/// A simulation of `name` with `set`, on `isa`.
fn simulation(name: &str, set: &[(&str, &str)], isa: Isa) -> Simulation {
    let scene = common::load(name, set);
    let mut sim = Simulation::new(&scene).unwrap();
    sim.pipeline.isa = isa;
    sim
}

/// Positions and densities by particle identity.
fn state(sim: &Simulation) -> Vec<(u32, splashdown::dim::Vector, f64)> {
    let ps = &sim.particles;
    let mut v: Vec<_> = (0..ps.len())
        .map(|i| (ps.id[i], ps.pos[i], ps.rho[i]))
        .collect();
    v.sort_by_key(|e| e.0);
    v
}

/// A dam break (walls, Adami's boundary pass) and a LANS water entry with
/// delta-SPH (a body, the filter pass, every pass of a step), 200 steps on
/// each path: the same bits.
#[test]
fn the_vector_and_portable_paths_give_the_same_bits() {
    if !have_avx2() {
        return;
    }
    let cases: [(&str, &[(&str, &str)]); 2] = [
        ("dam_break.rhai", &[("dx", "0.0028575")]),
        (
            "water_entry_half_buoyant.rhai",
            &[
                ("dx", "0.02"),
                ("model", "lans"),
                ("lans_form", "difference"),
                ("density_diffusion", "fourtakas"),
            ],
        ),
    ];
    for (name, set) in cases {
        let mut vector = simulation(name, set, Isa::Avx2);
        let mut portable = simulation(name, set, Isa::Portable);
        for _ in 0..200 {
            vector.step(f64::INFINITY).unwrap();
            portable.step(f64::INFINITY).unwrap();
        }
        for (x, y) in state(&vector).iter().zip(&state(&portable)) {
            assert_eq!(x.1, y.1, "{name}: particle {}", x.0);
            assert_eq!(x.2.to_bits(), y.2.to_bits(), "{name}: density of {}", x.0);
        }
        assert_eq!(vector.t.to_bits(), portable.t.to_bits());
    }
}

/// The portable path gives the same bits on one thread and on two.
#[test]
fn the_portable_path_is_identical_on_one_and_two_threads() {
    let set: &[(&str, &str)] = &[("dx", "0.02"), ("density_diffusion", "fourtakas")];
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = simulation("water_entry_half_buoyant.rhai", set, Isa::Portable);
            for _ in 0..150 {
                sim.step(f64::INFINITY).unwrap();
            }
            state(&sim)
        })
    };
    let (one, two) = (run(1), run(2));
    for (x, y) in one.iter().zip(&two) {
        assert_eq!(x.1, y.1, "particle {}", x.0);
        assert_eq!(x.2.to_bits(), y.2.to_bits(), "density of {}", x.0);
    }
}

/// `--isa` takes auto, avx2 or portable; anything else is refused with
/// exit status 2 and the names it takes; the path that ran is in
/// summary.json.
#[test]
fn the_command_line_chooses_and_reports_the_path() {
    let bin = env!("CARGO_BIN_EXE_splashdown");
    let scene = common::scenario("hydrostatic.rhai");
    let out = std::process::Command::new(bin)
        .args(["--isa", "sse9", "check"])
        .arg(&scene)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("auto, avx2, portable"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let status = std::process::Command::new(bin)
        .args([
            "run",
            "--quiet",
            "--isa",
            "portable",
            "--set",
            "t_end=0.01",
            "--out",
        ])
        .arg(dir.path())
        .arg(&scene)
        .status()
        .unwrap();
    assert!(status.success());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["provenance"]["passes_path"], "portable");
    let check = std::process::Command::new(bin)
        .args(["check"])
        .arg(&scene)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&check.stdout);
    let want = if Isa::detect() == Isa::Avx2 {
        "avx2 path"
    } else {
        "portable path"
    };
    assert!(text.contains(want), "{text}");
}
