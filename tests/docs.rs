//! docs/scenes.md against the scene language it documents.
//!
//! - Every function of `FUNCTIONS` has exactly one `### name(...)` heading,
//!   every such heading names a function of `FUNCTIONS`, and the heading's
//!   arguments are the function's fullest form.
//! - Every ```rhai block of the page is a complete scene that loads, and
//!   the worked example runs and writes the files the page lists.
//! - `FUNCTIONS` is exactly what the engine registers: rhai 1.27 cannot
//!   list an engine's functions without its `metadata` feature, so each
//!   name is probed by calling it (a registered function called with some
//!   arguments runs, or fails inside; an unregistered one is "unknown"),
//!   and every identifier-like string literal of engine.rs is probed too,
//!   so a function registered there but missing from `FUNCTIONS` is found.
//! - The error behaviour the page describes (suggestions, the hint for a
//!   known function with the wrong arguments, integers for floats).

use splashdown::scene::engine::FUNCTIONS;
use splashdown::scene::load_source;
use splashdown::scene::params::Overrides;
use splashdown::InputError;
use std::collections::BTreeSet;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn doc() -> String {
    let path = root().join("docs/scenes.md");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The page's lines outside fenced code blocks, and its ```rhai blocks.
fn split(doc: &str) -> (Vec<&str>, Vec<String>) {
    let mut prose = Vec::new();
    let mut blocks = Vec::new();
    let mut fence: Option<(bool, String)> = None;
    for line in doc.lines() {
        let trimmed = line.trim_start();
        match &mut fence {
            None if trimmed.starts_with("```") => {
                let rhai = trimmed.trim_start_matches('`').trim() == "rhai";
                fence = Some((rhai, String::new()));
            }
            None => prose.push(line),
            Some((rhai, text)) => {
                if trimmed.starts_with("```") {
                    if *rhai {
                        blocks.push(std::mem::take(text));
                    }
                    fence = None;
                } else {
                    text.push_str(line);
                    text.push('\n');
                }
            }
        }
    }
    assert!(fence.is_none(), "docs/scenes.md ends inside a code block");
    (prose, blocks)
}

/// The function headings `### name(args)`: (name, number of arguments).
fn function_headings(doc: &str) -> Vec<(String, usize)> {
    let (prose, _) = split(doc);
    prose
        .iter()
        .filter_map(|l| l.strip_prefix("### "))
        .filter_map(|h| {
            let name: String = h
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            let rest = h[name.len()..].strip_prefix('(')?;
            let args = rest.split(')').next().unwrap_or("").trim();
            let arity = if args.is_empty() {
                0
            } else {
                args.split(',').count()
            };
            (!name.is_empty()).then_some((name, arity))
        })
        .collect()
}

/// Loads a script anchored in `scenarios/` (so `../reference_data/...`
/// resolves as for the project's own scenes); nothing is written.
fn load(source: &str, stem: &str) -> Result<splashdown::Scene, InputError> {
    load_with(source, stem, &Overrides::new())
}

fn load_with(
    source: &str,
    stem: &str,
    overrides: &Overrides,
) -> Result<splashdown::Scene, InputError> {
    let path = root().join("scenarios").join(format!("{stem}.rhai"));
    load_source(source, &path, overrides)
}

/// Arguments of every type the scene functions and Rhai's own take (a
/// string, an INT, a FLOAT, a map, an array); a call with `n` of one kind
/// reaches any registered form of arity `n`, as every form's arguments
/// are of one of these types or take any value.
const KINDS: [&str; 5] = ["\"s\"", "1", "1.0", "#{}", "[]"];

fn call(name: &str, kind: &str, arity: usize) -> String {
    format!("{name}({});\n", vec![kind; arity].join(", "))
}

/// Whether the scene engine has a function `name` of this arity: some call
/// gets past the function lookup (it runs, or fails inside the function or
/// later), rather than failing as unknown or as a syntax error.
fn engine_accepts(name: &str, arity: usize) -> bool {
    KINDS
        .iter()
        .any(|kind| match load(&call(name, kind, arity), "probe") {
            Ok(_) => true,
            Err(e) => {
                !e.message.starts_with("unknown function") && !e.message.starts_with("syntax error")
            }
        })
}

/// The same for a plain Rhai engine: its built-in functions (which the
/// scene engine may register again, e.g. to check their results, without
/// their becoming scene functions).
fn builtin_accepts(name: &str, arity: usize) -> bool {
    let engine = rhai::Engine::new();
    KINDS
        .iter()
        .any(|kind| match engine.run(&call(name, kind, arity)) {
            Ok(()) => true,
            Err(e) => !matches!(
                *e,
                rhai::EvalAltResult::ErrorFunctionNotFound(..)
                    | rhai::EvalAltResult::ErrorParsing(..)
            ),
        })
}

/// The largest arity probed.
const MAX_ARITY: usize = 6;

fn registered(name: &str) -> bool {
    (0..=MAX_ARITY).any(|n| engine_accepts(name, n))
}

#[test]
fn every_function_has_one_heading_and_every_heading_a_function() {
    let headings = function_headings(&doc());
    let names: Vec<&str> = headings.iter().map(|(n, _)| n.as_str()).collect();
    let missing: Vec<&str> = FUNCTIONS
        .iter()
        .copied()
        .filter(|f| !names.contains(f))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/scenes.md has no `### name(` heading for {missing:?}"
    );
    let unknown: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| !FUNCTIONS.contains(n))
        .collect();
    assert!(
        unknown.is_empty(),
        "docs/scenes.md has headings for functions the language does not have: {unknown:?}"
    );
    let mut seen = BTreeSet::new();
    let twice: Vec<&str> = names.iter().copied().filter(|n| !seen.insert(*n)).collect();
    assert!(twice.is_empty(), "headings given twice: {twice:?}");
    assert_eq!(headings.len(), FUNCTIONS.len());
}

