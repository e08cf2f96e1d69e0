//! The command line against bad input: every mistake in a scene script or on
//! the command line must stop `splashdown` with exit status 2 and a message
//! `FILE:LINE[:COL]: error: ...` that points at the statement to change.
//!
//! Each test writes one scene into a fresh temporary folder, built from the
//! valid `BASE` scene with one line changed, and runs the real binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use tempfile::TempDir;

/// A small valid scene: still water in a tank. Tests replace one line
/// (numbered from 1, as in error messages).
const BASE: [&str; 9] = [
    "// Still water in a small tank; each test changes one line.",
    "spacing(param(\"dx\", 0.02));",
    "density(param(\"rho0\", 1000.0));",
    "gravity(0.0, -9.81);",
    "sound_speed(20.0);",
    "tank(0.4, 0.3);",
    "fluid_block(0.0, 0.0, 0.2, 0.2);",
    "run_until(param(\"t_end\", 0.01));",
    "probe(\"front\");",
];

/// The base scene with line `line` replaced by `text`
/// (`line` one past the end appends it).
fn scene_with(line: usize, text: &str) -> String {
    let mut lines: Vec<&str> = BASE.to_vec();
    assert!(
        (1..=BASE.len() + 1).contains(&line),
        "no line {line} to change"
    );
    if line == BASE.len() + 1 {
        lines.push(text);
    } else {
        lines[line - 1] = text;
    }
    lines.join("\n") + "\n"
}

fn base_scene() -> String {
    BASE.join("\n") + "\n"
}

/// A temporary folder holding one scene script, `bad.rhai`.
struct Scene {
    dir: TempDir,
    path: PathBuf,
}

fn write_scene(source: &str) -> Scene {
    let dir = tempfile::tempdir().expect("temporary folder");
    let path = dir.path().join("bad.rhai");
    std::fs::write(&path, source).expect("write the scene");
    Scene { dir, path }
}

fn splashdown(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_splashdown"))
        .args(args)
        .output()
        .expect("start splashdown")
}

fn check(path: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["check", path.to_str().unwrap()];
    args.extend_from_slice(extra);
    splashdown(&args)
}

/// `run` with `--out` inside the scene's temporary folder.
fn run(scene: &Scene, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "run",
        scene.path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ];
    args.extend_from_slice(extra);
    splashdown(&args)
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Exit status 2 and a message naming `path` and containing every word of
/// `words`; returns the message.
fn assert_input_error(out: &Output, path: &Path, words: &[&str]) -> String {
    let err = stderr(out);
    assert_eq!(
        out.status.code(),
        Some(2),
        "expected exit status 2 for bad input, got {:?}\nstderr:\n{err}",
        out.status
    );
    assert!(
        err.contains(&format!("{}", path.display())),
        "stderr does not name the script {}:\n{err}",
        path.display()
    );
    assert!(err.contains("error:"), "no `error:` in stderr:\n{err}");
    for w in words {
        assert!(err.contains(w), "stderr does not mention {w:?}:\n{err}");
    }
    err
}

/// As `assert_input_error`, and the message is placed at `line` of `path`
/// (`FILE:LINE:` or `FILE:LINE:COL:`).
fn assert_error_at(out: &Output, path: &Path, line: usize, words: &[&str]) -> String {
    let err = assert_input_error(out, path, words);
    let place = format!("{}:{line}:", path.display());
    assert!(
        err.starts_with(&place),
        "the message does not start at {place}\nstderr:\n{err}"
    );
    err
}

// ---------------------------------------------------------------------------
// Positive controls

#[test]
fn valid_scene_passes_check_and_prints_particle_counts() {
    let s = write_scene(&base_scene());
    let out = check(&s.path, &[]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "check failed: {:?}\nstderr:\n{}",
        out.status,
        stderr(&out)
    );
    let line = stdout
        .lines()
        .find(|l| l.starts_with("particles"))
        .unwrap_or_else(|| panic!("no particle counts in:\n{stdout}"));
    // 0.2 m x 0.2 m of fluid at dx = 0.02 m: 10 x 10 particles.
    assert!(line.contains("fluid 100,"), "unexpected counts: {line}");
    let wall: usize = line
        .split("wall ")
        .nth(1)
        .and_then(|rest| rest.split(',').next())
        .and_then(|n| n.trim().parse().ok())
        .unwrap_or_else(|| panic!("no wall count in: {line}"));
    assert!(wall > 0, "the tank has no wall particles: {line}");
}

