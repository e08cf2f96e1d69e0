//! `report DIR`: one self-contained HTML page (`DIR/report.html`) for a
//! run's, a sweep's or a stability folder: the scene and its parameters,
//! the model and the terms that ran, the error and cost tables, the
//! convergence fits, the machine, and every plot, inlined as a base64
//! `data:` URI so that the page opens anywhere with no network and no
//! other file.

use crate::error::{Error, InputError};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Writes `dir/report.html` and returns its path.
pub fn write(dir: &Path) -> Result<PathBuf, Error> {
    let mut body = String::new();
    let title;
    if dir.join("sweep.csv").is_file() || dir.join("stability.csv").is_file() {
        let (md, kind) = if dir.join("sweep.md").is_file() {
            ("sweep.md", "Sweep")
        } else {
            ("stability.md", "Stability suite")
        };
        title = format!("{kind}: {}", dir.display());
        let path = dir.join(md);
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        body += &markdown(&text);
        images(dir, &mut body)?;
        let mut runs: Vec<PathBuf> = subfolders(dir)
            .into_iter()
            .filter(|d| d.join("summary.json").is_file())
            .collect();
        runs.sort();
        if let Some(first) = runs.first() {
            body += "<h2>Machine and program</h2>\n";
            body += &machine(&read_summary(first)?);
        }
        for run in runs {
            let name = run
                .file_name()
                .map_or(String::new(), |n| n.to_string_lossy().into_owned());
            let _ = writeln!(body, "<h2>Run {}</h2>", escape(&name));
            body += &run_section(&read_summary(&run)?);
            images(&run, &mut body)?;
        }
    } else if dir.join("summary.json").is_file() {
        let summary = read_summary(dir)?;
        title = format!("Run: {}", dir.display());
        body += &run_section(&summary);
        body += "<h2>Machine and program</h2>\n";
        body += &machine(&summary);
        images(dir, &mut body)?;
    } else {
        return Err(
            InputError::new(dir, "no sweep.csv, stability.csv or summary.json here")
                .hint("give a folder that `splashdown run`, `sweep` or `stability` wrote")
                .into(),
        );
    }
    let page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{t}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n{body}<script>\n{SCRIPT}</script>\n</body>\n</html>\n",
        t = escape(&title)
    );
    let path = dir.join("report.html");
    std::fs::write(&path, page).map_err(|e| Error::io(&path, e))?;
    Ok(path)
}

const STYLE: &str = "body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; }\n\
table { border-collapse: collapse; margin: 1em 0; display: block; overflow-x: auto; }\n\
td, th { border: 1px solid #ccc; padding: 2px 6px; text-align: left; }\n\
img { max-width: 100%; display: block; margin: 1em 0; }\n\
code { background: #f4f4f4; }\n";

/// Records on `<body data-images="loaded/total">` how many images loaded,
/// for a browser test to read.
const SCRIPT: &str = "window.addEventListener('load', function () {\n\
  var all = Array.from(document.images);\n\
  var ok = all.filter(function (i) { return i.complete && i.naturalWidth > 0; });\n\
  document.body.dataset.images = ok.length + '/' + all.length;\n\
});\n";

fn read_summary(dir: &Path) -> Result<serde_json::Value, Error> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    serde_json::from_str(&text)
        .map_err(|e| InputError::new(&path, format!("not a splashdown summary: {e}")).into())
}

fn subfolders(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .map(|e| e.path())
                .filter(|p| p.is_dir())
                .collect()
        })
        .unwrap_or_default()
}

/// Every PNG of `dir` (not below it), sorted by name, as `<img>` with a
/// caption.
fn images(dir: &Path, out: &mut String) -> Result<(), Error> {
    let mut pngs: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "png"))
        .collect();
    pngs.sort();
    for png in pngs {
        let bytes = std::fs::read(&png).map_err(|e| Error::io(&png, e))?;
        let name = png
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned());
        let _ = writeln!(
            out,
            "<figure><img alt=\"{n}\" src=\"data:image/png;base64,{}\"><figcaption>{n}</figcaption></figure>",
            base64(&bytes),
            n = escape(&name)
        );
    }
    Ok(())
}

/// A run's scene, parameters, model and terms, errors and cost.
fn run_section(s: &serde_json::Value) -> String {
    let text = |v: &serde_json::Value| match v {
        serde_json::Value::String(t) => t.clone(),
        serde_json::Value::Null => "—".into(),
        other => other.to_string(),
    };
    let mut h = String::new();
    let rows = [
        ("scene", text(&s["scene"])),
        ("scene file", text(&s["scene_file"])),
        ("status", text(&s["status"])),
        ("reason", text(&s["reason"])),
        ("model", text(&s["model"])),
        ("boundary", text(&s["boundary"])),
        (
            "kernel, dx, h",
            format!(
                "{}, {} m, {} m",
                text(&s["kernel"]),
                text(&s["dx"]),
                text(&s["h"])
            ),
        ),
        (
            "terms",
            s["terms"].as_array().map_or(String::new(), |t| {
                t.iter().map(text).collect::<Vec<_>>().join(", ")
            }),
        ),
        ("steps", text(&s["steps"])),
        ("simulated (s)", text(&s["simulated_seconds"])),
        ("wall (s)", text(&s["wall_seconds"])),
        ("particles", text(&s["particles"])),
        ("particle-steps/s", text(&s["particle_steps_per_second"])),
    ];
    h += &table(
        &["", ""],
        rows.iter().map(|(k, v)| vec![k.to_string(), v.clone()]),
    );
    if let Some(params) = s["params"].as_object() {
        h += "<h3>Parameters</h3>\n";
        h += &table(
            &["parameter", "value"],
            params.iter().map(|(k, v)| vec![k.clone(), text(v)]),
        );
    }
    if let Some(errors) = s["errors"].as_array().filter(|e| !e.is_empty()) {
        h += "<h3>Errors against the reference data</h3>\n";
        h += &table(
            &["reference", "quantity", "metric", "value", "unit", "points"],
            errors.iter().map(|e| {
                ["reference", "quantity", "metric", "value", "unit", "points"]
                    .iter()
                    .map(|k| text(&e[*k]))
                    .collect()
            }),
        );
    }
    if let Some(split) = s["time_split_seconds"].as_object() {
        h += "<h3>Where the wall time went (s)</h3>\n";
        h += &table(
            &["part", "seconds"],
            split.iter().map(|(k, v)| vec![k.clone(), text(v)]),
        );
    }
    h
}

