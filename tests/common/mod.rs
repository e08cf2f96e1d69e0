//! Helpers shared by the integration tests.
#![allow(dead_code)]

use splashdown::run::{self, Outcome, RunOptions};
use splashdown::scene::{self, params::Overrides};
use splashdown::Scene;
use std::path::{Path, PathBuf};

pub fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name)
}

/// A simulation of `name` with `set`, advanced `steps` steps.
pub fn advanced(
    name: &str,
    set: &[(&str, &str)],
    steps: usize,
) -> splashdown::simulation::Simulation {
    let scene = load(name, set);
    let mut sim = splashdown::simulation::Simulation::new(&scene).unwrap();
    for _ in 0..steps {
        sim.step(f64::INFINITY).unwrap();
    }
    sim
}

pub fn load(name: &str, set: &[(&str, &str)]) -> Scene {
    let overrides: Overrides = set
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    scene::load(&scenario(name), &overrides).unwrap_or_else(|e| panic!("{e}"))
}

pub fn run_in(scene: &Scene, dir: &Path) -> Outcome {
    run::run(
        scene,
        &RunOptions {
            out: dir.to_path_buf(),
            progress: false,
            ..RunOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// A snapshot CSV's rows: (kind, x, y, vx, vy, rho, p).
pub fn read_snapshot(path: &Path) -> Vec<(String, [f64; 6])> {
    let mut r = csv::Reader::from_path(path).unwrap();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            let f = |i: usize| rec[i].parse::<f64>().unwrap();
            (rec[1].to_string(), [f(2), f(3), f(4), f(5), f(6), f(7)])
        })
        .collect()
}

/// A small deterministic generator (a 64-bit LCG, no external crate).
pub struct Lcg(pub u64);
impl Lcg {
    /// Uniform in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [-1, 1).
    pub fn symmetric(&mut self) -> f64 {
        2.0 * self.next() - 1.0
    }
}

/// A scene from a script's text, written as `scene.rhai` into `dir`.
pub fn scene_from(source: &str, dir: &Path) -> Scene {
    let path = dir.join("scene.rhai");
    std::fs::write(&path, source).unwrap();
    scene::load_source(source, &path, &Default::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// One column of a series read by `splashdown::output::series::read`.
pub fn column(data: &(Vec<String>, Vec<Vec<f64>>), name: &str) -> Vec<f64> {
    let i = data.0.iter().position(|c| c == name).unwrap();
    data.1.iter().map(|r| r[i]).collect()
}

/// The error a scene's text is refused with (named `scene.rhai`).
pub fn refusal(source: &str) -> splashdown::InputError {
    match scene::load_source(source, Path::new("scene.rhai"), &Default::default()) {
        Ok(_) => panic!("loaded:\n{source}"),
        Err(e) => e,
    }
}
