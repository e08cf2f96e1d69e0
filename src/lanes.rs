//! Which instructions the passes run on, and the lane types they compute
//! with.
//!
//! The passes are written once (`crate::pipeline`). A pass evaluates a
//! particle's neighbours `LANES` at a time: the pair terms compute on
//! [`F4`] and [`V4`], four numbers or vectors, one per neighbour, with
//! each lane summing its own share of the neighbours ([`Summed`]); the
//! lanes are added in a fixed order at the end. The lane types do, lane
//! by lane, the very operations of the scalar code, so each lane keeps
//! the bits of scalar arithmetic. (Written as scalar pair functions called
//! once per lane, the same passes were not vectorised by the compiler: the
//! continuity and momentum passes took 1.4 and 1.6 times as long at 40k
//! particles, `benches/passes.rs`, most of the difference in bounds tests
//! of the gathers, which `neighbours::Indices` now does once per array.)
//!
//! The lane types carry the path `P` they compute on ([`Path`]): its
//! functions do their arithmetic, their comparisons and the transposes
//! between four (x, y) vectors and lanes of x and of y. The portable path
//! writes them lane by lane; the AVX2 path as one AVX2 instruction each,
//! so that a pass's arithmetic stays in whole registers. (With the lane
//! by lane code on both paths the compiler kept most of the momentum
//! pass in pairs of lanes and single numbers: about 260 instructions per
//! group of four pairs now against 330 then, and the pass 1.3-1.8 times
//! as fast, `benches/passes.rs`; the same bits.)
//!
//! `Path::run` compiles the same per-particle code a second time with
//! AVX2 enabled and calls that copy on a CPU that has it; without it, or
//! with `--isa portable`, the baseline x86-64 (or other target's) copy
//! runs. The Gaussian's exponential, the largest arithmetic cost of a
//! pair, is written for AVX2 registers with the very operations of the
//! scalar `kernel::exp`, in the same order and without fused
//! multiply-adds: the two paths give the same bits (`tests/lanes.rs`), so
//! a result does not depend on the machine it ran on. (Fusing them was
//! measured at most 8 % faster on the continuity pass, within noise on
//! momentum, and moved the seed case's penetration depth by 1.1e-6 m at
//! dx = 10 mm.) The exponential is taken one group of `LANES` at a time
//! (two groups interleaved, which paid with scalar pair terms, measured
//! 3-4 % slower once the terms were vectorised: their constants no longer
//! fit in the registers), in a loop of its own ahead of the pair terms
//! (`Neighbours::for_each_lanes`), where the CPU overlaps one group's
//! chain of dependent operations with the next's. Results do not depend
//! on the thread count on either path.

use crate::dim::Vector;
use std::sync::atomic::{AtomicU8, Ordering};

/// Neighbours per group: four f64 fill one AVX2 register.
pub const LANES: usize = 4;

/// An instruction-set path of the passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Isa {
    /// x86-64 with AVX2 (found at run time).
    Avx2,
    /// The target's baseline instructions (SSE2 on x86-64).
    Portable,
}

/// The path `Isa::chosen` returns: 0 = not set (detect), 1 = AVX2,
/// 2 = portable.
static CHOSEN: AtomicU8 = AtomicU8::new(0);

impl Isa {
    pub const NAMES: [&'static str; 3] = ["auto", "avx2", "portable"];

    pub fn name(&self) -> &'static str {
        match self {
            Isa::Avx2 => "avx2",
            Isa::Portable => "portable",
        }
    }

    /// The best path this CPU runs.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        Isa::Portable
    }

    /// The path new pipelines take: `choose`'s, else the detected one.
    pub fn chosen() -> Isa {
        match CHOSEN.load(Ordering::Relaxed) {
            1 => Isa::Avx2,
            2 => Isa::Portable,
            _ => Isa::detect(),
        }
    }

    /// Sets the path for the rest of the process (the command line's
    /// `--isa`): "auto" (detect), "avx2" or "portable". "avx2" on a CPU
    /// without AVX2 is refused.
    pub fn choose(name: &str) -> Result<Isa, String> {
        let isa = match name {
            "auto" => Isa::detect(),
            "portable" => Isa::Portable,
            "avx2" if Isa::detect() == Isa::Avx2 => Isa::Avx2,
            "avx2" => return Err("this CPU has no AVX2: use --isa portable".into()),
            other => {
                return Err(format!(
                    "unknown instruction set {other:?}: use one of {}",
                    Isa::NAMES.join(", ")
                ))
            }
        };
        let code = match isa {
            Isa::Avx2 => 1,
            Isa::Portable => 2,
        };
        CHOSEN.store(code, Ordering::Relaxed);
        Ok(isa)
    }
}

