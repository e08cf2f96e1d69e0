//! Boundaries: how wall and body particles take part in the passes
//! (docs/method.md §3, §8).
//!
//! A boundary model decides how the particles that stand for a wall or a
//! body surface get the density, pressure and velocity the fluid sees
//! through them. The seed's dynamic boundary particles ([`Model::Dbc`])
//! are the first model. Where the rest of the program needs to treat wall
//! particles apart (they are not integrated, have no acceleration, move
//! nowhere), it asks this module ([`is_fixed`], [`moves`]) rather than
//! testing the particle kind itself.
//!
//! How the particles are laid out along the tank is [`layout`]'s.

pub mod layout;

pub use layout::{tank_walls, LAYERS};

use crate::particles::Kind;

/// The boundary models a scene can choose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    /// Dynamic boundary particles (the seed's, docs/method.md §3): wall
    /// and body particles count as fluid particles in every interaction,
    /// their density following the continuity equation (eq. 6) and their
    /// pressure the equation of state (eq. 8), so a fluid particle that
    /// approaches them compresses them and is pushed back by the pressure
    /// term. Walls never move; body particles move with their body. No
    /// step runs before the passes. Its price, measured: the fluid stands
    /// about 1.2 dx off the boundary particles' centres.
    Dbc,
}

impl Model {
    pub const NAMES: [&'static str; 1] = ["dbc"];

    pub fn name(&self) -> &'static str {
        match self {
            Model::Dbc => "dbc",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "dbc" => Some(Model::Dbc),
            _ => None,
        }
    }
}

/// The boundary treatment of a run: the model of the tank's walls and of
/// the bodies.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Boundary {
    pub model: Model,
}

impl Boundary {
    /// The boundary of a scene (the seed's dynamic boundary particles: the
    /// only model so far).
    pub fn new(_scene: &crate::scene::Scene) -> Self {
        Boundary { model: Model::Dbc }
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
