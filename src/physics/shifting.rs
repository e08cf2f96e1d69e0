//! Particle shifting (docs/method.md eq. 7.5): fluid particles drift a
//! little down the gradient of the particle concentration, from crowded
//! to sparse places, so that the arrangement stays near-uniform where the
//! flow stretches or compresses it (Lind et al. 2012, with the
//! anti-clumping weight of Sun et al. 2017):
//!
//!   du_a = -A h |u_a| P_a S_a,
//!   S_a  = sum_b V_b [1 + R (W_ab / W(dx))^4] grad_a W_ab,   R = 0.2,
//!   P_a  = I - n_a n_a^T  where div r_a < 1.97 (the surface cuts the support), else I,
//!   n_a  = N_a / |N_a|,  N_a = sum_b V_b grad_a W_ab,
//!   div r_a = -sum_b V_b r_ab . grad_a W_ab            (2 inside a full support)
//!
//! a term of the filter pass that adds to the drift correction (as XSPH):
//! positions move by du dt per step, the continuity and momentum
//! equations are unchanged. Only fluid particles shift; walls and bodies
//! count as neighbours, so a wall does not look like a free surface.
//! Within a kernel support of a free surface the shift keeps only its
//! part along the surface: particles there are not pushed out of the water.

use super::lans::{Filtered, FilteredLanes};
use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::dim::Vector;
use crate::lanes::{Path, F4, V4};

/// The anti-clumping weight's coefficient R (Sun et al. 2017).
pub const R: f64 = 0.2;
/// The position divergence below which a particle's kernel support is cut
/// by a free surface (2 in 2D with the support full, about 1 on the
/// surface): the free-surface region, where the shift keeps only its
/// part along the surface. (Measured on the half-buoyant entry at dx =
/// 10 mm, docs/method.md §7: with the region the surface row alone,
/// div r < 1.5, particles below it are pushed out through it, and the
/// cylinder ends 10.9 mm rms from the experiment; with 1.9, 10.5 mm;
/// with 1.97, 8.5 mm.)
pub const SURFACE_DIV_R: f64 = 1.97;

/// The anti-clumping weight of eq. 7.5 for each pair of a group,
/// 1 + R (W_ab / W(dx))^4 (the same for (a, b) and (b, a)).
#[inline(always)]
pub fn weight<P: Path>(w: F4<P>, inv_w_dx: f64) -> F4<P> {
    let ratio = w * inv_w_dx;
    let ratio2 = ratio * ratio;
    1.0 + R * (ratio2 * ratio2)
}

/// The three summands of eq. 7.5 for each pair of a group, seen from a,
/// with the pair's `weight`: V_b [weight] grad_a W_ab, V_b grad_a W_ab and
/// -V_b r_ab . grad_a W_ab.
#[inline(always)]
pub fn summands<P: Path>(
    v_b: F4<P>,
    weight: F4<P>,
    r_ab: &V4<P>,
    grad: &V4<P>,
) -> (V4<P>, V4<P>, F4<P>) {
    let vg = grad * v_b;
    (grad * (v_b * weight), vg, -(r_ab.dot(&vg)))
}

/// Particle shifting with its coefficient A.
#[derive(Clone, Copy, Debug)]
pub struct Shifting {
    /// A h (m).
    pub a_h: f64,
    /// 1 / W(dx), the kernel at the initial spacing.
    pub inv_w_dx: f64,
}

/// S_a, N_a and div r_a (eq. 7.5).
pub type ShiftSums = (Vector, (Vector, f64));

impl PairTerm<Filtered> for Shifting {
    type Sum = ShiftSums;
    const READS_VOLUME: bool = true;
    const READS_GRADIENT: bool = true;
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("shifting");
    }
    #[inline(always)]
    fn pair<P: Path>(
        &self,
        f: &Fields,
        _a: &Own,
        p: &Pair<P>,
        _q: &mut FilteredLanes<P>,
        s: &mut (V4<P>, (V4<P>, F4<P>)),
    ) {
        let wt = weight(p.w, self.inv_w_dx);
        add(s, summands(p.b.gather(f.volume), wt, &p.r_ab, &p.grad), 1.0);
    }
    /// b's summands are a's with V_a, r_ba = -r_ab and grad_b W_ba =
    /// -grad_a W_ab: the two gradient sums change sign, the divergence
    /// does not (the self pair adds zero).
    #[inline(always)]
    fn mutual<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        sh: &mut Shares<P, Filtered, ShiftSums>,
    ) {
        let wt = weight(p.w, self.inv_w_dx);
        add(
            sh.s,
            summands(p.b.gather(f.volume), wt, &p.r_ab, &p.grad),
            1.0,
        );
        let v_a = F4::splat(f.volume[a.a]);
        add(sh.sb, summands(v_a, wt, &p.r_ab, &p.grad), -1.0);
    }
    #[inline(always)]
    fn finish(&self, _f: &Fields, a: &Own, q: &mut Filtered, s: ShiftSums) {
        let (shift, (normal, div_r)) = s;
        let du = shift * (-self.a_h * a.u.norm());
        let surface = (div_r < SURFACE_DIV_R) as i32 as f64;
        let len = normal.norm();
        let n = if len > 0.0 {
            normal / len
        } else {
            Vector::zeros()
        };
        let du = du - n * (surface * du.dot(&n));
        q.correction += du * a.fluid;
    }
}

/// Adds a group's three summands to the partial sums, the two gradient
/// sums with the sign `sign` (+1 for a, -1 for b; exact either way).
#[inline(always)]
fn add<P: Path>(
    s: &mut (V4<P>, (V4<P>, F4<P>)),
    (shift, normal, div): (V4<P>, V4<P>, F4<P>),
    sign: f64,
) {
    let sign = F4::splat(sign);
    s.0 += shift * sign;
    s.1 .0 += normal * sign;
    s.1 .1 += div;
}