#[test]
fn valid_scene_runs_and_writes_outputs() {
    let s = write_scene(&base_scene());
    let out_dir = s.dir.path().join("out");
    let out = run(&s, &out_dir, &[]);
    assert!(
        out.status.success(),
        "run failed: {:?}\nstderr:\n{}",
        out.status,
        stderr(&out)
    );
    assert!(
        out_dir.join("summary.json").is_file(),
        "no summary.json written"
    );
}

// ---------------------------------------------------------------------------
// Mistakes in the script

#[test]
fn syntax_error_names_its_line() {
    let s = write_scene(&scene_with(4, "gravity(0.0, -9.81;"));
    assert_error_at(&check(&s.path, &[]), &s.path, 4, &["syntax error"]);
}

#[test]
fn unknown_function_suggests_the_nearest_name() {
    let s = write_scene(&scene_with(6, "tnak(0.4, 0.3);"));
    let err = assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        6,
        &["unknown function", "tnak"],
    );
    assert!(err.contains("hint:"), "no hint:\n{err}");
    assert!(err.contains("`tank`"), "does not suggest tank:\n{err}");
}

#[test]
fn wrong_argument_type_names_the_argument() {
    let s = write_scene(&scene_with(2, "spacing(\"fine\");"));
    assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        2,
        &["spacing", "must be a number", "string"],
    );
}

#[test]
fn zero_spacing_is_refused() {
    let s = write_scene(&scene_with(2, "spacing(0.0);"));
    assert_error_at(&check(&s.path, &[]), &s.path, 2, &["spacing", "positive"]);
}

#[test]
fn negative_spacing_from_set_names_the_spacing_line() {
    // Line 2 is `spacing(param("dx", 0.02));`: the value comes from the
    // command line, the error from the statement that uses it.
    let s = write_scene(&base_scene());
    let out = check(&s.path, &["--set", "dx=-0.01"]);
    assert_error_at(&out, &s.path, 2, &["spacing", "positive", "-0.01"]);
}

#[test]
fn negative_spacing_from_set_via_a_variable_names_the_spacing_line() {
    // Declared on one line, used on the next: the error is at the use.
    let source = scene_with(2, "let dx = param(\"dx\", 0.01);").replacen(
        "density(",
        "spacing(dx);\ndensity(",
        1,
    );
    let s = write_scene(&source);
    let out = check(&s.path, &["--set", "dx=-0.01"]);
    assert_error_at(&out, &s.path, 3, &["spacing", "positive"]);
}

#[test]
fn fluid_block_outside_the_tank_names_the_block_line() {
    let s = write_scene(&scene_with(7, "fluid_block(0.0, 0.0, 0.5, 0.2);"));
    assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        7,
        &["fluid_block", "not inside the tank"],
    );
}

#[test]
fn missing_reference_file_names_the_compare_line_and_the_file() {
    let compare = "compare(#{ quantity: \"front\", file: \"no_such_reference.csv\", \
                   t_column: \"t\", value_column: \"front\" });";
    let s = write_scene(&scene_with(BASE.len() + 1, compare));
    let err = assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        BASE.len() + 1,
        &["no_such_reference.csv", "cannot be read"],
    );
    // The file is looked for next to the script.
    let expected = s.dir.path().join("no_such_reference.csv");
    assert!(
        err.contains(&format!("{}", expected.display())),
        "the reference is not resolved against the script's folder:\n{err}"
    );
}

// ---------------------------------------------------------------------------
// Mistakes on the command line

#[test]
fn unknown_set_name_suggests_a_declared_one() {
    let s = write_scene(&base_scene());
    let out = check(&s.path, &["--set", "t_edn=0.02"]);
    let err = assert_input_error(&out, &s.path, &["t_edn", "no parameter"]);
    assert!(
        err.contains("did you mean `t_end`?"),
        "no suggestion:\n{err}"
    );
}

#[test]
fn set_value_of_the_wrong_type_is_refused() {
    let s = write_scene(&base_scene());
    let out = check(&s.path, &["--set", "dx=abc"]);
    // Placed at the param("dx", ...) declaration, line 2.
    assert_error_at(&out, &s.path, 2, &["dx=abc", "not a number"]);
}

#[test]
fn missing_scene_file_is_refused() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let path = dir.path().join("nowhere.rhai");
    assert_input_error(&check(&path, &[]), &path, &["cannot read"]);
}

// ---------------------------------------------------------------------------
// `run` refuses bad input before it runs (no output folder is made)

