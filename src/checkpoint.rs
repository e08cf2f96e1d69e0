//! Restart checkpoints: the whole state of a run, written so that a crash
//! or a kill never leaves a broken one, and read back bit for bit.
//!
//! A checkpoint is one file, `checkpoints/checkpoint_<step>.bin` in the
//! run folder:
//!
//! ```text
//! MAGIC (16 bytes) | format version (u64) | payload length (u64) | payload | FNV-1a 64 of payload (u64)
//! ```
//!
//! all little-endian. The payload is a sequence of fields written by
//! [`Encoder`] and read in the same order by [`Decoder`]: f64 values as
//! their bits, so a resumed run continues from exactly the state it left.
//! What goes in is decided by the owners of the state (`Simulation::save`,
//! `run`); this module knows only the file.
//!
//! Atomicity: the file is streamed under a temporary name in the same
//! folder, synced, and renamed into place (a rename within a folder is
//! atomic on POSIX file systems), then the folder is synced. A checkpoint
//! that exists under its final name is therefore complete; the checksum
//! catches a file damaged afterwards.

use crate::dim::Vector;
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 16] = b"splashdown ckpt\n";
/// Bumped whenever the payload's layout changes.
pub const FORMAT: u64 = 9;
/// How many checkpoints a run keeps (the newest ones).
pub const KEEP: usize = 2;

/// The folder of a run's checkpoints.
pub fn folder(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoints")
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a, 64 bit: a checksum against damage (not against tampering).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    fnv1a_more(FNV_OFFSET, bytes)
}

/// FNV-1a continued from the state `h` over more bytes.
fn fnv1a_more(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Writes a checkpoint field by field, streamed to a temporary file (a
/// checkpoint costs no memory beyond a buffer); `finish` makes it final.
pub struct Encoder {
    out: std::io::BufWriter<std::fs::File>,
    dir: PathBuf,
    tmp: PathBuf,
    path: PathBuf,
    /// FNV-1a state and length of the payload so far.
    hash: u64,
    len: u64,
    /// The first write error; the fields after it are dropped.
    error: Option<std::io::Error>,
}

impl Encoder {
    /// Starts the checkpoint `dir/name`, under a temporary name.
    pub fn create(dir: &Path, name: &str) -> std::io::Result<Encoder> {
        std::fs::create_dir_all(dir)?;
        let tmp = dir.join(format!(".{name}.partial"));
        let mut out = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        out.write_all(MAGIC)?;
        out.write_all(&FORMAT.to_le_bytes())?;
        // The payload's length, written by `finish`.
        out.write_all(&0u64.to_le_bytes())?;
        Ok(Encoder {
            out,
            dir: dir.to_path_buf(),
            tmp,
            path: dir.join(name),
            hash: FNV_OFFSET,
            len: 0,
            error: None,
        })
    }

    fn put(&mut self, bytes: &[u8]) {
        if self.error.is_some() {
            return;
        }
        self.hash = fnv1a_more(self.hash, bytes);
        self.len += bytes.len() as u64;
        if let Err(e) = self.out.write_all(bytes) {
            self.error = Some(e);
        }
    }

    pub fn u64(&mut self, v: u64) {
        self.put(&v.to_le_bytes());
    }

    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }

    pub fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.put(s.as_bytes());
    }

    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        for x in v {
            self.f64(*x);
        }
    }

    pub fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        for x in v {
            self.put(&x.to_le_bytes());
        }
    }

    pub fn u8s(&mut self, v: &[u8]) {
        self.u64(v.len() as u64);
        self.put(v);
    }

    pub fn vectors(&mut self, v: &[Vector]) {
        self.u64(v.len() as u64);
        for x in v {
            self.vector(x);
        }
    }

    pub fn vector(&mut self, v: &Vector) {
        self.f64(v.x);
        self.f64(v.y);
    }

    /// Ends the checkpoint: the checksum, the length in the header, a sync,
    /// the rename into place, and a sync of the folder (which makes the
    /// rename durable). On an error the temporary file is removed.
    pub fn finish(mut self) -> std::io::Result<PathBuf> {
        let result = self.seal();
        if result.is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        result
    }

    fn seal(&mut self) -> std::io::Result<PathBuf> {
        use std::io::{Seek, SeekFrom};
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.write_all(&self.hash.to_le_bytes())?;
        self.out.flush()?;
        let file = self.out.get_mut();
        file.seek(SeekFrom::Start(24))?;
        file.write_all(&self.len.to_le_bytes())?;
        file.sync_all()?;
        std::fs::rename(&self.tmp, &self.path)?;
        if let Ok(d) = std::fs::File::open(&self.dir) {
            let _ = d.sync_all();
        }
        Ok(self.path.clone())
    }
}

/// Reads a payload back, field by field, in the order it was written.
pub struct Decoder {
    /// The whole file; the payload is `bytes[at..end]` as read so far.
    bytes: Vec<u8>,
    at: usize,
    end: usize,
}

