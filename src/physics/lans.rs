//! The LANS-alpha terms of the seed (docs/method.md §2), with alpha = 0.
//!
//! Filtered velocity (eq. 15), the filter kernel G taken equal to W:
//!   ubar_a = sum_b V_b u_b W_ab,        V_b = m_b / rho_b, b = a included,
//! optionally Shepard-normalised by sum_b V_b W_ab.
//! Extra acceleration (eqs. 17-18), added to eq. 7:
//!   paper form:       sum_b V_b [1/2 |ubar_b|^2 - u_a . ubar_b] grad_a W_ab
//!   difference form:  sum_b V_b ([..]_b - [..]_a) grad_a W_ab,
//!                     [..]_a = 1/2 |ubar_a|^2 - u_a . ubar_a,
//! which is the SPH gradient of 1/2 |ubar|^2 minus u_j grad ubar_j
//! (eq. 13). The difference form is the paper form less [..]_a times
//! sum_b V_b grad_a W_ab, the gradient of one, which vanishes in the
//! interior of a full kernel support but not at a free surface.

use super::{Fields, Own, Pair, PairTerm, Shares};
use crate::dim::Vector;
use crate::lanes::{Path, Scattered, Summed, F4, LANES, V4};
use crate::model::{Advect, Lans, LansForm};

/// The filter summand of eq. 15, for each pair of a group: V_b u_b W_ab,
/// and the Shepard weight V_b W_ab.
#[inline(always)]
pub fn filter<P: Path>(v_b: F4<P>, u_b: &V4<P>, w: F4<P>) -> (V4<P>, F4<P>) {
    let vw = v_b * w;
    (u_b * vw, vw)
}

/// The bracket of eq. 17 for a filtered velocity ubar seen from a particle
/// moving at u_a: 1/2 |ubar|^2 - u_a . ubar, in each lane.
#[inline(always)]
pub fn bracket<P: Path>(u_a: &Vector, ubar: &V4<P>) -> F4<P> {
    0.5 * ubar.norm_squared() - V4::splat(*u_a).dot(ubar)
}

/// The paper-form summand of eq. 17, for each pair of a group, V_b [..]_b grad_a W_ab,
/// and the summand of the gradient of one, V_b grad_a W_ab, that the
/// difference form subtracts (times [..]_a).
#[inline(always)]
pub fn term<P: Path>(v_b: F4<P>, u_a: &Vector, ubar_b: &V4<P>, grad_w: &V4<P>) -> (V4<P>, V4<P>) {
    let vg = grad_w * v_b;
    (vg * bracket(u_a, ubar_b), vg)
}

/// What the filter pass computes for a particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct Filtered {
    /// sum_b V_b u_b W_ab and sum_b V_b W_ab (eq. 15).
    pub sum: Vector,
    pub weight: f64,
    /// ubar_a.
    pub ubar: Vector,
    /// What the particle's drift adds to its velocity (ubar - u when
    /// particles move with ubar; the XSPH correction adds to it).
    pub correction: Vector,
}

/// The sums of eq. 15 in lanes (`Filtered`'s partial sums).
#[derive(Clone, Copy, Debug, Default)]
pub struct FilteredLanes<P: Path> {
    pub sum: V4<P>,
    pub weight: F4<P>,
}

impl Summed for Filtered {
    /// The sums of eq. 15; ubar and the correction are set after the
    /// neighbour sum (`finish`).
    type Lanes<P: Path> = FilteredLanes<P>;
    #[inline(always)]
    fn total<P: Path>(l: &FilteredLanes<P>) -> Filtered {
        Filtered {
            sum: l.sum.total(),
            weight: l.weight.total(),
            ..Filtered::default()
        }
    }
}

impl Scattered for Filtered {
    /// Adds lane j of the sums of eq. 15 (ubar and the correction are
    /// set after the neighbour sum).
    #[inline(always)]
    fn split<P: Path>(l: &FilteredLanes<P>) -> [Filtered; LANES] {
        let (sum, weight) = (Vector::split::<P>(&l.sum), f64::split::<P>(&l.weight));
        std::array::from_fn(|j| Filtered {
            sum: sum[j],
            weight: weight[j],
            ..Filtered::default()
        })
    }
    #[inline(always)]
    fn add(&mut self, o: Filtered) {
        self.sum += o.sum;
        self.weight += o.weight;
    }
}

/// The velocity filter of eq. 15, the first term of the filter pass
/// (which LANS and XSPH both run). The self pair is included (W_aa > 0).
#[derive(Clone, Copy, Debug)]
pub struct Filter {
    /// The LANS options (`None`: the pass runs for XSPH alone).
    pub lans: Option<Lans>,
    /// Divide by the sum of weights.
    pub shepard: bool,
    /// 1 when particles move with ubar, else 0.
    pub advect_ubar: f64,
}

