//! Each pair of the neighbour list once (docs/method.md eq. 1.6): the
//! loops by which the continuity, momentum and filter passes sum a pair's share
//! for both of its particles, in grid-row windows that make the result
//! independent of the thread count, and the command line's choice
//! between them and the gather (`--pairs`).

use super::windows::{each_row_window, Shared};
use crate::lanes::{Path, Scattered, Summed, LANES, V4};
use crate::neighbours::{Factors, Group, Neighbours};
use crate::physics::{Fields, Own, Pair, PairTerm, Shares};
use std::sync::atomic::{AtomicBool, Ordering};

/// How new pipelines sum the continuity, momentum and filter passes' pairs (the
/// command line's `--pairs`): false = each pair once (the default), true
/// = the gather over every particle's full list.
pub(super) static GATHER: AtomicBool = AtomicBool::new(false);

/// The names `--pairs` takes.
pub const PAIR_SUMS: [&str; 2] = ["once", "gather"];

/// Sets how new pipelines sum pairs, for the rest of the process: "once"
/// (each pair once, for both particles) or "gather" (every particle over
/// its full list, as before 17 December 2026). The two differ by
/// round-off in each pass.
pub fn choose_pair_sums(name: &str) -> Result<(), String> {
    let gather = match name {
        "once" => false,
        "gather" => true,
        other => {
            return Err(format!(
                "unknown way to sum pairs {other:?}: use one of {}",
                PAIR_SUMS.join(", ")
            ))
        }
    };
    GATHER.store(gather, Ordering::Relaxed);
    Ok(())
}

/// How new pipelines sum pairs: "once" or "gather" (`choose_pair_sums`).
pub fn chosen_pair_sums() -> &'static str {
    PAIR_SUMS[GATHER.load(Ordering::Relaxed) as usize]
}

/// A pass's sums over each pair of the list once (`Neighbours::after`):
/// for every particle a, the summands of its pairs (a, b) with b > a, for
/// a and for b (`PairTerm::mutual`), added to `q` and `s` (set here to
/// one zero per particle of the list, their storage reused) at a's and
/// at b's slots; `own(a)` gives a's values, `kernel` the kernel factors
/// the terms read (`Factors`) from a group's r^2, and `pair(own, group)`
/// the pass's (u_ab, grad_a W_ab) of the group.
///
/// The particles are taken grid row by grid row. The cells are as wide as
/// the list's radius, so a's neighbours b > a lie in a's row or the next
/// one: each row with the row above it is a window of the arrays, and
/// windows that share no row are summed in parallel, each odd window
/// after its two even neighbours (`windows::each_row_window`). Each slot
/// receives its shares in an order the list fixes (its even window's,
/// then its odd window's, each in index order), whatever the thread
/// count.
/// Against the gather over each particle's full list the sums differ by
/// round-off only; each pair's kernel and gradient are computed once
/// instead of twice.
#[allow(clippy::too_many_arguments)]
pub(super) fn sum_each_pair_once<P: Path, Q: Scattered, T: PairTerm<Q>>(
    terms: &T,
    f: &Fields,
    nb: &Neighbours,
    eta2: f64,
    q: &mut Vec<Q>,
    s: &mut Vec<T::Sum>,
    own: impl Fn(usize) -> Own + Sync,
    kernel: impl Fn(&[f64; LANES]) -> Factors + Sync,
    pair: impl Fn(&Own, &Group<P>) -> (V4<P>, V4<P>) + Sync,
) where
    T::Sum: Scattered,
{
    let rows = nb.grid.row_starts();
    let n = rows.last().copied().unwrap_or(0);
    q.clear();
    q.resize(n, Q::default());
    s.clear();
    s.resize(n, T::Sum::default());
    let nrows = rows.len() - 1;
    let (qs, ss) = (Shared::new(q), Shared::new(s));
    each_row_window(nrows, |r| {
        let (base, end) = (rows[r], rows[(r + 2).min(nrows)]);
        // SAFETY: windows that share a row never run at once
        // (`each_row_window`), and q and s outlive the call.
        let (q, s) = unsafe { (qs.part(base, end), ss.part(base, end)) };
        P::run(
            #[inline(always)]
            || {
                for a in base..rows[r + 1] {
                    pairs_once_of::<P, _, _>(
                        terms,
                        f,
                        nb,
                        eta2,
                        &own(a),
                        base,
                        q,
                        s,
                        &kernel,
                        &pair,
                    );
                }
            },
        )
    });
}

/// One particle of `sum_each_pair_once`: its pairs (a, b), b > a, in
/// groups of `LANES`, a's shares summed in lanes and added to its slot at
/// the end, each b's added to b's slot group by group. `q` and `s` are
/// the window that starts at particle `base`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pairs_once_of<P: Path, Q: Scattered, T: PairTerm<Q>>(
    terms: &T,
    f: &Fields,
    nb: &Neighbours,
    eta2: f64,
    own: &Own,
    base: usize,
    q: &mut [Q],
    s: &mut [T::Sum],
    kernel: &impl Fn(&[f64; LANES]) -> Factors,
    pair: &impl Fn(&Own, &Group<P>) -> (V4<P>, V4<P>),
) where
    T::Sum: Scattered,
{
    let a = own.a;
    // The window holds a and every b > a of its list (the rows'
    // invariant), so the slots below are in bounds.
    let last = nb.after(a).last().unwrap_or(a);
    assert!(
        base <= a && last < base + q.len() && q.len() == s.len(),
        "a neighbour outside its row window"
    );
    let (mut qa, mut sa) = (
        Q::Lanes::<P>::default(),
        <T::Sum as Summed>::Lanes::<P>::default(),
    );
    nb.for_each_lanes::<P>(
        nb.after(a),
        f.pos,
        #[inline(always)]
        |r2| (*kernel)(r2),
        T::READS_INV_R2.then_some(eta2),
        #[inline(always)]
        |g| {
            let (u_ab, grad) = (*pair)(own, g);
            let p = Pair::of(g, u_ab, grad);
            let (mut qb, mut sb) = (
                Q::Lanes::<P>::default(),
                <T::Sum as Summed>::Lanes::<P>::default(),
            );
            let mut sh = Shares {
                q: &mut qa,
                s: &mut sa,
                qb: &mut qb,
                sb: &mut sb,
            };
            terms.mutual(f, own, &p, &mut sh);
            let (qb, sb) = (Q::split::<P>(&qb), T::Sum::split::<P>(&sb));
            for j in 0..g.len {
                let i = g.b.index(j) - base;
                // SAFETY: i < q.len() = s.len() (asserted above: b <= last).
                unsafe {
                    q.get_unchecked_mut(i).add(qb[j]);
                    s.get_unchecked_mut(i).add(sb[j]);
                }
            }
        },
    );
    q[a - base].add(Q::total::<P>(&qa));
    s[a - base].add(T::Sum::total::<P>(&sa));
}
