//! Time integration: the seed's leapfrog, in the form that keeps it stable.
//!
//! Leapfrog in kick-drift-kick form (Stormer-Verlet), with the density
//! drifted together with the positions, at the half-step velocity:
//!   u^{n+1/2}   = u^n + dt/2 a^n                                  (kick)
//!   x^{n+1/2}   = x^n + dt/2 u^{n+1/2}                            (half drift)
//!   rho^{n+1}   = rho^n + dt (drho/dt)(x^{n+1/2}, u^{n+1/2})      (continuity, eq. 6)
//!   x^{n+1}     = x^{n+1/2} + dt/2 u^{n+1/2}                      (half drift)
//!   u^{n+1}     = u^{n+1/2} + dt/2 a(x^{n+1}, rho^{n+1}, u^{n+1/2}) (kick; momentum, eq. 7)
//! The acoustic exchange between density and velocity is then a
//! symplectic Verlet step, neutrally stable for dt below the CFL limit.
//! The common single-evaluation variant, which evaluates both rates at
//! predicted end-of-step values (Liu & Liu's SPH leapfrog), behaves as
//! Heun's method on that exchange and amplifies sound waves by a factor
//! 1 + (omega dt)^4 / 8 per step: with physical viscosity alone (the
//! seed's mu = 1e-3 Pa s) still water in a tank then starts sloshing
//! within seconds. This form costs one extra neighbour sweep (the
//! continuity pass) and no extra grid rebuild (see `Simulation::step`).
//! Wall particles keep x and u (= 0) and evolve only their density.
//! A scene may take instead the one-sweep Verlet step (`Integrator`,
//! `verlet`, docs/method.md eq. 1.7): both rates at one state.
//! Where the model corrects the drift (particles moving with ubar, or
//! XSPH), both half drifts use u^{n+1/2} + du, du from the filter pass at
//! the end of the previous step; the continuity equation keeps u.
//!
//! Time-step limits (Monaghan 1992; Morris et al. 1997), all scaled by the
//! Courant number C of the scene:
//!   dt_cfl   = C h / (c + |u|_max)
//!   dt_force = C sqrt(h / |a|_max)
//!   dt_visc  = C/2 h^2 / nu            (= 0.125 h^2 / nu at C = 0.25)

use crate::particles::{Kind, Particles};
use rayon::prelude::*;

const CHUNK: usize = 1024;

/// Kick: u^{n+1/2} = u^n + dt/2 a^n for fluid particles, with the
/// kinematic condition of impermeable tank walls where given (eq. 8.10,
/// `boundary::kinematic`); returns the largest half-step speed and how
/// many particles the walls held.
pub fn first_kick(
    ps: &mut Particles,
    dt: f64,
    walls: Option<&crate::boundary::kinematic::Impermeable>,
) -> (f64, u64) {
    let half = 0.5 * dt;
    let (u2, held) = ps
        .vel_half
        .par_iter_mut()
        .zip(ps.vel.par_iter())
        .zip(ps.acc.par_iter())
        .zip(ps.kind.par_iter().zip(ps.pos.par_iter()))
        .with_min_len(CHUNK)
        .map(|(((uh, u), a), (kind, x))| {
            let mut held = false;
            if *kind == Kind::Fluid {
                *uh = u + a * half;
                if let Some(w) = walls {
                    held = w.limit(x, uh, dt);
                }
            }
            (uh.norm_squared(), held as u64)
        })
        .reduce(|| (0.0, 0), |a, b| (a.0.max(b.0), a.1 + b.1));
    (u2.sqrt(), held)
}

/// Drift: x += tau u^{n+1/2} for fluid particles.
pub fn drift(ps: &mut Particles, tau: f64) {
    ps.pos
        .par_iter_mut()
        .zip(ps.vel_half.par_iter())
        .zip(ps.kind.par_iter())
        .with_min_len(CHUNK)
        .for_each(|((x, uh), kind)| {
            if *kind == Kind::Fluid {
                *x += uh * tau;
            }
        });
}

/// Drift with a corrected velocity: x += tau (u^{n+1/2} + du) for fluid
/// particles, du the pipeline's drift correction (ubar - u when particles
/// move with ubar, XSPH), from the last filter pass. Returns the largest
/// drift speed |u^{n+1/2} + du|.
pub fn drift_corrected(ps: &mut Particles, correction: &[crate::dim::Vector], tau: f64) -> f64 {
    ps.pos
        .par_iter_mut()
        .zip(ps.vel_half.par_iter())
        .zip(correction.par_iter())
        .zip(ps.kind.par_iter())
        .with_min_len(CHUNK)
        .map(|(((x, uh), du), kind)| {
            if *kind == Kind::Fluid {
                let v = uh + du;
                *x += v * tau;
                v.norm_squared()
            } else {
                0.0
            }
        })
        .reduce(|| 0.0, f64::max)
        .sqrt()
}

