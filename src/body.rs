//! Rigid bodies (docs/method.md §4): their particle layout, mass properties,
//! the reduction of force and torque, and their motion.
//!
//! A body is three layers of particles at and inside its surface. In the
//! passes they count as fluid particles (density by continuity, pressure by
//! the equation of state), but they move rigidly with the body:
//!   u_a = u_c + omega_c x r_ca                         (eq. 21)
//! and each receives the acceleration f_a of the momentum equation from its
//! fluid neighbours (no gravity, no wall or body pairs: solids touch
//! through `crate::contact`). Summed, with the contact's force and torque:
//!   F   = sum_a m_a f_a,  L_c = sum_a r_ca x m_a f_a            (eqs. 19, 20)
//!   du_c/dt = (F + F_contact)/M + g,
//!   d omega_c/dt = (L_c + L_contact) / N_c                      (eqs. 22, 23)
//! with M and N_c the body's own mass and moment of inertia (from its
//! density and shape unless given), not the sums over its particles. The
//! sums run serially in storage order, which is the same for any number of
//! threads.

use crate::dim::{cross, Vector};
use crate::particles::{Kind, Particles};
use crate::polygon::Polygon;
use std::f64::consts::PI;

/// Layers of body particles (the seed's three).
pub const LAYERS: usize = 3;

/// Marks a particle that belongs to no body.
pub const NO_BODY: u32 = u32::MAX;

/// A body's shape, centred on its centre of mass.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Circle {
        radius: f64,
    },
    Rectangle {
        width: f64,
        height: f64,
    },
    /// A simple polygon (`crate::polygon`), in the body frame.
    Polygon(std::sync::Arc<Polygon>),
}

impl Shape {
    pub fn area(&self) -> f64 {
        match *self {
            Shape::Circle { radius } => PI * radius * radius,
            Shape::Rectangle { width, height } => width * height,
            Shape::Polygon(ref p) => p.area(),
        }
    }

    /// Polar moment of inertia about the centre per unit mass (m^2).
    pub fn inertia_per_mass(&self) -> f64 {
        match *self {
            Shape::Circle { radius } => 0.5 * radius * radius,
            Shape::Rectangle { width, height } => (width * width + height * height) / 12.0,
            Shape::Polygon(ref p) => p.inertia_per_mass(),
        }
    }

