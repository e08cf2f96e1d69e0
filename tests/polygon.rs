//! Polygon bodies: mass properties against the closed forms, the particle
//! layers against the shell they stand for (no gaps, no doubled particles,
//! sharp and reflex corners), the ghost nodes, and the refusals.

mod common;

use common::{refusal, scene_from};
use splashdown::body::{Shape, LAYERS};
use splashdown::dim::Vector;
use splashdown::polygon::{Polygon, Refusal};

/// The free-fall wedge of the wedge entry scene: keel at the origin, 1.2 m
/// breadth, 25 degrees deadrise (a 25-degree corner at each chine).
fn wedge() -> Vec<[f64; 2]> {
    let h = 0.6 * 25f64.to_radians().tan();
    vec![[0.0, 0.0], [0.6, h], [-0.6, h]]
}

/// An L (concave: one reflex corner), clockwise.
fn ell() -> Vec<[f64; 2]> {
    vec![
        [0.0, 0.0],
        [0.0, 0.3],
        [0.1, 0.3],
        [0.1, 0.1],
        [0.25, 0.1],
        [0.25, 0.0],
    ]
}

/// Area, centroid and polar moment: a triangle (A = b h / 2, centroid at
/// the vertices' mean, J = A (a^2 + b^2 + c^2) / 36 with a, b, c its sides),
/// and an L as the sum of its two rectangles (parallel axis theorem).
#[test]
fn mass_properties_follow_from_the_vertices() {
    let (p, c) = Polygon::new(&wedge()).unwrap();
    let h = 0.6 * 25f64.to_radians().tan();
    assert!((p.area() - 0.6 * h).abs() < 1e-14);
    assert!((c - Vector::new(0.0, 2.0 * h / 3.0)).norm() < 1e-14);
    let sides = [1.2f64, (0.36 + h * h).sqrt(), (0.36 + h * h).sqrt()];
    let j = p.area() * sides.iter().map(|s| s * s).sum::<f64>() / 36.0;
    assert!((p.inertia_per_mass() * p.area() / j - 1.0).abs() < 1e-12);

    let (l, c) = Polygon::new(&ell()).unwrap();
    // two rectangles: [0, 0.1] x [0, 0.3] and [0.1, 0.25] x [0, 0.1]
    let parts = [(0.1, 0.3, 0.05, 0.15), (0.15, 0.1, 0.175, 0.05)];
    let area: f64 = parts.iter().map(|r| r.0 * r.1).sum();
    let cx = parts.iter().map(|r| r.0 * r.1 * r.2).sum::<f64>() / area;
    let cy = parts.iter().map(|r| r.0 * r.1 * r.3).sum::<f64>() / area;
    let jc: f64 = parts
        .iter()
        .map(|&(w, h, x, y)| w * h * ((w * w + h * h) / 12.0 + (x - cx).powi(2) + (y - cy).powi(2)))
        .sum();
    assert!((l.area() - area).abs() < 1e-14, "clockwise input turned");
    assert!((c - Vector::new(cx, cy)).norm() < 1e-14);
    assert!((l.inertia_per_mass() * area / jc - 1.0).abs() < 1e-12);
    // A square as a polygon has the rectangle's properties.
    let (sq, _) = Polygon::new(&[[0.0, 0.0], [0.2, 0.0], [0.2, 0.1], [0.0, 0.1]]).unwrap();
    let rect = Shape::Rectangle {
        width: 0.2,
        height: 0.1,
    };
    assert!((sq.area() - rect.area()).abs() < 1e-15);
    assert!((sq.inertia_per_mass() - rect.inertia_per_mass()).abs() < 1e-15);
}

