//! The passes one evaluation of the right-hand side runs, chosen once at
//! setup from what the scene's model uses (`crate::model`, `crate::physics::scheme`).
//!
//! A pass sums pair terms over every particle a's neighbours b in one of
//! two ways, each in an order the neighbour list fixes, so that passes run
//! in parallel without locks and the result is the same for any number of
//! threads:
//! - a gather: over a's whole list, writing only a's own slot;
//! - each pair once (`sum_each_pair_once`, docs/method.md eq. 1.6): over
//!   a's neighbours b > a, a's share of each pair summed for a and b's
//!   added to b's slot, grid row by grid row in two parities of disjoint
//!   windows. The continuity, momentum and filter passes take pairs once when all
//!   their terms can (`PairTerm::MUTUAL`, `Pipeline::each_pair_once`);
//!   each pair's kernel gradient is then computed once instead of twice.
//!
//! The neighbours are taken four at a time into four partial sums
//! (`Neighbours::for_each_lanes`), and each particle's sum is compiled for
//! the instruction path of `crate::lanes`.
//!
//! The passes, in the order a step runs them:
//! 1. `continuity`: the density rate (eq. 6), a neighbour sweep; with
//!    density diffusion (delta-SPH) its term is summed in the same sweep;
//! 2. `eos`: P_a from rho_a (eq. 8), and P_a / rho_a^2 for the momentum sum;
//! 3. `filter` (LANS or XSPH only): a neighbour sweep for the filtered
//!    velocity ubar (eq. 15) and the XSPH correction (each pair once, the
//!    self pair added after);
//! 4. `momentum`: a neighbour sweep summing the pressure and viscous terms
//!    of eq. 7, gravity for fluid particles, and where the model asks for
//!    them Monaghan's artificial viscosity and the LANS term (eq. 17).
//!
//! The terms each pass sums are those of the scene's scheme
//! (`crate::physics::scheme`); each pass is compiled for the set of terms
//! it runs, so a scene that does not use a term runs a loop without it,
//! not a loop that tests for it per pair. With none of the optional terms,
//! the passes are exactly those of eq. 6 and 7. How wall and body
//! particles take part is the boundary model's (`crate::boundary`).
//! The integrator (see `integrator`) runs continuity at the middle of the
//! step and the filter and momentum at its end; the one-sweep Verlet step
//! runs the filter and `Pipeline::joint`, continuity and momentum in one
//! sweep, at its end.

use crate::boundary;
use crate::dim::Vector;
use crate::kernel::{CubicSpline, Gaussian, Kernel, KernelKind, QuinticSpline, WendlandC2};
use crate::lanes::{Isa, Path, Scattered, Summed, F4, LANES, V4};
use crate::model::Model;
use crate::neighbours::{Factors, Group, Indices, Neighbours};
use crate::particles::{Kind, Particles};
use crate::physics::eos::Eos;
use crate::physics::lans::Filtered;
use crate::physics::scheme::{continuity_terms, filter_terms, joint_terms, momentum_terms, Scheme};
use crate::physics::{Fields, Own, Pair, PairTerm};
use crate::scene::Scene;
use rayon::prelude::*;

mod filter;
mod joint;
mod pairs_once;
mod windows;
pub use pairs_once::{choose_pair_sums, chosen_pair_sums, PAIR_SUMS};
use pairs_once::{sum_each_pair_once, GATHER};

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
            KernelKind::QuinticSpline => {
                let $k = QuinticSpline::new($pl.h);
                $body
            }
        }
    };
}

crate::per_particle! {
    /// The per-particle state the terms carry from one step to the next
    /// (reordered with the particles, saved in checkpoints).
    pub struct TermState, one TermValues {
        /// What a fluid particle's drift adds to its velocity (ubar - u when
        /// particles move with ubar, plus the XSPH correction), written by the
        /// filter pass (empty when it does not run; zero, and unused, when the
        /// model has no drift correction).
        pub drift_correction: Vector,
        /// Delta-SPH's d rho/dt of the current state, kept apart from the
        /// continuity equation's by the one-sweep step's joint sweep,
        /// which applies it a step late (docs/method.md eq. 1.8; empty
        /// otherwise).
        pub diffusion_rate: f64,
    }
}

