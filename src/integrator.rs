//! Time integration: the seed's leapfrog, with the usual time-step limits.
//!
//! Leapfrog in kick-drift-kick form (velocity Verlet), one evaluation of
//! the right-hand side per step:
//!   u^{n+1/2}   = u^n + dt/2 a^n,          rho^{n+1/2} = rho^n + dt/2 (drho/dt)^n
//!   x^{n+1}     = x^n + dt u^{n+1/2}
//!   evaluate a^{n+1}, (drho/dt)^{n+1} at x^{n+1} with the predicted
//!               u* = u^{n+1/2} + dt/2 a^n and rho* = rho^{n+1/2} + dt/2 (drho/dt)^n
//!   u^{n+1}     = u^{n+1/2} + dt/2 a^{n+1}, rho^{n+1} = rho^{n+1/2} + dt/2 (drho/dt)^{n+1}
//! Wall particles keep x and u (= 0) and evolve only their density.
//!
//! Time-step limits (Monaghan 1992; Morris et al. 1997), all scaled by the
//! Courant number C of the scene:
//!   dt_cfl   = C h / (c + |u|_max)
//!   dt_force = C sqrt(h / |a|_max)
//!   dt_visc  = C/2 h^2 / nu            (= 0.125 h^2 / nu at C = 0.25)

use crate::particles::{Kind, Particles};
use rayon::prelude::*;

const CHUNK: usize = 1024;

/// The first kick and the drift, and the prediction of u and rho at the
/// end of the step for the next evaluation.
pub fn kick_drift(ps: &mut Particles, dt: f64) {
    let half = 0.5 * dt;
    ps.pos
        .par_iter_mut()
        .zip(ps.vel.par_iter_mut())
        .zip(ps.vel_half.par_iter_mut())
        .zip(ps.rho.par_iter_mut())
        .zip(ps.rho_half.par_iter_mut())
        .zip(ps.acc.par_iter().zip(ps.drho.par_iter()))
        .zip(ps.kind.par_iter())
        .with_min_len(CHUNK)
        .for_each(|((((((x, u), uh), rho), rh), (a, dr)), kind)| {
            *rh = *rho + half * dr;
            *rho = *rh + half * dr;
            if *kind == Kind::Fluid {
                *uh = *u + a * half;
                *x += *uh * dt;
                *u = *uh + a * half;
            }
        });
}

/// The second kick, with the rates just evaluated at the end of the step.
pub fn kick(ps: &mut Particles, dt: f64) {
    let half = 0.5 * dt;
    ps.vel
        .par_iter_mut()
        .zip(ps.vel_half.par_iter())
        .zip(ps.rho.par_iter_mut())
        .zip(ps.rho_half.par_iter())
        .zip(ps.acc.par_iter().zip(ps.drho.par_iter()))
        .zip(ps.kind.par_iter())
        .with_min_len(CHUNK)
        .for_each(|(((((u, uh), rho), rh), (a, dr)), kind)| {
            *rho = rh + half * dr;
            if *kind == Kind::Fluid {
                *u = uh + a * half;
            }
        });
}

/// The constants of the time-step limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLimits {
    /// Courant number C.
    pub cfl: f64,
    /// Smoothing length h (m).
    pub h: f64,
    /// Sound speed c (m/s).
    pub c: f64,
    /// Kinematic viscosity nu = mu / rho0 (m^2/s).
    pub nu: f64,
}

impl StepLimits {
    /// The largest stable dt for the given largest speed and acceleration.
    pub fn dt(&self, u_max: f64, a_max: f64) -> f64 {
        let cfl = self.cfl * self.h / (self.c + u_max);
        let force = if a_max > 0.0 {
            self.cfl * (self.h / a_max).sqrt()
        } else {
            f64::INFINITY
        };
        let visc = if self.nu > 0.0 {
            0.5 * self.cfl * self.h * self.h / self.nu
        } else {
            f64::INFINITY
        };
        cfl.min(force).min(visc)
    }
}

/// Largest speed and acceleration over moving particles.
pub fn extremes(ps: &Particles) -> (f64, f64) {
    let (u2, a2) = ps
        .vel
        .par_iter()
        .zip(ps.acc.par_iter())
        .zip(ps.kind.par_iter())
        .with_min_len(CHUNK)
        .filter(|(_, k)| **k != Kind::Wall)
        .map(|((u, a), _)| (u.norm_squared(), a.norm_squared()))
        .reduce(|| (0.0, 0.0), |x, y| (x.0.max(y.0), x.1.max(y.1)));
    (u2.sqrt(), a2.sqrt())
}
