//! Particle snapshots: a CSV of every particle and a PNG of the flow
//! coloured by pressure, at the instants a scene asks for.

use crate::error::Error;
use crate::output::plot;
use crate::particles::Kind;
use crate::scene::Scene;
use crate::simulation::Simulation;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `snapshot_t<time>.csv` and `.png` into `dir`; returns their paths.
pub fn write(dir: &Path, scene: &Scene, sim: &Simulation) -> Result<Vec<PathBuf>, Error> {
    let t = scene.run.time_origin + sim.t;
    let stem = format!("snapshot_t{t:.4}");
    let csv_path = dir.join(format!("{stem}.csv"));
    let png_path = dir.join(format!("{stem}.png"));
    let ps = &sim.particles;

    // Streamed to the file row by row: a snapshot of 640k particles would
    // otherwise hold ~100 MB of text in memory.
    let file = std::fs::File::create(&csv_path).map_err(|e| Error::io(&csv_path, e))?;
    let mut out = std::io::BufWriter::new(file);
    let order = ps.by_id();
    let write_rows = |out: &mut std::io::BufWriter<std::fs::File>| -> std::io::Result<()> {
        writeln!(out, "id,kind,x,y,vx,vy,rho,p")?;
        for &i in &order {
            let i = i as usize;
            writeln!(
                out,
                "{},{},{:e},{:e},{:e},{:e},{:e},{:e}",
                ps.id[i],
                ps.kind[i].name(),
                ps.pos[i].x,
                ps.pos[i].y,
                ps.vel[i].x,
                ps.vel[i].y,
                ps.rho[i],
                ps.p[i]
            )?;
        }
        out.flush()
    };
    write_rows(&mut out).map_err(|e| Error::io(&csv_path, e))?;
    drop(out);

    // The particles are drawn straight from the arrays, not copied.
    let fluid = move |i: &usize| ps.kind[*i] == Kind::Fluid;
    let coloured = (0..ps.len())
        .filter(fluid)
        .map(move |i| (ps.pos[i].x, ps.pos[i].y, ps.p[i]));
    let grey = (0..ps.len())
        .filter(move |i| !fluid(i))
        .map(move |i| (ps.pos[i].x, ps.pos[i].y));
    // The colour scale spans the 1st to 99th percentile of the fluid's
    // pressures, so a few spray particles do not wash out the bulk (the
    // CSV keeps every value).
    let mut p: Vec<f64> = (coloured.clone().map(|c| c.2))
        .filter(|p| p.is_finite())
        .collect();
    let range = (!p.is_empty()).then(|| (percentile(&mut p, 0.01), percentile(&mut p, 0.99)));
    plot::particle_snapshot(
        &png_path,
        &format!("{}   t = {t:.3} s", scene.name),
        coloured,
        "pressure (Pa), 1-99 % range",
        range,
        grey,
        &sim.bodies.iter().map(|b| b.outline()).collect::<Vec<_>>(),
        scene.dx,
    )
    .map_err(|e| Error::Output(e.to_string()))?;
    Ok(vec![csv_path, png_path])
}

/// The value at fraction `q` of the way through `v` in increasing order
/// (the element at the rounded rank, as sorting would give it); `v` is
/// reordered. `v` must not be empty.
fn percentile(v: &mut [f64], q: f64) -> f64 {
    let rank = ((v.len() - 1) as f64 * q).round() as usize;
    *v.select_nth_unstable_by(rank, f64::total_cmp).1
}