/// The right-hand side of a scene, with its constants.
#[derive(Clone, Debug)]
pub struct Pipeline {
    pub kernel: KernelKind,
    /// Smoothing length h (m).
    pub h: f64,
    /// dx, h, the kernel's support and the default skin (`h` above is its h).
    pub resolution: crate::kernel::Resolution,
    pub rho0: f64,
    pub c: f64,
    pub mu: f64,
    pub gravity: Vector,
    pub eos: Eos,
    /// The equations solved: NS or LANS, and the stabilisers.
    pub model: Model,
    /// The terms of `model`, with their constants.
    pub scheme: Scheme,
    /// How wall and body particles take part in the passes.
    pub boundary: boundary::Boundary,
    /// Whether the scene has rigid bodies (the body reduction and motion run).
    pub bodies: bool,
    /// P / rho^2 per particle, written by the eos pass (scratch: recomputed
    /// before every read).
    p_rho2: Vec<f64>,
    /// V = m / rho per particle, written at the start of each pass whose
    /// terms read V_b (in the momentum pass, after the boundary pass has
    /// set the walls' densities), so that the pair loops do not divide
    /// (scratch).
    volume: Vec<f64>,
    /// The filtered velocity ubar (eq. 15) per particle, written by the
    /// filter pass (empty when it does not run, zero when it runs for XSPH
    /// or shifting alone; scratch, read by the LANS term of the momentum
    /// pass that follows).
    pub ubar: Vec<Vector>,
    /// What the terms carry between steps.
    pub state: TermState,
    /// The rigid motion of each body, set by the simulation before each
    /// momentum pass when a boundary model needs it.
    pub body_motion: Vec<boundary::RigidMotion>,
    /// The velocity the viscous terms see (`Fields::vel_seen`), written by
    /// the boundary pass (empty with DBC alone, which uses `vel_half`).
    vel_seen: Vec<Vector>,
    /// The boundary pass's output, one entry (index, result) per wall or
    /// body particle (scratch).
    extrapolated: Vec<(u32, Option<boundary::Extrapolated>)>,
    /// The instructions the passes run on (`crate::lanes`).
    pub isa: Isa,
    /// Whether the continuity, momentum and filter passes take each pair of the
    /// list once, for both of its particles, where all their terms can
    /// (`PairTerm::MUTUAL`; the default, unless `--pairs gather`): the same
    /// sums as the gather over every particle's full list, to round-off.
    pub each_pair_once: bool,
}

impl Pipeline {
    pub fn new(scene: &Scene) -> Self {
        let res = scene.resolution();
        let f = &scene.fluid;
        Pipeline {
            kernel: scene.kernel,
            h: res.h,
            resolution: res,
            rho0: f.rho0,
            c: f.c,
            mu: f.mu,
            gravity: f.gravity(),
            eos: f.eos,
            model: scene.model,
            scheme: Scheme::new(scene),
            boundary: boundary::Boundary::new(scene),
            bodies: !scene.bodies.is_empty(),
            p_rho2: Vec::new(),
            volume: Vec::new(),
            ubar: Vec::new(),
            state: TermState::default(),
            body_motion: Vec::new(),
            vel_seen: Vec::new(),
            extrapolated: Vec::new(),
            isa: Isa::chosen(),
            each_pair_once: !GATHER.load(std::sync::atomic::Ordering::Relaxed),
        }
    }

