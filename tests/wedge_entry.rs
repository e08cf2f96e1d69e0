//! The free-fall wedge of Yettou et al. (2006) at coarse resolution: a
//! polygon body entering water, against the experiment's velocity.

mod common;

use common::{column, load, run_in};

/// At dx = 0.04 m (30 particles across the 1.2 m breadth) the wedge's
/// downward velocity over the first 40 ms stays within 0.6 m/s rms of the
/// experiment (measured 0.49 m/s here; 0.23 m/s at dx = 0.01), and it
/// slows down throughout: every 5 ms slower than the 5 ms before.
#[test]
fn the_coarse_wedge_decelerates_like_the_experiment() {
    let dir = tempfile::tempdir().unwrap();
    let scene = load("wedge_entry.rhai", &[("dx", "0.04"), ("vtk_every", "1.0")]);
    let out = run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let rms = out
        .summary
        .errors
        .iter()
        .find(|e| e.quantity == "body_vy" && e.metric == "rms")
        .expect("the comparison with Yettou et al.");
    assert!(rms.points >= 35, "{rms:?}");
    assert!(rms.value < 0.6, "rms {} m/s", rms.value);
    let data = (out.columns, out.rows);
    let (t, vy) = (column(&data, "t"), column(&data, "body_vy"));
    let speed_at = |s: f64| {
        let i = t.iter().position(|&x| x >= s - 1e-9).unwrap();
        -vy[i]
    };
    for k in 1..8 {
        let (a, b) = (speed_at(0.005 * k as f64), speed_at(0.005 * (k + 1) as f64));
        assert!(b < a, "speed at {} ms: {b} after {a}", 5 * (k + 1));
    }
}
