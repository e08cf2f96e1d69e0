//! What a run measures: `probe`, `pressure_probe`, `surface_elevation`,
//! and `compare`, `compare_frequency` and `compare_wave_height` against
//! reference data and theory.

use super::args::{check_keys, choice, fail, line_of, num, text, RhaiResult, HINT};
use super::{with, Shared};
use crate::error::did_you_mean;
use crate::scene::{Comparison, Probe};
use rhai::{Dynamic, Engine, NativeCallContext};
use std::path::Path;

/// `probe(name)`.
pub(super) fn probe(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(name, move |ctx: NativeCallContext, name: Dynamic| -> RhaiResult<()> {
        let name = text(&ctx, &name, "probe", "name")?;
        let probe = match name.as_str() {
            "front" => Probe::Front,
            "column_height" => Probe::ColumnHeight,
            "penetration_depth" => Probe::PenetrationDepth,
            _ => {
                let known = ["front", "column_height", "penetration_depth"];
                let near = did_you_mean(&name, known);
                return fail(
                    &ctx,
                    format!(
                        "probe(): unknown probe \"{name}\"{near}; known: {}{HINT}for a pressure at a point use pressure_probe(name, x, y)",
                        known.join(", ")
                    ),
                );
            }
        };
        with(&s, |b| {
            b.probes.push(probe);
            b.lines.probes.push(line_of(&ctx));
        });
        Ok(())
    });
}

/// `pressure_probe(name, x, y)`.
pub(super) fn pressure_probe(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, name: Dynamic, x: Dynamic, y: Dynamic| -> RhaiResult<()> {
            let name = text(&ctx, &name, "pressure_probe", "name")?;
            let x = num(&ctx, &x, "pressure_probe", "x")?;
            let y = num(&ctx, &y, "pressure_probe", "y")?;
            with(&s, |b| {
                b.probes.push(Probe::Pressure { name, x, y });
                b.lines.probes.push(line_of(&ctx));
            });
            Ok(())
        },
    );
}

/// `surface_elevation(name, x)`.
pub(super) fn surface_elevation(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, name: Dynamic, x: Dynamic| -> RhaiResult<()> {
            let name = text(&ctx, &name, "surface_elevation", "name")?;
            let x = num(&ctx, &x, "surface_elevation", "x")?;
            with(&s, |b| {
                b.probes.push(Probe::SurfaceElevation { name, x });
                b.lines.probes.push(line_of(&ctx));
            });
            Ok(())
        },
    );
}

/// The keys `compare_frequency(#{...})` takes.
const FREQUENCY_KEYS: [&str; 5] = ["column", "quantity", "from", "theory_hz", "reference"];

/// `compare_frequency(#{ column, from, theory_hz, quantity, reference })`.
pub(super) fn compare_frequency(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let f = "compare_frequency";
            check_keys(&ctx, f, &spec, &FREQUENCY_KEYS)?;
            let need = |key: &str| {
                spec.get(key).ok_or_else(|| {
                    fail::<()>(&ctx, format!("{f}(): the key `{key}` is missing{HINT}e.g. compare_frequency(#{{ column: \"eta_left\", from: 2.4, theory_hz: 0.846 }})")).unwrap_err()
                })
            };
            let column = text(&ctx, need("column")?, f, "column")?;
            let from = num(&ctx, need("from")?, f, "from")?;
            let theory_hz = super::args::positive(&ctx, need("theory_hz")?, f, "theory_hz")?;
            let quantity = match spec.get("quantity") {
                Some(v) => text(&ctx, v, f, "quantity")?,
                None => "first_mode_frequency".into(),
            };
            let reference = match spec.get("reference") {
                Some(v) => text(&ctx, v, f, "reference")?,
                None => "linear theory".into(),
            };
            with(&s, |b| {
                b.frequency_checks.push(crate::scene::FrequencyCheck {
                    column,
                    quantity,
                    from,
                    theory_hz,
                    reference,
                    line: line_of(&ctx),
                })
            });
            Ok(())
        },
    );
}

/// The keys `compare_wave_height(#{...})` takes.
const WAVE_HEIGHT_KEYS: [&str; 6] = ["column", "quantity", "from", "to", "theory_m", "reference"];

