//! Smoothing kernels W(r, h) and their radial derivatives dW/dr.
//!
//! All kernels are radial and normalised in 2D (`crate::dim::DIM`). The
//! gradient used by every pair term is grad_a W_ab = (r_ab / r_ab) dW/dr
//! (docs/method.md §1, notation).

use crate::lanes::{map_lanes, Path};
use std::f64::consts::PI;

/// A radial smoothing kernel of smoothing length `h`.
pub trait Kernel: Copy + Send + Sync {
    /// W(r): the kernel value at distance r >= 0.
    fn w(&self, r: f64) -> f64;
    /// dW/dr at distance r >= 0 (zero at r = 0).
    #[inline(always)]
    fn dw_dr(&self, r: f64) -> f64 {
        r * self.grad_factor(r)
    }
    /// The support in units of h: the kernel is zero (or cut off) beyond
    /// `SUPPORT` h.
    const SUPPORT: f64;
    /// The radius beyond which the kernel is zero (or cut off).
    #[inline(always)]
    fn support(&self) -> f64 {
        Self::SUPPORT * self.h()
    }
    /// The smoothing length h.
    fn h(&self) -> f64;
    /// (dW/dr) / r, finite at r = 0: the factor that turns r_ab into grad_a W_ab.
    fn grad_factor(&self, r: f64) -> f64;
    /// The same factor from r^2 (the hot loops have r^2; a kernel that
    /// needs no square root, like the Gaussian, overrides this).
    #[inline(always)]
    fn grad_factor_sq(&self, r2: f64) -> f64 {
        self.grad_factor(r2.sqrt())
    }
    /// W from r^2 (overridden where that saves the square root).
    #[inline(always)]
    fn w_sq(&self, r2: f64) -> f64 {
        self.w(r2.sqrt())
    }
    /// `grad_factor_sq` of `N` values (a multiple of `lanes::LANES`) on the instruction path `P`
    /// (overridden where the path's vector arithmetic pays).
    #[inline(always)]
    fn grad_factor_lanes<P: Path, const N: usize>(&self, r2: &[f64; N]) -> [f64; N] {
        let mut g = [0.0; N];
        for j in 0..N {
            g[j] = self.grad_factor_sq(r2[j]);
        }
        g
    }
    /// `w_sq` of `N` values on the instruction path `P`.
    #[inline(always)]
    fn w_lanes<P: Path, const N: usize>(&self, r2: &[f64; N]) -> [f64; N] {
        let mut w = [0.0; N];
        for j in 0..N {
            w[j] = self.w_sq(r2[j]);
        }
        w
    }
    /// `w_lanes` and `grad_factor_lanes` of the same values, with the
    /// same bits (overridden where the two share work).
    #[inline(always)]
    fn w_grad_lanes<P: Path, const N: usize>(&self, r2: &[f64; N]) -> ([f64; N], [f64; N]) {
        (self.w_lanes::<P, N>(r2), self.grad_factor_lanes::<P, N>(r2))
    }
}

/// e^x, inlined and branch-free, for the Gaussian in the hot loops (a call
/// to the C library's exp cost a quarter of a step). Accurate to about one
/// unit in the last place for x in [-700, 700]; below -700 it returns
/// e^-700 (the kernel multiplies it by zero there).
///
/// x = k ln 2 + r with k the nearest integer to x / ln 2 and |r| <= ln2 / 2
/// (ln 2 split in two parts so that r is exact to round-off), e^r by its
/// Taylor series to r^13 (truncation below 1e-17 relative), and 2^k built
/// in the exponent bits (the polynomial by Estrin's scheme: see below). The
/// rounding of x / ln 2 adds 1.5 * 2^52, which
/// leaves k in the low bits of the sum: no conversion to an integer type.
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    use exp_constants::*;
    let x = x.clamp(-CLAMP, CLAMP);
    let t = x * std::f64::consts::LOG2_E + SHIFT;
    let k = t - SHIFT;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // Estrin's scheme: pairs of terms, combined with r^2, r^4, r^8, so the
    // dependency chain is four multiplications deep rather than thirteen.
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let q = |i: usize| TAYLOR[2 * i] + r * TAYLOR[2 * i + 1];
    let (q0, q1, q2, q3, q4, q5, q6) = (q(0), q(1), q(2), q(3), q(4), q(5), q(6));
    let s0 = q0 + q1 * r2;
    let s1 = q2 + q3 * r2;
    let s2 = q4 + q5 * r2;
    let u0 = s0 + s1 * r4;
    let u1 = s2 + q6 * r4;
    let p = u0 + u1 * r8;
    // The low bits of t hold k (two's complement offset by SHIFT's bits).
    let k_bits = t.to_bits().wrapping_sub(SHIFT.to_bits());
    let scale = f64::from_bits(k_bits.wrapping_add(1023) << 52);
    p * scale
}

