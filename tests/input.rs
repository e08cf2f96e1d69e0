//! Absurd scenes are refused before anything is allocated, each at the
//! line to change (issue 7, parts 3 and 4), and misspelt keywords,
//! variables and keys get a suggestion.
//!
//! The refusals go through the real binary (`splashdown check`, and `run`
//! for one): exit status 2 and `FILE:LINE[:COL]: error: ...` on stderr.
//! The suggestions are checked in-process on the `InputError` (its line,
//! message and hint), and one through the binary.

use splashdown::scene::{self, params::Overrides};
use splashdown::InputError;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scenario(name: &str) -> PathBuf {
    root().join("scenarios").join(name)
}

/// The 1-based line of `path` that contains `needle` (the first one).
fn line_of(path: &Path, needle: &str) -> usize {
    let text = std::fs::read_to_string(path).expect("read scenario");
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("{} has no line with {needle:?}", path.display()))
        + 1
}

fn splashdown(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_splashdown"))
        .args(args)
        .output()
        .expect("start splashdown")
}

fn check(path: &Path, set: &[&str]) -> Output {
    let mut args = vec!["check".to_string(), path.display().to_string()];
    for s in set {
        args.push("--set".into());
        args.push(s.to_string());
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    splashdown(&args)
}

/// Exit status 2, stderr starting at `path:line:` and containing every
/// one of `words`; returns stderr.
fn refused_at(out: &Output, path: &Path, line: usize, words: &[&str]) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(2),
        "expected exit status 2, got {:?}\nstderr:\n{err}",
        out.status
    );
    let place = format!("{}:{line}:", path.display());
    assert!(
        err.starts_with(&place),
        "the message does not start at {place}\nstderr:\n{err}"
    );
    assert!(err.contains("error:"), "no `error:`:\n{err}");
    for w in words {
        assert!(err.contains(w), "stderr does not mention {w:?}:\n{err}");
    }
    err
}

/// A scene script in a fresh temporary folder.
struct Script {
    _dir: tempfile::TempDir,
    path: PathBuf,
}

fn script(source: &str) -> Script {
    let dir = tempfile::tempdir().expect("temporary folder");
    let path = dir.path().join("scene.rhai");
    std::fs::write(&path, source).expect("write the scene");
    Script { _dir: dir, path }
}

