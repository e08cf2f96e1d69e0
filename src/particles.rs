//! Particle storage: structure of arrays, one `Vec` per field.
//!
//! Every field of particle `i` lives at index `i` of each array. The arrays
//! are reordered by grid cell at every neighbour list rebuild (see
//! `neighbours`), so `id` keeps each particle's identity across reorders.

use crate::dim::Vector;

/// What a particle is (method.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[repr(u8)]
pub enum Kind {
    /// Moves with the flow.
    Fluid = 0,
    /// Dynamic boundary particle of a fixed wall: density by continuity,
    /// pressure by the equation of state, position fixed, velocity zero.
    Wall = 1,
    /// Particle of a rigid body: moves with the body.
    Body = 2,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Fluid => "fluid",
            Kind::Wall => "wall",
            Kind::Body => "body",
        }
    }
}

/// All particles of a run.
#[derive(Clone, Debug, Default)]
pub struct Particles {
    /// Position (m).
    pub pos: Vec<Vector>,
    /// Velocity (m/s) at the end of the last step.
    pub vel: Vec<Vector>,
    /// Density (kg/m^3).
    pub rho: Vec<f64>,
    /// Pressure (Pa), from the equation of state at the current density
    /// (written by the pipeline's eos pass, after the density update).
    pub p: Vec<f64>,
    /// Mass per unit span (kg/m).
    pub mass: Vec<f64>,
    pub kind: Vec<Kind>,
    /// Stable identity (the index at creation).
    pub id: Vec<u32>,
    /// The body a body particle belongs to (`body::NO_BODY` for others).
    pub body: Vec<u32>,
    /// A body particle's offset from its body's centre, in the body frame.
    pub local: Vec<Vector>,
    /// Acceleration du/dt (m/s^2), the momentum equation's result.
    pub acc: Vec<Vector>,
    /// Density rate d rho/dt (kg/m^3/s), the continuity equation's result.
    pub drho: Vec<f64>,
    /// Half-step velocity of the leapfrog (m/s).
    pub vel_half: Vec<Vector>,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Appends one particle at rest.
    pub fn push(&mut self, kind: Kind, pos: Vector, rho: f64, mass: f64) {
        let id = self.pos.len() as u32;
        self.pos.push(pos);
        self.vel.push(Vector::zeros());
        self.rho.push(rho);
        self.p.push(0.0);
        self.mass.push(mass);
        self.kind.push(kind);
        self.id.push(id);
        self.body.push(crate::body::NO_BODY);
        self.local.push(Vector::zeros());
        self.acc.push(Vector::zeros());
        self.drho.push(0.0);
        self.vel_half.push(Vector::zeros());
    }

    /// Appends a particle of body `body` at body-frame offset `local`.
    pub fn push_body(&mut self, body: u32, local: Vector, pos: Vector, rho: f64, mass: f64) {
        self.push(Kind::Body, pos, rho, mass);
        let last = self.len() - 1;
        self.body[last] = body;
        self.local[last] = local;
    }

    /// How many particles of each kind: (fluid, wall, body).
    pub fn count_by_kind(&self) -> (usize, usize, usize) {
        let mut n = (0, 0, 0);
        for k in &self.kind {
            match k {
                Kind::Fluid => n.0 += 1,
                Kind::Wall => n.1 += 1,
                Kind::Body => n.2 += 1,
            }
        }
        n
    }

    /// The storage indices in the order of the particles' ids (the order of
    /// creation, which outputs keep whatever the storage order).
    pub fn by_id(&self) -> Vec<u32> {
        let mut order: Vec<u32> = (0..self.len() as u32).collect();
        order.sort_by_key(|&i| self.id[i as usize]);
        order
    }

    /// Reorders every array so that new index `i` holds old particle `order[i]`.
    pub fn permute(&mut self, order: &[u32]) {
        reorder(&mut self.pos, order);
        reorder(&mut self.vel, order);
        reorder(&mut self.rho, order);
        reorder(&mut self.p, order);
        reorder(&mut self.mass, order);
        reorder(&mut self.kind, order);
        reorder(&mut self.id, order);
        reorder(&mut self.body, order);
        reorder(&mut self.local, order);
        reorder(&mut self.acc, order);
        reorder(&mut self.drho, order);
        reorder(&mut self.vel_half, order);
    }
}

impl Particles {
    /// Writes every array, in storage order, into a checkpoint.
    pub fn save(&self, e: &mut crate::checkpoint::Encoder) {
        e.vectors(&self.pos);
        e.vectors(&self.vel);
        e.f64s(&self.rho);
        e.f64s(&self.p);
        e.f64s(&self.mass);
        e.u8s(&self.kind.iter().map(|k| *k as u8).collect::<Vec<u8>>());
        e.u32s(&self.id);
        e.u32s(&self.body);
        e.vectors(&self.local);
        e.vectors(&self.acc);
        e.f64s(&self.drho);
        e.vectors(&self.vel_half);
    }

    /// Reads the arrays `save` wrote; `n` is the particle count expected.
    pub fn restore(d: &mut crate::checkpoint::Decoder, n: usize) -> Result<Particles, String> {
        let n = Some(n);
        let pos = d.vectors(n)?;
        let vel = d.vectors(n)?;
        let rho = d.f64s(n)?;
        let p = d.f64s(n)?;
        let mass = d.f64s(n)?;
        let kind = d
            .u8s(n)?
            .into_iter()
            .map(|k| match k {
                0 => Ok(Kind::Fluid),
                1 => Ok(Kind::Wall),
                2 => Ok(Kind::Body),
                _ => Err(format!("unknown particle kind {k}")),
            })
            .collect::<Result<Vec<Kind>, String>>()?;
        Ok(Particles {
            pos,
            vel,
            rho,
            p,
            mass,
            kind,
            id: d.u32s(n)?,
            body: d.u32s(n)?,
            local: d.vectors(n)?,
            acc: d.vectors(n)?,
            drho: d.f64s(n)?,
            vel_half: d.vectors(n)?,
        })
    }
}

/// Reorders a per-particle array so that new index `i` holds old entry `order[i]`.
pub fn reorder<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
    let sorted: Vec<T> = order.iter().map(|&i| v[i as usize]).collect();
    *v = sorted;
}
