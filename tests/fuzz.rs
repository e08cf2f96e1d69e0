//! Robustness of the scene language against broken input (issue 7).
//!
//! Thousands of scripts, made by mutating the real `scenarios/**/*.rhai`
//! files and by stringing random tokens together, go through
//! `scene::load_source` inside `catch_unwind`. None may panic; each one
//! that does not load must be refused with an `InputError` that names a
//! line of the script; each one that loads is a valid scene whose
//! estimates (particles, memory, steps) are finite and within the limits
//! `Scene::validate` enforces. A sample of the refused ones also goes
//! through the binary (`splashdown check`): exit status 2 and `FILE:LINE`
//! on stderr.
//!
//! Everything is deterministic: the mutations come from a xorshift
//! generator with fixed seeds, so a failure reproduces exactly (the
//! report prints the seed, the kind of mutation and the script).

use splashdown::scene::{self, params::Overrides, Scene};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::Command;

/// xorshift64*: small, fast and reproducible.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Every scene script of the repository, with its path (reference files
/// are found relative to it).
fn scenarios() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("stability")] {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(&dir)
            .expect("scenarios folder")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "rhai"))
            .collect();
        entries.sort();
        for p in entries {
            let text = std::fs::read_to_string(&p).expect("read scenario");
            files.push((p, text));
        }
    }
    assert!(files.len() >= 5, "found only {} scenarios", files.len());
    files
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Tok {
    Ident,
    Number,
    Str,
    Punct,
    /// Whitespace and comments: kept, never mutated as a token.
    Space,
}

