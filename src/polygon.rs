//! Simple polygons as body outlines (docs/method.md §4): their mass
//! properties, their particle layers and their ghost nodes.
//!
//! A polygon is kept in its body frame: vertices counter-clockwise, the
//! centroid at the origin. Its area, centroid and polar moment follow from
//! the vertices by the shoelace sums
//!   A   = 1/2 sum_i c_i,                     c_i = x_i y_{i+1} - x_{i+1} y_i
//!   x_c = 1/(6A) sum_i (x_i + x_{i+1}) c_i   (and y_c alike)
//!   J_o = 1/12 sum_i c_i (x_i^2 + x_i x_{i+1} + x_{i+1}^2 + y_i^2 + y_i y_{i+1} + y_{i+1}^2)
//! with J_c = J_o - A |x_c|^2 about the centroid.
//!
//! The particle layers: a particle of layer k (0, 1, 2) lies at distance
//! (k + 1/2) dx from the outline, on the part of the outline it is nearest
//! to: along each edge, the points of its offset line that no other edge
//! is nearer to (so at a convex corner the two edges' layers meet on the
//! bisector, and in a thin part the two sides' layers meet half-way);
//! around each reflex (inward) corner, arcs about the vertex fill the fan
//! between the two edges' normals. Each run of such points is divided into
//! cells of length near dx, with a particle at each end and joint; where
//! two come closer than dx/2 (runs meeting at a corner) the later one is
//! left out: no doubled particles. At a sharp convex corner the layers
//! meet further than dx from the vertex; particles on the bisector fill
//! it where none is within 0.7 dx. Each particle carries the area of its
//! cell, the part of the shell (within 3 dx inside the outline) nearer to
//! it than to any other, counted on a lattice of spacing dx/10: the
//! cells tile the shell, whatever the corners.
//!
//! A body particle's ghost node is its mirror through the nearest point of
//! the outline (across the edge along its normal, or through the vertex in
//! a reflex corner's fan).

use crate::dim::{cross, Vector};
use std::collections::HashMap;

/// A simple polygon in its body frame: counter-clockwise, centroid at 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    pub vertices: Vec<Vector>,
}

/// Why a list of vertices is not a simple polygon.
#[derive(Clone, Debug, PartialEq)]
pub enum Refusal {
    /// Fewer than three distinct vertices.
    TooFew(usize),
    /// Two consecutive vertices at the same point (the edge from vertex `i`).
    RepeatedVertex(usize),
    /// Edges `i` and `j` (from vertex i to i + 1) cross or touch.
    SelfIntersecting(usize, usize),
    /// The vertices enclose no area (all on one line).
    NoArea,
}

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Refusal::TooFew(n) => write!(f, "a polygon needs at least 3 vertices, got {n}"),
            Refusal::RepeatedVertex(i) => write!(
                f,
                "vertices {i} and {} are the same point",
                i + 1
            ),
            Refusal::SelfIntersecting(i, j) => write!(
                f,
                "the outline crosses itself: the edge from vertex {i} meets the edge from vertex {j}"
            ),
            Refusal::NoArea => write!(f, "the vertices lie on one line and enclose no area"),
        }
    }
}

