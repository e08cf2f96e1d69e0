//! `param(name, default)`, and parameter values written as `--set` gives
//! them (what `sweep` and `variant` set).

use super::args::{fail, line_of, RhaiResult, HINT};
use super::{with, Shared};
use crate::scene::params::{Overrides, Param, ParamValue};
use rhai::{Dynamic, Engine, NativeCallContext};

fn to_dynamic(v: &ParamValue) -> Dynamic {
    match v {
        ParamValue::Float(x) => Dynamic::from_float(*x),
        ParamValue::Int(x) => Dynamic::from_int(*x),
        ParamValue::Bool(x) => Dynamic::from_bool(*x),
        ParamValue::Text(x) => Dynamic::from(x.clone()),
    }
}

fn from_dynamic(ctx: &NativeCallContext, name: &str, v: &Dynamic) -> RhaiResult<ParamValue> {
    if let Ok(x) = v.as_float() {
        if !x.is_finite() {
            return fail(
                ctx,
                format!("param(\"{name}\", ...): the default must be finite, got {x}{HINT}a parameter is a number the scene uses; NaN and infinity are not"),
            );
        }
        Ok(ParamValue::Float(x))
    } else if let Ok(x) = v.as_int() {
        Ok(ParamValue::Int(x))
    } else if let Ok(x) = v.as_bool() {
        Ok(ParamValue::Bool(x))
    } else if v.is_string() {
        Ok(ParamValue::Text(
            v.clone().into_string().unwrap_or_default(),
        ))
    } else {
        fail(
            ctx,
            format!(
                "param(\"{name}\", ...): the default must be a number, an integer, a boolean or a string, not a {}",
                v.type_name()
            ),
        )
    }
}

/// `param(name, default)`: the value of a parameter, its default or what
/// `--set` gives.
pub(super) fn param(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, name: &str, default: Dynamic| -> RhaiResult<Dynamic> {
            let default = from_dynamic(&ctx, name, &default)?;
            let line = line_of(&ctx);
            with(&s, |b| {
                // Read again with the same default, a parameter gives the
                // same value; declared again with another default, one of
                // the two defaults would be silently ignored.
                if let Some(p) = b.params.iter().find(|p| p.name == name) {
                    if p.default != default {
                        return fail(
                            &ctx,
                            format!(
                                "param \"{name}\" is declared again with another default ({default}; line {} says {}){HINT}declare each parameter once, or give both the same default",
                                p.line, p.default
                            ),
                        );
                    }
                    return Ok(to_dynamic(&p.value));
                }
                let value = match b.overrides.get(name) {
                    Some(raw) => default.parse_like(raw).or_else(|e| {
                        fail(
                            &ctx,
                            format!(
                                "--set {name}={raw}: {e}; param \"{name}\" takes {} (default {default})",
                                default.type_name()
                            ),
                        )
                    })?,
                    None => default.clone(),
                };
                b.params.push(Param {
                    name: name.to_string(),
                    default,
                    value: value.clone(),
                    line,
                });
                Ok(to_dynamic(&value))
            })
        },
    );
}

/// A parameter value written as `--set` would give it.
pub(super) fn setting(
    ctx: &NativeCallContext,
    v: &Dynamic,
    func: &str,
    key: &str,
) -> RhaiResult<String> {
    if let Ok(x) = v.as_float() {
        Ok(format!("{x}"))
    } else if let Ok(x) = v.as_int() {
        Ok(format!("{x}"))
    } else if let Ok(x) = v.as_bool() {
        Ok(format!("{x}"))
    } else if v.is_string() {
        Ok(v.clone().into_string().unwrap_or_default())
    } else {
        fail(
            ctx,
            format!(
                "{func}(): `{key}` must be a number, a boolean or a string, not a {}",
                v.type_name()
            ),
        )
    }
}

/// The parameter settings of a map, `#{ dx: 0.01, model: "lans" }`.
pub(super) fn settings(
    ctx: &NativeCallContext,
    spec: &rhai::Map,
    func: &str,
) -> RhaiResult<Overrides> {
    let mut set = Overrides::new();
    for (k, v) in spec {
        set.insert(k.to_string(), setting(ctx, v, func, k)?);
    }
    Ok(set)
}
