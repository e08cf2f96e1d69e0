//! Energy accounting: the measure of the stability suite.
//!
//! The total energy per metre of span (J/m) is
//!   E = sum_fluid m_a (|u_a|^2 / 2 + phi(x_a) + e(rho_a))
//!     + sum_bodies (M |u_c|^2 / 2 + N_c omega_c^2 / 2 + M phi(x_c)),
//! with phi(x) = -g . x - phi_0 the potential per unit mass and e(rho) the
//! elastic energy per unit mass of the equation of state (the work of
//! compression, int P / rho^2 d rho from rho0; `Eos::elastic_energy`).
//! The datum phi_0 is the lowest potential of a fluid or body particle at
//! the start, so the potential energy is what the water and the bodies
//! could give up falling to the lowest point of the scene, and E(0) > 0.
//!
//! Viscosity dissipates energy and nothing in the scene supplies any, so
//! E may only fall; the drift (E - E(0)) / E(0) is the measure. Wall and
//! body particles are left out of the sums: walls do not move and body
//! particles carry the body's motion, counted through the body itself.
//! The compression energy of their densities (dynamic boundary particles)
//! is the one part of the mechanical energy left out.
//!
//! The sums run serially in storage order: the same for any thread count.

use crate::body::Body;
use crate::dim::Vector;
use crate::particles::{Kind, Particles};
use crate::physics::eos::Eos;

/// The parts of the total energy (J/m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Fluid and bodies (translation and rotation).
    pub kinetic: f64,
    /// The fluid's part of `kinetic` (the series' `kinetic_energy`).
    pub fluid_kinetic: f64,
    /// Fluid and bodies, above the datum.
    pub potential: f64,
    /// Fluid compression.
    pub elastic: f64,
}

impl Energy {
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential + self.elastic
    }
}

/// What the energy is measured with: the fluid's EOS, gravity and datum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Accounting {
    pub eos: Eos,
    pub rho0: f64,
    pub c: f64,
    pub gravity: Vector,
    /// phi_0 (J/kg).
    pub datum: f64,
}

impl Accounting {
    /// The datum at the lowest fluid or body particle of `ps`.
    pub fn new(eos: Eos, rho0: f64, c: f64, gravity: Vector, ps: &Particles) -> Self {
        let datum = (0..ps.len())
            .filter(|&i| crate::boundary::moves(ps.kind[i]))
            .map(|i| -gravity.dot(&ps.pos[i]))
            .fold(f64::INFINITY, f64::min);
        Accounting {
            eos,
            rho0,
            c,
            gravity,
            datum: if datum.is_finite() { datum } else { 0.0 },
        }
    }

    /// Potential per unit mass at `x` (J/kg).
    fn phi(&self, x: &Vector) -> f64 {
        -self.gravity.dot(x) - self.datum
    }

    /// The energy of the fluid particles (their velocities `vel`, full-step)
    /// and of the bodies.
    pub fn measure(&self, ps: &Particles, bodies: &[Body]) -> Energy {
        let mut e = Energy::default();
        for i in 0..ps.len() {
            if ps.kind[i] != Kind::Fluid {
                continue;
            }
            let m = ps.mass[i];
            e.kinetic += 0.5 * m * ps.vel[i].norm_squared();
            e.potential += m * self.phi(&ps.pos[i]);
            e.elastic += m * self.eos.elastic_energy(ps.rho[i], self.rho0, self.c);
        }
        e.fluid_kinetic = e.kinetic;
        for b in bodies {
            e.kinetic += 0.5 * b.mass * b.vel.norm_squared() + 0.5 * b.inertia * b.omega * b.omega;
            e.potential += b.mass * self.phi(&b.centre);
        }
        e
    }
}
