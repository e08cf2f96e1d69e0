//! The continuity equation (method.md eq. 6):
//!
//!   d rho_a / dt = sum_b m_b u_ab . grad_a W_ab

use crate::dim::Vector;

/// The summand of eq. 6 for one pair.
#[inline(always)]
pub fn density_rate(m_b: f64, u_ab: &Vector, grad_w: &Vector) -> f64 {
    m_b * u_ab.dot(grad_w)
}
