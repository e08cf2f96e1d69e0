//! The generalised wall boundary of Adami, Hu & Adams (2012),
//! docs/method.md eqs. 8.2-8.4.
//!
//! Each wall or body particle w takes, from the fluid particles f around it,
//!   p_w = [ sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf ] / sum_f W_wf   (8.2)
//! (r_wf = r_w - r_f, a_w the wall's own acceleration: zero for the tank,
//! the rigid-body acceleration of the point for a body), clipped at zero
//! (eq. 8.9: a wall never pulls water onto itself), and the density of
//! the equation of state at p_w. The viscous terms see the velocity
//!   no-slip:   2 u_w - u~_w,   free-slip: u~_w,   u~_w = sum_f u_f W_wf / sum_f W_wf  (8.3)
//! so that the fluid meets a no-slip wall at the wall's velocity and a
//! free-slip one with no shear. Continuity sees the wall's own velocity
//! u_w (eq. 8.4). A particle with no fluid within its support gets zero
//! gauge pressure, rho0 and its own velocity.

use super::{Extrapolated, FluidConstants, Slip};
use crate::dim::Vector;
use crate::kernel::Kernel;
use crate::neighbours::Grid;
use crate::particles::{Kind, Particles};

/// Eqs. 8.2-8.3 for boundary particle `w`, which moves at `u_w` with
/// acceleration `a_w`.
#[allow(clippy::too_many_arguments)]
pub fn extrapolate<K: Kernel>(
    k: &K,
    fluid: &FluidConstants,
    ps: &Particles,
    grid: &Grid,
    w: usize,
    a_w: &Vector,
    u_w: &Vector,
    slip: Slip,
) -> Extrapolated {
    let (mut sum_w, mut sum_p) = (0.0, 0.0);
    let (mut sum_rho_r, mut sum_u) = (Vector::zeros(), Vector::zeros());
    // The particles of the grid's three candidate ranges of w, in index
    // order: the pairs of w's row of the list (a subset of them, holding
    // every pair now within the support) and others, all beyond the
    // support where the list has none. Beyond it the kernel is exactly
    // zero, so the sums are those over w's row, bit for bit; the test
    // below only skips the far candidates (its margin leaves the cut to
    // the kernel). A list of each pair once has no row for w.
    let (xw, near2) = (ps.pos[w], k.support() * k.support() * (1.0 + 1e-9));
    for range in grid.candidates(w) {
        for f in range {
            let r_wf = xw - ps.pos[f];
            let r2 = r_wf.norm_squared();
            if r2 >= near2 {
                continue;
            }
            // Only fluid neighbours count (a multiplier, not a branch).
            let wf = ((ps.kind[f] == Kind::Fluid) as i32 as f64) * k.w_sq(r2);
            sum_w += wf;
            sum_p += ps.p[f] * wf;
            sum_rho_r += r_wf * (ps.rho[f] * wf);
            sum_u += ps.vel_half[f] * wf;
        }
    }
    if sum_w <= 0.0 {
        return Extrapolated {
            rho: fluid.rho0,
            p: 0.0,
            vel: *u_w,
        };
    }
    let p = ((sum_p + (fluid.gravity - a_w).dot(&sum_rho_r)) / sum_w).max(0.0);
    let smoothed = sum_u / sum_w;
    Extrapolated {
        rho: fluid.eos.density(p, fluid.rho0, fluid.c),
        p,
        vel: match slip {
            Slip::NoSlip => u_w * 2.0 - smoothed,
            Slip::FreeSlip => smoothed,
        },
    }
}
