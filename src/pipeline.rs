//! The passes one evaluation of the right-hand side runs, chosen once at
//! setup from what the scene's model uses (`crate::model`).
//!
//! A pass is a gather: for every particle a it sums pair terms over a's
//! neighbours b, in the fixed order of the cell grid, and writes only a's
//! own slot. So passes run in parallel without locks, and the result is
//! the same for any number of threads.
//!
//! The passes, in the order a step runs them:
//! 1. `continuity`: the density rate (eq. 6), a neighbour sweep; with
//!    density diffusion (delta-SPH) its term is summed in the same sweep;
//! 2. `eos`: P_a from rho_a (eq. 8), and P_a / rho_a^2 for the momentum sum;
//! 3. `filter` (LANS or XSPH only): a neighbour sweep for the filtered
//!    velocity ubar (eq. 15) and the XSPH correction;
//! 4. `momentum`: a neighbour sweep summing the pressure and viscous terms
//!    of eq. 7, gravity for fluid particles, and where the model asks for
//!    them Monaghan's artificial viscosity and the LANS term (eq. 17).
//!
//! Every optional term is a const generic of its pass: a scene that does
//! not use it runs a loop without it, not a loop that tests for it per
//! pair. With none of them, the passes are exactly those of eq. 6 and 7.
//! The integrator (see `integrator`) runs continuity at the middle of the
//! step and the filter and momentum at its end.

use crate::dim::Vector;
use crate::kernel::{CubicSpline, Gaussian, Kernel, KernelKind, WendlandC2};
use crate::model::{Advect, DiffusionScheme, LansForm, Model};
use crate::neighbours::Neighbours;
use crate::particles::{Kind, Particles};
use crate::physics::{continuity, diffusion, eos::Eos, lans, momentum};
use crate::scene::Scene;
use rayon::prelude::*;

/// Particles per rayon task: large enough to amortise scheduling.
const CHUNK: usize = 256;

