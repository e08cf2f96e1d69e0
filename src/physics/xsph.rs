//! XSPH (Monaghan 1989; docs/method.md §7): particles drift with their
//! velocity plus epsilon times a smoothed velocity difference,
//!
//!   du_a = epsilon sum_b m_b / rho_bar_ab (u_b - u_a) W_ab,
//!   rho_bar_ab = (rho_a + rho_b)/2,
//!
//! a term of the filter pass that adds to the drift correction.

use super::lans::FilteredLanes;
use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::dim::Vector;
use crate::lanes::{Path, F4, V4};

/// XSPH summand for each pair of a group, without its epsilon:
/// m_b / rho_bar_ab (u_b - u_a) W_ab, rho_bar_ab = (rho_a + rho_b)/2.
#[inline(always)]
pub fn xsph<P: Path>(m_b: F4<P>, rho_a: F4<P>, rho_b: F4<P>, u_ba: &V4<P>, w: F4<P>) -> V4<P> {
    u_ba * (2.0 * m_b * w / (rho_a + rho_b))
}

/// The XSPH correction with its coefficient epsilon.
#[derive(Clone, Copy, Debug)]
pub struct Xsph {
    pub epsilon: f64,
}

impl PairTerm<super::lans::Filtered> for Xsph {
    type Sum = Vector;
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("xsph");
    }
    #[inline(always)]
    fn pair<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        _q: &mut FilteredLanes<P>,
        s: &mut V4<P>,
    ) {
        let b = p.b;
        let u_ba = b.gather(f.vel) - V4::splat(a.u);
        *s += xsph(
            b.gather(f.mass),
            F4::splat(a.rho),
            b.gather(f.rho),
            &u_ba,
            p.w,
        );
    }
    /// a sums m_b / rho_bar_ab (u_b - u_a) W_ab, b sums m_a / rho_bar_ab
    /// (u_a - u_b) W_ab (rho_bar_ab = rho_bar_ba; the self pair adds zero).
    #[inline(always)]
    fn mutual<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        sh: &mut Shares<P, super::lans::Filtered, Vector>,
    ) {
        let b = p.b;
        let (u_b, rho_b) = (b.gather(f.vel), b.gather(f.rho));
        let u_ba = u_b - V4::splat(a.u);
        let (m_a, rho_a) = (F4::splat(f.mass[a.a]), F4::splat(a.rho));
        *sh.s += xsph(b.gather(f.mass), rho_a, rho_b, &u_ba, p.w);
        *sh.sb += xsph(m_a, rho_b, rho_a, &(V4::splat(a.u) - u_b), p.w);
    }
    #[inline(always)]
    fn finish(&self, _f: &Fields, _a: &Own, q: &mut super::lans::Filtered, s: Vector) {
        q.correction += s * self.epsilon;
    }
}