impl Filter {
    pub fn new(lans: Option<Lans>) -> Self {
        Filter {
            lans,
            shepard: lans.is_some_and(|l| l.shepard),
            advect_ubar: (lans.is_some_and(|l| l.advect == Advect::Ubar)) as i32 as f64,
        }
    }
}

impl PairTerm<Filtered> for Filter {
    type Sum = ();
    const READS_VOLUME: bool = true;
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        if self.lans.is_some() {
            out.push("lans_filter");
            if self.shepard {
                out.push("lans_shepard");
            }
        }
    }
    #[inline(always)]
    fn pair<P: Path>(
        &self,
        f: &Fields,
        _a: &Own,
        p: &Pair<P>,
        q: &mut FilteredLanes<P>,
        _s: &mut (),
    ) {
        let (su, sw) = filter(p.b.gather(f.volume), &p.b.gather(f.vel), p.w);
        q.sum += su;
        q.weight += sw;
    }
    /// W_ab = W_ba: a sums V_b u_b W_ab, b sums V_a u_a W_ab. (The self
    /// pair, which a list of each pair once leaves out, the pass adds.)
    #[inline(always)]
    fn mutual<P: Path>(&self, f: &Fields, a: &Own, p: &Pair<P>, sh: &mut Shares<P, Filtered, ()>) {
        let (su, sw) = filter(p.b.gather(f.volume), &p.b.gather(f.vel), p.w);
        sh.q.sum += su;
        sh.q.weight += sw;
        let (su, sw) = filter(F4::splat(f.volume[a.a]), &V4::splat(a.u), p.w);
        sh.qb.sum += su;
        sh.qb.weight += sw;
    }
    #[inline(always)]
    fn finish(&self, _f: &Fields, a: &Own, q: &mut Filtered, _s: ()) {
        // The self pair makes weight > 0.
        q.ubar = if self.shepard {
            q.sum / q.weight
        } else {
            q.sum
        };
        q.correction = (q.ubar - a.u) * self.advect_ubar;
    }
}

/// The LANS extra acceleration of eq. 17, in the paper or the difference
/// form; reads the filter pass's ubar.
#[derive(Clone, Copy, Debug)]
pub struct LansTerm {
    pub lans: Lans,
    /// 1 for the difference form, 0 for the paper form.
    pub difference: f64,
}

impl LansTerm {
    pub fn new(lans: Lans) -> Self {
        LansTerm {
            lans,
            difference: (lans.form == LansForm::Difference) as i32 as f64,
        }
    }
}

impl PairTerm<Vector> for LansTerm {
    /// sum_b V_b [..]_b grad_a W_ab and sum_b V_b grad_a W_ab.
    type Sum = (Vector, Vector);
    const READS_VOLUME: bool = true;
    const MUTUAL: bool = true;
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("lans_term");
        out.push(match self.lans.form {
            LansForm::Paper => "lans_paper_form",
            LansForm::Difference => "lans_difference_form",
        });
        if self.lans.advect == Advect::Ubar {
            out.push("advect_ubar");
        }
    }
    #[inline(always)]
    fn pair<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        _acc: &mut V4<P>,
        s: &mut (V4<P>, V4<P>),
    ) {
        let b = p.b;
        let (t, one) = term(b.gather(f.volume), &a.u, &b.gather(f.ubar), &p.grad);
        s.0 += t;
        s.1 += one;
    }
    /// b's sums: V_a [1/2 |ubar_a|^2 - u_b . ubar_a] grad_b W_ba and
    /// V_a grad_b W_ba, with grad_b W_ba = -grad_a W_ab (docs/method.md
    /// eq. 1.6); b's own bracket is taken in its `finish`.
    #[inline(always)]
    fn mutual<P: Path>(
        &self,
        f: &Fields,
        a: &Own,
        p: &Pair<P>,
        sh: &mut Shares<P, Vector, (Vector, Vector)>,
    ) {
        self.pair(f, a, p, sh.q, sh.s);
        let ubar_a = V4::splat(f.ubar[a.a]);
        let vg = p.grad * -F4::splat(f.volume[a.a]);
        let bracket_ba = 0.5 * ubar_a.norm_squared() - p.b.gather(f.vel).dot(&ubar_a);
        sh.sb.0 += vg * bracket_ba;
        sh.sb.1 += vg;
    }
    #[inline(always)]
    fn finish(&self, f: &Fields, a: &Own, acc: &mut Vector, s: (Vector, Vector)) {
        let (lans_sum, grad_one) = s;
        // [..]_a: the bracket's lanes all hold particle a's.
        let bracket_a = bracket(&a.u, &V4::<crate::lanes::Portable>::splat(f.ubar[a.a])).0[0];
        *acc += lans_sum - grad_one * (self.difference * bracket_a);
    }
}
