//! The filter pass (LANS's ubar, eq. 15, and the drift corrections of
//! XSPH and particle shifting, eqs. 7.4-7.5): its sums over each
//! particle's neighbours, for `Pipeline::filter`.

use super::pairs_once::sum_each_pair_once;
use super::{own, sum_pairs, Pipeline, CHUNK};
use crate::dim::Vector;
use crate::kernel::Kernel;
use crate::lanes::{Path, Scattered, LANES, V4};
use crate::neighbours::{Factors, Group, Neighbours};
use crate::particles::Particles;
use crate::physics::lans::Filtered;
use crate::physics::{Fields, PairTerm};
use rayon::prelude::*;

/// The filter pass, for every particle a (walls at rest and body
/// particles at their rigid velocity count as any neighbour):
///   ubar_a = sum_b V_b u_b W_ab [/ sum_b V_b W_ab if Shepard]      (eq. 15) [LANS]
///   xsph_a = epsilon sum_b m_b / rho_bar_ab (u_b - u_a) W_ab       [XSPH]
///   shift_a = -A h |u_a| P_a sum_b V_b [..] grad_a W_ab    [shifting, eq. 7.5]
/// and the drift correction (ubar_a - u_a if particles move with ubar)
/// + xsph_a + shift_a. The self pair is included (W_aa > 0).
pub(super) fn filter<P: Path, K: Kernel, T: PairTerm<Filtered>>(
    k: &K,
    terms: T,
    pl: &Pipeline,
    ps: &Particles,
    nb: &Neighbours,
    ubar: &mut [Vector],
    corr: &mut [Vector],
) where
    T::Sum: Scattered,
{
    let f = pl.fields(ps);
    let eta2 = crate::physics::eta2(pl.h);
    if T::MUTUAL && pl.each_pair_once {
        let (mut q, mut sums) = (Vec::new(), Vec::new());
        sum_each_pair_once::<P, _, _>(
            &terms,
            &f,
            nb,
            eta2,
            &mut q,
            &mut sums,
            #[inline(always)]
            |a| own(&f, 0.0, a),
            #[inline(always)]
            |r2| factors::<P, _, T>(k, r2),
            #[inline(always)]
            |_, g| gradient::<P, T>(g),
        );
        // The self pair (W_aa > 0), which the pairs once leave out: the
        // filter's summand at b = a (XSPH's is zero).
        let w0 = k.w_lanes::<P, LANES>(&[0.0; LANES])[0];
        ubar.par_iter_mut()
            .zip(corr.par_iter_mut())
            .zip(q.par_iter().zip(sums.par_iter()))
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(a, ((ubar_a, corr_a), (q, s)))| {
                // lans::filter's arithmetic, V_a W_aa and u_a V_a W_aa.
                let vw = f.volume[a] * w0;
                let mut q = *q;
                q.sum += f.vel[a] * vw;
                q.weight += vw;
                terms.finish(&f, &own(&f, 0.0, a), &mut q, *s);
                *ubar_a = q.ubar;
                *corr_a = q.correction;
            });
        return;
    }
    ubar.par_iter_mut()
        .zip(corr.par_iter_mut())
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(a, (ubar_a, corr_a))| {
            let q = P::run(
                #[inline(always)]
                || filtered_of::<P, _, _>(k, &terms, &f, nb, eta2, a),
            );
            *ubar_a = q.ubar;
            *corr_a = q.correction;
        });
}

/// The filter pass for one particle.
#[inline(always)]
fn filtered_of<P: Path, K: Kernel, T: PairTerm<Filtered>>(
    k: &K,
    terms: &T,
    f: &Fields,
    nb: &Neighbours,
    eta2: f64,
    a: usize,
) -> Filtered {
    sum_pairs::<P, _, _>(
        terms,
        f,
        &own(f, 0.0, a),
        nb,
        eta2,
        #[inline(always)]
        |r2| factors::<P, _, T>(k, r2),
        #[inline(always)]
        |g| gradient::<P, T>(g),
    )
}

/// The kernel factors the neighbour walk evaluates for the filter pass:
/// W_ab, and with it the gradient factor where a term reads the gradient
/// (`PairTerm::READS_GRADIENT`, particle shifting), both from one
/// evaluation of the kernel.
#[inline(always)]
fn factors<P: Path, K: Kernel, T: PairTerm<Filtered>>(k: &K, r2: &[f64; LANES]) -> Factors {
    if T::READS_GRADIENT {
        let (w, g) = k.w_grad_lanes::<P, LANES>(r2);
        Factors { g, w }
    } else {
        Factors::value(k.w_lanes::<P, LANES>(r2))
    }
}

/// A group's (u_ab, grad_a W_ab) for the filter pass's terms (u_ab is not
/// read): grad_a W_ab where a term reads it, zero otherwise.
#[inline(always)]
fn gradient<P: Path, T: PairTerm<Filtered>>(g: &Group<P>) -> (V4<P>, V4<P>) {
    if T::READS_GRADIENT {
        (V4::default(), g.r_ab * g.g)
    } else {
        (V4::default(), V4::default())
    }
}
