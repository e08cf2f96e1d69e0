//! The continuity equation (docs/method.md eq. 6):
//!
//!   d rho_a / dt = sum_b m_b u_ab . grad_a W_ab

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::lanes::{Path, F4, V4};

/// The summand of eq. 6, for each pair of a group.
#[inline(always)]
pub fn density_rate<P: Path>(m_b: F4<P>, u_ab: &V4<P>, grad_w: &V4<P>) -> F4<P> {
    m_b * u_ab.dot(grad_w)
}

/// Eq. 6, the density rate of every particle (walls too: dynamic boundary
/// particles evolve their density). The self pair adds nothing (u_aa = 0).
#[derive(Clone, Copy, Debug, Default)]
pub struct Continuity;

impl PairTerm<f64> for Continuity {
    type Sum = ();
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("continuity");
    }
    #[inline(always)]
    fn pair<P: Path>(&self, f: &Fields, _a: &Own, p: &Pair<P>, drho: &mut F4<P>, _s: &mut ()) {
        *drho += density_rate(p.b.gather(f.mass), &p.u_ab, &p.grad);
    }
    /// b's summand is m_a u_ba . grad_b W_ba = m_a u_ab . grad_a W_ab
    /// (docs/method.md eq. 1.6).
    #[inline(always)]
    fn mutual<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, sh: &mut Shares<P, f64, ()>) {
        let u_grad = p.u_ab.dot(&p.grad);
        *sh.q += p.b.gather(f.mass) * u_grad;
        *sh.qb += f.mass[a.a] * u_grad;
    }
}