/// Runs `$body` with `$k` bound to the pipeline's kernel, as a concrete type.
macro_rules! with_kernel {
    ($pl:expr, $k:ident => $body:expr) => {
        match $pl.kernel {
            KernelKind::Gaussian => {
                let $k = Gaussian::new($pl.h);
                $body
            }
            KernelKind::WendlandC2 => {
                let $k = WendlandC2::new($pl.h);
                $body
            }
            KernelKind::CubicSpline => {
                let $k = CubicSpline::new($pl.h);
                $body
            }
        }
    };
}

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
    /// The equations solved: NS or LANS, and the stabilisers.
    pub model: Model,
    /// Whether the scene has rigid bodies (the body reduction and motion run).
    pub bodies: bool,
    /// P / rho^2 per particle, written by the eos pass.
    p_rho2: Vec<f64>,
    /// V = m / rho per particle, written at the start of each pass that
    /// sums V_b (continuity with density diffusion, the filter) so that the
    /// pair loops do not divide; the LANS momentum sum reads the filter's.
    volume: Vec<f64>,
    /// The filtered velocity ubar (eq. 15) per particle, written by the
    /// filter pass (empty when it does not run).
    pub ubar: Vec<Vector>,
    /// What a fluid particle's drift adds to its velocity (ubar - u when
    /// particles move with ubar, plus the XSPH correction), written by the
    /// filter pass (empty when it does not run; zero, and unused, when the
    /// model has no drift correction).
    pub drift_correction: Vec<Vector>,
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
            model: scene.model,
            bodies: !scene.bodies.is_empty(),
            p_rho2: Vec::new(),
            volume: Vec::new(),
            ubar: Vec::new(),
            drift_correction: Vec::new(),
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
        let m = &self.model;
        let mut t = vec!["continuity"];
        if let Some(d) = m.density_diffusion {
            t.push(match d.scheme {
                DiffusionScheme::Molteni => "density_diffusion_molteni",
                DiffusionScheme::Fourtakas => "density_diffusion_fourtakas",
            });
        }
        t.push("eos");
        if let Some(l) = m.lans {
            t.push("lans_filter");
            if l.shepard {
                t.push("lans_shepard");
            }
        }
        if m.xsph.is_some() {
            t.push("xsph");
        }
        t.push("pressure");
        if self.viscous() {
            t.push("viscosity");
        }
        if m.artificial_viscosity.is_some() {
            t.push("artificial_viscosity");
        }
        if let Some(l) = m.lans {
            t.push("lans_term");
            t.push(match l.form {
                LansForm::Paper => "lans_paper_form",
                LansForm::Difference => "lans_difference_form",
            });
            if l.advect == Advect::Ubar {
                t.push("advect_ubar");
            }
        }
        if self.gravity != Vector::zeros() {
            t.push("gravity");
        }
        if self.bodies {
            t.push("body");
        }
        t
    }

    /// The continuity pass (eq. 6, and density diffusion if the model has
    /// it): d rho/dt of every particle, with the velocities `ps.vel_half`.
    /// `nb` must hold the particles' neighbours.
    pub fn continuity(&mut self, ps: &mut Particles, nb: &Neighbours) {
        let diffusion = self.model.density_diffusion.is_some();
        if diffusion {
            self.refresh_volume(ps);
        }
        with_kernel!(self, k => {
            if diffusion {
                continuity::<_, true>(&k, self, ps, nb)
            } else {
                continuity::<_, false>(&k, self, ps, nb)
            }
        })
    }

    /// The filter pass, if the model has one (LANS or XSPH): ubar (eq. 15)
    /// and the drift correction from the velocities `ps.vel_half`.
    pub fn filter(&mut self, ps: &Particles, nb: &Neighbours) {
        if !self.model.filter_pass() {
            return;
        }
        self.refresh_volume(ps);
        let mut ubar = std::mem::take(&mut self.ubar);
        let mut corr = std::mem::take(&mut self.drift_correction);
        ubar.resize(ps.len(), Vector::zeros());
        corr.resize(ps.len(), Vector::zeros());
        with_kernel!(self, k => {
            if self.model.xsph.is_some() {
                filter::<_, true>(&k, self, ps, nb, &mut ubar, &mut corr)
            } else {
                filter::<_, false>(&k, self, ps, nb, &mut ubar, &mut corr)
            }
        });
        self.ubar = ubar;
        self.drift_correction = corr;
    }

    /// The equation of state, then the momentum pass (eq. 7, and the LANS
    /// term and artificial viscosity if the model has them): du/dt of
    /// every fluid and body particle at the current densities, with the
    /// velocities `ps.vel_half` in the velocity terms. With LANS, the
    /// filter pass must have run on the same state.
    pub fn momentum(&mut self, ps: &mut Particles, nb: &Neighbours) {
        self.eos_pass(ps);
        let visc = self.viscous();
        let lans = self.model.lans.is_some();
        let av = self.model.artificial_viscosity.is_some();
        with_kernel!(self, k => match (visc, lans, av) {
            (false, false, false) => momentum::<_, false, false, false>(&k, self, ps, nb),
            (true, false, false) => momentum::<_, true, false, false>(&k, self, ps, nb),
            (false, true, false) => momentum::<_, false, true, false>(&k, self, ps, nb),
            (true, true, false) => momentum::<_, true, true, false>(&k, self, ps, nb),
            (false, false, true) => momentum::<_, false, false, true>(&k, self, ps, nb),
            (true, false, true) => momentum::<_, true, false, true>(&k, self, ps, nb),
            (false, true, true) => momentum::<_, false, true, true>(&k, self, ps, nb),
            (true, true, true) => momentum::<_, true, true, true>(&k, self, ps, nb),
        })
    }

    /// V_b = m_b / rho_b of every particle at the current densities.
    /// Writes the per-particle arrays the passes carry from one step to
    /// the next into a checkpoint.
    pub fn save(&self, e: &mut crate::checkpoint::Encoder) {
        e.f64s(&self.p_rho2);
        e.f64s(&self.volume);
        e.vectors(&self.ubar);
        e.vectors(&self.drift_correction);
    }

    /// Reads back what `save` wrote.
    pub fn restore(&mut self, d: &mut crate::checkpoint::Decoder) -> Result<(), String> {
        self.p_rho2 = d.f64s(None)?;
        self.volume = d.f64s(None)?;
        self.ubar = d.vectors(None)?;
        self.drift_correction = d.vectors(None)?;
        Ok(())
    }

    fn refresh_volume(&mut self, ps: &Particles) {
        self.volume.resize(ps.len(), 0.0);
        self.volume
            .par_iter_mut()
            .zip(ps.mass.par_iter().zip(ps.rho.par_iter()))
            .with_min_len(CHUNK)
            .for_each(|(v, (m, r))| *v = m / r);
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
}

