//! Observables sampled at output instants: one row of `series.csv`.

use crate::dim::Vector;
use crate::particles::Kind;
use crate::scene::{Probe, Scene};
use crate::simulation::Simulation;

/// One row of `series.csv`, in the order of `columns`. Its `dt` is the
/// stability limit of the next step (steps are clipped to hit output instants).
pub fn sample(scene: &Scene, sim: &Simulation) -> Vec<f64> {
    let ps = &sim.particles;
    let t = scene.run.time_origin + sim.t;
    let dev = crate::health::scan(ps, scene.fluid.rho0).density_deviation;
    let e = sim.energy();
    let mut row = vec![
        t,
        sim.dt_limit,
        e.fluid_kinetic,
        dev,
        e.potential,
        e.elastic,
        e.total(),
        sim.drift_of(&e),
    ];
    for b in &sim.bodies {
        // In the order of `scene::BODY_QUANTITIES`.
        row.extend([
            b.centre.x,
            b.centre.y,
            b.vel.x,
            b.vel.y,
            b.omega,
            b.angle,
            b.force.x,
            b.force.y,
            b.contact_force.x,
            b.contact_force.y,
        ]);
    }
    for p in &scene.probes {
        row.push(measure(scene, sim, p));
    }
    row
}

fn measure(scene: &Scene, sim: &Simulation, probe: &Probe) -> f64 {
    let ps = &sim.particles;
    let dx = sim.pipeline.resolution.dx;
    let half = 0.5 * dx;
    let fluid = || (0..ps.len()).filter(|&i| ps.kind[i] == Kind::Fluid);
    let (x0, y0) = scene.tank.as_ref().map_or((0.0, 0.0), |t| (t.x0, t.y0));
    match probe {
        Probe::Front => fluid().map(|i| ps.pos[i].x + half - x0).fold(0.0, f64::max),
        Probe::ColumnHeight => column_height(fluid().map(|i| &ps.pos[i]), x0, y0, dx),
        Probe::PenetrationDepth => {
            let b = &sim.bodies[0];
            b.initial_centre.y - b.centre.y
        }
        Probe::Pressure { x, y, .. } => pressure_at(scene, sim, Vector::new(*x, *y)),
        Probe::SurfaceElevation { x, .. } => {
            let (x0, width) = scene.tank.as_ref().map_or((0.0, 0.0), |t| (t.x0, t.width));
            let volumes = fluid().map(|i| (ps.pos[i].x, ps.mass[i] / ps.rho[i]));
            y0 + surface_elevation(volumes, *x, x0, x0 + width, dx)
        }
    }
}

/// The depth of water above x (m): the fluid's area per unit width there,
///   d(x) = sum_b V_b w(x - x_b) / integral_{x0}^{x1} w(x - s) ds,
/// V_b = m_b / rho_b, w the 1D cubic B-spline of smoothing length 2 dx
/// (support 4 dx each side), the denominator its part over the tank's
/// floor [x0, x1] (1 away from the walls; it corrects the kernel cut by a
/// wall, exact for a level surface there). Spray above x counts as depth.
pub fn surface_elevation(
    fluid: impl Iterator<Item = (f64, f64)>,
    x: f64,
    x0: f64,
    x1: f64,
    dx: f64,
) -> f64 {
    let h = 2.0 * dx;
    let w = |r: f64| {
        let q = r.abs() / h;
        let s = if q < 1.0 {
            1.0 - 1.5 * q * q + 0.75 * q * q * q
        } else if q < 2.0 {
            0.25 * (2.0 - q).powi(3)
        } else {
            0.0
        };
        s * 2.0 / (3.0 * h)
    };
    let depth: f64 = fluid.map(|(xb, v)| v * w(x - xb)).sum();
    // Simpson's rule over the support within the floor.
    let (a, b) = ((x - 2.0 * h).max(x0), (x + 2.0 * h).min(x1));
    if b <= a {
        return 0.0;
    }
    let n = 64;
    let step = (b - a) / n as f64;
    let part: f64 = (0..=n)
        .map(|i| {
            let c = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            c * w(x - (a + i as f64 * step))
        })
        .sum::<f64>()
        * step
        / 3.0;
    depth / part
}

/// The width of the strip at the back wall that `column_height` reads, in dx.
pub const COLUMN_STRIP: usize = 4;
/// The fluid particles a row of that strip must hold to count as bulk water.
pub const COLUMN_ROW_MIN: usize = 2;

/// The height of the bulk water column at the back wall x0, above the floor
/// y0 (m). The strip x0 <= x < x0 + 4 dx is cut into rows of height dx; a
/// row is filled when it holds at least 2 fluid particles (half of the 4 of
/// a full row). The height is the top of the filled rows counted upwards
/// without a gap from the first filled row, which must be one of the two
/// lowest (a boundary model may keep the water up to about a dx off the
/// floor). A film clinging to the wall (one particle per row) or drops
/// above a gap cannot set it; 0 when the strip holds no bulk water.
pub fn column_height<'a>(
    fluid: impl Iterator<Item = &'a Vector>,
    x0: f64,
    y0: f64,
    dx: f64,
) -> f64 {
    let mut rows: Vec<usize> = Vec::new();
    for x in fluid {
        let (u, v) = ((x.x - x0) / dx, (x.y - y0) / dx);
        if (0.0..COLUMN_STRIP as f64).contains(&u) && v >= 0.0 {
            let j = v as usize;
            if j >= rows.len() {
                rows.resize(j + 1, 0);
            }
            rows[j] += 1;
        }
    }
    let Some(first) = rows.iter().take(2).position(|&n| n >= COLUMN_ROW_MIN) else {
        return 0.0;
    };
    let filled = rows[first..]
        .iter()
        .take_while(|&&n| n >= COLUMN_ROW_MIN)
        .count();
    (first + filled) as f64 * dx
}

/// Shepard-normalised SPH interpolation of the pressure over fluid particles:
/// p(x) = sum_b V_b p_b W(x - x_b) / sum_b V_b W(x - x_b), V_b = m_b / rho_b,
/// with p_b from the last equation-of-state pass (the densities of the end
/// of the step: the second kick changes only velocities). A point with
/// no fluid within the kernel's support is dry: gauge pressure 0.
pub fn pressure_at(scene: &Scene, sim: &Simulation, x: Vector) -> f64 {
    let ps = &sim.particles;
    let (kernel, h) = (scene.kernel, sim.pipeline.h);
    let support = sim.pipeline.support();
    let (mut num, mut den) = (0.0, 0.0);
    for range in sim.neighbours.grid.candidates_of_point(&x) {
        for b in range {
            if ps.kind[b] != Kind::Fluid {
                continue;
            }
            let r = (x - ps.pos[b]).norm();
            if r >= support {
                continue;
            }
            let vw = ps.mass[b] / ps.rho[b] * kernel.w(h, r);
            num += vw * ps.p[b];
            den += vw;
        }
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}
