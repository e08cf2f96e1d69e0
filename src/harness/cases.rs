//! The case loop that `sweep` and `stability` share: every case run into
//! its own folder, up to `jobs` at once, each on its own pool of `threads`
//! threads; the job's table rewritten after each run (rows in plan order,
//! so a job stopped midway keeps the rows it finished), and with
//! `progress` a line on stderr as each starts and ends.
//!
//! A run's results do not depend on its thread count or on what runs
//! beside it, so `--jobs N` changes only the wall times.

use crate::error::Error;
use crate::run::{self, Outcome, Previous, RunOptions};
use crate::scene::Scene;
use crate::workers::Workers;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// One case of a harness job: a scene to run, and what its run comes to.
pub trait Case: Sync {
    /// What one run comes to: a row of the job's table.
    type Row: Send;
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
    fn write_table(rows: &[&Self::Row], path: &Path) -> Result<(), Error>;
}

/// How a job runs its cases.
#[derive(Clone, Copy, Debug)]
pub struct JobOptions {
    /// A line on stderr as each case starts and ends.
    pub progress: bool,
    /// Runs at once and threads each.
    pub workers: Workers,
    /// When this becomes true (Ctrl-C), the runs in progress stop after
    /// their step with a checkpoint, and no other starts.
    pub stop: Option<&'static AtomicBool>,
    /// Go on with an earlier session's job in the same folder: a run that
    /// ended there is kept, an interrupted one resumed from its checkpoint
    /// (checked by the scene's fingerprint and parameters).
    pub resume: bool,
}

impl Default for JobOptions {
    fn default() -> Self {
        JobOptions {
            progress: false,
            workers: Workers {
                jobs: 1,
                threads: crate::workers::cores(),
            },
            stop: None,
            resume: false,
        }
    }
}

/// What a job's cases came to.
pub struct Finished<R> {
    /// The rows of the runs that ended (finished or interrupted), in plan
    /// order.
    pub rows: Vec<R>,
    /// Stopped by `JobOptions::stop`: some runs interrupted or not started.
    pub interrupted: bool,
}

/// What the workers share: the next case to take, the rows so far, the
/// first error.
struct Shared<R> {
    rows: Vec<Option<R>>,
    error: Option<Error>,
}

/// Runs every case into `dir/<name>/`, up to `opts.workers.jobs` at once,
/// and returns their rows in plan order. The first error stops every
/// worker from taking another case and is returned.
pub fn run_all<C: Case>(
    cases: &[C],
    dir: &Path,
    opts: &JobOptions,
) -> Result<Finished<C::Row>, Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::folder(dir, e))?;
    let next = AtomicUsize::new(0);
    let shared = Mutex::new(Shared {
        rows: (0..cases.len()).map(|_| None).collect(),
        error: None,
    });
    let stopped = || opts.stop.is_some_and(|s| s.load(Ordering::SeqCst));
    let n = cases.len();
    let worker = || {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(opts.workers.threads)
            .build();
        loop {
            let failed = shared.lock().map_or(true, |s| s.error.is_some());
            if failed || stopped() {
                return;
            }
            let i = next.fetch_add(1, Ordering::SeqCst);
            let Some(c) = cases.get(i) else {
                return;
            };
            let out = dir.join(c.name());
            let previous = if opts.resume {
                run::previous(c.scene(), &out)
            } else {
                Previous::Nothing
            };
            let run_opts = RunOptions {
                resume: matches!(previous, Previous::Interrupted),
                out,
                progress: false,
                stop: opts.stop,
                ..RunOptions::default()
            };
            if opts.progress {
                let how = match previous {
                    Previous::Finished(_) => " (finished before: kept)",
                    Previous::Interrupted => " (resumed from its checkpoint)",
                    Previous::Nothing => " ...",
                };
                eprintln!("[{}/{n}] {}{}{how}", i + 1, c.name(), c.announce());
            }
            let outcome = match previous {
                Previous::Finished(outcome) => Ok(*outcome),
                _ => {
                    let go = || run::run(c.scene(), &run_opts);
                    match &pool {
                        Ok(pool) => pool.install(go),
                        Err(_) => go(),
                    }
                }
            };
            let Ok(mut s) = shared.lock() else {
                return;
            };
            match outcome {
                Ok(outcome) => {
                    let row = c.row(&outcome);
                    if opts.progress {
                        eprintln!("[{}/{n}] {}: {}", i + 1, c.name(), C::told(&row));
                    }
                    s.rows[i] = Some(row);
                    let done: Vec<&C::Row> = s.rows.iter().flatten().collect();
                    if let Err(e) = C::write_table(&done, &dir.join(C::TABLE)) {
                        s.error.get_or_insert(e);
                    }
                }
                Err(e) => {
                    s.error.get_or_insert(e);
                }
            }
        }
    };
    std::thread::scope(|scope| {
        for _ in 0..opts.workers.jobs.clamp(1, n.max(1)) {
            scope.spawn(worker);
        }
    });
    let shared = shared
        .into_inner()
        .map_err(|_| Error::Output("a run of the job panicked".into()))?;
    if let Some(e) = shared.error {
        return Err(e);
    }
    Ok(Finished {
        interrupted: stopped(),
        rows: shared.rows.into_iter().flatten().collect(),
    })
}

/// Writes a job's report `name` (Markdown) into `dir`.
pub fn write_report(dir: &Path, name: &str, text: String) -> Result<(), Error> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))
}
