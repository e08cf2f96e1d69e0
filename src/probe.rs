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
        row.extend([
            b.centre.x, b.centre.y, b.vel.x, b.vel.y, b.omega, b.force.x, b.force.y,
        ]);
    }
    for p in &scene.probes {
        row.push(measure(scene, sim, p));
    }
    row
}

fn measure(scene: &Scene, sim: &Simulation, probe: &Probe) -> f64 {
    let ps = &sim.particles;
    let dx = sim.resolution.dx;
    let half = 0.5 * dx;
    let fluid = || (0..ps.len()).filter(|&i| ps.kind[i] == Kind::Fluid);
    let (x0, y0) = scene.tank.as_ref().map_or((0.0, 0.0), |t| (t.x0, t.y0));
    match probe {
        Probe::Front => fluid().map(|i| ps.pos[i].x + half - x0).fold(0.0, f64::max),
        Probe::ColumnHeight => fluid()
            .filter(|&i| ps.pos[i].x < x0 + dx)
            .map(|i| ps.pos[i].y + half - y0)
            .fold(0.0, f64::max),
        Probe::PenetrationDepth => {
            let b = &sim.bodies[0];
            b.initial_centre.y - b.centre.y
        }
        Probe::Pressure { x, y, .. } => pressure_at(scene, sim, Vector::new(*x, *y)),
    }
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