/// The constants of `exp` (shared with its vector copy, `lanes::exp_avx2`).
pub mod exp_constants {
    /// |x| beyond which `exp` clamps its argument.
    pub const CLAMP: f64 = 700.0;
    /// 1.5 * 2^52: adding it rounds to an integer, kept in the low bits.
    pub const SHIFT: f64 = 6_755_399_441_055_744.0;
    /// ln 2 in two parts, the first with trailing zero bits.
    pub const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    pub const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    /// 1/n! for n = 0..13, the Taylor coefficients of e^r.
    pub const TAYLOR: [f64; 14] = [
        1.0,
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5_040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
        1.0 / 3_628_800.0,
        1.0 / 39_916_800.0,
        1.0 / 479_001_600.0,
        1.0 / 6_227_020_800.0,
    ];
}

/// The seed's Gaussian kernel (docs/method.md eq. 14), cut at 3h:
/// W = exp(-(r/h)^2) / (sqrt(pi) h)^2. Its integral over the cut disk is
/// 1 - e^-9 (the tail beyond 3h is dropped, as every code does).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gaussian {
    h: f64,
    inv_h2: f64,
    norm: f64,
    /// The cut's r^2, (3h)^2 as 3 * 3 * h * h.
    cut2: f64,
    /// The factor of e^(-r^2/h^2) in dW/dr / r: -2/h^2 times the
    /// normalisation. (Formed once here, not in every group of a pass;
    /// the product with the cut's 0 or 1 is the same either way.)
    grad_coef: f64,
}

impl Gaussian {
    pub fn new(h: f64) -> Self {
        let (inv_h2, norm) = (1.0 / (h * h), 1.0 / (PI * h * h));
        Gaussian {
            h,
            inv_h2,
            norm,
            cut2: Self::SUPPORT * Self::SUPPORT * h * h,
            grad_coef: -2.0 * inv_h2 * norm,
        }
    }
}

impl Gaussian {
    /// 1 inside the cut (r < 3h), 0 beyond (a multiplier, not a branch).
    #[inline(always)]
    fn inside(&self, r2: f64) -> f64 {
        (r2 < self.cut2) as i32 as f64
    }
    /// exp(-r^2 / h^2) of `N` values.
    #[inline(always)]
    fn exp_lanes<P: Path, const N: usize>(&self, r2: &[f64; N]) -> [f64; N] {
        let mut x = [0.0; N];
        for j in 0..N {
            x[j] = -r2[j] * self.inv_h2;
        }
        P::exp(x)
    }
}

impl Kernel for Gaussian {
    /// Cut at 3h.
    const SUPPORT: f64 = 3.0;
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        if r >= Self::SUPPORT * self.h {
            return 0.0;
        }
        self.norm * (-(r * r) * self.inv_h2).exp()
    }
    #[inline(always)]
    fn grad_factor(&self, r: f64) -> f64 {
        // d/dr exp(-r^2/h^2) = -2 r / h^2 exp(-r^2/h^2); the cut is left to the
        // neighbour search (pairs beyond 3h are never visited) but kept here
        // for callers that evaluate the kernel directly.
        let inside = (r < Self::SUPPORT * self.h) as i32 as f64;
        inside * self.grad_coef * (-(r * r) * self.inv_h2).exp()
    }
    #[inline(always)]
    fn grad_factor_sq(&self, r2: f64) -> f64 {
        self.inside(r2) * self.grad_coef * exp(-r2 * self.inv_h2)
    }
    #[inline(always)]
    fn w_sq(&self, r2: f64) -> f64 {
        self.inside(r2) * self.norm * exp(-r2 * self.inv_h2)
    }
    #[inline(always)]
    fn grad_factor_lanes<P: Path, const N: usize>(&self, r2: &[f64; N]) -> [f64; N] {
        // `grad_factor_sq`'s operations, lane by lane.
        let e = self.exp_lanes::<P, N>(r2);
        map_lanes::<P, N>(r2, &e, |r2, e| r2.below(self.cut2) * self.grad_coef * e)
    }
    #[inline(always)]
    fn w_lanes<P: Path, const N: usize>(&self, r2: &[f64; N]) -> [f64; N] {
        let e = self.exp_lanes::<P, N>(r2);
        map_lanes::<P, N>(r2, &e, |r2, e| r2.below(self.cut2) * self.norm * e)
    }
    /// One exponential for both.
    #[inline(always)]
    fn w_grad_lanes<P: Path, const N: usize>(&self, r2: &[f64; N]) -> ([f64; N], [f64; N]) {
        let e = self.exp_lanes::<P, N>(r2);
        (
            map_lanes::<P, N>(r2, &e, |r2, e| r2.below(self.cut2) * self.norm * e),
            map_lanes::<P, N>(r2, &e, |r2, e| r2.below(self.cut2) * self.grad_coef * e),
        )
    }
    fn h(&self) -> f64 {
        self.h
    }
}

