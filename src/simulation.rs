//! One simulation: the particles, the pipeline of passes, the clock, and
//! the step that advances them (neighbours -> passes -> integration -> health).

use crate::body::{self, Body};
use crate::dim::Vector;
use crate::energy::Accounting;
use crate::health::{self, Unstable};
use crate::integrator::{self, Integrator, StepLimits};
use crate::neighbours::Neighbours;
use crate::particles::Particles;
use crate::pipeline::Pipeline;
use crate::scene::Scene;
use crate::setup;
use std::time::{Duration, Instant};

/// For each of `n` bodies, the largest distance of its particles from its
/// centre (m): the reach of a rotation.
fn body_reach(ps: &Particles, n: usize) -> Vec<f64> {
    let mut reach = vec![0.0; n];
    for (i, &b) in ps.body.iter().enumerate() {
        if (b as usize) < n {
            reach[b as usize] = f64::max(reach[b as usize], ps.local(i).norm());
        }
    }
    reach
}

/// A body's path that could not be evaluated, as the reason a run stops.
fn motion_failed(body: usize, e: String) -> Unstable {
    Unstable {
        reason: format!("the motion of body {} failed: {e}", body + 1),
    }
}

/// Wall time spent in each part of the step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    pub neighbours: Duration,
    /// The continuity pass.
    pub continuity: Duration,
    /// The equation of state and the momentum pass.
    pub momentum: Duration,
    pub integrate: Duration,
    pub bodies: Duration,
    pub health: Duration,
    /// The filter pass (LANS, XSPH), apart from the other force passes.
    pub filter: Duration,
}

/// The state of a run and what advances it.
pub struct Simulation {
    pub particles: Particles,
    pub bodies: Vec<Body>,
    /// The neighbour list (and its cell grid) of the last rebuild.
    pub neighbours: Neighbours,
    /// The skin (m) the list is built with, beyond the kernel support: the
    /// list is rebuilt when a particle may have moved half of it.
    pub skin: f64,
    /// The skin of the current list (m): `skin`, or more when one step
    /// moves particles further than `skin` allows.
    list_skin: f64,
    /// An upper bound on how far (m) any particle has moved since the last
    /// rebuild: the sum over half drifts of tau times the fastest drift.
    moved: f64,
    /// How many times the neighbour list was built.
    pub rebuilds: u64,
    /// The positions the list was built on (in storage order): what a
    /// restart needs to rebuild the very same list.
    built_on: Vec<crate::dim::Vector>,
    /// The body particles' storage indices (`body::Members`), taken anew
    /// at every rebuild.
    members: body::Members,
    /// For each body, the largest distance of its particles from its centre (m).
    body_reach: Vec<f64>,
    pub pipeline: Pipeline,
    /// Simulated time since the start (s).
    pub t: f64,
    pub steps: u64,
    /// The stability limit on the next step (s).
    pub dt_limit: f64,
    /// The step last taken (s).
    pub dt: f64,
    /// The smallest stability limit seen (s).
    pub dt_min: f64,
    /// The stability limit of the first step (s).
    pub dt_first: f64,
    pub limits: StepLimits,
    pub domain: [f64; 4],
    pub max_density_deviation_limit: f64,
    pub min_dt: f64,
    /// Which limit set the smallest dt (`StepLimits::limit`).
    pub dt_min_limit: &'static str,
    pub timings: Timings,
    /// How energy is measured, and the total energy at the start (J/m).
    pub accounting: Accounting,
    pub energy0: f64,
    /// Stop when (E - E0) / E0 exceeds this (checked every step).
    pub max_energy_drift: Option<f64>,
    /// Stop when a moving particle is this far (m) beyond the tank's inner
    /// faces, in the walls' solid (checked every step; `health::first_through_wall`).
    pub max_wall_penetration: Option<(f64, crate::boundary::Faces)>,
    /// The reported time at the start (s), which paths are functions of.
    time_origin: f64,
    /// The scene's gravity, and the tank's path: the run is in the tank's
    /// frame, where the fluid and bodies feel g - a_tank(t).
    gravity: Vector,
    tank_motion: Option<crate::motion::Path>,
    /// The tank faces the fluid's velocity may not take it through (eq.
    /// 8.10), and how many particle-steps they held so far.
    impermeable: Option<crate::boundary::kinematic::Impermeable>,
    pub wall_corrections: u64,
    /// How the bodies touch the walls and each other (none without bodies),
    /// and the largest contact frequency of the last momentum pass (rad/s).
    contact: Option<crate::contact::Contact>,
    contact_omega: f64,
    /// How the run advances in time (`integrator(...)`).
    pub integrator: Integrator,
    /// u and rho of the step before, which the Verlet step reads (empty
    /// under the leapfrog).
    previous: integrator::Previous,
}

