//! Rigid bodies: free flight against the analytic solution, the particle
//! layout against the shapes' geometry, and a floating body against
//! Archimedes.

mod common;

use common::{column, scene_from};
use splashdown::body::Shape;
use splashdown::output::series;
use splashdown::particles::{Kind, Particles};
use splashdown::simulation::Simulation;
use std::f64::consts::PI;

/// With no fluid a body flies ballistically: the leapfrog is exact for a
/// constant acceleration, so the centre follows x0 + u t, y0 + v t - g t^2/2
/// and the angular velocity stays what it was, to round-off.
#[test]
fn a_body_without_fluid_falls_freely_and_keeps_its_spin() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_from(
        r#"
        spacing(0.01);
        sound_speed(20.0);
        gravity(0.0, -9.81);
        body(#{ shape: "circle", radius: 0.05, x: 0.1, y: 2.0, density: 700.0,
                vx: 0.3, vy: 1.5, omega: 4.0 });
        body(#{ shape: "rectangle", width: 0.2, height: 0.1, x: 3.0, y: 0.0, angle: 0.3,
                density: 300.0, omega: -2.5, translation: "fixed" });
        domain(-10.0, -10.0, 10.0, 10.0);
        run_until(0.6);
        output_every(0.01);
        "#,
        dir.path(),
    );
    let out = common::run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let data = series::read(&dir.path().join("series.csv")).unwrap();
    let t = column(&data, "t");
    let (x, y) = (column(&data, "body_x"), column(&data, "body_y"));
    let (vy, w) = (column(&data, "body_vy"), column(&data, "body_omega"));
    let (fx, fy) = (column(&data, "body_fx"), column(&data, "body_fy"));
    assert_eq!(t.len(), 61);
    for i in 0..t.len() {
        let ti = t[i];
        assert!((x[i] - (0.1 + 0.3 * ti)).abs() < 1e-12, "x at {ti}");
        assert!(
            (y[i] - (2.0 + 1.5 * ti - 0.5 * 9.81 * ti * ti)).abs() < 1e-12,
            "y at {ti}"
        );
        assert!((vy[i] - (1.5 - 9.81 * ti)).abs() < 1e-12, "vy at {ti}");
        assert_eq!(w[i], 4.0);
        assert_eq!((fx[i], fy[i]), (0.0, 0.0), "no fluid, no force");
    }
    // The second body: translation fixed, spinning freely at constant omega.
    let (x2, y2, w2) = (
        column(&data, "body2_x"),
        column(&data, "body2_y"),
        column(&data, "body2_omega"),
    );
    assert!(x2.iter().all(|&v| v == 3.0) && y2.iter().all(|&v| v == 0.0));
    assert!(w2.iter().all(|&v| v == -2.5));
}