/// The smoothing length h, 1/h and the 2D normalisation
/// sigma = num / (den pi h^2) of a compact kernel.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Scale {
    h: f64,
    inv_h: f64,
    norm: f64,
}

impl Scale {
    fn new(h: f64, num: f64, den: f64) -> Self {
        Scale {
            h,
            inv_h: 1.0 / h,
            norm: num / (den * PI * h * h),
        }
    }
}

/// Wendland C2 kernel (Wendland 1995), support 2h, 2D normalisation 7/(4 pi h^2):
/// W = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1), q = r/h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WendlandC2 {
    s: Scale,
}

impl WendlandC2 {
    pub fn new(h: f64) -> Self {
        WendlandC2 {
            s: Scale::new(h, 7.0, 4.0),
        }
    }
}

impl Kernel for WendlandC2 {
    const SUPPORT: f64 = 2.0;
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.s.inv_h;
        let t = (1.0 - 0.5 * q).max(0.0);
        self.s.norm * t * t * t * t * (2.0 * q + 1.0)
    }
    #[inline(always)]
    fn grad_factor(&self, r: f64) -> f64 {
        // dW/dq = -5 q (1 - q/2)^3, so (dW/dr)/r = -5 (1 - q/2)^3 / h^2.
        let q = r * self.s.inv_h;
        let t = (1.0 - 0.5 * q).max(0.0);
        -5.0 * self.s.norm * t * t * t * self.s.inv_h * self.s.inv_h
    }
    /// One square root for both (`w`'s and `grad_factor`'s operations).
    #[inline(always)]
    fn w_grad_lanes<P: Path, const N: usize>(&self, r2: &[f64; N]) -> ([f64; N], [f64; N]) {
        let (mut w, mut g) = ([0.0; N], [0.0; N]);
        for j in 0..N {
            let q = r2[j].sqrt() * self.s.inv_h;
            let t = (1.0 - 0.5 * q).max(0.0);
            w[j] = self.s.norm * t * t * t * t * (2.0 * q + 1.0);
            g[j] = -5.0 * self.s.norm * t * t * t * self.s.inv_h * self.s.inv_h;
        }
        (w, g)
    }
    fn h(&self) -> f64 {
        self.s.h
    }
}

/// Cubic spline kernel (Monaghan & Lattanzio 1985), support 2h, 2D
/// normalisation 10/(7 pi h^2): W = sigma (1 - 3/2 q^2 + 3/4 q^3) for q < 1,
/// sigma (2 - q)^3 / 4 for 1 <= q < 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicSpline {
    s: Scale,
}

impl CubicSpline {
    pub fn new(h: f64) -> Self {
        CubicSpline {
            s: Scale::new(h, 10.0, 7.0),
        }
    }
}

impl Kernel for CubicSpline {
    const SUPPORT: f64 = 2.0;
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.s.inv_h;
        let outer = (2.0 - q).max(0.0);
        let inner = (1.0 - q).max(0.0);
        // (2-q)^3/4 - (1-q)^3 equals 1 - 3/2 q^2 + 3/4 q^3 for q < 1.
        self.s.norm * (0.25 * outer * outer * outer - inner * inner * inner)
    }
    #[inline(always)]
    fn grad_factor(&self, r: f64) -> f64 {
        // dW/dq = -3/4 (2-q)^2 + 3 (1-q)^2 (each bracket clipped at 0), and
        // for q < 1 this is -3q + 9/4 q^2, which vanishes like q at the centre.
        let q = r * self.s.inv_h;
        let outer = (2.0 - q).max(0.0);
        let inner = (1.0 - q).max(0.0);
        let dw_dq = -0.75 * outer * outer + 3.0 * inner * inner;
        if q < 1e-12 {
            // limit of (dW/dq)/q as q -> 0 is -3
            return -3.0 * self.s.norm * self.s.inv_h * self.s.inv_h;
        }
        self.s.norm * dw_dq / q * self.s.inv_h * self.s.inv_h
    }
    fn h(&self) -> f64 {
        self.s.h
    }
}

/// Quintic spline kernel (Morris, Fox & Zhu 1997), support 3h, 2D
/// normalisation sigma = 7/(478 pi h^2):
/// W = sigma [(3 - q)^5 - 6 (2 - q)^5 + 15 (1 - q)^5], each bracket
/// clipped at zero (docs/method.md eq. 1.5). The kernel of the public PySPH
/// water-entry script the project compares with, at h = dx.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuinticSpline {
    s: Scale,
}

