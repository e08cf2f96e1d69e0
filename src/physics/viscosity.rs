//! Morris, Fox & Zhu's (1997) laminar viscosity, the viscous term of the
//! momentum equation (docs/method.md eq. 7):
//!
//!   du_a/dt += sum_b 2 mu m_b (r_ab . grad_a W_ab) / (rho_a rho_b (r_ab^2 + 0.01 h^2)) u_ab

use super::{Fields, Own, Pair, PairTerm};
use crate::dim::Vector;

/// The viscous summand of eq. 7 for one pair:
/// 2 mu m_b (r_ab . grad_a W_ab) / (rho_a rho_b (r_ab^2 + eta2)) u_ab,
/// with eta2 = 0.01 h^2 keeping it finite as r_ab -> 0.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn viscosity(
    mu: f64,
    m_b: f64,
    rho_a: f64,
    rho_b: f64,
    r_ab: &Vector,
    r2: f64,
    eta2: f64,
    grad_w: &Vector,
    u_ab: &Vector,
) -> Vector {
    u_ab * (2.0 * mu * m_b * r_ab.dot(grad_w) / (rho_a * rho_b * (r2 + eta2)))
}

/// The viscous term, present when mu > 0.
#[derive(Clone, Copy, Debug)]
pub struct Viscosity {
    /// Dynamic viscosity mu (Pa s).
    pub mu: f64,
    /// 0.01 h^2.
    pub eta2: f64,
}

impl Viscosity {
    /// The term for viscosity `mu` and smoothing length `h`; none if mu = 0.
    pub fn new(mu: f64, h: f64) -> Option<Self> {
        (mu > 0.0).then_some(Viscosity {
            mu,
            eta2: 0.01 * h * h,
        })
    }
}

impl PairTerm<Vector> for Viscosity {
    type Sum = ();
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("viscosity");
    }
    #[inline(always)]
    fn pair(&self, f: &Fields, a: &Own, p: &Pair, acc: &mut Vector, _s: &mut ()) {
        let b = p.b;
        *acc += viscosity(
            self.mu, f.mass[b], a.rho, f.rho[b], &p.r_ab, p.r2, self.eta2, &p.grad, &p.u_ab,
        );
    }
}