/// Runs `$body` with `$p` bound to the type of the path `$isa` names
/// (`Portable` or `Avx2`): the choice is made once per pass, and the
/// pass is compiled for each path.
#[macro_export]
macro_rules! with_path {
    ($isa:expr, $p:ident => $body:expr) => {
        match $isa {
            #[cfg(target_arch = "x86_64")]
            $crate::lanes::Isa::Avx2 => {
                type $p = $crate::lanes::Avx2;
                $body
            }
            _ => {
                type $p = $crate::lanes::Portable;
                $body
            }
        }
    };
}

/// What differs between the paths: how a per-particle computation is
/// compiled, and the lane-wise exponential (the same bits on both).
pub trait Path: Copy + Send + Sync + Default + PartialEq + std::fmt::Debug + 'static {
    const ISA: Isa;
    /// The lane-by-lane arithmetic of [`F4`] on this path: in each lane
    /// the very IEEE operation the scalar code does on one f64. (Written
    /// lane by lane for both paths, the compiler kept the momentum pass's
    /// pair arithmetic in pairs of lanes and single numbers rather than
    /// whole registers: 1.5 times as long at 40k particles,
    /// `benches/passes.rs`.)
    fn add(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES];
    fn sub(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES];
    fn mul(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES];
    fn div(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES];
    /// 1 in the lanes of `a` below `bound`, 0 in the others (and where a
    /// lane is NaN), as `(a < bound) as i32 as f64` lane by lane.
    fn below(a: [f64; LANES], bound: f64) -> [f64; LANES];
    /// Four vectors as lanes: their x components and their y components.
    fn to_lanes(v: [Vector; LANES]) -> ([f64; LANES], [f64; LANES]);
    /// The four vectors whose components are the lanes `x` and `y`.
    fn from_lanes(x: [f64; LANES], y: [f64; LANES]) -> [Vector; LANES];
    /// Runs `f` compiled for this path. `f` should be a closure marked
    /// `#[inline(always)]` around `#[inline(always)]` code: it is then
    /// inlined into the path's copy and compiled with its instructions.
    fn run<R>(f: impl FnOnce() -> R) -> R;
    /// e^x of `N` values (`kernel::exp`'s arithmetic), `N` a multiple
    /// of `LANES` up to `4 * LANES`.
    fn exp<const N: usize>(x: [f64; N]) -> [f64; N];
}

/// The target's baseline instructions.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Portable;

// The four operations, lane by lane.
macro_rules! lane_by_lane {
    ($($name:ident $op:tt),*) => {$(
        #[inline(always)]
        fn $name(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES] {
            std::array::from_fn(|j| a[j] $op b[j])
        }
    )*};
}

impl Path for Portable {
    const ISA: Isa = Isa::Portable;
    lane_by_lane!(add +, sub -, mul *, div /);
    #[inline(always)]
    fn below(a: [f64; LANES], bound: f64) -> [f64; LANES] {
        a.map(|a| (a < bound) as i32 as f64)
    }
    #[inline(always)]
    fn to_lanes(v: [Vector; LANES]) -> ([f64; LANES], [f64; LANES]) {
        (v.map(|v| v.x), v.map(|v| v.y))
    }
    #[inline(always)]
    fn from_lanes(x: [f64; LANES], y: [f64; LANES]) -> [Vector; LANES] {
        std::array::from_fn(|j| Vector::new(x[j], y[j]))
    }
    #[inline(always)]
    fn run<R>(f: impl FnOnce() -> R) -> R {
        f()
    }
    #[inline(always)]
    fn exp<const N: usize>(x: [f64; N]) -> [f64; N] {
        let mut e = [0.0; N];
        for j in 0..N {
            e[j] = crate::kernel::exp(x[j]);
        }
        e
    }
}

/// AVX2: four f64 per register.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Avx2;