impl Simulation {
    /// Sets up the particles of a validated scene and evaluates the rates
    /// of the initial state.
    pub fn new(scene: &Scene) -> Result<Self, Unstable> {
        let mut sim = Self::assemble(scene);
        sim.check_positions()?;
        sim.evaluate()?;
        sim.check_state()?;
        sim.dt_first = sim.dt_limit;
        sim.min_dt = scene.health.min_dt.unwrap_or(1e-6 * sim.dt_first);
        Ok(sim)
    }

    /// The initial particles and bodies of a scene, not yet evaluated.
    fn assemble(scene: &Scene) -> Self {
        let particles = setup::particles(scene);
        let bodies = setup::bodies(scene);
        let pipeline = Pipeline::new(scene);
        let limits = scene.step_limits();
        let f = &scene.fluid;
        let accounting = Accounting::new(f.eos, f.rho0, f.c, f.gravity(), &particles);
        let max_wall_penetration = scene
            .health
            .max_wall_penetration
            .and_then(|d| scene.tank_faces().map(|f| (d, f)));
        let mut sim = Simulation {
            particles,
            bodies,
            neighbours: Neighbours::default(),
            skin: scene.resolution().skin,
            list_skin: 0.0,
            moved: 0.0,
            rebuilds: 0,
            built_on: Vec::new(),
            members: body::Members::default(),
            body_reach: Vec::new(),
            pipeline,
            t: 0.0,
            steps: 0,
            dt_limit: 0.0,
            dt: 0.0,
            dt_min: f64::INFINITY,
            dt_first: 0.0,
            limits,
            domain: scene.domain(),
            max_density_deviation_limit: scene.health.max_density_deviation,
            min_dt: 0.0,
            dt_min_limit: "acoustic",
            timings: Timings::default(),
            accounting,
            energy0: 0.0,
            max_energy_drift: scene.health.max_energy_drift,
            max_wall_penetration,
            time_origin: scene.run.time_origin,
            gravity: f.gravity(),
            tank_motion: scene.tank_motion.clone(),
            impermeable: scene.impermeable_walls(),
            wall_corrections: 0,
            contact: None,
            contact_omega: 0.0,
            integrator: scene.run.integrator,
            previous: integrator::Previous::default(),
        };
        if !sim.bodies.is_empty() {
            let faces = scene.tank_faces();
            sim.contact = Some(crate::contact::Contact::new(
                &sim.bodies,
                scene.bodies.iter().map(|b| b.friction).collect(),
                scene.dx,
                f.rho0,
                f.c,
                faces,
            ));
        }
        sim.body_reach = body_reach(&sim.particles, sim.bodies.len());
        sim.members = body::Members::of(&sim.particles);
        sim.neighbours
            .set_after_only(sim.pipeline.reads_each_pair_once());
        sim.energy0 = sim.energy().total();
        sim
    }

    /// Has the continuity, momentum and filter passes take each pair once (the
    /// default) or gather over every particle's full list
    /// (`Pipeline::each_pair_once`), and holds the neighbour list the
    /// passes then read (`Neighbours::set_after_only`), rebuilt on the
    /// positions the current one was built on: the same pairs.
    pub fn set_each_pair_once(&mut self, yes: bool) {
        self.pipeline.each_pair_once = yes;
        let after_only = self.pipeline.reads_each_pair_once();
        if after_only == self.neighbours.after_only() {
            return;
        }
        let grid = self.neighbours.grid.clone();
        let built = !self.neighbours.is_empty();
        self.neighbours.set_after_only(after_only);
        if built {
            self.neighbours.refill(grid, &self.built_on);
        }
    }

