//! Kernels: normalisation (continuum and on a lattice), the derivative, and
//! the gradient's consistency on a lattice.

use splashdown::dim::Vector;
use splashdown::kernel::{CubicSpline, Gaussian, Kernel, QuinticSpline, WendlandC2};

/// 2 pi int_0^R W(r) r dr by Simpson's rule.
fn radial_integral<K: Kernel>(k: &K) -> f64 {
    let n = 20_000;
    let r_max = k.support();
    let dr = r_max / n as f64;
    let f = |r: f64| 2.0 * std::f64::consts::PI * r * k.w(r);
    let mut s = f(0.0) + f(r_max - 1e-15);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(i as f64 * dr);
    }
    s * dr / 3.0
}

/// Lattice points of spacing dx around the origin, within the support.
fn lattice<K: Kernel>(k: &K, dx: f64) -> Vec<Vector> {
    let n = (k.support() / dx).ceil() as i64 + 1;
    let mut pts = Vec::new();
    for i in -n..=n {
        for j in -n..=n {
            pts.push(Vector::new(i as f64 * dx, j as f64 * dx));
        }
    }
    pts
}

fn kernels(h: f64) -> (Gaussian, WendlandC2, CubicSpline) {
    (Gaussian::new(h), WendlandC2::new(h), CubicSpline::new(h))
}

#[test]
fn continuum_normalisation() {
    let (g, w, c) = kernels(0.37);
    // The Gaussian of eq. 14 cut at 3h keeps 1 - e^-9 of its mass.
    let expected_gaussian = 1.0 - (-9.0f64).exp();
    assert!((radial_integral(&g) - expected_gaussian).abs() < 1e-9);
    assert!((radial_integral(&w) - 1.0).abs() < 1e-9);
    assert!((radial_integral(&c) - 1.0).abs() < 1e-9);
    assert!((radial_integral(&QuinticSpline::new(0.37)) - 1.0).abs() < 1e-9);
}

#[test]
fn lattice_normalisation() {
    // sum_b dx^2 W(r_ab) at h = 1.2 dx (the default). Tolerances: the
    // Gaussian's lattice sum converges spectrally (its error is dominated by
    // the e^-9 cut); the compact kernels' sums are off by their known
    // discretisation error at this h/dx.
    let dx = 0.01;
    let (g, w, c) = kernels(1.2 * dx);
    let sum = |k: &dyn Fn(f64) -> f64, pts: &[Vector]| -> f64 {
        pts.iter().map(|x| dx * dx * k(x.norm())).sum()
    };
    let sg = sum(&|r| g.w(r), &lattice(&g, dx));
    let sw = sum(&|r| w.w(r), &lattice(&w, dx));
    let sc = sum(&|r| c.w(r), &lattice(&c, dx));
    assert!((sg - 1.0).abs() < 3e-4, "gaussian lattice sum {sg}");
    assert!((sw - 1.0).abs() < 2e-2, "wendland lattice sum {sw}");
    assert!((sc - 1.0).abs() < 2e-2, "cubic spline lattice sum {sc}");
    // The quintic spline at h = dx (its usual ratio, support 3 dx): 6e-5 off.
    let q = QuinticSpline::new(dx);
    let sq = sum(&|r| q.w(r), &lattice(&q, dx));
    assert!((sq - 1.0).abs() < 2e-4, "quintic spline lattice sum {sq}");
}

#[test]
fn derivative_matches_finite_difference() {
    let h = 0.02;
    let (g, w, c) = kernels(h);
    let q = QuinticSpline::new(h);
    let ks: [&dyn Fn(f64) -> (f64, f64); 4] = [
        &|r| (g.w(r), g.dw_dr(r)),
        &|r| (w.w(r), w.dw_dr(r)),
        &|r| (c.w(r), c.dw_dr(r)),
        &|r| (q.w(r), q.dw_dr(r)),
    ];
    for k in ks {
        for i in 1..59 {
            let r = i as f64 * h / 20.0; // up to 2.95 h, inside every support but the cut
            if (r - h).abs() < 1e-3 * h || (r - 2.0 * h).abs() < 0.06 * h {
                continue; // the splines' and compact kernels' joints
            }
            let e = 1e-7 * h;
            let fd = (k(r + e).0 - k(r - e).0) / (2.0 * e);
            let scale = k(0.0).0 / h;
            assert!(
                (fd - k(r).1).abs() < 1e-6 * scale,
                "r = {r}: dW/dr {} vs finite difference {fd}",
                k(r).1
            );
        }
        assert_eq!(k(0.0).1, 0.0);
    }
}

