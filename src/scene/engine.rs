//! The scene language: a sandboxed Rhai engine whose registered functions
//! fill a `Scene`.
//!
//! The engine has no file, network or module access of its own, and limits
//! on operations, call depth and data sizes, so a script can describe a
//! scene and nothing more. Every function records the script line it was
//! called from, so later validation points at the line to change.

use super::params::{Overrides, Param, ParamValue, Params};
use super::study::{BoundOf, Case, Expect, SeriesBound, Sweep, Variant};
use super::{
    Block, Comparison, Fluid, HealthLimits, Line, Probe, RunControl, Scene, SourceLines, Tank,
};
use crate::body::{BodySpec, Motion, Shape};
use crate::error::{did_you_mean, edit_distance, nearest, InputError};
use crate::kernel::KernelKind;
use crate::model::{Advect, DensityDiffusion, DiffusionScheme, Lans, LansForm, Model};
use crate::physics::eos::Eos;
use rhai::{Dynamic, Engine, EvalAltResult, NativeCallContext, Position};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Every function the scene language registers (for suggestions and docs).
pub const FUNCTIONS: [&str; 36] = [
    "param",
    "spacing",
    "kernel",
    "density",
    "sound_speed",
    "viscosity",
    "gravity",
    "eos",
    "model",
    "density_diffusion",
    "artificial_viscosity",
    "xsph",
    "tank",
    "fluid_block",
    "body",
    "run_until",
    "time_origin",
    "output_every",
    "vtk_every",
    "checkpoint_every",
    "cfl",
    "neighbour_skin",
    "snapshots",
    "probe",
    "pressure_probe",
    "compare",
    "max_density_deviation",
    "domain",
    "max_energy_drift",
    "max_wall_penetration",
    "jitter",
    "sweep",
    "expect",
    "expect_final",
    "expect_max",
    "variant",
];

type RhaiResult<T> = Result<T, Box<EvalAltResult>>;

/// Separates a message from its hint inside a Rhai runtime error.
const HINT: &str = "\nhint: ";

fn fail<T>(ctx: &NativeCallContext, msg: String) -> RhaiResult<T> {
    Err(Box::new(EvalAltResult::ErrorRuntime(
        msg.into(),
        ctx.call_position(),
    )))
}

fn line_of(ctx: &NativeCallContext) -> Line {
    ctx.call_position().line().unwrap_or(0)
}