/// A body particle feels only fluid (docs/method.md §4; solids touch
/// through the contact): a body sliding down a tank's wall, with no water
/// in the tank, gets no acceleration from the wall particles beside it,
/// neither with each pair once nor with the gather over the full list,
/// while it moves past them (viscosity on, so that an unmasked pair with a
/// wall particle would pull on it) and the walls' own densities change.
#[test]
fn a_body_sliding_down_a_wall_feels_no_wall_particles() {
    let dir = tempfile::tempdir().unwrap();
    let dx: f64 = 0.01;
    let scene = scene_from(
        &format!(
            r#"
        spacing({dx});
        sound_speed(20.0);
        viscosity(1.0e-3);
        gravity(0.0, -9.81);
        tank(0.4, 0.6);
        body(#{{ shape: "circle", radius: 0.05, x: 0.05 + 0.5 * {dx}, y: 0.3, density: 700.0,
                vy: -1.0 }});
        run_until(1.0);
        "#
        ),
        dir.path(),
    );
    for each_pair_once in [true, false] {
        let mut sim = Simulation::new(&scene).unwrap();
        sim.set_each_pair_once(each_pair_once);
        let of_kind = |ps: &Particles, kind: Kind| -> Vec<usize> {
            (0..ps.len()).filter(|&i| ps.kind[i] == kind).collect()
        };
        // The body's outer layer stands about a spacing from the wall's
        // face, 1.5 dx from its first layer: well within the kernel's
        // reach (3.6 dx).
        let ps = &sim.particles;
        let nearest = (of_kind(ps, Kind::Body).iter())
            .map(|&i| ps.pos[i].x)
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1.1 * dx,
            "the body stands {nearest} m off the wall"
        );
        for step in 0..200 {
            sim.step(f64::INFINITY).unwrap();
            let ps = &sim.particles;
            for i in of_kind(ps, Kind::Body) {
                assert_eq!(
                    (ps.acc[i].x, ps.acc[i].y),
                    (0.0, 0.0),
                    "step {step}: a body particle accelerated by the walls \
                     (each pair once: {each_pair_once})"
                );
            }
        }
        // It did pass them: the walls' densities felt it (DBC walls sum
        // every neighbour in the continuity equation).
        let (ps, rho0) = (&sim.particles, sim.pipeline.rho0);
        let moved = (of_kind(ps, Kind::Wall).iter()).any(|&i| ps.rho[i] != rho0);
        assert!(moved, "the walls' densities did not change");
    }
}

/// The three layers of body particles tile the shell between the surface
/// and 3 dx inside it: their cell areas add up to the shell's area, and
/// their second moment to the shell's polar moment within 0.5 %.
#[test]
fn the_particle_layout_reproduces_the_shell_of_the_shape() {
    let dx = 0.005;
    let r = 0.055;
    let ring = Shape::Circle { radius: r }.layout(dx);
    let area: f64 = ring.iter().map(|p| p.1).sum();
    let moment: f64 = ring.iter().map(|p| p.1 * p.0.norm_squared()).sum();
    let ri = r - 3.0 * dx;
    assert!((area - PI * (r * r - ri * ri)).abs() < 1e-12);
    let exact = 0.5 * PI * (r.powi(4) - ri.powi(4));
    assert!(
        (moment / exact - 1.0).abs() < 5e-3,
        "moment {moment} vs {exact}"
    );
    // the outer ring lies dx/2 inside the surface, the spacing along it near dx
    let outer: Vec<_> = ring
        .iter()
        .filter(|p| (p.0.norm() - (r - 0.5 * dx)).abs() < 1e-12)
        .collect();
    let spacing = 2.0 * PI * (r - 0.5 * dx) / outer.len() as f64;
    assert!((spacing / dx - 1.0).abs() < 0.05);

    let (w, h) = (0.2, 0.1);
    let rect = Shape::Rectangle {
        width: w,
        height: h,
    }
    .layout(dx);
    let area: f64 = rect.iter().map(|p| p.1).sum();
    let (wi, hi) = (w - 6.0 * dx, h - 6.0 * dx);
    assert!((area - (w * h - wi * hi)).abs() < 1e-12);
    let moment: f64 = rect.iter().map(|p| p.1 * p.0.norm_squared()).sum();
    let exact = (w * h * (w * w + h * h) - wi * hi * (wi * wi + hi * hi)) / 12.0;
    assert!(
        (moment / exact - 1.0).abs() < 5e-3,
        "moment {moment} vs {exact}"
    );

    // The body's own mass and inertia come from its full shape.
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_from(
        r#"spacing(0.005); sound_speed(20.0);
           body(#{ shape: "circle", radius: 0.055, x: 0.0, y: 0.0, density: 500.0 });
           run_until(0.1);"#,
        dir.path(),
    );
    let b = &scene.bodies[0];
    assert!((b.mass - 500.0 * PI * r * r).abs() < 1e-12);
    assert!((b.inertia - 0.5 * b.mass * r * r).abs() < 1e-12);
}

/// A rectangle half as dense as water, released at half its Archimedes
/// draft in still water, settles near that draft. Tolerance: one particle
/// spacing (dx = 1 cm), the size of the gap that dynamic boundary particles
/// keep between fluid and body (method.md §7), which makes the body act
/// larger and float higher.
#[test]
fn a_light_body_floats_at_its_archimedes_draft() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h, rho_b, depth) = (0.12, 0.08, 500.0, 0.25);
    let draft = rho_b / 1000.0 * h; // 4 cm
    let y_release = depth - 0.5 * draft + 0.5 * h;
    let source = format!(
        r#"
        spacing(0.01);
        viscosity(1.0e-3);
        gravity(0.0, -9.81);
        sound_speed(25.0);
        tank(0.5, 0.4);
        fluid_block(0.0, 0.0, 0.5, {depth});
        body(#{{ shape: "rectangle", width: {w}, height: {h}, x: 0.25, y: {y_release},
                density: {rho_b}, rotation: "fixed" }});
        run_until(2.5);
        output_every(0.01);
        snapshots([2.5]);
        "#
    );
    let scene = scene_from(&source, dir.path());
    let out = common::run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let data = series::read(&dir.path().join("series.csv")).unwrap();
    let t = column(&data, "t");
    let y = column(&data, "body_y");
    let late: Vec<f64> = t
        .iter()
        .zip(&y)
        .filter(|(t, _)| **t >= 1.5)
        .map(|p| *p.1)
        .collect();
    let y_mean = late.iter().sum::<f64>() / late.len() as f64;
    // The free surface far from the body, from the final snapshot: the top
    // of the fluid within 5 cm of the side walls.
    let rows = common::read_snapshot(&dir.path().join("snapshot_t2.5000.csv"));
    let tops: Vec<f64> = rows
        .iter()
        .filter(|(k, r)| k == "fluid" && (r[0] < 0.05 || r[0] > 0.45))
        .map(|(_, r)| r[1])
        .collect();
    let surface = tops.iter().cloned().fold(f64::MIN, f64::max) + 0.005;
    let settled_draft = surface - (y_mean - 0.5 * h);
    eprintln!("settled draft {settled_draft:.4} m, Archimedes {draft} m, surface {surface:.4} m");
    assert!(
        (settled_draft - draft).abs() < 0.01,
        "draft {settled_draft} m, Archimedes {draft} m (surface {surface} m)"
    );
}