#[test]
fn run_refuses_a_fluid_block_outside_the_tank() {
    let s = write_scene(&scene_with(7, "fluid_block(-0.1, 0.0, 0.2, 0.2);"));
    let out_dir = s.dir.path().join("out");
    let out = run(&s, &out_dir, &[]);
    assert_error_at(&out, &s.path, 7, &["not inside the tank"]);
    assert!(
        !out_dir.exists(),
        "run made {} before refusing",
        out_dir.display()
    );
}

#[test]
fn run_refuses_a_negative_spacing_from_set() {
    let s = write_scene(&base_scene());
    let out_dir = s.dir.path().join("out");
    let out = run(&s, &out_dir, &["--set", "dx=-0.01"]);
    assert_error_at(&out, &s.path, 2, &["spacing", "positive"]);
    assert!(
        !out_dir.exists(),
        "run made {} before refusing",
        out_dir.display()
    );
}

#[test]
fn run_refuses_an_unknown_function() {
    let s = write_scene(&scene_with(9, "probee(\"front\");"));
    let out_dir = s.dir.path().join("out");
    let out = run(&s, &out_dir, &[]);
    let err = assert_error_at(&out, &s.path, 9, &["unknown function", "probee"]);
    assert!(err.contains("`probe`"), "does not suggest probe:\n{err}");
    assert!(
        !out_dir.exists(),
        "run made {} before refusing",
        out_dir.display()
    );
}

#[test]
fn run_refuses_a_missing_scene_file() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let path = dir.path().join("nowhere.rhai");
    let out_dir = dir.path().join("out");
    let out = splashdown(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_input_error(&out, &path, &["cannot read"]);
    assert!(
        !out_dir.exists(),
        "run made {} before refusing",
        out_dir.display()
    );
}

#[test]
fn body_outside_the_tank_names_the_body_line() {
    let scene = write_scene(&scene_with(
        10,
        "body(#{ shape: \"circle\", radius: 0.05, x: 0.38, y: 0.1, density: 500.0 });",
    ));
    assert_error_at(
        &check(&scene.path, &[]),
        &scene.path,
        10,
        &["not inside the tank"],
    );
}

#[test]
fn body_without_density_or_mass_is_refused() {
    let scene = write_scene(&scene_with(
        10,
        "body(#{ shape: \"circle\", radius: 0.05, x: 0.2, y: 0.25 });",
    ));
    assert_error_at(
        &check(&scene.path, &[]),
        &scene.path,
        10,
        &["density", "mass"],
    );
}

#[test]
fn misspelt_body_key_suggests_the_known_one() {
    let scene = write_scene(&scene_with(
        10,
        "body(#{ shape: \"circle\", raduis: 0.05, x: 0.2, y: 0.25, density: 500.0 });",
    ));
    assert_error_at(
        &check(&scene.path, &[]),
        &scene.path,
        10,
        &["raduis", "`radius`"],
    );
}

#[test]
fn water_entry_refuses_a_model_it_does_not_have() {
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/water_entry_half_buoyant.rhai"
    );
    let out = check(Path::new(scene), &["--set", "model=lanss"]);
    let err = assert_input_error(&out, Path::new(scene), &["lanss", "\"lans\"", "\"ns\""]);
    // The message points at the line that sets the model.
    let text = std::fs::read_to_string(scene).unwrap();
    let line = text
        .lines()
        .position(|l| l.trim() == "model(model_name);")
        .expect("the scene sets its model with model(model_name)")
        + 1;
    assert!(
        err.contains(&format!("water_entry_half_buoyant.rhai:{line}:")),
        "{err}"
    );
    assert!(err.contains("did you mean \"lans\""), "{err}");
}

#[test]
fn misspelt_lans_option_suggests_the_known_one() {
    let s = write_scene(&scene_with(
        BASE.len() + 1,
        r#"model("lans", #{ from: "difference" });"#,
    ));
    assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        BASE.len() + 1,
        &["from", "`form`"],
    );
}

#[test]
fn lans_form_outside_its_choices_is_refused() {
    let s = write_scene(&scene_with(
        BASE.len() + 1,
        r#"model("lans", #{ form: "diff" });"#,
    ));
    assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        BASE.len() + 1,
        &["diff", "\"paper\", \"difference\""],
    );
}

#[test]
fn unknown_density_diffusion_scheme_lists_the_known_ones() {
    let s = write_scene(&scene_with(
        BASE.len() + 1,
        r#"density_diffusion("moltini");"#,
    ));
    assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        BASE.len() + 1,
        &["moltini", "molteni", "fourtakas"],
    );
}

#[test]
fn xsph_above_one_is_refused() {
    let s = write_scene(&scene_with(BASE.len() + 1, "xsph(2.0);"));
    assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        BASE.len() + 1,
        &["xsph", "at most 1"],
    );
}

