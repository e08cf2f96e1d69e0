//! The continuity and momentum terms summed in one neighbour sweep, for
//! the one-sweep integrator (`crate::integrator::Scheme::Verlet`), which
//! evaluates both rates at one state: each pair's geometry, kernel
//! gradient and neighbour values are then formed once for both equations
//! (docs/method.md eq. 6 and 7, §6.2).
//!
//! The sweep hands the terms the momentum pass's view of a group of pairs
//! (u_ab from `Fields::vel_seen`; grad_a W_ab taken out for a body
//! particle's pairs with walls and bodies, `crate::pipeline`). The
//! continuity terms see what the continuity pass would ([`ContinuityView`]):
//! u_ab from `Fields::vel` (the same values unless a boundary model gives
//! the walls another velocity), and every pair's gradient r_ab g.
//!
//! Both the sweep's term ([`Joint`]) and the continuity side that keeps
//! density diffusion's rate apart ([`Apart`], for eq. 1.8) are two terms
//! side by side with their sums kept apart ([`Beside`]).

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::lanes::{Path, Summed, V4};

/// Two terms summed in one sweep, each into its own sums, in the order
/// and with the arithmetic of its own pass: a per-particle (A's, B's).
#[derive(Clone, Copy, Debug)]
pub struct Beside<A, B>(pub A, pub B);

/// The continuity terms `C` (a d rho/dt: f64, or the rates kept apart by
/// [`Apart`]) and the momentum terms `M` (a du/dt, `Vector`) as one term
/// of the joint sweep.
pub type Joint<C, M> = Beside<ContinuityView<C>, M>;

/// The continuity equation's terms `C` and density diffusion `D` with
/// their rates kept apart: (d rho/dt of eq. 6, delta-SPH's d rho/dt of
/// eq. 7.1), for the one-sweep step, which applies the diffusive rate a
/// step late (docs/method.md eq. 1.8). Each sums as in the continuity
/// pass; `D`'s rate starts from zero, so it is the very number that pass
/// adds to eq. 6's.
pub type Apart<C, D> = Beside<C, D>;

impl<QA: Summed, QB: Summed, A: PairTerm<QA>, B: PairTerm<QB>> PairTerm<(QA, QB)> for Beside<A, B> {
    type Sum = (A::Sum, B::Sum);
    const READS_VOLUME: bool = A::READS_VOLUME || B::READS_VOLUME;
    const READS_INV_R2: bool = A::READS_INV_R2 || B::READS_INV_R2;
    const READS_GRADIENT: bool = A::READS_GRADIENT || B::READS_GRADIENT;
    const MUTUAL: bool = A::MUTUAL && B::MUTUAL;
    fn names(&self, out: &mut Vec<&'static str>) {
        self.0.names(out);
        self.1.names(out);
    }
    #[inline(always)]
    fn pair<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        q: &mut <(QA, QB) as Summed>::Lanes<P>,
        s: &mut <Self::Sum as Summed>::Lanes<P>,
    ) {
        self.0.pair(f, a, p, &mut q.0, &mut s.0);
        self.1.pair(f, a, p, &mut q.1, &mut s.1);
    }
    #[inline(always)]
    fn mutual<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        sh: &mut Shares<P, (QA, QB), Self::Sum>,
    ) {
        let (mut first, mut second) = sh.halves();
        self.0.mutual(f, a, p, &mut first);
        self.1.mutual(f, a, p, &mut second);
    }
    #[inline(always)]
    fn finish(&self, f: &Fields, a: &Own, q: &mut (QA, QB), s: Self::Sum) {
        self.0.finish(f, a, &mut q.0, s.0);
        self.1.finish(f, a, &mut q.1, s.1);
    }
}

/// The continuity terms `C` on the continuity pass's view of each group
/// of pairs the joint sweep forms as the momentum pass does.
#[derive(Clone, Copy, Debug)]
pub struct ContinuityView<C>(pub C);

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

impl<Q: Summed, C: PairTerm<Q>> PairTerm<Q> for ContinuityView<C> {
    type Sum = C::Sum;
    const READS_VOLUME: bool = C::READS_VOLUME;
    const READS_INV_R2: bool = C::READS_INV_R2;
    const READS_GRADIENT: bool = C::READS_GRADIENT;
    const MUTUAL: bool = C::MUTUAL;
    fn names(&self, out: &mut Vec<&'static str>) {
        self.0.names(out);
    }
    #[inline(always)]
    fn pair<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        q: &mut Q::Lanes<P>,
        s: &mut <Self::Sum as Summed>::Lanes<P>,
    ) {
        self.0.pair(f, a, &continuity_view(f, a, p), q, s);
    }
    #[inline(always)]
    fn mutual<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, sh: &mut Shares<P, Q, Self::Sum>) {
        self.0.mutual(f, a, &continuity_view(f, a, p), sh);
    }
    #[inline(always)]
    fn finish(&self, f: &Fields, a: &Own, q: &mut Q, s: Self::Sum) {
        self.0.finish(f, a, q, s);
    }
}

/// The sweep's term: `continuity` on its own view of each group, then
/// `momentum`.
pub fn joint<C, M>(continuity: C, momentum: M) -> Joint<C, M> {
    Beside(ContinuityView(continuity), momentum)
}
