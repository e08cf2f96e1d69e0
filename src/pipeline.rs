//! The passes one evaluation of the right-hand side runs, chosen once at
//! setup from what the scene uses.
//!
//! A pass is a gather: for every particle a it sums pair terms over a's
//! neighbours b, in the fixed order of the cell grid, and writes only a's
//! own slot. So passes run in parallel without locks, and the result is
//! the same for any number of threads.
//!
//! Passes of the plain WCSPH model (method.md §1):
//! 1. `continuity`: the density rate (eq. 6), a neighbour sweep;
//! 2. `eos`: P_a from rho_a (eq. 8), and P_a / rho_a^2 for the momentum sum;
//! 3. `momentum`: a neighbour sweep summing the pressure and viscous terms
//!    of eq. 7, plus gravity for fluid particles. The viscous term is
//!    compiled out of the loop when mu = 0 (a const generic), not tested
//!    per pair.
//!
//! The integrator (see `integrator`) runs continuity at the middle of the
//! step and momentum at its end, so they are two sweeps.

use crate::dim::Vector;
use crate::kernel::{CubicSpline, Gaussian, Kernel, KernelKind, WendlandC2};
use crate::neighbours::Grid;
use crate::particles::{Kind, Particles};
use crate::physics::{continuity, eos::Eos, momentum};
use crate::scene::Scene;
use rayon::prelude::*;

/// Particles per rayon task: large enough to amortise scheduling.
const CHUNK: usize = 256;

/// The right-hand side of a scene, with its constants.
#[derive(Clone, Debug)]
pub struct Pipeline {
    pub kernel: KernelKind,
    /// Smoothing length h (m).
    pub h: f64,
    pub rho0: f64,
    pub c: f64,
    pub mu: f64,
    pub gravity: Vector,
    pub eos: Eos,
    /// Whether the scene has rigid bodies (the body reduction and motion run).
    pub bodies: bool,
    /// P / rho^2 per particle, written by the eos pass.
    p_rho2: Vec<f64>,
}

impl Pipeline {
    pub fn new(scene: &Scene) -> Self {
        Pipeline {
            kernel: scene.kernel,
            h: scene.h(),
            rho0: scene.fluid.rho0,
            c: scene.fluid.c,
            mu: scene.fluid.mu,
            gravity: scene.fluid.gravity(),
            eos: scene.fluid.eos,
            bodies: !scene.bodies.is_empty(),
            p_rho2: Vec::new(),
        }
    }

    /// Whether the viscous term runs (mu > 0).
    pub fn viscous(&self) -> bool {
        self.mu > 0.0
    }

    /// The neighbour search radius: the kernel's support.
    pub fn support(&self) -> f64 {
        self.kernel.support_over_h() * self.h
    }

    /// The passes and terms this pipeline runs, in order.
    pub fn terms(&self) -> Vec<&'static str> {
        let mut t = vec!["continuity", "eos", "pressure"];
        if self.viscous() {
            t.push("viscosity");
        }
        if self.gravity != Vector::zeros() {
            t.push("gravity");
        }
        if self.bodies {
            t.push("body");
        }
        t
    }

    /// The continuity pass (eq. 6): d rho/dt of every particle, with the
    /// velocities `ps.vel_half`. `grid` must hold the particles' neighbours.
    pub fn continuity(&self, ps: &mut Particles, grid: &Grid) {
        match self.kernel {
            KernelKind::Gaussian => continuity(&Gaussian::new(self.h), self, ps, grid),
            KernelKind::WendlandC2 => continuity(&WendlandC2::new(self.h), self, ps, grid),
            KernelKind::CubicSpline => continuity(&CubicSpline::new(self.h), self, ps, grid),
        }
    }

    /// The equation of state, then the momentum pass (eq. 7): du/dt of
    /// every fluid and body particle at the current densities, with the
    /// velocities `ps.vel_half` in the viscous term.
    pub fn momentum(&mut self, ps: &mut Particles, grid: &Grid) {
        self.eos_pass(ps);
        match self.kernel {
            KernelKind::Gaussian => self.momentum_with(Gaussian::new(self.h), ps, grid),
            KernelKind::WendlandC2 => self.momentum_with(WendlandC2::new(self.h), ps, grid),
            KernelKind::CubicSpline => self.momentum_with(CubicSpline::new(self.h), ps, grid),
        }
    }

    /// Pass 1: the equation of state (method.md eq. 8, or Tait).
    pub fn eos_pass(&mut self, ps: &mut Particles) {
        let (rho0, c) = (self.rho0, self.c);
        self.p_rho2.resize(ps.len(), 0.0);
        let out = ps.p.par_iter_mut().zip(self.p_rho2.par_iter_mut());
        let rho = ps.rho.par_iter();
        match self.eos {
            Eos::Linear => out.zip(rho).with_min_len(CHUNK).for_each(|((p, pr2), &r)| {
                *p = c * c * (r - rho0);
                *pr2 = *p / (r * r);
            }),
            Eos::Tait => out.zip(rho).with_min_len(CHUNK).for_each(|((p, pr2), &r)| {
                *p = Eos::Tait.pressure(r, rho0, c);
                *pr2 = *p / (r * r);
            }),
        }
    }

    fn momentum_with<K: Kernel>(&self, k: K, ps: &mut Particles, grid: &Grid) {
        if self.viscous() {
            momentum::<K, true>(&k, self, ps, grid);
        } else {
            momentum::<K, false>(&k, self, ps, grid);
        }
    }
}

