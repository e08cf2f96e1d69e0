//! The pressure gradient of the momentum equation (docs/method.md eq. 7),
//! in its symmetric form:
//!
//!   du_a/dt += - sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::dim::Vector;
use crate::lanes::{Path, F4, V4};

/// The pressure summand of eq. 7, for each pair of a group:
/// -m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab. `pa_rho2` and `pb_rho2`
/// are P/rho^2 of each particle.
#[inline(always)]
pub fn pressure<P: Path>(m_b: F4<P>, pa_rho2: f64, pb_rho2: F4<P>, grad_w: &V4<P>) -> V4<P> {
    grad_w * (-m_b * (pa_rho2 + pb_rho2))
}

/// The pressure term (every scene has it).
#[derive(Clone, Copy, Debug, Default)]
pub struct Pressure;

impl PairTerm<Vector> for Pressure {
    type Sum = ();
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("pressure");
    }
    #[inline(always)]
    fn pair<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, acc: &mut V4<P>, _s: &mut ()) {
        let (m_b, pb_rho2) = (p.b.gather(f.mass), p.b.gather(f.p_rho2));
        *acc += pressure(m_b, a.p_rho2, pb_rho2, &p.grad);
    }
    /// b's summand is -m_a (P_b/rho_b^2 + P_a/rho_a^2) grad_b W_ba, with
    /// grad_b W_ba = -grad_a W_ab (docs/method.md eq. 1.6).
    #[inline(always)]
    fn mutual<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, sh: &mut Shares<P, Vector, ()>) {
        let grad_p = p.grad * (a.p_rho2 + p.b.gather(f.p_rho2));
        *sh.q += grad_p * -p.b.gather(f.mass);
        *sh.qb += grad_p * F4::splat(f.mass[a.a]);
    }
}
