//! The sandboxed engine, and loading a script into a `Scene`.

use super::arithmetic::register_arithmetic;
use super::diagnostics::{script_error, strip_position, syntax_hint, within};
use super::{register, Builder, Shared};
use crate::error::{nearest, InputError};
use crate::scene::params::{Overrides, Params};
use crate::scene::{Line, RunControl, Scene, SourceLines};
use rhai::{Engine, Position};
use std::path::Path;
use std::sync::{Arc, Mutex};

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
    let builder: Shared = Arc::new(Mutex::new(Builder {
        overrides: overrides.clone(),
        dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
        ..Builder::default()
    }));
    let mut engine = sandboxed_engine();
    register(&mut engine, &builder);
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
    let mut b = Arc::try_unwrap(builder)
        .map(|m| m.into_inner().unwrap_or_else(|p| p.into_inner()))
        .unwrap_or_else(|shared| std::mem::take(&mut *shared.lock().unwrap()));
    attach_paths(&mut b, ast, path)?;
    finish(b, path)
}

/// Gives the path functions of the bodies and the tank an engine of their
/// own (the sandbox, without the scene functions) and the compiled script,
/// checks them at the start time, and sets each path body's initial
/// velocity from its path.
fn attach_paths(b: &mut Builder, ast: rhai::AST, path: &Path) -> Result<(), InputError> {
    let any = b.tank_motion.is_some() || b.bodies.iter().any(|s| s.path.is_some());
    if !any {
        return Ok(());
    }
    let script = Arc::new(crate::motion::Script {
        engine: sandboxed_engine(),
        ast,
    });
    let t0 = b.time_origin;
    let t_end = b.t_end.unwrap_or(t0);
    let refuse = |line: Line, what: &str, e: String| {
        InputError::new(path, format!("{what}: {e}"))
            .line(line)
            .hint(
            "each function takes the time t (s) and returns a number; a displacement starts at 0",
        )
    };
    if let Some((p, line)) = &mut b.tank_motion {
        if b.tank.is_none() {
            return Err(
                InputError::new(path, "tank_motion(): the scene has no tank to move")
                    .line(*line)
                    .hint("add tank(...) before tank_motion(...)"),
            );
        }
        p.attach(&script);
        p.check(t0, t_end)
            .map_err(|e| refuse(*line, "tank_motion()", e))?;
    }
    for s in &mut b.bodies {
        let Some(p) = &mut s.path else { continue };
        p.attach(&script);
        p.check(t0, t_end)
            .map_err(|e| refuse(s.line, "body(): its motion", e))?;
        let [x, y] = p
            .translation(t0)
            .map_err(|e| refuse(s.line, "body(): its motion", e))?;
        if p.translates() {
            s.velocity = [x.velocity, y.velocity];
        }
        if let Some(a) = &p.angle {
            s.omega = a
                .velocity(t0)
                .map_err(|e| refuse(s.line, "body(): its motion", e))?;
        }
    }
    Ok(())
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
    let (kernel, h_over_dx) = b.kernel.unwrap_or(crate::kernel::DEFAULT_KERNEL);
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
        tank_motion: b.tank_motion.map(|(p, _)| p),
        blocks: b.blocks,
        bodies: b.bodies,
        run: RunControl {
            time_origin: b.time_origin,
            t_end,
            output_every: b.output_every.unwrap_or(duration / 200.0),
            cfl: b.cfl.unwrap_or(0.2),
            integrator: b.integrator,
            skin_over_h: b.skin_over_h.unwrap_or(crate::kernel::SKIN_OVER_H),
            vtk_every: b.vtk_every,
            checkpoint_every: b.checkpoint_every,
            snapshots: b.snapshots,
        },
        probes: b.probes,
        comparisons: b.comparisons,
        frequency_checks: b.frequency_checks,
        wave_height_checks: b.wave_height_checks,
        health: b.health,
        model: b.model,
        boundary: b.boundary.unwrap_or(crate::boundary::Model::Dbc),
        no_penetration: b.no_penetration,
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
