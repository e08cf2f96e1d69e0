//! The passes one evaluation of the right-hand side runs, chosen once at
//! setup from what the scene uses.
//!
//! A pass is a gather: for every particle a it sums pair terms over a's
//! neighbours b, in the fixed order of the cell grid, and writes only a's
//! own slot. So passes run in parallel without locks, and the result is
//! the same for any number of threads.
//!
//! Passes of the plain WCSPH model (method.md §1):
//! 1. `eos`: P_a from rho_a (eq. 8), and P_a / rho_a^2 for the momentum sum;
//! 2. `forces`: one neighbour sweep summing the continuity rate (eq. 6) and
//!    the momentum equation's pressure and viscous terms (eq. 7), plus
//!    gravity for fluid particles. The viscous term is compiled out of the
//!    loop when mu = 0 (a const generic), not tested per pair.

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
        let mut t = vec!["eos", "continuity", "pressure"];
        if self.viscous() {
            t.push("viscosity");
        }
        if self.gravity != Vector::zeros() {
            t.push("gravity");
        }
        t
    }

    /// Evaluates d rho/dt and du/dt of every particle at the current state.
    /// `grid` must have been built on the particles' current positions.
    pub fn evaluate(&mut self, ps: &mut Particles, grid: &Grid) {
        self.eos_pass(ps);
        match self.kernel {
            KernelKind::Gaussian => self.forces_with(Gaussian::new(self.h), ps, grid),
            KernelKind::WendlandC2 => self.forces_with(WendlandC2::new(self.h), ps, grid),
            KernelKind::CubicSpline => self.forces_with(CubicSpline::new(self.h), ps, grid),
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

    fn forces_with<K: Kernel>(&self, k: K, ps: &mut Particles, grid: &Grid) {
        if self.viscous() {
            forces::<K, true>(&k, self, ps, grid);
        } else {
            forces::<K, false>(&k, self, ps, grid);
        }
    }
}

/// Pass 2: continuity (eq. 6) and momentum (eq. 7) in one neighbour sweep.
///
/// For particle a:
///   drho_a = sum_b m_b u_ab . grad_a W_ab
///   acc_a  = g [a is fluid] - sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab
///            + [VISCOUS] sum_b 2 mu m_b (r_ab . grad_a W_ab) / (rho_a rho_b (r_ab^2 + 0.01 h^2)) u_ab
/// The self pair contributes nothing (grad W = 0 at r = 0) and is not skipped.
fn forces<K: Kernel, const VISCOUS: bool>(k: &K, pl: &Pipeline, ps: &mut Particles, grid: &Grid) {
    let support2 = pl.support() * pl.support();
    let eta2 = 0.01 * pl.h * pl.h;
    let (mu, g) = (pl.mu, pl.gravity);
    let (pos, vel, rho, mass, kind) = (&ps.pos, &ps.vel, &ps.rho, &ps.mass, &ps.kind);
    let p_rho2 = &pl.p_rho2;
    ps.acc
        .par_iter_mut()
        .zip(ps.drho.par_iter_mut())
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(a, (acc, drho))| {
            let (xa, va, rho_a, pa_rho2) = (pos[a], vel[a], rho[a], p_rho2[a]);
            let mut sum_acc = Vector::zeros();
            let mut sum_drho = 0.0;
            for range in grid.candidates(a) {
                for b in range {
                    let r_ab = xa - pos[b];
                    let r2 = r_ab.norm_squared();
                    if r2 >= support2 {
                        continue;
                    }
                    let grad = r_ab * k.grad_factor(r2.sqrt());
                    let u_ab = va - vel[b];
                    let m_b = mass[b];
                    sum_drho += continuity::density_rate(m_b, &u_ab, &grad);
                    sum_acc += momentum::pressure(m_b, pa_rho2, p_rho2[b], &grad);
                    if VISCOUS {
                        sum_acc += momentum::viscosity(
                            mu, m_b, rho_a, rho[b], &r_ab, r2, eta2, &grad, &u_ab,
                        );
                    }
                }
            }
            if kind[a] == Kind::Fluid {
                sum_acc += g;
            }
            *acc = sum_acc;
            *drho = sum_drho;
        });
}