/// Density update: rho^{n+1} = rho^n + dt drho/dt, for every particle.
pub fn advance_density(ps: &mut Particles, dt: f64) {
    ps.rho
        .par_iter_mut()
        .zip(ps.drho.par_iter())
        .with_min_len(CHUNK)
        .for_each(|(rho, dr)| *rho += dt * dr);
}

/// Kick: u^{n+1} = u^{n+1/2} + dt/2 a^{n+1} for fluid particles.
pub fn second_kick(ps: &mut Particles, dt: f64) {
    let half = 0.5 * dt;
    ps.vel
        .par_iter_mut()
        .zip(ps.vel_half.par_iter())
        .zip(ps.acc.par_iter())
        .zip(ps.kind.par_iter())
        .with_min_len(CHUNK)
        .for_each(|(((u, uh), a), kind)| {
            if *kind == Kind::Fluid {
                *u = uh + a * half;
            }
        });
}

/// How a scene advances in time (`integrator(...)`, docs/method.md §1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Integrator {
    /// The kick-drift-kick leapfrog above (eq. 1.5): two neighbour
    /// sweeps per step (continuity at the middle, momentum at the end).
    #[default]
    Leapfrog,
    /// The centred three-level step (eq. 1.7; Verlet 1967, as
    /// DualSPHysics uses it): both rates at one state, one neighbour
    /// sweep per step, and every `euler_every`-th step a forward Euler
    /// step that couples the even and odd steps.
    Verlet { euler_every: u32 },
}

