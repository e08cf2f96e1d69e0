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

/// The joint sweep of the one-sweep integrator (`Pipeline::joint`): the
/// continuity pass's d rho_a/dt for every particle and the momentum
/// pass's du_a/dt for every fluid and body particle, from one walk of the
/// list, each pair once, each pair's group formed by the momentum pass's
/// own `momentum_sums_once` (`physics::joint` gives the continuity terms
/// their own view of it).
pub(super) fn joint<P: Path, K: Kernel, T: PairTerm<(f64, Vector)>>(
    k: &K,
    terms: T,
    pl: &Pipeline,
    ps: &mut Particles,
    nb: &Neighbours,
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
            *drho = q.0;
            *acc = if boundary::is_fixed(f.kind[a]) {
                Vector::zeros()
            } else {
                q.1
            };
        });
    ps.drho = drho;
    ps.acc = acc;
}