    /// The radius of the smallest circle about the centre holding the shape.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            Shape::Circle { radius } => radius,
            Shape::Rectangle { width, height } => 0.5 * (width * width + height * height).sqrt(),
            Shape::Polygon(ref p) => p.bounding_radius(),
        }
    }

    /// Half extents (x, y) of the shape turned by `angle`: its bounding box.
    pub fn extent(&self, angle: f64) -> (f64, f64) {
        match *self {
            Shape::Circle { radius } => (radius, radius),
            Shape::Rectangle { width, height } => {
                let (s, c) = (angle.sin().abs(), angle.cos().abs());
                (
                    0.5 * (c * width + s * height),
                    0.5 * (s * width + c * height),
                )
            }
            Shape::Polygon(ref p) => p.extent(angle),
        }
    }

    /// Whether the body-frame point `p` lies inside the shape grown by `margin`.
    pub fn contains(&self, p: &Vector, margin: f64) -> bool {
        match *self {
            Shape::Circle { radius } => p.norm() < radius + margin,
            Shape::Rectangle { width, height } => {
                p.x.abs() < 0.5 * width + margin && p.y.abs() < 0.5 * height + margin
            }
            Shape::Polygon(ref poly) => poly.contains(p, margin),
        }
    }

    /// The body-frame particle layout: positions and cell areas of the
    /// three layers of cells just inside the surface, spacing near `dx`.
    pub fn layout(&self, dx: f64) -> Vec<(Vector, f64)> {
        let mut out = Vec::new();
        match *self {
            Shape::Circle { radius } => {
                // Rings at R - (k + 1/2) dx; each ring's particles share the
                // annulus of width dx around it.
                for k in 0..LAYERS {
                    let r = radius - (k as f64 + 0.5) * dx;
                    if r <= 0.0 {
                        break;
                    }
                    let n = ((2.0 * PI * r / dx).round() as usize).max(1);
                    let area = 2.0 * PI * r * dx / n as f64;
                    for i in 0..n {
                        let phi = 2.0 * PI * (i as f64 + 0.5) / n as f64;
                        out.push((Vector::new(r * phi.cos(), r * phi.sin()), area));
                    }
                }
            }
            Shape::Rectangle { width, height } => {
                let nx = ((width / dx).round() as usize).max(1);
                let ny = ((height / dx).round() as usize).max(1);
                let (sx, sy) = (width / nx as f64, height / ny as f64);
                for j in 0..ny {
                    for i in 0..nx {
                        let shell =
                            i < LAYERS || j < LAYERS || i + LAYERS >= nx || j + LAYERS >= ny;
                        if shell {
                            let x = -0.5 * width + (i as f64 + 0.5) * sx;
                            let y = -0.5 * height + (j as f64 + 0.5) * sy;
                            out.push((Vector::new(x, y), sx * sy));
                        }
                    }
                }
            }
            Shape::Polygon(ref p) => out = p.layout(dx, LAYERS),
        }
        out
    }

    /// The ghost node of the body-frame particle position `p` inside the
    /// shape (docs/method.md §8): its mirror across the surface along the
    /// interface normal: radially for a circle; for a rectangle across
    /// the nearest face, or through the corner point for a particle within
    /// `LAYERS` spacings `dx` of two faces.
    pub fn ghost(&self, p: &Vector, dx: f64) -> Vector {
        match *self {
            Shape::Circle { radius } => {
                let r = p.norm();
                if r > 0.0 {
                    p * ((2.0 * radius - r) / r)
                } else {
                    Vector::new(2.0 * radius, 0.0)
                }
            }
            Shape::Rectangle { width, height } => {
                let (a, b) = (0.5 * width, 0.5 * height);
                let (gap_x, gap_y) = (a - p.x.abs(), b - p.y.abs());
                let near = LAYERS as f64 * dx;
                let mirror_x = Vector::new(p.x.signum() * (2.0 * a) - p.x, p.y);
                let mirror_y = Vector::new(p.x, p.y.signum() * (2.0 * b) - p.y);
                if gap_x < near && gap_y < near {
                    Vector::new(mirror_x.x, mirror_y.y)
                } else if gap_x < gap_y {
                    mirror_x
                } else {
                    mirror_y
                }
            }
            Shape::Polygon(ref poly) => poly.ghost(p),
        }
    }

    /// The point of the outline nearest to the body-frame point `p`: its
    /// arc length `s` (m) from the outline's first point along the outline
    /// as `outline` lists it (a circle from (R, 0) counter-clockwise,
    /// exactly; a rectangle from its corner (-w/2, -h/2) counter-clockwise;
    /// a polygon from its first body-frame vertex counter-clockwise), the
    /// point, and its distance from `p`. Of equally near points, the one
    /// on the earliest side.
    pub fn surface_point(&self, p: &Vector) -> (f64, Vector, f64) {
        if let Shape::Circle { radius } = *self {
            let r = p.norm();
            let phi = p.y.atan2(p.x).rem_euclid(2.0 * PI);
            let (sin, cos) = phi.sin_cos();
            return (
                radius * phi,
                Vector::new(radius * cos, radius * sin),
                (radius - r).abs(),
            );
        }
        let outline = self.outline();
        let mut best = (
            0.0,
            outline.first().copied().unwrap_or_default(),
            f64::INFINITY,
        );
        let mut along = 0.0;
        for pair in outline.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let e = b - a;
            let len = e.norm();
            let f = if len > 0.0 {
                ((p - a).dot(&e) / (len * len)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let q = a + e * f;
            let d = (p - q).norm();
            if d < best.2 {
                best = (along + f * len, q, d);
            }
            along += len;
        }
        best
    }

    /// The length of the outline (m): 2 pi R for a circle, the polyline's
    /// for the others.
    pub fn perimeter(&self) -> f64 {
        match *self {
            Shape::Circle { radius } => 2.0 * PI * radius,
            _ => self
                .outline()
                .windows(2)
                .map(|w| (w[1] - w[0]).norm())
                .sum(),
        }
    }

    /// The outline in the body frame, as a closed polyline.
    pub fn outline(&self) -> Vec<Vector> {
        match *self {
            Shape::Circle { radius } => (0..=72)
                .map(|i| {
                    let phi = 2.0 * PI * i as f64 / 72.0;
                    Vector::new(radius * phi.cos(), radius * phi.sin())
                })
                .collect(),
            Shape::Rectangle { width, height } => {
                let (a, b) = (0.5 * width, 0.5 * height);
                vec![
                    Vector::new(-a, -b),
                    Vector::new(a, -b),
                    Vector::new(a, b),
                    Vector::new(-a, b),
                    Vector::new(-a, -b),
                ]
            }
            Shape::Polygon(ref p) => p.outline(),
        }
    }
}

