//! From a scene to the initial particles: fluid blocks on a lattice in
//! hydrostatic balance, and the tank's wall particles.
//!
//! The initial density follows from the hydrostatic pressure through the
//! equation of state, rho = EOS^-1(rho0 |g| (surface - y)) (method.md §6),
//! and each particle's mass is its density times its lattice cell's area,
//! so density and particle volume agree at the start.

use crate::boundary;
use crate::dim::Vector;
use crate::particles::{Kind, Particles};
use crate::scene::Scene;

/// Builds every particle of the scene, fluid first, then walls.
pub fn particles(scene: &Scene) -> Particles {
    let f = &scene.fluid;
    let g = f.gravity().norm();
    let density = |surface: f64, y: f64| {
        let p = f.rho0 * g * (surface - y).max(0.0);
        f.eos.density(p, f.rho0, f.c)
    };
    let mut ps = Particles::default();
    for b in &scene.blocks {
        let nx = (((b.x1 - b.x0) / scene.dx).round() as usize).max(1);
        let ny = (((b.y1 - b.y0) / scene.dx).round() as usize).max(1);
        let (sx, sy) = ((b.x1 - b.x0) / nx as f64, (b.y1 - b.y0) / ny as f64);
        for j in 0..ny {
            let y = b.y0 + (j as f64 + 0.5) * sy;
            let rho = density(b.surface, y);
            for i in 0..nx {
                let x = b.x0 + (i as f64 + 0.5) * sx;
                ps.push(Kind::Fluid, Vector::new(x, y), rho, rho * sx * sy);
            }
        }
    }
    if let Some(t) = &scene.tank {
        let reach = boundary::LAYERS as f64 * scene.dx;
        for (x, area) in boundary::tank_walls(t.width, t.height, scene.dx) {
            // The wall carries the hydrostatic pressure of the water beside
            // or above it: the highest surface of a block within the wall's reach.
            let surface = scene
                .blocks
                .iter()
                .filter(|b| x.x >= b.x0 - reach && x.x <= b.x1 + reach)
                .map(|b| b.surface)
                .fold(f64::NEG_INFINITY, f64::max);
            let rho = if surface.is_finite() {
                density(surface, x.y)
            } else {
                f.rho0
            };
            ps.push(Kind::Wall, x, rho, rho * area);
        }
    }
    ps
}