    /// How the continuity, momentum and filter passes sum pairs: "once" or
    /// "gather" (`each_pair_once`, `--pairs`).
    pub fn pair_sums(&self) -> &'static str {
        PAIR_SUMS[!self.each_pair_once as usize]
    }

    /// Whether every pass that walks the neighbour list takes each pair
    /// once (`sum_each_pair_once`): continuity, momentum and filter terms
    /// that all take pairs once. (The boundary pass queries the grid.) The simulation then keeps
    /// a list of each pair once (`Neighbours::set_after_only`).
    pub fn reads_each_pair_once(&self) -> bool {
        let scheme = self.scheme;
        let continuity = continuity_terms!(scheme, |terms| mutual::<f64, _>(&terms));
        let momentum = momentum_terms!(scheme, |terms| mutual::<Vector, _>(&terms));
        let filter = !self.model.filter_pass()
            || filter_terms!(scheme, |terms| mutual::<Filtered, _>(&terms));
        self.each_pair_once && continuity && momentum && filter
    }

    /// Whether the viscous term runs (mu > 0).
    pub fn viscous(&self) -> bool {
        self.scheme.viscosity.is_some()
    }

    /// The neighbour search radius before the skin: the kernel's support.
    pub fn support(&self) -> f64 {
        self.resolution.support
    }

    /// The passes and terms this pipeline runs, in order.
    pub fn terms(&self) -> Vec<&'static str> {
        let mut t = self.scheme.names();
        if self.boundary.has_pass() {
            // The boundary pass runs between the eos and momentum passes.
            let at = t
                .iter()
                .position(|n| *n == "eos")
                .map_or(t.len(), |i| i + 1);
            t.insert(at, "boundary_extrapolation");
        }
        if self.bodies {
            t.push("body");
        }
        t
    }

    /// The drift correction of the last filter pass, if the model drifts
    /// particles with one and the pass has run.
    pub fn drift_correction(&self) -> Option<&[Vector]> {
        let c = &self.state.drift_correction;
        (self.model.drift_correction() && !c.is_empty()).then_some(c.as_slice())
    }

    /// The continuity pass (eq. 6, and density diffusion if the model has
    /// it): d rho/dt of every particle, with the velocities `ps.vel_half`.
    /// `nb` must hold the particles' neighbours.
    pub fn continuity(&mut self, ps: &mut Particles, nb: &Neighbours) {
        self.continuity_sums(ps, nb);
    }

    /// The continuity pass's sums (`continuity`).
    fn continuity_sums(&mut self, ps: &mut Particles, nb: &Neighbours) {
        self.continuity_sums_of(self.scheme, ps, nb);
    }

    /// The continuity pass's sums with the terms of `scheme`.
    fn continuity_sums_of(&mut self, scheme: Scheme, ps: &mut Particles, nb: &Neighbours) {
        continuity_terms!(scheme, |terms| {
            if reads_volume(&terms) {
                self.refresh_volume(ps);
            }
            crate::with_path!(self.isa, P => with_kernel!(self, k => continuity::<P, _, _>(&k, terms, self, ps, nb)))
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
        let mut corr = std::mem::take(&mut self.state.drift_correction);
        ubar.resize(ps.len(), Vector::zeros());
        corr.resize(ps.len(), Vector::zeros());
        let scheme = self.scheme;
        filter_terms!(scheme, |terms| {
            crate::with_path!(self.isa, P => with_kernel!(self, k => filter::filter::<P, _, _>(&k, terms, self, ps, nb, &mut ubar, &mut corr)))
        });
        self.ubar = ubar;
        self.state.drift_correction = corr;
    }

    /// The equation of state, then the momentum pass (eq. 7, and the LANS
    /// term and artificial viscosity if the model has them): du/dt of
    /// every fluid and body particle at the current densities, with the
    /// velocities `ps.vel_half` in the velocity terms. With LANS, the
    /// filter pass must have run on the same state.
    pub fn momentum(&mut self, ps: &mut Particles, nb: &Neighbours) {
        self.eos_pass(ps);
        if self.boundary.has_pass() {
            self.boundary_pass(ps, nb);
        }
        self.momentum_sums(ps, nb);
    }

    /// The momentum pass's sums, after the equation of state and the
    /// boundary pass (`momentum`).
    fn momentum_sums(&mut self, ps: &mut Particles, nb: &Neighbours) {
        let scheme = self.scheme;
        momentum_terms!(scheme, |terms| {
            if reads_volume(&terms) {
                self.refresh_volume(ps);
            }
            crate::with_path!(self.isa, P => with_kernel!(self, k => momentum::<P, _, _>(&k, terms, self, ps, nb)))
        })
    }

    /// The equation of state, then the continuity and momentum passes as
    /// one neighbour sweep (`physics::joint`, the one-sweep integrator):
    /// d rho/dt of every particle and du/dt of every fluid and body
    /// particle, both at the current state, with the velocities
    /// `ps.vel_half`. The filter pass, if any, must have run on it. With
    /// density diffusion, its rate is kept apart from d rho/dt (in
    /// `lagged_diffusion`), for the step to apply a step late (eq. 1.8).
    /// With the gather (`--pairs gather`), the two passes' own sums run in
    /// turn on the same state instead: the same bits (`tests/verlet.rs`),
    /// without a third set of compiled loops for them; the diffusive rate
    /// is then the difference of the continuity pass with and without it
    /// (its own sum, to round-off).
    pub fn joint(&mut self, ps: &mut Particles, nb: &Neighbours) {
        self.eos_pass(ps);
        if self.boundary.has_pass() {
            self.boundary_pass(ps, nb);
        }
        if !self.each_pair_once {
            self.continuity_sums(ps, nb);
            if self.scheme.diffusion.is_some() {
                let with = ps.drho.clone();
                let without = Scheme {
                    diffusion: None,
                    ..self.scheme
                };
                self.continuity_sums_of(without, ps, nb);
                self.state.diffusion_rate = with.iter().zip(&ps.drho).map(|(w, c)| w - c).collect();
            }
            self.momentum_sums(ps, nb);
            return;
        }
        let scheme = self.scheme;
        let mut lagged = std::mem::take(&mut self.state.diffusion_rate);
        joint_terms!(scheme, |terms| {
            if reads_volume(&terms) {
                self.refresh_volume(ps);
            }
            crate::with_path!(self.isa, P => with_kernel!(self, k => joint::joint::<P, _, _, _>(&k, terms, self, ps, nb, &mut lagged)))
        });
        self.state.diffusion_rate = lagged;
    }

    /// Delta-SPH's d rho/dt of the current state where the joint sweep
    /// kept it apart (the one-sweep step with density diffusion), else
    /// None.
    pub fn lagged_diffusion(&self) -> Option<&[f64]> {
        let d = &self.state.diffusion_rate;
        (!d.is_empty()).then_some(&d[..])
    }

    /// Writes the per-particle arrays the terms carry from one step to
    /// the next into a checkpoint.
    pub fn save(&self, e: &mut crate::checkpoint::Encoder) {
        self.state.save(e);
    }

    /// Reads back what `save` wrote, for `n` particles.
    pub fn restore(&mut self, d: &mut crate::checkpoint::Decoder, n: usize) -> Result<(), String> {
        self.state = TermState::restore(d, n, true)?;
        Ok(())
    }

    /// Sets the gravity of the fluid's momentum equation, the bodies' and
    /// the boundary pass's (a moving tank's frame changes it every step).
    pub fn set_gravity(&mut self, g: Vector) {
        self.gravity = g;
        self.scheme.gravity.g = g;
    }

    /// The boundary pass (docs/method.md §8): the density, pressure and
    /// viscous velocity of the wall and body particles of every model but
    /// DBC, from the fluid at the current densities and pressures.
    pub fn boundary_pass(&mut self, ps: &mut Particles, nb: &Neighbours) {
        let fluid = boundary::FluidConstants {
            rho0: self.rho0,
            c: self.c,
            eos: self.eos,
            gravity: self.gravity,
        };
        let (mut vel_seen, mut out) = (
            std::mem::take(&mut self.vel_seen),
            std::mem::take(&mut self.extrapolated),
        );
        let b = self.boundary.clone();
        with_kernel!(self, k => b.extrapolate(
            &k,
            &fluid,
            ps,
            &nb.grid,
            &self.body_motion,
            &mut self.p_rho2,
            &mut vel_seen,
            &mut out,
        ));
        self.vel_seen = vel_seen;
        self.extrapolated = out;
    }

    /// V_b = m_b / rho_b of every particle at the current densities.
    fn refresh_volume(&mut self, ps: &Particles) {
        self.volume.resize(ps.len(), 0.0);
        self.volume
            .par_iter_mut()
            .zip(ps.mass.par_iter().zip(ps.rho.par_iter()))
            .with_min_len(CHUNK)
            .for_each(|(v, (m, r))| *v = m / r);
    }

    /// Pass 1: the equation of state (docs/method.md eq. 8, or Tait).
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

    /// The arrays the pair terms read.
    fn fields<'a>(&'a self, ps: &'a Particles) -> Fields<'a> {
        Fields {
            pos: &ps.pos,
            vel: &ps.vel_half,
            vel_seen: if self.boundary.has_pass() {
                &self.vel_seen
            } else {
                &ps.vel_half
            },
            rho: &ps.rho,
            mass: &ps.mass,
            kind: &ps.kind,
            p_rho2: &self.p_rho2,
            volume: &self.volume,
            ubar: &self.ubar,
        }
    }
}

/// Whether all of `terms` take each pair once (`PairTerm::MUTUAL`).
fn mutual<Q: Summed, T: PairTerm<Q>>(_terms: &T) -> bool {
    T::MUTUAL
}

/// Whether any of `terms` reads V_b.
fn reads_volume<Q: Summed, T: PairTerm<Q>>(_terms: &T) -> bool {
    T::READS_VOLUME
}

/// Particle a's values for the pair terms.
#[inline(always)]
fn own(f: &Fields, p_rho2: f64, a: usize) -> Own {
    Own {
        a,
        u: f.vel[a],
        rho: f.rho[a],
        inv_rho: 1.0 / f.rho[a],
        p_rho2,
        fluid: (f.kind[a] == Kind::Fluid) as i32 as f64,
    }
}

/// The continuity pass (docs/method.md eq. 6), for every particle a (walls
/// too: dynamic boundary particles evolve their density):
///   drho_a = sum_b [terms](a, b)
/// with the terms of the scheme: eq. 6 and, if the model has it,
/// delta-SPH (`physics::diffusion`). The self pair contributes nothing
/// (u_aa = 0, rho_a - rho_a = 0) and is not skipped.
fn continuity<P: Path, K: Kernel, T: PairTerm<f64>>(
    k: &K,
    terms: T,
    pl: &Pipeline,
    ps: &mut Particles,
    nb: &Neighbours,
) where
    T::Sum: Scattered,
{
    let mut drho = std::mem::take(&mut ps.drho);
    let f = pl.fields(ps);
    let eta2 = crate::physics::eta2(pl.h);
    if T::MUTUAL && pl.each_pair_once {
        let mut sums = Vec::new();
        sum_each_pair_once::<P, _, _>(
            &terms,
            &f,
            nb,
            eta2,
            &mut drho,
            &mut sums,
            #[inline(always)]
            |a| own(&f, 0.0, a),
            #[inline(always)]
            |r2| Factors::gradient(k.grad_factor_lanes::<P, LANES>(r2)),
            #[inline(always)]
            |own, g| (V4::splat(own.u) - g.b.gather(f.vel), g.r_ab * g.g),
        );
        drho.par_iter_mut()
            .zip(sums.par_iter())
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(a, (drho, s))| terms.finish(&f, &own(&f, 0.0, a), drho, *s));
        ps.drho = drho;
        return;
    }
    drho.par_iter_mut()
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(a, drho)| {
            *drho = P::run(
                #[inline(always)]
                || density_rate_of::<P, _, _>(k, &terms, &f, nb, eta2, a),
            )
        });
    ps.drho = drho;
}