#[test]
fn negative_artificial_viscosity_is_refused() {
    let s = write_scene(&scene_with(BASE.len() + 1, "artificial_viscosity(-0.1);"));
    assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        BASE.len() + 1,
        &["artificial_viscosity", "positive"],
    );
}

#[test]
fn plot_refuses_a_folder_without_a_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = splashdown(&["plot", dir.path().to_str().unwrap()]);
    assert_input_error(&out, &dir.path().join("summary.json"), &["cannot read"]);
}

/// A run that goes unstable stops with exit status 3 and a diagnosis, and
/// keeps what it wrote: the series so far, the summary with the reason,
/// and a snapshot of the state it stopped in. Here the sound speed, 4.6 m/s,
/// holds the still column within the density limit (9.3 % at its foot) but
/// not the collapsing one: at the foot of the column the density passes
/// 10 % within a fraction of a second (t = 0.12 s at dx = 0.02 m).
#[test]
fn an_unstable_run_stops_with_a_diagnosis_and_keeps_its_outputs() {
    let s = write_scene(&scene_with(5, "sound_speed(4.6);"));
    let out_dir = s.dir.path().join("out");
    let out = run(&s, &out_dir, &["--set", "t_end=2.0"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(3), "stderr:\n{err}");
    assert!(err.contains("density deviation"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["status"], "unstable");
    let reason = summary["reason"].as_str().unwrap();
    assert!(reason.contains("exceeds the limit"), "{reason}");
    // The foot of the collapsing column is compressed, and the diagnosis
    // names the sound speed against the flow's.
    assert!(reason.contains("compressed, moving at"), "{reason}");
    assert!(reason.contains("and c = 4.6 m/s"), "{reason}");
    assert!(reason.contains("the sound speed is too low"), "{reason}");
    assert!(summary["t_final"].as_f64().unwrap() < 2.0);
    let series = std::fs::read_to_string(out_dir.join("series.csv")).unwrap();
    assert!(series.lines().count() >= 3, "series.csv:\n{series}");
    let outputs: Vec<&str> = summary["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|v| v.as_str())
        .collect();
    let last = outputs
        .iter()
        .find(|o| {
            o.starts_with("snapshot_t") && o.ends_with(".png") && **o != "snapshot_t0.0000.png"
        })
        .unwrap_or_else(|| panic!("no snapshot of the final state in {outputs:?}"));
    assert!(out_dir.join(last).exists());
}

#[test]
fn zero_threads_is_refused_on_every_job() {
    let s = write_scene(&base_scene());
    let path = s.path.to_str().unwrap();
    for args in [
        vec!["run", path, "--threads", "0"],
        vec!["sweep", path, "--vary", "dx=0.02", "--threads", "0"],
        vec!["stability", path, "--threads", "0"],
    ] {
        let out = splashdown(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            stderr(&out).contains("--threads"),
            "{args:?}: {}",
            stderr(&out)
        );
    }
}

/// `neighbour_skin` outside [0, 2] is refused at its line; zero rebuilds
/// the list at every step, and the default lets it last for several, with
/// the same steps taken and the same particles.
#[test]
fn neighbour_skin_is_checked_and_sets_how_often_the_list_is_built() {
    let line = BASE.len() + 1;
    let s = write_scene(&scene_with(line, "neighbour_skin(-0.1);"));
    assert_error_at(
        &check(&s.path, &[]),
        &s.path,
        line,
        &["neighbour_skin", "[0, 2]"],
    );
    let summary = |text: &str| {
        let s = write_scene(&scene_with(line, text));
        let dir = s.dir.path().join("out");
        let out = run(&s, &dir, &["--set", "t_end=0.05"]);
        assert!(out.status.success(), "{}", stderr(&out));
        let json = std::fs::read_to_string(dir.join("summary.json")).unwrap();
        serde_json::from_str::<serde_json::Value>(&json).unwrap()
    };
    let every = summary("neighbour_skin(0);");
    let default = summary("");
    let (steps, builds) = (
        every["steps"].as_u64().unwrap(),
        every["neighbour_builds"].as_u64().unwrap(),
    );
    assert_eq!(
        builds,
        steps + 1,
        "skin 0: one build at the start and one per step"
    );
    assert_eq!(default["steps"], every["steps"]);
    assert!(
        default["neighbour_builds"].as_u64().unwrap() * 2 < builds,
        "the default skin lasts: {} builds in {steps} steps",
        default["neighbour_builds"]
    );
}
