//! The joint sweep of the one-sweep integrator (`Pipeline::joint`,
//! docs/method.md eq. 1.7): the continuity and momentum sums in one walk
//! of the list.

use super::{momentum_sums_once, own, Pipeline, CHUNK};
use crate::boundary;
use crate::dim::Vector;
use crate::kernel::Kernel;
use crate::lanes::{Path, Scattered};
use crate::neighbours::Neighbours;
use crate::particles::Particles;
use crate::physics::PairTerm;
use rayon::prelude::*;

/// The continuity side of a particle's joint sum: d rho/dt (eq. 6 and
/// every continuity term), or eq. 6's rate and delta-SPH's kept apart
/// (`physics::joint::Apart`).
pub(super) trait DensityRates: Scattered {
    /// Whether the diffusive rate is kept apart.
    const APART: bool;
    /// (the rate applied now, the diffusive rate if kept apart, else 0).
    fn rates(self) -> (f64, f64);
}

impl DensityRates for f64 {
    const APART: bool = false;
    fn rates(self) -> (f64, f64) {
        (self, 0.0)
    }
}

impl DensityRates for (f64, f64) {
    const APART: bool = true;
    fn rates(self) -> (f64, f64) {
        self
    }
}

/// The joint sweep of the one-sweep integrator (`Pipeline::joint`): the
/// continuity pass's d rho_a/dt for every particle and the momentum
/// pass's du_a/dt for every fluid and body particle, from one walk of the
/// list, each pair once, each pair's group formed by the momentum pass's
/// own `momentum_sums_once` (`physics::joint` gives the continuity terms
/// their own view of it). Where the continuity side keeps delta-SPH's
/// rate apart, `diffusion` receives it (one per particle; else it is
/// emptied).
pub(super) fn joint<P: Path, K: Kernel, R: DensityRates, T: PairTerm<(R, Vector)>>(
    k: &K,
    terms: T,
    pl: &Pipeline,
    ps: &mut Particles,
    nb: &Neighbours,
    diffusion: &mut Vec<f64>,
) where
    T::Sum: Scattered,
{
    let (mut drho, mut acc) = (std::mem::take(&mut ps.drho), std::mem::take(&mut ps.acc));
    let f = pl.fields(ps);
    let eta2 = crate::physics::eta2(pl.h);
    let (mut rates, mut sums) = (Vec::new(), Vec::new());
    momentum_sums_once::<P, _, _, _>(k, &terms, &f, nb, eta2, &mut rates, &mut sums);
    drho.par_iter_mut()
        .zip(acc.par_iter_mut())
        .zip(rates.par_iter_mut().zip(sums.par_iter()))
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(a, ((drho, acc), (q, s)))| {
            terms.finish(&f, &own(&f, f.p_rho2[a], a), q, *s);
            *drho = q.0.rates().0;
            *acc = if boundary::is_fixed(f.kind[a]) {
                Vector::zeros()
            } else {
                q.1
            };
        });
    diffusion.clear();
    if R::APART {
        diffusion.par_extend(rates.par_iter().map(|q| q.0.rates().1));
    }
    ps.drho = drho;
    ps.acc = acc;
}
