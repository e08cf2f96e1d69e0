//! The same scene gives the same numbers whatever the thread count.

use std::process::Command;

fn run(threads: &str, out: &std::path::Path) -> Vec<u8> {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/dam_break.rhai");
    let status = Command::new(env!("CARGO_BIN_EXE_splashdown"))
        .args(["run", scene, "--quiet", "--threads", threads, "--out"])
        .arg(out)
        .args(["--set", "dx=0.0028575", "--set", "t_end=0.08"])
        .status()
        .unwrap();
    assert!(status.success());
    std::fs::read(out.join("series.csv")).unwrap()
}

#[test]
fn one_and_two_threads_give_identical_series() {
    let dir = tempfile::tempdir().unwrap();
    let one = run("1", &dir.path().join("one"));
    let two = run("2", &dir.path().join("two"));
    assert!(one.len() > 1000);
    assert!(one == two, "series.csv differs between 1 and 2 threads");
}