/// The layers tile the shell, the points within 3 dx of the outline inside
/// it: counted on a grid of spacing dx/20, the cells' areas add up to the
/// shell's within 1 %; no two particles are closer than dx/2; every point
/// of the shell has a particle within dx, so no hole a fluid particle fits
/// in (a square lattice: 0.71 dx; measured 0.96 dx beside the wedge's
/// 25-degree chines, where the layers crowd); every particle is inside, between
/// dx/10 (the bisector of a sharp corner) and 3 dx from the outline.
#[test]
fn the_layers_tile_the_shell_without_gaps_or_doubled_particles() {
    let dx = 0.01;
    for (name, v) in [("wedge", wedge()), ("ell", ell())] {
        let (p, _) = Polygon::new(&v).unwrap();
        let layout = p.layout(dx, LAYERS);
        let total: f64 = layout.iter().map(|q| q.1).sum();
        let depth = LAYERS as f64 * dx;
        let (x0, x1, y0, y1) = p.vertices.iter().fold(
            (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
            |(a, b, c, d), q| (a.min(q.x), b.max(q.x), c.min(q.y), d.max(q.y)),
        );
        let fine = dx / 20.0;
        let (mut shell, mut worst_gap) = (0.0, 0.0f64);
        let mut y = y0 + 0.5 * fine;
        while y < y1 {
            let mut x = x0 + 0.5 * fine;
            while x < x1 {
                let q = Vector::new(x, y);
                if p.inside(&q) && p.nearest(&q).1 < depth {
                    shell += fine * fine;
                    let gap = layout
                        .iter()
                        .map(|r| (r.0 - q).norm())
                        .fold(f64::MAX, f64::min);
                    worst_gap = worst_gap.max(gap);
                }
                x += fine;
            }
            y += fine;
        }
        assert!(
            (total / shell - 1.0).abs() < 0.01,
            "{name}: cells {total} vs shell {shell}"
        );
        assert!(worst_gap < dx, "{name}: a gap of {worst_gap} m");
        for (i, a) in layout.iter().enumerate() {
            assert!(p.inside(&a.0), "{name}: particle {i} outside");
            let d = p.nearest(&a.0).1 / dx;
            assert!(
                (0.1..LAYERS as f64).contains(&d),
                "{name}: particle {i} at {d} dx"
            );
            for b in &layout[..i] {
                assert!((a.0 - b.0).norm() >= 0.5 * dx, "{name}: doubled at {i}");
            }
        }
    }
}

/// A particle's ghost node mirrors it through the nearest outline point:
/// outside the polygon, twice the particle's distance from the outline
/// away, across the outer edge for a particle of the wedge's flank.
#[test]
fn ghost_nodes_mirror_the_particles_across_the_outline() {
    let dx = 0.01;
    let (p, _) = Polygon::new(&ell()).unwrap();
    for (x, _) in p.layout(dx, LAYERS) {
        let g = p.ghost(&x);
        assert!(!p.inside(&g));
        assert!(((g - x).norm() - 2.0 * p.nearest(&x).1).abs() < 1e-12);
    }
    let (w, c) = Polygon::new(&wedge()).unwrap();
    let flank = Vector::new(0.3, 0.3 * 25f64.to_radians().tan() + 0.5 * dx) - c;
    let g = w.ghost(&flank);
    let n = Vector::new(25f64.to_radians().sin(), -25f64.to_radians().cos());
    assert!(
        (g - flank).normalize().dot(&n) > 1.0 - 1e-6,
        "along the normal"
    );
}

/// Too few vertices, a crossing outline and a polygon outside the tank are
/// refused at the body's line, saying what to change.
#[test]
fn bad_polygons_are_refused_at_their_line() {
    let base = "spacing(0.01);\nsound_speed(20.0);\ntank(1.0, 1.0);\n";
    let cases = [
        (
            "body(#{ shape: \"polygon\", vertices: [[0.1, 0.1], [0.2, 0.1]], density: 500.0 });",
            "at least 3 vertices",
        ),
        (
            "body(#{ shape: \"polygon\", vertices: [[0.1, 0.1], [0.3, 0.3], [0.3, 0.1], [0.1, 0.3]], density: 500.0 });",
            "crosses itself",
        ),
        (
            "body(#{ shape: \"polygon\", vertices: [[0.8, 0.1], [1.2, 0.1], [1.0, 0.3]], density: 500.0 });",
            "not inside the tank",
        ),
        (
            "body(#{ shape: \"polygon\", vertices: [[0.1, 0.1], [0.2, 0.1], [0.3, 0.1]], density: 500.0 });",
            "enclose no area",
        ),
        (
            "body(#{ shape: \"polygon\", vertices: [[0.1, 0.1], [0.2, 0.1], [0.2, 0.2]], x: 0.1, density: 500.0 });",
            "has no `x`",
        ),
        (
            "body(#{ shape: \"polygon\", vertices: [[0.1, 0.1], [0.2], [0.2, 0.2]], density: 500.0 });",
            "vertex 1",
        ),
    ];
    for (body, words) in cases {
        let e = refusal(&format!("{base}{body}\nrun_until(0.1);\n"));
        assert_eq!(e.line, Some(4), "{body}: {e}");
        assert!(e.to_string().contains(words), "{body}: {e}");
    }
    assert_eq!(
        Polygon::new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]).unwrap_err(),
        Refusal::SelfIntersecting(1, 3)
    );
}

/// A polygon body's mass comes from its density and area, its centre is
/// the centroid, and its particles are laid out: the wedge in a scene.
#[test]
fn a_polygon_body_is_placed_at_its_centroid() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_from(
        r#"spacing(0.02); sound_speed(20.0);
           body(#{ shape: "polygon", vertices: [[1.0, 1.0], [1.6, 1.2798], [0.4, 1.2798]], density: 500.0 });
           run_until(0.1);"#,
        dir.path(),
    );
    let b = &scene.bodies[0];
    assert!((b.centre[1] - (1.0 + 2.0 * 0.2798 / 3.0)).abs() < 1e-12);
    assert!((b.centre[0] - 1.0).abs() < 1e-12);
    assert!((b.mass - 500.0 * 0.6 * 0.2798).abs() < 1e-9);
    let ps = splashdown::setup::particles(&scene);
    assert!(ps.count_by_kind().2 > 100);
}
