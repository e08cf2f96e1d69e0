//! The fluid and its numerics: `kernel`, `viscosity`, `gravity`, `eos`
//! and `neighbour_skin` (`spacing`, `density` and `sound_speed` set one
//! positive number each; see the table in `engine`).

use super::args::{fail, num, text, RhaiResult, HINT};
use super::{with, Shared};
use crate::error::did_you_mean;
use crate::kernel::KernelKind;
use crate::physics::eos::Eos;
use rhai::{Dynamic, Engine, NativeCallContext};

/// `kernel(name)`, `kernel(name, h_over_dx)`.
pub(super) fn kernel(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    let set_kernel = move |ctx: &NativeCallContext, name: &Dynamic, ratio: f64| -> RhaiResult<()> {
        let name = text(ctx, name, "kernel", "name")?;
        let Some(kind) = KernelKind::from_name(&name) else {
            let near = did_you_mean(&name, KernelKind::NAMES);
            return fail(
                ctx,
                format!(
                    "kernel(): unknown kernel \"{name}\"{near}; known: {}",
                    KernelKind::NAMES.join(", ")
                ),
            );
        };
        if !(0.5..=4.0).contains(&ratio) {
            return fail(
                ctx,
                format!("kernel(): h_over_dx = {ratio} is outside 0.5 ... 4{HINT}use h/dx between 1 and 2"),
            );
        }
        with(&s, |b| b.kernel = Some((kind, ratio)));
        Ok(())
    };
    let k1 = set_kernel.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, name: Dynamic| -> RhaiResult<()> { k1(&ctx, &name, 1.2) },
    );
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, name: Dynamic, ratio: Dynamic| -> RhaiResult<()> {
            let ratio = num(&ctx, &ratio, "kernel", "h_over_dx")?;
            set_kernel(&ctx, &name, ratio)
        },
    );
}

/// `viscosity(mu)`.
pub(super) fn viscosity(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, mu: Dynamic| -> RhaiResult<()> {
            let mu = num(&ctx, &mu, "viscosity", "mu")?;
            if mu < 0.0 {
                return fail(
                    &ctx,
                    format!("viscosity(): mu must not be negative, got {mu}"),
                );
            }
            with(&s, |b| b.fluid.mu = mu);
            Ok(())
        },
    );
}

/// `gravity(gx, gy)`.
pub(super) fn gravity(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, gx: Dynamic, gy: Dynamic| -> RhaiResult<()> {
            let gx = num(&ctx, &gx, "gravity", "gx")?;
            let gy = num(&ctx, &gy, "gravity", "gy")?;
            with(&s, |b| b.fluid.gravity = [gx, gy]);
            Ok(())
        },
    );
}

/// `eos(name)`.
pub(super) fn eos(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, name: Dynamic| -> RhaiResult<()> {
            let name = text(&ctx, &name, "eos", "name")?;
            let Some(eos) = Eos::from_name(&name) else {
                return fail(
                    &ctx,
                    format!(
                        "eos(): unknown equation of state \"{name}\"{}; known: {}",
                        did_you_mean(&name, Eos::NAMES),
                        Eos::NAMES.join(", ")
                    ),
                );
            };
            with(&s, |b| b.fluid.eos = eos);
            Ok(())
        },
    );
}

/// `neighbour_skin(fraction)`.
pub(super) fn neighbour_skin(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, v: Dynamic| -> RhaiResult<()> {
            let v = num(&ctx, &v, "neighbour_skin", "fraction")?;
            if !(0.0..=2.0).contains(&v) {
                return fail(
                    &ctx,
                    format!("neighbour_skin(): the skin in smoothing lengths must be in [0, 2], got {v}{HINT}0.25 (the default) rebuilds the list every few steps; 0 rebuilds it every step"),
                );
            }
            with(&s, |b| b.skin_over_h = Some(v));
            Ok(())
        },
    );
}