#[test]
fn squared_distance_form_equals_the_radial_form() {
    let h = 0.013;
    let (g, w, c) = kernels(h);
    let q = QuinticSpline::new(h);
    for i in 0..400 {
        let r = i as f64 * 3.2 * h / 400.0;
        for (a, b) in [
            (g.grad_factor(r), g.grad_factor_sq(r * r)),
            (w.grad_factor(r), w.grad_factor_sq(r * r)),
            (c.grad_factor(r), c.grad_factor_sq(r * r)),
            (q.grad_factor(r), q.grad_factor_sq(r * r)),
        ] {
            assert!(
                (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                "r = {r}: {a} vs {b}"
            );
        }
    }
}

/// sum_b V_b grad_a W_ab = 0 and sum_b V_b (x_b - x_a) (x) grad_a W_ab = I
/// at an interior lattice point: the SPH gradient of a constant vanishes
/// and that of a linear field is exact.
#[test]
fn gradient_consistency_on_a_lattice() {
    let dx = 0.01;
    let (g, w, c) = kernels(1.2 * dx);
    let check = |grad: &dyn Fn(&Vector) -> Vector, pts: &[Vector], expected: f64, tol: f64| {
        let mut zeroth = Vector::zeros();
        let mut first = nalgebra::Matrix2::<f64>::zeros();
        for x_b in pts {
            let r_ab = -x_b; // particle a at the origin
            let gw = grad(&r_ab);
            zeroth += gw * dx * dx;
            first += (x_b * gw.transpose()) * dx * dx;
        }
        assert!(zeroth.norm() < 1e-12 / dx, "sum of gradients {zeroth}");
        let err = (first - nalgebra::Matrix2::identity() * expected)
            .abs()
            .max();
        assert!(err < tol, "first-moment matrix {first}");
    };
    // The Gaussian cut at R = 3h loses the boundary term pi R^2 W(R) = 9 e^-9
    // besides its tail e^-9: its continuum first moment is 1 - 10 e^-9. The
    // lattice samples the jump at the cut, which leaves about 1e-3.
    let cut = 1.0 - 10.0 * (-9.0f64).exp();
    check(
        &|r| r * g.grad_factor(r.norm()),
        &lattice(&g, dx),
        cut,
        1.5e-3,
    );
    // The compact kernels carry a lattice error that falls fast with h/dx
    // (Wendland C2 is 3.6 % off at h = 1.2 dx, which is why it is used at
    // larger h/dx); at h = 2 dx both are within 0.2 %.
    check(
        &|r| r * w.grad_factor(r.norm()),
        &lattice(&w, dx),
        1.0,
        4e-2,
    );
    check(
        &|r| r * c.grad_factor(r.norm()),
        &lattice(&c, dx),
        1.0,
        4e-2,
    );
    // The quintic spline at its usual h = dx: 8e-4 off.
    let q = QuinticSpline::new(dx);
    check(
        &|r| r * q.grad_factor(r.norm()),
        &lattice(&q, dx),
        1.0,
        2e-3,
    );
    let (_, w2, c2) = kernels(2.0 * dx);
    check(
        &|r| r * w2.grad_factor(r.norm()),
        &lattice(&w2, dx),
        1.0,
        2e-3,
    );
    check(
        &|r| r * c2.grad_factor(r.norm()),
        &lattice(&c2, dx),
        1.0,
        2e-3,
    );
}

/// The inlined exp of the Gaussian agrees with the C library's to within
/// two units in the last place over the range the kernel uses (and far
/// beyond it), and is exact at 0.
#[test]
fn inlined_exp_matches_the_library_to_round_off() {
    use splashdown::kernel::exp;
    assert_eq!(exp(0.0), 1.0);
    let mut worst: f64 = 0.0;
    let n = 200_000;
    for i in 0..=n {
        let x = -700.0 + 1400.0 * i as f64 / n as f64;
        let (mine, libm) = (exp(x), x.exp());
        let ulp = libm * f64::EPSILON;
        worst = worst.max(((mine - libm) / ulp).abs());
    }
    // Densely where the kernel lives: q^2 in [0, 12].
    for i in 0..=n {
        let x = -12.0 * i as f64 / n as f64;
        let (mine, libm) = (exp(x), x.exp());
        worst = worst.max(((mine - libm) / (libm * f64::EPSILON)).abs());
    }
    assert!(worst <= 2.0, "worst error {worst} ulp");
    // Far below the range: small and finite, never NaN or negative.
    assert!(exp(-1e6) >= 0.0 && exp(-1e6) < 1e-300);
}
