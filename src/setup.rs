//! From a scene to the initial particles: fluid blocks on a lattice in
//! hydrostatic balance, the tank's wall particles, and the bodies'.
//!
//! Fluid particles are left out where a body is, and within dx/2 of its
//! surface, so that no fluid particle starts closer than about dx to a
//! body particle. Around a submerged circle with a model other than DBC the
//! first layers of fluid are rings that follow the surface instead
//! ([`fluid_rings`]), so the fluid meets the boundary interface at dx/2 all
//! round, as the lattice meets a flat wall.
//!
//! The initial density follows from the hydrostatic pressure through the
//! equation of state, rho = EOS^-1(rho0 |g| (surface - y)) (docs/method.md §6),
//! and each particle's mass is its density times its lattice cell's area,
//! so density and particle volume agree at the start. A jittered start
//! (`Scene::jitter`) then moves each fluid particle off its site by a
//! random offset, keeping the site's density and mass.

use crate::body::Body;
use crate::boundary;
use crate::dim::Vector;
use crate::particles::{Kind, Particles};
use crate::scene::Scene;

/// The bodies of a scene in their initial state.
pub fn bodies(scene: &Scene) -> Vec<Body> {
    scene.bodies.iter().map(Body::new).collect()
}

/// How much closer than dx/2 to a body's surface a lattice site must be
/// to give way to the body, as a fraction of dx: a site at exactly dx/2
/// (a rectangle's face on the lattice's half-spacing, the usual case) is
/// the first layer of fluid and is kept. Without it, round-off in the
/// sites' coordinates decided: the box of
/// `scenarios/stability/floating_box.rhai` lost the row beneath it and
/// the column on its left but not on its right, and started with a
/// sideways force of a tenth of its weight. The same margin keeps a
/// lattice site at exactly `outer` from a circle whose rings replace the
/// lattice near it (`FluidRings`), on every side alike.
pub const SURFACE_TIE: f64 = 1e-9;

/// Whether `x` lies within `margin` of a body's surface or inside it.
fn inside_body(bodies: &[Body], x: &Vector, margin: f64) -> bool {
    bodies.iter().any(|b| {
        let d = x - b.centre;
        // into the body frame: rotate by -angle
        let (s, c) = b.angle.sin_cos();
        let local = Vector::new(c * d.x + s * d.y, -s * d.x + c * d.y);
        b.shape.contains(&local, margin)
    })
}

/// Builds every particle of the scene: fluid, then walls, then bodies.
pub fn particles(scene: &Scene) -> Particles {
    let f = &scene.fluid;
    let g = f.gravity().norm();
    let density = |surface: f64, y: f64| {
        let p = f.rho0 * g * (surface - y).max(0.0);
        f.eos.density(p, f.rho0, f.c)
    };
    let dx = scene.resolution().dx;
    let mut ps = Particles::default();
    let bodies = bodies(scene);
    let mut jitter = scene.jitter.map(|(fraction, seed)| {
        let mut random = SplitMix(seed);
        let amplitude = fraction * dx;
        move || Vector::new(random.symmetric(), random.symmetric()) * amplitude
    });
    let rings = fluid_rings(scene, &bodies, dx);
    for b in &scene.blocks {
        let nx = (((b.x1 - b.x0) / dx).round() as usize).max(1);
        let ny = (((b.y1 - b.y0) / dx).round() as usize).max(1);
        let (sx, sy) = ((b.x1 - b.x0) / nx as f64, (b.y1 - b.y0) / ny as f64);
        for j in 0..ny {
            let y = b.y0 + (j as f64 + 0.5) * sy;
            let rho = density(b.surface, y);
            for i in 0..nx {
                let site = Vector::new(b.x0 + (i as f64 + 0.5) * sx, y);
                let x = match jitter.as_mut() {
                    Some(offset) => site + offset(),
                    None => site,
                };
                let in_rings =
                    (rings.iter()).any(|z| (x - z.centre).norm() < z.outer - SURFACE_TIE * dx);
                if !in_rings && !inside_body(&bodies, &x, (0.5 - SURFACE_TIE) * dx) {
                    ps.push(Kind::Fluid, x, rho, rho * sx * sy);
                }
            }
        }
    }
    for zone in &rings {
        for (site, area) in zone.sites(dx) {
            let rho = density(zone.surface, site.y);
            let x = match jitter.as_mut() {
                Some(offset) => site + offset(),
                None => site,
            };
            ps.push(Kind::Fluid, x, rho, rho * area);
        }
    }
    // Walls and bodies carry the hydrostatic pressure of the water beside
    // or above them: the highest surface of a block within a wall's reach.
    let reach = boundary::LAYERS as f64 * dx;
    let ambient = |x: &Vector| {
        let surface = scene
            .blocks
            .iter()
            .filter(|b| x.x >= b.x0 - reach && x.x <= b.x1 + reach)
            .map(|b| b.surface)
            .fold(f64::NEG_INFINITY, f64::max);
        if surface.is_finite() {
            density(surface, x.y)
        } else {
            f.rho0
        }
    };
    if let Some(t) = &scene.tank {
        let origin = Vector::new(t.x0, t.y0);
        for (x, area) in boundary::tank_walls(t.width, t.height, dx) {
            let x = x + origin;
            let rho = ambient(&x);
            let ghost = boundary::layout::tank_ghost(&x, t.x0, t.y0, t.width);
            ps.push_wall(x, ghost, rho, rho * area);
        }
    }
    for (k, body) in bodies.iter().enumerate() {
        for (local, area) in body.shape.layout(dx) {
            let r = body.rotate(&local);
            let x = body.centre + r;
            let rho = ambient(&x);
            let ghost = body.shape.ghost(&local, dx);
            ps.push_body(k as u32, local, ghost, x, rho, rho * area);
            let last = ps.len() - 1;
            ps.vel[last] = body.vel + Vector::new(-r.y, r.x) * body.omega;
        }
    }
    // The arrays grew by doubling; a run keeps them at this size.
    ps.shrink_to_fit();
    ps
}