/// The machine and the program of a run (its provenance).
fn machine(s: &serde_json::Value) -> String {
    let p = &s["provenance"];
    let keys = [
        "version",
        "commit",
        "cores",
        "threads",
        "instruction_set",
        "passes_path",
        "pair_sums",
        "scene_fingerprint",
        "rerun",
    ];
    table(
        &["", ""],
        keys.iter().map(|k| {
            vec![
                k.replace('_', " "),
                match &p[*k] {
                    serde_json::Value::String(t) => t.clone(),
                    serde_json::Value::Null => "—".into(),
                    other => other.to_string(),
                },
            ]
        }),
    )
}

fn table(header: &[&str], rows: impl Iterator<Item = Vec<String>>) -> String {
    let mut h = String::from("<table>\n");
    if header.iter().any(|c| !c.is_empty()) {
        h += "<tr>";
        for c in header {
            let _ = write!(h, "<th>{}</th>", escape(c));
        }
        h += "</tr>\n";
    }
    for r in rows {
        h += "<tr>";
        for c in r {
            let _ = write!(h, "<td>{}</td>", escape(&c));
        }
        h += "</tr>\n";
    }
    h + "</table>\n"
}

/// The Markdown the harness writes (headings, paragraphs, lists, pipe
/// tables, `code`) as HTML.
fn markdown(text: &str) -> String {
    let mut h = String::new();
    let mut in_table = false;
    let mut in_list = false;
    for line in text.lines() {
        let t = line.trim();
        if in_table && !t.starts_with('|') {
            h += "</table>\n";
            in_table = false;
        }
        if in_list && !t.starts_with("- ") {
            h += "</ul>\n";
            in_list = false;
        }
        if let Some(cells) = t.strip_prefix('|') {
            let cells: Vec<&str> = cells
                .trim_end_matches('|')
                .split('|')
                .map(str::trim)
                .collect();
            if cells.iter().all(|c| c.chars().all(|ch| ch == '-')) {
                continue;
            }
            let tag = if in_table { "td" } else { "th" };
            if !in_table {
                h += "<table>\n";
                in_table = true;
            }
            h += "<tr>";
            for c in cells {
                let _ = write!(h, "<{tag}>{}</{tag}>", inline(c));
            }
            h += "</tr>\n";
        } else if let Some(item) = t.strip_prefix("- ") {
            if !in_list {
                h += "<ul>\n";
                in_list = true;
            }
            let _ = writeln!(h, "<li>{}</li>", inline(item));
        } else if let Some(rest) = t.strip_prefix("## ") {
            let _ = writeln!(h, "<h2>{}</h2>", inline(rest));
        } else if let Some(rest) = t.strip_prefix("# ") {
            let _ = writeln!(h, "<h2>{}</h2>", inline(rest));
        } else if !t.is_empty() {
            let _ = writeln!(h, "<p>{}</p>", inline(t));
        }
    }
    if in_table {
        h += "</table>\n";
    }
    if in_list {
        h += "</ul>\n";
    }
    h
}

/// Escapes the text, `code` as <code>, **bold** as <b>.
fn inline(text: &str) -> String {
    let mut h = String::new();
    let (mut code, mut bold) = (false, false);
    let mut rest = escape(text);
    while let Some(i) = rest.find(['`', '*']) {
        h += &rest[..i];
        if rest[i..].starts_with('`') {
            h += if code { "</code>" } else { "<code>" };
            code = !code;
            rest = rest[i + 1..].to_string();
        } else if rest[i..].starts_with("**") {
            h += if bold { "</b>" } else { "<b>" };
            bold = !bold;
            rest = rest[i + 2..].to_string();
        } else {
            h += "*";
            rest = rest[i + 1..].to_string();
        }
    }
    h += &rest;
    if code {
        h += "</code>";
    }
    if bold {
        h += "</b>";
    }
    h
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Standard base64 (RFC 4648, with padding).
pub fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ABC[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_is_rfc_4648() {
        // The test vectors of RFC 4648, section 10.
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded);
        }
    }

    #[test]
    fn markdown_tables_and_code_become_html() {
        let h = markdown("# T\n\n| a | `b` |\n|---|---|\n| 1 <2 | **3** |\n\n- x\n");
        assert!(h.contains("<h2>T</h2>"), "{h}");
        assert!(
            h.contains("<tr><th>a</th><th><code>b</code></th></tr>"),
            "{h}"
        );
        assert!(
            h.contains("<tr><td>1 &lt;2</td><td><b>3</b></td></tr>"),
            "{h}"
        );
        assert!(h.contains("<ul>\n<li>x</li>\n</ul>"), "{h}");
    }
}
