//! The terms of the governing equations, one file per term.
//!
//! A term is a type holding its constants, with a pair function written as
//! the summand of its equation in `docs/method.md` and the names it reports
//! in `summary.json` `terms`. A pass of `crate::pipeline` sums the terms the
//! scene switched on over every particle's neighbours; which terms those
//! are is decided once, in [`scheme`], and each pass is compiled for the
//! very set of terms it runs ([`with_terms!`]): no test per pair for an
//! absent term, no dynamic dispatch.
//!
//! A pair function reads particle a's values from [`Own`] (gathered once
//! per particle), the geometry and kernel of a group of `LANES` pairs from
//! [`Pair`], and b's values from [`Fields`] at the indices `p.b`, gathered
//! into lanes (`Indices::gather`); it is branch-free arithmetic
//! on those values, lane by lane, so the four neighbours are evaluated at
//! once in vector registers, each lane with the bits of the scalar
//! arithmetic.
//!
//! A term may also give the summand of the pair (b, a) with that of (a, b)
//! (`PairTerm::mutual`, docs/method.md eq. 1.6): a pass whose terms all do
//! takes each pair of the list once, for both particles.
//!
//! Adding a term: one new file here with its type and `PairTerm` impl, and
//! one line in `scheme.rs` where the scheme is assembled.

use crate::dim::Vector;
use crate::lanes::{Path, Summed, F4, V4};
use crate::neighbours::{Group, Indices};
use crate::particles::Kind;

pub mod artificial_viscosity;
pub mod continuity;
pub mod diffusion;
pub mod eos;
pub mod gravity;
pub mod joint;
pub mod lans;
pub mod pressure;
pub mod scheme;
pub mod shifting;
pub mod viscosity;
pub mod xsph;

/// The arrays a pair function may read for a neighbour b.
#[derive(Clone, Copy)]
pub struct Fields<'a> {
    pub pos: &'a [Vector],
    /// The velocities the passes see (the leapfrog's half-step velocity).
    pub vel: &'a [Vector],
    /// The velocities the viscous terms see: `vel`, but for the wall and
    /// body particles of a boundary model that gives them another
    /// (Adami's no-slip and free-slip velocities, docs/method.md eq. 8.3).
    pub vel_seen: &'a [Vector],
    pub rho: &'a [f64],
    pub mass: &'a [f64],
    pub kind: &'a [Kind],
    /// P / rho^2, written by the equation-of-state pass.
    pub p_rho2: &'a [f64],
    /// V = m / rho, refreshed before a pass whose terms read it.
    pub volume: &'a [f64],
    /// The filtered velocity ubar (eq. 15), written by the filter pass.
    pub ubar: &'a [Vector],
}

/// Particle a's values, read once per particle.
#[derive(Clone, Copy, Debug)]
pub struct Own {
    pub a: usize,
    pub u: Vector,
    pub rho: f64,
    /// 1 / rho_a.
    pub inv_rho: f64,
    pub p_rho2: f64,
    /// 1 for a fluid particle, 0 otherwise (a multiplier, not a branch).
    pub fluid: f64,
}

/// eta^2 = 0.01 h^2: what keeps the 1 / r_ab^2 of the viscous and
/// diffusive terms finite as r_ab -> 0 (docs/method.md eq. 7).
#[inline(always)]
pub fn eta2(h: f64) -> f64 {
    0.01 * h * h
}

/// `LANES` neighbour pairs (a, b_0), ..., (a, b_3) as a pass sees them,
/// one per lane (`crate::lanes`): a pair function computes its summand
/// for the four at once, lane by lane.
#[derive(Clone, Copy, Debug)]
pub struct Pair<P: Path> {
    /// The neighbour b of each lane.
    pub b: Indices<P>,
    /// r_ab = r_a - r_b and its square.
    pub r_ab: V4<P>,
    pub r2: F4<P>,
    /// u_ab = u_a - u_b (in the momentum pass, with the velocities the
    /// viscous terms see, `Fields::vel_seen`).
    pub u_ab: V4<P>,
    /// grad_a W_ab (the momentum pass zeroes it for a body-body pair).
    pub grad: V4<P>,
    /// The kernel's gradient factor (grad_a W_ab = r_ab g before the
    /// momentum pass's mask; in the filter pass only where a term reads
    /// the gradient, `PairTerm::READS_GRADIENT`, zero otherwise).
    pub g: F4<P>,
    /// W_ab (the filter pass; zero in the others).
    pub w: F4<P>,
    /// 1 / (r_ab^2 + eta^2), eta^2 = 0.01 h^2 (`eta2`), where one of the
    /// pass's terms reads it (`PairTerm::READS_INV_R2`; zero otherwise):
    /// computed for a group of neighbours at once, so that no term
    /// divides per pair.
    pub inv_r2_eta2: F4<P>,
}

