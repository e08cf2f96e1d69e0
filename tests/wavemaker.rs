//! The piston wavemaker at coarse resolution: the wave height at the
//! probe before the reflection returns against Biesel's transfer
//! function, and `compare_wave_height`'s refusals.

mod common;

use common::{load, refusal, run_in};

/// Biesel's H / S at kd = 1 (docs/method.md eq. 9.5).
fn biesel(kd: f64) -> f64 {
    2.0 * ((2.0 * kd).cosh() - 1.0) / ((2.0 * kd).sinh() + 2.0 * kd)
}

/// dx = 0.025 m (10 particles over the 0.25 m depth, 1.2 over the wave
/// height): the mean zero-up-crossing height at the probe, 0.5 m from the
/// paddle, in the window the scene states, is Biesel's within 10 %, over
/// three waves; the entry is in summary.json as the scene says.
#[test]
fn the_coarse_flume_makes_biesels_wave_height() {
    let dir = tempfile::tempdir().unwrap();
    let scene = load("wavemaker.rhai", &[("dx", "0.025"), ("vtk_every", "100.0")]);
    let out = run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let e = out
        .summary
        .errors
        .iter()
        .find(|e| e.quantity == "wave_height")
        .unwrap_or_else(|| panic!("no wave height: {:?}", out.summary.errors));
    assert_eq!(e.metric, "relative");
    assert_eq!(e.unit, "1");
    assert!(e.reference.contains("Biesel") && e.reference.contains("eta_probe"));
    let theory = e.theory.unwrap();
    assert!((theory - biesel(1.0) * 0.03).abs() < 1e-12, "{e:?}");
    assert!((e.value - (e.measured.unwrap() / theory - 1.0)).abs() < 1e-12);
    assert!(e.points >= 3, "{e:?}");
    assert!(e.value.abs() < 0.10, "{e:?}");

    // The same entry in the file written.
    let text = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let written = json["errors"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["quantity"] == "wave_height")
        .expect("wave_height in summary.json");
    assert_eq!(written["metric"], "relative");
    assert!((written["value"].as_f64().unwrap() - e.value).abs() < 1e-12);
    assert!(dir.path().join("compare_eta_probe.png").exists());
}

const BASE: &str = "spacing(0.02);\nsound_speed(20.0);\ntank(1.0, 0.3);\nfluid_block(0.0, 0.0, 1.0, 0.2);\nrun_until(1.0);\nsurface_elevation(\"eta\", 0.5);\n";

/// A window that is empty, a column the run does not write, a missing key
/// and a non-positive height are refused at the call's line.
#[test]
fn bad_wave_height_checks_are_refused_at_their_line() {
    for (call, says) in [
        (
            "compare_wave_height(#{ column: \"eta\", from: 0.5, to: 0.5, theory_m: 0.01 });",
            "the window from 0.5 s to 0.5 s is empty",
        ),
        (
            "compare_wave_height(#{ column: \"eta\", from: 0.8, to: 0.2, theory_m: 0.01 });",
            "is empty",
        ),
        (
            "compare_wave_height(#{ column: \"eta_x\", from: 0.2, to: 0.8, theory_m: 0.01 });",
            "no series column \"eta_x\"",
        ),
        (
            "compare_wave_height(#{ column: \"eta\", from: 0.2, theory_m: 0.01 });",
            "the key `to` is missing",
        ),
        (
            "compare_wave_height(#{ column: \"eta\", from: 0.2, to: 0.8, theory_m: 0.0 });",
            "theory_m",
        ),
        (
            "compare_wave_height(#{ column: \"eta\", from: 0.2, to: 0.8, theory_m: 0.01, heigth: 1.0 });",
            "heigth",
        ),
    ] {
        let e = refusal(&format!("{BASE}\n{call}\n"));
        assert_eq!(e.line, Some(8), "{call}: {e}");
        assert!(e.message.contains(says), "{call}: {}", e.message);
        assert!(e.message.contains("compare_wave_height()"), "{call}: {}", e.message);
    }
}
