//! Density diffusion (delta-SPH), added to the continuity equation (eq. 6):
//!   drho_a += delta h c sum_b V_b psi_ab . grad_a W_ab,   V_b = m_b / rho_b,
//!   psi_ab = 2 [(rho_a - rho_b) - (rho^H_a - rho^H_b)] r_ab / (r_ab^2 + eta2).
//! Molteni & Colagrossi (2009) diffuse the total density (rho^H = 0);
//! Fourtakas et al. (2019) only its dynamic part, the hydrostatic difference
//! rho^H_a - rho^H_b = rho0 g . r_ab / c^2 (the equation of state's
//! dP/drho = c^2 at rho0; exact for the linear law of eq. 8) taken out,
//! so that still water keeps its stratification. The sum runs over fluid
//! pairs only: dynamic boundary particles keep the density their own
//! continuity gives them.

use crate::dim::Vector;

/// The summand for one pair, without delta h c: `hydro` is rho0/c^2 for
/// Fourtakas and 0 for Molteni, `g` gravity.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn density_diffusion(
    v_b: f64,
    rho_a: f64,
    rho_b: f64,
    hydro: f64,
    g: &Vector,
    r_ab: &Vector,
    r2: f64,
    eta2: f64,
    grad_w: &Vector,
) -> f64 {
    let dynamic = (rho_a - rho_b) - hydro * g.dot(r_ab);
    2.0 * v_b * dynamic * r_ab.dot(grad_w) / (r2 + eta2)
}
