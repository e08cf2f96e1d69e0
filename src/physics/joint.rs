//! The continuity and momentum terms summed in one neighbour sweep, for
//! the one-sweep integrator (`crate::integrator::Scheme::Verlet`), which
//! evaluates both rates at one state: each pair's geometry, kernel
//! gradient and neighbour values are then formed once for both equations
//! (docs/method.md eq. 6 and 7, §6.2).
//!
//! The sweep hands the terms the momentum pass's view of a group of pairs
//! (u_ab from `Fields::vel_seen`; grad_a W_ab taken out for a body
//! particle's pairs with walls and bodies, `crate::pipeline`). The
//! continuity terms see what the continuity pass would: u_ab from
//! `Fields::vel` (the same values unless a boundary model gives the walls
//! another velocity), and every pair's gradient r_ab g.

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::dim::Vector;
use crate::lanes::{Path, Summed, V4};

/// The continuity terms `C` (a d rho/dt, f64) and the momentum terms `M`
/// (a du/dt, `Vector`) as one term of a sweep that sums both: each adds
/// to its own partial sums, in the order and with the arithmetic of its
/// own pass.
#[derive(Clone, Copy, Debug)]
pub struct Joint<C, M> {
    pub continuity: C,
    pub momentum: M,
}

/// The continuity pass's view of a group of pairs the sweep hands in the
/// momentum pass's.
#[inline(always)]
fn continuity_view<P: Path>(f: &Fields, a: &Own, p: &Pair<P>) -> Pair<P> {
    // One branch per particle each: the same for all of a's groups.
    let grad = if a.fluid == 1.0 { p.grad } else { p.r_ab * p.g };
    let u_ab = if std::ptr::eq(f.vel, f.vel_seen) {
        p.u_ab
    } else {
        V4::splat(a.u) - p.b.gather(f.vel)
    };
    Pair { u_ab, grad, ..*p }
}

impl<C: PairTerm<f64>, M: PairTerm<Vector>> PairTerm<(f64, Vector)> for Joint<C, M> {
    type Sum = (C::Sum, M::Sum);
    const READS_VOLUME: bool = C::READS_VOLUME || M::READS_VOLUME;
    const READS_INV_R2: bool = C::READS_INV_R2 || M::READS_INV_R2;
    const MUTUAL: bool = C::MUTUAL && M::MUTUAL;
    fn names(&self, out: &mut Vec<&'static str>) {
        self.continuity.names(out);
        self.momentum.names(out);
    }
    #[inline(always)]
    fn pair<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        q: &mut <(f64, Vector) as Summed>::Lanes<P>,
        s: &mut <Self::Sum as Summed>::Lanes<P>,
    ) {
        let pc = continuity_view(f, a, p);
        self.continuity.pair(f, a, &pc, &mut q.0, &mut s.0);
        self.momentum.pair(f, a, p, &mut q.1, &mut s.1);
    }
    #[inline(always)]
    fn mutual<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        sh: &mut Shares<P, (f64, Vector), Self::Sum>,
    ) {
        let pc = continuity_view(f, a, p);
        let (q, qb, s, sb) = (&mut *sh.q, &mut *sh.qb, &mut *sh.s, &mut *sh.sb);
        self.continuity.mutual(
            f,
            a,
            &pc,
            &mut Shares {
                q: &mut q.0,
                s: &mut s.0,
                qb: &mut qb.0,
                sb: &mut sb.0,
            },
        );
        self.momentum.mutual(
            f,
            a,
            p,
            &mut Shares {
                q: &mut q.1,
                s: &mut s.1,
                qb: &mut qb.1,
                sb: &mut sb.1,
            },
        );
    }
    #[inline(always)]
    fn finish(&self, f: &Fields, a: &Own, q: &mut (f64, Vector), s: Self::Sum) {
        self.continuity.finish(f, a, &mut q.0, s.0);
        self.momentum.finish(f, a, &mut q.1, s.1);
    }
}
