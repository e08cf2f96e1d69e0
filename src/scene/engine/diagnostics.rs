//! What an error says beyond Rhai's words: "did you mean" suggestions for
//! misspelt keywords, variables and functions, and the error's place.

use super::args::HINT;
use super::FUNCTIONS;
use crate::error::{edit_distance, nearest, InputError};
use crate::scene::Line;
use rhai::EvalAltResult;
use std::path::Path;

/// The keywords of Rhai a scene script may use (for suggestions).
const KEYWORDS: [&str; 20] = [
    "let", "const", "if", "else", "while", "loop", "for", "in", "do", "until", "return", "break",
    "continue", "switch", "fn", "true", "false", "throw", "try", "catch",
];

/// Rhai's own functions a scene is likely to call (for suggestions).
const BUILTINS: [&str; 20] = [
    "sqrt", "abs", "sin", "cos", "tan", "asin", "acos", "atan", "exp", "ln", "log", "floor",
    "ceiling", "round", "min", "max", "to_float", "to_int", "PI", "print",
];

/// An identifier of a script: its name, line, and whether a `(` follows
/// it (a call) or a `:` (a map key).
struct Word<'a> {
    name: &'a str,
    line: Line,
    call: bool,
    key: bool,
    /// Byte offset just past the word.
    end: usize,
}

/// The identifiers of a script, outside comments and string literals.
fn words(source: &str) -> Vec<Word<'_>> {
    let bytes = source.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut line) = (0, 1);
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'\n' {
            line += 1;
            i += 1;
        } else if bytes[i..].starts_with(b"//") {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if bytes[i..].starts_with(b"/*") {
            i += 2;
            while i < bytes.len() && !bytes[i..].starts_with(b"*/") {
                line += (bytes[i] == b'\n') as usize;
                i += 1;
            }
            i += 2;
        } else if c == b'"' || c == b'`' || c == b'\'' {
            i += 1;
            while i < bytes.len() && bytes[i] != c {
                line += (bytes[i] == b'\n') as usize;
                i += if bytes[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let mut j = i;
            while j < bytes.len() && (bytes[j] == b' ' || bytes[j] == b'\t') {
                j += 1;
            }
            out.push(Word {
                name: &source[start..i],
                line,
                call: bytes.get(j) == Some(&b'('),
                key: bytes.get(j) == Some(&b':') && bytes.get(j + 1) != Some(&b':'),
                end: i,
            });
        } else if c.is_ascii_digit() {
            // A number, with its exponent: `1e9` is not the word `e9`.
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'.') {
                i += 1;
            }
        } else {
            i += 1;
        }
    }
    out
}

/// The variables a script declares (`let`, `const`, `for` and function
/// parameters), each with the line of its first declaration.
fn declared_variables<'a>(source: &str, words: &[Word<'a>]) -> Vec<(&'a str, Line)> {
    let mut vars: Vec<(&str, Line)> = Vec::new();
    let mut add = |w: &Word<'a>| {
        if !KEYWORDS.contains(&w.name) && !vars.iter().any(|(n, _)| *n == w.name) {
            vars.push((w.name, w.line));
        }
    };
    for (k, w) in words.iter().enumerate() {
        match w.name {
            "let" | "const" => {
                if let Some(next) = words.get(k + 1) {
                    add(next);
                }
            }
            // `for x in ...`, `for (x, i) in ...`.
            "for" => words[k + 1..]
                .iter()
                .take(2)
                .take_while(|v| v.name != "in" && v.line == w.line)
                .for_each(&mut add),
            // `fn name(a, b)`: the words before the first `)` after the name.
            "fn" => {
                if let Some(name) = words.get(k + 1) {
                    let close = source[name.end..].find(')').map_or(0, |i| name.end + i);
                    words[k + 2..]
                        .iter()
                        .take_while(|v| v.end <= close)
                        .for_each(&mut add);
                }
            }
            _ => {}
        }
    }
    vars
}

/// The keyword `word` is likely a misspelling of: one letter added, left
/// out or two neighbours swapped (`lett`, `le`, `fi`, `retrun`), or, in a
/// keyword of four letters or more, one letter changed (`whilr`). A
/// changed letter in a short keyword is too likely another word: `dx` is
/// no misspelt `do`, nor `set` a misspelt `let`.
fn near_keyword(word: &str) -> Option<&'static str> {
    if word.len() < 2 || KEYWORDS.contains(&word) {
        return None;
    }
    KEYWORDS.iter().copied().find(|k| {
        edit_distance(word, k) <= 1
            && (k.len() >= 4 || word.len() != k.len() || {
                let (mut a, mut b): (Vec<char>, Vec<char>) =
                    (word.chars().collect(), k.chars().collect());
                a.sort_unstable();
                b.sort_unstable();
                a == b
            })
    })
}

