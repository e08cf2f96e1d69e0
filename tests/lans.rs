//! The LANS-alpha terms (method.md §2) and the stabilisers, pass by pass:
//! the filter (eq. 15) on fields it must reproduce, the extra term (eq. 17)
//! where it must vanish, the momentum pass against a direct evaluation of
//! eqs. 7 and 17, and the stabilisers' defining properties.

mod common;

use common::Lcg;
use splashdown::dim::Vector;
use splashdown::kernel::{Gaussian, Kernel};
use splashdown::neighbours::Neighbours;
use splashdown::particles::Kind;
use splashdown::scene::load_source;
use splashdown::simulation::Simulation;

const DX: f64 = 0.02;
const H: f64 = 1.2 * DX;
const SIDE: f64 = 1.0;

/// A square of still water, SIDE x SIDE at spacing DX, without walls, with
/// the given model lines. Gravity off unless `extra` sets it.
fn square(extra: &str) -> Simulation {
    let source = format!(
        r#"
        spacing({DX});
        kernel("gaussian", 1.2);
        density(1000.0);
        sound_speed(10.0);
        viscosity(0.05);
        gravity(0.0, 0.0);
        fluid_block(0.0, 0.0, {SIDE}, {SIDE});
        run_until(1.0);
        {extra}
        "#
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("square.rhai");
    std::fs::write(&path, &source).unwrap();
    let scene = load_source(&source, &path, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
    Simulation::new(&scene).unwrap_or_else(|e| panic!("{e}"))
}

/// Distance from the square's nearest edge.
fn depth(x: &Vector) -> f64 {
    x.x.min(x.y).min(SIDE - x.x).min(SIDE - x.y)
}

/// Sets every particle's velocity (both the end-of-step and the half-step
/// one that the passes read) from a field.
fn set_velocity(sim: &mut Simulation, field: impl Fn(&Vector) -> Vector) {
    let ps = &mut sim.particles;
    for i in 0..ps.len() {
        let u = field(&ps.pos[i]);
        ps.vel[i] = u;
        ps.vel_half[i] = u;
    }
}

fn linear(x: &Vector) -> Vector {
    Vector::new(0.5 + 2.0 * x.x - 1.0 * x.y, -1.0 + 0.3 * x.x + 1.5 * x.y)
}

/// Eq. 15 on a lattice, in the interior (the kernel support full). With
/// Shepard normalisation the filter reproduces a uniform and a linear
/// field to round-off (the lattice's symmetry cancels the first moment).
/// As written, it returns the field times its sum of weights
/// sum_b V_b W_ab, again to round-off for a linear field; that sum falls
/// short of one by the Gaussian's cut at 3h, of the order of e^-9 = 1.2e-4.
/// At the free surface eq. 15 as written loses a large part of the
/// velocity (the support is half empty); Shepard restores a uniform field.
#[test]
fn the_filter_reproduces_uniform_and_linear_fields_in_the_interior() {
    let uniform = |_: &Vector| Vector::new(1.3, -0.7);
    let interior = |sim: &Simulation| -> Vec<usize> {
        let ps = &sim.particles;
        (0..ps.len())
            .filter(|&i| depth(&ps.pos[i]) > 3.0 * H)
            .collect()
    };
    let filtered = |sim: &mut Simulation, field: &dyn Fn(&Vector) -> Vector| {
        set_velocity(sim, field);
        sim.pipeline.filter(&sim.particles, &sim.neighbours);
        sim.pipeline.ubar.clone()
    };

    let mut sim = square(r#"model("lans", #{ shepard: true });"#);
    let inner = interior(&sim);
    assert!(inner.len() > 1500);
    for (name, field) in [
        ("uniform", &uniform as &dyn Fn(&Vector) -> Vector),
        ("linear", &linear),
    ] {
        let ubar = filtered(&mut sim, field);
        let worst = inner
            .iter()
            .map(|&i| {
                let u = field(&sim.particles.pos[i]);
                (ubar[i] - u).norm() / u.norm()
            })
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-12,
            "Shepard, {name} field: relative error {worst:.3e}"
        );
    }
    let ubar = filtered(&mut sim, &uniform);
    let ps = &sim.particles;
    for i in (0..ps.len()).filter(|&i| depth(&ps.pos[i]) < DX) {
        let e = (ubar[i] - uniform(&ps.pos[i])).norm();
        assert!(e < 1e-12, "Shepard at the surface: error {e:.3e} m/s");
    }

    let mut sim = square(r#"model("lans");"#);
    let weight = filtered(&mut sim, &|_| Vector::new(1.0, 0.0));
    let tail = (-9.0f64).exp();
    for &i in &inner {
        let deficit = 1.0 - weight[i].x;
        assert!(
            deficit > 0.5 * tail && deficit < 3.0 * tail,
            "eq. 15: 1 - sum V W = {deficit:.3e} (e^-9 = {tail:.3e})"
        );
    }
    let ubar = filtered(&mut sim, &linear);
    let worst = inner
        .iter()
        .map(|&i| {
            let u = linear(&sim.particles.pos[i]);
            (ubar[i] - u * weight[i].x).norm() / u.norm()
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "eq. 15, linear field: {worst:.3e}");
    let ubar = filtered(&mut sim, &uniform);
    let ps = &sim.particles;
    let edge = (0..ps.len())
        .filter(|&i| depth(&ps.pos[i]) < DX)
        .map(|i| ubar[i].norm() / uniform(&ps.pos[i]).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(
        edge < 0.75,
        "eq. 15 at the surface keeps {edge} of the speed"
    );
}

/// Eq. 17 for a uniform velocity field in water at rest density (no
/// pressure, no shear, no gravity: the acceleration is the LANS term
/// alone). The difference form vanishes everywhere, free surface included,
/// when ubar is uniform (Shepard); the paper form vanishes in the interior
/// only, and at the surface is of order |u|^2 / h.
#[test]
fn the_lans_term_of_a_uniform_field_vanishes_where_it_should() {
    let u = Vector::new(1.3, -0.7);
    let scale = u.norm_squared() / H;

    let mut sim = square(r#"model("lans", #{ form: "difference", shepard: true });"#);
    set_velocity(&mut sim, |_| u);
    sim.pipeline.filter(&sim.particles, &sim.neighbours);
    sim.pipeline.momentum(&mut sim.particles, &sim.neighbours);
    let worst = sim
        .particles
        .acc
        .iter()
        .map(|a| a.norm())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-10 * scale,
        "difference form: |acc| up to {worst:.3e} m/s^2 (u^2/h = {scale:.3})"
    );

    let mut sim = square(r#"model("lans", #{ form: "paper" });"#);
    set_velocity(&mut sim, |_| u);
    sim.pipeline.filter(&sim.particles, &sim.neighbours);
    sim.pipeline.momentum(&mut sim.particles, &sim.neighbours);
    let ps = &sim.particles;
    let (mut inner, mut surface) = (0.0_f64, 0.0_f64);
    for i in 0..ps.len() {
        let d = depth(&ps.pos[i]);
        if d > 6.0 * H {
            inner = inner.max(ps.acc[i].norm());
        } else if d < DX {
            surface = surface.max(ps.acc[i].norm());
        }
    }
    assert!(
        inner < 1e-10 * scale,
        "paper form in the interior: {inner:.3e}"
    );
    assert!(
        surface > 0.1 * scale,
        "paper form at the surface: {surface:.3e} (u^2/h = {scale:.3})"
    );
}

/// A disordered state: positions off the lattice, densities off rho0,
/// random velocities. The neighbour list is rebuilt for the new positions.
fn disorder(sim: &mut Simulation, seed: u64) {
    let mut rng = Lcg(seed);
    let ps = &mut sim.particles;
    for i in 0..ps.len() {
        ps.pos[i] += Vector::new(rng.symmetric(), rng.symmetric()) * (0.2 * DX);
        ps.rho[i] *= 1.0 + 0.01 * rng.symmetric();
        let u = Vector::new(rng.symmetric(), rng.symmetric());
        ps.vel[i] = u;
        ps.vel_half[i] = u;
    }
    let (list, _) = Neighbours::build(ps, sim.pipeline.support());
    sim.neighbours = list;
}

/// Eqs. 7 and 17 summed directly over every pair within the support, with
/// the radial form of the kernel gradient (the passes use the r^2 form).
fn direct(sim: &Simulation, lans: Option<(bool, bool)>) -> Vec<Vector> {
    let ps = &sim.particles;
    let pl = &sim.pipeline;
    let k = Gaussian::new(pl.h);
    let n = ps.len();
    let p = |i: usize| pl.c * pl.c * (ps.rho[i] - pl.rho0);
    let volume = |i: usize| ps.mass[i] / ps.rho[i];
    let pairs = |a: usize| {
        (0..n).filter_map(move |b| {
            let r_ab = ps.pos[a] - ps.pos[b];
            let r = r_ab.norm();
            (r < k.support()).then_some((b, r_ab, r))
        })
    };
    // Eq. 15, with or without Shepard.
    let ubar: Vec<Vector> = match lans {
        None => Vec::new(),
        Some((_, shepard)) => (0..n)
            .map(|a| {
                let (mut s, mut w) = (Vector::zeros(), 0.0);
                for (b, _, r) in pairs(a) {
                    s += ps.vel_half[b] * (volume(b) * k.w(r));
                    w += volume(b) * k.w(r);
                }
                if shepard {
                    s / w
                } else {
                    s
                }
            })
            .collect(),
    };
    (0..n)
        .map(|a| {
            if ps.kind[a] != Kind::Fluid {
                return Vector::zeros();
            }
            let u_a = ps.vel_half[a];
            let mut acc = pl.gravity;
            for (b, r_ab, r) in pairs(a) {
                let grad = r_ab * k.grad_factor(r);
                let m_b = ps.mass[b];
                let (rho_a, rho_b) = (ps.rho[a], ps.rho[b]);
                acc -= grad * (m_b * (p(a) / (rho_a * rho_a) + p(b) / (rho_b * rho_b)));
                acc += (u_a - ps.vel_half[b])
                    * (2.0 * pl.mu * m_b * r_ab.dot(&grad)
                        / (rho_a * rho_b * (r * r + 0.01 * pl.h * pl.h)));
                if let Some((difference, _)) = lans {
                    let f = |ub: &Vector| 0.5 * ub.norm_squared() - u_a.dot(ub);
                    let own = if difference { f(&ubar[a]) } else { 0.0 };
                    acc += grad * (volume(b) * (f(&ubar[b]) - own));
                }
            }
            acc
        })
        .collect()
}

fn worst_relative(sim: &Simulation, expected: &[Vector]) -> f64 {
    let ps = &sim.particles;
    let scale = expected.iter().map(|a| a.norm()).fold(0.0, f64::max);
    (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Fluid)
        .map(|i| (ps.acc[i] - expected[i]).norm() / scale)
        .fold(0.0, f64::max)
}

/// The momentum pass against eq. 7 (NS: the LANS term off) and against
/// eq. 7 + eq. 17 (each form, with and without Shepard), evaluated
/// directly on a disordered state.
#[test]
fn the_momentum_pass_is_eq_7_and_with_lans_eq_7_plus_eq_17() {
    let cases = [
        (r#"model("ns");"#, None),
        (r#"model("lans");"#, Some((false, false))),
        (
            r#"model("lans", #{ form: "difference" });"#,
            Some((true, false)),
        ),
        (
            r#"model("lans", #{ form: "difference", shepard: true });"#,
            Some((true, true)),
        ),
    ];
    for (model, lans) in cases {
        let mut sim = square(model);
        disorder(&mut sim, 7);
        sim.pipeline.filter(&sim.particles, &sim.neighbours);
        sim.pipeline.momentum(&mut sim.particles, &sim.neighbours);
        let expected = direct(&sim, lans);
        let err = worst_relative(&sim, &expected);
        assert!(
            err < 1e-10,
            "{model}: the pass differs from the direct sum by {err:.3e} of the largest acceleration"
        );
    }
}

/// The NS model runs no filter and keeps no filtered field.
#[test]
fn ns_runs_no_filter_pass() {
    let mut sim = square(r#"model("ns");"#);
    sim.step(1e-4).unwrap();
    assert!(sim.pipeline.ubar.is_empty() && sim.pipeline.state.drift_correction.is_empty());
    assert_eq!(sim.timings.filter, std::time::Duration::ZERO);
    assert!(!sim.pipeline.terms().iter().any(|t| t.starts_with("lans")));
}

/// Delta-SPH on still water in hydrostatic balance: Fourtakas et al.'s
/// term diffuses only the dynamic density, so it is zero to round-off;
/// Molteni & Colagrossi's diffuses the stratification itself where the
/// support is cut (surface and bottom).
#[test]
fn fourtakas_diffusion_leaves_hydrostatic_water_alone_molteni_does_not() {
    let rate = |scheme: &str| {
        let mut sim = square(&format!(
            r#"gravity(0.0, -9.81); density_diffusion("{scheme}", 0.1);"#
        ));
        sim.pipeline.continuity(&mut sim.particles, &sim.neighbours);
        sim.particles
            .drho
            .iter()
            .map(|d| d.abs())
            .fold(0.0, f64::max)
    };
    let (fourtakas, molteni) = (rate("fourtakas"), rate("molteni"));
    // delta h c times the hydrostatic density step rho0 g h / c^2 over h^2:
    // delta rho0 g / c.
    let scale = 0.1 * 1000.0 * 9.81 / 10.0;
    eprintln!("molteni {molteni:.3e}, fourtakas {fourtakas:.3e}, scale {scale:.3e}");
    assert!(
        molteni > 0.05 * scale,
        "molteni: {molteni:.3e} (scale {scale:.3e})"
    );
    assert!(
        fourtakas < 1e-9 * scale,
        "fourtakas: {fourtakas:.3e} (scale {scale:.3e})"
    );
}

/// Monaghan's artificial viscosity is a pairwise, antisymmetric force: it
/// conserves the fluid's linear momentum, and it is zero between
/// separating particles (a uniform expansion leaves eq. 7 unchanged,
/// bit for bit).
#[test]
fn artificial_viscosity_conserves_momentum_and_acts_only_in_compression() {
    let accelerations = |model: &str, field: Option<fn(&Vector) -> Vector>| {
        let mut sim = square(&format!(r#"{model} viscosity(0.0);"#));
        match field {
            Some(f) => set_velocity(&mut sim, f),
            None => disorder(&mut sim, 11),
        }
        sim.pipeline.momentum(&mut sim.particles, &sim.neighbours);
        let ps = &sim.particles;
        (ps.acc.clone(), ps.mass.clone())
    };
    let (ns, mass) = accelerations("", None);
    let (av, _) = accelerations("artificial_viscosity(0.1);", None);
    let (mut total, mut size) = (Vector::zeros(), 0.0);
    for i in 0..ns.len() {
        let f = (av[i] - ns[i]) * mass[i];
        total += f;
        size += f.norm();
    }
    assert!(size > 0.0);
    assert!(
        total.norm() < 1e-12 * size,
        "net artificial-viscous force {:.3e} of {size:.3e}",
        total.norm()
    );
    let expansion = |x: &Vector| (x - Vector::new(0.5, 0.5)) * 0.8;
    let (ns, _) = accelerations("", Some(expansion));
    let (av, _) = accelerations("artificial_viscosity(0.1);", Some(expansion));
    assert_eq!(ns, av);
}

/// XSPH: no correction for a uniform field, and the correction carries no
/// net momentum (each pair's share is antisymmetric).
#[test]
fn xsph_corrects_nothing_in_uniform_flow_and_carries_no_momentum() {
    let mut sim = square("xsph(0.5);");
    set_velocity(&mut sim, |_| Vector::new(1.3, -0.7));
    sim.pipeline.filter(&sim.particles, &sim.neighbours);
    let worst = sim
        .pipeline
        .state
        .drift_correction
        .iter()
        .map(|d| d.norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-13, "uniform flow: correction {worst:.3e} m/s");

    disorder(&mut sim, 3);
    sim.pipeline.filter(&sim.particles, &sim.neighbours);
    let ps = &sim.particles;
    let (mut total, mut size) = (Vector::zeros(), 0.0);
    for (d, m) in sim.pipeline.state.drift_correction.iter().zip(&ps.mass) {
        total += d * *m;
        size += d.norm() * m;
    }
    assert!(size > 0.0);
    assert!(
        total.norm() < 1e-12 * size,
        "net {:.3e} of {size:.3e}",
        total.norm()
    );
}

/// The drift correction of every particle after a filter pass.
fn drift_correction(sim: &mut Simulation) -> Vec<Vector> {
    sim.pipeline.filter(&sim.particles, &sim.neighbours);
    sim.pipeline.state.drift_correction.clone()
}

/// Particle shifting (eq. 7.5) on the lattice in uniform flow: no particle
/// moves off its site where its support is full, nor in the surface row
/// (its shift, normal to the surface, is projected out; away from the
/// corners, where the lattice is not symmetric about the normal). (Between
/// the two, where the surface cuts less than 1.5 % of the support, a
/// particle is not treated as one of the surface, and the cut pulls it
/// outward a little.) A particle displaced from its site is sent back
/// towards it, along the displacement; at rest nothing shifts.
#[test]
fn shifting_keeps_a_lattice_and_restores_a_displaced_particle() {
    let u = Vector::new(1.3, -0.7);
    let mut sim = square("shifting(2.0);");
    set_velocity(&mut sim, |_| u);
    let du = drift_correction(&mut sim);
    let scale = 2.0 * u.norm(); // A |u|: the shift of a fully one-sided support
    let ps = &sim.particles;
    let corner = |x: &Vector| {
        let (ex, ey) = (x.x.min(SIDE - x.x), x.y.min(SIDE - x.y));
        ex < 4.0 * H && ey < 4.0 * H
    };
    let (mut full, mut surface) = (0.0f64, 0.0f64);
    for (x, du) in ps.pos.iter().zip(&du) {
        let (x, d) = (*x, du.norm());
        if depth(&x) > 3.0 * H {
            full = full.max(d);
        } else if depth(&x) < DX && !corner(&x) {
            surface = surface.max(d);
        }
    }
    assert!(
        full < 1e-10 * scale,
        "full support: a shift of {full:.3e} m/s"
    );
    assert!(
        surface < 1e-10 * scale,
        "surface row: a shift of {surface:.3e} m/s"
    );

    // One interior particle moved by 0.2 dx along x (the lattice's mirror
    // line through it keeps the shift along x too; the list's
    // build reorders the particles: it is found again by its position).
    let nearest = |ps: &splashdown::particles::Particles, x: Vector| {
        (0..ps.len())
            .min_by(|&i, &j| (ps.pos[i] - x).norm().total_cmp(&(ps.pos[j] - x).norm()))
            .unwrap()
    };
    let site = ps.pos[nearest(ps, Vector::new(0.5, 0.5))];
    let e = Vector::new(1.0, 0.0);
    let moved = site + e * (0.2 * DX);
    let i = nearest(&sim.particles, site);
    sim.particles.pos[i] = moved;
    let support = sim.pipeline.support();
    let (list, _) = Neighbours::build(&mut sim.particles, support);
    sim.neighbours = list;
    let centre = nearest(&sim.particles, moved);
    let du = drift_correction(&mut sim);
    let back = -du[centre].dot(&e);
    let aside = (du[centre] + e * back).norm();
    assert!(back > 0.01 * scale, "displaced: shift {:?}", du[centre]);
    assert!(aside < 1e-10 * scale, "displaced: {aside:.3e} m/s across");

    set_velocity(&mut sim, |_| Vector::zeros());
    let worst = drift_correction(&mut sim)
        .iter()
        .map(|d| d.norm())
        .fold(0.0, f64::max);
    assert_eq!(worst, 0.0, "at rest");
}

/// At a free surface, shifting keeps only the part along the surface: in
/// a disordered square, the top rows (within 2h of the surface and away
/// from the corners) shift sideways but not up or down, while the
/// interior shifts in both directions.
#[test]
fn shifting_moves_free_surface_particles_only_along_the_surface() {
    let mut sim = square("shifting(2.0);");
    disorder(&mut sim, 7);
    let du = drift_correction(&mut sim);
    let ps = &sim.particles;
    let (mut top, mut inner) = ((0.0f64, 0.0f64), (0.0f64, 0.0f64));
    for (&x, du) in ps.pos.iter().zip(&du) {
        let (d, n) = (du.x.abs(), du.y.abs());
        if SIDE - x.y < 0.75 * DX && x.x > 4.0 * H && x.x < SIDE - 4.0 * H {
            top = (top.0.max(d), top.1.max(n));
        } else if depth(&x) > 4.0 * H {
            inner = (inner.0.max(d), inner.1.max(n));
        }
    }
    assert!(top.0 > 0.0 && inner.0 > 0.0 && inner.1 > 0.0);
    assert!(
        top.1 < 0.2 * top.0,
        "the top row shifts {:.3e} m/s vertically against {:.3e} along",
        top.1,
        top.0
    );
}
