//! The ParaView frames read back, with an independent reader (vtkio), with
//! exactly the values of the run: the particles' positions, velocities,
//! densities, pressures, kinds, bodies and ids, bit for bit.

use splashdown::dim::Vector;
use splashdown::output::vtk;
use splashdown::particles::{Kind, Particles};
use std::path::Path;
use std::process::Command;
use vtkio::model::{Attribute, DataSet, IOBuffer, Piece, Vtk};

/// One frame as vtkio reads it.
struct Frame {
    points: Vec<[f64; 3]>,
    pressure: Vec<f64>,
    density: Vec<f64>,
    velocity: Vec<[f64; 3]>,
    kind: Vec<u8>,
    body: Vec<i32>,
    id: Vec<u32>,
    cells: usize,
}

fn read(path: &Path) -> Frame {
    let vtk = Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid");
    };
    let Some(Piece::Inline(piece)) = pieces.into_iter().next() else {
        panic!("no inline piece");
    };
    let array = |name: &str| -> IOBuffer {
        piece
            .data
            .point
            .iter()
            .find_map(|a| match a {
                Attribute::DataArray(d) if d.name == name => Some(d.data.clone()),
                _ => None,
            })
            .unwrap_or_else(|| panic!("no point array {name}"))
    };
    let f64s = |b: IOBuffer| match b {
        IOBuffer::F64(v) => v,
        other => panic!("not Float64: {other:?}"),
    };
    let triples = |v: Vec<f64>| v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    Frame {
        points: triples(f64s(piece.points.clone())),
        pressure: f64s(array("pressure")),
        density: f64s(array("density")),
        velocity: triples(f64s(array("velocity"))),
        kind: match array("kind") {
            IOBuffer::U8(v) => v,
            other => panic!("kind: {other:?}"),
        },
        body: match array("body") {
            IOBuffer::I32(v) => v,
            other => panic!("body: {other:?}"),
        },
        id: match array("id") {
            IOBuffer::U32(v) => v,
            other => panic!("id: {other:?}"),
        },
        cells: piece.cells.types.len(),
    }
}

/// Particles with awkward values (NaN, -0, infinities, subnormals), stored
/// out of id order, as a run's reordering leaves them.
fn awkward(n: usize) -> Particles {
    let odd = [
        f64::NAN,
        -0.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        5e-324,
        -1.234_567_890_123_456_7e300,
        std::f64::consts::PI,
    ];
    let mut ps = Particles::default();
    for k in 0..n {
        let kind = [Kind::Fluid, Kind::Wall, Kind::Body][k % 3];
        let v = |j: usize| odd[(k + j) % odd.len()];
        let x = Vector::new(v(0), v(1));
        if kind == Kind::Body {
            ps.push_body(
                (k % 2) as u32,
                Vector::zeros(),
                Vector::zeros(),
                x,
                v(2),
                1.0,
            );
        } else {
            ps.push(kind, x, v(2), 1.0);
        }
        let last = ps.len() - 1;
        ps.vel[last] = Vector::new(v(3), v(4));
        ps.p[last] = v(5);
    }
    let order: Vec<u32> = (0..n as u32).rev().collect();
    ps.permute(&order);
    ps
}

#[test]
fn a_frame_reads_back_bit_for_bit_in_id_order() {
    let tmp = tempfile::tempdir().unwrap();
    // Counts 0 to 4 give every remainder of the base64 groups of 3 bytes.
    for n in [0, 1, 2, 3, 4, 50] {
        let ps = awkward(n);
        let path = vtk::write(tmp.path(), n, "awkward <&> \"values\"", &ps).unwrap();
        let f = read(&path);
        assert_eq!(f.points.len(), n);
        assert_eq!(f.cells, n, "one vertex cell per particle");
        let bits = |x: f64| x.to_bits();
        for (k, id) in f.id.iter().enumerate() {
            assert_eq!(*id as usize, k, "id order");
            let i = ps.id.iter().position(|j| j == id).unwrap();
            let want = |x: f64, y: f64| [bits(x), bits(y), bits(0.0)];
            assert_eq!(f.points[k].map(bits), want(ps.pos[i].x, ps.pos[i].y));
            assert_eq!(f.velocity[k].map(bits), want(ps.vel[i].x, ps.vel[i].y));
            assert_eq!(bits(f.density[k]), bits(ps.rho[i]));
            assert_eq!(bits(f.pressure[k]), bits(ps.p[i]));
            assert_eq!(f.kind[k], ps.kind[i] as u8);
            let body = if ps.kind[i] == Kind::Body {
                ps.body[i] as i32
            } else {
                -1
            };
            assert_eq!(f.body[k], body);
        }
    }
    assert!(
        !std::fs::read_dir(tmp.path().join(vtk::FOLDER))
            .unwrap()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().ends_with(".partial")),
        "no temporary file is left"
    );
}

#[test]
fn a_water_entry_writes_frames_with_the_values_of_its_snapshots() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("entry");
    let scene = format!(
        "{}/scenarios/water_entry_half_buoyant.rhai",
        env!("CARGO_MANIFEST_DIR")
    );
    let status = Command::new(env!("CARGO_BIN_EXE_splashdown"))
        .args(["run", &scene, "--quiet", "--out"])
        .arg(&dir)
        .args(["--set", "dx=0.02", "--set", "t_end=0.42"])
        .status()
        .unwrap();
    assert!(status.success());
    let frames = vtk::read_collection(&dir.join(vtk::COLLECTION)).unwrap();
    // Every 0.025 s from the start (0.301 s after release) and at the
    // snapshots 0.35 and 0.40 s.
    let times: Vec<f64> = frames.iter().map(|f| f.0).collect();
    assert_eq!(frames.len(), 7, "{times:?}");
    assert!(times.windows(2).all(|w| w[0] < w[1]), "{times:?}");
    for snap in ["0.3500", "0.4000"] {
        let t: f64 = snap.parse().unwrap();
        let (_, file) = frames
            .iter()
            .find(|f| (f.0 - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("a frame at the snapshot t = {t}: {times:?}"));
        let frame = read(&dir.join(file));
        let csv = std::fs::read_to_string(dir.join(format!("snapshot_t{snap}.csv"))).unwrap();
        let rows: Vec<Vec<&str>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        assert_eq!(frame.points.len(), rows.len());
        assert!(
            frame.kind.contains(&2) && frame.body.contains(&0),
            "the body is in the frame"
        );
        for (i, r) in rows.iter().enumerate() {
            let v = |k: usize| r[k].parse::<f64>().unwrap();
            assert_eq!(frame.id[i], r[0].parse::<u32>().unwrap());
            let kind = ["fluid", "wall", "body"][frame.kind[i] as usize];
            assert_eq!(kind, r[1]);
            assert_eq!(
                frame.points[i],
                [v(2), v(3), 0.0],
                "position of particle {}",
                r[0]
            );
            assert_eq!(frame.velocity[i], [v(4), v(5), 0.0]);
            assert_eq!(frame.density[i], v(6));
            assert_eq!(frame.pressure[i], v(7));
            assert_eq!(frame.body[i] >= 0, kind == "body");
        }
    }
}
