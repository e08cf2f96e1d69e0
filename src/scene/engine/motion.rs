//! Prescribed motion in the scene language: a body's `motion` key and
//! `tank_motion(#{...})` (see `crate::motion`).

use super::args::{check_keys, fail, line_of, RhaiResult, HINT};
use super::{with, Shared};
use crate::motion::{Function, Given, Path};
use rhai::{Dynamic, Engine, FnPtr, NativeCallContext};

const EXAMPLE: &str = "e.g. motion: #{ x: |t| 0.01 * sin(2.0 * t) } (displacement from the start, m) or #{ vx: |t| 0.5 } (velocity, m/s)";

/// One function of time: a Rhai function of t, or a number.
fn function(ctx: &NativeCallContext, func: &str, key: &str, v: &Dynamic) -> RhaiResult<Function> {
    if v.is_fnptr() {
        let f: FnPtr = v.clone().cast();
        return Ok(Function::Script {
            f,
            script: None,
            samples: Vec::new(),
        });
    }
    if let Ok(x) = v.as_float() {
        return Ok(Function::Constant(x));
    }
    if let Ok(i) = v.as_int() {
        return Ok(Function::Constant(i as f64));
    }
    fail(
        ctx,
        format!(
            "{func}(): `{key}` must be a function of time (|t| ...) or a number, not a {}{HINT}{EXAMPLE}",
            v.type_name()
        ),
    )
}

/// The path of a `motion` map: `x`/`vx`, `y`/`vy` and, where `turns`,
/// `angle`/`omega`.
pub(super) fn path(
    ctx: &NativeCallContext,
    func: &str,
    spec: &rhai::Map,
    turns: bool,
) -> RhaiResult<Path> {
    let keys: &[&str] = if turns {
        &["x", "y", "angle", "vx", "vy", "omega"]
    } else {
        &["x", "y", "vx", "vy"]
    };
    if !turns && (spec.contains_key("angle") || spec.contains_key("omega")) {
        return fail(
            ctx,
            format!("{func}(): the tank translates only; a turning tank is not supported{HINT}give `x`/`vx` and `y`/`vy`"),
        );
    }
    check_keys(ctx, func, spec, keys)?;
    let dof = |pos: &str, vel: &str| -> RhaiResult<Option<Given>> {
        match (spec.get(pos), spec.get(vel)) {
            (Some(_), Some(_)) => fail(
                ctx,
                format!(
                    "{func}(): give `{pos}` (the displacement) or `{vel}` (the velocity), not both"
                ),
            ),
            (Some(v), None) => Ok(Some(Given::Displacement(function(ctx, func, pos, v)?))),
            (None, Some(v)) => Ok(Some(Given::Velocity(function(ctx, func, vel, v)?))),
            (None, None) => Ok(None),
        }
    };
    let p = Path {
        x: dof("x", "vx")?,
        y: dof("y", "vy")?,
        angle: dof("angle", "omega")?,
    };
    if !p.translates() && !p.rotates() {
        return fail(
            ctx,
            format!("{func}(): the motion gives no degree of freedom{HINT}{EXAMPLE}"),
        );
    }
    Ok(p)
}

/// `tank_motion(#{ x: |t| ..., y: |t| ... })`: the tank's path.
pub(super) fn tank_motion(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let p = path(&ctx, "tank_motion", &spec, false)?;
            let line = line_of(&ctx);
            with(&s, |b| {
                if b.tank_motion.is_some() {
                    return fail(
                        &ctx,
                        "tank_motion(): the tank's motion is given twice".into(),
                    );
                }
                b.tank_motion = Some((p, line));
                Ok(())
            })
        },
    );
}
