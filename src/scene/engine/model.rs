//! `model`, `density_diffusion`, `artificial_viscosity` and `xsph`: the
//! equations a scene solves (see `crate::model`; `artificial_viscosity`
//! sets one positive number, see the table in `engine`).

use super::args::{check_keys, choice, fail, positive, text, RhaiResult, HINT};
use super::{with, Shared};
use crate::error::did_you_mean;
use crate::model::{Advect, DensityDiffusion, DiffusionScheme, Lans, LansForm};
use rhai::{Dynamic, Engine, NativeCallContext};

/// The keys `model("lans", #{...})` takes.
const LANS_KEYS: [&str; 3] = ["form", "advect", "shepard"];

/// The LANS options of `model("lans", #{...})`; the seed's reading by default.
fn lans_options(ctx: &NativeCallContext, spec: &rhai::Map) -> RhaiResult<Lans> {
    check_keys(ctx, "model", spec, &LANS_KEYS)?;
    let form = choice(ctx, "model", spec, "form", &LansForm::NAMES)?;
    let advect = choice(ctx, "model", spec, "advect", &Advect::NAMES)?;
    let shepard = match spec.get("shepard") {
        None => false,
        Some(v) => match v.as_bool() {
            Ok(x) => x,
            Err(t) => {
                return fail(
                    ctx,
                    format!("model(): `shepard` must be true or false, not a {t}"),
                )
            }
        },
    };
    Ok(Lans {
        form: LansForm::from_name(form).unwrap_or(LansForm::Paper),
        advect: Advect::from_name(advect).unwrap_or(Advect::U),
        shepard,
    })
}

/// `model(name)`, `model(name, options)`.
pub(super) fn model(engine: &mut Engine, b: &Shared, name: &'static str) {
    let set_model = |ctx: &NativeCallContext, name: &Dynamic, spec: Option<&rhai::Map>| {
        let name = text(ctx, name, "model", "name")?;
        match (name.as_str(), spec) {
            ("ns", None) => Ok(None),
            ("ns", Some(_)) => fail(
                ctx,
                format!("model(\"ns\", ...): options belong to \"lans\"{HINT}write model(\"ns\") or model(\"lans\", #{{ form: \"paper\" }})"),
            ),
            ("lans", None) => Ok(Some(Lans::default())),
            ("lans", Some(spec)) => lans_options(ctx, spec).map(Some),
            (other, _) => {
                let near = did_you_mean(other, ["ns", "lans"]);
                fail(
                    ctx,
                    format!("model(): unknown model \"{other}\"{near}; known: \"ns\" (eq. 7), \"lans\" (eq. 7 + eq. 17)"),
                )
            }
        }
    };
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, name: Dynamic| -> RhaiResult<()> {
            let lans = set_model(&ctx, &name, None)?;
            with(&s, |b| b.model.lans = lans);
            Ok(())
        },
    );
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, name: Dynamic, spec: rhai::Map| -> RhaiResult<()> {
            let lans = set_model(&ctx, &name, Some(&spec))?;
            with(&s, |b| b.model.lans = lans);
            Ok(())
        },
    );
}

/// `density_diffusion(scheme)`, `density_diffusion(scheme, delta)`.
pub(super) fn density_diffusion(engine: &mut Engine, b: &Shared, name: &'static str) {
    let set_diffusion = |ctx: &NativeCallContext, scheme: &Dynamic, delta: f64| {
        let name = text(ctx, scheme, "density_diffusion", "scheme")?;
        let Some(scheme) = DiffusionScheme::from_name(&name) else {
            return fail(
                ctx,
                format!(
                    "density_diffusion(): unknown scheme \"{name}\"{}; known: {}",
                    did_you_mean(&name, DiffusionScheme::NAMES),
                    DiffusionScheme::NAMES.join(", ")
                ),
            );
        };
        Ok(DensityDiffusion { scheme, delta })
    };
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, scheme: Dynamic| -> RhaiResult<()> {
            let d = set_diffusion(&ctx, &scheme, 0.1)?;
            with(&s, |b| b.model.density_diffusion = Some(d));
            Ok(())
        },
    );
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, scheme: Dynamic, delta: Dynamic| -> RhaiResult<()> {
            let delta = positive(&ctx, &delta, "density_diffusion", "delta")?;
            let d = set_diffusion(&ctx, &scheme, delta)?;
            with(&s, |b| b.model.density_diffusion = Some(d));
            Ok(())
        },
    );
}

/// `xsph(epsilon)`.
pub(super) fn xsph(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, eps: Dynamic| -> RhaiResult<()> {
            let eps = positive(&ctx, &eps, "xsph", "epsilon")?;
            if eps > 1.0 {
                return fail(
                    &ctx,
                    format!("xsph(): `epsilon` must be at most 1, got {eps}{HINT}0.5 is usual"),
                );
            }
            with(&s, |b| b.model.xsph = Some(eps));
            Ok(())
        },
    );
}