// Each lane function as a call of `avx2_op`'s, one AVX2 instruction
// or a few.
#[cfg(target_arch = "x86_64")]
macro_rules! avx2_calls {
    ($(fn $name:ident($($arg:ident: $ty:ty),*) -> $out:ty;)*) => {$(
        #[inline(always)]
        fn $name($($arg: $ty),*) -> $out {
            // SAFETY: as in `run`: this path runs only where AVX2 is.
            unsafe { avx2_op::$name($($arg),*) }
        }
    )*};
}

#[cfg(target_arch = "x86_64")]
impl Path for Avx2 {
    const ISA: Isa = Isa::Avx2;
    avx2_calls! {
        fn add(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES];
        fn sub(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES];
        fn mul(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES];
        fn div(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES];
        fn below(a: [f64; LANES], bound: f64) -> [f64; LANES];
        fn to_lanes(v: [Vector; LANES]) -> ([f64; LANES], [f64; LANES]);
        fn from_lanes(x: [f64; LANES], y: [f64; LANES]) -> [Vector; LANES];
    }
    #[inline(always)]
    fn run<R>(f: impl FnOnce() -> R) -> R {
        // SAFETY: `Isa::Avx2` is only chosen on a CPU found to have AVX2
        // (`Isa::detect`, `Isa::choose`), and `with_path!` takes this
        // path only then.
        unsafe { avx2(f) }
    }
    #[inline(always)]
    fn exp<const N: usize>(x: [f64; N]) -> [f64; N] {
        // SAFETY: as in `run`: this path runs only where AVX2 is.
        unsafe { exp_avx2(x) }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// The operations of [`F4`] on the AVX2 path, one instruction each.
#[cfg(target_arch = "x86_64")]
mod avx2_op {
    use super::LANES;
    use crate::dim::Vector;
    use std::arch::x86_64::*;
    macro_rules! op {
        ($name:ident, $intrinsic:ident) => {
            #[target_feature(enable = "avx2")]
            #[inline]
            pub fn $name(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES] {
                let mut out = [0.0; LANES];
                // SAFETY: each array holds the four f64 read or written
                // (unaligned loads and store; the compiler keeps the
                // lanes in registers between operations).
                unsafe {
                    let (a, b) = (_mm256_loadu_pd(a.as_ptr()), _mm256_loadu_pd(b.as_ptr()));
                    _mm256_storeu_pd(out.as_mut_ptr(), $intrinsic(a, b));
                }
                out
            }
        };
    }
    op!(add, _mm256_add_pd);
    op!(sub, _mm256_sub_pd);
    op!(mul, _mm256_mul_pd);
    op!(div, _mm256_div_pd);

    /// 1.0 where a < bound (an ordered comparison: false for NaN), else 0.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub fn below(a: [f64; LANES], bound: f64) -> [f64; LANES] {
        let mut out = [0.0; LANES];
        // SAFETY: `a` and `out` hold four f64 each.
        unsafe {
            let lt =
                _mm256_cmp_pd::<_CMP_LT_OQ>(_mm256_loadu_pd(a.as_ptr()), _mm256_set1_pd(bound));
            _mm256_storeu_pd(out.as_mut_ptr(), _mm256_and_pd(lt, _mm256_set1_pd(1.0)));
        }
        out
    }

    /// Four (x, y) pairs to the lanes x0 x1 x2 x3 and y0 y1 y2 y3: two
    /// registers of two pairs each, interleaved (no arithmetic).
    #[target_feature(enable = "avx2")]
    #[inline]
    pub fn to_lanes(v: [Vector; LANES]) -> ([f64; LANES], [f64; LANES]) {
        let (mut x, mut y) = ([0.0; LANES], [0.0; LANES]);
        // SAFETY: a `Vector` is two f64, x then y (nalgebra's column
        // storage), so `v` is eight f64; `x` and `y` hold four each.
        unsafe {
            let p = v.as_ptr() as *const f64;
            let t02 = _mm256_loadu2_m128d(p.add(4), p); // x0 y0 x2 y2
            let t13 = _mm256_loadu2_m128d(p.add(6), p.add(2)); // x1 y1 x3 y3
            _mm256_storeu_pd(x.as_mut_ptr(), _mm256_unpacklo_pd(t02, t13));
            _mm256_storeu_pd(y.as_mut_ptr(), _mm256_unpackhi_pd(t02, t13));
        }
        (x, y)
    }

    /// The inverse of `to_lanes`.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub fn from_lanes(x: [f64; LANES], y: [f64; LANES]) -> [Vector; LANES] {
        let mut v = [Vector::zeros(); LANES];
        // SAFETY: as in `to_lanes`.
        unsafe {
            let (x, y) = (_mm256_loadu_pd(x.as_ptr()), _mm256_loadu_pd(y.as_ptr()));
            let p = v.as_mut_ptr() as *mut f64;
            _mm256_storeu2_m128d(p.add(4), p, _mm256_unpacklo_pd(x, y));
            _mm256_storeu2_m128d(p.add(6), p.add(2), _mm256_unpackhi_pd(x, y));
        }
        v
    }
}

