//! The momentum equation (method.md eq. 7):
//!
//!   du_a/dt = g - sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab
//!               + sum_b 2 mu m_b (r_ab . grad_a W_ab) / (rho_a rho_b (r_ab^2 + 0.01 h^2)) u_ab
//!
//! The first sum is the symmetric pressure gradient, the second Morris,
//! Fox & Zhu's (1997) laminar viscosity.

use crate::dim::Vector;

/// The pressure summand of eq. 7 for one pair: -m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab.
/// `pa_rho2` and `pb_rho2` are P/rho^2 of each particle.
#[inline(always)]
pub fn pressure(m_b: f64, pa_rho2: f64, pb_rho2: f64, grad_w: &Vector) -> Vector {
    grad_w * (-m_b * (pa_rho2 + pb_rho2))
}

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

/// Monaghan's (1992) artificial viscosity summand for one pair,
/// -m_b Pi_ab grad_a W_ab with
///   Pi_ab = -alpha c h mu_ab / rho_bar_ab,  mu_ab = min(u_ab . r_ab, 0) / (r_ab^2 + eta2),
/// rho_bar_ab = (rho_a + rho_b)/2: it acts only between approaching
/// particles (the min keeps the loop free of a branch).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn artificial_viscosity(
    alpha_c_h: f64,
    m_b: f64,
    rho_a: f64,
    rho_b: f64,
    r_ab: &Vector,
    r2: f64,
    eta2: f64,
    grad_w: &Vector,
    u_ab: &Vector,
) -> Vector {
    let mu_ab = u_ab.dot(r_ab).min(0.0) / (r2 + eta2);
    let pi_ab = -alpha_c_h * mu_ab * 2.0 / (rho_a + rho_b);
    grad_w * (-m_b * pi_ab)
}
