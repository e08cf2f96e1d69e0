//! The pressure along each body's surface at the snapshot instants
//! (`body<k>_pressure_t<time>.csv` and `.png`, docs/interface.md).
//!
//! The surface pressure is the pressure the run holds on the body's
//! outermost layer of particles, those within one spacing dx of the
//! outline (the layer dx/2 inside it): with DBC the particle's own (from
//! its density by the equation of state), with Adami or mDBC the wall
//! pressure extrapolated from the fluid (method.md §8). Nothing is
//! smoothed or interpolated: each row is one particle, placed at the
//! nearest point of the outline, whose arc length `s` orders the rows.

use crate::body::Body;
use crate::error::Error;
use crate::output::plot;
use crate::particles::{Kind, Particles};
use crate::scene::Scene;
use crate::simulation::Simulation;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One point of a body's surface pressure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Arc length along the outline from its first point (m).
    pub s: f64,
    /// The nearest point of the outline to the particle (m, scene frame).
    pub x: f64,
    pub y: f64,
    /// The particle's pressure (Pa).
    pub p: f64,
    pub id: u64,
}

/// The outermost layer of body `k`'s particles (within `dx` of its
/// outline) as surface points, by arc length (then id): the same order
/// whatever the storage order.
pub fn surface_pressure(ps: &Particles, k: usize, body: &Body, dx: f64) -> Vec<SurfacePoint> {
    let mut out: Vec<SurfacePoint> = (0..ps.len())
        .filter(|&i| ps.kind[i] == Kind::Body && ps.body[i] as usize == k)
        .filter_map(|i| {
            let (s, q, d) = body.shape.surface_point(&ps.local(i));
            (d < dx).then(|| {
                let w = body.centre + body.rotate(&q);
                SurfacePoint {
                    s,
                    x: w.x,
                    y: w.y,
                    p: ps.p[i],
                    id: ps.id[i] as u64,
                }
            })
        })
        .collect();
    out.sort_by(|a, b| a.s.total_cmp(&b.s).then(a.id.cmp(&b.id)));
    out
}

/// Writes `body<k>_pressure_t<time>.csv` and `.png` (k from 1) for every
/// body into `dir`; returns their paths.
pub fn write(dir: &Path, scene: &Scene, sim: &Simulation) -> Result<Vec<PathBuf>, Error> {
    let t = scene.run.time_origin + sim.t;
    let mut written = Vec::new();
    for (k, body) in sim.bodies.iter().enumerate() {
        let points = surface_pressure(&sim.particles, k, body, scene.dx);
        let stem = format!("body{}_pressure_t{t:.4}", k + 1);
        let csv_path = dir.join(format!("{stem}.csv"));
        let png_path = dir.join(format!("{stem}.png"));
        let write_rows = || -> std::io::Result<()> {
            let file = std::fs::File::create(&csv_path)?;
            let mut out = std::io::BufWriter::new(file);
            writeln!(out, "s,x,y,p,id")?;
            for q in &points {
                writeln!(out, "{:e},{:e},{:e},{:e},{}", q.s, q.x, q.y, q.p, q.id)?;
            }
            out.flush()
        };
        write_rows().map_err(|e| Error::io(&csv_path, e))?;
        let curve = plot::Curve {
            label: format!("outermost body particles ({} points)", points.len()),
            points: points.iter().map(|q| (q.s, q.p)).collect(),
            style: plot::Style::LineMarkers,
            point_labels: Vec::new(),
            bars: Vec::new(),
        };
        plot::line_plot(
            &png_path,
            &format!(
                "{}: pressure on body {} at t = {t:.4} s (perimeter {:.4} m)",
                scene.name,
                k + 1,
                body.shape.perimeter()
            ),
            "arc length s (m)",
            "pressure p (Pa)",
            &[curve],
            false,
        )
        .map_err(|e| Error::Output(e.to_string()))?;
        written.push(csv_path);
        written.push(png_path);
    }
    Ok(written)
}
