//! Contact between solids (docs/method.md §4.3, eqs. 4.3-4.6): a body
//! meets the tank's walls and the other bodies through a contact pressure
//! on its outline, not through its particles (a body particle feels only
//! fluid).
//!
//! Two surfaces touch when the gap between them closes to the film
//! g = dx/2: the water SPH cannot resolve, as fluid particles keep dx/2
//! from a face; solids that closed the gap completely would crush the
//! particles caught in it. Each body's outline carries contact points, one
//! per arc of length ds at most dx/8. A point at signed distance d from a
//! wall face or another body's surface (negative inside) with
//! delta = g - d > 0 presses on it with
//!   p_n = max(0, k delta - c v_n)                                  (eq. 4.3)
//! along that surface's outward normal n, v_n = (u_point - u_other) . n
//! (negative while they approach), and with friction mu a traction
//!   p_t = min(mu p_n, c |v_t|)  against the sliding velocity v_t   (eq. 4.4)
//! with
//!   k = rho_0 c_0^2 / dx,  c = rho_0 c_0                           (eq. 4.5)
//! the stiffness of a layer of the model fluid one spacing thick, and the
//! fluid's acoustic impedance: the contact is as stiff as the water it
//! replaces and no stiffer, so a resting body sinks into the film by a
//! tiny fraction of dx. Between two bodies each one's points press on the
//! other with k/2 and c/2, so that the two sides of one overlap together
//! carry about what one side against a wall does. The force on a body is
//! the sum of (p_n n + p_t t) ds over its points, its torque the sum of
//! r x that; the sums run in a fixed order. Pairs where nothing can move (a
//! fixed or prescribed body against the tank or another such body) are
//! skipped. The time step resolves the contact spring (eq. 4.6,
//! `Contact::apply`'s frequency).

use crate::body::{rotate, Body, Motion, Shape};
use crate::boundary::Faces;
use crate::dim::{cross, Vector};
use std::f64::consts::PI;

/// The finest spacing of contact points along an outline, in dx.
const POINTS_PER_DX: f64 = 8.0;

/// The gap (m) at which two surfaces touch at spacing `dx`: the film of
/// fluid the particles cannot resolve, dx/2 (docs/method.md §4.3).
pub fn film(dx: f64) -> f64 {
    0.5 * dx
}

/// The contact model of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// k (Pa/m) and c (Pa s/m) of eq. 4.5.
    pub stiffness: f64,
    pub damping: f64,
    /// The gap (m) at which two surfaces touch: the unresolved film, dx/2.
    pub film: f64,
    /// Each body's contact points in its own frame: position and arc length ds (m).
    points: Vec<Vec<(Vector, f64)>>,
    /// Each body's Coulomb friction coefficient.
    friction: Vec<f64>,
    /// The tank's inner faces (`Scene::tank_faces`).
    tank: Option<Faces>,
}

/// What a contact point presses into: its depth, the outward normal of
/// the surface it is inside, and that surface's velocity at the point.
struct Touch {
    depth: f64,
    normal: Vector,
    velocity: Vector,
}

/// The velocity of the body point at world position `p` (half-step values,
/// as the momentum pass sees the body).
fn point_velocity(b: &Body, p: &Vector) -> Vector {
    let r = p - b.centre;
    b.vel_half + Vector::new(-r.y, r.x) * b.omega_half
}

fn moves(b: &Body) -> bool {
    crate::body::is_free(b.translation, b.rotation)
}

/// The contact points of a shape's outline (body frame): arc midpoints,
/// with their arc lengths, at most `dx / POINTS_PER_DX` apart.
pub fn outline_points(shape: &Shape, dx: f64) -> Vec<(Vector, f64)> {
    let ds = dx / POINTS_PER_DX;
    match *shape {
        Shape::Circle { radius } => {
            let n = ((2.0 * PI * radius / ds).ceil() as usize).max(8);
            let arc = 2.0 * PI * radius / n as f64;
            (0..n)
                .map(|i| {
                    let phi = 2.0 * PI * (i as f64 + 0.5) / n as f64;
                    (Vector::new(radius * phi.cos(), radius * phi.sin()), arc)
                })
                .collect()
        }
        _ => {
            let mut out = Vec::new();
            for w in shape.outline().windows(2) {
                let e = w[1] - w[0];
                let len = e.norm();
                let m = (len / ds).ceil().max(1.0) as usize;
                for i in 0..m {
                    let f = (i as f64 + 0.5) / m as f64;
                    out.push((w[0] + e * f, len / m as f64));
                }
            }
            out
        }
    }
}

/// How far the world point `p` lies within `gap` of body `b`'s surface
/// (gap + its depth inside), if it does.
fn near_body(b: &Body, gap: f64, p: &Vector) -> Option<Touch> {
    let q = rotate(-b.angle, &(p - b.centre));
    if q.norm() >= b.shape.bounding_radius() + gap {
        return None;
    }
    let (depth, normal) = match b.shape {
        Shape::Circle { radius } => {
            let r = q.norm();
            if r <= 0.0 {
                return None;
            }
            (gap + radius - r, q / r)
        }
        _ => {
            if !b.shape.contains(&q, gap) {
                return None;
            }
            let (_, nearest, d) = b.shape.surface_point(&q);
            if d <= 0.0 {
                return None;
            }
            if b.shape.contains(&q, 0.0) {
                (gap + d, (nearest - q) / d)
            } else {
                (gap - d, (q - nearest) / d)
            }
        }
    };
    (depth > 0.0).then(|| Touch {
        depth,
        normal: rotate(b.angle, &normal),
        velocity: point_velocity(b, p),
    })
}

