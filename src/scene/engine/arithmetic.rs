//! Arithmetic that refuses to make NaN or infinity.

use super::args::{fail, RhaiResult, HINT};
use rhai::{Engine, NativeCallContext};

/// `x`, the value of `expr`, if it is finite; else an error at the
/// expression.
fn finite(ctx: &NativeCallContext, expr: impl FnOnce() -> String, x: f64) -> RhaiResult<f64> {
    if x.is_finite() {
        return Ok(x);
    }
    let what = if x.is_nan() {
        "NaN (not a number)"
    } else {
        "infinite"
    };
    fail(
        ctx,
        format!(
            "{} is {what}{HINT}a scene's numbers must be finite: check the operands",
            expr()
        ),
    )
}

/// A finite result of `a op b`, or an error at the operator.
fn finite_result(ctx: &NativeCallContext, a: f64, op: &str, b: f64, x: f64) -> RhaiResult<f64> {
    finite(ctx, || format!("{a:?} {op} {b:?}"), x)
}

/// A finite result of `name(a)`, or an error at the call.
fn finite_call(ctx: &NativeCallContext, name: &str, a: f64, x: f64) -> RhaiResult<f64> {
    finite(ctx, || format!("{name}({a:?})"), x)
}

/// Floating-point arithmetic that refuses to make NaN or infinity
/// (`0.0 / 0.0`, `1e308 * 10.0`, `x *= 1e308`, `sqrt(-1.0)`): the error
/// names the line
/// of the expression rather than the function the value reaches, or
/// nothing at all where it only reaches a comparison.
pub(super) fn register_arithmetic(engine: &mut Engine) {
    type Op = fn(f64, f64) -> f64;
    let ops: [(&'static str, Op); 6] = [
        ("+", |a, b| a + b),
        ("-", |a, b| a - b),
        ("*", |a, b| a * b),
        ("/", |a, b| a / b),
        ("%", |a, b| a % b),
        ("**", f64::powf),
    ];
    let assigns = ["+=", "-=", "*=", "/=", "%=", "**="];
    for ((op, f), assign) in ops.into_iter().zip(assigns) {
        engine.register_fn(op, move |ctx: NativeCallContext, a: f64, b: f64| {
            finite_result(&ctx, a, op, b, f(a, b))
        });
        engine.register_fn(
            assign,
            move |ctx: NativeCallContext, a: &mut f64, b: f64| -> RhaiResult<()> {
                *a = finite_result(&ctx, *a, op, b, f(*a, b))?;
                Ok(())
            },
        );
        engine.register_fn(
            assign,
            move |ctx: NativeCallContext, a: &mut f64, b: i64| -> RhaiResult<()> {
                *a = finite_result(&ctx, *a, op, b as f64, f(*a, b as f64))?;
                Ok(())
            },
        );
        engine.register_fn(op, move |ctx: NativeCallContext, a: f64, b: i64| {
            finite_result(&ctx, a, op, b as f64, f(a, b as f64))
        });
        engine.register_fn(op, move |ctx: NativeCallContext, a: i64, b: f64| {
            finite_result(&ctx, a as f64, op, b, f(a as f64, b))
        });
    }
    type Fun = fn(f64) -> f64;
    let funs: [(&'static str, Fun); 7] = [
        ("sqrt", f64::sqrt),
        ("ln", f64::ln),
        ("log", f64::log10),
        ("exp", f64::exp),
        ("asin", f64::asin),
        ("acos", f64::acos),
        ("tan", f64::tan),
    ];
    for (name, f) in funs {
        engine.register_fn(name, move |ctx: NativeCallContext, x: f64| {
            finite_call(&ctx, name, x, f(x))
        });
        engine.register_fn(name, move |ctx: NativeCallContext, x: i64| {
            finite_call(&ctx, name, x as f64, f(x as f64))
        });
    }
}
