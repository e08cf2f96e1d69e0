//! Which instructions the passes run on, and the lane types they compute
//! with.
//!
//! The passes are written once (`crate::pipeline`). A pass evaluates a
//! particle's neighbours `LANES` at a time: the pair terms compute on
//! [`F4`] and [`V4`], four numbers or vectors, one per neighbour, with
//! each lane summing its own share of the neighbours ([`Summed`]); the
//! lanes are added in a fixed order at the end. The lane types do, lane
//! by lane, the very operations of the scalar code, so the compiler
//! turns each into one vector instruction and each lane keeps the bits
//! of scalar arithmetic. (Written as scalar pair functions called once
//! per lane, the same passes were not vectorised by the compiler: the
//! continuity and momentum passes took 1.4 and 1.6 times as long at 40k
//! particles, `benches/passes.rs`, most of the difference in bounds tests
//! of the gathers, which `neighbours::Indices` now does once per array.)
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
//! fit in the registers). Results do not depend on the thread count on
//! either path.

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
pub trait Path: Copy + Send + Sync + 'static {
    const ISA: Isa;
    /// Runs `f` compiled for this path. `f` should be a closure marked
    /// `#[inline(always)]` around `#[inline(always)]` code: it is then
    /// inlined into the path's copy and compiled with its instructions.
    fn run<R>(f: impl FnOnce() -> R) -> R;
    /// e^x of `N` values (`kernel::exp`'s arithmetic), `N` a multiple
    /// of `LANES` up to `4 * LANES`.
    fn exp<const N: usize>(x: [f64; N]) -> [f64; N];
}

/// The target's baseline instructions.
#[derive(Clone, Copy, Debug, Default)]
pub struct Portable;

impl Path for Portable {
    const ISA: Isa = Isa::Portable;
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
#[derive(Clone, Copy, Debug, Default)]
pub struct Avx2;

#[cfg(target_arch = "x86_64")]
impl Path for Avx2 {
    const ISA: Isa = Isa::Avx2;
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

/// `kernel::exp` on `N` values in `N / 4` AVX2 registers: the same
/// operations in the same order, so the same bits as `kernel::exp` on
/// each value. Each step is done for all the registers before the next,
/// so that their chains of arithmetic are interleaved: one register's
/// chain alone is too long (its latency) for the CPU to overlap with the
/// next group's.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn exp_avx2<const N: usize>(x: [f64; N]) -> [f64; N] {
    use crate::kernel::exp_constants::*;
    use std::arch::x86_64::*;
    const { assert!(N.is_multiple_of(LANES) && N <= 4 * LANES) };
    let m = N / LANES;
    let c = |v: f64| _mm256_set1_pd(v);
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
    let x = each!(xs => _mm256_min_pd(_mm256_max_pd(xs, c(-700.0)), c(700.0)));
    let t = each!(x => _mm256_add_pd(_mm256_mul_pd(x, c(std::f64::consts::LOG2_E)), c(SHIFT)));
    let k = each!(t => _mm256_sub_pd(t, c(SHIFT)));
    let r = each!(x, k => _mm256_sub_pd(x, _mm256_mul_pd(k, c(LN2_HI))));
    let r = each!(r, k => _mm256_sub_pd(r, _mm256_mul_pd(k, c(LN2_LO))));
    let r2 = each!(r => _mm256_mul_pd(r, r));
    let r4 = each!(r2 => _mm256_mul_pd(r2, r2));
    let r8 = each!(r4 => _mm256_mul_pd(r4, r4));
    let q = |i: usize| each!(r => _mm256_add_pd(c(TAYLOR[2 * i]), _mm256_mul_pd(r, c(TAYLOR[2 * i + 1]))));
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
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct F4(pub [f64; LANES]);

/// Applies `$op` to lanes 0 to 3 (written out: the compiler turns four
/// independent operations into one vector instruction).
macro_rules! lanewise {
    (|$j:ident| $op:expr) => {{
        F4([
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

impl F4 {
    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(v: f64) -> F4 {
        F4([v; LANES])
    }
    /// `f(j)` in lane j.
    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> f64) -> F4 {
        lanewise!(|j| f(j))
    }
    /// f64::min, lane by lane.
    #[inline(always)]
    pub fn min(self, o: F4) -> F4 {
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
        impl std::ops::$tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                lanewise!(|j| self.0[j] $op o.0[j])
            }
        }
        impl std::ops::$tr<f64> for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: f64) -> F4 {
                lanewise!(|j| self.0[j] $op o)
            }
        }
        impl std::ops::$tr<F4> for f64 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                lanewise!(|j| self $op o.0[j])
            }
        }
        impl std::ops::$tra for F4 {
            #[inline(always)]
            fn $fa(&mut self, o: F4) {
                *self = *self $op o;
            }
        }
    };
}
f4_binary!(Add, add, +, AddAssign, add_assign);
f4_binary!(Sub, sub, -, SubAssign, sub_assign);
f4_binary!(Mul, mul, *, MulAssign, mul_assign);
f4_binary!(Div, div, /, DivAssign, div_assign);

impl std::ops::Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        lanewise!(|j| -self.0[j])
    }
}

/// `LANES` vectors, by component: lane j of `x` and `y` is one vector.
/// The operations are those of `dim::Vector` (nalgebra's), component by
/// component in the same order, so each lane gets its bits.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V4 {
    pub x: F4,
    pub y: F4,
}