    /// Writes the whole state of the run into a checkpoint: everything a
    /// step reads, so that a restored run takes the very same steps.
    pub fn save(&self, e: &mut crate::checkpoint::Encoder) {
        e.u64(self.particles.len() as u64);
        e.u64(self.bodies.len() as u64);
        self.particles.save(e);
        for b in &self.bodies {
            b.save(e);
        }
        self.pipeline.save(e);
        self.previous.save(e);
        e.vectors(&self.built_on);
        for v in [self.skin, self.list_skin, self.moved] {
            e.f64(v);
        }
        e.u64(self.rebuilds);
        e.u64(self.wall_corrections);
        for v in [self.t, self.dt_limit, self.dt, self.dt_min, self.dt_first] {
            e.f64(v);
        }
        e.u64(self.steps);
        e.f64(self.min_dt);
        e.str(self.dt_min_limit);
        let t = &self.timings;
        for d in [
            t.neighbours,
            t.continuity,
            t.momentum,
            t.integrate,
            t.bodies,
            t.health,
            t.filter,
        ] {
            e.u64(d.as_nanos() as u64);
        }
        e.f64(self.accounting.datum);
        e.f64(self.energy0);
    }

    /// The run of `scene` in the state a checkpoint holds. The neighbour
    /// list is rebuilt on the positions it was built on, which gives the
    /// same list (the grid's counting sort is stable, and those positions
    /// are already in its order).
    pub fn restore(scene: &Scene, d: &mut crate::checkpoint::Decoder) -> Result<Self, String> {
        let mut sim = Self::assemble(scene);
        let n = d.u64()? as usize;
        let nb = d.u64()? as usize;
        if n != sim.particles.len() || nb != sim.bodies.len() {
            return Err(format!(
                "it holds {n} particles and {nb} bodies, the scene sets up {} and {}",
                sim.particles.len(),
                sim.bodies.len()
            ));
        }
        sim.particles = Particles::restore(d, n, false)?;
        for b in &mut sim.bodies {
            b.restore(d)?;
        }
        sim.pipeline.restore(d, n)?;
        sim.previous = integrator::Previous::restore(d, n, true)?;
        sim.built_on = d.vectors(Some(n))?;
        sim.skin = d.f64()?;
        sim.list_skin = d.f64()?;
        sim.moved = d.f64()?;
        sim.rebuilds = d.u64()?;
        sim.wall_corrections = d.u64()?;
        sim.t = d.f64()?;
        sim.dt_limit = d.f64()?;
        sim.dt = d.f64()?;
        sim.dt_min = d.f64()?;
        sim.dt_first = d.f64()?;
        sim.steps = d.u64()?;
        sim.min_dt = d.f64()?;
        let limit = d.str()?;
        sim.dt_min_limit = integrator::LIMIT_NAMES
            .into_iter()
            .find(|&l| l == limit)
            .ok_or_else(|| format!("unknown time-step limit \"{limit}\""))?;
        let mut time = || d.u64().map(Duration::from_nanos);
        sim.timings = Timings {
            neighbours: time()?,
            continuity: time()?,
            momentum: time()?,
            integrate: time()?,
            bodies: time()?,
            health: time()?,
            filter: time()?,
        };
        sim.accounting.datum = d.f64()?;
        sim.energy0 = d.f64()?;
        let radius = sim.pipeline.support() + sim.list_skin;
        let (grid, order) = crate::neighbours::Grid::build(&sim.built_on, radius);
        if order.iter().enumerate().any(|(i, &o)| o as usize != i) {
            return Err("its neighbour-list positions are not in cell order".into());
        }
        sim.neighbours.refill(grid, &sim.built_on);
        sim.members = body::Members::of(&sim.particles);
        // The gravity of the tank's frame at the checkpoint's time, as the
        // last momentum pass left it.
        sim.tank_frame().map_err(|e| e.reason)?;
        // (`body_reach`, set by `assemble`, depends only on the body-frame
        // offsets, which the checkpoint holds unchanged, in another order.)
        Ok(sim)
    }