#[test]
fn every_heading_gives_the_fullest_form() {
    for (name, arity) in function_headings(&doc()) {
        assert!(
            engine_accepts(&name, arity),
            "### {name}(...) lists {arity} arguments, but {name} takes no {arity} arguments"
        );
        let longer: Vec<usize> = (arity + 1..=MAX_ARITY)
            .filter(|&n| engine_accepts(&name, n))
            .collect();
        assert!(
            longer.is_empty(),
            "### {name}(...) lists {arity} arguments, but {name} also takes {longer:?}"
        );
    }
}

#[test]
fn every_rhai_block_is_a_scene_that_loads() {
    let (_, blocks) = split(&doc());
    assert!(
        blocks.len() >= 3,
        "expected the worked example and the compare and stability examples, found {} rhai blocks",
        blocks.len()
    );
    for (i, block) in blocks.iter().enumerate() {
        let first = block.lines().next().unwrap_or("");
        if let Err(e) = load(block, &format!("docs_block_{}", i + 1)) {
            panic!(
                "rhai block {} of docs/scenes.md ({first}) does not load:\n{e}",
                i + 1
            );
        }
    }
}

/// The worked example (the page's first block) run for its first 30 ms:
/// the files and the series columns the page lists for it.
#[test]
fn the_worked_example_writes_what_the_page_says() {
    let (_, blocks) = split(&doc());
    let mut set = Overrides::new();
    set.insert("t_end".into(), "0.13".into());
    let scene = load_with(&blocks[0], "cylinder_drop", &set).unwrap_or_else(|e| panic!("{e}"));
    let dir = tempfile::tempdir().unwrap();
    let opts = splashdown::run::RunOptions {
        out: dir.path().to_path_buf(),
        ..Default::default()
    };
    let outcome = splashdown::run::run(&scene, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert!(outcome.healthy, "{:?}", outcome.summary.reason);
    for file in [
        "series.csv",
        "summary.json",
        "body_force.png",
        "snapshot_t0.1010.csv",
        "snapshot_t0.1010.png",
        "snapshot_t0.1300.csv",
        "snapshot_t0.1300.png",
        "body1_pressure_t0.1010.csv",
        "body1_pressure_t0.1010.png",
        "frames.pvd",
        "frames/frame_0000.vtu",
        "frames/frame_0001.vtu",
    ] {
        assert!(
            dir.path().join(file).is_file(),
            "no {file} in the run folder"
        );
    }
    assert!(
        !dir.path().join("snapshot_t0.3000.csv").exists(),
        "a snapshot after t_end was taken"
    );
    let columns = &outcome.columns;
    let expected = [
        "t",
        "dt",
        "kinetic_energy",
        "max_density_deviation",
        "potential_energy",
        "elastic_energy",
        "total_energy",
        "energy_drift",
        "body_x",
        "body_y",
        "body_vx",
        "body_vy",
        "body_omega",
        "body_angle",
        "body_fx",
        "body_fy",
        "body_contact_fx",
        "body_contact_fy",
        "penetration_depth",
        "p_floor",
    ];
    assert_eq!(columns, &expected.map(String::from).to_vec());
    // Time from release: the first row at contact, t0 = sqrt(2 g 0.05) / g.
    let t0 = (2.0 * 9.81 * 0.05f64).sqrt() / 9.81;
    assert!((outcome.rows[0][0] - t0).abs() < 1e-12);
    assert!((outcome.rows.last().unwrap()[0] - 0.13).abs() < 1e-12);
}

#[test]
fn functions_is_what_the_engine_registers() {
    for name in FUNCTIONS {
        assert!(
            registered(name),
            "`{name}` is in FUNCTIONS, but the engine has no function of that name"
        );
    }
    // Every identifier-like string literal of engine.rs, the names of all
    // registrations among them (`register_fn("name", ...)`,
    // `register_positive(engine, b, "name", ...)`, the names of a loop).
    let path = root().join("src/scene/engine.rs");
    let source = std::fs::read_to_string(&path).unwrap();
    let literals = string_literals(&source);
    assert!(literals.contains("fluid_block") && literals.contains("expect_max"));
    let extra: Vec<&String> = literals
        .iter()
        .filter(|s| {
            let ident = s
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
                && s.starts_with(|c: char| c.is_ascii_lowercase());
            ident && !FUNCTIONS.contains(&s.as_str())
        })
        .filter(|s| (0..=MAX_ARITY).any(|n| engine_accepts(s, n) && !builtin_accepts(s, n)))
        .collect();
    assert!(
        extra.is_empty(),
        "the engine registers {extra:?}, which FUNCTIONS (and so docs/scenes.md) lacks"
    );
    // Names the language does not have are unknown.
    for name in ["spacng", "vtk", "checkpoint", "restart", "surface", "fluid"] {
        assert!(!registered(name), "`{name}` should be an unknown function");
    }
}

/// The string literals of Rust source, outside comments and char literals.
fn string_literals(source: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let chars: Vec<char> = source.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        match chars[i] {
            '/' if chars.get(i + 1) == Some(&'/') => {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
            }
            '\'' if chars.get(i + 2) == Some(&'\'') => i += 3,
            '\'' if chars.get(i + 1) == Some(&'\\') && chars.get(i + 3) == Some(&'\'') => i += 4,
            '"' => {
                let mut s = String::new();
                i += 1;
                while i < chars.len() && chars[i] != '"' {
                    if chars[i] == '\\' {
                        i += 1;
                    }
                    if let Some(&c) = chars.get(i) {
                        s.push(c);
                    }
                    i += 1;
                }
                out.insert(s);
                i += 1;
            }
            _ => i += 1,
        }
    }
    out
}

