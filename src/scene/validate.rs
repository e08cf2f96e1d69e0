//! The check of a scene as a whole (`Scene::validate`): what no single
//! scene function can see, such as a block inside its tank, a reference
//! file that exists, or a run that fits in memory and time. Every refusal
//! names the script line to change.

use super::*;

/// The memory available to a new process (bytes): `MemAvailable` of
/// /proc/meminfo, or `None` where it cannot be read.
pub fn available_memory() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let mut words = line.split_whitespace().skip(1);
    let value: f64 = words.next()?.parse().ok()?;
    let scale = match words.next() {
        Some("kB") | None => 1024.0,
        Some(_) => return None,
    };
    Some(value * scale).filter(|b| b.is_finite() && *b > 0.0)
}

/// `x` above `limit`, or not a number at all.
fn exceeds(x: f64, limit: f64) -> bool {
    x.is_nan() || x > limit
}

/// A byte count for people: "550 GB", "22.1 GB", "310 MB".
fn bytes_text(b: f64) -> String {
    if !b.is_finite() {
        return "more than any machine has".into();
    }
    if b >= 1e15 {
        return format!("{b:.1e} bytes");
    }
    let (v, unit) = if b >= 1e12 {
        (b / 1e12, "TB")
    } else if b >= 1e9 {
        (b / 1e9, "GB")
    } else {
        (b / 1e6, "MB")
    };
    if v >= 100.0 {
        format!("{v:.0} {unit}")
    } else {
        format!("{v:.1} {unit}")
    }
}

/// A large count for people: "about 1.2e9", or "more than 1e308".
fn count_text(n: f64) -> String {
    if n.is_finite() {
        format!("about {n:.1e}")
    } else {
        "more than 1e308".into()
    }
}

/// A time or length for people: "0.2", "1e9", "3.6e-303".
fn number_text(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:.2e}")
    }
}