    /// Rebuilds the neighbour list on the current positions, reordering
    /// the particles by cell. `skin` (m) widens the list beyond the kernel
    /// support so that it stays valid while particles move by up to
    /// skin/2 each.
    fn rebuild(&mut self, skin: f64) {
        let t0 = Instant::now();
        let radius = self.pipeline.support() + skin;
        let order = self.neighbours.rebuild(&mut self.particles, radius);
        self.built_on.clone_from(&self.particles.pos);
        self.pipeline.state.permute(&order);
        self.previous.permute(&order);
        self.members = body::Members::of(&self.particles);
        self.list_skin = skin;
        self.moved = 0.0;
        self.rebuilds += 1;
        self.timings.neighbours += t0.elapsed();
    }

    /// Sets the skin of the neighbour list (m) and has the next step
    /// rebuild it. Zero rebuilds the list at every step.
    pub fn set_skin(&mut self, skin: f64) {
        self.skin = skin.max(0.0);
        self.list_skin = 0.0;
    }

    /// The fastest any body particle can move while its body drifts at its
    /// half-step velocity: |u_c| + |omega| r_max (a rotation moves a point
    /// along a chord, never further than the arc).
    fn body_speed_bound(&self) -> f64 {
        self.bodies
            .iter()
            .zip(&self.body_reach)
            .map(|(b, r)| b.vel_half.norm() + b.omega_half.abs() * r)
            .fold(0.0, f64::max)
    }

    fn continuity(&mut self) {
        let t0 = Instant::now();
        self.pipeline
            .continuity(&mut self.particles, &self.neighbours);
        self.timings.continuity += t0.elapsed();
    }

    /// The filter pass (if the model has one), the momentum pass (with the
    /// one-sweep integrator, the continuity and momentum passes as one
    /// sweep, timed as momentum), then the force and torque on each body
    /// (eqs. 19, 20).
    fn momentum(&mut self) -> Result<(), Unstable> {
        self.tank_frame()?;
        if self.pipeline.model.filter_pass() {
            let t0 = Instant::now();
            self.pipeline.filter(&self.particles, &self.neighbours);
            self.timings.filter += t0.elapsed();
        }
        let t0 = Instant::now();
        if self.pipeline.boundary.has_pass() {
            let (g, t) = (self.pipeline.gravity, self.now());
            self.pipeline.body_motion = self
                .bodies
                .iter()
                .enumerate()
                .map(|(i, b)| {
                    let (acc, alpha) = b
                        .motion_acceleration(&g, t)
                        .map_err(|e| motion_failed(i, e))?;
                    Ok(crate::boundary::RigidMotion {
                        centre: b.centre,
                        angle: b.angle,
                        acc,
                        alpha,
                        omega: b.omega_half,
                    })
                })
                .collect::<Result<_, Unstable>>()?;
        }
        if self.integrator.one_sweep() {
            self.pipeline.joint(&mut self.particles, &self.neighbours);
        } else {
            self.pipeline
                .momentum(&mut self.particles, &self.neighbours);
        }
        self.timings.momentum += t0.elapsed();
        if !self.bodies.is_empty() {
            let t1 = Instant::now();
            body::reduce_forces(&self.particles, &mut self.bodies, &self.members);
            if let Some(c) = &self.contact {
                self.contact_omega = c.apply(&mut self.bodies);
            }
            self.timings.bodies += t1.elapsed();
        }
        Ok(())
    }

    /// Drifts the fluid by tau, with the model's drift correction if it has
    /// one; returns the largest corrected drift speed (0 without one).
    fn drift_fluid(&mut self, tau: f64) -> f64 {
        if let Some(c) = self.pipeline.drift_correction() {
            integrator::drift_corrected(&mut self.particles, c, tau)
        } else {
            integrator::drift(&mut self.particles, tau);
            0.0
        }
    }