/// The fluid lattice meets a box whose faces lie on its half-spacing at
/// dx/2 on every side (`setup::SURFACE_TIE`): the floating box of the
/// stability suite, centred between two columns with its bottom face on
/// a half-spacing, gets the row of fluid beneath it and a column beside
/// each side face, mirror images of each other, so that at rest it feels
/// no sideways force but round-off. (Round-off in the sites' coordinates
/// once decided: the box lost the row beneath it and the column on its
/// left, and started with a sideways push of a tenth of its weight.)
#[test]
fn the_lattice_meets_a_box_at_half_a_spacing_on_every_side() {
    let dir = tempfile::tempdir().unwrap();
    let dx = 0.01;
    let body = r#"shape: "rectangle", width: 0.2, height: 0.1, x: 0.3, y: 0.25, density: 500.0"#;
    let source = still_tank(r#"boundary("dbc");"#, 0.6, 0.25, body);
    let scene = scene_from(&source, dir.path());
    let ps = splashdown::setup::particles(&scene);
    let fluid: Vec<[f64; 2]> = (0..ps.len())
        .filter(|&i| ps.kind[i] == splashdown::particles::Kind::Fluid)
        .map(|i| [ps.pos[i].x, ps.pos[i].y])
        .collect();
    // The nearest fluid centre to each face the water touches.
    let beside = |p: &[f64; 2]| p[1] > 0.2 && p[1] < 0.25;
    let below = |p: &[f64; 2]| p[0] > 0.2 && p[0] < 0.4 && p[1] < 0.2;
    let gap =
        |d: &dyn Fn(&[f64; 2]) -> Option<f64>| fluid.iter().filter_map(d).fold(f64::MAX, f64::min);
    let left = gap(&|p| (beside(p) && p[0] < 0.2).then(|| 0.2 - p[0]));
    let right = gap(&|p| (beside(p) && p[0] > 0.4).then(|| p[0] - 0.4));
    let bottom = gap(&|p| below(p).then(|| 0.2 - p[1]));
    for (face, g) in [("left", left), ("right", right), ("bottom", bottom)] {
        assert!(
            (g - 0.5 * dx).abs() < 1e-9,
            "fluid {g} m from the box's {face} face, expected dx/2"
        );
    }
    // Mirror images through x = 0.3, to round-off.
    let key = |x: f64, y: f64| ((x * 1e8).round() as i64, (y * 1e8).round() as i64);
    let mut sites: Vec<_> = fluid.iter().map(|p| key(p[0], p[1])).collect();
    let mut mirrored: Vec<_> = fluid.iter().map(|p| key(0.6 - p[0], p[1])).collect();
    sites.sort_unstable();
    mirrored.sort_unstable();
    assert_eq!(
        sites, mirrored,
        "the fluid is not mirror-symmetric about the box"
    );
    // At rest, the sideways force is round-off of the 98 N/m weight.
    let out = common::run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    let data = series::read(&dir.path().join("series.csv")).unwrap();
    let fx = column(&data, "body_fx")[0];
    assert!(
        fx.abs() < 1e-6,
        "sideways force {fx} N/m on the box at rest"
    );
}

/// The slamming outputs of a fixed, submerged square (Adami boundary, so
/// the surface pressure is the wall pressure extrapolated from the fluid):
/// `body1_pressure_t<time>.csv` holds the 36 particles of the outermost
/// layer ordered by arc length, and at the start, in hydrostatic water,
/// each one's pressure is rho0 g times its depth (the particle lies dx/2
/// inside the outline) within 1 % of the pressure at the body's bottom.
/// (Later the water still rings from the release, so only the start is
/// held to hydrostatics.) The summary's peak vertical force, taken over
/// every step, is at least every output row's `body_fy`, and equals the row
/// at its time when that time is an output instant.
#[test]
fn the_surface_pressure_and_the_peak_force_of_a_submerged_body() {
    let dir = tempfile::tempdir().unwrap();
    let (dx, depth, rho0, g) = (0.01, 0.3, 1000.0, 9.81);
    let source = r#"
        spacing(0.01);
        boundary("adami");
        viscosity(1.0e-3);
        gravity(0.0, -9.81);
        sound_speed(25.0);
        tank(0.4, 0.4);
        fluid_block(0.0, 0.0, 0.4, 0.3);
        body(#{ shape: "rectangle", width: 0.1, height: 0.1, x: 0.2, y: 0.15,
                density: 1000.0, translation: "fixed", rotation: "fixed" });
        run_until(0.1);
        output_every(0.01);
        snapshots([0.0, 0.1]);
        "#;
    let scene = scene_from(source, dir.path());
    let out = common::run_in(&scene, dir.path());
    assert!(out.healthy, "{:?}", out.summary.reason);
    for t in ["0.0000", "0.1000"] {
        let name = format!("body1_pressure_t{t}");
        assert!(out.summary.outputs.contains(&format!("{name}.csv")));
        assert!(dir.path().join(format!("{name}.png")).is_file());
        let (cols, rows) = series::read(&dir.path().join(format!("{name}.csv"))).unwrap();
        assert_eq!(cols, ["s", "x", "y", "p", "id"]);
        assert_eq!(rows.len(), 36, "the outer ring of a 10 x 10 square");
        assert!(rows.windows(2).all(|w| w[0][0] < w[1][0]), "s increases");
        assert!(
            rows[0][0] > 0.0 && rows[35][0] < 0.4,
            "s within the perimeter"
        );
        if t != "0.0000" {
            continue;
        }
        let mut worst: f64 = 0.0;
        for r in &rows {
            let (x, y, p) = (r[1], r[2], r[3]);
            // The particle's height: dx/2 above the bottom face, below the
            // top face, level with its point on a side.
            let y_particle = if (y - 0.1).abs() < 1e-9 {
                y + 0.5 * dx
            } else if (y - 0.2).abs() < 1e-9 {
                y - 0.5 * dx
            } else {
                assert!((x - 0.15).abs() < 1e-9 || (x - 0.25).abs() < 1e-9);
                y
            };
            worst = worst.max((p - rho0 * g * (depth - y_particle)).abs());
        }
        let p_bottom = rho0 * g * (depth - 0.1);
        eprintln!("largest departure from hydrostatics {worst:.1} Pa of {p_bottom:.0} Pa");
        assert!(worst < 0.01 * p_bottom, "{worst} Pa");
    }

    let peaks = &out.summary.bodies;
    assert_eq!(peaks.len(), 1);
    let peak = &peaks[0];
    assert_eq!((peak.body, peak.column.as_str()), (1, "body_fy"));
    let data = series::read(&dir.path().join("series.csv")).unwrap();
    let (t, fy) = (column(&data, "t"), column(&data, "body_fy"));
    let row_max = fy.iter().cloned().fold(f64::MIN, f64::max);
    eprintln!(
        "peak F_y {} N/m at t = {} s; largest output row {row_max} N/m",
        peak.peak_vertical_force, peak.t
    );
    assert!(peak.peak_vertical_force >= row_max);
    assert!((0.0..=0.1 + 1e-12).contains(&peak.t));
    if let Some(i) = t.iter().position(|&ti| ti == peak.t) {
        assert_eq!(fy[i], peak.peak_vertical_force);
    }
    // The water rings: the peak is well above the buoyancy rho0 g A.
    assert!(peak.peak_vertical_force > rho0 * g * 0.01);
}

