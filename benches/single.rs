//! Single against double precision for the pair arithmetic (a lever of
//! issue 16: "relative positions formed in f64, sums in f64"), and scalar
//! loads against the AVX2 gather instruction, measured on the seed's two
//! passes, each pair once, on one thread:
//!
//! - continuity (docs/method.md eq. 6): drho_a = sum_b m_b u_ab . grad_a W_ab;
//! - momentum (eq. 7), the symmetric pressure gradient and Morris
//!   viscosity: du_a = - sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab
//!   + sum_b 2 mu V_b (r_ab . grad_a W_ab) / (rho_a (r_ab^2 + eta^2)) u_ab.
//!
//! Each pass comes in twins that differ only in the precision of the pair
//! arithmetic, written alike with AVX2 instructions over the same list
//! (each particle's later neighbours, as four-byte indices, each row
//! padded with a itself to a multiple of eight: a padding pair has r_ab =
//! u_ab = 0 and adds exact zeros) and the same arrays (one per
//! component), eight pairs per iteration:
//!
//! - `f64`: two registers of four f64 (the exponential is the passes' own,
//!   `Gaussian::grad_factor_lanes`, two groups of four at once);
//! - `f32`: r_ab formed in f64 and rounded to f32; u_ab, masses,
//!   densities and P/rho^2 from f32 copies of the particle arrays; then
//!   one register of eight f32 for r^2, the Gaussian's exponential (Cody
//!   and Waite's reduction, Taylor to r^6), the kernel factor and the
//!   terms; each pair's contribution rounded back to f64 and summed in
//!   f64, a's sums and b's shares alike.
//!
//! Each reads b's values by one load per lane (`_gather` in the name:
//! by the AVX2 gather instruction instead). `continuity_f64_w4` is the
//! f64 continuity twin one group of four per iteration, rows padded to
//! a multiple of four: the pipeline's loop without its machinery. Before timing, each twin is
//! checked against the pipeline's result, relative to the largest rate
//! of a fluid particle: f64 to round-off (1e-12), f32 within 1 % (a
//! wrong term would be off by its whole size); the figures are printed.
//! (The test velocity field, (sin 7y, cos 5x), is divergence-free, as
//! water's nearly is: d rho/dt is a small remainder of the pairs' terms,
//! and single precision's error is large beside it: 4e-6 of the largest
//! rate at 40k particles, 1e-3 at 160k.)
//!
//! This machine's speed moves by a third within seconds, so the twins
//! and the pipeline's own passes (`Pipeline::continuity`,
//! `Pipeline::momentum`, which do more: the kinds of particle, the
//! equation of state) are first timed interleaved, 30 rounds, and the
//! fastest of each printed; then each as a criterion benchmark, its
//! throughput in the list's pairs. Run with `cargo bench --bench single`.
//! What it measured (25 December 2026, AMD EPYC of family 25, AVX2, no
//! AVX-512; two runs of the final code, all on one thread): single
//! precision takes 10-11 % off the continuity twin and adds 2-4 % to
//! momentum's; the gather instruction costs 32-41 %; and the pipeline's
//! own passes take 1.19-1.21 (continuity) and 1.09-1.13 (momentum) times
//! the f64 twins' time (README, development notes).

mod common;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

#[cfg(target_arch = "x86_64")]
mod twins {
    use splashdown::kernel::Gaussian;
    use splashdown::lanes::Avx2;
    use splashdown::neighbours::Neighbours;
    use splashdown::particles::Particles;
    use std::arch::x86_64::*;

    /// Pairs per iteration.
    pub const W: usize = 8;

    /// Each particle's later neighbours, each row padded with a itself to
    /// a multiple of `W` (`start`, `b`) and, for `continuity_f64_w4`, of
    /// four (`start4`, `b4`).
    pub struct Rows {
        pub start: Vec<usize>,
        pub b: Vec<u32>,
        pub start4: Vec<usize>,
        pub b4: Vec<u32>,
    }