/// `kernel::exp`'s constants, each four times (one AVX2 register).
#[cfg(target_arch = "x86_64")]
#[repr(C, align(32))]
struct ExpSplats {
    clamp: [[f64; LANES]; 2],
    log2_e: [f64; LANES],
    shift: [f64; LANES],
    ln2_hi: [f64; LANES],
    ln2_lo: [f64; LANES],
    taylor: [[f64; LANES]; crate::kernel::exp_constants::TAYLOR.len()],
}

#[cfg(target_arch = "x86_64")]
static EXP_SPLATS: ExpSplats = {
    use crate::kernel::exp_constants::*;
    let mut taylor = [[0.0; LANES]; TAYLOR.len()];
    let mut i = 0;
    while i < TAYLOR.len() {
        taylor[i] = [TAYLOR[i]; LANES];
        i += 1;
    }
    ExpSplats {
        clamp: [[-CLAMP; LANES], [CLAMP; LANES]],
        log2_e: [std::f64::consts::LOG2_E; LANES],
        shift: [SHIFT; LANES],
        ln2_hi: [LN2_HI; LANES],
        ln2_lo: [LN2_LO; LANES],
        taylor,
    }
};

/// `kernel::exp` on `N` values in `N / 4` AVX2 registers: the same
/// operations in the same order, so the same bits as `kernel::exp` on
/// each value. Each step is done for all the registers before the next,
/// so that their chains of arithmetic are interleaved: one register's
/// chain alone is too long (its latency) for the CPU to overlap with the
/// next group's.
///
/// The constants are read from memory through a pointer the compiler
/// cannot see through (`black_box`), so that it folds each read into the
/// instruction that uses it (a memory operand) rather than broadcasting
/// the constant into a register first: about 20 instructions fewer per
/// register, the same arithmetic. (There are too few registers to keep
/// them all between groups. With the Gaussian's constants formed once,
/// the continuity and momentum passes 5-6 % faster at 40k particles on
/// one thread, `benches/passes.rs`.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn exp_avx2<const N: usize>(x: [f64; N]) -> [f64; N] {
    use crate::kernel::exp_constants::*;
    use std::arch::x86_64::*;
    const { assert!(N.is_multiple_of(LANES) && N <= 4 * LANES) };
    let m = N / LANES;
    let cs = std::hint::black_box(&EXP_SPLATS);
    // SAFETY: each row holds four f64, 32-byte aligned (`ExpSplats`).
    let c = |v: &[f64; LANES]| unsafe { _mm256_load_pd(v.as_ptr()) };
    // Applies `op` to each of the m registers.
    macro_rules! each {
        ($($v:ident),* => $op:expr) => {{
            let mut out = [_mm256_setzero_pd(); 4];
            for i in 0..m {
                $(let $v = $v[i];)*
                out[i] = $op;
            }
            out
        }};
    }
    let mut xs = [_mm256_setzero_pd(); 4];
    for (i, v) in xs.iter_mut().enumerate().take(m) {
        // SAFETY: `x` holds N >= 4 (i + 1) f64, read unaligned.
        *v = unsafe { _mm256_loadu_pd(x.as_ptr().add(LANES * i)) };
    }
    let x = each!(xs => _mm256_min_pd(_mm256_max_pd(xs, c(&cs.clamp[0])), c(&cs.clamp[1])));
    let t = each!(x => _mm256_add_pd(_mm256_mul_pd(x, c(&cs.log2_e)), c(&cs.shift)));
    let k = each!(t => _mm256_sub_pd(t, c(&cs.shift)));
    let r = each!(x, k => _mm256_sub_pd(x, _mm256_mul_pd(k, c(&cs.ln2_hi))));
    let r = each!(r, k => _mm256_sub_pd(r, _mm256_mul_pd(k, c(&cs.ln2_lo))));
    let r2 = each!(r => _mm256_mul_pd(r, r));
    let r4 = each!(r2 => _mm256_mul_pd(r2, r2));
    let r8 = each!(r4 => _mm256_mul_pd(r4, r4));
    let q = |i: usize| each!(r => _mm256_add_pd(c(&cs.taylor[2 * i]), _mm256_mul_pd(r, c(&cs.taylor[2 * i + 1]))));
    let (q0, q1, q2, q3, q4, q5, q6) = (q(0), q(1), q(2), q(3), q(4), q(5), q(6));
    let s0 = each!(q0, q1, r2 => _mm256_add_pd(q0, _mm256_mul_pd(q1, r2)));
    let s1 = each!(q2, q3, r2 => _mm256_add_pd(q2, _mm256_mul_pd(q3, r2)));
    let s2 = each!(q4, q5, r2 => _mm256_add_pd(q4, _mm256_mul_pd(q5, r2)));
    let u0 = each!(s0, s1, r4 => _mm256_add_pd(s0, _mm256_mul_pd(s1, r4)));
    let u1 = each!(s2, q6, r4 => _mm256_add_pd(s2, _mm256_mul_pd(q6, r4)));
    let p = each!(u0, u1, r8 => _mm256_add_pd(u0, _mm256_mul_pd(u1, r8)));
    let e = each!(p, t => {
        let k_bits = _mm256_sub_epi64(
            _mm256_castpd_si256(t),
            _mm256_set1_epi64x(SHIFT.to_bits() as i64),
        );
        let scale = _mm256_slli_epi64::<52>(_mm256_add_epi64(k_bits, _mm256_set1_epi64x(1023)));
        _mm256_mul_pd(p, _mm256_castsi256_pd(scale))
    });
    let mut out = [0.0; N];
    for (i, v) in e.iter().enumerate().take(m) {
        // SAFETY: `out` holds N >= 4 (i + 1) f64, written unaligned.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr().add(LANES * i), *v) };
    }
    out
}

