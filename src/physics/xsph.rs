//! XSPH (Monaghan 1989; docs/method.md §7): particles drift with their
//! velocity plus epsilon times a smoothed velocity difference,
//!
//!   du_a = epsilon sum_b m_b / rho_bar_ab (u_b - u_a) W_ab,
//!   rho_bar_ab = (rho_a + rho_b)/2,
//!
//! a term of the filter pass that adds to the drift correction.

use super::lans::Filtered;
use super::{Fields, Own, Pair, PairTerm};
use crate::dim::Vector;

/// XSPH summand for one pair, without its epsilon:
/// m_b / rho_bar_ab (u_b - u_a) W_ab, rho_bar_ab = (rho_a + rho_b)/2.
#[inline(always)]
pub fn xsph(m_b: f64, rho_a: f64, rho_b: f64, u_ba: &Vector, w: f64) -> Vector {
    u_ba * (2.0 * m_b * w / (rho_a + rho_b))
}

/// The XSPH correction with its coefficient epsilon.
#[derive(Clone, Copy, Debug)]
pub struct Xsph {
    pub epsilon: f64,
}

impl PairTerm<Filtered> for Xsph {
    type Sum = Vector;
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("xsph");
    }
    #[inline(always)]
    fn pair(&self, f: &Fields, a: &Own, p: &Pair, _q: &mut Filtered, s: &mut Vector) {
        let b = p.b;
        *s += xsph(f.mass[b], a.rho, f.rho[b], &(f.vel[b] - a.u), p.w);
    }
    #[inline(always)]
    fn finish(&self, _f: &Fields, _a: &Own, q: &mut Filtered, s: Vector) {
        q.correction += s * self.epsilon;
    }
}
