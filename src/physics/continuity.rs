//! The continuity equation (docs/method.md eq. 6):
//!
//!   d rho_a / dt = sum_b m_b u_ab . grad_a W_ab

use super::{Fields, Own, Pair, PairTerm};
use crate::dim::Vector;

/// The summand of eq. 6 for one pair.
#[inline(always)]
pub fn density_rate(m_b: f64, u_ab: &Vector, grad_w: &Vector) -> f64 {
    m_b * u_ab.dot(grad_w)
}

/// Eq. 6, the density rate of every particle (walls too: dynamic boundary
/// particles evolve their density). The self pair adds nothing (u_aa = 0).
#[derive(Clone, Copy, Debug, Default)]
pub struct Continuity;

impl PairTerm<f64> for Continuity {
    type Sum = ();
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("continuity");
    }
    #[inline(always)]
    fn pair(&self, f: &Fields, _a: &Own, p: &Pair, drho: &mut f64, _s: &mut ()) {
        *drho += density_rate(f.mass[p.b], &p.u_ab, &p.grad);
    }
}