/// Still water in a small tank; the lines are numbered from 1.
const BASE: &str = "\
let dx = param(\"dx\", 0.02);
spacing(dx);
density(1000.0);
gravity(0.0, -9.81);
sound_speed(20.0);
tank(0.4, 0.3);
fluid_block(0.0, 0.0, 0.2, 0.2);
run_until(param(\"t_end\", 0.1));
";

/// `BASE` with `line` replaced by `text` (one past the end appends).
fn base_with(line: usize, text: &str) -> String {
    let mut lines: Vec<&str> = BASE.lines().collect();
    if line == lines.len() + 1 {
        lines.push(text);
    } else {
        lines[line - 1] = text;
    }
    lines.join("\n") + "\n"
}

fn load(source: &str) -> Result<splashdown::Scene, InputError> {
    scene::load_source(source, Path::new("scene.rhai"), &Overrides::new())
}

fn refusal(source: &str) -> InputError {
    match load(source) {
        Ok(_) => panic!("loaded:\n{source}"),
        Err(e) => e,
    }
}

// ---------------------------------------------------------------------------
// Too large: memory

#[test]
fn a_nanometre_spacing_is_refused_with_the_memory_estimate() {
    let path = scenario("dam_break.rhai");
    let out = check(&path, &["dx=1e-9"]);
    let err = refused_at(
        &out,
        &path,
        line_of(&path, "spacing("),
        &["particles", "of memory", "increase dx", "1/dx^2"],
    );
    // 0.057 m x 0.114 m of water at 1e-9 m: 6.5e15 fluid particles.
    assert!(err.contains("about 6.5e15 particles"), "{err}");
    if scene::available_memory().is_some() {
        assert!(err.contains("available"), "{err}");
    }
    // Refused, not allocated: allocating 6.5e15 particles would abort the
    // process, not exit with status 2.
}

#[test]
fn a_scene_larger_than_memory_names_its_spacing_line() {
    // 1 m x 1 m of water at 10 um: 1e10 particles, 4.6 TB.
    let src = base_with(7, "tank(1.0, 1.0); fluid_block(0.0, 0.0, 1.0, 1.0);")
        .replace("tank(0.4, 0.3);\n", "\n")
        .replace("0.02", "1e-5");
    let s = script(&src);
    let out = check(&s.path, &[]);
    let err = refused_at(&out, &s.path, 2, &["about 1.0e10 particles", "4.6 TB"]);
    assert!(err.contains("hint: increase dx"), "{err}");
}

#[test]
fn the_memory_estimate_is_460_bytes_a_particle() {
    let s = load(BASE).expect("the base scene loads");
    let (fluid, other) = s.estimate_particles();
    assert_eq!(s.estimate_bytes(), (fluid + other) * 460.0);
    assert_eq!(scene::BYTES_PER_PARTICLE, 460.0);
    // This machine's MemAvailable, when there is one, is a plausible size.
    if let Some(b) = scene::available_memory() {
        assert!(b > 1e6 && b < 1e15, "MemAvailable = {b} B");
    }
}

// ---------------------------------------------------------------------------
// Too long: steps

#[test]
fn a_billion_second_run_is_refused_at_run_until() {
    let path = scenario("hydrostatic.rhai");
    let out = check(&path, &["t_end=1e9"]);
    let err = refused_at(
        &out,
        &path,
        line_of(&path, "run_until("),
        &["time steps", "more than the limit of 1e9", "acoustic limit"],
    );
    // dt = 0.2 * 1.2 * 0.01 / (24.3 + 2.4) = 9.0e-5 s: 1.1e13 steps.
    assert!(err.contains("about 1.1e13 time steps"), "{err}");
    assert!(err.contains("hint: shorten the run (t_end)"), "{err}");
}

#[test]
fn run_refuses_an_endless_run_before_writing_anything() {
    let path = scenario("hydrostatic.rhai");
    let dir = tempfile::tempdir().expect("temporary folder");
    let out_dir = dir.path().join("out");
    let out = splashdown(&[
        "run",
        path.to_str().unwrap(),
        "--set",
        "t_end=1e9",
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
    ]);
    refused_at(&out, &path, line_of(&path, "run_until("), &["time steps"]);
    assert!(!out_dir.exists(), "run made {}", out_dir.display());
}

#[test]
fn an_output_interval_shorter_than_a_step_is_refused_at_its_line() {
    let s = script(&base_with(9, "output_every(1e-12);"));
    let out = check(&s.path, &[]);
    refused_at(
        &out,
        &s.path,
        9,
        &[
            "time steps",
            "output_every = 1.00e-12 s",
            "hint: output less often",
        ],
    );
}

#[test]
fn a_huge_viscosity_is_refused_by_the_viscous_step_limit() {
    let s = script(&base_with(9, "viscosity(1e9);"));
    let out = check(&s.path, &[]);
    refused_at(&out, &s.path, 8, &["time steps", "viscous limit"]);
}

// ---------------------------------------------------------------------------
// NaN and infinity

#[test]
fn nan_is_refused_where_it_is_made() {
    for (line, text, what) in [
        (2, "spacing(0.0 / 0.0);", "NaN"),
        (5, "sound_speed(1e308 * 10.0);", "infinite"),
        (5, "sound_speed(sqrt(-1.0));", "NaN"),
        (
            9,
            "let g = 0.0 / 0.0; if g > 1.0 { gravity(0.0, -g); }",
            "NaN",
        ),
        (
            9,
            "let g = 1e300; g *= 1e300; if g > 1.0 { gravity(0.0, -g); }",
            "infinite",
        ),
    ] {
        let s = script(&base_with(line, text));
        let out = check(&s.path, &[]);
        refused_at(&out, &s.path, line, &[what]);
    }
}

#[test]
fn nan_and_infinity_from_the_command_line_are_refused_at_the_param() {
    let s = script(BASE);
    for bad in ["NaN", "inf", "-inf", "1e400"] {
        let out = check(&s.path, &[&format!("dx={bad}")]);
        refused_at(&out, &s.path, 1, &["not a finite number", "param \"dx\""]);
    }
}

#[test]
fn an_infinite_literal_is_refused_by_the_function_it_reaches() {
    let s = script(&base_with(2, "spacing(1e400);"));
    let out = check(&s.path, &[]);
    refused_at(&out, &s.path, 2, &["spacing", "must be finite"]);
}

#[test]
fn a_nan_default_is_refused_at_the_param() {
    let e = refusal(&base_with(9, "let unused = param(\"unused\", 1e400);"));
    assert_eq!(e.line, Some(9), "{e}");
    assert!(e.message.contains("must be finite"), "{e}");
}

// ---------------------------------------------------------------------------
// Scenes without water, with bodies in one another or outside the tank

#[test]
fn a_tank_with_nothing_in_it_is_refused_at_the_tank() {
    let s = script(&base_with(7, "// no water"));
    let out = check(&s.path, &[]);
    refused_at(
        &out,
        &s.path,
        6,
        &["no water and no body", "nothing to simulate", "fluid_block"],
    );
}

#[test]
fn a_scene_with_nothing_at_all_is_refused_at_line_one() {
    let src = base_with(7, "// no water").replace("tank(0.4, 0.3);", "// no tank");
    let s = script(&src);
    let out = check(&s.path, &[]);
    refused_at(&out, &s.path, 1, &["no fluid and no body"]);
}

/// A tank with a body and no water is a dry drop: the body falls onto the
/// floor. It is a valid scene.
#[test]
fn a_dry_drop_into_an_empty_tank_is_a_valid_scene() {
    let body = "body(#{ shape: \"circle\", radius: 0.05, x: 0.2, y: 0.2, density: 500.0 });";
    let s = script(&base_with(7, body));
    let out = check(&s.path, &[]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("particles    fluid 0,"), "{text}");
}

/// Two free bodies a hair apart would start pressed together through
/// the contact film: refused at the second, with how far to move it.
#[test]
fn free_bodies_within_the_contact_film_are_refused_at_the_second() {
    let first = "body(#{ shape: \"circle\", radius: 0.03, x: 0.15, y: 0.25, density: 500.0 });";
    let second = "body(#{ shape: \"circle\", radius: 0.03, x: 0.212, y: 0.25, density: 500.0 });";
    let src = base_with(9, first) + second + "\n";
    let s = script(&src);
    let out = check(&s.path, &[]);
    refused_at(
        &out,
        &s.path,
        10,
        &["contact film", "body at line 9", "0.008 m further apart"],
    );
    // Clear of the film (gap 0.011 m > dx/2), the same pair is accepted.
    let clear = second.replace("0.212", "0.221");
    let s = script(&(base_with(9, first) + clear.as_str() + "\n"));
    let out = check(&s.path, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn overlapping_bodies_are_refused_at_the_second() {
    let body = "body(#{ shape: \"circle\", radius: 0.03, x: 0.3, y: 0.25, density: 500.0 });";
    let src = base_with(9, body) + body + "\n";
    let s = script(&src);
    let out = check(&s.path, &[]);
    refused_at(&out, &s.path, 10, &["overlap"]);
}

#[test]
fn a_body_outside_the_tank_is_refused_at_its_line() {
    let body = "body(#{ shape: \"circle\", radius: 0.03, x: 5.0, y: 0.1, density: 500.0 });";
    let s = script(&base_with(9, body));
    let out = check(&s.path, &[]);
    refused_at(&out, &s.path, 9, &["not inside the tank"]);
}

// ---------------------------------------------------------------------------
// Refusals of the scene as a whole name a line

#[test]
fn every_scene_level_refusal_names_a_line() {
    let probe_line = "probe(\"penetration_depth\");";
    for (source, line, words) in [
        (
            base_with(5, "// no sound speed"),
            1,
            "sound speed is never set",
        ),
        (base_with(2, "// no spacing"), 1, "spacing is never set"),
        (base_with(8, "// no end"), 1, "end time is never set"),
        (
            base_with(9, "snapshots([0.05, -1.0]);"),
            9,
            "snapshot 2 at t = -1 s",
        ),
        (
            base_with(8, "run_until(-1.0);"),
            8,
            "not after the time origin",
        ),
        (base_with(9, probe_line), 9, "needs a body"),
        (
            base_with(6, "// no tank") + "max_wall_penetration(0.01);\n",
            9,
            "needs a tank",
        ),
    ] {
        let e = refusal(&source);
        assert_eq!(e.line, Some(line), "{words}: {e}");
        assert!(e.message.contains(words), "{e}");
    }
}

#[test]
fn an_error_at_the_end_of_the_script_names_its_last_line() {
    // An unclosed map: Rhai reports the end of the input, past the last line.
    let src = base_with(9, "body(#{ shape: \"circle\",");
    let e = refusal(&src);
    assert_eq!(e.line, Some(9), "{e}");
    assert!(e.message.contains("syntax error"), "{e}");
}

#[test]
fn an_endless_loop_is_stopped_with_its_line_and_a_hint() {
    let e = refusal(&base_with(9, "let n = 0; while n < 1 { n = 0; }"));
    assert_eq!(e.line, Some(9), "{e}");
    assert!(e.message.contains("runs too long"), "{e}");
    assert!(e.hint.unwrap_or_default().contains("endless loop"));
}

// ---------------------------------------------------------------------------
// Suggestions

/// The hint of the refusal of `BASE` with `line` replaced by `text`,
/// checking that the refusal is at `line`.
fn hint_at(line: usize, text: &str) -> String {
    let e = refusal(&base_with(line, text));
    assert_eq!(e.line, Some(line), "{text}: {e}");
    e.hint.unwrap_or_default()
}

#[test]
fn a_misspelt_let_is_suggested() {
    assert_eq!(
        hint_at(9, "lett x = 1;"),
        "`lett` is not a keyword: did you mean `let`?"
    );
    assert_eq!(
        hint_at(9, "le x = 1;"),
        "`le` is not a keyword: did you mean `let`?"
    );
}

#[test]
fn a_misspelt_if_and_else_are_suggested() {
    assert!(hint_at(9, "fi dx > 1 { spacing(dx); }").contains("did you mean `if`?"));
    assert!(hint_at(9, "fi (dx > 1) { spacing(dx); }").contains("did you mean `if`?"));
    assert!(
        hint_at(9, "if dx > 1 { spacing(dx); } esle { spacing(0.1); }")
            .contains("did you mean `else`?")
    );
}

#[test]
fn a_misspelt_return_is_suggested() {
    // `retrun;` alone is a variable that does not exist; `retrun 1;` a
    // syntax error; `retrun(1)` a function that does not.
    for text in [
        "fn f() { retrun; } f();",
        "fn f() { retrun 1; } f();",
        "fn f() { retrun(1); } f();",
    ] {
        let hint = hint_at(9, text);
        assert!(hint.contains("did you mean `return`?"), "{text}: {hint}");
    }
}

#[test]
fn a_misspelt_variable_gets_the_declared_one() {
    assert_eq!(hint_at(2, "spacing(dxx);"), "did you mean `dx`?");
    assert_eq!(hint_at(2, "spacing(xd);"), "did you mean `dx`?");
    let src = "let body_density = 500.0;\nlet t_end = 0.1;\nrun_until(t_edn);\n";
    let e = refusal(src);
    assert_eq!(e.line, Some(3));
    assert_eq!(e.message, "unknown variable `t_edn`");
    assert_eq!(e.hint.as_deref(), Some("did you mean `t_end`?"));
}

#[test]
fn a_variable_used_before_its_let_says_where_it_is_declared() {
    let e = refusal("spacing(dx);\nlet dx = 0.02;\n");
    assert_eq!(e.line, Some(1));
    assert_eq!(
        e.hint.as_deref(),
        Some("`dx` is declared later, at line 2: declare it before its first use")
    );
}

#[test]
fn an_unknown_variable_far_from_any_lists_the_declared_ones() {
    let hint = hint_at(9, "gravity(0.0, -gee_whiz);");
    assert!(hint.contains("let gee_whiz = ...;"), "{hint}");
    assert!(hint.contains("variables: dx"), "{hint}");
}

#[test]
fn no_keyword_is_suggested_for_a_declared_variable_or_a_call() {
    // `dx` is declared (and one letter from `do`); `sin` is a call (one
    // letter from `in`); `set` a map key (one letter from `let`).
    let e = refusal(&base_with(9, "let y = sin(dx) dx;"));
    assert_eq!(e.line, Some(9), "{e}");
    assert_eq!(e.hint, None, "{e}");
    let e = refusal(&base_with(9, "variant(#{ name: \"a\", set: #{} } x);"));
    assert_eq!(e.hint, None, "{e}");
}

#[test]
fn a_misspelt_map_key_is_suggested() {
    let body = "body(#{ shape: \"circle\", radus: 0.03, x: 0.2, y: 0.1, density: 500.0 });";
    let e = refusal(&base_with(9, body));
    assert_eq!(e.line, Some(9));
    assert!(e.message.contains("did you mean `radius`?"), "{e}");
    let variant = "variant(#{ name: \"a\", sett: #{ dx: 0.01 } });";
    let e = refusal(&base_with(9, variant));
    assert!(e.message.contains("did you mean `set`?"), "{e}");
}

#[test]
fn a_misspelt_builtin_function_is_suggested() {
    assert_eq!(
        hint_at(5, "sound_speed(sqtr(400.0));"),
        "did you mean `sqrt`?"
    );
}

#[test]
fn arithmetic_on_a_string_names_the_operator() {
    let e = refusal(&base_with(5, "sound_speed(\"20\" * 2.0);"));
    assert_eq!(e.line, Some(5));
    assert!(e.message.contains("the operator `*`"), "{e}");
    assert!(e.message.contains("(string, number)"), "{e}");
}

#[test]
fn the_command_line_shows_a_keyword_suggestion() {
    let s = script(&base_with(9, "lett x = 1;"));
    let out = check(&s.path, &[]);
    let err = refused_at(&out, &s.path, 9, &["syntax error"]);
    assert!(
        err.contains("hint: `lett` is not a keyword: did you mean `let`?"),
        "{err}"
    );
}

// ---------------------------------------------------------------------------
// Silent mistakes made loud: overlapping water, a parameter with two
// defaults, a series column twice; and suggestions for every named choice

#[test]
fn overlapping_fluid_blocks_are_refused_at_the_second() {
    let e = refusal(&base_with(9, "fluid_block(0.1, 0.0, 0.3, 0.1);"));
    assert_eq!(e.line, Some(9), "{e}");
    assert!(e.message.contains("overlaps the one at line 7"), "{e}");
    assert!(e.message.contains("[0.1, 0.2] x [0, 0.1]"), "{e}");
    // Edge to edge is fine.
    assert!(load(&base_with(9, "fluid_block(0.2, 0.0, 0.3, 0.1);")).is_ok());
}

#[test]
fn a_parameter_declared_with_two_defaults_is_refused() {
    let e = refusal(&base_with(9, "let dx2 = param(\"dx\", 0.01);"));
    assert_eq!(e.line, Some(9), "{e}");
    assert!(
        e.message.contains("declared again with another default"),
        "{e}"
    );
    assert!(e.message.contains("line 1 says 0.02"), "{e}");
    // Read twice with one default, it gives one value.
    let s = load(&base_with(9, "let dx2 = param(\"dx\", 0.02);")).unwrap();
    assert_eq!(s.params.0.len(), 2);
}

#[test]
fn a_series_column_named_twice_is_refused_at_the_probe() {
    let e = refusal(&(base_with(9, "probe(\"front\");") + "probe(\"front\");\n"));
    assert_eq!(e.line, Some(10), "{e}");
    assert!(e.message.contains("already has a column \"front\""), "{e}");
    let e = refusal(&base_with(9, "pressure_probe(\"dt\", 0.1, 0.05);"));
    assert_eq!(e.line, Some(9), "{e}");
    assert!(e.message.contains("already has a column \"dt\""), "{e}");
}

#[test]
fn every_named_choice_suggests_the_nearest() {
    let cases = [
        ("kernel(\"wendlnd\", 1.3);", "\"wendland_c2\""),
        ("eos(\"tiat\");", "\"tait\""),
        ("density_diffusion(\"fourtaks\", 0.1);", "\"fourtakas\""),
        (
            "body(#{ shape: \"circel\", radius: 0.03, x: 0.3, y: 0.25, density: 500.0 });",
            "\"circle\"",
        ),
        (
            "body(#{ shape: \"circle\", radius: 0.03, x: 0.3, y: 0.25, density: 500.0, translation: \"fre\" });",
            "\"free\"",
        ),
    ];
    for (line, want) in cases {
        let e = refusal(&base_with(9, line));
        assert_eq!(e.line, Some(9), "{line}: {e}");
        assert!(
            e.message.contains(&format!("did you mean {want}?")),
            "{line}: {e}"
        );
    }
}

#[test]
fn a_body_key_that_would_be_ignored_is_refused() {
    let body = |keys: &str| format!("body(#{{ x: 0.3, y: 0.25, {keys} }});");
    for (keys, want) in [
        (
            "shape: \"rectangle\", width: 0.05, height: 0.03, radius: 0.02, density: 500.0",
            "a rectangle has no `radius`",
        ),
        (
            "shape: \"circle\", radius: 0.03, height: 0.03, density: 500.0",
            "a circle has no `height`",
        ),
        (
            "shape: \"circle\", radius: 0.03, density: 500.0, mass: 1.0",
            "not both",
        ),
    ] {
        let e = refusal(&base_with(9, &body(keys)));
        assert_eq!(e.line, Some(9), "{keys}: {e}");
        assert!(e.message.contains(want), "{keys}: {e}");
    }
    assert!(load(&base_with(
        9,
        &body("shape: \"circle\", radius: 0.03, mass: 1.0")
    ))
    .is_ok());
}

#[test]
fn expect_and_variants_exclude_each_other() {
    let variant = "variant(#{ name: \"coarse\", set: #{ dx: 0.04 } });";
    // expect() after a variant, and a variant after expect(): each refused
    // at its own line, naming the other.
    let e = refusal(&(base_with(9, variant) + "expect(\"unstable\", \"density\");\n"));
    assert_eq!(e.line, Some(10), "{e}");
    assert!(e.message.contains("\"coarse\" first"), "{e}");
    let e = refusal(&(base_with(9, "expect(\"ok\");") + variant + "\n"));
    assert_eq!(e.line, Some(10), "{e}");
    assert!(
        e.message.contains("line 9 gives the script's verdict"),
        "{e}"
    );
    assert!(load(&base_with(9, variant)).is_ok());
}

/// `boundary(name, #{...})`: `no_penetration` (docs/method.md eq. 8.10)
/// is on by default with the extrapolating models and off with DBC, a
/// script may set it either way, and a wrong key or value is refused at
/// its line.
#[test]
fn boundary_options_are_checked_at_their_line() {
    let walls = |line: &str| load(&base_with(9, line)).unwrap().impermeable_walls();
    assert!(walls("boundary(\"dbc\");").is_none());
    assert!(walls("boundary(\"adami\");").is_some());
    assert!(walls("boundary(\"mdbc\"); density_diffusion(\"fourtakas\", 0.1);").is_some());
    assert!(walls("boundary(\"dbc\", #{ no_penetration: true });").is_some());
    assert!(walls("boundary(\"adami\", #{ no_penetration: false });").is_none());
    assert!(
        walls("boundary(\"adami\", #{ slip: \"free_slip\", no_penetration: false });").is_none()
    );
    for (text, words) in [
        (
            "boundary(\"dbc\", #{ slip: \"free_slip\" });",
            "only \"adami\" takes `slip`",
        ),
        (
            "boundary(\"adami\", #{ no_penetration: 1.0 });",
            "must be true or false",
        ),
        (
            "boundary(\"mdbc\", #{ no_penetraton: true });",
            "did you mean `no_penetration`",
        ),
    ] {
        let e = refusal(&base_with(9, text));
        assert_eq!(e.line, Some(9), "{words}: {e}");
        assert!(e.message.contains(words), "{e}");
    }
}