/// d rho_a / dt: the continuity pass for one particle.
#[inline(always)]
fn density_rate_of<P: Path, K: Kernel, T: PairTerm<f64>>(
    k: &K,
    terms: &T,
    f: &Fields,
    nb: &Neighbours,
    eta2: f64,
    a: usize,
) -> f64 {
    let own = own(f, 0.0, a);
    sum_pairs::<P, _, _>(
        terms,
        f,
        &own,
        nb,
        eta2,
        #[inline(always)]
        |r2| Factors::gradient(k.grad_factor_lanes::<P, LANES>(r2)),
        #[inline(always)]
        |g| (V4::splat(own.u) - g.b.gather(f.vel), g.r_ab * g.g),
    )
}

/// The sum over a's neighbours of `terms` (and what they add at the end,
/// `PairTerm::finish`), `LANES` neighbours at a time
/// (`Neighbours::for_each_lanes`), each lane with its own partial sum,
/// the lanes added in order. `kernel` gives the kernel factors the terms
/// read (`Factors`) from a group's r^2, and `pair(group)` the pass's
/// (u_ab, grad_a W_ab) of the group.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn sum_pairs<P: Path, Q: Summed, T: PairTerm<Q>>(
    terms: &T,
    f: &Fields,
    own: &Own,
    nb: &Neighbours,
    eta2: f64,
    kernel: impl Fn(&[f64; LANES]) -> Factors,
    pair: impl Fn(&Group<P>) -> (V4<P>, V4<P>),
) -> Q {
    let mut q = Q::Lanes::<P>::default();
    let mut s = <T::Sum as Summed>::Lanes::<P>::default();
    nb.for_each_lanes::<P>(
        nb.of(own.a),
        f.pos,
        kernel,
        T::READS_INV_R2.then_some(eta2),
        #[inline(always)]
        |g| {
            let (u_ab, grad) = pair(g);
            let p = Pair::of(g, u_ab, grad);
            terms.pair(f, own, &p, &mut q, &mut s);
        },
    );
    let mut q = Q::total::<P>(&q);
    terms.finish(f, own, &mut q, T::Sum::total::<P>(&s));
    q
}