impl V4 {
    /// The same vector in every lane.
    #[inline(always)]
    pub fn splat(v: Vector) -> V4 {
        V4 {
            x: F4::splat(v.x),
            y: F4::splat(v.y),
        }
    }
    /// The dot product, lane by lane (x x' + y y', as nalgebra's 2D dot).
    #[inline(always)]
    pub fn dot(&self, o: &V4) -> F4 {
        self.x * o.x + self.y * o.y
    }
    /// |v|^2, lane by lane.
    #[inline(always)]
    pub fn norm_squared(&self) -> F4 {
        self.dot(self)
    }
    /// The lanes added in lane order, component by component.
    #[inline(always)]
    pub fn total(self) -> Vector {
        Vector::new(self.x.total(), self.y.total())
    }
}

impl std::ops::Add for V4 {
    type Output = V4;
    #[inline(always)]
    fn add(self, o: V4) -> V4 {
        V4 {
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
}

impl std::ops::Sub for V4 {
    type Output = V4;
    #[inline(always)]
    fn sub(self, o: V4) -> V4 {
        V4 {
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
}

impl std::ops::AddAssign for V4 {
    #[inline(always)]
    fn add_assign(&mut self, o: V4) {
        *self = *self + o;
    }
}

/// A vector times a number in each lane.
impl std::ops::Mul<F4> for V4 {
    type Output = V4;
    #[inline(always)]
    fn mul(self, s: F4) -> V4 {
        V4 {
            x: self.x * s,
            y: self.y * s,
        }
    }
}

/// A vector times a number in each lane.
impl std::ops::Mul<F4> for &V4 {
    type Output = V4;
    #[inline(always)]
    fn mul(self, s: F4) -> V4 {
        *self * s
    }
}

/// A per-particle value that a pass gathers for `LANES` neighbours at once
/// (`neighbours::Indices::gather`), and the lanes it gathers into.
pub trait Gather: Copy {
    type Lanes;
    /// The values of lanes 0 to 3, in lanes.
    fn lanes(v: [Self; LANES]) -> Self::Lanes;
}

impl Gather for f64 {
    type Lanes = F4;
    #[inline(always)]
    fn lanes(v: [f64; LANES]) -> F4 {
        F4(v)
    }
}

impl Gather for Vector {
    type Lanes = V4;
    #[inline(always)]
    fn lanes(v: [Vector; LANES]) -> V4 {
        V4 {
            x: lanewise!(|j| v[j].x),
            y: lanewise!(|j| v[j].y),
        }
    }
}

impl Gather for crate::particles::Kind {
    type Lanes = [crate::particles::Kind; LANES];
    #[inline(always)]
    fn lanes(v: [Self; LANES]) -> Self::Lanes {
        v
    }
}

/// A sum over a particle's neighbours, kept in `LANES` partial sums
/// (`Lanes`), one per lane, and added in lane order at the end (`total`):
/// the result does not depend on the thread count.
pub trait Summed: Copy + Default {
    /// The partial sums, one per lane.
    type Lanes: Copy + Default;
    /// The lanes' sums added in lane order.
    fn total(l: &Self::Lanes) -> Self;
}

impl Summed for () {
    type Lanes = ();
    #[inline(always)]
    fn total(_l: &()) {}
}

impl Summed for f64 {
    type Lanes = F4;
    #[inline(always)]
    fn total(l: &F4) -> f64 {
        l.total()
    }
}

impl Summed for Vector {
    type Lanes = V4;
    #[inline(always)]
    fn total(l: &V4) -> Vector {
        l.total()
    }
}

/// A per-particle sum that a pass taking each pair once adds to from
/// other particles' sweeps: one lane of the partial sums (b's share of a
/// group of pairs) into a particle's slot, or a whole total.
pub trait Scattered: Summed + Send + Sync {
    /// Adds lane j of `l`.
    fn add_lane(&mut self, l: &Self::Lanes, j: usize);
    /// Adds `o`.
    fn add(&mut self, o: Self);
}

impl Scattered for () {
    #[inline(always)]
    fn add_lane(&mut self, _l: &(), _j: usize) {}
    #[inline(always)]
    fn add(&mut self, _o: ()) {}
}

impl Scattered for f64 {
    #[inline(always)]
    fn add_lane(&mut self, l: &F4, j: usize) {
        *self += l.0[j];
    }
    #[inline(always)]
    fn add(&mut self, o: f64) {
        *self += o;
    }
}

impl Scattered for Vector {
    #[inline(always)]
    fn add_lane(&mut self, l: &V4, j: usize) {
        self.x += l.x.0[j];
        self.y += l.y.0[j];
    }
    #[inline(always)]
    fn add(&mut self, o: Vector) {
        *self += o;
    }
}

impl<A: Scattered, B: Scattered> Scattered for (A, B) {
    #[inline(always)]
    fn add_lane(&mut self, l: &Self::Lanes, j: usize) {
        self.0.add_lane(&l.0, j);
        self.1.add_lane(&l.1, j);
    }
    #[inline(always)]
    fn add(&mut self, o: Self) {
        self.0.add(o.0);
        self.1.add(o.1);
    }
}

impl<A: Summed, B: Summed> Summed for (A, B) {
    type Lanes = (A::Lanes, B::Lanes);
    #[inline(always)]
    fn total(l: &Self::Lanes) -> Self {
        (A::total(&l.0), B::total(&l.1))
    }
}
