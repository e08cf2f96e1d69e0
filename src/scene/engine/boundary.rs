//! `boundary(name)`, `boundary(name, options)`: the boundary model of the
//! tank and of every body without its own (docs/method.md §3, §8; see
//! `crate::boundary`), whether the tank's faces are impermeable on the
//! fluid's velocity (eq. 8.10), and the model named by a body's `boundary`
//! key.

use super::args::{check_keys, choice, fail, text, RhaiResult, HINT};
use super::{with, Shared};
use crate::boundary::{Model, Slip};
use crate::error::did_you_mean;
use rhai::{Dynamic, Engine, NativeCallContext};

/// The keys `boundary(name, #{...})` takes.
const KEYS: [&str; 2] = ["slip", "no_penetration"];

/// The model called `name` (in `func`'s errors), with the options `spec`.
pub(super) fn model_named(
    ctx: &NativeCallContext,
    func: &str,
    name: &str,
    spec: Option<&rhai::Map>,
) -> RhaiResult<Model> {
    let slip = match spec {
        Some(spec) if spec.contains_key("slip") => {
            if name != "adami" {
                return fail(
                    ctx,
                    format!("{func}(\"{name}\", ...): only \"adami\" takes `slip`{HINT}leave `slip` out, or write {func}(\"adami\", #{{ slip: \"free_slip\" }})"),
                );
            }
            Slip::from_name(choice(ctx, func, spec, "slip", &Slip::NAMES)?)
        }
        _ => None,
    };
    match Model::from_name(name, slip) {
        Some(m) => Ok(m),
        None => fail(
            ctx,
            format!(
                "{func}(): unknown boundary model \"{name}\"{}; known: \"dbc\" (dynamic boundary particles, the seed's), \"adami\" (Adami et al. 2012), \"mdbc\" (English et al. 2022)",
                did_you_mean(name, Model::NAMES)
            ),
        ),
    }
}

/// Whether `spec` makes the tank's faces impermeable (`no_penetration`,
/// eq. 8.10), if it says.
fn no_penetration(ctx: &NativeCallContext, spec: &rhai::Map) -> RhaiResult<Option<bool>> {
    check_keys(ctx, "boundary", spec, &KEYS)?;
    match spec.get("no_penetration") {
        None => Ok(None),
        Some(v) => match v.as_bool() {
            Ok(x) => Ok(Some(x)),
            Err(t) => fail(
                ctx,
                format!("boundary(): `no_penetration` must be true or false, not a {t}"),
            ),
        },
    }
}

/// `boundary(name)`, `boundary(name, #{ slip: "no_slip" | "free_slip",
/// no_penetration: true | false })`.
pub(super) fn boundary(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, model: Dynamic| -> RhaiResult<()> {
            let model_name = text(&ctx, &model, "boundary", "name")?;
            let m = model_named(&ctx, "boundary", &model_name, None)?;
            with(&s, |b| {
                b.boundary = Some(m);
                b.no_penetration = None;
                b.lines.boundary = Some(super::args::line_of(&ctx));
            });
            Ok(())
        },
    );
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, model: Dynamic, spec: rhai::Map| -> RhaiResult<()> {
            let model_name = text(&ctx, &model, "boundary", "name")?;
            let hold = no_penetration(&ctx, &spec)?;
            let m = model_named(&ctx, "boundary", &model_name, Some(&spec))?;
            with(&s, |b| {
                b.boundary = Some(m);
                b.no_penetration = hold;
                b.lines.boundary = Some(super::args::line_of(&ctx));
            });
            Ok(())
        },
    );
}
