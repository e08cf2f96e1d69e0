//! The `check` job's text: what would run, without running it.

use crate::scene::Scene;
use crate::simulation::Simulation;

/// What `check` prints: what would run, without running it.
pub fn describe(scene: &Scene) -> String {
    let mut s = String::new();
    let (fluid, wall, body) = crate::setup::particles(scene).count_by_kind();
    let pipeline = crate::pipeline::Pipeline::new(scene);
    s += &format!("scene        {} ({})\n", scene.name, scene.file.display());
    s += &format!("particles    fluid {fluid}, wall {wall}, body {body}\n");
    for (i, b) in scene.bodies.iter().enumerate() {
        s += &format!(
            "body {}       {:?} at ({}, {}), mass {:.4} kg/m, inertia {:.4e} kg m, velocity ({}, {}) m/s\n",
            i + 1,
            b.shape,
            b.centre[0],
            b.centre[1],
            b.mass,
            b.inertia,
            b.velocity[0],
            b.velocity[1]
        );
    }
    s += &format!(
        "resolution   dx = {} m, kernel {} with h = {} dx = {:.6} m (support {:.6} m)\n",
        scene.dx,
        scene.kernel.name(),
        scene.h_over_dx,
        scene.h(),
        pipeline.support()
    );
    s += &format!(
        "fluid        rho0 = {} kg/m^3, c = {} m/s, mu = {} Pa s, eos {}, gravity ({}, {}) m/s^2\n",
        scene.fluid.rho0,
        scene.fluid.c,
        scene.fluid.mu,
        scene.fluid.eos.name(),
        scene.fluid.gravity[0],
        scene.fluid.gravity[1]
    );
    match Simulation::new(scene) {
        Ok(sim) => {
            s += &format!(
                "first dt     {:.4e} s (CFL {})\n",
                sim.dt_first, scene.run.cfl
            )
        }
        Err(e) => s += &format!("first dt     none: the initial state is unhealthy: {e}\n"),
    }
    s += &format!(
        "time         {} s to {} s, output every {} s\n",
        scene.run.time_origin, scene.run.t_end, scene.run.output_every
    );
    s += &format!(
        "estimate     about {:.2e} steps, {:.3} GB of memory\n",
        scene.estimate_steps(),
        scene.estimate_bytes() / 1e9
    );
    s += &match scene.run.vtk_every {
        Some(every) => format!(
            "frames       ParaView frames (frames.pvd) every {every} s and at the snapshots\n"
        ),
        None => "frames       ParaView frames (frames.pvd) at the snapshots\n".to_string(),
    };
    if let Some(every) = scene.run.checkpoint_every {
        s += &format!(
            "checkpoints  every {every} s of simulated time (--checkpoint-every overrides)\n"
        );
    }
    s += &format!("model        {}\n", scene.model.label());
    s += &format!(
        "boundary     {}{}\n",
        crate::boundary::Boundary::new(scene).label(),
        if scene.impermeable_walls().is_some() {
            ", tank faces impermeable (eq. 8.10)"
        } else {
            ""
        }
    );
    s += &format!(
        "integrator   {}{}\n",
        scene.run.integrator.label(),
        if scene.run.integrator.one_sweep() {
            ": continuity and momentum in one sweep (eq. 1.7)"
        } else {
            ": kick-drift-kick, two sweeps per step (eq. 1.5)"
        }
    );
    for w in scene.warnings() {
        s += &format!("warning      {w}\n");
    }
    s += &format!(
        "passes       {} (on the {} path; pairs: {})\n",
        pipeline.terms().join(", "),
        pipeline.isa.name(),
        pipeline.pair_sums()
    );
    s += &format!("series       {}\n", scene.series_columns().join(", "));
    for c in &scene.comparisons {
        s += &format!("reference    {} vs {}\n", c.quantity, c.file.display());
    }
    if !scene.run.snapshots.is_empty() {
        let ts: Vec<String> = scene
            .run
            .snapshots
            .iter()
            .map(|&t| {
                if t > scene.run.t_end {
                    format!("{t} (after t_end: not taken)")
                } else {
                    format!("{t}")
                }
            })
            .collect();
        s += &format!("snapshots    at t = {} s\n", ts.join(", "));
    }
    s += "params      ";
    for p in &scene.params.0 {
        s += &format!(" {}={}", p.name, p.value);
    }
    s.push('\n');
    s
}