/// `LANES` f64, one per lane. Every operation is lane by lane and is the
/// very operation the scalar code does on one f64 (no fused
/// multiply-adds, no reordering), so each lane gets the bits the scalar
/// arithmetic would: the type only tells the compiler that the four are
/// independent, so that it keeps them in one vector register.
///
/// `P` is the path whose instructions do the arithmetic ([`Path`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct F4<P: Path>(pub [f64; LANES], pub std::marker::PhantomData<P>);

/// Applies `$op` to lanes 0 to 3, written out (for the operations
/// `Path` leaves lane by lane on every path: negation, `min`, `from_fn`).
macro_rules! lanewise {
    (|$j:ident| $op:expr) => {{
        F4::new([
            {
                let $j = 0;
                $op
            },
            {
                let $j = 1;
                $op
            },
            {
                let $j = 2;
                $op
            },
            {
                let $j = 3;
                $op
            },
        ])
    }};
}

impl<P: Path> F4<P> {
    /// The lanes `v`.
    #[inline(always)]
    pub fn new(v: [f64; LANES]) -> Self {
        F4(v, std::marker::PhantomData)
    }
    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        F4::new([v; LANES])
    }
    /// `f(j)` in lane j.
    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        lanewise!(|j| f(j))
    }
    /// 1 in the lanes below `bound`, 0 in the others (a multiplier, not
    /// a branch).
    #[inline(always)]
    pub fn below(self, bound: f64) -> Self {
        F4::new(P::below(self.0, bound))
    }
    /// f64::min, lane by lane.
    #[inline(always)]
    pub fn min(self, o: Self) -> Self {
        lanewise!(|j| self.0[j].min(o.0[j]))
    }
    /// The lanes added in lane order: ((l0 + l1) + l2) + l3.
    #[inline(always)]
    pub fn total(self) -> f64 {
        let l = self.0;
        ((l[0] + l[1]) + l[2]) + l[3]
    }
}