/// How one degree of freedom (translation or rotation) moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// By the equations of motion (eqs. 22, 23).
    Free,
    /// Not at all.
    Fixed,
    /// At its initial velocity, whatever the forces.
    Prescribed,
}

impl Motion {
    pub const NAMES: [&'static str; 3] = ["free", "fixed", "prescribed"];

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "free" => Some(Motion::Free),
            "fixed" => Some(Motion::Fixed),
            "prescribed" => Some(Motion::Prescribed),
            _ => None,
        }
    }
}

/// Whether a body with these motions moves under its forces (one degree of
/// freedom free is enough).
pub fn is_free(translation: Motion, rotation: Motion) -> bool {
    translation == Motion::Free || rotation == Motion::Free
}

/// A body as a scene describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct BodySpec {
    pub shape: Shape,
    pub centre: [f64; 2],
    /// Initial orientation (rad).
    pub angle: f64,
    /// Mass per unit span (kg/m).
    pub mass: f64,
    /// Moment of inertia about the centre per unit span (kg m).
    pub inertia: f64,
    pub velocity: [f64; 2],
    pub omega: f64,
    pub translation: Motion,
    pub rotation: Motion,
    /// The path of its prescribed degrees of freedom (`motion` key), if given.
    pub path: Option<crate::motion::Path>,
    /// The body's own boundary model (`boundary` key), if not the scene's.
    pub boundary: Option<crate::boundary::Model>,
    /// Coulomb friction coefficient of its contacts (`friction` key;
    /// `crate::contact`, eq. 4.4).
    pub friction: f64,
    pub line: usize,
}

/// A body's state during a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub shape: Shape,
    pub mass: f64,
    pub inertia: f64,
    pub translation: Motion,
    pub rotation: Motion,
    /// Centre of mass (m) and orientation (rad).
    pub centre: Vector,
    pub angle: f64,
    pub initial_centre: Vector,
    /// Velocity (m/s) and angular velocity (rad/s) at the end of the last step.
    pub vel: Vector,
    pub omega: f64,
    /// Their half-step values in the leapfrog.
    pub vel_half: Vector,
    pub omega_half: f64,
    /// Force (N/m) and torque (N m/m) of the fluid on the body (eqs. 19, 20).
    pub force: Vector,
    pub torque: f64,
    /// Force and torque of contact with the walls and other bodies
    /// (`crate::contact`, eqs. 4.3-4.5).
    pub contact_force: Vector,
    pub contact_torque: f64,
    /// The path of the prescribed degrees of freedom, and the initial
    /// orientation its angle is measured from (both from the scene).
    pub path: Option<crate::motion::Path>,
    pub initial_angle: f64,
}

impl Body {
    pub fn new(spec: &BodySpec) -> Self {
        let centre = Vector::new(spec.centre[0], spec.centre[1]);
        let vel = match spec.translation {
            Motion::Fixed => Vector::zeros(),
            _ => Vector::new(spec.velocity[0], spec.velocity[1]),
        };
        let omega = match spec.rotation {
            Motion::Fixed => 0.0,
            _ => spec.omega,
        };
        Body {
            shape: spec.shape.clone(),
            mass: spec.mass,
            inertia: spec.inertia,
            translation: spec.translation,
            rotation: spec.rotation,
            centre,
            angle: spec.angle,
            initial_centre: centre,
            vel,
            omega,
            vel_half: vel,
            omega_half: omega,
            force: Vector::zeros(),
            torque: 0.0,
            contact_force: Vector::zeros(),
            contact_torque: 0.0,
            path: spec.path.clone(),
            initial_angle: spec.angle,
        }
    }