/// Only wall and body particles have a frame (`Particles::solids`: a
/// body-frame offset and a ghost node): fluid particles have no entry,
/// each wall or body particle has its own, and the entry stays the
/// particle's when a neighbour rebuild reorders the arrays (the table is
/// not reordered; each particle's `solid` travels with it).
#[test]
fn only_wall_and_body_particles_carry_a_frame_and_keep_it_when_reordered() {
    use splashdown::particles::{Kind, NO_SOLID};
    let dir = tempfile::tempdir().unwrap();
    let models = r#"boundary("mdbc"); density_diffusion("fourtakas", 0.1);"#;
    let body = r#"shape: "circle", radius: 0.05, x: 0.3, y: 0.3, density: 500.0"#;
    let scene = scene_from(&still_tank(models, 0.6, 0.25, body), dir.path());
    let bodies = splashdown::setup::bodies(&scene);
    let mut ps = splashdown::setup::particles(&scene);
    let (fluid, wall, body) = ps.count_by_kind();
    assert!(fluid > 0 && wall > 0 && body > 0);
    assert_eq!(ps.solids.local.len(), wall + body);
    let mut seen = vec![false; wall + body];
    for i in 0..ps.len() {
        let s = ps.solid[i];
        if ps.kind[i] == Kind::Fluid {
            assert_eq!(s, NO_SOLID, "fluid particle {i} has a frame");
        } else {
            assert!(
                !std::mem::replace(&mut seen[s as usize], true),
                "entry {s} shared"
            );
        }
    }
    let frame_by_id = |ps: &splashdown::particles::Particles| {
        let mut v: Vec<_> = (0..ps.len())
            .filter(|&i| ps.kind[i] != Kind::Fluid)
            .map(|i| (ps.id[i], ps.local(i), ps.ghost(i), ps.pos[i]))
            .collect();
        v.sort_by_key(|f| f.0);
        v
    };
    let before = frame_by_id(&ps);
    let (_, order) = splashdown::neighbours::Neighbours::build(&mut ps, 0.036);
    assert!(order.iter().enumerate().any(|(i, &o)| o as usize != i));
    assert_eq!(frame_by_id(&ps), before);
    // A body particle sits at its body's centre plus its offset.
    let centre = bodies[0].centre;
    for i in (0..ps.len()).filter(|&i| ps.kind[i] == Kind::Body) {
        let off = (centre + ps.local(i) - ps.pos[i]).norm();
        assert!(off < 1e-12, "body particle {i} is {off} m off its place");
    }
}