macro_rules! f4_binary {
    ($tr:ident, $f:ident, $op:tt, $tra:ident, $fa:ident) => {
        impl<P: Path> std::ops::$tr for F4<P> {
            type Output = F4<P>;
            #[inline(always)]
            fn $f(self, o: F4<P>) -> F4<P> {
                F4::new(P::$f(self.0, o.0))
            }
        }
        impl<P: Path> std::ops::$tr<f64> for F4<P> {
            type Output = F4<P>;
            #[inline(always)]
            fn $f(self, o: f64) -> F4<P> {
                F4::new(P::$f(self.0, [o; LANES]))
            }
        }
        impl<P: Path> std::ops::$tr<F4<P>> for f64 {
            type Output = F4<P>;
            #[inline(always)]
            fn $f(self, o: F4<P>) -> F4<P> {
                F4::new(P::$f([self; LANES], o.0))
            }
        }
        impl<P: Path> std::ops::$tra for F4<P> {
            #[inline(always)]
            fn $fa(&mut self, o: F4<P>) {
                *self = *self $op o;
            }
        }
    };
}
f4_binary!(Add, add, +, AddAssign, add_assign);
f4_binary!(Sub, sub, -, SubAssign, sub_assign);
f4_binary!(Mul, mul, *, MulAssign, mul_assign);
f4_binary!(Div, div, /, DivAssign, div_assign);

impl<P: Path> std::ops::Neg for F4<P> {
    type Output = F4<P>;
    #[inline(always)]
    fn neg(self) -> F4<P> {
        lanewise!(|j| -self.0[j])
    }
}

/// `LANES` vectors, by component: lane j of `x` and `y` is one vector.
/// The operations are those of `dim::Vector` (nalgebra's), component by
/// component in the same order, so each lane gets its bits.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V4<P: Path> {
    pub x: F4<P>,
    pub y: F4<P>,
}

impl<P: Path> V4<P> {
    /// The same vector in every lane.
    #[inline(always)]
    pub fn splat(v: Vector) -> Self {
        V4 {
            x: F4::splat(v.x),
            y: F4::splat(v.y),
        }
    }
    /// The dot product, lane by lane (x x' + y y', as nalgebra's 2D dot).
    #[inline(always)]
    pub fn dot(&self, o: &Self) -> F4<P> {
        self.x * o.x + self.y * o.y
    }
    /// |v|^2, lane by lane.
    #[inline(always)]
    pub fn norm_squared(&self) -> F4<P> {
        self.dot(self)
    }
    /// The lanes added in lane order, component by component.
    #[inline(always)]
    pub fn total(self) -> Vector {
        Vector::new(self.x.total(), self.y.total())
    }
}

