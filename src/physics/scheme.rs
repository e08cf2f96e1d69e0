//! The scheme: the terms a scene's model switched on, assembled once at
//! setup, and the list of terms each pass sums (docs/method.md §1-2, §7).
//!
//! Every optional term is an `Option` field, built here from the scene in
//! one line; the pass lists at the bottom name the terms each pass sums,
//! in the order their summands are added. Adding a term is one new file in
//! `src/physics/` and its line in each of the two places below.

use super::artificial_viscosity::ArtificialViscosity;
use super::diffusion::DensityDiffusion;
use super::gravity::Gravity;
use super::lans::{Filter, LansTerm};
use super::shifting::Shifting;
use super::viscosity::Viscosity;
use super::xsph::Xsph;
use super::PairTerm;
use crate::scene::Scene;

/// Runs `$body` with `$t` bound to the terms of the continuity pass.
macro_rules! continuity_terms {
    ($s:expr, |$t:ident| $body:expr) => {
        $crate::with_terms!(
            $crate::physics::continuity::Continuity,
            [$s.diffusion],
            |$t| $body
        )
    };
}

/// Runs `$body` with `$t` bound to the terms of the filter pass (run only
/// where `Model::filter_pass`): the filter of eq. 15 (LANS), then XSPH,
/// then shifting.
macro_rules! filter_terms {
    ($s:expr, |$t:ident| $body:expr) => {
        $crate::with_terms!((), [$s.filter, $s.xsph, $s.shifting], |$t| $body)
    };
}

/// Runs `$body` with `$t` bound to the terms of the momentum pass.
macro_rules! momentum_terms {
    ($s:expr, |$t:ident| $body:expr) => {
        $crate::with_terms!(
            $crate::physics::pressure::Pressure,
            [$s.viscosity, $s.artificial_viscosity, $s.lans],
            |terms| {
                let $t = (terms, $s.gravity);
                $body
            }
        )
    };
}

/// Runs `$body` with `$t` bound to the continuity and momentum terms as
/// one term of the joint sweep (`super::joint::Joint`, the one-sweep
/// integrator). Density diffusion, if the scheme has it, sums beside eq.
/// 6 with its rate kept apart (`super::joint::Apart`): the Verlet step
/// applies it a step late (docs/method.md eq. 1.8).
macro_rules! joint_terms {
    ($s:expr, |$t:ident| $body:expr) => {
        momentum_terms!($s, |momentum| {
            let continuity = $crate::physics::continuity::Continuity;
            match $s.diffusion {
                None => {
                    let $t = $crate::physics::joint::joint(continuity, momentum);
                    $body
                }
                Some(diffusion) => {
                    let apart = $crate::physics::joint::Beside(continuity, diffusion);
                    let $t = $crate::physics::joint::joint(apart, momentum);
                    $body
                }
            }
        })
    };
}

/// The terms of a scene, with their constants.
#[derive(Clone, Copy, Debug)]
pub struct Scheme {
    /// Continuity pass (eq. 6 is always there).
    pub diffusion: Option<DensityDiffusion>,
    /// Filter pass (LANS, XSPH or shifting): eq. 15 (LANS's), then XSPH,
    /// then shifting.
    pub filter: Option<Filter>,
    pub xsph: Option<Xsph>,
    pub shifting: Option<Shifting>,
    /// Momentum pass (the pressure term is always there, gravity last).
    pub viscosity: Option<Viscosity>,
    pub artificial_viscosity: Option<ArtificialViscosity>,
    pub lans: Option<LansTerm>,
    pub gravity: Gravity,
}

impl Scheme {
    /// The scheme of the scene's model, with its fluid's constants (rho_0,
    /// c, mu, gravity) and its kernel at its resolution (h, and the
    /// kernel's value at the initial spacing, which shifting reads).
    pub fn new(scene: &Scene) -> Self {
        let (model, fluid, res) = (&scene.model, &scene.fluid, scene.resolution());
        let (h, rho0, c, g) = (res.h, fluid.rho0, fluid.c, fluid.gravity());
        Scheme {
            diffusion: model
                .density_diffusion
                .map(|d| DensityDiffusion::new(d, h, rho0, c, g)),
            filter: model.lans.is_some().then(|| Filter::new(model.lans)),
            xsph: model.xsph.map(|epsilon| Xsph { epsilon }),
            shifting: model.shifting.map(|a| Shifting {
                a_h: a * h,
                inv_w_dx: 1.0 / scene.kernel.w(h, res.dx),
            }),
            viscosity: Viscosity::new(fluid.mu),
            artificial_viscosity: model
                .artificial_viscosity
                .map(|alpha| ArtificialViscosity::new(alpha, c, h)),
            lans: model.lans.map(LansTerm::new),
            gravity: Gravity { g },
        }
    }

    /// The names of the terms each pass sums, in pass order (`summary.json`
    /// `terms`, and `check`).
    pub fn names(&self) -> Vec<&'static str> {
        let mut t = Vec::new();
        continuity_terms!(self, |terms| terms.names(&mut t));
        t.push("eos");
        filter_terms!(self, |terms| {
            PairTerm::<super::lans::Filtered>::names(&terms, &mut t)
        });
        momentum_terms!(self, |terms| terms.names(&mut t));
        t
    }
}

pub(crate) use {continuity_terms, filter_terms, joint_terms, momentum_terms};
