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

/// What one pass over the particles finds after a step (`scan`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scan {
    /// The first particle (lowest index) whose state is not finite.
    pub non_finite: Option<usize>,
    /// max |rho/rho0 - 1| over fluid particles, and where (lowest index
    /// among equal maxima).
    pub density_deviation: f64,
    pub deviation_at: Option<usize>,
    /// Largest speed over moving particles, largest acceleration over fluid
    /// particles (a body particle's acceleration is its share of the force
    /// on the body, not its own motion).
    pub u_max: f64,
    pub a_max: f64,
}

impl Scan {
    fn empty() -> Self {
        Scan {
            non_finite: None,
            density_deviation: 0.0,
            deviation_at: None,
            u_max: 0.0,
            a_max: 0.0,
        }
    }

    /// The scan of two runs of particles, `self` before `other`: every
    /// choice is by value, then by lowest index, so the result does not
    /// depend on how the particles were split among threads.
    fn join(self, other: Scan) -> Scan {
        let non_finite = match (self.non_finite, other.non_finite) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        let take_other = match (self.deviation_at, other.deviation_at) {
            (None, _) => true,
            (_, None) => false,
            (Some(a), Some(b)) => {
                other.density_deviation > self.density_deviation
                    || (other.density_deviation == self.density_deviation && b < a)
            }
        };
        let (density_deviation, deviation_at) = if take_other {
            (other.density_deviation, other.deviation_at)
        } else {
            (self.density_deviation, self.deviation_at)
        };
        Scan {
            non_finite,
            density_deviation,
            deviation_at,
            u_max: self.u_max.max(other.u_max),
            a_max: self.a_max.max(other.a_max),
        }
    }
}

/// Particles per task of the health passes.
const CHUNK: usize = 2048;

/// One parallel pass for the checks after a step: the first non-finite
/// particle, the largest density deviation, the largest speed and
/// acceleration (three passes fused in one).
pub fn scan(ps: &Particles, rho0: f64) -> Scan {
    let n = ps.len();
    (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| scan_run(ps, rho0, c * CHUNK..((c + 1) * CHUNK).min(n)))
        .reduce(Scan::empty, Scan::join)
}

/// `scan` of particles `run`, in index order.
fn scan_run(ps: &Particles, rho0: f64, run: std::ops::Range<usize>) -> Scan {
    let mut non_finite = usize::MAX;
    let (mut dev_max, mut dev_at) = (-1.0, usize::MAX);
    let (mut u2_max, mut a2_max) = (0.0f64, 0.0f64);
    for i in run {
        let (x, u, a, rho) = (ps.pos[i], ps.vel[i], ps.acc[i], ps.rho[i]);
        // v * 0 is 0 for finite v and NaN for an infinity or a NaN.
        let zero =
            (x.x + x.y) * 0.0 + (u.x + u.y) * 0.0 + (a.x + a.y) * 0.0 + (rho + ps.drho[i]) * 0.0;
        if !(zero == 0.0 && rho > 0.0) && non_finite == usize::MAX {
            non_finite = i;
        }
        let kind = ps.kind[i];
        let fluid = kind == Kind::Fluid;
        let dev = (rho / rho0 - 1.0).abs();
        if fluid && dev > dev_max {
            (dev_max, dev_at) = (dev, i);
        }
        let a2 = if fluid { a.norm_squared() } else { 0.0 };
        let u2 = if crate::boundary::moves(kind) {
            u.norm_squared()
        } else {
            0.0
        };
        a2_max = a2_max.max(a2);
        u2_max = u2_max.max(u2);
    }
    let some = |i: usize| (i != usize::MAX).then_some(i);
    Scan {
        non_finite: some(non_finite),
        density_deviation: dev_max.max(0.0),
        deviation_at: some(dev_at),
        u_max: u2_max.sqrt(),
        a_max: a2_max.sqrt(),
    }
}

/// The first moving particle outside the box [x0, y0, x1, y1].
pub fn first_escaped(ps: &Particles, domain: &[f64; 4]) -> Option<usize> {
    first_where(ps.len(), |i| {
        let x = ps.pos[i];
        crate::boundary::moves(ps.kind[i])
            && !(x.x >= domain[0] && x.x <= domain[2] && x.y >= domain[1] && x.y <= domain[3])
    })
}

/// The first moving particle more than `depth` deep in the tank's walls
/// (`Faces::depth_in_walls`: inside the solid behind a face, not over a
/// wall or on its top).
pub fn first_through_wall(
    ps: &Particles,
    faces: &crate::boundary::Faces,
    depth: f64,
) -> Option<usize> {
    first_where(ps.len(), |i| {
        crate::boundary::moves(ps.kind[i]) && faces.depth_in_walls(&ps.pos[i]) > depth
    })
}

/// The first i < n where `hit(i)`: runs of `CHUNK` particles in
/// parallel, each a plain loop, the first run with a hit deciding. (Rayon's
/// `find_first` over the particles themselves tests its shared state at
/// every particle: 6 % of the seed case's samples at dx = 1 cm, for two
/// scans a step.)
fn first_where(n: usize, hit: impl Fn(usize) -> bool + Sync) -> Option<usize> {
    (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .find_map_first(|c| (c * CHUNK..((c + 1) * CHUNK).min(n)).find(|&i| hit(i)))
}

/// What a stop on the density limit measured at particle `i`: whether it
/// was compressed or stretched, its speed, the fastest fluid particle's,
/// and the sound speed `c` (m/s) against the rule c >= 10 |u|max
/// (docs/method.md §7), for the stop's diagnosis.
pub fn density_hint(ps: &Particles, i: usize, rho0: f64, c: f64) -> String {
    let state = if ps.rho[i] > rho0 {
        "compressed"
    } else {
        "stretched"
    };
    let fastest = (ps.vel.iter().zip(&ps.kind))
        .filter(|(_, k)| **k == Kind::Fluid)
        .map(|(u, _)| u.norm())
        .fold(0.0, f64::max);
    let rule = 10.0 * fastest;
    // c to three decimals, without trailing zeros (40, 4.6, 44.272).
    let c_shown = format!("{c:.3}");
    let c_shown = c_shown.trim_end_matches('0').trim_end_matches('.');
    let verdict = if c < rule {
        format!("below the {rule:.0} m/s that c >= 10 |u|max asks: the sound speed is too low for the flow")
    } else {
        format!("which meets c >= 10 |u|max ({rule:.0} m/s), yet the sound speed may still be too low for the flow")
    };
    format!(
        "{state}, moving at {:.2} m/s; the fastest fluid particle moves at {fastest:.2} m/s and c = {c_shown} m/s, {verdict}",
        ps.vel[i].norm(),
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
