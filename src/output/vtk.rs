//! ParaView output: one VTK XML unstructured-grid file (`.vtu`) per frame,
//! and a `.pvd` collection that lists every frame with its time.
//!
//! Each frame holds every particle as a vertex cell at (x, y, 0), in the
//! order of their ids (so a point's index is the same particle in every
//! frame), with the point arrays `pressure` (Pa), `density` (kg/m^3),
//! `velocity` (m/s, z = 0), `kind` (0 fluid, 1 wall, 2 body), `body` (the
//! body's index, -1 for none) and `id`. Values are written as f64, so a
//! frame read back gives the numbers of the run, bit for bit.
//!
//! The arrays are "binary" in VTK's sense: base64 of a UInt64 byte count
//! followed by the little-endian values. They are streamed to the file
//! particle by particle, so a frame costs no memory beyond the id order
//! (vtkio, which the tests use to read frames back, builds the whole file
//! in memory first: at 164k particles it doubled a run's peak memory).

use crate::error::Error;
use crate::particles::Particles;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The folder of the frames inside a run folder, and the collection's name.
pub const FOLDER: &str = "frames";
pub const COLLECTION: &str = "frames.pvd";

/// The file name of frame `index`, relative to the run folder.
pub fn frame_name(index: usize) -> String {
    format!("{FOLDER}/frame_{index:04}.vtu")
}

/// Base64 (RFC 4648, with padding) written as the bytes come.
struct Base64<'a, W: Write> {
    out: &'a mut W,
    pending: [u8; 3],
    n: usize,
}

impl<'a, W: Write> Base64<'a, W> {
    const ALPHABET: &'static [u8; 64] =
        b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

    fn new(out: &'a mut W) -> Self {
        Base64 {
            out,
            pending: [0; 3],
            n: 0,
        }
    }

    fn group(&mut self, len: usize) -> std::io::Result<()> {
        let [a, b, c] = self.pending;
        let v = (a as u32) << 16 | (b as u32) << 8 | c as u32;
        let mut quad = [b'='; 4];
        for (k, q) in quad.iter_mut().enumerate().take(len + 1) {
            *q = Self::ALPHABET[(v >> (18 - 6 * k) & 63) as usize];
        }
        self.out.write_all(&quad)
    }

    fn bytes(&mut self, data: &[u8]) -> std::io::Result<()> {
        for &byte in data {
            self.pending[self.n] = byte;
            self.n += 1;
            if self.n == 3 {
                self.group(3)?;
                self.n = 0;
            }
        }
        Ok(())
    }

    fn finish(mut self) -> std::io::Result<()> {
        if self.n > 0 {
            self.pending[self.n..].fill(0);
            self.group(self.n)?;
        }
        Ok(())
    }
}

