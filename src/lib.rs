//! # splashdown
//!
//! Weakly compressible SPH (smoothed particle hydrodynamics) for
//! free-surface flow, after Yang, Peng & Liu (2011), restated with
//! equation numbers in `docs/method.md`:
//!
//! - a scene is a Rhai script ([`scene`]) that declares its parameters,
//!   the fluid, the tank and the blocks of water, the run control, the
//!   probes and the reference data to compare with;
//! - [`setup`] lays out the particles ([`particles`]): fluid on a lattice in
//!   hydrostatic balance, walls as three layers of dynamic boundary
//!   particles ([`boundary`]), and rigid bodies as three layers of body
//!   particles moving with the body ([`body`]);
//! - every step ([`simulation`]) keeps the neighbour list ([`neighbours`])
//!   valid, rebuilding it when its skin is used up, runs the passes of the
//!   [`pipeline`] (equation of state, continuity and momentum from
//!   [`physics`], with a kernel from [`kernel`]), integrates with the
//!   leapfrog ([`integrator`]), moves the bodies by the force and torque
//!   their particles receive and their [`contact`] with the walls and each
//!   other, and checks the run's [`health`];
//! - at output instants [`probe`] samples the series; at the end the
//!   [`run`] job compares with the [`reference`] data and writes the
//!   [`output`]s: `series.csv`, `summary.json`, plots and snapshots.
//!
//! - the [`harness`] runs a scene many times: [`sweep`](harness::sweep)
//!   (error against wall time over variants and resolutions, with the
//!   observed order of convergence) and [`stability`](harness::stability)
//!   (stiff and extreme cases, each with the verdict it expects, judged by
//!   the [`health`] bounds and the [`energy`] drift).
//!
//! Every pass is a gather in a fixed order, so results do not depend on the
//! number of threads.

pub mod body;
pub mod boundary;
pub mod checkpoint;
pub mod contact;
pub mod dim;
pub mod energy;
pub mod error;
pub mod harness;
pub mod health;
pub mod integrator;
pub mod kernel;
pub mod lanes;
pub mod model;
pub mod motion;
pub mod neighbours;
pub mod output;
pub mod particles;
pub mod physics;
pub mod pipeline;
pub mod polygon;
pub mod probe;
pub mod reference;
pub mod run;
pub mod scene;
pub mod setup;
pub mod simulation;
pub mod workers;

pub use error::{Error, InputError};
pub use scene::Scene;

/// Runs `f` on a rayon pool of `threads` threads (all cores when `None`).
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> T {
    match rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
    {
        Ok(pool) => pool.install(f),
        Err(_) => f(),
    }
}
