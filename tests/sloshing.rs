//! Sloshing at coarse resolution: the surface elevation probe on still
//! water, and the free oscillation after shaking against the first linear
//! mode.

mod common;

use common::{column, load, run_in};

/// dx = 0.05 m (20 particles along the 1 m tank): shaken for two periods,
/// then free for three; the surface at each wall oscillates at the first
/// linear natural frequency within 2 %. Before the shaking starts to
/// tell (the first 0.1 s) the surface reads the still level within dx/5.
#[test]
fn the_coarse_tank_sloshes_at_its_first_natural_frequency() {
    let dir = tempfile::tempdir().unwrap();
    let f1 = (9.81 * std::f64::consts::PI * (std::f64::consts::PI * 0.5).tanh()).sqrt()
        / (2.0 * std::f64::consts::PI);
    let t_end = (2.0 + 0.5 + 3.2) / f1;
    let scene = load(
        "sloshing.rhai",
        &[
            ("dx", "0.05"),
            ("t_end", &t_end.to_string()),
            ("vtk_every", "100.0"),
        ],
    );
    let out = run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let data = (out.columns, out.rows);
    let t = column(&data, "t");
    for wall in ["eta_left", "eta_right"] {
        let e = out
            .summary
            .errors
            .iter()
            .find(|e| e.quantity == "first_mode_frequency" && e.reference.contains(wall))
            .unwrap_or_else(|| panic!("no frequency for {wall}: {:?}", out.summary.errors));
        assert_eq!(e.metric, "relative");
        assert!(e.points >= 2, "{e:?}");
        assert!((e.theory.unwrap() - f1).abs() < 1e-12);
        assert!(e.value.abs() < 0.02, "{wall}: {e:?}");
        let eta = column(&data, wall);
        for (ti, v) in t.iter().zip(&eta) {
            if *ti < 0.1 {
                assert!(v.abs() < 0.2 * 0.05, "{wall} at {ti}: {v}");
            }
        }
    }
}
