//! Prescribed motion: paths given as functions of time for a body and
//! the tank, against their closed forms; `translation: "prescribed"` as
//! the constant-velocity path; what a call costs; the refusals.

mod common;

use common::{column, refusal, scene_from};
use splashdown::output::series;
use std::path::Path;

/// Two bodies flying through empty space, no fluid.
fn fly(body: &str, dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let scene = scene_from(
        &format!(
            r#"spacing(0.01); sound_speed(20.0); gravity(0.0, -9.81);
               let a = 0.02; let w = 8.0;
               body(#{{ shape: "rectangle", width: 0.1, height: 0.05, x: 0.0, y: 0.0, density: 500.0, {body} }});
               domain(-10.0, -10.0, 10.0, 10.0);
               run_until(0.5); output_every(0.01);"#
        ),
        dir,
    );
    let out = common::run_in(&scene, dir);
    assert!(out.healthy, "{:?}", out.summary.reason);
    series::read(&dir.join("series.csv")).unwrap()
}

/// A constant-velocity path, as numbers or as functions, is today's
/// `translation: "prescribed"`: the same series, bit for bit.
#[test]
fn a_constant_velocity_path_is_the_prescribed_translation() {
    let dirs: Vec<_> = (0..3).map(|_| tempfile::tempdir().unwrap()).collect();
    let old = fly(
        r#"vx: 0.3, vy: -1.0, translation: "prescribed""#,
        dirs[0].path(),
    );
    let numbers = fly("motion: #{ vx: 0.3, vy: -1.0 }", dirs[1].path());
    let closures = fly("motion: #{ vx: |t| 0.3, vy: |t| -1.0 }", dirs[2].path());
    assert_eq!(old.1, numbers.1);
    assert_eq!(old.1, closures.1);
    let y = column(&old, "body_y");
    assert!((y[50] - -0.5).abs() < 1e-12);
}

/// A displacement path is followed exactly at every output, its velocity
/// to the central difference's accuracy (1e-9 m/s here), whatever gravity
/// does; a velocity path's position is its integral by the leapfrog's
/// mid-step rule (error dt^2 x'''/24 per unit time, under 1e-6 m here).
#[test]
fn a_body_follows_its_path() {
    let dir = tempfile::tempdir().unwrap();
    let data = fly(
        "motion: #{ x: |t| a * sin(w * t), vy: |t| a * w * cos(w * t), angle: |t| 0.5 * t * t }",
        dir.path(),
    );
    let (t, x, vx) = (
        column(&data, "t"),
        column(&data, "body_x"),
        column(&data, "body_vx"),
    );
    let (y, w) = (column(&data, "body_y"), column(&data, "body_omega"));
    for i in 0..t.len() {
        let (a, om) = (0.02, 8.0);
        assert!(
            (x[i] - a * (om * t[i]).sin()).abs() < 1e-15,
            "x at {}",
            t[i]
        );
        assert!(
            (vx[i] - a * om * (om * t[i]).cos()).abs() < 1e-9,
            "vx at {}",
            t[i]
        );
        assert!((y[i] - a * (om * t[i]).sin()).abs() < 1e-6, "y at {}", t[i]);
        assert!((w[i] - t[i]).abs() < 1e-9, "omega at {}", t[i]);
    }
}

/// In a tank accelerating at (a, 0), the run is in the tank's frame: a
/// body with no fluid falls with (-a, -g), exactly (the leapfrog is exact
/// for a constant acceleration, the central difference of a parabola to
/// round-off).
#[test]
fn a_moving_tank_is_computed_in_its_frame() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_from(
        r#"spacing(0.05); sound_speed(20.0); gravity(0.0, -9.81);
           tank(4.0, 4.0);
           tank_motion(#{ x: |t| 0.5 * 2.0 * t * t });
           body(#{ shape: "circle", radius: 0.2, x: 3.0, y: 3.5, density: 500.0 });
           run_until(0.5); output_every(0.05);"#,
        dir.path(),
    );
    let out = common::run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let data = series::read(&dir.path().join("series.csv")).unwrap();
    let (t, x, y) = (
        column(&data, "t"),
        column(&data, "body_x"),
        column(&data, "body_y"),
    );
    for i in 0..t.len() {
        assert!((x[i] - (3.0 - t[i] * t[i])).abs() < 1e-7, "x at {}", t[i]);
        assert!((y[i] - (3.5 - 0.5 * 9.81 * t[i] * t[i])).abs() < 1e-7);
    }
}

/// A call of a path function costs microseconds, against milliseconds for
/// a step of even a small scene: measured and printed, bounded at 50 us.
#[test]
fn a_path_function_costs_microseconds() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_from(
        r#"spacing(0.01); sound_speed(20.0);
           let a = 0.01; let w = 6.0; let t_shake = 3.0;
           body(#{ shape: "circle", radius: 0.05, x: 0.0, y: 0.0, density: 500.0,
                   motion: #{ x: |t| if t < t_shake { 0.5 * a * (1.0 - cos(w * t)) } else { 0.0 } } });
           run_until(0.1);"#,
        dir.path(),
    );
    let path = scene.bodies[0].path.as_ref().unwrap();
    let f = match path.x.as_ref().unwrap() {
        splashdown::motion::Given::Displacement(f) => f,
        _ => unreachable!(),
    };
    let n = 20_000;
    let start = std::time::Instant::now();
    let mut sum = 0.0;
    for i in 0..n {
        sum += f.at(i as f64 * 1e-4).unwrap();
    }
    let each = start.elapsed().as_secs_f64() / n as f64;
    eprintln!("one call of a path function: {:.2} us", each * 1e6);
    assert!(sum > 0.0 && each < 50e-6, "{each} s per call");
}

/// A path that does not start at the initial pose, or returns no number,
/// or gives a degree of freedom twice, and a turning tank, are refused at
/// their line.
#[test]
fn bad_paths_are_refused_at_their_line() {
    let base = "spacing(0.01);\nsound_speed(20.0);\ntank(1.0, 1.0);\n";
    let body = |m: &str| {
        format!(
            "body(#{{ shape: \"circle\", radius: 0.05, x: 0.5, y: 0.5, density: 500.0, {m} }});"
        )
    };
    let cases = [
        (
            body("motion: #{ x: |t| 0.1 + t }"),
            "must be 0 at the start",
        ),
        (body("motion: #{ x: |t| \"far\" }"), "not a number"),
        (body("motion: #{ x: |t| t, vx: 1.0 }"), "not both"),
        (
            body("motion: #{ x: |t| t }, translation: \"free\""),
            "`translation` is given by the body's `motion`",
        ),
        (body("motion: #{ spin: |t| t }"), "unknown key `spin`"),
        (body("motion: #{ x: \"left\" }"), "a function of time"),
        (
            "tank_motion(#{ angle: |t| 0.1 * t });".to_string(),
            "a turning tank is not supported",
        ),
        (
            "tank_motion(#{ x: |t| sqrt(-1.0 - t) });".to_string(),
            "tank_motion()",
        ),
    ];
    for (line, words) in cases {
        let e = refusal(&format!("{base}{line}\nrun_until(0.1);\n"));
        assert_eq!(e.line, Some(4), "{line}: {e}");
        assert!(e.to_string().contains(words), "{line}: {e}");
    }
}

/// A shaken tank is the same on one and two threads, and a run resumed
/// from a checkpoint taken while the tank moves writes the same series as
/// the whole run (the frame's gravity is restored from the time).
#[test]
fn a_shaken_tank_is_thread_blind_and_restarts_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = common::scenario("sloshing.rhai");
    let run = |out: &Path, extra: &[&str]| {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_splashdown"));
        cmd.arg("run")
            .arg(&scene)
            .args(["--quiet", "--out"])
            .arg(out);
        cmd.args([
            "--set",
            "dx=0.1",
            "--set",
            "t_end=1.5",
            "--set",
            "vtk_every=10.0",
        ]);
        let status = cmd.args(extra).status().unwrap();
        assert!(status.success(), "{extra:?}");
    };
    let (one, two) = (tmp.path().join("one"), tmp.path().join("two"));
    run(&one, &["--threads", "1"]);
    run(&two, &["--threads", "2", "--checkpoint-every", "0.5"]);
    let series = |d: &Path| std::fs::read(d.join("series.csv")).unwrap();
    assert_eq!(series(&one), series(&two), "1 and 2 threads differ");
    // Keep only the checkpoint at 0.5 s (mid-shake) and resume from it.
    let mut cps: Vec<_> = std::fs::read_dir(two.join("checkpoints"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    cps.sort();
    assert!(cps.len() >= 2, "{cps:?}");
    for c in &cps[1..] {
        std::fs::remove_file(c).unwrap();
    }
    run(&two, &["--resume", two.to_str().unwrap()]);
    assert_eq!(series(&one), series(&two), "the resumed run differs");
}
