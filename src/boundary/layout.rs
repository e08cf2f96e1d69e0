//! The layout of a tank's wall particles (docs/method.md §3).
//!
//! A wall is three layers of particles filling the cells just behind the
//! wall surface. In every interaction they count as fluid particles (their
//! density follows the continuity equation, their pressure the equation of
//! state), but they never move and their velocity stays zero.

use crate::dim::Vector;

/// Layers of wall particles (the seed's three).
pub const LAYERS: usize = 3;

/// Positions and lattice spacing of the walls of a tank [0, width] x [0, height],
/// open at the top: a floor and two side walls, corners filled. Spacings
/// are the nearest to `dx` that divide the width and the height into whole
/// cells. Returns the positions and each particle's cell area (m^2).
pub fn tank_walls(width: f64, height: f64, dx: f64) -> Vec<(Vector, f64)> {
    let nx = ((width / dx).round() as usize).max(1);
    let ny = ((height / dx).round() as usize).max(1);
    let (sx, sy) = (width / nx as f64, height / ny as f64);
    let mut out = Vec::with_capacity(LAYERS * (nx + 2 * ny + 2 * LAYERS));
    // Floor, including the corner blocks under the side walls.
    for k in 0..LAYERS {
        let y = -(k as f64 + 0.5) * sy;
        for i in 0..LAYERS {
            let x = -(i as f64 + 0.5) * sx;
            out.push((Vector::new(x, y), sx * sy));
        }
        for i in 0..nx {
            out.push((Vector::new((i as f64 + 0.5) * sx, y), sx * sy));
        }
        for i in 0..LAYERS {
            let x = width + (i as f64 + 0.5) * sx;
            out.push((Vector::new(x, y), sx * sy));
        }
    }
    // Side walls up to the tank's height.
    for j in 0..ny {
        let y = (j as f64 + 0.5) * sy;
        for k in 0..LAYERS {
            let d = (k as f64 + 0.5) * sx;
            out.push((Vector::new(-d, y), sx * sy));
            out.push((Vector::new(width + d, y), sx * sy));
        }
    }
    out
}

/// The ghost node of a wall particle at `x` outside the tank
/// [x0, x0 + width] x [y0, oo): its mirror through the nearest point of the
/// tank's inner faces (the face for a particle behind a wall or the floor,
/// the corner point for one in a corner block: the diagonal).
pub fn tank_ghost(x: &Vector, x0: f64, y0: f64, width: f64) -> Vector {
    let q = Vector::new(x.x.clamp(x0, x0 + width), x.y.max(y0));
    q * 2.0 - x
}
