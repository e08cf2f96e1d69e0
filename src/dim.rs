//! The spatial dimension, in one place.
//!
//! Everything that depends on the dimension goes through these names, so a
//! 3D build is a change of this file plus the kernels' normalisation
//! constants (which take `DIM` into account).

/// Number of space dimensions (the seed paper is 2D).
pub const DIM: usize = 2;

/// A position, velocity or acceleration.
pub type Vector = nalgebra::Vector2<f64>;

/// The z component of the 2D cross product a x b (a torque about z).
#[inline(always)]
pub fn cross(a: &Vector, b: &Vector) -> f64 {
    a.x * b.y - a.y * b.x
}