/// The declared variable `name` is likely a misspelling of: within one
/// edit for a name of up to four letters, two for a longer one (`dxx`,
/// `tend`, `body_densty`); never one single letter for another.
fn near_variable<'a>(name: &str, vars: &[(&'a str, Line)]) -> Option<&'a str> {
    let limit = if name.chars().count() <= 4 { 1 } else { 2 };
    vars.iter()
        .map(|(v, _)| (edit_distance(name, v), *v))
        .filter(|(d, v)| *d <= limit && (v.len() > 1 || name.len() > 1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

/// A Rhai function signature in the scene language's words: `&str |
/// ImmutableString | String` is a string.
fn plain_signature(sig: &str) -> String {
    sig.replace("&str | ImmutableString | String", "string")
        .replace("f64", "number")
        .replace("i64", "integer")
}

/// A hint for a syntax error at `line`: a word there that is no variable,
/// function or keyword but one letter from a keyword.
pub(super) fn syntax_hint(source: &str, line: Line) -> Option<String> {
    let words = words(source);
    let vars = declared_variables(source, &words);
    let known = |w: &str| {
        vars.iter().any(|(n, _)| *n == w) || FUNCTIONS.contains(&w) || BUILTINS.contains(&w)
    };
    words
        .iter()
        .filter(|w| w.line == line && !w.key && !known(w.name))
        .find_map(|w| {
            let k = near_keyword(w.name)?;
            // `sin(` is a call, not a misspelt `in`; `fi (x > 1)` may be `if`.
            let callable = ["if", "while", "switch", "return", "for", "fn"];
            (!w.call || callable.contains(&k)).then_some((w.name, k))
        })
        .map(|(w, k)| format!("`{w}` is not a keyword: did you mean `{k}`?"))
}

/// A hint for a variable the script uses but never declared.
fn variable_hint(source: &str, name: &str, line: Option<Line>) -> Option<String> {
    let words = words(source);
    let vars = declared_variables(source, &words);
    if let Some((_, at)) = vars.iter().find(|(n, _)| *n == name) {
        if line.is_some_and(|l| l < *at) {
            return Some(format!(
                "`{name}` is declared later, at line {at}: declare it before its first use"
            ));
        }
        return Some(format!(
            "`{name}` is declared at line {at}, inside a block (between {{ and }}) that has ended: declare it before the block"
        ));
    }
    if let Some(n) = near_variable(name, &vars) {
        return Some(format!("did you mean `{n}`?"));
    }
    if let Some(k) = near_keyword(name) {
        return Some(format!("`{name}` is not a keyword: did you mean `{k}`?"));
    }
    if FUNCTIONS.contains(&name) || BUILTINS.contains(&name) {
        return Some(format!("`{name}` is a function: call it, e.g. {name}(...)"));
    }
    let known = |v: &str| format!("declare it with `let {name} = ...;` (variables: {v})");
    let list: Vec<&str> = vars.iter().map(|(n, _)| *n).collect();
    Some(if list.is_empty() {
        format!("declare it with `let {name} = ...;` before its use")
    } else {
        known(&list.join(", "))
    })
}

/// Turns a Rhai error into an `InputError` at the innermost script position.
pub(super) fn script_error(file: &Path, source: &str, err: &EvalAltResult) -> InputError {
    let mut e = err;
    let mut pos = e.position();
    while let EvalAltResult::ErrorInFunctionCall(_, _, inner, p) = e {
        if !p.is_none() {
            pos = *p;
        }
        e = inner;
        if !e.position().is_none() {
            pos = e.position();
        }
    }
    let (message, hint) = match e {
        EvalAltResult::ErrorRuntime(msg, _) => {
            let msg = msg.to_string();
            match msg.split_once(HINT) {
                Some((m, h)) => (m.to_string(), Some(h.to_string())),
                None => (msg, None),
            }
        }
        EvalAltResult::ErrorFunctionNotFound(sig, _)
            if !sig.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') =>
        {
            // An operator on values it does not take: `"a" * 2.0`, `[] - 1`.
            let sig = plain_signature(sig);
            let op = sig.split(' ').next().unwrap_or(&sig);
            (
                format!("the operator `{op}` does not apply to these values: `{sig}`"),
                Some("arithmetic takes numbers; check for a string, array, map or () where a number should be".into()),
            )
        }
        EvalAltResult::ErrorFunctionNotFound(sig, _) => {
            let name = sig.split(' ').next().unwrap_or(sig);
            let name = name.split('(').next().unwrap_or(name);
            let sig = plain_signature(sig);
            if FUNCTIONS.contains(&name) || BUILTINS.contains(&name) {
                (
                    format!("unknown function `{sig}`"),
                    Some(format!(
                        "{name} exists but not with these arguments ({sig}); see docs/scenes.md"
                    )),
                )
            } else {
                let hint = nearest(name, FUNCTIONS)
                    .or_else(|| nearest(name, BUILTINS))
                    .or_else(|| near_keyword(name))
                    .map(|n| format!("did you mean `{n}`?"));
                (format!("unknown function `{sig}`"), hint)
            }
        }
        EvalAltResult::ErrorTooManyOperations(_) => (
            "the script runs too long (the scene language allows 20 million operations)".into(),
            Some("an endless loop? check the condition of each `while` and `loop`".into()),
        ),
        EvalAltResult::ErrorStackOverflow(_) => (
            "the script's functions call each other too deep (64 levels at most)".into(),
            Some("a function that calls itself needs a case that stops".into()),
        ),
        EvalAltResult::ErrorVariableNotFound(name, _) => (
            format!("unknown variable `{name}`"),
            variable_hint(source, name, pos.line()),
        ),
        other => (strip_position(&other.to_string()), None),
    };
    let mut out = InputError::new(file, message).at(pos.line(), pos.position());
    out.hint = hint;
    out
}

/// An error placed on a line of `source`: an error past the last line
/// (the end of the script) is put on the last line, one with no place on
/// line 1.
pub(super) fn within(mut err: InputError, source: &str) -> InputError {
    let last = source.lines().count().max(1);
    match err.line {
        Some(l) if (1..=last).contains(&l) => {}
        Some(l) if l > last => {
            err.line = Some(last);
            err.column = None;
        }
        _ => {
            err.line = Some(1);
            err.column = None;
        }
    }
    err
}

pub(super) fn strip_position(s: &str) -> String {
    match s.rfind(" (line ") {
        Some(i) => s[..i].to_string(),
        None => s.to_string(),
    }
}
