//! The checks of a scene function's arguments: each error names the
//! function, the argument and the script line of the call.

use super::{with, Builder, Shared};
use crate::error::{did_you_mean, nearest};
use crate::scene::Line;
use rhai::{Dynamic, Engine, EvalAltResult, NativeCallContext};

pub(super) type RhaiResult<T> = Result<T, Box<EvalAltResult>>;

/// Separates a message from its hint inside a Rhai runtime error.
pub(super) const HINT: &str = "\nhint: ";

pub(super) fn fail<T>(ctx: &NativeCallContext, msg: String) -> RhaiResult<T> {
    Err(Box::new(EvalAltResult::ErrorRuntime(
        msg.into(),
        ctx.call_position(),
    )))
}

pub(super) fn line_of(ctx: &NativeCallContext) -> Line {
    ctx.call_position().line().unwrap_or(0)
}

/// A finite number from an INT or FLOAT argument.
pub(super) fn num(ctx: &NativeCallContext, v: &Dynamic, func: &str, arg: &str) -> RhaiResult<f64> {
    let x = if let Ok(x) = v.as_float() {
        x
    } else if let Ok(i) = v.as_int() {
        i as f64
    } else {
        return fail(
            ctx,
            format!(
                "{func}(): `{arg}` must be a number, not a {}",
                v.type_name()
            ),
        );
    };
    if !x.is_finite() {
        return fail(ctx, format!("{func}(): `{arg}` must be finite, got {x}"));
    }
    Ok(x)
}

/// The corners `(x0, y0)` and `(x1, y1)` of a rectangle, as
/// `[x0, y0, x1, y1]`.
pub(super) fn corners(
    ctx: &NativeCallContext,
    func: &str,
    c: [&Dynamic; 4],
) -> RhaiResult<[f64; 4]> {
    Ok([
        num(ctx, c[0], func, "x0")?,
        num(ctx, c[1], func, "y0")?,
        num(ctx, c[2], func, "x1")?,
        num(ctx, c[3], func, "y1")?,
    ])
}

/// Registers `name(x0, y0, x1, y1)`: `set` is given the corners as
/// `corners` reads them.
pub(super) fn register_corners(
    engine: &mut Engine,
    name: &'static str,
    set: impl Fn(&NativeCallContext, [f64; 4]) -> RhaiResult<()> + Send + Sync + 'static,
) {
    engine.register_fn(
        name,
        move |ctx: NativeCallContext,
              x0: Dynamic,
              y0: Dynamic,
              x1: Dynamic,
              y1: Dynamic|
              -> RhaiResult<()> {
            let c = corners(&ctx, name, [&x0, &y0, &x1, &y1])?;
            set(&ctx, c)
        },
    );
}

pub(super) fn positive(
    ctx: &NativeCallContext,
    v: &Dynamic,
    func: &str,
    arg: &str,
) -> RhaiResult<f64> {
    let x = num(ctx, v, func, arg)?;
    if x <= 0.0 {
        return fail(
            ctx,
            format!(
                "{func}(): `{arg}` must be positive, got {x}{HINT}give {func} a value above zero"
            ),
        );
    }
    Ok(x)
}

pub(super) fn text(
    ctx: &NativeCallContext,
    v: &Dynamic,
    func: &str,
    arg: &str,
) -> RhaiResult<String> {
    match v.clone().into_string() {
        Ok(s) => Ok(s),
        Err(t) => fail(
            ctx,
            format!("{func}(): `{arg}` must be a string, not a {t}"),
        ),
    }
}

/// Registers `name(value)`, a function that sets one positive number.
pub(super) fn register_positive(
    engine: &mut Engine,
    b: &Shared,
    name: &'static str,
    arg: &'static str,
    set: fn(&mut Builder, f64, Line),
) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, v: Dynamic| -> RhaiResult<()> {
            let v = positive(&ctx, &v, name, arg)?;
            with(&s, |b| set(b, v, line_of(&ctx)));
            Ok(())
        },
    );
}

pub(super) fn check_keys(
    ctx: &NativeCallContext,
    func: &str,
    spec: &rhai::Map,
    keys: &[&str],
) -> RhaiResult<()> {
    for key in spec.keys() {
        if !keys.contains(&key.as_str()) {
            let near = nearest(key, keys.iter().copied())
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            return fail(
                ctx,
                format!(
                    "{func}(): unknown key `{key}`{near}; keys: {}",
                    keys.join(", ")
                ),
            );
        }
    }
    Ok(())
}

/// The value of `key` in `spec`, one of `options` (the first by default).
pub(super) fn choice(
    ctx: &NativeCallContext,
    func: &str,
    spec: &rhai::Map,
    key: &str,
    options: &[&'static str],
) -> RhaiResult<&'static str> {
    let Some(v) = spec.get(key) else {
        return Ok(options[0]);
    };
    let value = text(ctx, v, func, key)?;
    match options.iter().find(|o| **o == value) {
        Some(o) => Ok(o),
        None => fail(
            ctx,
            format!(
                "{func}(): `{key}` must be one of \"{}\", not \"{value}\"{}",
                options.join("\", \""),
                did_you_mean(&value, options.iter().copied())
            ),
        ),
    }
}