/// Splits a script into tokens; concatenating them gives it back.
fn tokens(src: &str) -> Vec<(Tok, &str)> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let start = i;
        let c = b[i];
        let kind = if c.is_ascii_whitespace() {
            while i < b.len() && b[i].is_ascii_whitespace() {
                i += 1;
            }
            Tok::Space
        } else if src[i..].starts_with("//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            Tok::Space
        } else if c == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += 1;
            }
            i = (i + 1).min(b.len());
            Tok::Str
        } else if c.is_ascii_digit() {
            while i < b.len()
                && (b[i].is_ascii_alphanumeric()
                    || b[i] == b'.'
                    || (matches!(b[i], b'-' | b'+') && matches!(b[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            Tok::Number
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            Tok::Ident
        } else {
            i += src[i..].chars().next().map_or(1, char::len_utf8);
            Tok::Punct
        };
        out.push((kind, &src[start..i]));
    }
    out
}

/// Numbers that no scene can use, and values of the wrong type.
const ABSURD: [&str; 23] = [
    "1e-9",
    "1e9",
    "(0.0/0.0)",
    "-1.0",
    "0",
    "0.0",
    "-0.0",
    "1e300",
    "(1e308*10.0)",
    "(-1e308*10.0)",
    "1e-300",
    "9223372036854775807",
    "-9223372036854775807",
    "\"0.01\"",
    "\"abc\"",
    "[0.01]",
    "#{}",
    "#{ x: 1.0 }",
    "()",
    "true",
    "sqrt(-1.0)",
    "(1.0/0.0)",
    "1e400",
];

/// Strings that name nothing the scene language knows.
const WRONG_STRINGS: [&str; 14] = [
    "\"gausian\"",
    "\"wendland\"",
    "\"lanss\"",
    "\"NS\"",
    "\"cirle\"",
    "\"fornt\"",
    "\"linaer\"",
    "\"\"",
    "\"NaN\"",
    "\"papper\"",
    "\"ubarr\"",
    "\"../reference_data/no_such_file.csv\"",
    "1.0",
    "[\"a\"]",
];

/// The kinds of mutation, each a function of (script, rng).
type Mutation = fn(&str, &mut Rng) -> String;

fn mutable(toks: &[(Tok, &str)]) -> Vec<usize> {
    (0..toks.len())
        .filter(|&i| toks[i].0 != Tok::Space)
        .collect()
}

fn join(toks: &[(Tok, &str)]) -> String {
    toks.iter().map(|(_, t)| *t).collect()
}

fn char_positions(src: &str) -> Vec<usize> {
    src.char_indices().map(|(i, _)| i).collect()
}

fn delete_char(src: &str, rng: &mut Rng) -> String {
    let pos = char_positions(src);
    let i = *rng.pick(&pos);
    let len = src[i..].chars().next().map_or(1, char::len_utf8);
    format!("{}{}", &src[..i], &src[i + len..])
}

fn duplicate_char(src: &str, rng: &mut Rng) -> String {
    let pos = char_positions(src);
    let i = *rng.pick(&pos);
    let len = src[i..].chars().next().map_or(1, char::len_utf8);
    format!("{}{}", &src[..i + len], &src[i..])
}

fn swap_chars(src: &str, rng: &mut Rng) -> String {
    let mut chars: Vec<char> = src.chars().collect();
    if chars.len() > 1 {
        let i = rng.below(chars.len() - 1);
        chars.swap(i, i + 1);
    }
    chars.into_iter().collect()
}

fn delete_token(src: &str, rng: &mut Rng) -> String {
    let mut toks = tokens(src);
    let m = mutable(&toks);
    let i = *rng.pick(&m);
    toks.remove(i);
    join(&toks)
}

fn duplicate_token(src: &str, rng: &mut Rng) -> String {
    let mut toks = tokens(src);
    let m = mutable(&toks);
    let i = *rng.pick(&m);
    toks.insert(i, toks[i]);
    join(&toks)
}

fn swap_tokens(src: &str, rng: &mut Rng) -> String {
    let mut toks = tokens(src);
    let m = mutable(&toks);
    if m.len() > 1 {
        let k = rng.below(m.len() - 1);
        toks.swap(m[k], m[k + 1]);
    }
    join(&toks)
}

fn drop_matching(src: &str, rng: &mut Rng, what: &[&str]) -> String {
    let mut toks = tokens(src);
    let hits: Vec<usize> = (0..toks.len())
        .filter(|&i| toks[i].0 == Tok::Punct && what.contains(&toks[i].1))
        .collect();
    if hits.is_empty() {
        return delete_token(src, rng);
    }
    toks.remove(*rng.pick(&hits));
    join(&toks)
}

fn drop_bracket(src: &str, rng: &mut Rng) -> String {
    drop_matching(src, rng, &["(", ")", "[", "]", "{", "}"])
}

fn drop_semicolon(src: &str, rng: &mut Rng) -> String {
    drop_matching(src, rng, &[";"])
}

fn replace_kind(src: &str, rng: &mut Rng, kind: Tok, with: &[&str]) -> String {
    let toks = tokens(src);
    let hits: Vec<usize> = (0..toks.len()).filter(|&i| toks[i].0 == kind).collect();
    if hits.is_empty() {
        return delete_token(src, rng);
    }
    let i = *rng.pick(&hits);
    let new = *rng.pick(with);
    let mut out: Vec<(Tok, &str)> = toks.clone();
    out[i] = (kind, new);
    join(&out)
}

fn absurd_number(src: &str, rng: &mut Rng) -> String {
    replace_kind(src, rng, Tok::Number, &ABSURD)
}

fn wrong_string(src: &str, rng: &mut Rng) -> String {
    replace_kind(src, rng, Tok::Str, &WRONG_STRINGS)
}

/// A map literal `#{ ... }` becomes an array, or an array a map.
fn wrong_container(src: &str, rng: &mut Rng) -> String {
    let toks = tokens(src);
    let opens: Vec<usize> = (0..toks.len())
        .filter(|&i| toks[i].1 == "#" || toks[i].1 == "[")
        .collect();
    if opens.is_empty() {
        return absurd_number(src, rng);
    }
    let i = *rng.pick(&opens);
    let mut out = toks.clone();
    if toks[i].1 == "#" {
        // `#{ ... }` -> `[ ... ]`: drop `#`, swap the braces of this map.
        out[i] = (Tok::Space, "");
        let mut depth = 0;
        for (k, tok) in toks.iter().enumerate().skip(i + 1) {
            match tok.1 {
                "{" => {
                    if depth == 0 {
                        out[k] = (Tok::Punct, "[");
                    }
                    depth += 1;
                }
                "}" => {
                    depth -= 1;
                    if depth == 0 {
                        out[k] = (Tok::Punct, "]");
                        break;
                    }
                }
                _ => {}
            }
        }
    } else {
        out[i] = (Tok::Punct, "#{ v: ");
    }
    join(&out)
}

/// The whole statements (possibly several lines) calling `func`, as byte
/// ranges, found by bracket depth.
fn statements(src: &str, func: &str) -> Vec<(usize, usize)> {
    let toks = tokens(src);
    let mut offsets = Vec::with_capacity(toks.len());
    let mut at = 0;
    for t in &toks {
        offsets.push(at);
        at += t.1.len();
    }
    let mut out = Vec::new();
    for (k, t) in toks.iter().enumerate() {
        if t.0 == Tok::Ident && t.1 == func {
            let mut depth = 0i32;
            for (j, u) in toks.iter().enumerate().skip(k + 1) {
                match u.1 {
                    "(" | "[" | "{" => depth += 1,
                    ")" | "]" | "}" => depth -= 1,
                    ";" if depth == 0 => {
                        out.push((offsets[k], offsets[j] + 1));
                        break;
                    }
                    _ => {}
                }
            }
        }
    }
    out
}

/// Takes out every `fluid_block(...)`: a tank with no water.
fn remove_fluid(src: &str, _: &mut Rng) -> String {
    let mut out = src.to_string();
    for (a, b) in statements(src, "fluid_block").into_iter().rev() {
        out.replace_range(a..b, "");
    }
    out
}

const SECOND_BODY: &str =
    "\nbody(#{ shape: \"circle\", radius: 0.02, x: 0.05, y: 0.05, density: 500.0 });\n";

/// Two bodies on top of each other: the scene's body twice, or a new one
/// twice.
fn overlapping_bodies(src: &str, _: &mut Rng) -> String {
    match statements(src, "body").first() {
        Some(&(a, b)) => format!("{}\n{}", src, &src[a..b]),
        None => format!("{src}{SECOND_BODY}{SECOND_BODY}"),
    }
}

/// A body far outside the tank.
fn body_outside(src: &str, _: &mut Rng) -> String {
    format!(
        "{src}\nbody(#{{ shape: \"rectangle\", width: 0.02, height: 0.02, x: 100.0, y: 100.0, density: 500.0 }});\n"
    )
}

/// A random line of the script deleted or repeated.
fn line_edit(src: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<&str> = src.lines().collect();
    if lines.is_empty() {
        return String::new();
    }
    let i = rng.below(lines.len());
    if rng.below(2) == 0 {
        lines.remove(i);
    } else {
        lines.insert(i, lines[i]);
    }
    lines.join("\n") + "\n"
}

/// Characters a keyboard or a copied formula may bring in.
const STRANGE: [&str; 8] = [
    "\u{e9}", "\u{2248}", "\u{3c0}", "\u{2013}", "\u{0}", "\\", "\t", "\u{feff}",
];

/// A non-ASCII or control character inserted anywhere.
fn strange_char(src: &str, rng: &mut Rng) -> String {
    let pos = char_positions(src);
    let i = pos.get(rng.below(pos.len())).copied().unwrap_or(0);
    format!("{}{}{}", &src[..i], rng.pick(&STRANGE), &src[i..])
}

const MUTATIONS: [(&str, Mutation); 17] = [
    ("strange_char", strange_char),
    ("delete_char", delete_char),
    ("duplicate_char", duplicate_char),
    ("swap_chars", swap_chars),
    ("delete_token", delete_token),
    ("duplicate_token", duplicate_token),
    ("swap_tokens", swap_tokens),
    ("drop_bracket", drop_bracket),
    ("drop_semicolon", drop_semicolon),
    ("absurd_number", absurd_number),
    ("absurd_number", absurd_number),
    ("wrong_string", wrong_string),
    ("wrong_container", wrong_container),
    ("remove_fluid", remove_fluid),
    ("overlapping_bodies", overlapping_bodies),
    ("body_outside", body_outside),
    ("line_edit", line_edit),
];

/// Tokens for random soup: the scene language's words, Rhai's, numbers,
/// strings and punctuation. No `while`/`loop`: an endless loop costs the
/// engine's whole operation budget (one is tested on its own).
const SOUP: [&str; 50] = [
    "\u{3c0}",
    "\u{2248}",
    "let",
    "x",
    "dx",
    "=",
    ";",
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    "#{",
    ",",
    ":",
    "+",
    "-",
    "*",
    "/",
    "if",
    "else",
    "fn",
    "return",
    "spacing",
    "tank",
    "fluid_block",
    "body",
    "run_until",
    "sound_speed",
    "param",
    "\"dx\"",
    "\"circle\"",
    "shape",
    "0.01",
    "1.0",
    "0",
    "-1",
    "1e9",
    "1e-9",
    "0.0/0.0",
    "\"a\"",
    "true",
    "\n",
    "==",
    ".",
    "kernel",
    "probe",
    "for",
    "in",
];

fn soup(rng: &mut Rng) -> String {
    let n = 1 + rng.below(60);
    let mut s = String::new();
    for _ in 0..n {
        s += *rng.pick(&SOUP);
        s.push(' ');
    }
    s
}

/// What went wrong with one script.
struct Finding {
    what: String,
    case: String,
    source: String,
}

/// The number of lines an error may name (an empty script has line 1).
fn line_count(src: &str) -> usize {
    src.lines().count().max(1)
}

/// Loads `source` in-process with `set` and checks the outcome:
/// `Ok(Some(scene))` if it loaded as a valid scene, `Ok(None)` if it was
/// refused properly (an `InputError` at a line of the script).
fn judge(source: &str, path: &Path, set: &Overrides) -> Result<Option<Scene>, String> {
    let outcome = catch_unwind(AssertUnwindSafe(|| scene::load_source(source, path, set)));
    match outcome {
        Err(panic) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(format!("panicked: {msg}"))
        }
        Ok(Err(e)) => match e.line {
            None => Err(format!("refused without a line: {e}")),
            Some(l) if l == 0 || l > line_count(source) => Err(format!(
                "refused at line {l}, which the script ({} lines) does not have: {e}",
                line_count(source)
            )),
            Some(_) if e.message.trim().is_empty() => Err(format!("refused with no message: {e}")),
            Some(_) if e.file != path => Err(format!("names another file: {e}")),
            Some(_) => Ok(None),
        },
        Ok(Ok(s)) => check_valid(&s).map(|_| Some(s)),
    }
}

/// As `judge` with no `--set`, and a scene that loads is loaded again
/// with the parameters of each of its cases and sweep variants (as
/// `stability` and `sweep` do); `Ok(true)` if refused.
fn check_one(source: &str, path: &Path, case: &str) -> Result<bool, Finding> {
    let finding = |what: String| Finding {
        what,
        case: case.to_string(),
        source: source.to_string(),
    };
    let Some(scene) = judge(source, path, &Overrides::new()).map_err(finding)? else {
        return Ok(true);
    };
    let sets = scene.cases.iter().map(|c| c.set.clone()).chain(
        scene
            .sweep
            .iter()
            .flat_map(|sw| sw.variants.iter().map(|v| v.set.clone())),
    );
    for set in sets {
        judge(source, path, &set).map_err(|w| finding(format!("with --set {set:?}: {w}")))?;
    }
    Ok(false)
}

/// Values no parameter should take, for `--set`.
const BAD_SETTINGS: [&str; 12] = [
    "NaN", "nan", "inf", "-inf", "1e400", "1e-9", "1e9", "0", "-1", "abc", "", "true",
];

/// A scene that loaded: validation ran, so its estimates are finite and
/// within the limits.
fn check_valid(s: &Scene) -> Result<(), String> {
    let (fluid, other) = s.estimate_particles();
    let bytes = s.estimate_bytes();
    let steps = s.estimate_steps();
    let (dt, _) = s.estimate_dt();
    let numbers = [
        ("dx", s.dx),
        ("h", s.h()),
        ("c", s.fluid.c),
        ("duration", s.duration()),
        ("fluid particles", fluid),
        ("other particles", other),
        ("bytes", bytes),
        ("steps", steps),
        ("dt", dt),
    ];
    for (name, x) in numbers {
        if !x.is_finite() {
            return Err(format!("loaded with a non-finite {name} = {x}"));
        }
    }
    if !(s.dx > 0.0 && s.fluid.c > 0.0 && s.duration() > 0.0 && dt > 0.0) {
        return Err(format!(
            "loaded with dx = {}, c = {}, duration = {}, dt = {dt}",
            s.dx,
            s.fluid.c,
            s.duration()
        ));
    }
    if steps > scene::MAX_STEPS {
        return Err(format!("loaded with {steps:e} estimated steps"));
    }
    if let Some(free) = scene::available_memory() {
        if bytes > free {
            return Err(format!("loaded needing {bytes:e} B with {free:e} B free"));
        }
    }
    if s.blocks.is_empty() && s.bodies.is_empty() {
        return Err("loaded with neither fluid nor body".into());
    }
    Ok(())
}

fn report(findings: &[Finding]) -> String {
    let mut out = format!(
        "{} scripts were mishandled; the first ones:\n",
        findings.len()
    );
    for f in findings.iter().take(8) {
        out += &format!(
            "--- {}: {}\n{}\n",
            f.case,
            f.what,
            f.source.chars().take(3000).collect::<String>()
        );
    }
    out
}

/// How many mutated scripts per scenario and seed, and how many soups.
const PER_SCENARIO: usize = 400;
const SOUPS: usize = 1500;

/// The in-process bulk: mutations of every scenario plus token soup.
/// Returns the refused scripts (path, source), for the CLI sample.
fn run_bulk() -> (Vec<(PathBuf, String, String)>, usize, usize) {
    let mut findings = Vec::new();
    let mut refused = Vec::new();
    let (mut loaded, mut total, mut refused_settings) = (0, 0, 0);
    for (k, (path, text)) in scenarios().iter().enumerate() {
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        // The scenario itself loads.
        if let Err(f) = check_one(text, path, &stem) {
            findings.push(f);
        }
        for n in 0..PER_SCENARIO {
            let seed = 1000 * k as u64 + n as u64;
            let mut rng = Rng::new(seed);
            let mut src = text.clone();
            let mut kinds = Vec::new();
            for _ in 0..1 + rng.below(3) {
                let (name, m) = *rng.pick(&MUTATIONS);
                kinds.push(name);
                src = m(&src, &mut rng);
            }
            let case = format!("{stem} seed {seed} ({})", kinds.join(" + "));
            total += 1;
            match check_one(&src, path, &case) {
                Ok(true) => refused.push((path.clone(), src, case)),
                Ok(false) => loaded += 1,
                Err(f) => findings.push(f),
            }
        }
    }
    // Every declared parameter of every scenario set to every bad value.
    for (path, text) in scenarios() {
        let declared = scene::load_source(&text, &path, &Overrides::new())
            .expect("a scenario loads")
            .params;
        for p in &declared.0 {
            for bad in BAD_SETTINGS {
                let set = Overrides::from([(p.name.clone(), bad.to_string())]);
                total += 1;
                match judge(&text, &path, &set) {
                    Ok(None) => refused_settings += 1,
                    Ok(Some(_)) => loaded += 1,
                    Err(what) => findings.push(Finding {
                        what,
                        case: format!("{} --set {}={bad}", path.display(), p.name),
                        source: text.clone(),
                    }),
                }
            }
        }
    }
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/soup.rhai");
    for n in 0..SOUPS {
        let seed = 900_000 + n as u64;
        let src = soup(&mut Rng::new(seed));
        let case = format!("soup seed {seed}");
        total += 1;
        match check_one(&src, &path, &case) {
            Ok(true) => refused.push((path.clone(), src, case)),
            Ok(false) => loaded += 1,
            Err(f) => findings.push(f),
        }
    }
    assert!(findings.is_empty(), "{}", report(&findings));
    assert!(refused_settings > 0, "no bad --set value was refused");
    (refused, loaded, total)
}

fn check_cli(path: &Path, source: &str) -> std::process::Output {
    let dir = tempfile::tempdir().expect("temporary folder");
    // The scenario's file name in a fresh folder (its reference files
    // are not there: a compare() then fails at its own line, still bad
    // input with a line).
    let file = dir.path().join(path.file_name().unwrap());
    std::fs::write(&file, source).expect("write the script");
    let out = Command::new(env!("CARGO_BIN_EXE_splashdown"))
        .args(["check", file.to_str().unwrap()])
        .output()
        .expect("start splashdown");
    // The error names the written file.
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    let place = format!("{}:", file.display());
    assert_eq!(
        out.status.code(),
        Some(2),
        "exit status {:?} for a broken script:\n{source}\nstderr:\n{err}",
        out.status
    );
    let line: Option<usize> = err
        .strip_prefix(&place)
        .and_then(|rest| rest.split(':').next())
        .and_then(|l| l.parse().ok());
    assert!(
        line.is_some_and(|l| (1..=line_count(source)).contains(&l)),
        "stderr does not start with {place}LINE (a line of the script):\n{err}\nscript:\n{source}"
    );
    assert!(err.contains("error:"), "no `error:`:\n{err}");
    out
}

#[test]
fn mutated_and_random_scripts_never_panic_and_name_a_line() {
    let start = std::time::Instant::now();
    let (refused, loaded, total) = run_bulk();
    eprintln!(
        "fuzz: {total} scripts, {} refused, {loaded} loaded, in {:.1} s",
        refused.len(),
        start.elapsed().as_secs_f64()
    );
    // The mutations are meant to break scripts: most must be refused,
    // and some still load (a mutation inside a comment, a harmless
    // duplicate): both paths are exercised.
    assert!(total >= 2000, "only {total} scripts");
    assert!(refused.len() > total / 2, "only {} refused", refused.len());
    assert!(loaded > 0, "no mutated script loaded");

    // A sample through the binary: every 1/20th of the refused ones.
    let step = (refused.len() / 20).max(1);
    for (path, src, case) in refused.iter().step_by(step).take(20) {
        eprintln!("cli: {case}");
        check_cli(path, src);
    }
}

/// The line (1-based) of byte offset `at` of `src`.
fn line_at(src: &str, at: usize) -> usize {
    src[..at].matches('\n').count() + 1
}

/// Loads a script as `stability` and `sweep` do: the scene, then each of
/// its cases and sweep variants with the parameters they set (a number in
/// a branch only a variant takes is evaluated only then).
fn load_with_plans(src: &str, path: &Path) -> Result<Scene, splashdown::InputError> {
    let scene = scene::load_source(src, path, &Overrides::new())?;
    let sets = scene.cases.iter().map(|c| c.set.clone()).chain(
        scene
            .sweep
            .iter()
            .flat_map(|sw| sw.variants.iter().map(|v| v.set.clone())),
    );
    for set in sets.collect::<Vec<_>>() {
        scene::load_source(src, path, &set)?;
    }
    Ok(scene)
}

/// NaN or an infinity in place of any number of any scenario is refused
/// (by the scene or by one of its cases or sweep variants), at the line of
/// that number: `0.0 / 0.0` and `1e308 * 10.0` are errors
/// where they are computed, whether the value would reach a scene
/// function or only a comparison.
#[test]
fn nan_or_infinity_in_place_of_any_number_is_refused_at_its_line() {
    let mut findings = Vec::new();
    let mut cases = 0;
    for (path, text) in scenarios() {
        let toks = tokens(&text);
        let mut offset = 0;
        for (i, (kind, tok)) in toks.iter().enumerate() {
            let at = offset;
            offset += tok.len();
            if *kind != Tok::Number {
                continue;
            }
            for bad in ["(0.0/0.0)", "(1e308*10.0)", "sqrt(-1.0)"] {
                let mut out = toks.clone();
                out[i] = (Tok::Number, bad);
                let src = join(&out);
                let line = line_at(&text, at);
                cases += 1;
                let case = format!("{}: {tok} -> {bad} at line {line}", path.display());
                match catch_unwind(AssertUnwindSafe(|| load_with_plans(&src, &path))) {
                    Err(_) => findings.push(format!("{case}: panicked")),
                    Ok(Ok(_)) => findings.push(format!("{case}: loaded")),
                    Ok(Err(e)) if e.line != Some(line) => {
                        findings.push(format!("{case}: refused at {:?}: {e}", e.line))
                    }
                    Ok(Err(e))
                        if !(e.message.contains("NaN") || e.message.contains("infinite")) =>
                    {
                        findings.push(format!("{case}: refused for another reason: {e}"))
                    }
                    Ok(Err(_)) => {}
                }
            }
        }
    }
    assert!(cases > 300, "only {cases} numbers replaced");
    assert!(
        findings.is_empty(),
        "{} of {cases} cases wrong:\n{}",
        findings.len(),
        findings[..findings.len().min(20)].join("\n")
    );
}
