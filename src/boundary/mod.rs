//! Boundaries: how wall and body particles take part in the passes
//! (docs/method.md §3, §8).
//!
//! A boundary model decides how the particles that stand for a wall or a
//! body surface get the density, pressure and velocity the fluid sees
//! through them. Three models:
//! - [`Model::Dbc`], the seed's dynamic boundary particles: they evolve
//!   like fluid (continuity, equation of state); no step of their own;
//! - [`Model::Adami`] (`adami.rs`): pressure extrapolated from the fluid
//!   with the hydrostatic and inertial head across the gap (eq. 8.2),
//!   no-slip or free-slip velocity for the viscous term (eq. 8.3);
//! - [`Model::Mdbc`] (`mdbc.rs`): density extrapolated to the particle from
//!   its ghost node, its mirror across the boundary interface (eq. 8.5-8.8).
//!
//! The tank has one model and each body its own; the models other than
//! DBC run one pass ([`Boundary::extrapolate`]) between the equation of
//! state and the momentum pass. Where the rest of the program needs to
//! treat wall particles apart (they are not integrated, have no
//! acceleration, move nowhere), it asks this module ([`is_fixed`],
//! [`moves`]) rather than testing the particle kind itself.
//!
//! How the particles are laid out, and where each one's ghost node lies
//! (the interface geometry, from the tank's and bodies' shapes), is
//! [`layout`]'s; where the tank's faces and the solid behind them are,
//! [`faces`]'s. With the extrapolating models the tank's faces are also
//! impermeable on the fluid's velocity ([`kinematic`], eq. 8.10), where
//! the wall pressure of a thin sheet is too small to hold it.

pub mod adami;
pub mod faces;
pub mod kinematic;
pub mod layout;
pub mod mdbc;

pub use faces::Faces;
pub use layout::{tank_walls, LAYERS};

use crate::dim::Vector;
use crate::kernel::Kernel;
use crate::neighbours::Grid;
use crate::particles::{Kind, Particles};
use crate::physics::eos::Eos;
use rayon::prelude::*;

/// The velocity a wall presents to the viscous term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Slip {
    /// 2 u_w - the fluid's smoothed velocity: no relative velocity at the interface.
    NoSlip,
    /// The fluid's smoothed velocity: no shear from the wall.
    FreeSlip,
}

impl Slip {
    pub const NAMES: [&'static str; 2] = ["no_slip", "free_slip"];
    pub fn name(&self) -> &'static str {
        match self {
            Slip::NoSlip => "no_slip",
            Slip::FreeSlip => "free_slip",
        }
    }
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "no_slip" => Some(Slip::NoSlip),
            "free_slip" => Some(Slip::FreeSlip),
            _ => None,
        }
    }
}

/// The boundary models a scene can choose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    /// Dynamic boundary particles (the seed's, docs/method.md §3): wall
    /// and body particles count as fluid particles in every interaction,
    /// their density following the continuity equation (eq. 6) and their
    /// pressure the equation of state (eq. 8), so a fluid particle that
    /// approaches them compresses them and is pushed back by the pressure
    /// term. Walls never move; body particles move with their body.
    /// Measured: the fluid stands about 1.2 dx off their centres.
    Dbc,
    /// Adami, Hu & Adams (2012), docs/method.md eqs. 8.2-8.4.
    Adami(Slip),
    /// English et al. (2022), docs/method.md eqs. 8.5-8.8.
    Mdbc,
}

impl Model {
    pub const NAMES: [&'static str; 3] = ["dbc", "adami", "mdbc"];

    pub fn name(&self) -> &'static str {
        match self {
            Model::Dbc => "dbc",
            Model::Adami(_) => "adami",
            Model::Mdbc => "mdbc",
        }
    }

    /// The model of a name, with Adami's slip condition (no-slip unless given).
    pub fn from_name(name: &str, slip: Option<Slip>) -> Option<Self> {
        match name {
            "dbc" => Some(Model::Dbc),
            "adami" => Some(Model::Adami(slip.unwrap_or(Slip::NoSlip))),
            "mdbc" => Some(Model::Mdbc),
            _ => None,
        }
    }

    /// A label: "dbc", "adami (no_slip)", "mdbc".
    pub fn label(&self) -> String {
        match self {
            Model::Adami(s) => format!("adami ({})", s.name()),
            m => m.name().to_string(),
        }
    }
}

/// The rigid motion of a body at the boundary pass: what gives a body
/// particle its acceleration (Adami's inertial head) and its ghost node.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RigidMotion {
    pub centre: Vector,
    pub angle: f64,
    /// The centre's acceleration (m/s^2) and the angular acceleration (rad/s^2).
    pub acc: Vector,
    pub alpha: f64,
    pub omega: f64,
}

impl RigidMotion {
    /// The body-frame offset `local` turned to the body's orientation.
    pub fn rotate(&self, local: &Vector) -> Vector {
        crate::body::rotate(self.angle, local)
    }

    /// The acceleration of the body point at `x`:
    /// a_c + alpha z x r - omega^2 r, r = x - centre.
    pub fn acceleration_at(&self, x: &Vector) -> Vector {
        let r = x - self.centre;
        self.acc + Vector::new(-r.y, r.x) * self.alpha - r * (self.omega * self.omega)
    }
}