    /// The body-frame offset `local` turned to the current orientation.
    #[inline]
    pub fn rotate(&self, local: &Vector) -> Vector {
        rotate(self.angle, local)
    }

    /// The outline in world coordinates.
    pub fn outline(&self) -> Vec<(f64, f64)> {
        self.shape
            .outline()
            .iter()
            .map(|p| {
                let x = self.centre + self.rotate(p);
                (x.x, x.y)
            })
            .collect()
    }

    /// The accelerations du_c/dt = (F + F_contact)/M + g and d omega_c/dt =
    /// (L_c + L_contact)/N_c (eqs. 22, 23; contact eqs. 4.3-4.5) of the free
    /// degrees of freedom (zero for fixed or
    /// prescribed ones, whose velocity never changes).
    pub fn acceleration(&self, gravity: &Vector) -> (Vector, f64) {
        let a = match self.translation {
            Motion::Free => (self.force + self.contact_force) / self.mass + gravity,
            Motion::Fixed | Motion::Prescribed => Vector::zeros(),
        };
        let alpha = match self.rotation {
            Motion::Free => (self.torque + self.contact_torque) / self.inertia,
            Motion::Fixed | Motion::Prescribed => 0.0,
        };
        (a, alpha)
    }

    /// The acceleration of the centre and the angular acceleration at the
    /// reported time `t`: the path's for the degrees of freedom it gives,
    /// `acceleration`'s for the others.
    pub fn motion_acceleration(&self, gravity: &Vector, t: f64) -> Result<(Vector, f64), String> {
        let (mut a, mut alpha) = self.acceleration(gravity);
        if let Some(p) = &self.path {
            if p.translates() {
                let [x, y] = p.translation(t)?;
                a = Vector::new(x.acceleration, y.acceleration);
            }
            if let Some(g) = &p.angle {
                alpha = g.state(t)?.acceleration;
            }
        }
        Ok((a, alpha))
    }

    /// The path's velocities at `t`, into the half-step (`half`) or the
    /// end-of-step velocities.
    fn path_velocity(&mut self, t: f64, half: bool) -> Result<(), String> {
        let Some(p) = &self.path else { return Ok(()) };
        let v = |g: &Option<crate::motion::Given>| g.as_ref().map_or(Ok(0.0), |g| g.velocity(t));
        if p.translates() {
            let u = Vector::new(v(&p.x)?, v(&p.y)?);
            *(if half {
                &mut self.vel_half
            } else {
                &mut self.vel
            }) = u;
        }
        if p.rotates() {
            let w = v(&p.angle)?;
            *(if half {
                &mut self.omega_half
            } else {
                &mut self.omega
            }) = w;
        }
        Ok(())
    }

    /// First kick of the leapfrog: the half-step velocities (the path's at
    /// the mid-step time `t_half`).
    pub fn first_kick(&mut self, dt: f64, gravity: &Vector, t_half: f64) -> Result<(), String> {
        let (a, alpha) = self.acceleration(gravity);
        self.vel_half = self.vel + a * (0.5 * dt);
        self.omega_half = self.omega + alpha * (0.5 * dt);
        self.path_velocity(t_half, true)
    }

    /// Second kick: the end-of-step velocities, with the new force and
    /// torque (the path's at the end-of-step time `t`).
    pub fn second_kick(&mut self, dt: f64, gravity: &Vector, t: f64) -> Result<(), String> {
        let (a, alpha) = self.acceleration(gravity);
        self.vel = self.vel_half + a * (0.5 * dt);
        self.omega = self.omega_half + alpha * (0.5 * dt);
        self.path_velocity(t, false)
    }

    /// Writes the body's moving state into a checkpoint (its shape, mass
    /// and motion come from the scene).
    pub fn save(&self, e: &mut crate::checkpoint::Encoder) {
        e.vector(&self.centre);
        e.f64(self.angle);
        e.vector(&self.initial_centre);
        e.vector(&self.vel);
        e.f64(self.omega);
        e.vector(&self.vel_half);
        e.f64(self.omega_half);
        e.vector(&self.force);
        e.f64(self.torque);
        e.vector(&self.contact_force);
        e.f64(self.contact_torque);
    }