/// The momentum pass (docs/method.md eq. 7), for every fluid and body particle a:
///   acc_a = g [a is fluid] - sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab
///           + [VISCOUS] sum_b 2 mu m_b (r_ab . grad_a W_ab) / (rho_a rho_b (r_ab^2 + 0.01 h^2)) u_ab
///           + [AV] sum_b -m_b Pi_ab grad_a W_ab                     (Monaghan 1992)
///           + [LANS] sum_b V_b [1/2 |ubar_b|^2 - u_a . ubar_b] grad_a W_ab   (eq. 17)
///             (difference form: less [..]_a sum_b V_b grad_a W_ab)
/// with the terms of the scheme. For a body particle the sum runs over
/// fluid and wall neighbours only, without gravity: f_a of docs/method.md
/// §4, summed into the body's force. Particles the boundary model holds
/// fixed (walls) get no acceleration (left 0). The self pair contributes
/// nothing (grad W = 0 at r = 0) and is not skipped.
fn momentum<P: Path, K: Kernel, T: PairTerm<Vector>>(
    k: &K,
    terms: T,
    pl: &Pipeline,
    ps: &mut Particles,
    nb: &Neighbours,
) where
    T::Sum: Scattered,
{
    let mut acc = std::mem::take(&mut ps.acc);
    let f = pl.fields(ps);
    let eta2 = crate::physics::eta2(pl.h);
    if T::MUTUAL && pl.each_pair_once {
        let mut sums = Vec::new();
        momentum_sums_once::<P, _, _, _>(k, &terms, &f, nb, eta2, &mut acc, &mut sums);
        acc.par_iter_mut()
            .zip(sums.par_iter())
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(a, (acc, s))| {
                if boundary::is_fixed(f.kind[a]) {
                    *acc = Vector::zeros();
                } else {
                    terms.finish(&f, &own(&f, f.p_rho2[a], a), acc, *s);
                }
            });
        ps.acc = acc;
        return;
    }
    acc.par_iter_mut()
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(a, acc)| {
            *acc = if boundary::is_fixed(f.kind[a]) {
                Vector::zeros()
            } else {
                P::run(
                    #[inline(always)]
                    || acceleration_of::<P, _, _>(k, &terms, &f, nb, eta2, a),
                )
            };
        });
    ps.acc = acc;
}

