//! The joint sweep of the one-sweep integrator (`Pipeline::joint`,
//! docs/method.md eq. 1.7): the continuity and momentum sums in one walk
//! of the list.

use super::pairs_once::sum_each_pair_once;
use super::{momentum_pair, own, Pipeline, CHUNK};
use crate::boundary;
use crate::dim::Vector;
use crate::kernel::Kernel;
use crate::lanes::{Path, Scattered, LANES};
use crate::neighbours::Neighbours;
use crate::particles::Particles;
use crate::physics::PairTerm;
use rayon::prelude::*;

/// The joint sweep of the one-sweep integrator (`Pipeline::joint`): the
/// continuity pass's d rho_a/dt for every particle and the momentum
/// pass's du_a/dt for every fluid and body particle, from one walk of the
/// list, each pair once (`sum_each_pair_once`), each pair's group formed
/// as the momentum pass forms it (`physics::joint` gives the continuity
/// terms their own view of it).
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
    sum_each_pair_once::<P, _, _>(
        &terms,
        &f,
        nb,
        eta2,
        &mut rates,
        &mut sums,
        #[inline(always)]
        |a| own(&f, f.p_rho2[a], a),
        #[inline(always)]
        |r2| k.grad_factor_lanes::<P, LANES>(r2),
        #[inline(always)]
        |own, g| momentum_pair(&f, own, &g.b, g.r_ab, g.g),
    );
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
