//! The same scene gives the same numbers whatever the thread count.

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
/// particles moving with ubar, delta-SPH, artificial viscosity and XSPH.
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
        ],
    );
}
