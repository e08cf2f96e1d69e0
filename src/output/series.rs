//! `series.csv`: one row per output instant, flushed as it is written so a
//! run that stops early keeps every row so far.

use crate::error::Error;
use std::fs::File;
use std::path::{Path, PathBuf};

pub struct SeriesWriter {
    path: PathBuf,
    writer: csv::Writer<File>,
    /// Every row written, for the end-of-run comparisons.
    pub rows: Vec<Vec<f64>>,
    pub columns: Vec<String>,
}

impl SeriesWriter {
    pub fn create(path: &Path, columns: Vec<String>) -> Result<Self, Error> {
        let file = File::create(path).map_err(|e| Error::io(path, e))?;
        let mut writer = csv::Writer::from_writer(file);
        writer
            .write_record(&columns)
            .map_err(|e| Error::csv(path, e))?;
        let mut s = SeriesWriter {
            path: path.to_path_buf(),
            writer,
            rows: Vec::new(),
            columns,
        };
        s.flush()?;
        Ok(s)
    }

    /// Reopens the series of an interrupted run: keeps its first `bytes`
    /// bytes (the header and the rows up to a checkpoint, as the checkpoint
    /// recorded them), drops anything after, and appends from there.
    pub fn resume(path: &Path, columns: Vec<String>, bytes: u64) -> Result<Self, Error> {
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        let len = file.metadata().map_err(|e| Error::io(path, e))?.len();
        if len < bytes {
            return Err(Error::Output(format!(
                "{}: {len} bytes, shorter than the {bytes} the checkpoint recorded",
                path.display()
            )));
        }
        file.set_len(bytes).map_err(|e| Error::io(path, e))?;
        drop(file);
        let (read_columns, rows) = read(path)?;
        if read_columns != columns {
            return Err(Error::Output(format!(
                "{}: its columns are not the scene's ({})",
                path.display(),
                columns.join(", ")
            )));
        }
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        Ok(SeriesWriter {
            path: path.to_path_buf(),
            writer: csv::Writer::from_writer(file),
            rows,
            columns,
        })
    }

    /// The length of the file so far (bytes), every row flushed.
    pub fn bytes(&self) -> Result<u64, Error> {
        let file = self.writer.get_ref();
        Ok(file.metadata().map_err(|e| Error::io(&self.path, e))?.len())
    }

    /// Appends a row (full precision, so a re-read gives the same numbers).
    pub fn write(&mut self, row: Vec<f64>) -> Result<(), Error> {
        let record: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
        self.writer
            .write_record(&record)
            .map_err(|e| Error::csv(&self.path, e))?;
        self.rows.push(row);
        self.flush()
    }

    fn flush(&mut self) -> Result<(), Error> {
        self.writer.flush().map_err(|e| Error::io(&self.path, e))
    }

    /// The (t, value) pairs of one column.
    pub fn column(&self, name: &str) -> Option<Vec<(f64, f64)>> {
        column(&self.columns, &self.rows, name)
    }
}

/// The (t, value) pairs of the column `name` of a series (t is column 0).
pub fn column(columns: &[String], rows: &[Vec<f64>], name: &str) -> Option<Vec<(f64, f64)>> {
    let i = columns.iter().position(|c| c == name)?;
    Some(rows.iter().map(|r| (r[0], r[i])).collect())
}

/// Reads a `series.csv` back: its columns and rows.
pub fn read(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), Error> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| Error::file(path, e))?;
    let columns = reader
        .headers()
        .map_err(|e| Error::file(path, e))?
        .iter()
        .map(String::from)
        .collect();
    let mut rows = Vec::new();
    for r in reader.records() {
        let r = r.map_err(|e| Error::file(path, e))?;
        rows.push(r.iter().map(|x| x.parse().unwrap_or(f64::NAN)).collect());
    }
    Ok((columns, rows))
}

/// A known series column's name, symbol and SI unit
/// (`penetration_depth`: "penetration depth", "d", "m").
fn quantity(column: &str) -> Option<(&'static str, &'static str, &'static str)> {
    Some(match column {
        "t" => ("time", "t", "s"),
        "dt" => ("time step", "dt", "s"),
        "front" => ("surge front", "z", "m"),
        "column_height" => ("column height", "h", "m"),
        "penetration_depth" => ("penetration depth", "d", "m"),
        "kinetic_energy" => ("kinetic energy", "K", "J/m"),
        "potential_energy" => ("potential energy", "V", "J/m"),
        "total_energy" => ("total energy", "E", "J/m"),
        "energy_drift" => ("energy drift", "(E - E0)/E0", "-"),
        "max_density_deviation" => ("density deviation", "max |rho/rho0 - 1|", "-"),
        "body_fx" => ("force on the body", "F_x", "N/m"),
        "body_fy" => ("force on the body", "F_y", "N/m"),
        "body_contact_fx" => ("contact force on the body", "F_x", "N/m"),
        "body_contact_fy" => ("contact force on the body", "F_y", "N/m"),
        "body_angle" => ("body angle", "theta", "rad"),
        "body_y" => ("body height", "y", "m"),
        "body_vy" => ("body velocity", "v_y", "m/s"),
        _ => return None,
    })
}

/// A series column as a person reads it on an axis: its name, symbol and
/// unit (`penetration_depth` -> "penetration depth d (m)"); `unit`, when
/// given, replaces the SI one. A column the table does not know (a
/// pressure probe's own name, a second body's) keeps its name.
pub fn axis_label(column: &str, unit: &str) -> String {
    match quantity(column) {
        Some((name, symbol, si)) => {
            let unit = if unit.is_empty() { si } else { unit };
            format!("{name} {symbol} ({unit})")
        }
        None if unit.is_empty() => column.to_string(),
        None => format!("{column} ({unit})"),
    }
}

/// A series column's name in words ("penetration depth"), or the column.
pub fn quantity_name(column: &str) -> String {
    quantity(column).map_or_else(|| column.to_string(), |q| q.0.to_string())
}

/// A spacing (m) in mm, without trailing zeros.
pub fn mm(dx: f64) -> String {
    let t = format!("{:.3}", dx * 1e3);
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}
