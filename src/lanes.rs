//! Which instructions the passes run on: the AVX2 path or the portable
//! one, chosen once at start-up from what the CPU has.
//!
//! The passes are written once (`crate::pipeline`). A pass evaluates a
//! particle's neighbours `LANES` at a time, each of the `LANES` lanes
//! summing its own share of the neighbours (`Partial`), and adds the
//! lanes in a fixed order at the end: the lanes are independent, so the
//! compiler can keep them in vector registers. `Path::run` compiles the
//! same per-particle code a second time with AVX2 enabled and calls that
//! copy on a CPU that has it; without it, or with `--isa portable`, the
//! baseline x86-64 (or other target's) copy runs. The Gaussian's
//! exponential, the largest cost of a pair (measured: 60 % of the
//! continuity pass, 40 % of the momentum pass), is written for AVX2
//! registers, `WIDTH` neighbours (two registers) at a time with their
//! steps interleaved (measured 5-7 % faster on the continuity and
//! momentum benches than one register at a time; four registers were no
//! faster), with the very operations of the scalar `kernel::exp`, in
//! the same order and without fused multiply-adds: the two paths give
//! the same bits (`tests/lanes.rs`), so a result does not depend on the
//! machine it ran on. (Fusing them was measured at most 8 % faster on
//! the continuity pass, within noise on momentum, and moved the seed
//! case's penetration depth by 1.1e-6 m at dx = 10 mm.) Results do not
//! depend on the thread count on either path.

use std::sync::atomic::{AtomicU8, Ordering};

/// Neighbours per group: four f64 fill one AVX2 register.
pub const LANES: usize = 4;

/// Neighbours whose kernel values are computed at once: several groups of
/// `LANES`, so that their arithmetic chains interleave (`exp_avx2`).
pub const WIDTH: usize = 8;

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

/// A partial sum over some of a particle's neighbours: the sums of the
/// lanes add up to the sum over them all.
pub trait Partial: Copy + Default {
    fn add(&mut self, other: &Self);
}

impl Partial for () {
    #[inline(always)]
    fn add(&mut self, _other: &()) {}
}

impl Partial for f64 {
    #[inline(always)]
    fn add(&mut self, other: &f64) {
        *self += other;
    }
}

impl Partial for crate::dim::Vector {
    #[inline(always)]
    fn add(&mut self, other: &Self) {
        *self += other;
    }
}

impl<A: Partial, B: Partial> Partial for (A, B) {
    #[inline(always)]
    fn add(&mut self, other: &Self) {
        self.0.add(&other.0);
        self.1.add(&other.1);
    }
}

/// The lanes' partial sums added in lane order (fixed: the result does
/// not depend on the thread count).
#[inline(always)]
pub fn total<P: Partial>(lanes: [P; LANES]) -> P {
    let mut t = lanes[0];
    for l in &lanes[1..] {
        t.add(l);
    }
    t
}
