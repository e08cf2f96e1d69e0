//! Prescribed motion (docs/method.md §4.2): a path given in the scene as
//! functions of time, for a body (`body(#{ motion: #{...} })`) or for the
//! tank (`tank_motion`).
//!
//! Each degree of freedom (x, y, angle) is given either as its
//! displacement from the initial pose (`x`, `y`, `angle`, m or rad) or as
//! its velocity (`vx`, `vy`, `omega`), each a Rhai function of the
//! reported time t (s), e.g. `x: |t| 0.01 * sin(2.0 * t)`, or a number for
//! a constant. The velocity and acceleration of a given displacement, and
//! the acceleration of a given velocity, are central differences with a
//! step of `DELTA` (errors about DELTA^2 f'''/6, far below the leapfrog's
//! own). A displaced degree of freedom is placed where its path says at
//! every drift; a velocity one drifts at the path's mid-step velocity.
//! `translation: "prescribed"`, the body's initial velocity kept, is the
//! path `vx: vx0, vy: vy0` (and is run as before, bit for bit).
//!
//! The script's functions are evaluated by a sandboxed engine of their own
//! (no scene functions) holding the script's compiled text; each call
//! costs a few microseconds (measured in `tests/motion.rs`), a path
//! about ten calls per degree of freedom per step.

use rhai::{Engine, FnPtr, AST};
use std::sync::Arc;

/// How many times over the run `Path::check` evaluates a path.
pub const CHECKS: usize = 200;

/// Step of the central differences (s).
pub const DELTA: f64 = 1.0e-5;

/// The engine and compiled script the path functions run in.
pub struct Script {
    pub engine: Engine,
    pub ast: AST,
}

/// One function of time.
#[derive(Clone)]
pub enum Function {
    Constant(f64),
    /// A script function; its engine is attached once the script has run,
    /// and its values at the times `Path::check` tries are kept: they stand
    /// for the function in `Debug` and `==` (a restart's fingerprint), since
    /// a closure's name differs from process to process.
    Script {
        f: FnPtr,
        script: Option<Arc<Script>>,
        samples: Vec<f64>,
    },
}

impl std::fmt::Debug for Function {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Function::Constant(c) => write!(f, "{c}"),
            Function::Script { samples, .. } => write!(f, "function of t {samples:?}"),
        }
    }
}

impl PartialEq for Function {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Function::Constant(a), Function::Constant(b)) => a == b,
            (Function::Script { samples: a, .. }, Function::Script { samples: b, .. }) => a == b,
            _ => false,
        }
    }
}

impl Function {
    /// Its value at t, or why there is none.
    pub fn at(&self, t: f64) -> Result<f64, String> {
        match self {
            Function::Constant(c) => Ok(*c),
            Function::Script { f, script, .. } => {
                let Some(s) = script else {
                    return Err("the path function was called before the script ran".into());
                };
                let v: rhai::Dynamic = f
                    .call(&s.engine, &s.ast, (t,))
                    .map_err(|e| format!("at t = {t} s: {e}"))?;
                let x = v
                    .as_float()
                    .or_else(|_| v.as_int().map(|i| i as f64))
                    .map_err(|_| {
                        format!("at t = {t} s it returned a {}, not a number", v.type_name())
                    })?;
                if x.is_finite() {
                    Ok(x)
                } else {
                    Err(format!("at t = {t} s it returned {x}"))
                }
            }
        }
    }

    fn attach(&mut self, s: &Arc<Script>) {
        if let Function::Script { script, .. } = self {
            *script = Some(s.clone());
        }
    }

    fn keep(&mut self, value: f64) {
        if let Function::Script { samples, .. } = self {
            samples.push(value);
        }
    }
}

/// How one degree of freedom is given.
#[derive(Clone, Debug, PartialEq)]
pub enum Given {
    /// Its displacement from the initial pose (m or rad).
    Displacement(Function),
    /// Its velocity (m/s or rad/s).
    Velocity(Function),
}