    /// Kicks every body (`Body::first_kick` or `Body::second_kick`, eqs.
    /// 22-23) by dt/2 at the reported time `t`, with the force and torque
    /// of the last momentum pass.
    fn kick_bodies(
        &mut self,
        dt: f64,
        t: f64,
        kick: fn(&mut Body, f64, &Vector, f64) -> Result<(), String>,
    ) -> Result<(), Unstable> {
        let g = self.pipeline.gravity;
        for (i, b) in self.bodies.iter_mut().enumerate() {
            kick(b, dt, &g, t).map_err(|e| motion_failed(i, e))?;
        }
        Ok(())
    }

    /// Drifts the bodies by tau, to the reported time `t`, and places
    /// their particles.
    fn drift_bodies(&mut self, tau: f64, t: f64) -> Result<(), Unstable> {
        for (i, b) in self.bodies.iter_mut().enumerate() {
            b.drift(tau, t).map_err(|e| motion_failed(i, e))?;
        }
        body::place_particles(&mut self.particles, &self.bodies, &self.members);
        Ok(())
    }

    /// The reported time of the current state (s).
    fn now(&self) -> f64 {
        self.time_origin + self.t
    }

    /// In a moving tank's frame, the gravity the fluid and bodies feel at
    /// the current time: g - a_tank(t) (docs/method.md §4).
    fn tank_frame(&mut self) -> Result<(), Unstable> {
        let Some(p) = &self.tank_motion else {
            return Ok(());
        };
        let [x, y] = p.translation(self.now()).map_err(|e| Unstable {
            reason: format!("the tank's motion failed: {e}"),
        })?;
        let g = self.gravity - Vector::new(x.acceleration, y.acceleration);
        self.pipeline.set_gravity(g);
        Ok(())
    }

    /// The rates of the initial state.
    fn evaluate(&mut self) -> Result<(), Unstable> {
        self.particles.vel_half.clone_from(&self.particles.vel);
        self.rebuild(self.skin);
        if !self.integrator.one_sweep() {
            self.continuity();
        }
        self.momentum()
    }

    /// Advances by one leapfrog step (see `integrator`) of at most
    /// `dt_max` (s), the stability limit permitting; returns the step taken.
    ///
    /// The neighbour list is checked at the middle of the step: it must
    /// hold every pair within the kernel support at the middle and at the
    /// end of the step. Each half drift moves a particle by at most
    /// dt/2 |u|_max (the fastest fluid drift, or body bound), so the list
    /// is rebuilt, here, when the distance moved since its build could
    /// exceed half its skin by the end of the step; the new skin is at
    /// least dt |u|_max, so that it lasts to the end of this step.
    /// Bodies take the same kicks (eqs. 22, 23, with the force and torque
    /// of the last momentum pass) and drifts, and their particles are
    /// placed rigidly after each drift (eq. 21).
    pub fn step(&mut self, dt_max: f64) -> Result<f64, Unstable> {
        if let Integrator::Verlet { euler_every } = self.integrator {
            return self.verlet_step(dt_max, euler_every);
        }
        let dt = self.dt_limit.min(dt_max);
        let has_bodies = !self.bodies.is_empty();
        let t0 = Instant::now();
        let (t_half, t_end) = (self.now() + 0.5 * dt, self.now() + dt);
        if has_bodies {
            self.kick_bodies(dt, t_half, Body::first_kick)?;
            self.drift_bodies(0.5 * dt, t_half)?;
        }
        let (u_max, held) =
            integrator::first_kick(&mut self.particles, dt, self.impermeable.as_ref());
        self.wall_corrections += held;
        let u_max = u_max
            .max(self.drift_fluid(0.5 * dt))
            .max(self.body_speed_bound());
        self.timings.integrate += t0.elapsed();
        let half_drift = 0.5 * dt * u_max;
        self.t += dt;
        self.steps += 1;
        self.dt = dt;
        self.check_positions()?;
        self.moved += half_drift;
        if 2.0 * (self.moved + half_drift) > self.list_skin {
            self.rebuild(self.skin.max(2.0 * half_drift));
        }
        self.continuity();
        let t1 = Instant::now();
        integrator::advance_density(&mut self.particles, dt);
        self.drift_fluid(0.5 * dt);
        if has_bodies {
            self.drift_bodies(0.5 * dt, t_end)?;
        }
        self.timings.integrate += t1.elapsed();
        self.moved += half_drift;
        self.check_positions()?;
        self.momentum()?;
        let t2 = Instant::now();
        integrator::second_kick(&mut self.particles, dt);
        if has_bodies {
            self.kick_bodies(dt, t_end, Body::second_kick)?;
            body::set_velocities(&mut self.particles, &self.bodies, &self.members);
        }
        self.timings.integrate += t2.elapsed();
        self.check_state()?;
        Ok(dt)
    }

