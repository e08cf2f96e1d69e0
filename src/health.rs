//! Health monitors: the checks that stop a run going bad, with a diagnosis.
//!
//! Every step the run checks that positions, velocities, densities and
//! rates are finite, that no particle has left the domain, that the fluid's
//! density deviation stays below the scene's limit and that the time step
//! has not collapsed; where the scene asks, also that no particle has gone
//! through a wall and that the total energy has not grown (`crate::energy`).
//! The first failure found (lowest particle index, so the verdict does not
//! depend on the thread count) stops the run.

use crate::particles::{Kind, Particles};
use rayon::prelude::*;

/// Why a run stopped being healthy: what, where, when.
#[derive(Clone, Debug, PartialEq)]
pub struct Unstable {
    pub reason: String,
}

impl std::fmt::Display for Unstable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.reason)
    }
}

/// The first particle (lowest index) whose state is not finite.
pub fn first_non_finite(ps: &Particles) -> Option<usize> {
    (0..ps.len())
        .into_par_iter()
        .with_min_len(1024)
        .find_first(|&i| {
            !(ps.pos[i].iter().all(|x| x.is_finite())
                && ps.vel[i].iter().all(|x| x.is_finite())
                && ps.acc[i].iter().all(|x| x.is_finite())
                && ps.rho[i].is_finite()
                && ps.drho[i].is_finite()
                && ps.rho[i] > 0.0)
        })
}

/// The first moving particle outside the box [x0, y0, x1, y1].
pub fn first_escaped(ps: &Particles, domain: &[f64; 4]) -> Option<usize> {
    (0..ps.len())
        .into_par_iter()
        .with_min_len(1024)
        .find_first(|&i| {
            let x = ps.pos[i];
            ps.kind[i] != Kind::Wall
                && !(x.x >= domain[0] && x.x <= domain[2] && x.y >= domain[1] && x.y <= domain[3])
        })
}

/// How far (m) `x` is beyond the tank faces [x0, y0, x1] (left wall,
/// floor, right wall; negative inside).
pub fn beyond_walls(x: &crate::dim::Vector, faces: &[f64; 3]) -> f64 {
    (faces[0] - x.x).max(x.x - faces[2]).max(faces[1] - x.y)
}

/// The first moving particle more than `depth` beyond the tank faces.
pub fn first_through_wall(ps: &Particles, faces: &[f64; 3], depth: f64) -> Option<usize> {
    (0..ps.len())
        .into_par_iter()
        .with_min_len(1024)
        .find_first(|&i| ps.kind[i] != Kind::Wall && beyond_walls(&ps.pos[i], faces) > depth)
}

/// max |rho/rho0 - 1| over fluid particles, and the particle where it is
/// (lowest index among equal maxima).
pub fn max_density_deviation(ps: &Particles, rho0: f64) -> (f64, Option<usize>) {
    (0..ps.len())
        .into_par_iter()
        .with_min_len(1024)
        .filter(|&i| ps.kind[i] == Kind::Fluid)
        .map(|i| ((ps.rho[i] / rho0 - 1.0).abs(), Some(i)))
        .reduce(
            || (0.0, None),
            |a, b| match (a.1, b.1) {
                (None, _) => b,
                (_, None) => a,
                (Some(ia), Some(ib)) => {
                    if b.0 > a.0 || (b.0 == a.0 && ib < ia) {
                        b
                    } else {
                        a
                    }
                }
            },
        )
}

/// A particle's description for a diagnosis.
pub fn describe(ps: &Particles, i: usize) -> String {
    let x = ps.pos[i];
    format!(
        "{} particle {} at ({:.4}, {:.4}) m",
        ps.kind[i].name(),
        ps.id[i],
        x.x,
        x.y
    )
}