/// The deepest face of the tank the world point `p` lies within `gap` of, if any.
fn behind_faces(faces: &Faces, gap: f64, p: &Vector) -> Option<Touch> {
    let mut best: Option<Touch> = None;
    let mut consider = |depth: f64, normal: Vector| {
        if depth > 0.0 && best.as_ref().is_none_or(|b| depth > b.depth) {
            best = Some(Touch {
                depth,
                normal,
                velocity: Vector::zeros(),
            });
        }
    };
    consider(gap - faces.above_floor(p), Vector::new(0.0, 1.0));
    if let Some((back, far)) = faces.inside_sides(p) {
        consider(gap - back, Vector::new(1.0, 0.0));
        consider(gap - far, Vector::new(-1.0, 0.0));
    }
    best
}

/// The contact force and torque on body `b` from the pressure eqs. 4.3-4.4
/// over its points that touch something, with stiffness and damping
/// `k`, `c` and friction `mu`; adds to `stiffness` the sum of k ds over
/// them (the spring the time step must resolve, `Contact::apply`'s frequency).
fn press(
    b: &Body,
    points: &[(Vector, f64)],
    (k, c, mu): (f64, f64, f64),
    touch: impl Fn(&Vector) -> Option<Touch>,
    stiffness: &mut (f64, f64),
) -> (Vector, f64) {
    let (mut force, mut torque) = (Vector::zeros(), 0.0);
    for (local, ds) in points {
        let r = b.rotate(local);
        let p = b.centre + r;
        let Some(t) = touch(&p) else { continue };
        let v = point_velocity(b, &p) - t.velocity;
        let v_n = v.dot(&t.normal);
        let p_n = (k * t.depth - c * v_n).max(0.0);
        let v_t = v - t.normal * v_n;
        let slip = v_t.norm();
        let traction = if slip > 0.0 {
            v_t * (-(mu * p_n).min(c * slip) / slip)
        } else {
            Vector::zeros()
        };
        let f = (t.normal * p_n + traction) * *ds;
        force += f;
        torque += cross(&r, &f);
        let arm = cross(&r, &t.normal);
        stiffness.0 += k * ds;
        stiffness.1 += k * ds * arm * arm;
    }
    (force, torque)
}

impl Contact {
    /// The contact model of bodies laid out at spacing `dx`, in a fluid of
    /// rest density `rho0` and sound speed `c0`, in a tank with `tank`'s
    /// faces (none without a tank); `friction` per body.
    pub fn new(
        bodies: &[Body],
        friction: Vec<f64>,
        dx: f64,
        rho0: f64,
        c0: f64,
        tank: Option<Faces>,
    ) -> Self {
        Contact {
            stiffness: rho0 * c0 * c0 / dx,
            damping: rho0 * c0,
            film: film(dx),
            points: bodies
                .iter()
                .map(|b| outline_points(&b.shape, dx))
                .collect(),
            friction,
            tank,
        }
    }

    /// Sets each body's contact force and torque from the current poses and
    /// half-step velocities; returns the largest contact frequency omega
    /// (rad/s) of a body in contact (0 if none is): sqrt(K / M) and
    /// sqrt(K_theta / N_c) for its free degrees of freedom.
    pub fn apply(&self, bodies: &mut [Body]) -> f64 {
        let n = bodies.len();
        let mut out = vec![(Vector::zeros(), 0.0); n];
        let mut spring = vec![(0.0, 0.0); n];
        let (k, c) = (self.stiffness, self.damping);
        for (i, b) in bodies.iter().enumerate() {
            if !moves(b) {
                continue;
            }
            let mu = self.friction[i];
            if let Some(f) = &self.tank {
                let (hx, hy) = b.shape.extent(b.angle);
                let gap = self.film;
                let near = b.centre.y - hy < f.y0 + gap
                    || b.centre.x - hx < f.x0 + gap
                    || b.centre.x + hx > f.x1 - gap;
                if near {
                    let (fc, tc) = press(
                        b,
                        &self.points[i],
                        (k, c, mu),
                        |p| behind_faces(f, gap, p),
                        &mut spring[i],
                    );
                    out[i].0 += fc;
                    out[i].1 += tc;
                }
            }
        }
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (&bodies[i], &bodies[j]);
                if !(moves(a) || moves(b)) {
                    continue;
                }
                let reach = a.shape.bounding_radius() + b.shape.bounding_radius() + self.film;
                if (a.centre - b.centre).norm() >= reach {
                    continue;
                }
                let mu = 0.5 * (self.friction[i] + self.friction[j]);
                let half = (0.5 * k, 0.5 * c, mu);
                // a's points in b, then b's in a; each reaction goes to the other.
                for (x, y) in [(i, j), (j, i)] {
                    let (px, py) = (&bodies[x], &bodies[y]);
                    let (fc, tc) = press(
                        px,
                        &self.points[x],
                        half,
                        |p| near_body(py, self.film, p),
                        &mut spring[x],
                    );
                    out[x].0 += fc;
                    out[x].1 += tc;
                    // The reaction -f acts on y at the same points: its torque
                    // about y's centre is -(r_y x f) = -(tc + (c_x - c_y) x fc).
                    out[y].0 -= fc;
                    out[y].1 -= tc + cross(&(px.centre - py.centre), &fc);
                }
            }
        }
        let mut omega: f64 = 0.0;
        for ((b, (f, t)), (kt, kr)) in bodies.iter_mut().zip(out).zip(spring) {
            b.contact_force = f;
            b.contact_torque = t;
            if b.translation == Motion::Free {
                omega = omega.max((kt / b.mass).sqrt());
            }
            if b.rotation == Motion::Free {
                omega = omega.max((kr / b.inertia).sqrt());
            }
        }
        omega
    }
}