/// Displacement (if given), velocity and acceleration of one degree of
/// freedom at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub displacement: Option<f64>,
    pub velocity: f64,
    pub acceleration: f64,
}

impl Given {
    pub fn state(&self, t: f64) -> Result<State, String> {
        let d = DELTA;
        match self {
            Given::Displacement(f) => {
                let (a, b, c) = (f.at(t - d)?, f.at(t)?, f.at(t + d)?);
                Ok(State {
                    displacement: Some(b),
                    velocity: (c - a) / (2.0 * d),
                    acceleration: (c - 2.0 * b + a) / (d * d),
                })
            }
            Given::Velocity(f) => {
                let (a, b, c) = (f.at(t - d)?, f.at(t)?, f.at(t + d)?);
                Ok(State {
                    displacement: None,
                    velocity: b,
                    acceleration: (c - a) / (2.0 * d),
                })
            }
        }
    }

    /// The velocity alone (two calls fewer for a velocity).
    pub fn velocity(&self, t: f64) -> Result<f64, String> {
        match self {
            Given::Velocity(f) => f.at(t),
            g => g.state(t).map(|s| s.velocity),
        }
    }

    /// The displacement, for a displacement.
    pub fn displacement(&self, t: f64) -> Result<Option<f64>, String> {
        match self {
            Given::Displacement(f) => f.at(t).map(Some),
            Given::Velocity(_) => Ok(None),
        }
    }

    fn attach(&mut self, s: &Arc<Script>) {
        self.function().attach(s);
    }

    fn function(&mut self) -> &mut Function {
        match self {
            Given::Displacement(f) | Given::Velocity(f) => f,
        }
    }
}

/// A prescribed path: each degree of freedom given or not.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    pub x: Option<Given>,
    pub y: Option<Given>,
    pub angle: Option<Given>,
}

impl Path {
    /// Whether the path moves the centre (x or y given; the other then stands still).
    pub fn translates(&self) -> bool {
        self.x.is_some() || self.y.is_some()
    }

    pub fn rotates(&self) -> bool {
        self.angle.is_some()
    }

    /// Attaches the engine the script's functions run in.
    pub fn attach(&mut self, s: &Arc<Script>) {
        for g in [&mut self.x, &mut self.y, &mut self.angle]
            .into_iter()
            .flatten()
        {
            g.attach(s);
        }
    }

    /// The state of each translation component (zeros where not given).
    pub fn translation(&self, t: f64) -> Result<[State; 2], String> {
        let still = State {
            displacement: Some(0.0),
            velocity: 0.0,
            acceleration: 0.0,
        };
        let s = |g: &Option<Given>| g.as_ref().map_or(Ok(still), |g| g.state(t));
        Ok([s(&self.x)?, s(&self.y)?])
    }

    /// Checks every function: a number at the start time t0 and at
    /// `CHECKS` times evenly spread to `t_end`, and a displacement of zero
    /// at t0 (the path starts at the initial pose). A function that fails
    /// between those times stops the run when it does.
    pub fn check(&mut self, t0: f64, t_end: f64) -> Result<(), String> {
        for (name, g) in [
            ("x", &mut self.x),
            ("y", &mut self.y),
            ("angle", &mut self.angle),
        ] {
            let Some(g) = g else { continue };
            for i in 1..=CHECKS {
                let t = t0 + (t_end - t0) * i as f64 / CHECKS as f64;
                g.state(t).map_err(|e| format!("`{name}`: {e}"))?;
                let v = g.function().at(t).map_err(|e| format!("`{name}`: {e}"))?;
                g.function().keep(v);
            }
            let s = g.state(t0).map_err(|e| format!("`{name}`: {e}"))?;
            if let Some(d) = s.displacement {
                if d.abs() > 1e-12 {
                    return Err(format!(
                        "`{name}` is the displacement from the initial pose and must be 0 at the start (t = {t0} s), got {d}"
                    ));
                }
            }
        }
        Ok(())
    }
}