impl Integrator {
    /// The names `integrator(...)` takes.
    pub const NAMES: [&'static str; 2] = ["leapfrog", "verlet"];
    /// Steps between the Verlet step's Euler steps, unless the scene says.
    pub const EULER_EVERY: u32 = 1000;

    /// The label `summary.json` and `check` report.
    pub fn label(&self) -> String {
        match self {
            Integrator::Leapfrog => "leapfrog".into(),
            Integrator::Verlet { euler_every } => format!("verlet (euler every {euler_every})"),
        }
    }

    /// Whether the step evaluates both rates in one sweep.
    pub fn one_sweep(&self) -> bool {
        matches!(self, Integrator::Verlet { .. })
    }
}

crate::per_particle! {
    /// The state of the step before the current one, which the Verlet step
    /// (eq. 1.7) reads: reordered with the particles and saved in
    /// checkpoints; empty under the leapfrog.
    pub struct Previous, one PreviousValues {
        /// u^{n-1} (m/s).
        pub vel: crate::dim::Vector,
        /// rho^{n-1} (kg/m^3).
        pub rho: f64,
        /// Delta-SPH's d rho/dt of state n-1, which a step applies a step
        /// late (eq. 1.8; empty without density diffusion).
        pub diffusion: f64,
    }
}

/// The Verlet step of the fluid and the densities (docs/method.md eq.
/// 1.7), from the rates a^n and (d rho/dt)^n of the state n the
/// particles hold:
///   x^{n+1}   = x^n + dt (u^n + du) + dt^2/2 a^n               (fluid)
///   u^{n+1}   = u^{n-1} + (dt_prev + dt) a^n                     (fluid)
///   rho^{n+1} = rho^{n-1} + (dt_prev + dt) (d rho/dt)^n          (every particle)
/// or, in an Euler step (`euler`), u^{n+1} = u^n + dt a^n and
/// rho^{n+1} = rho^n + dt (d rho/dt)^n. With density diffusion, whose
/// rate D^n the sweep kept apart (`diffusion`), the density takes D a
/// step late (eq. 1.8): rho^{n+1} = rho^{n-1} + (dt_prev + dt)
/// ((d rho/dt)^n + D^{n-1}), and rho^n + dt ((d rho/dt)^n + D^n) in an
/// Euler step. `prev` takes u^n, rho^n (and D^n); the
/// particles' `vel_half`, the velocity the next sweep sees, is u^{n+1}.
/// du is the model's drift correction, if it has one (`correction`);
/// impermeable tank faces limit the drift velocity u^n + du + dt/2 a^n
/// (eq. 8.10). Returns the largest drift speed and how many particles
/// the faces held.
#[allow(clippy::too_many_arguments)]
pub fn verlet(
    ps: &mut Particles,
    prev: &mut Previous,
    dt: f64,
    dt_prev: f64,
    euler: bool,
    diffusion: Option<&[f64]>,
    correction: Option<&[crate::dim::Vector]>,
    walls: Option<&crate::boundary::kinematic::Impermeable>,
) -> (f64, u64) {
    let n = ps.len();
    prev.vel.resize(n, crate::dim::Vector::zeros());
    prev.rho.resize(n, 0.0);
    // The span the rates of state n are applied over.
    let (span, half) = (if euler { dt } else { dt_prev + dt }, 0.5 * dt);
    let densities = ps
        .rho
        .par_iter_mut()
        .zip(prev.rho.par_iter_mut())
        .zip(ps.drho.par_iter())
        .with_min_len(CHUNK);
    match diffusion {
        None => densities.for_each(|((rho, rho_prev), dr)| {
            let base = if euler { *rho } else { *rho_prev };
            *rho_prev = *rho;
            *rho = base + span * dr;
        }),
        Some(d) => {
            prev.diffusion.resize(n, 0.0);
            densities
                .zip(d.par_iter().zip(prev.diffusion.par_iter_mut()))
                .for_each(|(((rho, rho_prev), dr), (d_now, d_prev))| {
                    let (base, lagged) = if euler {
                        (*rho, *d_now)
                    } else {
                        (*rho_prev, *d_prev)
                    };
                    *rho_prev = *rho;
                    *d_prev = *d_now;
                    *rho = base + span * (dr + lagged);
                })
        }
    }
    let zero = crate::dim::Vector::zeros();
    let (v2, held) = ps
        .pos
        .par_iter_mut()
        .zip(ps.vel.par_iter_mut())
        .zip(ps.vel_half.par_iter_mut())
        .zip(prev.vel.par_iter_mut())
        .zip(ps.acc.par_iter().zip(ps.kind.par_iter()))
        .enumerate()
        .with_min_len(CHUNK)
        .map(|(i, ((((x, u), uh), u_prev), (a, kind)))| {
            if *kind != Kind::Fluid {
                return (0.0, 0);
            }
            let du = correction.map_or(zero, |c| c[i]);
            let mut v = *u + du + a * half;
            let held = walls.is_some_and(|w| w.limit(x, &mut v, dt));
            *x += v * dt;
            let base = if euler { *u } else { *u_prev };
            *u_prev = *u;
            *u = base + a * span;
            *uh = *u;
            (v.norm_squared(), held as u64)
        })
        .reduce(|| (0.0, 0), |a, b| (a.0.max(b.0), a.1 + b.1));
    (v2.sqrt(), held)
}

/// The names of the time-step limits, as `StepLimits::limit` reports them.
/// The fourth, a body's contact spring, the simulation adds (eq. 4.6).
pub const LIMIT_NAMES: [&str; 4] = ["acoustic", "force", "viscous", "contact"];

/// The constants of the time-step limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLimits {
    /// Courant number C.
    pub cfl: f64,
    /// Smoothing length h (m).
    pub h: f64,
    /// Sound speed c (m/s).
    pub c: f64,
    /// Kinematic viscosity nu = mu / rho0 (m^2/s).
    pub nu: f64,
}

impl StepLimits {
    /// The largest stable dt for the given largest speed and acceleration.
    pub fn dt(&self, u_max: f64, a_max: f64) -> f64 {
        self.limit(u_max, a_max).0
    }

    /// The largest stable dt and which of the three limits sets it:
    /// acoustic cfl h / (c + |u|max), force cfl sqrt(h / |a|max), viscous
    /// cfl h^2 / (2 nu).
    pub fn limit(&self, u_max: f64, a_max: f64) -> (f64, &'static str) {
        let [acoustic_name, force_name, viscous_name, _] = LIMIT_NAMES;
        let acoustic = self.cfl * self.h / (self.c + u_max);
        let force = if a_max > 0.0 {
            self.cfl * (self.h / a_max).sqrt()
        } else {
            f64::INFINITY
        };
        let visc = if self.nu > 0.0 {
            0.5 * self.cfl * self.h * self.h / self.nu
        } else {
            f64::INFINITY
        };
        if acoustic <= force && acoustic <= visc {
            (acoustic, acoustic_name)
        } else if force <= visc {
            (force, force_name)
        } else {
            (visc, viscous_name)
        }
    }
}
