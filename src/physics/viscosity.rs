//! Morris, Fox & Zhu's (1997) laminar viscosity, the viscous term of the
//! momentum equation (docs/method.md eq. 7):
//!
//!   du_a/dt += sum_b 2 mu m_b (r_ab . grad_a W_ab) / (rho_a rho_b (r_ab^2 + 0.01 h^2)) u_ab

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::dim::Vector;
use crate::lanes::{Path, F4, V4};

/// The viscous summand of eq. 7, for each pair of a group,
/// 2 mu m_b (r_ab . grad_a W_ab) / (rho_a rho_b (r_ab^2 + eta^2)) u_ab,
/// written with V_b = m_b / rho_b, 1 / rho_a and 1 / (r_ab^2 + eta^2),
/// eta^2 = 0.01 h^2 keeping it finite as r_ab -> 0.
#[inline(always)]
pub fn viscosity<P: Path>(
    mu: f64,
    v_b: F4<P>,
    inv_rho_a: f64,
    r_ab: &V4<P>,
    inv_r2_eta2: F4<P>,
    grad_w: &V4<P>,
    u_ab: &V4<P>,
) -> V4<P> {
    u_ab * (2.0 * mu * v_b * r_ab.dot(grad_w) * inv_r2_eta2 * inv_rho_a)
}

/// The viscous term, present when mu > 0.
#[derive(Clone, Copy, Debug)]
pub struct Viscosity {
    /// Dynamic viscosity mu (Pa s).
    pub mu: f64,
}

impl Viscosity {
    /// The term for viscosity `mu`; none if mu = 0.
    pub fn new(mu: f64) -> Option<Self> {
        (mu > 0.0).then_some(Viscosity { mu })
    }
}

impl PairTerm<Vector> for Viscosity {
    type Sum = ();
    const READS_VOLUME: bool = true;
    const READS_INV_R2: bool = true;
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("viscosity");
    }
    #[inline(always)]
    fn pair<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, acc: &mut V4<P>, _s: &mut ()) {
        *acc += viscosity(
            self.mu,
            p.b.gather(f.volume),
            a.inv_rho,
            &p.r_ab,
            p.inv_r2_eta2,
            &p.grad,
            &p.u_ab,
        );
    }
    /// b's summand is the same with a and b exchanged: u_ba = -u_ab,
    /// r_ba . grad_b W_ba = r_ab . grad_a W_ab, and m_a / (rho_a rho_b) in
    /// place of m_b / (rho_a rho_b) (docs/method.md eq. 1.6).
    #[inline(always)]
    fn mutual<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, sh: &mut Shares<P, Vector, ()>) {
        let common = 2.0 * self.mu * p.r_ab.dot(&p.grad) * p.inv_r2_eta2;
        *sh.q += p.u_ab * (common * p.b.gather(f.volume) * a.inv_rho);
        let inv_rho_b = F4::splat(1.0) / p.b.gather(f.rho);
        *sh.qb += p.u_ab * (-(common * f.volume[a.a]) * inv_rho_b);
    }
}
