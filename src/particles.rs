//! Particle storage: structure of arrays, one `Vec` per field.
//!
//! Every field of particle `i` lives at index `i` of each array. The arrays
//! are reordered by grid cell at every neighbour list rebuild (see
//! `neighbours`), so `id` keeps each particle's identity across reorders.

use crate::dim::Vector;

/// What a particle is (docs/method.md §3).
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

/// Declares a structure of per-particle arrays, one `Vec` per field, and
/// derives from that one declaration everything that must visit every
/// array: appending one entry (`push` takes a record of every field, so
/// a field left out is a compile error), the reorder after a neighbour
/// rebuild (`permute`) and the checkpoint (`save`, `restore`). A new array
/// is one line in the declaration and cannot be forgotten in a restart.
///
/// Used for the particles and for the per-particle state the terms of
/// `crate::physics` carry from one step to the next.
#[macro_export]
macro_rules! per_particle {
    (
        $(#[$smeta:meta])*
        pub struct $name:ident, one $record:ident {
            $( $(#[$fmeta:meta])* pub $field:ident : $ty:ty ),* $(,)?
        }
        $( beside {
            $( $(#[$bmeta:meta])* pub $bfield:ident : $bty:ty ),* $(,)?
        } )?
    ) => {
        $(#[$smeta])*
        #[derive(Clone, Debug, Default)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: Vec<$ty>, )*
            $($( $(#[$bmeta])* pub $bfield: $bty, )*)?
        }

        /// The values of one entry of every array.
        #[derive(Clone, Copy, Debug)]
        pub struct $record {
            $( pub $field: $ty, )*
        }

        impl $name {
            /// Appends one entry to every array.
            pub fn push_record(&mut self, r: $record) {
                $( self.$field.push(r.$field); )*
            }

            /// Gives back the room the arrays' growth left beyond their
            /// entries (theirs and what is kept beside them).
            pub fn shrink_to_fit(&mut self) {
                $( self.$field.shrink_to_fit(); )*
                $($( self.$bfield.shrink_to_fit(); )*)?
            }

            /// Reorders every array so that new index `i` holds old entry
            /// `order[i]`; an array still empty (not computed yet) stays empty.
            /// The arrays are reordered side by side, one task each.
            pub fn permute(&mut self, order: &[u32]) {
                rayon::scope(|tasks| {
                    $( if !self.$field.is_empty() {
                        let v = &mut self.$field;
                        tasks.spawn(move |_| $crate::particles::reorder(v, order));
                    } )*
                });
            }

            /// Writes every array, in storage order, into a checkpoint
            /// (and what is kept beside the arrays).
            pub fn save(&self, e: &mut $crate::checkpoint::Encoder) {
                $( <$ty as $crate::checkpoint::Column>::save(&self.$field, e); )*
                $($( $crate::particles::Beside::save(&self.$bfield, e); )*)?
            }

            /// Reads the arrays `save` wrote: each of `n` entries, or empty
            /// where `empty_ok` (state not computed yet).
            pub fn restore(
                d: &mut $crate::checkpoint::Decoder,
                n: usize,
                empty_ok: bool,
            ) -> Result<Self, String> {
                Ok($name {
                    $( $field: {
                        let v = <$ty as $crate::checkpoint::Column>::restore(
                            d,
                            (!empty_ok).then_some(n),
                        )?;
                        if !v.is_empty() && v.len() != n {
                            return Err(format!(
                                "the array {} has {} entries, {n} were expected",
                                stringify!($field),
                                v.len()
                            ));
                        }
                        v
                    }, )*
                    $($( $bfield: <$bty as $crate::particles::Beside>::restore(d)?, )*)?
                })
            }
        }
    };
}

/// What a structure of per-particle arrays keeps beside them (the
/// `beside` block of `per_particle!`): not reordered with the particles,
/// saved in checkpoints after the arrays.
pub trait Beside: Sized {
    fn save(&self, e: &mut crate::checkpoint::Encoder);
    fn restore(d: &mut crate::checkpoint::Decoder) -> Result<Self, String>;
}

/// `Particles::solid` of a fluid particle: it has no entry in `solids`.
pub const NO_SOLID: u32 = u32::MAX;

per_particle! {
    /// The frames of the wall and body particles: one entry per such
    /// particle, in the order of their creation (`Particles::solid` is a
    /// particle's entry). Fluid particles, nearly all of a run, have none,
    /// so a run holds these 32 bytes for the few particles that use them.
    pub struct Solids, one Solid {
        /// A body particle's offset from its body's centre, in the body
        /// frame (zero for a wall particle).
        pub local: Vector,
        /// The particle's ghost node, its mirror across the boundary
        /// interface (`boundary::layout`): in world coordinates for a
        /// wall, in the body frame for a body particle.
        pub ghost: Vector,
    }
}

impl Beside for Solids {
    fn save(&self, e: &mut crate::checkpoint::Encoder) {
        e.u64(self.local.len() as u64);
        Solids::save(self, e);
    }
    fn restore(d: &mut crate::checkpoint::Decoder) -> Result<Self, String> {
        let n = d.u64()? as usize;
        Solids::restore(d, n, false)
    }
}

per_particle! {
    /// All particles of a run.
    pub struct Particles, one Particle {
        /// Position (m).
        pub pos: Vector,
        /// Velocity (m/s) at the end of the last step.
        pub vel: Vector,
        /// Density (kg/m^3).
        pub rho: f64,
        /// Pressure (Pa), from the equation of state at the current density
        /// (written by the pipeline's eos pass, after the density update).
        pub p: f64,
        /// Mass per unit span (kg/m).
        pub mass: f64,
        pub kind: Kind,
        /// Stable identity (the index at creation).
        pub id: u32,
        /// The body a body particle belongs to (`body::NO_BODY` for others).
        pub body: u32,
        /// A wall or body particle's entry in `solids` (`NO_SOLID` for fluid).
        pub solid: u32,
        /// Acceleration du/dt (m/s^2), the momentum equation's result.
        pub acc: Vector,
        /// Density rate d rho/dt (kg/m^3/s), the continuity equation's result.
        pub drho: f64,
        /// Half-step velocity of the leapfrog (m/s).
        pub vel_half: Vector,
    }
    beside {
        /// The wall and body particles' offsets and ghost nodes.
        pub solids: Solids,
    }
}

impl crate::checkpoint::Column for Kind {
    fn save(v: &[Self], e: &mut crate::checkpoint::Encoder) {
        e.u8s(&v.iter().map(|k| *k as u8).collect::<Vec<u8>>());
    }
    fn restore(
        d: &mut crate::checkpoint::Decoder,
        expected: Option<usize>,
    ) -> Result<Vec<Self>, String> {
        d.u8s(expected)?
            .into_iter()
            .map(|k| match k {
                0 => Ok(Kind::Fluid),
                1 => Ok(Kind::Wall),
                2 => Ok(Kind::Body),
                _ => Err(format!("unknown particle kind {k}")),
            })
            .collect()
    }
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
        self.push_record(Particle {
            pos,
            vel: Vector::zeros(),
            rho,
            p: 0.0,
            mass,
            kind,
            id,
            body: crate::body::NO_BODY,
            solid: NO_SOLID,
            acc: Vector::zeros(),
            drho: 0.0,
            vel_half: Vector::zeros(),
        });
    }

    /// Appends a wall particle with its ghost node.
    pub fn push_wall(&mut self, pos: Vector, ghost: Vector, rho: f64, mass: f64) {
        self.push(Kind::Wall, pos, rho, mass);
        self.push_solid(Vector::zeros(), ghost);
    }

    /// Gives the last particle an entry in `solids`.
    fn push_solid(&mut self, local: Vector, ghost: Vector) {
        let last = self.len() - 1;
        self.solid[last] = self.solids.local.len() as u32;
        self.solids.push_record(Solid { local, ghost });
    }

    /// A body particle's offset from its body's centre, in the body frame.
    /// Panics for a fluid particle (which has none).
    pub fn local(&self, i: usize) -> Vector {
        self.solids.local[self.solid[i] as usize]
    }

    /// A wall or body particle's ghost node (`Solids::ghost`). Panics for
    /// a fluid particle (which has none).
    pub fn ghost(&self, i: usize) -> Vector {
        self.solids.ghost[self.solid[i] as usize]
    }

    /// Appends a particle of body `body` at body-frame offset `local`, with
    /// its body-frame ghost node.
    #[allow(clippy::too_many_arguments)]
    pub fn push_body(
        &mut self,
        body: u32,
        local: Vector,
        ghost: Vector,
        pos: Vector,
        rho: f64,
        mass: f64,
    ) {
        self.push(Kind::Body, pos, rho, mass);
        let last = self.len() - 1;
        self.body[last] = body;
        self.push_solid(local, ghost);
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
}

/// Reorders a per-particle array so that new index `i` holds old entry
/// `order[i]` (a permutation of the indices). In place, one cycle of the
/// permutation at a time, so a rebuild needs no second copy of the array
/// (one bit per particle marks the entries already placed).
pub fn reorder<T: Copy>(v: &mut [T], order: &[u32]) {
    assert_eq!(v.len(), order.len(), "a reorder of another length");
    let mut placed = vec![0u64; v.len().div_ceil(64)];
    for start in 0..v.len() {
        if placed[start / 64] >> (start % 64) & 1 == 1 {
            continue;
        }
        // Walk the cycle through `start`: each slot takes the entry its
        // order names, the last the first's, saved before it was overwritten.
        let first = v[start];
        let mut i = start;
        loop {
            placed[i / 64] |= 1 << (i % 64);
            let from = order[i] as usize;
            assert!(
                from == start || placed[from / 64] >> (from % 64) & 1 == 0,
                "a reorder by an order that is not a permutation"
            );
            if from == start {
                v[i] = first;
                break;
            }
            v[i] = v[from];
            i = from;
        }
    }
}

#[cfg(test)]
mod tests {
    /// The reorder in place gives what a copy in the new order gives, on
    /// permutations with fixed points, long cycles and short ones.
    #[test]
    fn reorder_in_place_matches_a_copy() {
        let mut seed = 7u64;
        let mut next = |n: usize| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) as usize % n
        };
        for n in [0, 1, 2, 63, 64, 65, 1000] {
            let mut order: Vec<u32> = (0..n as u32).collect();
            // A shuffle that leaves some entries in place.
            for i in (1..n).rev() {
                if next(4) > 0 {
                    order.swap(i, next(i + 1));
                }
            }
            let old: Vec<f64> = (0..n).map(|i| i as f64 * 1.5 - 7.0).collect();
            let copy: Vec<f64> = order.iter().map(|&i| old[i as usize]).collect();
            let mut v = old.clone();
            super::reorder(&mut v, &order);
            assert_eq!(v, copy, "n = {n}");
        }
        let not_a_permutation = std::panic::catch_unwind(|| {
            super::reorder(&mut [1.0, 2.0], &[1, 1]);
        });
        assert!(not_a_permutation.is_err());
    }
}
