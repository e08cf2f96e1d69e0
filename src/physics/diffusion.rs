//! Density diffusion (delta-SPH), added to the continuity equation (eq. 6):
//!   drho_a += delta h c sum_b V_b psi_ab . grad_a W_ab,   V_b = m_b / rho_b,
//!   psi_ab = 2 [(rho_a - rho_b) - (rho^H_a - rho^H_b)] r_ab / (r_ab^2 + eta2).
//! Molteni & Colagrossi (2009) diffuse the total density (rho^H = 0);
//! Fourtakas et al. (2019) only its dynamic part, the hydrostatic difference
//! rho^H_a - rho^H_b = rho0 g . r_ab / c^2 (the equation of state's
//! dP/drho = c^2 at rho0; exact for the linear law of eq. 8) taken out,
//! so that still water keeps its stratification. The sum runs over fluid
//! pairs only: dynamic boundary particles keep the density their own
//! continuity gives them. (docs/method.md §7.)

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::dim::Vector;
use crate::lanes::{Path, F4, V4};
use crate::model::DiffusionScheme;

/// The summand for each pair of a group, without delta h c: `hydro` is rho0/c^2 for
/// Fourtakas and 0 for Molteni, `g` gravity, `inv_r2_eta2` the
/// 1 / (r_ab^2 + eta^2) of psi_ab.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn density_diffusion<P: Path>(
    v_b: F4<P>,
    rho_a: f64,
    rho_b: F4<P>,
    hydro: f64,
    g: &Vector,
    r_ab: &V4<P>,
    inv_r2_eta2: F4<P>,
    grad_w: &V4<P>,
) -> F4<P> {
    let dynamic = (rho_a - rho_b) - hydro * V4::splat(*g).dot(r_ab);
    2.0 * v_b * dynamic * r_ab.dot(grad_w) * inv_r2_eta2
}

/// The delta-SPH term of the continuity pass, with its constants.
#[derive(Clone, Copy, Debug)]
pub struct DensityDiffusion {
    pub scheme: DiffusionScheme,
    /// delta h c.
    pub delta_hc: f64,
    /// rho0 / c^2 (Fourtakas) or 0 (Molteni).
    pub hydro: f64,
    pub g: Vector,
}

impl DensityDiffusion {
    pub fn new(d: crate::model::DensityDiffusion, h: f64, rho0: f64, c: f64, g: Vector) -> Self {
        DensityDiffusion {
            scheme: d.scheme,
            delta_hc: d.delta * h * c,
            hydro: match d.scheme {
                DiffusionScheme::Molteni => 0.0,
                DiffusionScheme::Fourtakas => rho0 / (c * c),
            },
            g,
        }
    }
}

impl PairTerm<f64> for DensityDiffusion {
    /// sum_{b fluid} V_b psi_ab . grad_a W_ab.
    type Sum = f64;
    const READS_VOLUME: bool = true;
    const READS_INV_R2: bool = true;
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push(match self.scheme {
            DiffusionScheme::Molteni => "density_diffusion_molteni",
            DiffusionScheme::Fourtakas => "density_diffusion_fourtakas",
        });
    }
    #[inline(always)]
    fn pair<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, _drho: &mut F4<P>, diff: &mut F4<P>) {
        let b = p.b;
        *diff += b.fluid(f.kind)
            * density_diffusion(
                b.gather(f.volume),
                a.rho,
                b.gather(f.rho),
                self.hydro,
                &self.g,
                &p.r_ab,
                p.inv_r2_eta2,
                &p.grad,
            );
    }
    /// b's summand: with a and b exchanged the density difference and the
    /// hydrostatic part change sign, r_ba . grad_b W_ba = r_ab . grad_a
    /// W_ab, and V_a takes V_b's place; it counts if a is fluid.
    #[inline(always)]
    fn mutual<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, sh: &mut Shares<P, f64, f64>) {
        let b = p.b;
        let one = density_diffusion(
            F4::splat(1.0),
            a.rho,
            b.gather(f.rho),
            self.hydro,
            &self.g,
            &p.r_ab,
            p.inv_r2_eta2,
            &p.grad,
        );
        *sh.s += b.fluid(f.kind) * b.gather(f.volume) * one;
        *sh.sb += -(a.fluid * f.volume[a.a]) * one;
    }
    #[inline(always)]
    fn finish(&self, _f: &Fields, a: &Own, drho: &mut f64, diff: f64) {
        *drho += a.fluid * self.delta_hc * diff;
    }
}
