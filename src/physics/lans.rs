//! The LANS-alpha terms of the seed (method.md §2), with alpha = 0.
//!
//! Filtered velocity (eq. 15), the filter kernel G taken equal to W:
//!   ubar_a = sum_b V_b u_b W_ab,        V_b = m_b / rho_b, b = a included,
//! optionally Shepard-normalised by sum_b V_b W_ab.
//! Extra acceleration (eqs. 17-18), added to eq. 7:
//!   paper form:       sum_b V_b [1/2 |ubar_b|^2 - u_a . ubar_b] grad_a W_ab
//!   difference form:  sum_b V_b ([..]_b - [..]_a) grad_a W_ab,
//!                     [..]_a = 1/2 |ubar_a|^2 - u_a . ubar_a,
//! which is the SPH gradient of 1/2 |ubar|^2 minus u_j grad ubar_j
//! (eq. 13). The difference form is the paper form less [..]_a times
//! sum_b V_b grad_a W_ab, the gradient of one, which vanishes in the
//! interior of a full kernel support but not at a free surface.

use crate::dim::Vector;

/// The filter summand of eq. 15 for one pair: V_b u_b W_ab, and the
/// Shepard weight V_b W_ab.
#[inline(always)]
pub fn filter(v_b: f64, u_b: &Vector, w: f64) -> (Vector, f64) {
    let vw = v_b * w;
    (u_b * vw, vw)
}

/// The bracket of eq. 17 for a filtered velocity ubar seen from a particle
/// moving at u_a: 1/2 |ubar|^2 - u_a . ubar.
#[inline(always)]
pub fn bracket(u_a: &Vector, ubar: &Vector) -> f64 {
    0.5 * ubar.norm_squared() - u_a.dot(ubar)
}

/// The paper-form summand of eq. 17 for one pair, V_b [..]_b grad_a W_ab,
/// and the summand of the gradient of one, V_b grad_a W_ab, that the
/// difference form subtracts (times [..]_a).
#[inline(always)]
pub fn term(v_b: f64, u_a: &Vector, ubar_b: &Vector, grad_w: &Vector) -> (Vector, Vector) {
    let vg = grad_w * v_b;
    (vg * bracket(u_a, ubar_b), vg)
}

/// XSPH (Monaghan 1989) summand for one pair, without its epsilon:
/// m_b / rho_bar_ab (u_b - u_a) W_ab, rho_bar_ab = (rho_a + rho_b)/2.
#[inline(always)]
pub fn xsph(m_b: f64, rho_a: f64, rho_b: f64, u_ba: &Vector, w: f64) -> Vector {
    u_ba * (2.0 * m_b * w / (rho_a + rho_b))
}