    /// Reads back what `save` wrote.
    pub fn restore(&mut self, d: &mut crate::checkpoint::Decoder) -> Result<(), String> {
        self.centre = d.vector()?;
        self.angle = d.f64()?;
        self.initial_centre = d.vector()?;
        self.vel = d.vector()?;
        self.omega = d.f64()?;
        self.vel_half = d.vector()?;
        self.omega_half = d.f64()?;
        self.force = d.vector()?;
        self.torque = d.f64()?;
        self.contact_force = d.vector()?;
        self.contact_torque = d.f64()?;
        Ok(())
    }

    /// Drift: centre and orientation by tau at the half-step velocities,
    /// then each displacement the path gives placed at its value at the
    /// time `t` the drift ends.
    pub fn drift(&mut self, tau: f64, t: f64) -> Result<(), String> {
        self.centre += self.vel_half * tau;
        self.angle += self.omega_half * tau;
        let Some(p) = &self.path else { return Ok(()) };
        let d =
            |g: &Option<crate::motion::Given>| g.as_ref().map_or(Ok(None), |g| g.displacement(t));
        if let Some(x) = d(&p.x)? {
            self.centre.x = self.initial_centre.x + x;
        }
        if let Some(y) = d(&p.y)? {
            self.centre.y = self.initial_centre.y + y;
        }
        if let Some(a) = d(&p.angle)? {
            self.angle = self.initial_angle + a;
        }
        Ok(())
    }
}

/// The body-frame offset `local` turned by `angle` (rad) into the world frame.
#[inline]
pub fn rotate(angle: f64, local: &Vector) -> Vector {
    let (s, c) = angle.sin_cos();
    Vector::new(c * local.x - s * local.y, s * local.x + c * local.y)
}

/// The storage indices of the body particles, in storage order: what the
/// loops over them (eqs. 19-21) walk, where they had tested every
/// particle three or four times a step. Derived from `Particles::body`;
/// the simulation takes it anew whenever the storage order changes (at
/// each neighbour-list rebuild).
#[derive(Clone, Debug, Default)]
pub struct Members(Vec<u32>);

impl Members {
    pub fn of(ps: &Particles) -> Self {
        let n = ps.len() as u32;
        Members((0..n).filter(|&i| ps.body[i as usize] != NO_BODY).collect())
    }

    fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.0.iter().map(|&i| i as usize)
    }
}

/// Places every body particle rigidly (eq. 21): its position from the
/// body's pose and its half-step velocity u_c + omega_c x r_ca.
pub fn place_particles(ps: &mut Particles, bodies: &[Body], members: &Members) {
    for i in members.iter() {
        let body = &bodies[ps.body[i] as usize];
        let r = body.rotate(&ps.local(i));
        ps.pos[i] = body.centre + r;
        ps.vel_half[i] = body.vel_half + Vector::new(-r.y, r.x) * body.omega_half;
    }
}

/// Sets every body particle's end-of-step velocity u_c + omega_c x r_ca.
pub fn set_velocities(ps: &mut Particles, bodies: &[Body], members: &Members) {
    for i in members.iter() {
        let body = &bodies[ps.body[i] as usize];
        let r = ps.pos[i] - body.centre;
        ps.vel[i] = body.vel + Vector::new(-r.y, r.x) * body.omega;
    }
}

/// Eqs. 19 and 20: the force and torque on each body from its particles'
/// accelerations, summed in storage order.
pub fn reduce_forces(ps: &Particles, bodies: &mut [Body], members: &Members) {
    for body in bodies.iter_mut() {
        body.force = Vector::zeros();
        body.torque = 0.0;
    }
    for i in members.iter() {
        if ps.kind[i] != Kind::Body {
            continue;
        }
        let body = &mut bodies[ps.body[i] as usize];
        let f = ps.acc[i] * ps.mass[i];
        body.force += f;
        body.torque += cross(&(ps.pos[i] - body.centre), &f);
    }
}