impl<P: Path> Pair<P> {
    /// The pairs of a neighbour group (its geometry and kernel factors)
    /// with the pass's u_ab and grad_a W_ab.
    #[inline(always)]
    pub fn of(g: &Group<P>, u_ab: V4<P>, grad: V4<P>) -> Self {
        Pair {
            b: g.b,
            r_ab: g.r_ab,
            r2: g.r2,
            u_ab,
            grad,
            g: g.g,
            w: g.w,
            inv_r2_eta2: g.inv_r2_eta2,
        }
    }
}

/// The partial sums of a pass that takes each pair once, for a group of
/// pairs (a, b_j): a's (`q`, and `s` for the term's own sum, as `pair`
/// adds to them) and the b's (`qb`, `sb`: lane j holds b_j's share), for
/// `PairTerm::mutual` to add to.
pub struct Shares<'s, P: Path, Q: Summed, S: Summed> {
    pub q: &'s mut Q::Lanes<P>,
    pub s: &'s mut S::Lanes<P>,
    pub qb: &'s mut Q::Lanes<P>,
    pub sb: &'s mut S::Lanes<P>,
}

impl<P: Path, QA: Summed, QB: Summed, SA: Summed, SB: Summed> Shares<'_, P, (QA, QB), (SA, SB)> {
    /// The shares of the two sums of a pair of terms that keep their sums
    /// apart (`joint::Beside`): each term's own halves.
    #[inline(always)]
    pub fn halves(&mut self) -> (Shares<'_, P, QA, SA>, Shares<'_, P, QB, SB>) {
        let (q, qb, s, sb) = (&mut *self.q, &mut *self.qb, &mut *self.s, &mut *self.sb);
        (
            Shares {
                q: &mut q.0,
                s: &mut s.0,
                qb: &mut qb.0,
                sb: &mut sb.0,
            },
            Shares {
                q: &mut q.1,
                s: &mut s.1,
                qb: &mut qb.1,
                sb: &mut sb.1,
            },
        )
    }
}

/// A term of a pass that accumulates a `Q` per particle (the density rate
/// f64, the acceleration `Vector`, the filter's output).
pub trait PairTerm<Q: Summed>: Copy + Send + Sync {
    /// What the term sums apart from Q over the neighbours (`()` if it adds
    /// straight into Q), for `finish` to combine.
    type Sum: Summed;
    /// Whether the term reads V_b = m_b / rho_b (the pass refreshes it).
    const READS_VOLUME: bool = false;
    /// Whether the term reads `Pair::inv_r2_eta2` (the pass computes it).
    const READS_INV_R2: bool = false;
    /// Whether a filter-pass term reads `Pair::grad` as well as `Pair::w`
    /// (the pass then evaluates the kernel's gradient too).
    const READS_GRADIENT: bool = false;
    /// Whether the term gives, with the summands of the pairs (a, b), those
    /// of the pairs (b, a) (`mutual`): a pass whose terms all do takes each
    /// pair of the list once (`crate::pipeline`).
    const MUTUAL: bool = false;
    /// The names the term reports in `summary.json` `terms`.
    fn names(&self, out: &mut Vec<&'static str>);
    /// The summands of a group of pairs, each added to its lane of the
    /// partial sums.
    fn pair<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        q: &mut Q::Lanes<P>,
        s: &mut <Self::Sum as Summed>::Lanes<P>,
    );
    /// The summands of a group of pairs for both of their particles: a's,
    /// added to `sh.q` and `sh.s` as `pair` adds them, and each b's (the
    /// summand of the pair (b, a), with b's own values gathered from `f`
    /// and a's read at `a.a`), added to its lane of `sh.qb` and `sh.sb`. A
    /// pass calls it only where `MUTUAL` holds.
    #[inline(always)]
    fn mutual<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, sh: &mut Shares<P, Q, Self::Sum>) {
        let _ = (f, a, p, sh);
        unreachable!("a term without MUTUAL in a pass that takes each pair once")
    }
    /// After the neighbour sum: what the term adds to Q from its own sum.
    #[inline(always)]
    fn finish(&self, _f: &Fields, _a: &Own, _q: &mut Q, _s: Self::Sum) {}
}