/// The continuity pass (method.md eq. 6), for every particle a (walls too:
/// dynamic boundary particles evolve their density):
///   drho_a = sum_b m_b u_ab . grad_a W_ab
/// The self pair contributes nothing (u_aa = 0) and is not skipped.
fn continuity<K: Kernel>(k: &K, pl: &Pipeline, ps: &mut Particles, grid: &Grid) {
    let support2 = pl.support() * pl.support();
    let (pos, vel, mass) = (&ps.pos, &ps.vel_half, &ps.mass);
    ps.drho
        .par_iter_mut()
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(a, drho)| {
            let va = vel[a];
            let mut sum = 0.0;
            grid.for_each_neighbour(a, pos, support2, |b, r_ab, r2| {
                let grad = r_ab * k.grad_factor_sq(r2);
                sum += continuity::density_rate(mass[b], &(va - vel[b]), &grad);
            });
            *drho = sum;
        });
}

/// The momentum pass (method.md eq. 7), for every fluid and body particle a:
///   acc_a = g [a is fluid] - sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab
///           + [VISCOUS] sum_b 2 mu m_b (r_ab . grad_a W_ab) / (rho_a rho_b (r_ab^2 + 0.01 h^2)) u_ab
/// For a body particle the sum runs over fluid and wall neighbours only,
/// without gravity: f_a of method.md §4, summed into the body's force.
/// Wall particles never move: their acceleration is not computed (left 0).
/// The self pair contributes nothing (grad W = 0 at r = 0) and is not skipped.
fn momentum<K: Kernel, const VISCOUS: bool>(k: &K, pl: &Pipeline, ps: &mut Particles, grid: &Grid) {
    let support2 = pl.support() * pl.support();
    let eta2 = 0.01 * pl.h * pl.h;
    let (mu, g) = (pl.mu, pl.gravity);
    let (pos, vel, rho, mass, kind) = (&ps.pos, &ps.vel_half, &ps.rho, &ps.mass, &ps.kind);
    let p_rho2 = &pl.p_rho2;
    ps.acc
        .par_iter_mut()
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(a, acc)| {
            if kind[a] == Kind::Wall {
                *acc = Vector::zeros();
                return;
            }
            let (va, rho_a, pa_rho2) = (vel[a], rho[a], p_rho2[a]);
            // A body particle feels only fluid and walls (method.md §4).
            let body_a = kind[a] == Kind::Body;
            let mut sum = Vector::zeros();
            grid.for_each_neighbour(a, pos, support2, |b, r_ab, r2| {
                if body_a && kind[b] == Kind::Body {
                    return;
                }
                let grad = r_ab * k.grad_factor_sq(r2);
                let m_b = mass[b];
                sum += momentum::pressure(m_b, pa_rho2, p_rho2[b], &grad);
                if VISCOUS {
                    let u_ab = va - vel[b];
                    sum +=
                        momentum::viscosity(mu, m_b, rho_a, rho[b], &r_ab, r2, eta2, &grad, &u_ab);
                }
            });
            if kind[a] == Kind::Fluid {
                sum += g;
            }
            *acc = sum;
        });
}
