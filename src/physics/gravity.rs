//! The body force of the momentum equation (docs/method.md eq. 7): g on
//! every fluid particle. Body particles feel no gravity here (the body's
//! own weight enters its equation of motion, §4); walls feel nothing.

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::dim::Vector;
use crate::lanes::{Path, V4};

/// Gravity, g (m/s^2).
#[derive(Clone, Copy, Debug)]
pub struct Gravity {
    pub g: Vector,
}

impl PairTerm<Vector> for Gravity {
    type Sum = ();
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        if self.g != Vector::zeros() {
            out.push("gravity");
        }
    }
    #[inline(always)]
    fn pair<P: Path>(&self, _f: &Fields, _a: &Own, _p: &Pair<P>, _acc: &mut V4<P>, _s: &mut ()) {}
    #[inline(always)]
    fn mutual<P: Path>(
        &self,
        _f: &Fields,
        _a: &Own,
        _p: &Pair<P>,
        _sh: &mut Shares<P, Vector, ()>,
    ) {
    }
    #[inline(always)]
    fn finish(&self, _f: &Fields, a: &Own, acc: &mut Vector, _s: ()) {
        if a.fluid == 1.0 {
            *acc += self.g;
        }
    }
}