#[test]
fn errors_are_reported_as_the_page_says() {
    let base = "spacing(0.02);\nsound_speed(20.0);\ntank(0.4, 0.3);\nfluid_block(0.0, 0.0, 0.2, 0.2);\nrun_until(0.01);\n";
    let err = |extra: &str| {
        let e = load(&format!("{base}{extra}"), "errors").expect_err(extra);
        (e.line, e.column, e.message, e.hint.unwrap_or_default())
    };

    // An unknown function: its place, and the nearest name.
    let (line, column, message, hint) = err("spacng(0.01);");
    assert_eq!((line, column), (Some(6), Some(1)), "{message}");
    assert!(message.starts_with("unknown function `spacng"), "{message}");
    assert_eq!(hint, "did you mean `spacing`?");

    // A known function with the wrong number or kind of arguments.
    for (call, name) in [
        ("tank(1.0, 2.0, 3.0);", "tank"),
        ("body(0.1);", "body"),
        ("jitter(0.1, 2.5);", "jitter"),
    ] {
        let (_, _, message, hint) = err(call);
        assert!(message.starts_with("unknown function"), "{call}: {message}");
        assert!(
            hint.contains(&format!("{name} exists but not with these arguments")),
            "{call}: {hint}"
        );
    }

    // Unknown map keys and choices get a suggestion.
    let (_, _, message, _) =
        err("body(#{ shape: \"circle\", radus: 0.05, x: 0.1, y: 0.1, density: 500.0 });");
    assert!(message.contains("did you mean `radius`?"), "{message}");
    let (_, _, message, _) = err("kernel(\"gausian\");");
    assert!(message.contains("did you mean \"gaussian\"?"), "{message}");
    let (_, _, message, hint) = err("spacing(-1.0);");
    assert!(message.contains("must be positive"), "{message}");
    assert_eq!(hint, "give spacing a value above zero");

    // An INT is read where a FLOAT is expected.
    let with_ints = load(
        "spacing(1);\nsound_speed(20);\ntank(2, 1);\nfluid_block(0, 0, 1, 1);\nrun_until(1);\n",
        "ints",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let with_floats = load(
        "spacing(1.0);\nsound_speed(20.0);\ntank(2.0, 1.0);\nfluid_block(0.0, 0.0, 1.0, 1.0);\nrun_until(1.0);\n",
        "floats",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(with_ints.tank, with_floats.tank);
    assert_eq!(with_ints.blocks, with_floats.blocks);
    assert_eq!(with_ints.dx, with_floats.dx);
    assert_eq!(with_ints.run.t_end, with_floats.run.t_end);

    // The output interval defaults to the duration over 200.
    let scene = load(&format!("{base}time_origin(-0.03);\n"), "origin").unwrap();
    assert!((scene.run.output_every - 0.04 / 200.0).abs() < 1e-15);

    // An integer default makes an integer parameter.
    let mut set = Overrides::new();
    set.insert("n".into(), "0.5".into());
    let e = load_with(&format!("{base}let n = param(\"n\", 1);\n"), "int", &set)
        .expect_err("an INT parameter took 0.5");
    assert!(e.message.contains("is not an integer"), "{}", e.message);
}
