//! The modified dynamic boundary of English et al. (2022),
//! docs/method.md eqs. 8.5-8.8.
//!
//! Each boundary particle b has a ghost node g, its mirror across the
//! boundary interface (`layout`: the tank's faces, the body's surface; at
//! a corner, the corner point). At g the density and its gradient are
//! fitted to the fluid around it to first order: with V_f = m_f / rho_f,
//! d_f = r_f - r_g and grad W = grad_g W(r_g - r_f),
//!   [ sum V W        sum V d_x W        sum V d_y W      ] [rho_g   ]   [ sum m W      ]
//!   [ sum V dW/dx    sum V d_x dW/dx    sum V d_y dW/dx  ] [drho/dx ] = [ sum m dW/dx  ]   (8.6)
//!   [ sum V dW/dy    sum V d_x dW/dy    sum V d_y dW/dy  ] [drho/dy ]   [ sum m dW/dy  ]
//! and rho_b = rho_g + (r_b - r_g) . grad rho_g (8.7). Where the matrix is
//! nearly singular (|det| < 1e-3; the matrix is about the identity under
//! a full support) the Shepard average rho_g = sum m W / sum V W is used,
//! with no gradient (8.8); with no fluid around g, rho0. rho_b is clipped
//! at rho0 (zero gauge pressure, eq. 8.9), its pressure follows from the
//! equation of state, and its velocity is DBC's (the wall's own).

use super::{Extrapolated, FluidConstants};
use crate::dim::Vector;
use crate::kernel::Kernel;
use crate::neighbours::Grid;
use crate::particles::{Kind, Particles};
use nalgebra::{Matrix3, Vector3};

/// The determinant below which the first-order fit gives way to Shepard's.
pub const DET_MIN: f64 = 1e-3;

/// Eqs. 8.6-8.8 for boundary particle `b` with ghost node `ghost`.
pub fn extrapolate<K: Kernel>(
    k: &K,
    fluid: &FluidConstants,
    ps: &Particles,
    grid: &Grid,
    b: usize,
    ghost: &Vector,
) -> Extrapolated {
    let support2 = k.support() * k.support();
    let mut m = Matrix3::<f64>::zeros();
    let mut rhs = Vector3::<f64>::zeros();
    for range in grid.candidates_of_point(ghost) {
        for f in range {
            let r_gf = ghost - ps.pos[f];
            let r2 = r_gf.norm_squared();
            if ps.kind[f] != Kind::Fluid || r2 >= support2 {
                continue;
            }
            let w = k.w_sq(r2);
            let grad = r_gf * k.grad_factor_sq(r2);
            let (mass, v) = (ps.mass[f], ps.mass[f] / ps.rho[f]);
            // Row i of eq. 8.6 is q_i V [1, d_x, d_y], q = (W, dW/dx, dW/dy).
            let d = -r_gf;
            let q = Vector3::new(w, grad.x, grad.y);
            m += q * Vector3::new(1.0, d.x, d.y).transpose() * v;
            rhs += q * mass;
        }
    }
    // One LU factorisation gives both the determinant and the solution.
    let lu = m.lu();
    let first_order = if lu.determinant().abs() >= DET_MIN {
        lu.solve(&rhs)
    } else {
        None
    };
    let rho = match first_order {
        Some(s) => s[0] + (ps.pos[b] - ghost).dot(&Vector::new(s[1], s[2])),
        None => shepard(&m, &rhs, fluid.rho0),
    };
    let rho = rho.max(fluid.rho0);
    Extrapolated {
        rho,
        p: fluid.eos.pressure(rho, fluid.rho0, fluid.c),
        vel: ps.vel_half[b],
    }
}

/// The Shepard average sum m W / sum V W, or rho0 with no fluid.
fn shepard(m: &Matrix3<f64>, rhs: &Vector3<f64>, rho0: f64) -> f64 {
    if m[(0, 0)] > 0.0 {
        rhs[0] / m[(0, 0)]
    } else {
        rho0
    }
}