    /// Advances by one Verlet step (`integrator::verlet`, docs/method.md
    /// eq. 1.7) of at most `dt_max` (s), a forward Euler step when the
    /// steps taken are a multiple of `euler_every` (the first step is
    /// one); returns the step taken. The rates of the state the step
    /// starts from are those of the last sweep; one sweep at the end of
    /// the step gives the next state's. Bodies take the leapfrog's kicks
    /// about one drift of dt, with the force of the sweeps before and after
    /// (eqs. 21-23). The list is checked after the drift, which moves a
    /// particle by at most dt |u^n + du + dt/2 a^n|max: it is rebuilt when
    /// the distance moved since its build could exceed half its skin.
    fn verlet_step(&mut self, dt_max: f64, euler_every: u32) -> Result<f64, Unstable> {
        let dt = self.dt_limit.min(dt_max);
        let has_bodies = !self.bodies.is_empty();
        let t0 = Instant::now();
        let (t_half, t_end) = (self.now() + 0.5 * dt, self.now() + dt);
        if has_bodies {
            self.kick_bodies(dt, t_half, Body::first_kick)?;
            self.drift_bodies(dt, t_end)?;
        }
        let euler = self.steps.is_multiple_of(u64::from(euler_every.max(1)));
        let (u_max, held) = integrator::verlet(
            &mut self.particles,
            &mut self.previous,
            dt,
            self.dt,
            euler,
            self.pipeline.lagged_diffusion(),
            self.pipeline.drift_correction(),
            self.impermeable.as_ref(),
        );
        self.wall_corrections += held;
        let drift = dt * u_max.max(self.body_speed_bound());
        self.t += dt;
        self.steps += 1;
        self.dt = dt;
        self.timings.integrate += t0.elapsed();
        self.check_positions()?;
        self.moved += drift;
        if 2.0 * self.moved > self.list_skin {
            self.rebuild(self.skin);
        }
        self.momentum()?;
        if has_bodies {
            let t1 = Instant::now();
            self.kick_bodies(dt, t_end, Body::second_kick)?;
            body::set_velocities(&mut self.particles, &self.bodies, &self.members);
            self.timings.integrate += t1.elapsed();
        }
        self.check_state()?;
        Ok(dt)
    }

    /// The energy of the current state (see `crate::energy`).
    pub fn energy(&self) -> crate::energy::Energy {
        self.accounting.measure(&self.particles, &self.bodies)
    }

    /// (E - E0) / E0 of the current state.
    pub fn energy_drift(&self) -> f64 {
        self.drift_of(&self.energy())
    }

    /// (E - E0) / E0 of an energy measured on this run.
    pub fn drift_of(&self, e: &crate::energy::Energy) -> f64 {
        (e.total() - self.energy0) / self.energy0
    }

    fn when(&self) -> String {
        format!("t = {:.6} s after the start (step {})", self.t, self.steps)
    }