impl QuinticSpline {
    pub fn new(h: f64) -> Self {
        QuinticSpline {
            s: Scale::new(h, 7.0, 478.0),
        }
    }
}

impl Kernel for QuinticSpline {
    const SUPPORT: f64 = 3.0;
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.s.inv_h;
        let (t3, t2, t1) = ((3.0 - q).max(0.0), (2.0 - q).max(0.0), (1.0 - q).max(0.0));
        let p5 = |t: f64| t * t * t * t * t;
        self.s.norm * (p5(t3) - 6.0 * p5(t2) + 15.0 * p5(t1))
    }
    #[inline(always)]
    fn grad_factor(&self, r: f64) -> f64 {
        // dW/dq = -5 sigma [(3-q)^4 - 6 (2-q)^4 + 15 (1-q)^4]. For q < 1 this
        // is sigma (-120 q + 120 q^3 - 50 q^4), so (dW/dq)/q is written as
        // that polynomial over q there (finite at q = 0, no cancellation);
        // beyond, the brackets divided by q.
        let q = r * self.s.inv_h;
        let (t3, t2) = ((3.0 - q).max(0.0), (2.0 - q).max(0.0));
        let p4 = |t: f64| t * t * t * t;
        let inner = -120.0 + q * q * (120.0 - 50.0 * q);
        let outer = -5.0 * (p4(t3) - 6.0 * p4(t2)) / q.max(1.0);
        let dw_dq_over_q = if q < 1.0 { inner } else { outer };
        self.s.norm * dw_dq_over_q * self.s.inv_h * self.s.inv_h
    }
    fn h(&self) -> f64 {
        self.s.h
    }
}

/// The kernel a scene chose, by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    Gaussian,
    WendlandC2,
    CubicSpline,
    QuinticSpline,
}

impl KernelKind {
    /// The names scripts use.
    pub const NAMES: [&'static str; 4] =
        ["gaussian", "wendland_c2", "cubic_spline", "quintic_spline"];

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "gaussian" => Some(KernelKind::Gaussian),
            "wendland_c2" | "wendland" => Some(KernelKind::WendlandC2),
            "cubic_spline" | "cubic" => Some(KernelKind::CubicSpline),
            "quintic_spline" | "quintic" => Some(KernelKind::QuinticSpline),
            _ => None,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            KernelKind::Gaussian => "gaussian",
            KernelKind::WendlandC2 => "wendland_c2",
            KernelKind::CubicSpline => "cubic_spline",
            KernelKind::QuinticSpline => "quintic_spline",
        }
    }

    /// Support radius in units of h.
    pub fn support_over_h(&self) -> f64 {
        match self {
            KernelKind::Gaussian => Gaussian::SUPPORT,
            KernelKind::WendlandC2 => WendlandC2::SUPPORT,
            KernelKind::CubicSpline => CubicSpline::SUPPORT,
            KernelKind::QuinticSpline => QuinticSpline::SUPPORT,
        }
    }
}

/// The kernel and h/dx a scene gets when it names none: the seed's
/// Gaussian (docs/method.md eq. 14) at h = 1.2 dx.
pub const DEFAULT_KERNEL: (KernelKind, f64) = (KernelKind::Gaussian, 1.2);

/// The default skin of the neighbour list beyond the kernel support, in
/// smoothing lengths (`neighbour_skin`).
pub const SKIN_OVER_H: f64 = 0.25;

/// The resolution of a run, computed once from the scene: what setup, the
/// passes, the probes and the neighbour grid all receive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolution {
    /// Initial particle spacing dx (m).
    pub dx: f64,
    /// Smoothing length h = (h/dx) dx (m).
    pub h: f64,
    /// The kernel's support (m), beyond which W = 0.
    pub support: f64,
    /// The neighbour list's skin (m) beyond the support.
    pub skin: f64,
}

impl Resolution {
    pub fn new(kernel: KernelKind, dx: f64, h_over_dx: f64, skin_over_h: f64) -> Self {
        let h = h_over_dx * dx;
        Resolution {
            dx,
            h,
            support: kernel.support_over_h() * h,
            skin: skin_over_h * h,
        }
    }

    /// The radius the neighbour list is built with: support plus skin.
    pub fn search_radius(&self) -> f64 {
        self.support + self.skin
    }
}

impl KernelKind {
    /// W(r) of this kernel at smoothing length h (outside hot loops).
    pub fn w(&self, h: f64, r: f64) -> f64 {
        match self {
            KernelKind::Gaussian => Gaussian::new(h).w(r),
            KernelKind::WendlandC2 => WendlandC2::new(h).w(r),
            KernelKind::CubicSpline => CubicSpline::new(h).w(r),
            KernelKind::QuinticSpline => QuinticSpline::new(h).w(r),
        }
    }
}