    impl Rows {
        pub fn new(list: &Neighbours, n: usize) -> Rows {
            let four = Self::padded(list, n, 4);
            let mut r = Self::padded(list, n, W);
            (r.start4, r.b4) = (four.start, four.b);
            r
        }
        pub fn padded(list: &Neighbours, n: usize, w: usize) -> Rows {
            let (mut start, mut b) = (vec![0], Vec::new());
            for a in 0..n {
                b.extend(list.after(a).iter().map(|b| b as u32));
                while !(b.len() - start[a]).is_multiple_of(w) {
                    b.push(a as u32);
                }
                start.push(b.len());
            }
            Rows {
                start,
                b,
                start4: Vec::new(),
                b4: Vec::new(),
            }
        }
    }

    /// The particles by component: f64, and the f32 twin's copies of what
    /// is not a position.
    pub struct Fields {
        pub x: Vec<f64>,
        pub y: Vec<f64>,
        pub u: Vec<f64>,
        pub v: Vec<f64>,
        pub m: Vec<f64>,
        pub p_rho2: Vec<f64>,
        pub vol: Vec<f64>,
        pub rho: Vec<f64>,
        pub u_f32: Vec<f32>,
        pub v_f32: Vec<f32>,
        pub m_f32: Vec<f32>,
        pub p_rho2_f32: Vec<f32>,
        pub vol_f32: Vec<f32>,
        pub rho_f32: Vec<f32>,
    }

    impl Fields {
        /// `vel` is the velocity the pass reads (u^{n+1/2}).
        pub fn new(ps: &Particles, pressure: &[f64]) -> Fields {
            let f = |g: &dyn Fn(usize) -> f64| (0..ps.len()).map(g).collect::<Vec<f64>>();
            let single = |v: &[f64]| v.iter().map(|&v| v as f32).collect::<Vec<f32>>();
            let (u, v) = (f(&|i| ps.vel_half[i].x), f(&|i| ps.vel_half[i].y));
            let m = ps.mass.clone();
            let p_rho2 = f(&|i| pressure[i] / (ps.rho[i] * ps.rho[i]));
            let vol = f(&|i| ps.mass[i] / ps.rho[i]);
            let rho = ps.rho.clone();
            Fields {
                x: f(&|i| ps.pos[i].x),
                y: f(&|i| ps.pos[i].y),
                u_f32: single(&u),
                v_f32: single(&v),
                m_f32: single(&m),
                p_rho2_f32: single(&p_rho2),
                vol_f32: single(&vol),
                rho_f32: single(&rho),
                u,
                v,
                m,
                p_rho2,
                vol,
                rho,
            }
        }
    }

    /// The Gaussian's constants.
    #[derive(Clone, Copy)]
    pub struct Kern {
        pub gauss: Gaussian,
        pub inv_h2: f64,
        pub cut2: f64,
        pub grad_coef: f64,
        /// 2 mu and eta^2 = 0.01 h^2 (the viscous term).
        pub two_mu: f64,
        pub eta2: f64,
    }

    impl Kern {
        pub fn new(h: f64, mu: f64) -> Kern {
            let inv_h2 = 1.0 / (h * h);
            Kern {
                gauss: Gaussian::new(h),
                inv_h2,
                cut2: 9.0 * h * h,
                grad_coef: -2.0 * inv_h2 / (std::f64::consts::PI * h * h),
                two_mu: 2.0 * mu,
                eta2: 0.01 * h * h,
            }
        }
    }

    /// v[c[0..4]] (lo) or v[c[4..8]] (hi) in one register.
    #[inline(always)]
    unsafe fn gather4<const HW: bool>(v: &[f64], c: &[u32], half: usize) -> __m256d {
        if HW {
            let idx = _mm_loadu_si128(c.as_ptr().add(4 * half) as *const __m128i);
            return _mm256_i32gather_pd::<8>(v.as_ptr(), idx);
        }
        let i = |j: usize| *v.get_unchecked(*c.get_unchecked(4 * half + j) as usize);
        _mm256_setr_pd(i(0), i(1), i(2), i(3))
    }

    #[inline(always)]
    unsafe fn gather8<const HW: bool>(v: &[f32], c: &[u32]) -> __m256 {
        if HW {
            let idx = _mm256_loadu_si256(c.as_ptr() as *const __m256i);
            return _mm256_i32gather_ps::<4>(v.as_ptr(), idx);
        }
        let i = |j: usize| *v.get_unchecked(*c.get_unchecked(j) as usize);
        _mm256_setr_ps(i(0), i(1), i(2), i(3), i(4), i(5), i(6), i(7))
    }

