//! What the sweep and stability jobs read: `sweep`, `expect`,
//! `expect_final`, `expect_max` and `variant`.

use super::args::{check_keys, fail, line_of, num, text, RhaiResult, HINT};
use super::param::{setting, settings};
use super::{with, Builder, Shared};
use crate::scene::params::Overrides;
use crate::scene::study::{BoundOf, Case, Expect, SeriesBound, Sweep, Variant};
use rhai::{Dynamic, Engine, NativeCallContext};

/// `sweep(#{ dx: [...], variants: [#{ label: "...", model: "lans", ... }] })`.
fn sweep_spec(ctx: &NativeCallContext, spec: &rhai::Map) -> RhaiResult<Sweep> {
    let mut sweep = Sweep {
        line: line_of(ctx),
        ..Sweep::default()
    };
    for (key, v) in spec {
        let Some(list) = v.clone().try_cast::<rhai::Array>() else {
            return fail(
                ctx,
                format!(
                    "sweep(): `{key}` must be a list, e.g. {key}: [0.02, 0.01], not a {}",
                    v.type_name()
                ),
            );
        };
        if list.is_empty() {
            return fail(ctx, format!("sweep(): the list `{key}` is empty"));
        }
        if key.as_str() == "variants" {
            for item in list {
                let Some(mut map) = item.clone().try_cast::<rhai::Map>() else {
                    return fail(
                        ctx,
                        format!(
                            "sweep(): each variant must be a map, e.g. #{{ label: \"ns\", model: \"ns\" }}, not a {}",
                            item.type_name()
                        ),
                    );
                };
                let label = match map.remove("label") {
                    Some(l) => text(ctx, &l, "sweep", "label")?,
                    None => String::new(),
                };
                let set = settings(ctx, &map, "sweep")?;
                let label = if label.is_empty() {
                    set.iter()
                        .map(|(k, v)| format!("{k}={v}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                } else {
                    label
                };
                if sweep.variants.iter().any(|o| o.label == label) {
                    return fail(
                        ctx,
                        format!("sweep(): two variants are labelled \"{label}\""),
                    );
                }
                sweep.variants.push(Variant { label, set });
            }
        } else {
            let values = list
                .iter()
                .map(|v| setting(ctx, v, "sweep", key))
                .collect::<RhaiResult<Vec<_>>>()?;
            sweep.axes.push((key.to_string(), values));
        }
    }
    if sweep.variants.is_empty() {
        sweep.variants.push(Variant {
            label: String::new(),
            set: Overrides::new(),
        });
    }
    Ok(sweep)
}

/// `expect("ok")`, `expect("unstable")`, `expect("unstable", "reason text")`.
fn expectation(
    ctx: &NativeCallContext,
    func: &str,
    verdict: &Dynamic,
    reason: Option<&Dynamic>,
) -> RhaiResult<Expect> {
    let verdict = text(ctx, verdict, func, "verdict")?;
    let unstable = match verdict.as_str() {
        "ok" => false,
        "unstable" => true,
        other => {
            return fail(
                ctx,
                format!("{func}(): the verdict must be \"ok\" or \"unstable\", not \"{other}\""),
            )
        }
    };
    let reason = match reason {
        None => None,
        Some(_) if !unstable => {
            return fail(
                ctx,
                format!("{func}(): a reason is given only with \"unstable\""),
            )
        }
        Some(r) => Some(text(ctx, r, func, "reason")?),
    };
    Ok(Expect {
        unstable,
        reason,
        line: line_of(ctx),
    })
}

/// The keys of `variant(#{...})`.
const CASE_KEYS: [&str; 4] = ["name", "set", "expect", "reason"];

fn case_spec(ctx: &NativeCallContext, spec: &rhai::Map) -> RhaiResult<Case> {
    check_keys(ctx, "variant", spec, &CASE_KEYS)?;
    let name = match spec.get("name") {
        Some(n) => text(ctx, n, "variant", "name")?,
        None => return fail(ctx, "variant(): give the case a `name`".into()),
    };
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return fail(
            ctx,
            format!("variant(): the name \"{name}\" must be letters, digits, _ or - (it names a folder)"),
        );
    }
    let set = match spec.get("set") {
        None => Overrides::new(),
        Some(v) => match v.clone().try_cast::<rhai::Map>() {
            Some(m) => settings(ctx, &m, "variant")?,
            None => {
                return fail(
                    ctx,
                    format!(
                        "variant(): `set` must be a map of parameters, not a {}",
                        v.type_name()
                    ),
                )
            }
        },
    };
    let verdict = spec
        .get("expect")
        .cloned()
        .unwrap_or_else(|| Dynamic::from("ok".to_string()));
    let expect = expectation(ctx, "variant", &verdict, spec.get("reason"))?;
    Ok(Case {
        name,
        set,
        expect,
        line: line_of(ctx),
    })
}

/// `sweep(spec)`.
pub(super) fn sweep(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let sweep = sweep_spec(&ctx, &spec)?;
            with(&s, |b| b.sweep = Some(sweep));
            Ok(())
        },
    );
}

