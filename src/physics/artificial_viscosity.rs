//! Monaghan's (1992) artificial viscosity, a stabiliser of the momentum
//! equation (docs/method.md §7):
//!
//!   du_a/dt += sum_b -m_b Pi_ab grad_a W_ab

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::dim::Vector;
use crate::lanes::{Path, F4, V4};

/// Monaghan's (1992) artificial viscosity summand, for each pair of a group,
/// -m_b Pi_ab grad_a W_ab with
///   Pi_ab = -alpha c h mu_ab / rho_bar_ab,  mu_ab = min(u_ab . r_ab, 0) / (r_ab^2 + eta2),
/// rho_bar_ab = (rho_a + rho_b)/2: it acts only between approaching
/// particles (the min keeps the loop free of a branch).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn artificial_viscosity<P: Path>(
    alpha_c_h: f64,
    m_b: F4<P>,
    rho_a: f64,
    rho_b: F4<P>,
    r_ab: &V4<P>,
    inv_r2_eta2: F4<P>,
    grad_w: &V4<P>,
    u_ab: &V4<P>,
) -> V4<P> {
    let mu_ab = u_ab.dot(r_ab).min(F4::splat(0.0)) * inv_r2_eta2;
    let pi_ab = -alpha_c_h * mu_ab * 2.0 / (rho_a + rho_b);
    grad_w * (-m_b * pi_ab)
}

/// The artificial viscosity term with its coefficient.
#[derive(Clone, Copy, Debug)]
pub struct ArtificialViscosity {
    /// alpha c h.
    pub alpha_c_h: f64,
}

impl ArtificialViscosity {
    pub fn new(alpha: f64, c: f64, h: f64) -> Self {
        ArtificialViscosity {
            alpha_c_h: alpha * c * h,
        }
    }
}

impl PairTerm<Vector> for ArtificialViscosity {
    type Sum = ();
    const READS_INV_R2: bool = true;
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("artificial_viscosity");
    }
    #[inline(always)]
    fn pair<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, acc: &mut V4<P>, _s: &mut ()) {
        let b = p.b;
        *acc += artificial_viscosity(
            self.alpha_c_h,
            b.gather(f.mass),
            a.rho,
            b.gather(f.rho),
            &p.r_ab,
            p.inv_r2_eta2,
            &p.grad,
            &p.u_ab,
        );
    }
    /// Pi_ab is symmetric: b's summand is -m_a Pi_ab grad_b W_ba =
    /// m_a Pi_ab grad_a W_ab.
    #[inline(always)]
    fn mutual<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, sh: &mut Shares<P, Vector, ()>) {
        let b = p.b;
        let grad_pi = artificial_viscosity(
            self.alpha_c_h,
            F4::splat(-1.0),
            a.rho,
            b.gather(f.rho),
            &p.r_ab,
            p.inv_r2_eta2,
            &p.grad,
            &p.u_ab,
        );
        *sh.q += grad_pi * -b.gather(f.mass);
        *sh.qb += grad_pi * F4::splat(f.mass[a.a]);
    }
}
