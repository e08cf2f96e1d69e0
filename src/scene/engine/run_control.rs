//! When a run starts, ends and writes, and the health limits beyond one
//! number: `run_until`, `time_origin`, `snapshots` and `domain` (the
//! functions that set one positive number are in the table in `engine`).

use super::args::{fail, line_of, num, register_corners, RhaiResult};
use super::{with, Shared};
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