/// `compare_wave_height(#{ column, from, to, theory_m, quantity, reference })`.
pub(super) fn compare_wave_height(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let f = "compare_wave_height";
            check_keys(&ctx, f, &spec, &WAVE_HEIGHT_KEYS)?;
            let need = |key: &str| {
                spec.get(key).ok_or_else(|| {
                    fail::<()>(&ctx, format!("{f}(): the key `{key}` is missing{HINT}e.g. compare_wave_height(#{{ column: \"eta_probe\", from: 3.0, to: 7.0, theory_m: 0.03 }})")).unwrap_err()
                })
            };
            let column = text(&ctx, need("column")?, f, "column")?;
            let from = num(&ctx, need("from")?, f, "from")?;
            let to = num(&ctx, need("to")?, f, "to")?;
            if to <= from {
                return fail(
                    &ctx,
                    format!("{f}(): the window from {from} s to {to} s is empty{HINT}give `to` after `from`, at least a wave period later"),
                );
            }
            let theory_m = super::args::positive(&ctx, need("theory_m")?, f, "theory_m")?;
            let optional = |key: &str, default: &str| -> RhaiResult<String> {
                spec.get(key)
                    .map_or(Ok(default.into()), |v| text(&ctx, v, f, key))
            };
            let quantity = optional("quantity", "wave_height")?;
            let reference = optional("reference", "linear theory")?;
            with(&s, |b| {
                b.wave_height_checks.push(crate::scene::WaveHeightCheck {
                    column,
                    quantity,
                    from,
                    to,
                    theory_m,
                    reference,
                    line: line_of(&ctx),
                })
            });
            Ok(())
        },
    );
}

/// `compare(spec)`, reference files read from the script's folder.
pub(super) fn compare(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    let dir = with(b, |b| b.dir.clone());
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let c = comparison(&ctx, &spec, &dir)?;
            with(&s, |b| b.comparisons.push(c));
            Ok(())
        },
    );
}

/// The keys `compare(#{...})` takes.
const COMPARE_KEYS: [&str; 14] = [
    "quantity",
    "file",
    "t_column",
    "t_scale",
    "t_offset",
    "value_column",
    "value_scale",
    "unit",
    "axes",
    "exclude",
    "name",
    "style",
    "t_label",
    "value_label",
];

fn comparison(ctx: &NativeCallContext, spec: &rhai::Map, dir: &Path) -> RhaiResult<Comparison> {
    check_keys(ctx, "compare", spec, &COMPARE_KEYS)?;
    let need = |key: &str| -> RhaiResult<String> {
        match spec.get(key) {
            Some(v) => text(ctx, v, "compare", key),
            None => fail(ctx, format!("compare(): the key `{key}` is missing")),
        }
    };
    let number = |key: &str, default: f64| -> RhaiResult<f64> {
        spec.get(key)
            .map_or(Ok(default), |v| num(ctx, v, "compare", key))
    };
    let axes = choice(ctx, "compare", spec, "axes", &["reference", "si"])?;
    let mut exclude = Vec::new();
    if let Some(v) = spec.get("exclude") {
        let Some(list) = v.read_lock::<rhai::Array>() else {
            return fail(
                ctx,
                "compare(): `exclude` must be a list of times of the file's t column".into(),
            );
        };
        for t in list.iter() {
            exclude.push(num(ctx, t, "compare", "exclude")?);
        }
    }
    let style = choice(ctx, "compare", spec, "style", &["markers", "line"])?;
    let optional = |key: &str| -> RhaiResult<Option<String>> {
        spec.get(key)
            .map(|v| text(ctx, v, "compare", key))
            .transpose()
    };
    Ok(Comparison {
        t_label: optional("t_label")?,
        value_label: optional("value_label")?,
        exclude,
        name: optional("name")?,
        line_style: style == "line",
        quantity: need("quantity")?,
        file: dir.join(need("file")?),
        t_column: need("t_column")?,
        t_scale: number("t_scale", 1.0)?,
        t_offset: number("t_offset", 0.0)?,
        value_column: need("value_column")?,
        value_scale: number("value_scale", 1.0)?,
        unit: match spec.get("unit") {
            Some(v) => text(ctx, v, "compare", "unit")?,
            None => "m".into(),
        },
        plot_reference_axes: axes == "reference",
        line: line_of(ctx),
    })
}
