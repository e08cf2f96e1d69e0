//! The terms of the governing equations, one file per term.
//!
//! Each pair term is a small function of one particle pair (a, b), written
//! as the summand of its equation in `method.md`; the passes in
//! `crate::pipeline` sum them over neighbours.

pub mod continuity;
pub mod diffusion;
pub mod eos;
pub mod lans;
pub mod momentum;