/// A finite number from an INT or FLOAT argument.
fn num(ctx: &NativeCallContext, v: &Dynamic, func: &str, arg: &str) -> RhaiResult<f64> {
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

fn positive(ctx: &NativeCallContext, v: &Dynamic, func: &str, arg: &str) -> RhaiResult<f64> {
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

fn text(ctx: &NativeCallContext, v: &Dynamic, func: &str, arg: &str) -> RhaiResult<String> {
    match v.clone().into_string() {
        Ok(s) => Ok(s),
        Err(t) => fail(
            ctx,
            format!("{func}(): `{arg}` must be a string, not a {t}"),
        ),
    }
}

/// What the script has said so far.
#[derive(Default)]
struct Builder {
    overrides: Overrides,
    params: Vec<Param>,
    dx: Option<(f64, Line)>,
    kernel: Option<(KernelKind, f64)>,
    fluid: Fluid,
    model: Model,
    tank: Option<Tank>,
    blocks: Vec<Block>,
    bodies: Vec<BodySpec>,
    time_origin: f64,
    t_end: Option<f64>,
    output_every: Option<f64>,
    vtk_every: Option<f64>,
    checkpoint_every: Option<f64>,
    cfl: Option<f64>,
    skin_over_h: Option<f64>,
    snapshots: Vec<f64>,
    probes: Vec<Probe>,
    comparisons: Vec<Comparison>,
    health: HealthLimits,
    jitter: Option<(f64, u64)>,
    sweep: Option<Sweep>,
    expect: Expect,
    /// The line of the script's expect(), if it has one.
    expect_line: Option<Line>,
    series_bounds: Vec<SeriesBound>,
    cases: Vec<Case>,
    lines: SourceLines,
}

type Shared = Arc<Mutex<Builder>>;

fn with<T>(b: &Shared, f: impl FnOnce(&mut Builder) -> T) -> T {
    let mut guard = b.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    f(&mut guard)
}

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

fn sandboxed_engine() -> Engine {
    let mut engine = Engine::new();
    engine.set_module_resolver(rhai::module_resolvers::DummyModuleResolver::new());
    engine.disable_symbol("eval");
    engine.set_max_operations(20_000_000);
    engine.set_max_call_levels(64);
    engine.set_max_expr_depths(64, 64);
    engine.set_max_string_size(1 << 16);
    engine.set_max_array_size(1 << 16);
    engine.set_max_map_size(1 << 10);
    // Arithmetic goes through the functions of `register_arithmetic`,
    // which refuse a NaN or infinite result where it is made.
    engine.set_fast_operators(false);
    register_arithmetic(&mut engine);
    engine.on_print(|s| eprintln!("{s}"));
    engine.on_debug(|s, _, pos| eprintln!("{pos:?}: {s}"));
    engine
}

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
fn register_arithmetic(engine: &mut Engine) {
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

/// Registers `name(value)`, a function that sets one positive number.
fn register_positive(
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

fn register(engine: &mut Engine, b: &Shared, dir: PathBuf) {
    let s = b.clone();
    engine.register_fn(
        "param",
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

    register_positive(engine, b, "spacing", "dx", |b, dx, line| {
        b.dx = Some((dx, line));
        b.lines.spacing = Some(line);
    });

    let s = b.clone();
    let set_kernel = move |ctx: &NativeCallContext, name: &Dynamic, ratio: f64| -> RhaiResult<()> {
        let name = text(ctx, name, "kernel", "name")?;
        let Some(kind) = KernelKind::from_name(&name) else {
            let near = nearest(&name, KernelKind::NAMES)
                .map(|n| format!(" (did you mean \"{n}\"?)"))
                .unwrap_or_default();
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
        "kernel",
        move |ctx: NativeCallContext, name: Dynamic| -> RhaiResult<()> { k1(&ctx, &name, 1.2) },
    );
    engine.register_fn(
        "kernel",
        move |ctx: NativeCallContext, name: Dynamic, ratio: Dynamic| -> RhaiResult<()> {
            let ratio = num(&ctx, &ratio, "kernel", "h_over_dx")?;
            set_kernel(&ctx, &name, ratio)
        },
    );

    register_positive(engine, b, "density", "rho0", |b, v, _| b.fluid.rho0 = v);
    register_positive(engine, b, "sound_speed", "c", |b, v, line| {
        b.fluid.c = v;
        b.lines.sound_speed = Some(line);
    });
    let s = b.clone();
    engine.register_fn(
        "viscosity",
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
    let s = b.clone();
    engine.register_fn(
        "gravity",
        move |ctx: NativeCallContext, gx: Dynamic, gy: Dynamic| -> RhaiResult<()> {
            let gx = num(&ctx, &gx, "gravity", "gx")?;
            let gy = num(&ctx, &gy, "gravity", "gy")?;
            with(&s, |b| b.fluid.gravity = [gx, gy]);
            Ok(())
        },
    );
    let s = b.clone();
    engine.register_fn(
        "eos",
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

    register_model(engine, b);
    register_study(engine, b);

    let s = b.clone();
    let set_tank = move |ctx: &NativeCallContext, x0: f64, y0: f64, width: f64, height: f64| {
        let line = line_of(ctx);
        with(&s, |b| {
            if b.tank.is_some() {
                return fail(
                    ctx,
                    "tank(): a scene has one tank; this is the second".into(),
                );
            }
            b.tank = Some(Tank {
                x0,
                y0,
                width,
                height,
                line,
            });
            Ok(())
        })
    };
    let t2 = set_tank.clone();
    engine.register_fn(
        "tank",
        move |ctx: NativeCallContext, width: Dynamic, height: Dynamic| -> RhaiResult<()> {
            let width = positive(&ctx, &width, "tank", "width")?;
            let height = positive(&ctx, &height, "tank", "height")?;
            t2(&ctx, 0.0, 0.0, width, height)
        },
    );
    engine.register_fn(
        "tank",
        move |ctx: NativeCallContext,
              x0: Dynamic,
              y0: Dynamic,
              x1: Dynamic,
              y1: Dynamic|
              -> RhaiResult<()> {
            let x0 = num(&ctx, &x0, "tank", "x0")?;
            let y0 = num(&ctx, &y0, "tank", "y0")?;
            let x1 = num(&ctx, &x1, "tank", "x1")?;
            let y1 = num(&ctx, &y1, "tank", "y1")?;
            if x1 <= x0 || y1 <= y0 {
                return fail(
                    &ctx,
                    format!("tank(): give x0 < x1 and y0 < y1, got ({x0}, {y0}) and ({x1}, {y1})"),
                );
            }
            set_tank(&ctx, x0, y0, x1 - x0, y1 - y0)
        },
    );

    let s = b.clone();
    engine.register_fn(
        "body",
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let body = body_spec(&ctx, &spec)?;
            with(&s, |b| b.bodies.push(body));
            Ok(())
        },
    );

    let s = b.clone();
    let add_block = move |ctx: &NativeCallContext, c: [&Dynamic; 4], surface: Option<&Dynamic>| {
        let f = "fluid_block";
        let x0 = num(ctx, c[0], f, "x0")?;
        let y0 = num(ctx, c[1], f, "y0")?;
        let x1 = num(ctx, c[2], f, "x1")?;
        let y1 = num(ctx, c[3], f, "y1")?;
        if x1 <= x0 || y1 <= y0 {
            return fail(
                ctx,
                format!("fluid_block(): the corners ({x0}, {y0}) and ({x1}, {y1}) do not span a rectangle{HINT}give x0 < x1 and y0 < y1"),
            );
        }
        let surface = match surface {
            Some(v) => num(ctx, v, f, "surface")?,
            None => y1,
        };
        with(&s, |b| {
            b.blocks.push(Block {
                x0,
                y0,
                x1,
                y1,
                surface,
                line: line_of(ctx),
            })
        });
        Ok(())
    };
    let b4 = add_block.clone();
    engine.register_fn(
        "fluid_block",
        move |ctx: NativeCallContext,
              x0: Dynamic,
              y0: Dynamic,
              x1: Dynamic,
              y1: Dynamic|
              -> RhaiResult<()> { b4(&ctx, [&x0, &y0, &x1, &y1], None) },
    );
    engine.register_fn(
        "fluid_block",
        move |ctx: NativeCallContext,
              x0: Dynamic,
              y0: Dynamic,
              x1: Dynamic,
              y1: Dynamic,
              surface: Dynamic|
              -> RhaiResult<()> { add_block(&ctx, [&x0, &y0, &x1, &y1], Some(&surface)) },
    );

    let s = b.clone();
    engine.register_fn(
        "run_until",
        move |ctx: NativeCallContext, t: Dynamic| -> RhaiResult<()> {
            let t = num(&ctx, &t, "run_until", "t_end")?;
            with(&s, |b| {
                b.t_end = Some(t);
                b.lines.run_until = Some(line_of(&ctx));
            });
            Ok(())
        },
    );
    let s = b.clone();
    engine.register_fn(
        "time_origin",
        move |ctx: NativeCallContext, t: Dynamic| -> RhaiResult<()> {
            let t = num(&ctx, &t, "time_origin", "t0")?;
            with(&s, |b| b.time_origin = t);
            Ok(())
        },
    );
    register_positive(engine, b, "output_every", "interval", |b, v, line| {
        b.output_every = Some(v);
        b.lines.output_every = Some(line);
    });
    register_positive(engine, b, "vtk_every", "interval", |b, v, _| {
        b.vtk_every = Some(v)
    });
    register_positive(engine, b, "checkpoint_every", "interval", |b, v, _| {
        b.checkpoint_every = Some(v)
    });
    register_positive(engine, b, "cfl", "number", |b, v, line| {
        b.cfl = Some(v);
        b.lines.cfl = Some(line);
    });
    let s = b.clone();
    engine.register_fn(
        "neighbour_skin",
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
    let s = b.clone();
    engine.register_fn(
        "snapshots",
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

    let s = b.clone();
    engine.register_fn("probe", move |ctx: NativeCallContext, name: Dynamic| -> RhaiResult<()> {
        let name = text(&ctx, &name, "probe", "name")?;
        let probe = match name.as_str() {
            "front" => Probe::Front,
            "column_height" => Probe::ColumnHeight,
            "penetration_depth" => Probe::PenetrationDepth,
            _ => {
                let known = ["front", "column_height", "penetration_depth"];
                let near = nearest(&name, known)
                    .map(|n| format!(" (did you mean \"{n}\"?)"))
                    .unwrap_or_default();
                return fail(
                    &ctx,
                    format!(
                        "probe(): unknown probe \"{name}\"{near}; known: {}{HINT}for a pressure at a point use pressure_probe(name, x, y)",
                        known.join(", ")
                    ),
                );
            }
        };
        with(&s, |b| {
            b.probes.push(probe);
            b.lines.probes.push(line_of(&ctx));
        });
        Ok(())
    });
    let s = b.clone();
    engine.register_fn(
        "pressure_probe",
        move |ctx: NativeCallContext, name: Dynamic, x: Dynamic, y: Dynamic| -> RhaiResult<()> {
            let name = text(&ctx, &name, "pressure_probe", "name")?;
            let x = num(&ctx, &x, "pressure_probe", "x")?;
            let y = num(&ctx, &y, "pressure_probe", "y")?;
            with(&s, |b| {
                b.probes.push(Probe::Pressure { name, x, y });
                b.lines.probes.push(line_of(&ctx));
            });
            Ok(())
        },
    );

    let s = b.clone();
    engine.register_fn(
        "compare",
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let c = comparison(&ctx, &spec, &dir)?;
            with(&s, |b| b.comparisons.push(c));
            Ok(())
        },
    );

    register_positive(engine, b, "max_density_deviation", "limit", |b, v, _| {
        b.health.max_density_deviation = v
    });
    let s = b.clone();
    engine.register_fn(
        "domain",
        move |ctx: NativeCallContext,
              x0: Dynamic,
              y0: Dynamic,
              x1: Dynamic,
              y1: Dynamic|
              -> RhaiResult<()> {
            let d = [
                num(&ctx, &x0, "domain", "x0")?,
                num(&ctx, &y0, "domain", "y0")?,
                num(&ctx, &x1, "domain", "x1")?,
                num(&ctx, &y1, "domain", "y1")?,
            ];
            if d[2] <= d[0] || d[3] <= d[1] {
                return fail(&ctx, "domain(): give x0 < x1 and y0 < y1".into());
            }
            with(&s, |b| b.health.domain = Some(d));
            Ok(())
        },
    );
}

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

/// A parameter value written as `--set` would give it.
fn setting(ctx: &NativeCallContext, v: &Dynamic, func: &str, key: &str) -> RhaiResult<String> {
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
fn settings(ctx: &NativeCallContext, spec: &rhai::Map, func: &str) -> RhaiResult<Overrides> {
    let mut set = Overrides::new();
    for (k, v) in spec {
        set.insert(k.to_string(), setting(ctx, v, func, k)?);
    }
    Ok(set)
}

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

/// The health bounds beyond the density limit, the disordered start, and
/// what the sweep and stability jobs read: `sweep`, `expect`,
/// `expect_final`, `expect_max` and `variant`.
fn register_study(engine: &mut Engine, b: &Shared) {
    register_positive(engine, b, "max_energy_drift", "limit", |b, v, _| {
        b.health.max_energy_drift = Some(v)
    });
    register_positive(engine, b, "max_wall_penetration", "depth", |b, v, line| {
        b.health.max_wall_penetration = Some(v);
        b.lines.max_wall_penetration = Some(line);
    });
    let s = b.clone();
    let set_jitter = move |ctx: &NativeCallContext, f: &Dynamic, seed: i64| -> RhaiResult<()> {
        let f = num(ctx, f, "jitter", "fraction")?;
        if !(0.0..0.5).contains(&f) {
            return fail(
                ctx,
                format!("jitter(): the fraction of dx must be in [0, 0.5), got {f}{HINT}0.2 moves each particle by up to a fifth of dx"),
            );
        }
        with(&s, |b| b.jitter = Some((f, seed as u64)));
        Ok(())
    };
    let j1 = set_jitter.clone();
    engine.register_fn(
        "jitter",
        move |ctx: NativeCallContext, f: Dynamic| -> RhaiResult<()> { j1(&ctx, &f, 1) },
    );
    engine.register_fn(
        "jitter",
        move |ctx: NativeCallContext, f: Dynamic, seed: i64| -> RhaiResult<()> {
            set_jitter(&ctx, &f, seed)
        },
    );

    let s = b.clone();
    engine.register_fn(
        "sweep",
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let sweep = sweep_spec(&ctx, &spec)?;
            with(&s, |b| b.sweep = Some(sweep));
            Ok(())
        },
    );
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
        "expect",
        move |ctx: NativeCallContext, verdict: Dynamic| -> RhaiResult<()> {
            let e = expectation(&ctx, "expect", &verdict, None)?;
            with(&s, |b| set_expect(&ctx, b, e))
        },
    );
    let s = b.clone();
    engine.register_fn(
        "expect",
        move |ctx: NativeCallContext, verdict: Dynamic, reason: Dynamic| -> RhaiResult<()> {
            let e = expectation(&ctx, "expect", &verdict, Some(&reason))?;
            with(&s, |b| set_expect(&ctx, b, e))
        },
    );
    for (func, of) in [
        ("expect_final", BoundOf::Final),
        ("expect_max", BoundOf::Max),
    ] {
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
    let s = b.clone();
    engine.register_fn(
        "variant",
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

/// `model`, `density_diffusion`, `artificial_viscosity` and `xsph`: the
/// equations a scene solves (see `crate::model`).
fn register_model(engine: &mut Engine, b: &Shared) {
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
                let near = nearest(other, ["ns", "lans"])
                    .map(|n| format!(" (did you mean \"{n}\"?)"))
                    .unwrap_or_default();
                fail(
                    ctx,
                    format!("model(): unknown model \"{other}\"{near}; known: \"ns\" (eq. 7), \"lans\" (eq. 7 + eq. 17)"),
                )
            }
        }
    };
    let s = b.clone();
    engine.register_fn(
        "model",
        move |ctx: NativeCallContext, name: Dynamic| -> RhaiResult<()> {
            let lans = set_model(&ctx, &name, None)?;
            with(&s, |b| b.model.lans = lans);
            Ok(())
        },
    );
    let s = b.clone();
    engine.register_fn(
        "model",
        move |ctx: NativeCallContext, name: Dynamic, spec: rhai::Map| -> RhaiResult<()> {
            let lans = set_model(&ctx, &name, Some(&spec))?;
            with(&s, |b| b.model.lans = lans);
            Ok(())
        },
    );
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
        "density_diffusion",
        move |ctx: NativeCallContext, scheme: Dynamic| -> RhaiResult<()> {
            let d = set_diffusion(&ctx, &scheme, 0.1)?;
            with(&s, |b| b.model.density_diffusion = Some(d));
            Ok(())
        },
    );
    let s = b.clone();
    engine.register_fn(
        "density_diffusion",
        move |ctx: NativeCallContext, scheme: Dynamic, delta: Dynamic| -> RhaiResult<()> {
            let delta = positive(&ctx, &delta, "density_diffusion", "delta")?;
            let d = set_diffusion(&ctx, &scheme, delta)?;
            with(&s, |b| b.model.density_diffusion = Some(d));
            Ok(())
        },
    );
    register_positive(engine, b, "artificial_viscosity", "alpha", |b, v, _| {
        b.model.artificial_viscosity = Some(v)
    });
    let s = b.clone();
    engine.register_fn(
        "xsph",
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

/// The keys `body(#{...})` takes.
const BODY_KEYS: [&str; 15] = [
    "shape",
    "x",
    "y",
    "radius",
    "width",
    "height",
    "angle",
    "density",
    "mass",
    "inertia",
    "vx",
    "vy",
    "omega",
    "translation",
    "rotation",
];

fn check_keys(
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
fn choice(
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

fn body_spec(ctx: &NativeCallContext, spec: &rhai::Map) -> RhaiResult<BodySpec> {
    check_keys(ctx, "body", spec, &BODY_KEYS)?;
    let get = |key: &str| spec.get(key);
    let number = |key: &str, default: Option<f64>| -> RhaiResult<f64> {
        match (get(key), default) {
            (Some(v), _) => num(ctx, v, "body", key),
            (None, Some(d)) => Ok(d),
            (None, None) => fail(ctx, format!("body(): the key `{key}` is missing")),
        }
    };
    let pos = |key: &str| -> RhaiResult<f64> {
        let x = number(key, None)?;
        if x <= 0.0 {
            return fail(ctx, format!("body(): `{key}` must be positive, got {x}"));
        }
        Ok(x)
    };
    let shape_name = match get("shape") {
        Some(v) => text(ctx, v, "body", "shape")?,
        None => {
            return fail(
                ctx,
                "body(): the key `shape` is missing (\"circle\" or \"rectangle\")".into(),
            )
        }
    };
    // A key of the other shape would be silently ignored.
    let foreign: &[&str] = match shape_name.as_str() {
        "circle" => &["width", "height"],
        "rectangle" => &["radius"],
        _ => &[],
    };
    if let Some(key) = foreign.iter().find(|k| spec.contains_key(**k)) {
        return fail(
            ctx,
            format!("body(): a {shape_name} has no `{key}`{HINT}a circle takes `radius`, a rectangle `width` and `height`"),
        );
    }
    let shape = match shape_name.as_str() {
        "circle" => Shape::Circle {
            radius: pos("radius")?,
        },
        "rectangle" => Shape::Rectangle {
            width: pos("width")?,
            height: pos("height")?,
        },
        other => {
            return fail(
                ctx,
                format!(
                    "body(): unknown shape \"{other}\"{}; known: circle, rectangle",
                    did_you_mean(other, ["circle", "rectangle"])
                ),
            )
        }
    };
    let motion = |key: &str| -> RhaiResult<Motion> {
        let name = choice(ctx, "body", spec, key, &Motion::NAMES)?;
        Ok(Motion::from_name(name).unwrap_or(Motion::Free))
    };
    let mass = match (get("mass"), get("density")) {
        (Some(_), Some(_)) => {
            return fail(
                ctx,
                format!("body(): give its `density` or its `mass`, not both{HINT}the mass is the density times the shape's area"),
            )
        }
        (Some(_), None) => pos("mass")?,
        (None, Some(_)) => pos("density")? * shape.area(),
        (None, None) => {
            return fail(
                ctx,
                format!("body(): give its `density` (kg/m^3) or its `mass` (kg/m){HINT}e.g. body(#{{ shape: \"circle\", radius: 0.055, x: 0.0, y: 0.055, density: 500.0 }})"),
            )
        }
    };
    let inertia = match get("inertia") {
        Some(_) => pos("inertia")?,
        None => mass * shape.inertia_per_mass(),
    };
    Ok(BodySpec {
        shape,
        centre: [number("x", None)?, number("y", None)?],
        angle: number("angle", Some(0.0))?,
        mass,
        inertia,
        velocity: [number("vx", Some(0.0))?, number("vy", Some(0.0))?],
        omega: number("omega", Some(0.0))?,
        translation: motion("translation")?,
        rotation: motion("rotation")?,
        line: line_of(ctx),
    })
}

/// The keys `compare(#{...})` takes.
const COMPARE_KEYS: [&str; 12] = [
    "quantity",
    "file",
    "t_column",
    "t_scale",
    "t_offset",
    "value_column",
    "value_scale",
    "unit",
    "axes",
    "exclude",
    "name",
    "style",
];

fn comparison(ctx: &NativeCallContext, spec: &rhai::Map, dir: &Path) -> RhaiResult<Comparison> {
    for key in spec.keys() {
        if !COMPARE_KEYS.contains(&key.as_str()) {
            let near = nearest(key, COMPARE_KEYS)
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            return fail(
                ctx,
                format!(
                    "compare(): unknown key `{key}`{near}; keys: {}",
                    COMPARE_KEYS.join(", ")
                ),
            );
        }
    }
    let need = |key: &str| -> RhaiResult<String> {
        match spec.get(key) {
            Some(v) => text(ctx, v, "compare", key),
            None => fail(ctx, format!("compare(): the key `{key}` is missing")),
        }
    };
    let number = |key: &str, default: f64| -> RhaiResult<f64> {
        spec.get(key)
            .map_or(Ok(default), |v| num(ctx, v, "compare", key))
    };
    let axes = choice(ctx, "compare", spec, "axes", &["reference", "si"])?;
    let mut exclude = Vec::new();
    if let Some(v) = spec.get("exclude") {
        let Some(list) = v.read_lock::<rhai::Array>() else {
            return fail(
                ctx,
                "compare(): `exclude` must be a list of times of the file's t column".into(),
            );
        };
        for t in list.iter() {
            exclude.push(num(ctx, t, "compare", "exclude")?);
        }
    }
    let style = choice(ctx, "compare", spec, "style", &["markers", "line"])?;
    Ok(Comparison {
        exclude,
        name: match spec.get("name") {
            Some(v) => Some(text(ctx, v, "compare", "name")?),
            None => None,
        },
        line_style: style == "line",
        quantity: need("quantity")?,
        file: dir.join(need("file")?),
        t_column: need("t_column")?,
        t_scale: number("t_scale", 1.0)?,
        t_offset: number("t_offset", 0.0)?,
        value_column: need("value_column")?,
        value_scale: number("value_scale", 1.0)?,
        unit: match spec.get("unit") {
            Some(v) => text(ctx, v, "compare", "unit")?,
            None => "m".into(),
        },
        plot_reference_axes: axes == "reference",
        line: line_of(ctx),
    })
}

/// The keywords of Rhai a scene script may use (for suggestions).
const KEYWORDS: [&str; 20] = [
    "let", "const", "if", "else", "while", "loop", "for", "in", "do", "until", "return", "break",
    "continue", "switch", "fn", "true", "false", "throw", "try", "catch",
];

/// Rhai's own functions a scene is likely to call (for suggestions).
const BUILTINS: [&str; 20] = [
    "sqrt", "abs", "sin", "cos", "tan", "asin", "acos", "atan", "exp", "ln", "log", "floor",
    "ceiling", "round", "min", "max", "to_float", "to_int", "PI", "print",
];

/// An identifier of a script: its name, line, and whether a `(` follows
/// it (a call) or a `:` (a map key).
struct Word<'a> {
    name: &'a str,
    line: Line,
    call: bool,
    key: bool,
    /// Byte offset just past the word.
    end: usize,
}

/// The identifiers of a script, outside comments and string literals.
fn words(source: &str) -> Vec<Word<'_>> {
    let bytes = source.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut line) = (0, 1);
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'\n' {
            line += 1;
            i += 1;
        } else if bytes[i..].starts_with(b"//") {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if bytes[i..].starts_with(b"/*") {
            i += 2;
            while i < bytes.len() && !bytes[i..].starts_with(b"*/") {
                line += (bytes[i] == b'\n') as usize;
                i += 1;
            }
            i += 2;
        } else if c == b'"' || c == b'`' || c == b'\'' {
            i += 1;
            while i < bytes.len() && bytes[i] != c {
                line += (bytes[i] == b'\n') as usize;
                i += if bytes[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let mut j = i;
            while j < bytes.len() && (bytes[j] == b' ' || bytes[j] == b'\t') {
                j += 1;
            }
            out.push(Word {
                name: &source[start..i],
                line,
                call: bytes.get(j) == Some(&b'('),
                key: bytes.get(j) == Some(&b':') && bytes.get(j + 1) != Some(&b':'),
                end: i,
            });
        } else if c.is_ascii_digit() {
            // A number, with its exponent: `1e9` is not the word `e9`.
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'.') {
                i += 1;
            }
        } else {
            i += 1;
        }
    }
    out
}

/// The variables a script declares (`let`, `const`, `for` and function
/// parameters), each with the line of its first declaration.
fn declared_variables<'a>(source: &str, words: &[Word<'a>]) -> Vec<(&'a str, Line)> {
    let mut vars: Vec<(&str, Line)> = Vec::new();
    let mut add = |w: &Word<'a>| {
        if !KEYWORDS.contains(&w.name) && !vars.iter().any(|(n, _)| *n == w.name) {
            vars.push((w.name, w.line));
        }
    };
    for (k, w) in words.iter().enumerate() {
        match w.name {
            "let" | "const" => {
                if let Some(next) = words.get(k + 1) {
                    add(next);
                }
            }
            // `for x in ...`, `for (x, i) in ...`.
            "for" => words[k + 1..]
                .iter()
                .take(2)
                .take_while(|v| v.name != "in" && v.line == w.line)
                .for_each(&mut add),
            // `fn name(a, b)`: the words before the first `)` after the name.
            "fn" => {
                if let Some(name) = words.get(k + 1) {
                    let close = source[name.end..].find(')').map_or(0, |i| name.end + i);
                    words[k + 2..]
                        .iter()
                        .take_while(|v| v.end <= close)
                        .for_each(&mut add);
                }
            }
            _ => {}
        }
    }
    vars
}

/// The keyword `word` is likely a misspelling of: one letter added, left
/// out or two neighbours swapped (`lett`, `le`, `fi`, `retrun`), or, in a
/// keyword of four letters or more, one letter changed (`whilr`). A
/// changed letter in a short keyword is too likely another word: `dx` is
/// no misspelt `do`, nor `set` a misspelt `let`.
fn near_keyword(word: &str) -> Option<&'static str> {
    if word.len() < 2 || KEYWORDS.contains(&word) {
        return None;
    }
    KEYWORDS.iter().copied().find(|k| {
        edit_distance(word, k) <= 1
            && (k.len() >= 4 || word.len() != k.len() || {
                let (mut a, mut b): (Vec<char>, Vec<char>) =
                    (word.chars().collect(), k.chars().collect());
                a.sort_unstable();
                b.sort_unstable();
                a == b
            })
    })
}

/// The declared variable `name` is likely a misspelling of: within one
/// edit for a name of up to four letters, two for a longer one (`dxx`,
/// `tend`, `body_densty`); never one single letter for another.
fn near_variable<'a>(name: &str, vars: &[(&'a str, Line)]) -> Option<&'a str> {
    let limit = if name.chars().count() <= 4 { 1 } else { 2 };
    vars.iter()
        .map(|(v, _)| (edit_distance(name, v), *v))
        .filter(|(d, v)| *d <= limit && (v.len() > 1 || name.len() > 1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

/// A Rhai function signature in the scene language's words: `&str |
/// ImmutableString | String` is a string.
fn plain_signature(sig: &str) -> String {
    sig.replace("&str | ImmutableString | String", "string")
        .replace("f64", "number")
        .replace("i64", "integer")
}

/// A hint for a syntax error at `line`: a word there that is no variable,
/// function or keyword but one letter from a keyword.
fn syntax_hint(source: &str, line: Line) -> Option<String> {
    let words = words(source);
    let vars = declared_variables(source, &words);
    let known = |w: &str| {
        vars.iter().any(|(n, _)| *n == w) || FUNCTIONS.contains(&w) || BUILTINS.contains(&w)
    };
    words
        .iter()
        .filter(|w| w.line == line && !w.key && !known(w.name))
        .find_map(|w| {
            let k = near_keyword(w.name)?;
            // `sin(` is a call, not a misspelt `in`; `fi (x > 1)` may be `if`.
            let callable = ["if", "while", "switch", "return", "for", "fn"];
            (!w.call || callable.contains(&k)).then_some((w.name, k))
        })
        .map(|(w, k)| format!("`{w}` is not a keyword: did you mean `{k}`?"))
}

/// A hint for a variable the script uses but never declared.
fn variable_hint(source: &str, name: &str, line: Option<Line>) -> Option<String> {
    let words = words(source);
    let vars = declared_variables(source, &words);
    if let Some((_, at)) = vars.iter().find(|(n, _)| *n == name) {
        if line.is_some_and(|l| l < *at) {
            return Some(format!(
                "`{name}` is declared later, at line {at}: declare it before its first use"
            ));
        }
        return Some(format!(
            "`{name}` is declared at line {at}, inside a block (between {{ and }}) that has ended: declare it before the block"
        ));
    }
    if let Some(n) = near_variable(name, &vars) {
        return Some(format!("did you mean `{n}`?"));
    }
    if let Some(k) = near_keyword(name) {
        return Some(format!("`{name}` is not a keyword: did you mean `{k}`?"));
    }
    if FUNCTIONS.contains(&name) || BUILTINS.contains(&name) {
        return Some(format!("`{name}` is a function: call it, e.g. {name}(...)"));
    }
    let known = |v: &str| format!("declare it with `let {name} = ...;` (variables: {v})");
    let list: Vec<&str> = vars.iter().map(|(n, _)| *n).collect();
    Some(if list.is_empty() {
        format!("declare it with `let {name} = ...;` before its use")
    } else {
        known(&list.join(", "))
    })
}

/// Turns a Rhai error into an `InputError` at the innermost script position.
fn script_error(file: &Path, source: &str, err: &EvalAltResult) -> InputError {
    let mut e = err;
    let mut pos = e.position();
    while let EvalAltResult::ErrorInFunctionCall(_, _, inner, p) = e {
        if !p.is_none() {
            pos = *p;
        }
        e = inner;
        if !e.position().is_none() {
            pos = e.position();
        }
    }
    let (message, hint) = match e {
        EvalAltResult::ErrorRuntime(msg, _) => {
            let msg = msg.to_string();
            match msg.split_once(HINT) {
                Some((m, h)) => (m.to_string(), Some(h.to_string())),
                None => (msg, None),
            }
        }
        EvalAltResult::ErrorFunctionNotFound(sig, _)
            if !sig.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') =>
        {
            // An operator on values it does not take: `"a" * 2.0`, `[] - 1`.
            let sig = plain_signature(sig);
            let op = sig.split(' ').next().unwrap_or(&sig);
            (
                format!("the operator `{op}` does not apply to these values: `{sig}`"),
                Some("arithmetic takes numbers; check for a string, array, map or () where a number should be".into()),
            )
        }
        EvalAltResult::ErrorFunctionNotFound(sig, _) => {
            let name = sig.split(' ').next().unwrap_or(sig);
            let name = name.split('(').next().unwrap_or(name);
            let sig = plain_signature(sig);
            if FUNCTIONS.contains(&name) || BUILTINS.contains(&name) {
                (
                    format!("unknown function `{sig}`"),
                    Some(format!(
                        "{name} exists but not with these arguments ({sig}); see docs/scenes.md"
                    )),
                )
            } else {
                let hint = nearest(name, FUNCTIONS)
                    .or_else(|| nearest(name, BUILTINS))
                    .or_else(|| near_keyword(name))
                    .map(|n| format!("did you mean `{n}`?"));
                (format!("unknown function `{sig}`"), hint)
            }
        }
        EvalAltResult::ErrorTooManyOperations(_) => (
            "the script runs too long (the scene language allows 20 million operations)".into(),
            Some("an endless loop? check the condition of each `while` and `loop`".into()),
        ),
        EvalAltResult::ErrorStackOverflow(_) => (
            "the script's functions call each other too deep (64 levels at most)".into(),
            Some("a function that calls itself needs a case that stops".into()),
        ),
        EvalAltResult::ErrorVariableNotFound(name, _) => (
            format!("unknown variable `{name}`"),
            variable_hint(source, name, pos.line()),
        ),
        other => (strip_position(&other.to_string()), None),
    };
    let mut out = InputError::new(file, message).at(pos.line(), pos.position());
    out.hint = hint;
    out
}

/// An error placed on a line of `source`: an error past the last line
/// (the end of the script) is put on the last line, one with no place on
/// line 1.
fn within(mut err: InputError, source: &str) -> InputError {
    let last = source.lines().count().max(1);
    match err.line {
        Some(l) if (1..=last).contains(&l) => {}
        Some(l) if l > last => {
            err.line = Some(last);
            err.column = None;
        }
        _ => {
            err.line = Some(1);
            err.column = None;
        }
    }
    err
}

fn strip_position(s: &str) -> String {
    match s.rfind(" (line ") {
        Some(i) => s[..i].to_string(),
        None => s.to_string(),
    }
}

/// Reads and runs a scene script with the `--set` overrides.
pub fn load(path: &Path, overrides: &Overrides) -> Result<Scene, InputError> {
    let source = std::fs::read_to_string(path).map_err(|e| {
        InputError::new(path, format!("cannot read the scene script: {e}"))
            .hint("check the path; scenes live in scenarios/")
    })?;
    load_source(&source, path, overrides)
}

/// Runs a scene script given as text; `path` names it in errors and anchors
/// relative file names (reference data) to its folder.
pub fn load_source(source: &str, path: &Path, overrides: &Overrides) -> Result<Scene, InputError> {
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let builder: Shared = Arc::new(Mutex::new(Builder {
        overrides: overrides.clone(),
        ..Builder::default()
    }));
    let mut engine = sandboxed_engine();
    register(&mut engine, &builder, dir);
    let ast = engine.compile(source).map_err(|e| {
        let pos: Position = e.position();
        let mut err = InputError::new(
            path,
            format!("syntax error: {}", strip_position(&e.to_string())),
        )
        .at(pos.line(), pos.position());
        err.hint = pos.line().and_then(|l| syntax_hint(source, l));
        within(err, source)
    })?;
    engine
        .run_ast(&ast)
        .map_err(|e| within(script_error(path, source, &e), source))?;
    drop(engine);
    let b = Arc::try_unwrap(builder)
        .map(|m| m.into_inner().unwrap_or_else(|p| p.into_inner()))
        .unwrap_or_else(|shared| std::mem::take(&mut *shared.lock().unwrap()));
    finish(b, path)
}

/// Every parameter a sweep or a case sets is one the script declares, and
/// every final bound is on a series column the run writes.
fn check_study(scene: &Scene, declared: &[String]) -> Result<(), InputError> {
    let unknown = |name: &str, func: &str, line: Line| {
        let near = nearest(name, declared.iter().map(String::as_str))
            .map(|n| format!("did you mean `{n}`? "))
            .unwrap_or_default();
        InputError::new(
            &scene.file,
            format!("{func}() sets `{name}`, a parameter the scene never declares"),
        )
        .line(line)
        .hint(format!("{near}declared: {}", declared.join(", ")))
    };
    if let Some(sw) = &scene.sweep {
        let names = sw.axes.iter().map(|(n, _)| n);
        for name in names.chain(sw.variants.iter().flat_map(|v| v.set.keys())) {
            if !declared.contains(name) {
                return Err(unknown(name, "sweep", sw.line));
            }
        }
    }
    for c in &scene.cases {
        for name in c.set.keys() {
            if !declared.contains(name) {
                return Err(unknown(name, "variant", c.line));
            }
        }
    }
    let columns = scene.series_columns();
    for b in &scene.series_bounds {
        if !columns.contains(&b.column) {
            return Err(InputError::new(
                &scene.file,
                format!(
                    "expect_final/expect_max(): the run has no series column \"{}\"",
                    b.column
                ),
            )
            .line(b.line)
            .hint(format!("columns: {}", columns.join(", "))));
        }
    }
    if scene.health.max_wall_penetration.is_some() && scene.tank.is_none() {
        return Err(InputError::new(
            &scene.file,
            "max_wall_penetration() needs a tank to measure from",
        )
        .line(SourceLines::or_first(scene.lines.max_wall_penetration))
        .hint("add tank(...) or remove max_wall_penetration()"));
    }
    Ok(())
}

fn finish(b: Builder, path: &Path) -> Result<Scene, InputError> {
    let declared: Vec<String> = b.params.iter().map(|p| p.name.clone()).collect();
    for name in b.overrides.keys() {
        if !declared.contains(name) {
            let near = nearest(name, declared.iter().map(String::as_str))
                .map(|n| format!("did you mean `{n}`? "))
                .unwrap_or_default();
            return Err(InputError::new(
                path,
                format!("--set {name}=...: the scene declares no parameter `{name}`"),
            )
            .hint(format!("{near}declared: {}", declared.join(", "))));
        }
    }
    let Some((dx, _)) = b.dx else {
        return Err(InputError::new(path, "the particle spacing is never set")
            .line(1)
            .hint("add spacing(dx), e.g. let dx = param(\"dx\", 0.01); spacing(dx);"));
    };
    let Some(t_end) = b.t_end else {
        return Err(InputError::new(path, "the end time is never set")
            .line(1)
            .hint("add run_until(t_end), e.g. run_until(param(\"t_end\", 1.0));"));
    };
    let (kernel, h_over_dx) = b.kernel.unwrap_or((KernelKind::Gaussian, 1.2));
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    let duration = t_end - b.time_origin;
    let scene = Scene {
        name,
        file: path.to_path_buf(),
        params: Params(b.params),
        dx,
        kernel,
        h_over_dx,
        fluid: b.fluid,
        tank: b.tank,
        blocks: b.blocks,
        bodies: b.bodies,
        run: RunControl {
            time_origin: b.time_origin,
            t_end,
            output_every: b.output_every.unwrap_or(duration / 200.0),
            cfl: b.cfl.unwrap_or(0.2),
            skin_over_h: b.skin_over_h.unwrap_or(crate::simulation::SKIN_OVER_H),
            vtk_every: b.vtk_every,
            checkpoint_every: b.checkpoint_every,
            snapshots: b.snapshots,
        },
        probes: b.probes,
        comparisons: b.comparisons,
        health: b.health,
        model: b.model,
        jitter: b.jitter,
        sweep: b.sweep,
        expect: b.expect,
        series_bounds: b.series_bounds,
        cases: b.cases,
        lines: b.lines,
    };
    check_study(&scene, &declared)?;
    scene.validate()?;
    for c in &scene.comparisons {
        crate::reference::Reference::load(c)
            .map_err(|e| InputError::new(&scene.file, e.to_string()).line(c.line))?;
    }
    Ok(scene)
}