impl Decoder {
    /// Opens a checkpoint file and checks its magic, format and checksum.
    pub fn open(path: &Path) -> Result<Decoder, String> {
        let data = std::fs::read(path).map_err(|e| format!("cannot read it: {e}"))?;
        if data.len() < 40 || &data[..16] != MAGIC {
            return Err("it is not a splashdown checkpoint".into());
        }
        let word = |at: usize| u64::from_le_bytes(data[at..at + 8].try_into().unwrap_or([0; 8]));
        let format = word(16);
        if format != FORMAT {
            return Err(format!(
                "it has format {format}, this program reads format {FORMAT}"
            ));
        }
        let len = word(24) as usize;
        if data.len() != 32 + len + 8 {
            return Err(format!(
                "it is {} bytes long, its header promises {}",
                data.len(),
                32 + len + 8
            ));
        }
        if fnv1a(&data[32..32 + len]) != word(32 + len) {
            return Err("its checksum does not match: the file is damaged".into());
        }
        Ok(Decoder {
            bytes: data,
            at: 32,
            end: 32 + len,
        })
    }

    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        if self.at + n > self.end {
            return Err("it ends before its last field".into());
        }
        let s = &self.bytes[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }

    pub fn u64(&mut self) -> Result<u64, String> {
        let b = self.take(8)?;
        Ok(u64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
    }

    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64()?))
    }

    pub fn str(&mut self) -> Result<String, String> {
        let n = self.u64()? as usize;
        let b = self.take(n)?;
        String::from_utf8(b.to_vec()).map_err(|_| "a text field is not UTF-8".to_string())
    }

    /// A length that must be `expected` (the arrays of one particle set).
    fn len(&mut self, expected: Option<usize>) -> Result<usize, String> {
        let n = self.u64()? as usize;
        match expected {
            Some(e) if e != n => Err(format!("an array has {n} entries, {e} were expected")),
            _ => Ok(n),
        }
    }

    pub fn f64s(&mut self, expected: Option<usize>) -> Result<Vec<f64>, String> {
        let n = self.len(expected)?;
        let b = self.take(8 * n)?;
        Ok(b.chunks_exact(8)
            .map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().unwrap_or([0; 8]))))
            .collect())
    }

    pub fn u32s(&mut self, expected: Option<usize>) -> Result<Vec<u32>, String> {
        let n = self.len(expected)?;
        let b = self.take(4 * n)?;
        Ok(b.chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().unwrap_or([0; 4])))
            .collect())
    }

    pub fn u8s(&mut self, expected: Option<usize>) -> Result<Vec<u8>, String> {
        let n = self.len(expected)?;
        Ok(self.take(n)?.to_vec())
    }

    pub fn vectors(&mut self, expected: Option<usize>) -> Result<Vec<Vector>, String> {
        let n = self.len(expected)?;
        let b = self.take(16 * n)?;
        let word = |c: &[u8]| f64::from_bits(u64::from_le_bytes(c.try_into().unwrap_or([0; 8])));
        Ok(b.chunks_exact(16)
            .map(|c| Vector::new(word(&c[..8]), word(&c[8..])))
            .collect())
    }

    pub fn vector(&mut self) -> Result<Vector, String> {
        Ok(Vector::new(self.f64()?, self.f64()?))
    }

    /// Whether every field has been read.
    pub fn is_done(&self) -> bool {
        self.at == self.end
    }
}

/// The file name of the checkpoint taken after `step` steps (zero-padded,
/// so names sort by step).
pub fn file_name(step: u64) -> String {
    format!("checkpoint_{step:012}.bin")
}

/// The checkpoints in a folder, newest (highest step) first.
pub fn list(dir: &Path) -> Vec<(u64, PathBuf)> {
    let mut found: Vec<(u64, PathBuf)> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let step = name
                .strip_prefix("checkpoint_")?
                .strip_suffix(".bin")?
                .parse()
                .ok()?;
            Some((step, e.path()))
        })
        .collect();
    found.sort_by_key(|b| std::cmp::Reverse(b.0));
    found
}

/// Deletes all but the newest `KEEP` checkpoints, and any temporary file a
/// killed write left behind.
pub fn prune(dir: &Path) {
    for (_, path) in list(dir).into_iter().skip(KEEP) {
        let _ = std::fs::remove_file(path);
    }
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        if e.file_name().to_string_lossy().ends_with(".partial") {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// A type whose arrays a checkpoint stores: what lets every per-particle
/// array be saved and restored from its one declaration
/// (`crate::particles::particle_arrays!`).
pub trait Column: Sized {
    fn save(v: &[Self], e: &mut Encoder);
    /// Reads an array of `expected` entries (any length when `None`).
    fn restore(d: &mut Decoder, expected: Option<usize>) -> Result<Vec<Self>, String>;
}

impl Column for f64 {
    fn save(v: &[Self], e: &mut Encoder) {
        e.f64s(v)
    }
    fn restore(d: &mut Decoder, expected: Option<usize>) -> Result<Vec<Self>, String> {
        d.f64s(expected)
    }
}

impl Column for u32 {
    fn save(v: &[Self], e: &mut Encoder) {
        e.u32s(v)
    }
    fn restore(d: &mut Decoder, expected: Option<usize>) -> Result<Vec<Self>, String> {
        d.u32s(expected)
    }
}

impl Column for Vector {
    fn save(v: &[Self], e: &mut Encoder) {
        e.vectors(v)
    }
    fn restore(d: &mut Decoder, expected: Option<usize>) -> Result<Vec<Self>, String> {
        d.vectors(expected)
    }
}
