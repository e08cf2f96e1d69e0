//! ParaView output: one VTK XML unstructured-grid file (`.vtu`) per frame,
//! and a `.pvd` collection that lists every frame with its time.
//!
//! Each frame holds every particle as a vertex cell at (x, y, 0), in the
//! order of their ids (so a point's index is the same particle in every
//! frame), with the point arrays `pressure` (Pa), `density` (kg/m^3),
//! `velocity` (m/s, z = 0), `kind` (0 fluid, 1 wall, 2 body), `body` (the
//! body's index, -1 for none) and `id`. Values are written as f64, so a
//! frame read back gives the numbers of the run.

use crate::error::Error;
use crate::particles::Particles;
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, IOBuffer, Piece,
    UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};

/// The folder of the frames inside a run folder, and the collection's name.
pub const FOLDER: &str = "frames";
pub const COLLECTION: &str = "frames.pvd";

/// One frame's particles, as written and as read back.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// (x, y) of each point.
    pub points: Vec<[f64; 2]>,
    pub pressure: Vec<f64>,
    pub density: Vec<f64>,
    pub velocity: Vec<[f64; 2]>,
    pub kind: Vec<u8>,
    pub body: Vec<i32>,
    pub id: Vec<u32>,
}

impl Frame {
    /// The particles in id order.
    pub fn of(ps: &Particles) -> Frame {
        let mut order: Vec<usize> = (0..ps.len()).collect();
        order.sort_by_key(|&i| ps.id[i]);
        Frame {
            points: order.iter().map(|&i| [ps.pos[i].x, ps.pos[i].y]).collect(),
            pressure: order.iter().map(|&i| ps.p[i]).collect(),
            density: order.iter().map(|&i| ps.rho[i]).collect(),
            velocity: order.iter().map(|&i| [ps.vel[i].x, ps.vel[i].y]).collect(),
            kind: order.iter().map(|&i| ps.kind[i] as u8).collect(),
            body: order
                .iter()
                .map(|&i| match ps.body[i] {
                    crate::body::NO_BODY => -1,
                    b => b as i32,
                })
                .collect(),
            id: order.iter().map(|&i| ps.id[i]).collect(),
        }
    }

    fn into_vtk(self, title: String) -> Vtk {
        let n = self.points.len();
        let xyz =
            |v: &[[f64; 2]]| -> Vec<f64> { v.iter().flat_map(|p| [p[0], p[1], 0.0]).collect() };
        let points = xyz(&self.points);
        let velocity = xyz(&self.velocity);
        let point = vec![
            Attribute::scalars("pressure", 1).with_data(self.pressure),
            Attribute::scalars("density", 1).with_data(self.density),
            Attribute::vectors("velocity").with_data(velocity),
            Attribute::scalars("kind", 1).with_data(self.kind),
            Attribute::scalars("body", 1).with_data(self.body),
            Attribute::scalars("id", 1).with_data(self.id),
        ];
        Vtk {
            version: Version::new(),
            title,
            byte_order: ByteOrder::LittleEndian,
            file_path: None,
            data: DataSet::inline(UnstructuredGridPiece {
                points: points.into(),
                cells: Cells {
                    cell_verts: VertexNumbers::XML {
                        connectivity: (0..n as u64).collect(),
                        offsets: (1..=n as u64).collect(),
                    },
                    types: vec![CellType::Vertex; n],
                },
                data: Attributes {
                    point,
                    cell: Vec::new(),
                },
            }),
        }
    }