/// The momentum pass's sums over each pair of the list once
/// (`sum_each_pair_once`) into `q` and `s`, for the momentum pass and the
/// joint sweep alike: a's own values with its P_a/rho_a^2, the kernel's
/// gradient factor, and each group's u_ab (with the velocities the
/// viscous terms see) and grad_a W_ab (`momentum_grad`). One function, so
/// that the joint sweep forms every group as the momentum pass does (the
/// same bits, `tests/verlet.rs`).
#[inline(always)]
fn momentum_sums_once<P: Path, K: Kernel, Q: Scattered, T: PairTerm<Q>>(
    k: &K,
    terms: &T,
    f: &Fields,
    nb: &Neighbours,
    eta2: f64,
    q: &mut Vec<Q>,
    s: &mut Vec<T::Sum>,
) where
    T::Sum: Scattered,
{
    sum_each_pair_once::<P, _, _>(
        terms,
        f,
        nb,
        eta2,
        q,
        s,
        #[inline(always)]
        |a| own(f, f.p_rho2[a], a),
        #[inline(always)]
        |r2| Factors::gradient(k.grad_factor_lanes::<P, LANES>(r2)),
        #[inline(always)]
        |own, g| {
            (
                V4::splat(f.vel_seen[own.a]) - g.b.gather(f.vel_seen),
                momentum_grad(own.fluid == 1.0, &g.b, g.r_ab, g.g, f.kind),
            )
        },
    );
}

