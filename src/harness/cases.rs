//! The case loop that `sweep` and `stability` share: every case run in
//! turn into its own folder, each on every thread of the pool, the job's
//! table rewritten after each run (a job stopped midway keeps the rows it
//! finished), and with `progress` a line on stderr before and after each.

use crate::error::Error;
use crate::run::{self, Outcome, RunOptions};
use crate::scene::Scene;
use std::path::Path;

/// One case of a harness job: a scene to run, and what its run comes to.
pub trait Case {
    /// What one run comes to: a row of the job's table.
    type Row;
    /// The table rewritten after every run, in the job's folder.
    const TABLE: &'static str;

    /// The case's name, which is also its folder below the job's.
    fn name(&self) -> &str;
    fn scene(&self) -> &Scene;
    /// What the progress line says of the case before it runs, after its
    /// name.
    fn announce(&self) -> String;
    /// The row of the case's finished run.
    fn row(&self, outcome: &Outcome) -> Self::Row;
    /// What the progress line says of a row after its run.
    fn told(row: &Self::Row) -> String;
    /// Writes the table of the rows so far to `path`.
    fn write_table(rows: &[Self::Row], path: &Path) -> Result<(), Error>;
}

/// Runs every case, one after another, into `dir/<name>/` and returns
/// their rows, in order.
pub fn run_all<C: Case>(cases: &[C], dir: &Path, progress: bool) -> Result<Vec<C::Row>, Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut rows = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        if progress {
            eprintln!(
                "[{}/{}] {}{} ...",
                i + 1,
                cases.len(),
                c.name(),
                c.announce()
            );
        }
        let opts = RunOptions {
            out: dir.join(c.name()),
            progress: false,
            ..RunOptions::default()
        };
        let outcome = run::run(c.scene(), &opts)?;
        let row = c.row(&outcome);
        if progress {
            eprintln!("      {}", C::told(&row));
        }
        rows.push(row);
        C::write_table(&rows, &dir.join(C::TABLE))?;
    }
    Ok(rows)
}

/// Writes a job's report `name` (Markdown) into `dir`.
pub fn write_report(dir: &Path, name: &str, text: String) -> Result<(), Error> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))
}