/// Where a submerged circle's rings of fluid meet the lattice (a site is
/// the lattice's if it lies at least `outer` = R + 4 dx from the centre),
/// the lattice kept is mirror-symmetric about the circle's vertical axis,
/// and about its horizontal one, whether the centre lies on a lattice
/// site (sites at exactly `outer` from it, ties that round-off must not
/// decide) or between sites.
#[test]
fn the_lattice_around_a_circles_rings_is_mirror_symmetric() {
    use splashdown::particles::Kind;
    let dir = tempfile::tempdir().unwrap();
    let dx = 0.01;
    // Centre on a site ((i + 1/2) dx), and on a lattice node (i dx).
    for (cx, cy, radius) in [
        (0.305, 0.155, 0.05),
        (0.3, 0.15, 0.05),
        (0.305, 0.155, 0.04),
    ] {
        let body =
            format!(r#"shape: "circle", radius: {radius}, x: {cx}, y: {cy}, density: 1000.0"#);
        let source = still_tank(r#"boundary("adami");"#, 0.61, 0.31, &body);
        let scene = scene_from(&source, dir.path());
        let ps = splashdown::setup::particles(&scene);
        let outer = radius + splashdown::setup::FLUID_RINGS as f64 * dx;
        let key = |x: f64, y: f64| ((x * 1e7).round() as i64, (y * 1e7).round() as i64);
        let lattice: Vec<(f64, f64)> = (0..ps.len())
            .filter(|&i| ps.kind[i] == Kind::Fluid)
            .map(|i| (ps.pos[i].x - cx, ps.pos[i].y - cy))
            .filter(|(x, y)| (x * x + y * y).sqrt() > outer - 0.25 * dx)
            // A window around the circle, clear of the walls and surface,
            // its edges between the lattice's rows and columns.
            .filter(|(x, y)| x.abs() < 0.2475 && y.abs() < 0.1375)
            .collect();
        let sites: std::collections::BTreeSet<_> = lattice.iter().map(|p| key(p.0, p.1)).collect();
        assert!(sites.len() > 500, "{} sites", sites.len());
        for (axis, mirror) in [("vertical", (-1, 1)), ("horizontal", (1, -1))] {
            let lonely: Vec<_> = (sites.iter())
                .filter(|(x, y)| !sites.contains(&(mirror.0 * x, mirror.1 * y)))
                .take(6)
                .collect();
            assert!(
                lonely.is_empty(),
                "centre ({cx}, {cy}), R = {radius}: sites (1e-7 m from the centre) without a \
                 mirror image across the {axis} axis: {lonely:?}"
            );
        }
    }
}

/// A scene of still water `depth` deep in a tank `width` wide (and 0.4 m
/// high) at dx = 1 cm, with the boundary and stabiliser lines `models` and
/// one body of the keys `body`, run for a millisecond.
fn still_tank(models: &str, width: f64, depth: f64, body: &str) -> String {
    format!(
        r#"
        spacing(0.01);
        viscosity(1.0e-3);
        gravity(0.0, -9.81);
        sound_speed(25.0);
        {models}
        tank({width}, 0.4);
        fluid_block(0.0, 0.0, {width}, {depth});
        body(#{{ {body} }});
        run_until(0.001);
        output_every(0.001);
    "#
    )
}