/// The continuity pass (method.md eq. 6), for every particle a (walls too:
/// dynamic boundary particles evolve their density):
///   drho_a = sum_b m_b u_ab . grad_a W_ab
///            + [DIFFUSION, a fluid] delta h c sum_{b fluid} V_b psi_ab . grad_a W_ab
/// (the second sum is delta-SPH, see `physics::diffusion`).
/// The self pair contributes nothing (u_aa = 0, rho_a - rho_a = 0) and is
/// not skipped.
fn continuity<K: Kernel, const DIFFUSION: bool>(
    k: &K,
    pl: &Pipeline,
    ps: &mut Particles,
    nb: &Neighbours,
) {
    let eta2 = 0.01 * pl.h * pl.h;
    let (pos, vel, mass, rho, kind) = (&ps.pos, &ps.vel_half, &ps.mass, &ps.rho, &ps.kind);
    let volume = &pl.volume;
    let (delta_hc, hydro) = match pl.model.density_diffusion {
        Some(d) => (
            d.delta * pl.h * pl.c,
            match d.scheme {
                DiffusionScheme::Molteni => 0.0,
                DiffusionScheme::Fourtakas => pl.rho0 / (pl.c * pl.c),
            },
        ),
        None => (0.0, 0.0),
    };
    let g = pl.gravity;
    ps.drho
        .par_iter_mut()
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(a, drho)| {
            let (va, rho_a) = (vel[a], rho[a]);
            let mut sum = 0.0;
            let mut diff = 0.0;
            nb.for_each_with(
                a,
                pos,
                #[inline(always)]
                |r2| k.grad_factor_sq(r2),
                #[inline(always)]
                |b, r_ab, r2, f| {
                    let grad = r_ab * f;
                    sum += continuity::density_rate(mass[b], &(va - vel[b]), &grad);
                    if DIFFUSION {
                        let fluid_b = (kind[b] == Kind::Fluid) as i32 as f64;
                        diff += fluid_b
                            * diffusion::density_diffusion(
                                volume[b], rho_a, rho[b], hydro, &g, &r_ab, r2, eta2, &grad,
                            );
                    }
                },
            );
            if DIFFUSION {
                let fluid_a = (kind[a] == Kind::Fluid) as i32 as f64;
                sum += fluid_a * delta_hc * diff;
            }
            *drho = sum;
        });
}

/// The filter pass, for every particle a (walls at rest and body
/// particles at their rigid velocity count as any neighbour):
///   ubar_a = sum_b V_b u_b W_ab [/ sum_b V_b W_ab if Shepard]      (eq. 15)
///   xsph_a = epsilon sum_b m_b / rho_bar_ab (u_b - u_a) W_ab       [XSPH]
/// and the drift correction (ubar_a - u_a if particles move with ubar)
/// + xsph_a. The self pair is included (W_aa > 0).
fn filter<K: Kernel, const XSPH: bool>(
    k: &K,
    pl: &Pipeline,
    ps: &Particles,
    nb: &Neighbours,
    ubar: &mut [Vector],
    corr: &mut [Vector],
) {
    let (pos, vel, mass, rho) = (&ps.pos, &ps.vel_half, &ps.mass, &ps.rho);
    let volume = &pl.volume;
    let shepard = pl.model.lans.is_some_and(|l| l.shepard);
    let advect_ubar = (pl.model.lans.is_some_and(|l| l.advect == Advect::Ubar)) as i32 as f64;
    let epsilon = pl.model.xsph.unwrap_or(0.0);
    ubar.par_iter_mut()
        .zip(corr.par_iter_mut())
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(a, (ubar_a, corr_a))| {
            let (ua, rho_a) = (vel[a], rho[a]);
            let mut sum = Vector::zeros();
            let mut weight = 0.0;
            let mut xsph = Vector::zeros();
            nb.for_each_with(
                a,
                pos,
                #[inline(always)]
                |r2| k.w_sq(r2),
                #[inline(always)]
                |b, _r_ab, _r2, w| {
                    let (su, sw) = lans::filter(volume[b], &vel[b], w);
                    sum += su;
                    weight += sw;
                    if XSPH {
                        xsph += lans::xsph(mass[b], rho_a, rho[b], &(vel[b] - ua), w);
                    }
                },
            );
            // The self pair makes weight > 0.
            *ubar_a = if shepard { sum / weight } else { sum };
            *corr_a = (*ubar_a - ua) * advect_ubar;
            if XSPH {
                *corr_a += xsph * epsilon;
            }
        });
}