impl<P: Path> std::ops::Add for V4<P> {
    type Output = V4<P>;
    #[inline(always)]
    fn add(self, o: V4<P>) -> V4<P> {
        V4 {
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
}

impl<P: Path> std::ops::Sub for V4<P> {
    type Output = V4<P>;
    #[inline(always)]
    fn sub(self, o: V4<P>) -> V4<P> {
        V4 {
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
}

impl<P: Path> std::ops::AddAssign for V4<P> {
    #[inline(always)]
    fn add_assign(&mut self, o: V4<P>) {
        *self = *self + o;
    }
}

/// A vector times a number in each lane.
impl<P: Path> std::ops::Mul<F4<P>> for V4<P> {
    type Output = V4<P>;
    #[inline(always)]
    fn mul(self, s: F4<P>) -> V4<P> {
        V4 {
            x: self.x * s,
            y: self.y * s,
        }
    }
}

/// A vector times a number in each lane.
impl<P: Path> std::ops::Mul<F4<P>> for &V4<P> {
    type Output = V4<P>;
    #[inline(always)]
    fn mul(self, s: F4<P>) -> V4<P> {
        *self * s
    }
}

/// `f` on `a` and `b`, `LANES` values at a time as lanes (`N` a multiple
/// of `LANES`).
#[inline(always)]
pub fn map_lanes<P: Path, const N: usize>(
    a: &[f64; N],
    b: &[f64; N],
    f: impl Fn(F4<P>, F4<P>) -> F4<P>,
) -> [f64; N] {
    const { assert!(N.is_multiple_of(LANES)) };
    let mut out = [0.0; N];
    for i in (0..N).step_by(LANES) {
        let lanes = |v: &[f64; N]| F4::<P>::new(std::array::from_fn(|j| v[i + j]));
        out[i..i + LANES].copy_from_slice(&f(lanes(a), lanes(b)).0);
    }
    out
}

/// A per-particle value that a pass gathers for `LANES` neighbours at once
/// (`neighbours::Indices::gather`), and the lanes it gathers into.
pub trait Gather: Copy {
    type Lanes<P: Path>;
    /// The values of lanes 0 to 3, in lanes.
    fn lanes<P: Path>(v: [Self; LANES]) -> Self::Lanes<P>;
}

impl Gather for f64 {
    type Lanes<P: Path> = F4<P>;
    #[inline(always)]
    fn lanes<P: Path>(v: [f64; LANES]) -> F4<P> {
        F4::new(v)
    }
}

impl Gather for Vector {
    type Lanes<P: Path> = V4<P>;
    #[inline(always)]
    fn lanes<P: Path>(v: [Vector; LANES]) -> V4<P> {
        let (x, y) = P::to_lanes(v);
        V4 {
            x: F4::new(x),
            y: F4::new(y),
        }
    }
}

impl Gather for crate::particles::Kind {
    type Lanes<P: Path> = [crate::particles::Kind; LANES];
    #[inline(always)]
    fn lanes<P: Path>(v: [Self; LANES]) -> Self::Lanes<P> {
        v
    }
}

/// A sum over a particle's neighbours, kept in `LANES` partial sums
/// (`Lanes`), one per lane, and added in lane order at the end (`total`):
/// the result does not depend on the thread count.
pub trait Summed: Copy + Default {
    /// The partial sums, one per lane.
    type Lanes<P: Path>: Copy + Default;
    /// The lanes' sums added in lane order.
    fn total<P: Path>(l: &Self::Lanes<P>) -> Self;
}

impl Summed for () {
    type Lanes<P: Path> = ();
    #[inline(always)]
    fn total<P: Path>(_l: &()) {}
}

impl Summed for f64 {
    type Lanes<P: Path> = F4<P>;
    #[inline(always)]
    fn total<P: Path>(l: &F4<P>) -> f64 {
        l.total()
    }
}

impl Summed for Vector {
    type Lanes<P: Path> = V4<P>;
    #[inline(always)]
    fn total<P: Path>(l: &V4<P>) -> Vector {
        l.total()
    }
}

/// A per-particle sum that a pass taking each pair once adds to from
/// other particles' sweeps: one lane of the partial sums (b's share of a
/// group of pairs) into a particle's slot, or a whole total.
pub trait Scattered: Summed + Send + Sync {
    /// The lanes of `l` as values: lane j's is element j.
    fn split<P: Path>(l: &Self::Lanes<P>) -> [Self; LANES];
    /// Adds `o`.
    fn add(&mut self, o: Self);
}

impl Scattered for () {
    #[inline(always)]
    fn split<P: Path>(_l: &()) -> [(); LANES] {
        [(); LANES]
    }
    #[inline(always)]
    fn add(&mut self, _o: ()) {}
}

impl Scattered for f64 {
    #[inline(always)]
    fn split<P: Path>(l: &F4<P>) -> [f64; LANES] {
        l.0
    }
    #[inline(always)]
    fn add(&mut self, o: f64) {
        *self += o;
    }
}

impl Scattered for Vector {
    #[inline(always)]
    fn split<P: Path>(l: &V4<P>) -> [Vector; LANES] {
        P::from_lanes(l.x.0, l.y.0)
    }
    #[inline(always)]
    fn add(&mut self, o: Vector) {
        *self += o;
    }
}

impl<A: Scattered, B: Scattered> Scattered for (A, B) {
    #[inline(always)]
    fn split<P: Path>(l: &Self::Lanes<P>) -> [Self; LANES] {
        let (a, b) = (A::split::<P>(&l.0), B::split::<P>(&l.1));
        std::array::from_fn(|j| (a[j], b[j]))
    }
    #[inline(always)]
    fn add(&mut self, o: Self) {
        self.0.add(o.0);
        self.1.add(o.1);
    }
}

impl<A: Summed, B: Summed> Summed for (A, B) {
    type Lanes<P: Path> = (A::Lanes<P>, B::Lanes<P>);
    #[inline(always)]
    fn total<P: Path>(l: &Self::Lanes<P>) -> Self {
        (A::total::<P>(&l.0), B::total::<P>(&l.1))
    }
}
