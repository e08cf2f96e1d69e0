//! Where the fluid, walls and bodies are: `tank`, `fluid_block`, `jitter`
//! (the disordered start) and `body`.

use super::args::{
    check_keys, choice, corners, fail, line_of, num, positive, register_corners, text, RhaiResult,
    HINT,
};
use super::{with, Shared};
use crate::body::{BodySpec, Motion, Shape};
use crate::error::did_you_mean;
use crate::scene::{Block, Tank};
use rhai::{Dynamic, Engine, NativeCallContext};

/// `tank(width, height)`, `tank(x0, y0, x1, y1)`.
pub(super) fn tank(engine: &mut Engine, b: &Shared, name: &'static str) {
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
        name,
        move |ctx: NativeCallContext, width: Dynamic, height: Dynamic| -> RhaiResult<()> {
            let width = positive(&ctx, &width, "tank", "width")?;
            let height = positive(&ctx, &height, "tank", "height")?;
            t2(&ctx, 0.0, 0.0, width, height)
        },
    );
    register_corners(engine, name, move |ctx, [x0, y0, x1, y1]| {
        if x1 <= x0 || y1 <= y0 {
            return fail(
                ctx,
                format!("tank(): give x0 < x1 and y0 < y1, got ({x0}, {y0}) and ({x1}, {y1})"),
            );
        }
        set_tank(ctx, x0, y0, x1 - x0, y1 - y0)
    });
}

/// `fluid_block(x0, y0, x1, y1)`, `fluid_block(x0, y0, x1, y1, surface)`.
pub(super) fn fluid_block(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    let add_block = move |ctx: &NativeCallContext, c: [f64; 4], surface: Option<&Dynamic>| {
        let [x0, y0, x1, y1] = c;
        if x1 <= x0 || y1 <= y0 {
            return fail(
                ctx,
                format!("fluid_block(): the corners ({x0}, {y0}) and ({x1}, {y1}) do not span a rectangle{HINT}give x0 < x1 and y0 < y1"),
            );
        }
        let surface = match surface {
            Some(v) => num(ctx, v, "fluid_block", "surface")?,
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
    register_corners(engine, name, move |ctx, c| b4(ctx, c, None));
    engine.register_fn(
        name,
        move |ctx: NativeCallContext,
              x0: Dynamic,
              y0: Dynamic,
              x1: Dynamic,
              y1: Dynamic,
              surface: Dynamic|
              -> RhaiResult<()> {
            let c = corners(&ctx, name, [&x0, &y0, &x1, &y1])?;
            add_block(&ctx, c, Some(&surface))
        },
    );
}

/// `jitter(fraction)`, `jitter(fraction, seed)`.
pub(super) fn jitter(engine: &mut Engine, b: &Shared, name: &'static str) {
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
        name,
        move |ctx: NativeCallContext, f: Dynamic| -> RhaiResult<()> { j1(&ctx, &f, 1) },
    );
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, f: Dynamic, seed: i64| -> RhaiResult<()> {
            set_jitter(&ctx, &f, seed)
        },
    );
}

/// `body(spec)`.
pub(super) fn body(engine: &mut Engine, b: &Shared, name: &'static str) {
    let s = b.clone();
    engine.register_fn(
        name,
        move |ctx: NativeCallContext, spec: rhai::Map| -> RhaiResult<()> {
            let body = body_spec(&ctx, &spec)?;
            with(&s, |b| b.bodies.push(body));
            Ok(())
        },
    );
}