    /// Eight f64 (two registers) rounded to one register of f32.
    #[inline(always)]
    unsafe fn to_f32(lo: __m256d, hi: __m256d) -> __m256 {
        _mm256_set_m128(_mm256_cvtpd_ps(hi), _mm256_cvtpd_ps(lo))
    }

    /// The eight f32 as two registers of f64.
    #[inline(always)]
    unsafe fn to_f64(v: __m256) -> [__m256d; 2] {
        [
            _mm256_cvtps_pd(_mm256_castps256_ps128(v)),
            _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(v)),
        ]
    }

    #[inline(always)]
    unsafe fn total(s: [__m256d; 2]) -> f64 {
        let mut l = [0.0; 8];
        _mm256_storeu_pd(l.as_mut_ptr(), s[0]);
        _mm256_storeu_pd(l.as_mut_ptr().add(4), s[1]);
        l.iter().sum()
    }

    /// Adds lane j of `d` to `out[c[j]]`.
    #[inline(always)]
    unsafe fn scatter_add(out: &mut [f64], c: &[u32], d: [__m256d; 2]) {
        let mut l = [0.0; 8];
        _mm256_storeu_pd(l.as_mut_ptr(), d[0]);
        _mm256_storeu_pd(l.as_mut_ptr().add(4), d[1]);
        for (j, d) in l.into_iter().enumerate() {
            *out.get_unchecked_mut(*c.get_unchecked(j) as usize) += d;
        }
    }

    /// e^x for x in [-87, 0] in single precision: x = k ln 2 + r with
    /// |r| <= ln 2 / 2 (ln 2 in two parts), e^r by Taylor's series to
    /// r^6 (relative error below 2e-7), times 2^k through the exponent.
    #[inline(always)]
    unsafe fn exp_f32(x: __m256) -> __m256 {
        let x = _mm256_max_ps(x, _mm256_set1_ps(-87.0));
        let k = _mm256_round_ps::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(
            _mm256_mul_ps(x, _mm256_set1_ps(std::f32::consts::LOG2_E)),
        );
        let r = _mm256_sub_ps(x, _mm256_mul_ps(k, _mm256_set1_ps(0.693_145_75)));
        let r = _mm256_sub_ps(r, _mm256_mul_ps(k, _mm256_set1_ps(1.428_606_8e-6)));
        let c = |v: f32| _mm256_set1_ps(v);
        let mut p = c(1.0 / 720.0);
        for t in [1.0 / 120.0, 1.0 / 24.0, 1.0 / 6.0, 0.5, 1.0, 1.0] {
            p = _mm256_add_ps(_mm256_mul_ps(p, r), c(t));
        }
        let scale = _mm256_slli_epi32::<23>(_mm256_add_epi32(
            _mm256_cvtps_epi32(k),
            _mm256_set1_epi32(127),
        ));
        _mm256_mul_ps(p, _mm256_castsi256_ps(scale))
    }

    /// The f32 kernel factor of eight pairs at r^2 = `r2`: cut at 3h.
    #[inline(always)]
    unsafe fn grad_factor_f32(k: &Kern, r2: __m256) -> __m256 {
        let e = exp_f32(_mm256_mul_ps(r2, _mm256_set1_ps(-k.inv_h2 as f32)));
        let inside = _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_LT_OQ>(r2, _mm256_set1_ps(k.cut2 as f32)),
            _mm256_set1_ps(1.0),
        );
        _mm256_mul_ps(_mm256_mul_ps(inside, _mm256_set1_ps(k.grad_coef as f32)), e)
    }

    /// r_ab = x_a - x_b, in f64, for the eight pairs.
    #[inline(always)]
    unsafe fn r_ab<const HW: bool>(
        f: &Fields,
        a: usize,
        c: &[u32],
    ) -> ([__m256d; 2], [__m256d; 2]) {
        let (xa, ya) = (_mm256_set1_pd(f.x[a]), _mm256_set1_pd(f.y[a]));
        (
            [
                _mm256_sub_pd(xa, gather4::<HW>(&f.x, c, 0)),
                _mm256_sub_pd(xa, gather4::<HW>(&f.x, c, 1)),
            ],
            [
                _mm256_sub_pd(ya, gather4::<HW>(&f.y, c, 0)),
                _mm256_sub_pd(ya, gather4::<HW>(&f.y, c, 1)),
            ],
        )
    }

    /// The f64 kernel factor of the eight pairs: the passes' own.
    #[inline(always)]
    unsafe fn grad_factor_f64(k: &Kern, rx: [__m256d; 2], ry: [__m256d; 2]) -> [__m256d; 2] {
        use splashdown::kernel::Kernel;
        let mut r2 = [0.0; W];
        for h in 0..2 {
            let r2h = _mm256_add_pd(_mm256_mul_pd(rx[h], rx[h]), _mm256_mul_pd(ry[h], ry[h]));
            _mm256_storeu_pd(r2.as_mut_ptr().add(4 * h), r2h);
        }
        let g = k.gauss.grad_factor_lanes::<Avx2, W>(&r2);
        [
            _mm256_loadu_pd(g.as_ptr()),
            _mm256_loadu_pd(g.as_ptr().add(4)),
        ]
    }

    /// u_a, v_a and m_a, each in every lane.
    #[inline(always)]
    unsafe fn own_f64(f: &Fields, a: usize) -> (__m256d, __m256d, __m256d) {
        (
            _mm256_set1_pd(f.u[a]),
            _mm256_set1_pd(f.v[a]),
            _mm256_set1_pd(f.m[a]),
        )
    }

    /// Continuity, f64 pair arithmetic.
    #[target_feature(enable = "avx2")]
    pub unsafe fn continuity_f64<const HW: bool>(
        k: &Kern,
        f: &Fields,
        rows: &Rows,
        drho: &mut [f64],
    ) {
        drho.fill(0.0);
        for a in 0..f.x.len() {
            let (ua, va, ma) = own_f64(f, a);
            let mut sum = [_mm256_setzero_pd(); 2];
            for c in rows.b[rows.start[a]..rows.start[a + 1]].chunks_exact(W) {
                let (rx, ry) = r_ab::<HW>(f, a, c);
                let g = grad_factor_f64(k, rx, ry);
                let mut share = [_mm256_setzero_pd(); 2];
                for h in 0..2 {
                    let ux = _mm256_sub_pd(ua, gather4::<HW>(&f.u, c, h));
                    let uy = _mm256_sub_pd(va, gather4::<HW>(&f.v, c, h));
                    let dot = _mm256_add_pd(_mm256_mul_pd(ux, rx[h]), _mm256_mul_pd(uy, ry[h]));
                    let ug = _mm256_mul_pd(dot, g[h]);
                    sum[h] = _mm256_add_pd(sum[h], _mm256_mul_pd(gather4::<HW>(&f.m, c, h), ug));
                    share[h] = _mm256_mul_pd(ug, ma);
                }
                scatter_add(drho, c, share);
            }
            drho[a] += total(sum);
        }
    }

    /// Continuity, f64, one group of four per iteration over the rows
    /// padded to a multiple of four, in four partial sums: the pipeline's
    /// loop without its batch of groups ahead, its row's last partial
    /// group and its two-byte offsets.
    #[target_feature(enable = "avx2")]
    pub unsafe fn continuity_f64_w4(k: &Kern, f: &Fields, rows: &Rows, drho: &mut [f64]) {
        use splashdown::kernel::Kernel;
        drho.fill(0.0);
        for a in 0..f.x.len() {
            let (ua, va, ma) = own_f64(f, a);
            let (xa, ya) = (_mm256_set1_pd(f.x[a]), _mm256_set1_pd(f.y[a]));
            let mut sum = _mm256_setzero_pd();
            for c in rows.b4[rows.start4[a]..rows.start4[a + 1]].chunks_exact(4) {
                let rx = _mm256_sub_pd(xa, gather4::<false>(&f.x, c, 0));
                let ry = _mm256_sub_pd(ya, gather4::<false>(&f.y, c, 0));
                let r2 = _mm256_add_pd(_mm256_mul_pd(rx, rx), _mm256_mul_pd(ry, ry));
                let mut r2a = [0.0; 4];
                _mm256_storeu_pd(r2a.as_mut_ptr(), r2);
                let g = k.gauss.grad_factor_lanes::<Avx2, 4>(&r2a);
                let g = _mm256_loadu_pd(g.as_ptr());
                let ux = _mm256_sub_pd(ua, gather4::<false>(&f.u, c, 0));
                let uy = _mm256_sub_pd(va, gather4::<false>(&f.v, c, 0));
                let dot = _mm256_add_pd(_mm256_mul_pd(ux, rx), _mm256_mul_pd(uy, ry));
                let ug = _mm256_mul_pd(dot, g);
                sum = _mm256_add_pd(sum, _mm256_mul_pd(gather4::<false>(&f.m, c, 0), ug));
                let mut l = [0.0; 4];
                _mm256_storeu_pd(l.as_mut_ptr(), _mm256_mul_pd(ug, ma));
                for (j, d) in l.into_iter().enumerate() {
                    *drho.get_unchecked_mut(*c.get_unchecked(j) as usize) += d;
                }
            }
            drho[a] += total([sum, _mm256_setzero_pd()]);
        }
    }

    /// Continuity, f32 pair arithmetic, f64 sums.
    #[target_feature(enable = "avx2")]
    pub unsafe fn continuity_f32<const HW: bool>(
        k: &Kern,
        f: &Fields,
        rows: &Rows,
        drho: &mut [f64],
    ) {
        drho.fill(0.0);
        for a in 0..f.x.len() {
            let (ua, va) = (_mm256_set1_ps(f.u_f32[a]), _mm256_set1_ps(f.v_f32[a]));
            let ma = _mm256_set1_pd(f.m[a]);
            let mut sum = [_mm256_setzero_pd(); 2];
            for c in rows.b[rows.start[a]..rows.start[a + 1]].chunks_exact(W) {
                let (rx, ry) = r_ab::<HW>(f, a, c);
                let (rx, ry) = (to_f32(rx[0], rx[1]), to_f32(ry[0], ry[1]));
                let r2 = _mm256_add_ps(_mm256_mul_ps(rx, rx), _mm256_mul_ps(ry, ry));
                let g = grad_factor_f32(k, r2);
                let ux = _mm256_sub_ps(ua, gather8::<HW>(&f.u_f32, c));
                let uy = _mm256_sub_ps(va, gather8::<HW>(&f.v_f32, c));
                let dot = _mm256_add_ps(_mm256_mul_ps(ux, rx), _mm256_mul_ps(uy, ry));
                let ug = to_f64(_mm256_mul_ps(dot, g));
                let mut share = [_mm256_setzero_pd(); 2];
                for h in 0..2 {
                    sum[h] = _mm256_add_pd(sum[h], _mm256_mul_pd(gather4::<HW>(&f.m, c, h), ug[h]));
                    share[h] = _mm256_mul_pd(ug[h], ma);
                }
                scatter_add(drho, c, share);
            }
            drho[a] += total(sum);
        }
    }

    /// Momentum (pressure and Morris viscosity), f64 pair arithmetic.
    #[target_feature(enable = "avx2")]
    pub unsafe fn momentum_f64<const HW: bool>(
        k: &Kern,
        f: &Fields,
        rows: &Rows,
        ax: &mut [f64],
        ay: &mut [f64],
    ) {
        ax.fill(0.0);
        ay.fill(0.0);
        let one = _mm256_set1_pd(1.0);
        for a in 0..f.x.len() {
            let (ua, va) = (_mm256_set1_pd(f.u[a]), _mm256_set1_pd(f.v[a]));
            let (ma, pa, vola) = (
                _mm256_set1_pd(f.m[a]),
                _mm256_set1_pd(f.p_rho2[a]),
                _mm256_set1_pd(f.vol[a]),
            );
            let inv_rho_a = _mm256_set1_pd(1.0 / f.rho[a]);
            let (mut sx, mut sy) = ([_mm256_setzero_pd(); 2], [_mm256_setzero_pd(); 2]);
            for c in rows.b[rows.start[a]..rows.start[a + 1]].chunks_exact(W) {
                let (rx, ry) = r_ab::<HW>(f, a, c);
                let g = grad_factor_f64(k, rx, ry);
                let (mut bx, mut by) = ([_mm256_setzero_pd(); 2], [_mm256_setzero_pd(); 2]);
                for h in 0..2 {
                    let (gx, gy) = (_mm256_mul_pd(rx[h], g[h]), _mm256_mul_pd(ry[h], g[h]));
                    let r2 =
                        _mm256_add_pd(_mm256_mul_pd(rx[h], rx[h]), _mm256_mul_pd(ry[h], ry[h]));
                    let inv = _mm256_div_pd(one, _mm256_add_pd(r2, _mm256_set1_pd(k.eta2)));
                    let ux = _mm256_sub_pd(ua, gather4::<HW>(&f.u, c, h));
                    let uy = _mm256_sub_pd(va, gather4::<HW>(&f.v, c, h));
                    // Pressure: -m_b (pa + pb) grad W for a, m_a (pa + pb) grad W for b.
                    let pp = _mm256_add_pd(pa, gather4::<HW>(&f.p_rho2, c, h));
                    let fa = _mm256_mul_pd(
                        _mm256_sub_pd(_mm256_setzero_pd(), gather4::<HW>(&f.m, c, h)),
                        pp,
                    );
                    let fb = _mm256_mul_pd(ma, pp);
                    // Viscosity: 2 mu (r . grad W) / (r^2 + eta^2) times V_b / rho_a
                    // (a) and -V_a / rho_b (b), times u_ab.
                    let common = _mm256_mul_pd(
                        _mm256_mul_pd(_mm256_set1_pd(k.two_mu), _mm256_mul_pd(r2, g[h])),
                        inv,
                    );
                    let va_ = _mm256_mul_pd(
                        _mm256_mul_pd(common, gather4::<HW>(&f.vol, c, h)),
                        inv_rho_a,
                    );
                    let vb_ = _mm256_div_pd(
                        _mm256_sub_pd(_mm256_setzero_pd(), _mm256_mul_pd(common, vola)),
                        gather4::<HW>(&f.rho, c, h),
                    );
                    sx[h] = _mm256_add_pd(
                        sx[h],
                        _mm256_add_pd(_mm256_mul_pd(gx, fa), _mm256_mul_pd(ux, va_)),
                    );
                    sy[h] = _mm256_add_pd(
                        sy[h],
                        _mm256_add_pd(_mm256_mul_pd(gy, fa), _mm256_mul_pd(uy, va_)),
                    );
                    bx[h] = _mm256_add_pd(_mm256_mul_pd(gx, fb), _mm256_mul_pd(ux, vb_));
                    by[h] = _mm256_add_pd(_mm256_mul_pd(gy, fb), _mm256_mul_pd(uy, vb_));
                }
                scatter_add(ax, c, bx);
                scatter_add(ay, c, by);
            }
            ax[a] += total(sx);
            ay[a] += total(sy);
        }
    }

    /// Momentum, f32 pair arithmetic, f64 sums.
    #[target_feature(enable = "avx2")]
    pub unsafe fn momentum_f32<const HW: bool>(
        k: &Kern,
        f: &Fields,
        rows: &Rows,
        ax: &mut [f64],
        ay: &mut [f64],
    ) {
        ax.fill(0.0);
        ay.fill(0.0);
        let one = _mm256_set1_ps(1.0);
        let zero = _mm256_setzero_ps();
        for a in 0..f.x.len() {
            let (ua, va) = (_mm256_set1_ps(f.u_f32[a]), _mm256_set1_ps(f.v_f32[a]));
            let (ma, pa, vola) = (
                _mm256_set1_ps(f.m_f32[a]),
                _mm256_set1_ps(f.p_rho2_f32[a]),
                _mm256_set1_ps(f.vol_f32[a]),
            );
            let inv_rho_a = _mm256_set1_ps((1.0 / f.rho[a]) as f32);
            let (mut sx, mut sy) = ([_mm256_setzero_pd(); 2], [_mm256_setzero_pd(); 2]);
            for c in rows.b[rows.start[a]..rows.start[a + 1]].chunks_exact(W) {
                let (rx, ry) = r_ab::<HW>(f, a, c);
                let (rx, ry) = (to_f32(rx[0], rx[1]), to_f32(ry[0], ry[1]));
                let r2 = _mm256_add_ps(_mm256_mul_ps(rx, rx), _mm256_mul_ps(ry, ry));
                let g = grad_factor_f32(k, r2);
                let (gx, gy) = (_mm256_mul_ps(rx, g), _mm256_mul_ps(ry, g));
                let inv = _mm256_div_ps(one, _mm256_add_ps(r2, _mm256_set1_ps(k.eta2 as f32)));
                let ux = _mm256_sub_ps(ua, gather8::<HW>(&f.u_f32, c));
                let uy = _mm256_sub_ps(va, gather8::<HW>(&f.v_f32, c));
                let pp = _mm256_add_ps(pa, gather8::<HW>(&f.p_rho2_f32, c));
                let fa = _mm256_mul_ps(_mm256_sub_ps(zero, gather8::<HW>(&f.m_f32, c)), pp);
                let fb = _mm256_mul_ps(ma, pp);
                let common = _mm256_mul_ps(
                    _mm256_mul_ps(_mm256_set1_ps(k.two_mu as f32), _mm256_mul_ps(r2, g)),
                    inv,
                );
                let va_ = _mm256_mul_ps(
                    _mm256_mul_ps(common, gather8::<HW>(&f.vol_f32, c)),
                    inv_rho_a,
                );
                let vb_ = _mm256_div_ps(
                    _mm256_sub_ps(zero, _mm256_mul_ps(common, vola)),
                    gather8::<HW>(&f.rho_f32, c),
                );
                let dax = to_f64(_mm256_add_ps(_mm256_mul_ps(gx, fa), _mm256_mul_ps(ux, va_)));
                let day = to_f64(_mm256_add_ps(_mm256_mul_ps(gy, fa), _mm256_mul_ps(uy, va_)));
                for h in 0..2 {
                    sx[h] = _mm256_add_pd(sx[h], dax[h]);
                    sy[h] = _mm256_add_pd(sy[h], day[h]);
                }
                scatter_add(
                    ax,
                    c,
                    to_f64(_mm256_add_ps(_mm256_mul_ps(gx, fb), _mm256_mul_ps(ux, vb_))),
                );
                scatter_add(
                    ay,
                    c,
                    to_f64(_mm256_add_ps(_mm256_mul_ps(gy, fb), _mm256_mul_ps(uy, vb_))),
                );
            }
            ax[a] += total(sx);
            ay[a] += total(sy);
        }
    }
}