/// How many rings of fluid follow a submerged circle's surface: enough to
/// fill a fluid particle's kernel support (3.6 dx for the seed's Gaussian)
/// next to the body, so the lattice's staircase lies beyond it.
pub const FLUID_RINGS: usize = 4;

/// The fluid next to a circle (docs/method.md eq. 6.2): rings at
/// R + (k + 1/2) dx, k < FLUID_RINGS,
/// each ring's particles sharing the annulus of width dx around it, in a
/// block whose free surface is `surface`. The lattice gives way inside
/// `outer` = R + FLUID_RINGS dx; on average it leaves out the annulus's
/// area, so the fluid's volume is kept.
struct FluidRings {
    centre: Vector,
    radius: f64,
    outer: f64,
    surface: f64,
}

impl FluidRings {
    fn sites(&self, dx: f64) -> Vec<(Vector, f64)> {
        let mut out = Vec::new();
        for k in 0..FLUID_RINGS {
            let r = self.radius + (k as f64 + 0.5) * dx;
            let n = ((2.0 * std::f64::consts::PI * r / dx).round() as usize).max(1);
            let area = 2.0 * std::f64::consts::PI * r * dx / n as f64;
            for i in 0..n {
                let phi = 2.0 * std::f64::consts::PI * (i as f64 + 0.5) / n as f64;
                out.push((
                    self.centre + Vector::new(r * phi.cos(), r * phi.sin()),
                    area,
                ));
            }
        }
        out
    }
}

/// The ring zones of a scene: one per circle whose boundary model is not
/// DBC (the seed's layout stays as published) and whose zone lies wholly in
/// one fluid block, under its surface and clear of the tank's walls and of
/// every other body and its rings. Other bodies keep the lattice cut at dx/2.
fn fluid_rings(scene: &Scene, bodies: &[Body], dx: f64) -> Vec<FluidRings> {
    let mut out: Vec<FluidRings> = Vec::new();
    for (k, (spec, body)) in scene.bodies.iter().zip(bodies).enumerate() {
        let crate::body::Shape::Circle { radius } = body.shape else {
            continue;
        };
        if spec.boundary.unwrap_or(scene.boundary) == boundary::Model::Dbc {
            continue;
        }
        let (c, outer) = (body.centre, radius + FLUID_RINGS as f64 * dx);
        let block = scene.blocks.iter().find(|b| {
            c.x - outer >= b.x0
                && c.x + outer <= b.x1
                && c.y - outer >= b.y0
                && c.y + outer <= b.y1.min(b.surface)
        });
        let Some(block) = block else { continue };
        let clear_of_others = bodies.iter().enumerate().all(|(j, other)| {
            j == k || {
                let reach = outer + other.shape.bounding_radius() + (FLUID_RINGS + 1) as f64 * dx;
                (other.centre - c).norm() > reach
            }
        });
        if clear_of_others {
            out.push(FluidRings {
                centre: c,
                radius,
                outer,
                surface: block.surface,
            });
        }
    }
    out
}

/// SplitMix64: a small deterministic generator for the jittered start.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [-1, 1).
    fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}