    /// Before a grid rebuild: every position finite and inside the domain.
    fn check_positions(&mut self) -> Result<(), Unstable> {
        let t0 = Instant::now();
        let ps = &self.particles;
        let result = match health::first_escaped(ps, &self.domain) {
            None => Ok(()),
            Some(i) if !ps.pos[i].iter().all(|x| x.is_finite()) => Err(Unstable {
                reason: format!(
                    "non-finite position of {} particle {} at {}",
                    ps.kind[i].name(),
                    ps.id[i],
                    self.when()
                ),
            }),
            Some(i) => {
                let d = self.domain;
                Err(Unstable {
                    reason: format!(
                        "{} left the domain [{}, {}] x [{}, {}] m at {}",
                        health::describe(ps, i),
                        d[0],
                        d[2],
                        d[1],
                        d[3],
                        self.when()
                    ),
                })
            }
        };
        self.timings.health += t0.elapsed();
        result
    }

    /// After a step: finite state, density deviation within bounds, and a
    /// time step that has not collapsed. Sets the next step's limit.
    fn check_state(&mut self) -> Result<(), Unstable> {
        let t0 = Instant::now();
        let result = self.check_state_inner();
        self.timings.health += t0.elapsed();
        result
    }

    fn check_state_inner(&mut self) -> Result<(), Unstable> {
        let ps = &self.particles;
        let scan = health::scan(ps, self.pipeline.rho0);
        if let Some(i) = scan.non_finite {
            return Err(Unstable {
                reason: format!(
                    "non-finite state of {} at {}",
                    health::describe(ps, i),
                    self.when()
                ),
            });
        }
        let (dev, at) = (scan.density_deviation, scan.deviation_at);
        if dev > self.max_density_deviation_limit {
            let (rho0, c) = (self.pipeline.rho0, self.pipeline.c);
            let hint = at.map(|i| health::density_hint(ps, i, rho0, c));
            let at = at.map(|i| health::describe(ps, i)).unwrap_or_default();
            return Err(Unstable {
                reason: format!(
                    "density deviation {:.4} exceeds the limit {} at {at}, {} ({})",
                    dev,
                    self.max_density_deviation_limit,
                    self.when(),
                    hint.unwrap_or_default()
                ),
            });
        }
        if let Some((depth, faces)) = self.max_wall_penetration {
            if let Some(i) = health::first_through_wall(ps, &faces, depth) {
                return Err(Unstable {
                    reason: format!(
                        "{} is {:.3e} m deep in the tank's walls (limit {depth:.3e} m) at {}",
                        health::describe(ps, i),
                        faces.depth_in_walls(&ps.pos[i]),
                        self.when()
                    ),
                });
            }
        }
        if let Some(limit) = self.max_energy_drift {
            let drift = self.energy_drift();
            // A NaN drift fails too.
            if drift.is_nan() || drift > limit {
                return Err(Unstable {
                    reason: format!(
                        "the total energy grew by {:.3e} of its initial {:.4e} J/m (limit {limit}) at {}",
                        drift,
                        self.energy0,
                        self.when()
                    ),
                });
            }
        }
        let (u_max, a_max) = (scan.u_max, scan.a_max);
        let (mut dt_limit, mut which) = self.limits.limit(u_max, a_max);
        // A body in contact: its spring resolved in steps of omega dt <= 2 C
        // (docs/method.md §4, eq. 4.6).
        if self.contact_omega > 0.0 {
            let contact = 2.0 * self.limits.cfl / self.contact_omega;
            if contact < dt_limit {
                (dt_limit, which) = (contact, integrator::LIMIT_NAMES[3]);
            }
        }
        self.dt_limit = dt_limit;
        if dt_limit < self.dt_min {
            self.dt_min = dt_limit;
            self.dt_min_limit = which;
        }
        if self.steps > 0 && self.dt_limit < self.min_dt {
            return Err(Unstable {
                reason: format!(
                    "time step collapsed to {:.3e} s (floor {:.3e} s; largest speed {:.3e} m/s, acceleration {:.3e} m/s^2) at {}",
                    self.dt_limit,
                    self.min_dt,
                    u_max,
                    a_max,
                    self.when()
                ),
            });
        }
        Ok(())
    }
}