/// A length (m) rounded to the micrometre, for a message.
fn micrometres(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

impl Scene {
    /// Checks the scene as a whole; every error names the script line to change.
    pub fn validate(&self) -> Result<(), InputError> {
        let err = |line: Line, msg: String| InputError::new(&self.file, msg).line(line);
        let at = SourceLines::or_first;
        let lines = &self.lines;
        // mDBC's first-order extrapolation feeds the fluid's density noise
        // back into the walls; without density diffusion still water in a
        // tank goes unstable within half a second (measured).
        let mdbc = self.boundary == crate::boundary::Model::Mdbc
            || self
                .bodies
                .iter()
                .any(|b| b.boundary == Some(crate::boundary::Model::Mdbc));
        if mdbc && self.model.density_diffusion.is_none() {
            let line = self
                .bodies
                .iter()
                .find(|b| b.boundary == Some(crate::boundary::Model::Mdbc))
                .map(|b| b.line)
                .unwrap_or(at(lines.boundary));
            return Err(err(
                line,
                "the \"mdbc\" boundary needs density diffusion: without it the extrapolated wall density amplifies the fluid's density noise and still water goes unstable".into(),
            )
            .hint("add density_diffusion(\"fourtakas\", 0.1), or choose boundary(\"adami\")"));
        }
        // A tank with a body and no water is a dry drop onto the floor,
        // and water without a tank a free blob; with neither fluid nor
        // body there is nothing to move.
        if self.blocks.is_empty() && self.bodies.is_empty() {
            let (line, what) = match &self.tank {
                Some(t) => (t.line, "the tank holds no water and no body"),
                None => (1, "the scene has no fluid and no body"),
            };
            return Err(err(line, format!("{what}: there is nothing to simulate"))
                .hint("add fluid_block(x0, y0, x1, y1) for water, or body(#{...}) for a body"));
        }
        if let Some(t) = &self.tank {
            let (tx1, ty1) = (t.x0 + t.width, t.y0 + t.height);
            let eps = 1e-9 * (t.width + t.height);
            let inside = |x0: f64, y0: f64, x1: f64, y1: f64| {
                x0 >= t.x0 - eps && y0 >= t.y0 - eps && x1 <= tx1 + eps && y1 <= ty1 + eps
            };
            let tank = format!("the tank [{}, {}] x [{}, {}]", t.x0, tx1, t.y0, ty1);
            for b in &self.blocks {
                if !inside(b.x0, b.y0, b.x1, b.y1) {
                    return Err(err(
                        b.line,
                        format!(
                            "fluid_block [{}, {}] x [{}, {}] is not inside {tank}",
                            b.x0, b.x1, b.y0, b.y1
                        ),
                    )
                    .hint("move the block inside the tank or enlarge the tank"));
                }
            }
            for b in &self.bodies {
                let (hx, hy) = b.shape.extent(b.angle);
                let [cx, cy] = b.centre;
                if !inside(cx - hx, cy - hy, cx + hx, cy + hy) {
                    return Err(err(
                        b.line,
                        format!(
                            "the body [{}, {}] x [{}, {}] is not inside {tank}",
                            cx - hx,
                            cx + hx,
                            cy - hy,
                            cy + hy
                        ),
                    )
                    .hint("move the body inside the tank or enlarge the tank"));
                }
                // A free body must start clear of the contact film
                // (docs/method.md §4.3), or it starts pressed into a wall.
                let free = crate::body::is_free(b.translation, b.rotation);
                let film = crate::contact::film(self.dx);
                let gaps = [
                    ("floor", cy - hy - t.y0),
                    ("left wall", cx - hx - t.x0),
                    ("right wall", tx1 - cx - hx),
                ];
                for (face, gap) in gaps {
                    if free && gap < film - eps {
                        return Err(err(
                            b.line,
                            format!(
                                "the body's surface starts {} m from the tank's {face}, inside the contact film of dx/2 = {} m (docs/method.md §4.3): it would start pressed into the wall",
                                number_text(micrometres(gap)),
                                number_text(film)
                            ),
                        )
                        .hint(format!(
                            "move the body at least {} m further from the {face} (a body resting on a wall stands dx/2 off it)",
                            number_text(micrometres(film - gap))
                        )));
                    }
                }
            }
        }
        for (i, a) in self.bodies.iter().enumerate() {
            for b in &self.bodies[..i] {
                let d = ((a.centre[0] - b.centre[0]).powi(2) + (a.centre[1] - b.centre[1]).powi(2))
                    .sqrt();
                let reach = a.shape.bounding_radius() + b.shape.bounding_radius();
                if d < reach {
                    return Err(err(
                        a.line,
                        "this body may overlap an earlier one (their bounding circles intersect)"
                            .into(),
                    )
                    .hint("move the bodies apart"));
                }
                // A free body must also start clear of another's contact
                // film (docs/method.md §4.3), or the two start pressed together.
                let free = crate::body::is_free(a.translation, a.rotation)
                    || crate::body::is_free(b.translation, b.rotation);
                let film = crate::contact::film(self.dx);
                if free && d - reach < film - 1e-9 * self.dx {
                    return Err(err(
                        a.line,
                        format!(
                            "this body's bounding circle starts {} m from the one of the body at line {}, inside the contact film of dx/2 = {} m (docs/method.md §4.3): they may start pressed together",
                            number_text(micrometres(d - reach)),
                            b.line,
                            number_text(film)
                        ),
                    )
                    .hint(format!(
                        "move the bodies at least {} m further apart",
                        number_text(micrometres(film - (d - reach)))
                    )));
                }
            }
        }
        for b in &self.blocks {
            if b.x1 - b.x0 < self.dx || b.y1 - b.y0 < self.dx {
                return Err(err(
                    b.line,
                    format!(
                        "fluid_block is thinner than one particle spacing (dx = {} m)",
                        self.dx
                    ),
                )
                .hint("make the block larger or dx smaller"));
            }
        }
        // Two blocks that share area would put two particles on one
        // lattice site (or half a spacing apart): far too dense water.
        for (i, a) in self.blocks.iter().enumerate() {
            for b in &self.blocks[..i] {
                let wide = a.x1.min(b.x1) - a.x0.max(b.x0);
                let high = a.y1.min(b.y1) - a.y0.max(b.y0);
                if wide > 1e-9 * self.dx && high > 1e-9 * self.dx {
                    return Err(err(
                        a.line,
                        format!(
                            "this fluid_block overlaps the one at line {} ([{}, {}] x [{}, {}] m in common): the water there would be twice as dense",
                            b.line,
                            a.x0.max(b.x0),
                            a.x1.min(b.x1),
                            a.y0.max(b.y0),
                            a.y1.min(b.y1)
                        ),
                    )
                    .hint("make the blocks meet edge to edge (one's x1 the other's x0)"));
                }
            }
        }
        let (fluid, other) = self.estimate_particles();
        let particles = fluid + other;
        let bytes = self.estimate_bytes();
        let spacing_line = at(lines.spacing);
        let too_many = format!(
            "the scene would need {} particles, about {} of memory",
            count_text(particles),
            bytes_text(bytes)
        );
        let shrink = "increase dx (memory scales as 1/dx^2) or shrink the tank/fluid blocks";
        match available_memory() {
            Some(free) if exceeds(bytes, free) => {
                return Err(err(
                    spacing_line,
                    format!(
                        "{too_many}; this machine has {} available",
                        bytes_text(free)
                    ),
                )
                .hint(shrink));
            }
            None if exceeds(particles, MAX_PARTICLES as f64) => {
                return Err(err(
                    spacing_line,
                    format!(
                        "{too_many}, more than the limit of {:.0e} particles (the available memory cannot be read)",
                        MAX_PARTICLES as f64
                    ),
                )
                .hint(shrink));
            }
            _ => {}
        }
        if self.fluid.c <= 0.0 {
            return Err(err(1, "the sound speed is never set".into()).hint(
                "add sound_speed(C) with C at least ten times the largest flow speed (docs/method.md eq. 8)",
            ));
        }
        for (i, &t) in self.run.snapshots.iter().enumerate() {
            // Snapshots after t_end are allowed (a shorter run via --set
            // t_end skips them; `check` says so), before the start are not.
            if t.is_nan() || t < self.run.time_origin {
                let line = at(lines.snapshots.get(i).copied());
                return Err(err(
                    line,
                    format!(
                        "snapshot {} at t = {t} s is before the start of the run ({} s)",
                        i + 1,
                        self.run.time_origin
                    ),
                )
                .hint("list snapshot times from the time origin on"));
            }
        }
        let end_line = at(lines.run_until);
        if self.duration().is_nan() || self.duration() <= 0.0 {
            return Err(err(
                end_line,
                format!(
                    "t_end = {} s is not after the time origin {} s",
                    self.run.t_end, self.run.time_origin
                ),
            )
            .hint("set t_end later than the start of the run"));
        }
        let steps = self.estimate_steps();
        if exceeds(steps, MAX_STEPS) {
            let (dt, limit) = self.estimate_dt();
            let duration = self.duration();
            let (line, why, hint) = if self.run.output_every < dt {
                (
                    at(lines.output_every),
                    format!(
                        "every step ends at an output instant, and output_every = {} s is shorter than the time step, about {} s",
                        number_text(self.run.output_every),
                        number_text(dt)
                    ),
                    "output less often (output_every) or shorten the run (t_end)",
                )
            } else if limit == "viscous" {
                (
                    end_line,
                    format!(
                        "dt about {} s, the viscous limit cfl h^2 / (2 nu)",
                        number_text(dt)
                    ),
                    "shorten the run (t_end), lower the viscosity, or increase dx (the viscous limit scales as dx^2 / nu)",
                )
            } else {
                (
                    end_line,
                    format!(
                        "dt about {} s, the acoustic limit cfl h / (c + u)",
                        number_text(dt)
                    ),
                    "shorten the run (t_end), or increase dx (the acoustic limit scales as dx / c)",
                )
            };
            return Err(err(
                line,
                format!(
                    "the run would take {} time steps over {} s ({why}), more than the limit of {MAX_STEPS:.0e}",
                    count_text(steps),
                    number_text(duration)
                ),
            )
            .hint(hint));
        }
        let columns = self.series_columns();
        // The checks of a series against theory: (function, column, from, line).
        let theory_checks = self
            .frequency_checks
            .iter()
            .map(|c| ("compare_frequency", &c.column, c.from, c.line))
            .chain(
                self.wave_height_checks
                    .iter()
                    .map(|c| ("compare_wave_height", &c.column, c.from, c.line)),
            );
        for (f, column, from, line) in theory_checks {
            if !columns.contains(column) {
                return Err(err(
                    line,
                    format!(
                        "{f}(): the run has no series column \"{column}\" (it has: {})",
                        columns.join(", ")
                    ),
                )
                .hint("add the probe that writes it, e.g. surface_elevation(\"eta_left\", x)"));
            }
            // After t_end is allowed (a run shortened by --set t_end has
            // nothing to measure there, and no entry), before the start not.
            if from < self.run.time_origin {
                return Err(err(
                    line,
                    format!("{f}(): `from` = {from} s is before the start of the run"),
                )
                .hint("give a time after the start"));
            }
        }
        for c in &self.comparisons {
            if !columns.contains(&c.quantity) {
                return Err(err(
                    c.line,
                    format!(
                        "compare(): the run has no series column \"{}\" (it has: {})",
                        c.quantity,
                        columns.join(", ")
                    ),
                )
                .hint("add the probe that writes it, e.g. probe(\"front\")"));
            }
        }
        for (i, p) in self.probes.iter().enumerate() {
            let name = p.column();
            let builtin = columns.iter().take(columns.len() - self.probes.len());
            let twice = self.probes[..i].iter().any(|q| q.column() == name);
            if twice || builtin.clone().any(|c| c == name) {
                return Err(err(
                    at(lines.probes.get(i).copied()),
                    format!("the series already has a column \"{name}\""),
                )
                .hint("give this probe another name, or drop the second one"));
            }
            if let Probe::SurfaceElevation { x, .. } = p {
                let inside = self
                    .tank
                    .as_ref()
                    .is_some_and(|t| (t.x0..=t.x0 + t.width).contains(x));
                if !inside {
                    return Err(err(
                        at(lines.probes.get(i).copied()),
                        format!("surface_elevation(): x = {x} m is not over a tank's floor"),
                    )
                    .hint("the probe reads the depth of water above the floor: add tank(...) and give an x inside it"));
                }
            }
            if *p == Probe::PenetrationDepth && self.bodies.is_empty() {
                return Err(err(
                    at(lines.probes.get(i).copied()),
                    "probe(\"penetration_depth\") needs a body".into(),
                )
                .hint("add body(#{...}) to the script"));
            }
        }
        Ok(())
    }
}