/// `expect(verdict)`, `expect(verdict, reason)`.
pub(super) fn expect(engine: &mut Engine, b: &Shared, name: &'static str) {
    // A script's expect() and its variants' `expect` keys exclude each
    // other: with variants, a script-wide verdict would be ignored.
    let set_expect = |ctx: &NativeCallContext, b: &mut Builder, e: Expect| -> RhaiResult<()> {
        if let Some(c) = b.cases.first() {
            return fail(
                ctx,
                format!("expect(): this script has variant lines (\"{}\" first), and each variant carries its own verdict{HINT}move the verdict into the variants: variant(#{{ name, set, expect, reason }})", c.name),
            );
        }
        b.expect = e;
        b.expect_line = Some(line_of(ctx));
        Ok(())
    };
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, verdict: Dynamic| -> RhaiResult<()> {
            let e = expectation(&ctx, "expect", &verdict, None)?;
            with(&s, |b| set_expect(&ctx, b, e))
        },
    );
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, verdict: Dynamic, reason: Dynamic| -> RhaiResult<()> {
            let e = expectation(&ctx, "expect", &verdict, Some(&reason))?;
            with(&s, |b| set_expect(&ctx, b, e))
        },
    );
}

/// `expect_final(column, min, max)`.
pub(super) fn expect_final(engine: &mut Engine, b: &Shared, name: &'static str) {
    register_bound(engine, b, name, BoundOf::Final);
}

/// `expect_max(column, min, max)`.
pub(super) fn expect_max(engine: &mut Engine, b: &Shared, name: &'static str) {
    register_bound(engine, b, name, BoundOf::Max);
}

/// Registers `func(column, min, max)`, a bound on a series column.
fn register_bound(engine: &mut Engine, b: &Shared, func: &'static str, of: BoundOf) {
    let s = b.clone();
    engine.register_fn(
        func,
        move |ctx: NativeCallContext,
              column: Dynamic,
              min: Dynamic,
              max: Dynamic|
              -> RhaiResult<()> {
            let column = text(&ctx, &column, func, "column")?;
            let min = num(&ctx, &min, func, "min")?;
            let max = num(&ctx, &max, func, "max")?;
            if min > max {
                return fail(&ctx, format!("{func}(): min = {min} is above max = {max}"));
            }
            let line = line_of(&ctx);
            with(&s, |b| {
                b.series_bounds.push(SeriesBound {
                    column,
                    of,
                    min,
                    max,
                    line,
                })
            });
            Ok(())
        },
    );
}
/// `variant(spec)`.
pub(super) fn variant(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let c = case_spec(&ctx, &spec)?;
            with(&s, |b| {
                if let Some(line) = b.expect_line {
                    return fail(
                        &ctx,
                        format!("variant(): line {line} gives the script's verdict with expect(), and a script with variants gives each its own{HINT}drop that expect() and give each variant its `expect` (default \"ok\")"),
                    );
                }
                if b.cases.iter().any(|o| o.name == c.name) {
                    return fail(
                        &ctx,
                        format!("variant(): a second case named \"{}\"", c.name),
                    );
                }
                b.cases.push(c);
                Ok(())
            })
        },
    );
}