/// grad_a W_ab of a group of the momentum pass. A body particle feels
/// only fluid (solids touch through `crate::contact`, docs/method.md §4):
/// every term carries grad W, so a particle that is not fluid has its
/// pairs with walls and bodies taken out by the neighbours' fluid flag. A
/// fluid particle's pairs all count, and its neighbours' kinds are not
/// gathered (one branch per group, the same for all of a's groups: the
/// momentum pass 7 % faster on the seed case at 1 cm and 15 % at 5 mm
/// than with the mask computed for every pair, the same bits).
#[inline(always)]
fn momentum_grad<P: Path>(
    fluid_a: bool,
    b: &Indices<P>,
    r_ab: V4<P>,
    g: F4<P>,
    kind: &[Kind],
) -> V4<P> {
    if fluid_a {
        r_ab * g
    } else {
        r_ab * (b.fluid(kind) * g)
    }
}

/// du_a/dt: the momentum pass for one fluid or body particle: `sum_pairs`
/// written out (through `sum_pairs` this pass measured 6 % slower on the
/// seed case at dx = 10 mm, with the same bits).
#[inline(always)]
fn acceleration_of<P: Path, K: Kernel, T: PairTerm<Vector>>(
    k: &K,
    terms: &T,
    f: &Fields,
    nb: &Neighbours,
    eta2: f64,
    a: usize,
) -> Vector {
    let own = own(f, f.p_rho2[a], a);
    let (u_seen_a, fluid_a) = (V4::splat(f.vel_seen[a]), f.kind[a] == Kind::Fluid);
    let mut sum = V4::default();
    let mut s = <T::Sum as Summed>::Lanes::<P>::default();
    nb.for_each_lanes::<P>(
        nb.of(a),
        f.pos,
        #[inline(always)]
        |r2| Factors::gradient(k.grad_factor_lanes::<P, LANES>(r2)),
        T::READS_INV_R2.then_some(eta2),
        #[inline(always)]
        |g| {
            let u_ab = u_seen_a - g.b.gather(f.vel_seen);
            let p = Pair::of(g, u_ab, momentum_grad(fluid_a, &g.b, g.r_ab, g.g, f.kind));
            terms.pair(f, &own, &p, &mut sum, &mut s);
        },
    );
    let mut sum = sum.total();
    terms.finish(f, &own, &mut sum, T::Sum::total::<P>(&s));
    sum
}