/// The keys `body(#{...})` takes.
const BODY_KEYS: [&str; 19] = [
    "motion",
    "shape",
    "vertices",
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
    "boundary",
    "friction",
];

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
                "body(): the key `shape` is missing (\"circle\", \"rectangle\" or \"polygon\")"
                    .into(),
            )
        }
    };
    // A key of the other shape would be silently ignored.
    let foreign: &[&str] = match shape_name.as_str() {
        "circle" => &["width", "height", "vertices"],
        "rectangle" => &["radius", "vertices"],
        "polygon" => &["radius", "width", "height", "x", "y", "angle"],
        _ => &[],
    };
    if let Some(key) = foreign.iter().find(|k| spec.contains_key(**k)) {
        return fail(
            ctx,
            format!("body(): a {shape_name} has no `{key}`{HINT}a circle takes `radius`, a rectangle `width` and `height` (each with `x`, `y`, `angle`), a polygon `vertices` in the scene's coordinates (its centre is their centroid)"),
        );
    }
    let mut centroid = None;
    let shape = match shape_name.as_str() {
        "circle" => Shape::Circle {
            radius: pos("radius")?,
        },
        "rectangle" => Shape::Rectangle {
            width: pos("width")?,
            height: pos("height")?,
        },
        "polygon" => {
            let (polygon, c) = polygon(ctx, get("vertices"))?;
            centroid = Some([c.x, c.y]);
            Shape::Polygon(std::sync::Arc::new(polygon))
        }
        other => {
            return fail(
                ctx,
                format!(
                    "body(): unknown shape \"{other}\"{}; known: circle, rectangle, polygon",
                    did_you_mean(other, ["circle", "rectangle", "polygon"])
                ),
            )
        }
    };
    let path = match get("motion") {
        None => None,
        Some(v) => match v.read_lock::<rhai::Map>() {
            Some(m) => Some(super::motion::path(ctx, "body", &m, true)?),
            None => {
                return fail(
                    ctx,
                    format!("body(): `motion` must be a map of functions of time, not a {}{HINT}e.g. motion: #{{ x: |t| 0.01 * sin(2.0 * t) }}", v.type_name()),
                )
            }
        },
    };
    // A degree of freedom the path gives takes neither a mode nor an
    // initial velocity.
    if let Some(p) = &path {
        let given: &[(&str, bool)] = &[
            ("translation", p.translates()),
            ("vx", p.translates()),
            ("vy", p.translates()),
            ("rotation", p.rotates()),
            ("omega", p.rotates()),
        ];
        if let Some((key, _)) = given.iter().find(|(k, g)| *g && spec.contains_key(*k)) {
            return fail(
                ctx,
                format!("body(): `{key}` is given by the body's `motion`{HINT}leave `{key}` out; the path sets the motion and its velocity"),
            );
        }
    }
    let motion = |key: &str| -> RhaiResult<Motion> {
        let given = path.as_ref().is_some_and(|p| match key {
            "translation" => p.translates(),
            _ => p.rotates(),
        });
        if given {
            return Ok(Motion::Prescribed);
        }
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
        centre: match centroid {
            Some(c) => c,
            None => [number("x", None)?, number("y", None)?],
        },
        shape,
        angle: number("angle", Some(0.0))?,
        mass,
        inertia,
        velocity: [number("vx", Some(0.0))?, number("vy", Some(0.0))?],
        omega: number("omega", Some(0.0))?,
        translation: motion("translation")?,
        rotation: motion("rotation")?,
        path,
        boundary: match get("boundary") {
            None => None,
            Some(v) => {
                let name = text(ctx, v, "body", "boundary")?;
                Some(super::boundary::model_named(ctx, "body", &name, None)?)
            }
        },
        friction: {
            let mu = number("friction", Some(0.0))?;
            if !(mu >= 0.0 && mu.is_finite()) {
                return fail(
                    ctx,
                    format!("body(): `friction` is a Coulomb coefficient, 0 or more (e.g. 0.3), got {mu}"),
                );
            }
            mu
        },
        line: line_of(ctx),
    })
}

/// The `vertices` of a polygon body: `[[x0, y0], [x1, y1], ...]` in the
/// scene's coordinates, a simple outline of either orientation.
fn polygon(
    ctx: &NativeCallContext,
    vertices: Option<&Dynamic>,
) -> RhaiResult<(crate::polygon::Polygon, crate::dim::Vector)> {
    let example = "e.g. vertices: [[0.0, 0.0], [0.6, 0.28], [-0.6, 0.28]]";
    let Some(v) = vertices else {
        return fail(
            ctx,
            format!("body(): a polygon needs its `vertices`{HINT}{example}"),
        );
    };
    let Some(list) = v.read_lock::<rhai::Array>() else {
        return fail(
            ctx,
            format!(
                "body(): `vertices` must be an array of [x, y] pairs, not a {}{HINT}{example}",
                v.type_name()
            ),
        );
    };
    let mut points = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let pair = p.read_lock::<rhai::Array>();
        match pair.as_deref().map(Vec::as_slice) {
            Some([x, y]) => points.push([
                num(ctx, x, "body", &format!("vertices[{i}][0]"))?,
                num(ctx, y, "body", &format!("vertices[{i}][1]"))?,
            ]),
            _ => {
                return fail(
                    ctx,
                    format!(
                        "body(): vertex {i} of `vertices` is not an [x, y] pair{HINT}{example}"
                    ),
                )
            }
        }
    }
    crate::polygon::Polygon::new(&points).map_err(|e| {
        let hint = match e {
            crate::polygon::Refusal::SelfIntersecting(..) => {
                "list the vertices in order around the outline (a simple polygon: no edge crosses another)"
            }
            _ => example,
        };
        fail::<()>(ctx, format!("body(): {e}{HINT}{hint}")).unwrap_err()
    })
}