/// No term.
impl<Q: Summed> PairTerm<Q> for () {
    type Sum = ();
    const MUTUAL: bool = true;
    fn names(&self, _out: &mut Vec<&'static str>) {}
    #[inline(always)]
    fn pair<P: Path>(
        &self,
        _f: &Fields,
        _a: &Own,
        _p: &Pair<P>,
        _q: &mut Q::Lanes<P>,
        _s: &mut (),
    ) {
    }
    #[inline(always)]
    fn mutual<P: Path>(&self, _f: &Fields, _a: &Own, _p: &Pair<P>, _sh: &mut Shares<P, Q, ()>) {}
}

/// Two terms, in order: A's summand is added before B's, A finishes first.
impl<Q: Summed, A: PairTerm<Q>, B: PairTerm<Q>> PairTerm<Q> for (A, B) {
    type Sum = (A::Sum, B::Sum);
    const READS_VOLUME: bool = A::READS_VOLUME || B::READS_VOLUME;
    const READS_INV_R2: bool = A::READS_INV_R2 || B::READS_INV_R2;
    const READS_GRADIENT: bool = A::READS_GRADIENT || B::READS_GRADIENT;
    const MUTUAL: bool = A::MUTUAL && B::MUTUAL;
    fn names(&self, out: &mut Vec<&'static str>) {
        self.0.names(out);
        self.1.names(out);
    }
    #[inline(always)]
    fn pair<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        q: &mut Q::Lanes<P>,
        s: &mut <Self::Sum as Summed>::Lanes<P>,
    ) {
        self.0.pair(f, a, p, q, &mut s.0);
        self.1.pair(f, a, p, q, &mut s.1);
    }
    #[inline(always)]
    fn mutual<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, sh: &mut Shares<P, Q, Self::Sum>) {
        let (s, sb) = (&mut *sh.s, &mut *sh.sb);
        let (q, qb) = (&mut *sh.q, &mut *sh.qb);
        self.0.mutual(
            f,
            a,
            p,
            &mut Shares {
                q: &mut *q,
                s: &mut s.0,
                qb: &mut *qb,
                sb: &mut sb.0,
            },
        );
        self.1.mutual(
            f,
            a,
            p,
            &mut Shares {
                q,
                s: &mut s.1,
                qb,
                sb: &mut sb.1,
            },
        );
    }
    #[inline(always)]
    fn finish(&self, f: &Fields, a: &Own, q: &mut Q, s: Self::Sum) {
        self.0.finish(f, a, q, s.0);
        self.1.finish(f, a, q, s.1);
    }
}

/// Runs `$body` with `$t` bound to the terms a pass runs: `$first`, then
/// each `Option<term>` of the list that is `Some`, in order, as one value
/// of a concrete type (nested pairs). The choice is made once per pass
/// call; `$body` is compiled for each combination, so its loops hold only
/// the terms present.
#[macro_export]
macro_rules! with_terms {
    ($first:expr, [$($opt:expr),* $(,)?], |$t:ident| $body:expr) => {
        $crate::with_terms!(@ $first; [$($opt),*]; $t; $body)
    };
    (@ $acc:expr; []; $t:ident; $body:expr) => {{
        let $t = $acc;
        $body
    }};
    (@ $acc:expr; [$opt:expr $(, $rest:expr)*]; $t:ident; $body:expr) => {
        match $opt {
            Some(term) => $crate::with_terms!(@ ($acc, term); [$($rest),*]; $t; $body),
            None => $crate::with_terms!(@ $acc; [$($rest),*]; $t; $body),
        }
    };
}