    /// Reads a frame written by `write`.
    pub fn read(path: &Path) -> Result<Frame, Error> {
        let bad = |msg: String| Error::Output(format!("{}: {msg}", path.display()));
        let vtk = Vtk::import(path).map_err(|e| bad(format!("cannot read the VTK file: {e}")))?;
        let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
            return Err(bad("not an unstructured grid".into()));
        };
        let Some(Piece::Inline(piece)) = pieces.into_iter().next() else {
            return Err(bad("no inline piece".into()));
        };
        let array = |name: &str| -> Result<IOBuffer, Error> {
            piece
                .data
                .point
                .iter()
                .find_map(|a| match a {
                    Attribute::DataArray(d) if d.name == name => Some(d.data.clone()),
                    _ => None,
                })
                .ok_or_else(|| bad(format!("no point array \"{name}\"")))
        };
        let f64s = |b: IOBuffer, name: &str| match b {
            IOBuffer::F64(v) => Ok(v),
            _ => Err(bad(format!("\"{name}\" is not Float64"))),
        };
        let pairs = |v: Vec<f64>| v.chunks_exact(3).map(|c| [c[0], c[1]]).collect();
        let points = match &piece.points {
            IOBuffer::F64(v) => pairs(v.clone()),
            _ => return Err(bad("the points are not Float64".into())),
        };
        Ok(Frame {
            points,
            pressure: f64s(array("pressure")?, "pressure")?,
            density: f64s(array("density")?, "density")?,
            velocity: pairs(f64s(array("velocity")?, "velocity")?),
            kind: match array("kind")? {
                IOBuffer::U8(v) => v,
                _ => return Err(bad("\"kind\" is not UInt8".into())),
            },
            body: match array("body")? {
                IOBuffer::I32(v) => v,
                _ => return Err(bad("\"body\" is not Int32".into())),
            },
            id: match array("id")? {
                IOBuffer::U32(v) => v,
                _ => return Err(bad("\"id\" is not UInt32".into())),
            },
        })
    }
}

/// The file name of frame `index`, relative to the run folder.
pub fn frame_name(index: usize) -> String {
    format!("{FOLDER}/frame_{index:04}.vtu")
}

/// Writes frame `index` of the particles into `run_dir/frames/`; returns
/// its path. The file is written under a temporary name and renamed, so a
/// frame that exists is complete.
pub fn write(run_dir: &Path, index: usize, title: &str, ps: &Particles) -> Result<PathBuf, Error> {
    let path = run_dir.join(frame_name(index));
    let folder = run_dir.join(FOLDER);
    std::fs::create_dir_all(&folder).map_err(|e| Error::io(&folder, e))?;
    let tmp = folder.join(format!(".frame_{index:04}.partial.vtu"));
    Frame::of(ps)
        .into_vtk(title.to_string())
        .export(&tmp)
        .map_err(|e| Error::Output(format!("{}: cannot write the VTK file: {e}", tmp.display())))?;
    std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))?;
    Ok(path)
}

/// Writes `run_dir/frames.pvd`, the collection of the frames (time, file
/// relative to the run folder), atomically.
pub fn write_collection(run_dir: &Path, frames: &[(f64, String)]) -> Result<PathBuf, Error> {
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in frames {
        xml +=
            &format!("    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{file}\"/>\n");
    }
    xml += "  </Collection>\n</VTKFile>\n";
    let path = run_dir.join(COLLECTION);
    let tmp = run_dir.join(format!(".{COLLECTION}.partial"));
    std::fs::write(&tmp, xml).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))?;
    Ok(path)
}

/// Reads a `.pvd` collection back: (time, file) of each frame.
pub fn read_collection(path: &Path) -> Result<Vec<(f64, String)>, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let attr = |line: &str, key: &str| -> Option<String> {
        let start = line.find(&format!("{key}=\""))? + key.len() + 2;
        let end = start + line[start..].find('"')?;
        Some(line[start..end].to_string())
    };
    text.lines()
        .filter(|l| l.trim_start().starts_with("<DataSet"))
        .map(|l| {
            let t = attr(l, "timestep").and_then(|t| t.parse().ok());
            match (t, attr(l, "file")) {
                (Some(t), Some(f)) => Ok((t, f)),
                _ => Err(Error::Output(format!(
                    "{}: a DataSet entry without timestep or file: {l}",
                    path.display()
                ))),
            }
        })
        .collect()
}
