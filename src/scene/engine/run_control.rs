//! When a run starts, ends and writes, how it advances, and the health
//! limits beyond one number: `run_until`, `time_origin`, `integrator`,
//! `snapshots` and `domain` (the
//! functions that set one positive number are in the table in `engine`).

use super::args::{check_keys, fail, line_of, num, register_corners, text, RhaiResult, HINT};
use super::{with, Shared};
use crate::error::did_you_mean;
use crate::integrator::Integrator;
use rhai::{Dynamic, Engine, NativeCallContext};

/// `run_until(t_end)`.
pub(super) fn run_until(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, t: Dynamic| -> RhaiResult<()> {
            let t = num(&ctx, &t, "run_until", "t_end")?;
            with(&s, |b| {
                b.t_end = Some(t);
                b.lines.run_until = Some(line_of(&ctx));
            });
            Ok(())
        },
    );
}

/// `time_origin(t0)`.
pub(super) fn time_origin(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, t: Dynamic| -> RhaiResult<()> {
            let t = num(&ctx, &t, "time_origin", "t0")?;
            with(&s, |b| b.time_origin = t);
            Ok(())
        },
    );
}

/// The integrator `name` with the options of `spec`.
fn integrator_named(
    ctx: &NativeCallContext,
    name: &str,
    spec: Option<&rhai::Map>,
) -> RhaiResult<Integrator> {
    let empty = rhai::Map::new();
    let spec = spec.unwrap_or(&empty);
    match name {
        "leapfrog" => {
            check_keys(ctx, "integrator", spec, &[])?;
            Ok(Integrator::Leapfrog)
        }
        "verlet" => {
            check_keys(ctx, "integrator", spec, &["euler_every"])?;
            let Some(v) = spec.get("euler_every") else {
                return Ok(Integrator::Verlet {
                    euler_every: Integrator::EULER_EVERY,
                });
            };
            match v.as_int() {
                Ok(n) if (1..=100_000).contains(&n) => Ok(Integrator::Verlet {
                    euler_every: n as u32,
                }),
                _ => fail(
                    ctx,
                    format!("integrator(): `euler_every` must be a whole number of steps from 1 to 100000, not {v}{HINT}{} (the default; DualSPHysics takes 40, which injects energy into still water here: docs/method.md eq. 1.7)", Integrator::EULER_EVERY),
                ),
            }
        }
        other => fail(
            ctx,
            format!(
                "integrator(): unknown integrator \"{other}\"{}; known: {}",
                did_you_mean(other, Integrator::NAMES),
                Integrator::NAMES.join(", ")
            ),
        ),
    }
}

/// `integrator(name)`, `integrator("verlet", #{ euler_every: n })`: how
/// the run advances (docs/method.md §1, eqs. 1.5 and 1.7).
pub(super) fn integrator(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, which: Dynamic| -> RhaiResult<()> {
            let which = text(&ctx, &which, "integrator", "name")?;
            let i = integrator_named(&ctx, &which, None)?;
            with(&s, |b| {
                b.integrator = i;
                b.lines.integrator = Some(line_of(&ctx));
            });
            Ok(())
        },
    );
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, which: Dynamic, spec: rhai::Map| -> RhaiResult<()> {
            let which = text(&ctx, &which, "integrator", "name")?;
            let i = integrator_named(&ctx, &which, Some(&spec))?;
            with(&s, |b| {
                b.integrator = i;
                b.lines.integrator = Some(line_of(&ctx));
            });
            Ok(())
        },
    );
}

/// `snapshots(times)`.
pub(super) fn snapshots(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, times: rhai::Array| -> RhaiResult<()> {
            let mut ts = Vec::with_capacity(times.len());
            for t in &times {
                ts.push(num(&ctx, t, "snapshots", "time")?);
            }
            let line = line_of(&ctx);
            with(&s, |b| {
                b.lines.snapshots.extend(ts.iter().map(|_| line));
                b.snapshots.extend(ts);
            });
            Ok(())
        },
    );
}

/// `domain(x0, y0, x1, y1)`.
pub(super) fn domain(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    register_corners(engine, name, move |ctx, d| {
        if d[2] <= d[0] || d[3] <= d[1] {
            return fail(ctx, "domain(): give x0 < x1 and y0 < y1".into());
        }
        with(&s, |b| b.health.domain = Some(d));
        Ok(())
    });
}
