//! The continuity equation (docs/method.md eq. 6):
//!
//!   d rho_a / dt = sum_b m_b u_ab . grad_a W_ab

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::lanes::{F4, V4};

/// The summand of eq. 6, for each pair of a group.
#[inline(always)]
pub fn density_rate(m_b: F4, u_ab: &V4, grad_w: &V4) -> F4 {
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
    fn pair(&self, f: &Fields, _a: &Own, p: &Pair, drho: &mut F4, _s: &mut ()) {
        *drho += density_rate(p.b.gather(f.mass), &p.u_ab, &p.grad);
    }
    /// b's summand is m_a u_ba . grad_b W_ba = m_a u_ab . grad_a W_ab
    /// (docs/method.md eq. 1.6).
    #[inline(always)]
    fn mutual(&self, f: &Fields, a: &Own, p: &Pair, sh: &mut Shares<f64, ()>) {
        let u_grad = p.u_ab.dot(&p.grad);
        *sh.q += p.b.gather(f.mass) * u_grad;
        *sh.qb += f.mass[a.a] * u_grad;
    }
}