#[cfg(target_arch = "x86_64")]
fn single(c: &mut Criterion) {
    use splashdown::particles::Kind;
    use twins::*;
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("single: this CPU has no AVX2; nothing to measure");
        return;
    }
    let mut group = common::one_core_group(c, "single");
    let one = common::one_thread();
    for target in [40_000, 160_000] {
        let (mut ps, list, mut pl) = common::setup_each_pair_once(target);
        // Densities off rho0 by up to 1 %, so that the pressure term is
        // far from zero.
        for ((rho, kind), x) in ps.rho.iter_mut().zip(&ps.kind).zip(&ps.pos) {
            if *kind == Kind::Fluid {
                *rho *= 1.0 + 0.01 * (11.0 * x.x + 3.0 * x.y).sin();
            }
        }
        // The checks compare the fluid particles' rates: the pipeline
        // leaves the walls' accelerations out.
        let n = ps.len();
        one.install(|| pl.continuity(&mut ps, &list));
        one.install(|| pl.momentum(&mut ps, &list));
        let (drho_ref, acc_ref) = (ps.drho.clone(), ps.acc.clone());
        let fields = Fields::new(&ps, &ps.p);
        let rows = Rows::new(&list, n);

        let kern = Kern::new(pl.h, pl.mu);
        let fluid: Vec<usize> = (0..n).filter(|&i| ps.kind[i] == Kind::Fluid).collect();
        let gravity = pl.gravity;
        let scale =
            |v: &dyn Fn(usize) -> f64| fluid.iter().map(|&i| v(i).abs()).fold(0.0, f64::max);
        let (mut drho, mut ax) = (vec![0.0; n], vec![0.0; n]);
        type Pass = unsafe fn(&Kern, &Fields, &Rows, &mut [f64], &mut [f64]);
        // The twins as (name, check's tolerance, pass), the continuity
        // twins writing d rho/dt into the first array. (Each is called
        // only on this CPU, which has AVX2: checked above.)
        let twins: [(&str, f64, Pass); 9] = [
            ("continuity_f64", 1e-12, |k, f, r, d, _| unsafe {
                continuity_f64::<false>(k, f, r, d)
            }),
            ("continuity_f32", 1e-2, |k, f, r, d, _| unsafe {
                continuity_f32::<false>(k, f, r, d)
            }),
            ("continuity_f64_gather", 1e-12, |k, f, r, d, _| unsafe {
                continuity_f64::<true>(k, f, r, d)
            }),
            ("continuity_f32_gather", 1e-2, |k, f, r, d, _| unsafe {
                continuity_f32::<true>(k, f, r, d)
            }),
            ("continuity_f64_w4", 1e-12, |k, f, r, d, _| unsafe {
                continuity_f64_w4(k, f, r, d)
            }),
            ("momentum_f64", 1e-12, momentum_f64::<false>),
            ("momentum_f32", 1e-2, momentum_f32::<false>),
            ("momentum_f64_gather", 1e-12, momentum_f64::<true>),
            ("momentum_f32_gather", 1e-2, momentum_f32::<true>),
        ];
        for (name, tol, pass) in twins {
            // SAFETY: this CPU has AVX2 (checked above).
            unsafe { pass(&kern, &fields, &rows, &mut drho, &mut ax) };
            let worst = if name.starts_with("continuity") {
                scale(&|i| drho[i] - drho_ref[i]) / scale(&|i| drho_ref[i])
            } else {
                // The momentum twins write du/dt's x into the first array,
                // its y into the second.
                scale(&|i| drho[i] + gravity.x - acc_ref[i].x)
                    .max(scale(&|i| ax[i] + gravity.y - acc_ref[i].y))
                    / scale(&|i| acc_ref[i].norm())
            };
            eprintln!(
                "single: {n} particles, {:.1} pairs per particle, {name}: within {worst:.1e} of the pipeline's rate (of the largest fluid rate)",
                list.pairs() as f64 / n as f64
            );
            assert!(worst <= tol, "{name} off the pipeline's rate");
        }
        // This machine's speed moves by a third within seconds: the twins
        // and the pipeline's two passes interleaved, 30 rounds, the
        // fastest of each, all on the one thread of `one`.
        let mut best = [f64::INFINITY; 11];
        let ms = |start: std::time::Instant| start.elapsed().as_secs_f64() * 1e3;
        one.install(|| {
            for _ in 0..30 {
                for (t, (_, _, pass)) in best.iter_mut().zip(&twins) {
                    let start = std::time::Instant::now();
                    // SAFETY: this CPU has AVX2 (checked above).
                    unsafe { pass(&kern, &fields, &rows, &mut drho, &mut ax) };
                    *t = t.min(ms(start));
                }
                let start = std::time::Instant::now();
                pl.continuity(&mut ps, &list);
                best[9] = best[9].min(ms(start));
                let start = std::time::Instant::now();
                pl.momentum(&mut ps, &list);
                best[10] = best[10].min(ms(start));
            }
        });
        let names = twins.map(|t| t.0);
        for (t, name) in best.iter().zip(
            names
                .iter()
                .chain(&["continuity_pipeline", "momentum_pipeline"]),
        ) {
            eprintln!("single: {n} particles, fastest of 30 interleaved rounds: {name} {t:.2} ms");
        }
        group.throughput(Throughput::Elements(list.pairs() as u64));
        group.bench_function(BenchmarkId::new("continuity_pipeline", n), |b| {
            b.iter(|| one.install(|| pl.continuity(&mut ps, &list)))
        });
        group.bench_function(BenchmarkId::new("momentum_pipeline", n), |b| {
            b.iter(|| one.install(|| pl.momentum(&mut ps, &list)))
        });
        for (name, _, pass) in twins {
            group.bench_function(BenchmarkId::new(name, n), |b| {
                // SAFETY: this CPU has AVX2 (checked above).
                b.iter(|| {
                    one.install(|| unsafe { pass(&kern, &fields, &rows, &mut drho, &mut ax) })
                })
            });
        }
    }
    group.finish();
}

#[cfg(not(target_arch = "x86_64"))]
fn single(_c: &mut Criterion) {
    eprintln!("single: AVX2 twins are x86-64 only; nothing to measure");
}

criterion_group!(benches, single);
criterion_main!(benches);