/// The boundary treatment of a run: the model of the tank's walls and of
/// each body.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Boundary {
    pub tank: Model,
    pub bodies: Vec<Model>,
}

/// The fluid constants a boundary pass needs.
#[derive(Clone, Copy, Debug)]
pub struct FluidConstants {
    pub rho0: f64,
    pub c: f64,
    pub eos: Eos,
    pub gravity: Vector,
}

/// What the boundary pass gives a wall or body particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct Extrapolated {
    pub rho: f64,
    pub p: f64,
    /// The velocity the viscous terms see.
    pub vel: Vector,
}

impl Boundary {
    /// The boundary of a scene: its tank's model and each body's.
    pub fn new(scene: &crate::scene::Scene) -> Self {
        Boundary {
            tank: scene.boundary,
            bodies: scene
                .bodies
                .iter()
                .map(|b| b.boundary.unwrap_or(scene.boundary))
                .collect(),
        }
    }

    /// Whether any model needs the boundary pass (every one but DBC).
    pub fn has_pass(&self) -> bool {
        self.tank != Model::Dbc || self.bodies.iter().any(|m| *m != Model::Dbc)
    }

    /// The model of particle `i`: the tank's for a wall particle, its
    /// body's for a body particle.
    #[inline]
    fn model_of(&self, ps: &Particles, i: usize) -> Model {
        match ps.kind[i] {
            Kind::Body => self.bodies[ps.body[i] as usize],
            _ => self.tank,
        }
    }

    /// The label of the models in use: "adami (no_slip)" or, when bodies
    /// differ from the tank, "tank adami (no_slip), body 0 dbc".
    pub fn label(&self) -> String {
        if self.bodies.iter().all(|m| *m == self.tank) {
            return self.tank.label();
        }
        let mut s = format!("tank {}", self.tank.label());
        for (i, m) in self.bodies.iter().enumerate() {
            s += &format!(", body {i} {}", m.label());
        }
        s
    }

    /// The boundary pass: for every wall and body particle of a model other
    /// than DBC, its density, pressure and the velocity the viscous terms
    /// see, from the fluid around it (at the current densities and
    /// pressures of the fluid, and velocities `ps.vel_half`). Writes
    /// `ps.rho`, `ps.p`, `p_rho2` and `vel_seen` of those particles and
    /// `vel_seen` = `ps.vel_half` of every other particle. `bodies` is the
    /// rigid motion of each body; `grid` that of the last neighbour build
    /// (both models query it, not the list); `out` is scratch, one entry
    /// per wall or body particle (fluid particles, nearly all of a run,
    /// take no room in it).
    #[allow(clippy::too_many_arguments)]
    pub fn extrapolate<K: Kernel>(
        &self,
        k: &K,
        fluid: &FluidConstants,
        ps: &mut Particles,
        grid: &Grid,
        bodies: &[RigidMotion],
        p_rho2: &mut [f64],
        vel_seen: &mut Vec<Vector>,
        out: &mut Vec<(u32, Option<Extrapolated>)>,
    ) {
        out.clear();
        out.extend(
            (0..ps.len() as u32)
                .filter_map(|i| (ps.kind[i as usize] != Kind::Fluid).then_some((i, None))),
        );
        {
            let ps: &Particles = ps;
            out.par_iter_mut().with_min_len(64).for_each(|(i, o)| {
                // A wall or body particle (the entries hold no other);
                // a body's moves with it.
                let i = *i as usize;
                let body = (ps.kind[i] == Kind::Body).then(|| &bodies[ps.body[i] as usize]);
                *o = match self.model_of(ps, i) {
                    Model::Dbc => None,
                    Model::Adami(slip) => {
                        let (a_w, u_w) = match body {
                            Some(m) => (m.acceleration_at(&ps.pos[i]), ps.vel_half[i]),
                            None => (Vector::zeros(), Vector::zeros()),
                        };
                        Some(adami::extrapolate(k, fluid, ps, grid, i, &a_w, &u_w, slip))
                    }
                    Model::Mdbc => {
                        let ghost = match body {
                            Some(m) => m.centre + m.rotate(&ps.ghost(i)),
                            None => ps.ghost(i),
                        };
                        Some(mdbc::extrapolate(k, fluid, ps, grid, i, &ghost))
                    }
                };
            });
        }
        vel_seen.clone_from(&ps.vel_half);
        for &(i, o) in out.iter() {
            if let Some(e) = o {
                let i = i as usize;
                ps.rho[i] = e.rho;
                ps.p[i] = e.p;
                p_rho2[i] = e.p / (e.rho * e.rho);
                vel_seen[i] = e.vel;
            }
        }
    }
}

/// Whether particles of this kind are held fixed in place: tank walls
/// (never moved, velocity zero, no acceleration computed).
#[inline(always)]
pub fn is_fixed(kind: Kind) -> bool {
    kind == Kind::Wall
}

/// Whether particles of this kind move: fluid particles with the flow,
/// body particles with their body.
#[inline(always)]
pub fn moves(kind: Kind) -> bool {
    !is_fixed(kind)
}