/// One `<DataArray>` of `bytes` bytes of values, which `values` writes
/// into the base64 stream after the byte count.
fn data_array<W: Write>(
    out: &mut W,
    attributes: &str,
    bytes: usize,
    values: impl FnOnce(&mut Base64<W>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    write!(out, "        <DataArray {attributes} format=\"binary\">")?;
    let mut b64 = Base64::new(out);
    b64.bytes(&(bytes as u64).to_le_bytes())?;
    values(&mut b64)?;
    b64.finish()?;
    writeln!(out, "</DataArray>")
}

/// A point array: `size` bytes per particle, in `order`, which `put`
/// appends for particle `i`.
fn point_array<W: Write>(
    out: &mut W,
    attributes: &str,
    order: &[u32],
    size: usize,
    put: impl Fn(usize, &mut Vec<u8>),
) -> std::io::Result<()> {
    data_array(out, attributes, order.len() * size, |b| {
        let mut buf = Vec::with_capacity(size);
        for &i in order {
            buf.clear();
            put(i as usize, &mut buf);
            b.bytes(&buf)?;
        }
        Ok(())
    })
}

/// (x, y, 0) as three f64.
fn xyz(buf: &mut Vec<u8>, v: &crate::dim::Vector) {
    for x in [v.x, v.y, 0.0] {
        buf.extend_from_slice(&x.to_le_bytes());
    }
}

fn frame<W: Write>(out: &mut W, title: &str, ps: &Particles) -> std::io::Result<()> {
    let n = ps.len();
    let order = ps.by_id();
    let title = title.replace(['<', '>', '&', '"', '-'], " ");
    writeln!(out, "<?xml version=\"1.0\"?>")?;
    writeln!(out, "<!-- {title} -->")?;
    writeln!(
        out,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    )?;
    writeln!(out, "  <UnstructuredGrid>")?;
    writeln!(
        out,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    )?;
    writeln!(
        out,
        "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">"
    )?;
    let o = &order;
    point_array(out, "type=\"Float64\" Name=\"pressure\"", o, 8, |i, b| {
        b.extend_from_slice(&ps.p[i].to_le_bytes())
    })?;
    point_array(out, "type=\"Float64\" Name=\"density\"", o, 8, |i, b| {
        b.extend_from_slice(&ps.rho[i].to_le_bytes())
    })?;
    let vectors = "type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"";
    point_array(out, vectors, o, 24, |i, b| xyz(b, &ps.vel[i]))?;
    point_array(out, "type=\"UInt8\" Name=\"kind\"", o, 1, |i, b| {
        b.push(ps.kind[i] as u8)
    })?;
    point_array(out, "type=\"Int32\" Name=\"body\"", o, 4, |i, b| {
        let body = match ps.body[i] {
            crate::body::NO_BODY => -1,
            body => body as i32,
        };
        b.extend_from_slice(&body.to_le_bytes())
    })?;
    point_array(out, "type=\"UInt32\" Name=\"id\"", o, 4, |i, b| {
        b.extend_from_slice(&ps.id[i].to_le_bytes())
    })?;
    writeln!(out, "      </PointData>")?;
    writeln!(out, "      <Points>")?;
    let points = "type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"";
    point_array(out, points, o, 24, |i, b| xyz(b, &ps.pos[i]))?;
    writeln!(out, "      </Points>")?;
    writeln!(out, "      <Cells>")?;
    // Cell k is the vertex of point k: connectivity k, offset k + 1,
    // type 1 (VTK_VERTEX).
    let counting = |from: u64| {
        move |b: &mut Base64<W>| (from..from + n as u64).try_for_each(|k| b.bytes(&k.to_le_bytes()))
    };
    data_array(
        out,
        "type=\"Int64\" Name=\"connectivity\"",
        8 * n,
        counting(0),
    )?;
    data_array(out, "type=\"Int64\" Name=\"offsets\"", 8 * n, counting(1))?;
    data_array(out, "type=\"UInt8\" Name=\"types\"", n, |b| {
        (0..n).try_for_each(|_| b.bytes(&[1]))
    })?;
    writeln!(out, "      </Cells>")?;
    writeln!(out, "    </Piece>")?;
    writeln!(out, "  </UnstructuredGrid>")?;
    writeln!(out, "</VTKFile>")?;
    out.flush()
}

/// Writes frame `index` of the particles into `run_dir/frames/`; returns
/// its path. The file is written under a temporary name and renamed, so a
/// frame that exists is complete.
pub fn write(run_dir: &Path, index: usize, title: &str, ps: &Particles) -> Result<PathBuf, Error> {
    let path = run_dir.join(frame_name(index));
    let folder = run_dir.join(FOLDER);
    std::fs::create_dir_all(&folder).map_err(|e| Error::io(&folder, e))?;
    let tmp = folder.join(format!(".frame_{index:04}.vtu.partial"));
    let file = std::fs::File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
    let mut out = std::io::BufWriter::new(file);
    if let Err(e) = frame(&mut out, title, ps) {
        // A broken frame is of no use: free its space (a full disk).
        drop(out);
        std::fs::remove_file(&tmp).ok();
        return Err(Error::io(&tmp, e));
    }
    drop(out);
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
    std::fs::write(&tmp, xml).map_err(|e| {
        std::fs::remove_file(&tmp).ok();
        Error::io(&tmp, e)
    })?;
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