/// Whether segments [a, b] and [c, d] meet (crossing or touching).
fn segments_meet(a: &Vector, b: &Vector, c: &Vector, d: &Vector, eps: f64) -> bool {
    let side = |p: &Vector, q: &Vector, r: &Vector| cross(&(q - p), &(r - p));
    let (d1, d2) = (side(c, d, a), side(c, d, b));
    let (d3, d4) = (side(a, b, c), side(a, b, d));
    let proper = ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps))
        && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
    if proper {
        return true;
    }
    // Touching: an end point on the other segment.
    let on = |p: &Vector, q: &Vector, r: &Vector, s: f64| {
        s.abs() <= eps
            && r.x >= p.x.min(q.x) - eps.sqrt()
            && r.x <= p.x.max(q.x) + eps.sqrt()
            && r.y >= p.y.min(q.y) - eps.sqrt()
            && r.y <= p.y.max(q.y) + eps.sqrt()
            && segment_distance(r, p, q) <= eps.sqrt()
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

/// The nearest point to `p` on the segment [a, b].
fn nearest_on_segment(p: &Vector, a: &Vector, b: &Vector) -> Vector {
    let e = b - a;
    let l2 = e.norm_squared();
    let s = if l2 > 0.0 {
        ((p - a).dot(&e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a + e * s
}

fn segment_distance(p: &Vector, a: &Vector, b: &Vector) -> f64 {
    (p - nearest_on_segment(p, a, b)).norm()
}

fn signed_area(v: &[Vector]) -> f64 {
    let n = v.len();
    0.5 * (0..n).map(|i| cross(&v[i], &v[(i + 1) % n])).sum::<f64>()
}

impl Polygon {
    /// The polygon of the vertices `world` (scene coordinates, either
    /// orientation; a last vertex equal to the first is dropped), and its
    /// centroid in the scene: the body frame is the scene's shifted to the
    /// centroid.
    pub fn new(world: &[[f64; 2]]) -> Result<(Polygon, Vector), Refusal> {
        let mut v: Vec<Vector> = world.iter().map(|p| Vector::new(p[0], p[1])).collect();
        if v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        if v.len() < 3 {
            return Err(Refusal::TooFew(v.len()));
        }
        let n = v.len();
        let size = v
            .iter()
            .flat_map(|p| [p.x.abs(), p.y.abs()])
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let eps = 1e-12 * size * size;
        for i in 0..n {
            if (v[(i + 1) % n] - v[i]).norm() <= 1e-12 * size {
                return Err(Refusal::RepeatedVertex(i));
            }
        }
        let on_a_line = v
            .iter()
            .all(|p| cross(&(p - v[0]), &(v[1] - v[0])).abs() <= eps);
        if on_a_line {
            return Err(Refusal::NoArea);
        }
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            for j in i + 1..n {
                let (c, d) = (v[j], v[(j + 1) % n]);
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                if adjacent {
                    // Neighbouring edges share a vertex; they must not fold
                    // back onto each other.
                    let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                    let (e, f) = (p - shared, q - shared);
                    if cross(&e, &f).abs() <= eps && e.dot(&f) > 0.0 {
                        return Err(Refusal::SelfIntersecting(i, j));
                    }
                    continue;
                }
                if segments_meet(&a, &b, &c, &d, eps) {
                    return Err(Refusal::SelfIntersecting(i, j));
                }
            }
        }
        let area = signed_area(&v);
        if area.abs() <= eps {
            return Err(Refusal::NoArea);
        }
        if area < 0.0 {
            v.reverse();
        }
        let a = area.abs();
        let mut c = Vector::zeros();
        for i in 0..n {
            let (p, q) = (v[i], v[(i + 1) % n]);
            c += (p + q) * cross(&p, &q);
        }
        let centroid = c / (6.0 * a);
        let vertices = v.iter().map(|p| p - centroid).collect();
        Ok((Polygon { vertices }, centroid))
    }

    fn edges(&self) -> impl Iterator<Item = (Vector, Vector)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }

    pub fn area(&self) -> f64 {
        signed_area(&self.vertices)
    }

    /// Polar moment of inertia about the centroid per unit mass (m^2).
    pub fn inertia_per_mass(&self) -> f64 {
        let j: f64 = self
            .edges()
            .map(|(p, q)| {
                cross(&p, &q)
                    * (p.x * p.x + p.x * q.x + q.x * q.x + p.y * p.y + p.y * q.y + q.y * q.y)
            })
            .sum::<f64>()
            / 12.0;
        j / self.area()
    }

    pub fn bounding_radius(&self) -> f64 {
        self.vertices.iter().map(|p| p.norm()).fold(0.0, f64::max)
    }

    /// Half extents (x, y) of the bounding box about the centroid of the
    /// polygon turned by `angle`: the larger of each side's reach.
    pub fn extent(&self, angle: f64) -> (f64, f64) {
        self.vertices.iter().fold((0.0, 0.0), |(hx, hy), p| {
            let r = crate::body::rotate(angle, p);
            (f64::max(hx, r.x.abs()), f64::max(hy, r.y.abs()))
        })
    }

    /// Whether `p` is inside (crossing number).
    pub fn inside(&self, p: &Vector) -> bool {
        let mut inside = false;
        for (a, b) in self.edges() {
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// The nearest point of the outline to `p`, and its distance.
    pub fn nearest(&self, p: &Vector) -> (Vector, f64) {
        self.edges()
            .map(|(a, b)| {
                let q = nearest_on_segment(p, &a, &b);
                (q, (p - q).norm())
            })
            .fold((Vector::zeros(), f64::INFINITY), |best, c| {
                if c.1 < best.1 {
                    c
                } else {
                    best
                }
            })
    }

    /// Whether `p` lies inside the polygon grown by `margin`.
    pub fn contains(&self, p: &Vector, margin: f64) -> bool {
        self.inside(p) || (margin > 0.0 && self.nearest(p).1 < margin)
    }

    /// The ghost node of the body particle at `p`: its mirror through the
    /// nearest point of the outline.
    pub fn ghost(&self, p: &Vector) -> Vector {
        self.nearest(p).0 * 2.0 - p
    }

    /// The outline as a closed polyline.
    pub fn outline(&self) -> Vec<Vector> {
        let mut v = self.vertices.clone();
        v.push(self.vertices[0]);
        v
    }

    /// Whether `x`, at distance `d` from the part of the outline it was
    /// placed for, has no part of the outline nearer (within a tolerance).
    fn nearest_at(&self, x: &Vector, d: f64, tol: f64) -> bool {
        self.edges()
            .all(|(a, b)| segment_distance(x, &a, &b) >= d - tol)
    }

    /// The body-frame particle layout: `layers` layers at (k + 1/2) dx
    /// inside the outline, filled along the bisectors of sharp corners,
    /// each particle with its cell's area (see the module's description).
    pub fn layout(&self, dx: f64, layers: usize) -> Vec<(Vector, f64)> {
        let tol = 1e-9 * dx;
        let n = self.vertices.len();
        let mut points: Vec<Vector> = Vec::new();
        for k in 0..layers {
            let d = (k as f64 + 0.5) * dx;
            for i in 0..n {
                let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
                let len = (b - a).norm();
                let t = (b - a) / len;
                let normal = Vector::new(-t.y, t.x);
                let at = |s: f64| a + t * s + normal * d;
                let ok = |s: f64| self.nearest_at(&at(s), d, tol);
                for (s0, s1) in intervals(len, dx, &ok) {
                    nodes(s1 - s0, dx, |s| points.push(at(s0 + s)));
                }
                // A reflex corner at b: arcs about b between the normals.
                let c = self.vertices[(i + 2) % n];
                let t2 = (c - b) / (c - b).norm();
                let turn = cross(&t, &t2).atan2(t.dot(&t2));
                if turn < 0.0 {
                    let phi0 = normal.y.atan2(normal.x);
                    let dir = |phi: f64| b + Vector::new(phi.cos(), phi.sin()) * d;
                    let ok = |s: f64| self.nearest_at(&dir(phi0 - s / d), d, tol);
                    for (s0, s1) in intervals(-turn * d, dx, &ok) {
                        nodes(s1 - s0, dx, |s| points.push(dir(phi0 - (s0 + s) / d)));
                    }
                }
            }
        }
        let mut kept = Lattice::new(dx);
        for p in points {
            if kept.nearest(&p, 0.5 * dx).is_none() {
                kept.push(p);
            }
        }
        // Sharp convex corners: the layers meet on the bisector further
        // from the vertex than dx; fill the bisector towards the vertex
        // where no particle is within 0.7 dx, down to dx/2 from the vertex.
        let depth = layers as f64 * dx;
        for i in 0..n {
            let v = self.vertices[(i + 1) % n];
            let (e1, e2) = (
                (self.vertices[i] - v).normalize(),
                (self.vertices[(i + 2) % n] - v).normalize(),
            );
            if cross(&e2, &e1) <= 0.0 {
                continue; // reflex
            }
            let half = 0.5 * e1.dot(&e2).clamp(-1.0, 1.0).acos();
            let bisector = (e1 + e2).normalize();
            let (lo, hi) = (0.5 * dx, depth / half.sin());
            let steps = (16.0 * (hi - lo) / dx).ceil() as usize;
            for j in 0..=steps {
                let rho = hi - (hi - lo) * j as f64 / steps.max(1) as f64;
                let p = v + bisector * rho;
                let d = self.nearest(&p).1;
                if self.inside(&p) && d < depth && kept.nearest(&p, 0.7 * dx).is_none() {
                    kept.push(p);
                }
            }
        }
        self.cell_areas(kept, dx, depth)
    }

    /// Each particle's cell: the part of the shell (inside, within `depth`
    /// of the outline) nearer to it than to any other particle, its area
    /// counted on a lattice of spacing dx/10.
    fn cell_areas(&self, kept: Lattice, dx: f64, depth: f64) -> Vec<(Vector, f64)> {
        let mut area = vec![0.0; kept.points.len()];
        let fine = 0.1 * dx;
        let (x0, x1, y0, y1) = self.vertices.iter().fold(
            (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
            |(a, b, c, d), q| (a.min(q.x), b.max(q.x), c.min(q.y), d.max(q.y)),
        );
        let (nx, ny) = (
            ((x1 - x0) / fine).ceil() as usize,
            ((y1 - y0) / fine).ceil() as usize,
        );
        for j in 0..ny {
            for i in 0..nx {
                let q = Vector::new(x0 + (i as f64 + 0.5) * fine, y0 + (j as f64 + 0.5) * fine);
                if self.inside(&q) && self.nearest(&q).1 < depth {
                    if let Some(k) = kept.nearest(&q, 3.0 * dx) {
                        area[k] += fine * fine;
                    }
                }
            }
        }
        kept.points.into_iter().zip(area).collect()
    }
}

/// Points with a bucket grid of cell dx, for the nearest one within a radius.
struct Lattice {
    dx: f64,
    points: Vec<Vector>,
    grid: HashMap<(i64, i64), Vec<usize>>,
}

impl Lattice {
    fn new(dx: f64) -> Self {
        Lattice {
            dx,
            points: Vec::new(),
            grid: HashMap::new(),
        }
    }

    fn cell(&self, p: &Vector) -> (i64, i64) {
        (
            (p.x / self.dx).floor() as i64,
            (p.y / self.dx).floor() as i64,
        )
    }

    fn push(&mut self, p: Vector) {
        let c = self.cell(&p);
        self.grid.entry(c).or_default().push(self.points.len());
        self.points.push(p);
    }

    /// The nearest point closer than `radius`, the first of equals.
    fn nearest(&self, p: &Vector, radius: f64) -> Option<usize> {
        let (cx, cy) = self.cell(p);
        let reach = (radius / self.dx).ceil() as i64;
        let mut best: Option<(usize, f64)> = None;
        for gx in cx - reach..=cx + reach {
            for gy in cy - reach..=cy + reach {
                for &j in self.grid.get(&(gx, gy)).into_iter().flatten() {
                    let r = (self.points[j] - p).norm();
                    let better = match best {
                        None => true,
                        Some((b, rb)) => r < rb || (r == rb && j < b),
                    };
                    if r < radius && better {
                        best = Some((j, r));
                    }
                }
            }
        }
        best.map(|b| b.0)
    }
}

/// The sub-intervals of [0, len] where `ok` holds: sampled every dx/16,
/// each end found by bisection.
fn intervals(len: f64, dx: f64, ok: &dyn Fn(f64) -> bool) -> Vec<(f64, f64)> {
    let m = ((16.0 * len / dx).ceil() as usize).max(2);
    let s = |j: usize| len * j as f64 / m as f64;
    let edge = |mut lo: f64, mut hi: f64| {
        // ok(lo) != ok(hi); returns the switch point.
        let want = ok(lo);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if ok(mid) == want {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let mut out = Vec::new();
    let mut start = ok(0.0).then_some(0.0);
    let mut prev = ok(0.0);
    for j in 1..=m {
        let now = ok(s(j));
        if now != prev {
            let x = edge(s(j - 1), s(j));
            if now {
                start = Some(x);
            } else if let Some(s0) = start.take() {
                out.push((s0, x));
            }
        }
        prev = now;
    }
    if let Some(s0) = start {
        out.push((s0, len));
    }
    out
}

/// The nodes of a run of length `len` divided into cells near dx: both
/// ends and the cells' joints (`put(s)`, s along the run); one node at the
/// middle of a run shorter than dx/2.
fn nodes(len: f64, dx: f64, mut put: impl FnMut(f64)) {
    let count = (len / dx).round() as usize;
    if count == 0 {
        put(0.5 * len);
        return;
    }
    let step = len / count as f64;
    for j in 0..=count {
        put(j as f64 * step);
    }
}