/// The momentum pass (method.md eq. 7), for every fluid and body particle a:
///   acc_a = g [a is fluid] - sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab
///           + [VISCOUS] sum_b 2 mu m_b (r_ab . grad_a W_ab) / (rho_a rho_b (r_ab^2 + 0.01 h^2)) u_ab
///           + [AV] sum_b -m_b Pi_ab grad_a W_ab                     (Monaghan 1992)
///           + [LANS] sum_b V_b [1/2 |ubar_b|^2 - u_a . ubar_b] grad_a W_ab   (eq. 17)
///             (difference form: less [..]_a sum_b V_b grad_a W_ab)
/// For a body particle the sum runs over fluid and wall neighbours only,
/// without gravity: f_a of method.md §4, summed into the body's force.
/// Wall particles never move: their acceleration is not computed (left 0).
/// The self pair contributes nothing (grad W = 0 at r = 0) and is not skipped.
fn momentum<K: Kernel, const VISCOUS: bool, const LANS: bool, const AV: bool>(
    k: &K,
    pl: &Pipeline,
    ps: &mut Particles,
    nb: &Neighbours,
) {
    let eta2 = 0.01 * pl.h * pl.h;
    let (mu, g) = (pl.mu, pl.gravity);
    let alpha_c_h = pl.model.artificial_viscosity.unwrap_or(0.0) * pl.c * pl.h;
    let difference = (pl
        .model
        .lans
        .is_some_and(|l| l.form == LansForm::Difference)) as i32 as f64;
    let (pos, vel, rho, mass, kind) = (&ps.pos, &ps.vel_half, &ps.rho, &ps.mass, &ps.kind);
    let p_rho2 = &pl.p_rho2;
    let (ubar, volume) = (&pl.ubar, &pl.volume);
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
            let body_a = (kind[a] == Kind::Body) as i32 as f64;
            let mut sum = Vector::zeros();
            let mut lans_sum = Vector::zeros();
            let mut grad_one = Vector::zeros();
            nb.for_each_with(
                a,
                pos,
                #[inline(always)]
                |r2| k.grad_factor_sq(r2),
                #[inline(always)]
                |b, r_ab, r2, f| {
                    // Every term below carries grad W: zero for a body-body pair.
                    let keep = 1.0 - body_a * ((kind[b] == Kind::Body) as i32 as f64);
                    let grad = r_ab * (keep * f);
                    let m_b = mass[b];
                    sum += momentum::pressure(m_b, pa_rho2, p_rho2[b], &grad);
                    let u_ab = va - vel[b];
                    if VISCOUS {
                        sum += momentum::viscosity(
                            mu, m_b, rho_a, rho[b], &r_ab, r2, eta2, &grad, &u_ab,
                        );
                    }
                    if AV {
                        sum += momentum::artificial_viscosity(
                            alpha_c_h, m_b, rho_a, rho[b], &r_ab, r2, eta2, &grad, &u_ab,
                        );
                    }
                    if LANS {
                        let (t, one) = lans::term(volume[b], &va, &ubar[b], &grad);
                        lans_sum += t;
                        grad_one += one;
                    }
                },
            );
            if LANS {
                sum += lans_sum - grad_one * (difference * lans::bracket(&va, &ubar[a]));
            }
            if kind[a] == Kind::Fluid {
                sum += g;
            }
            *acc = sum;
        });
}
