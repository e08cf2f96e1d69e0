//! How many runs go at once and how many threads each gets, checked
//! against the machine's cores (docs/interface.md, "--jobs and --threads").
//!
//! More threads than cores only slow a run (every step waits for the
//! slowest thread), and far more (`--threads 1000` on 2 cores) turn
//! seconds into minutes: above the cores is warned about, above
//! [`OVERSUBSCRIBE_LIMIT`] times the cores refused.

/// The most threads in all (runs at once x threads each) per core that are
/// accepted.
pub const OVERSUBSCRIBE_LIMIT: usize = 4;

/// The cores this process may use.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Runs at once and threads per run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Workers {
    pub jobs: usize,
    pub threads: usize,
}

impl Workers {
    /// The split of `cores` among `jobs` runs (default 1) with `threads`
    /// each (default: the cores shared out, at least 1), and a warning when
    /// that oversubscribes the cores. Refused (a message for `--threads` or
    /// `--jobs`, with a hint) above [`OVERSUBSCRIBE_LIMIT`] x `cores`.
    pub fn plan(
        jobs: Option<usize>,
        threads: Option<usize>,
        cores: usize,
    ) -> Result<(Workers, Option<String>), (String, String)> {
        let cores = cores.max(1);
        let jobs_n = jobs.unwrap_or(1).max(1);
        let threads_n = threads.unwrap_or((cores / jobs_n).max(1)).max(1);
        let total = jobs_n * threads_n;
        let limit = OVERSUBSCRIBE_LIMIT * cores;
        let what = match (jobs, threads) {
            (Some(j), Some(t)) => format!("--jobs {j} x --threads {t} = {total} threads"),
            (Some(j), None) => format!("--jobs {j} ({total} threads, one per run at least)"),
            _ => format!("--threads {threads_n}"),
        };
        if total > limit {
            return Err((
                format!("{what} on {cores} cores: above {limit}, {OVERSUBSCRIBE_LIMIT} per core, the runs would crawl"),
                format!(
                    "give at most {cores} threads in all (the default shares the cores out){}",
                    if jobs.is_some() {
                        "; --jobs N alone gives each run cores/N threads"
                    } else {
                        ""
                    }
                ),
            ));
        }
        let warning = (total > cores).then(|| {
            format!(
                "{what} on {cores} cores: oversubscribed, each run will be slower than with {} threads in all",
                cores
            )
        });
        Ok((
            Workers {
                jobs: jobs_n,
                threads: threads_n,
            },
            warning,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jobs_share_the_cores_and_oversubscription_is_never_silent() {
        let plan = |j, t| Workers::plan(j, t, 2);
        let w = |jobs, threads| Workers { jobs, threads };
        assert_eq!(plan(None, None), Ok((w(1, 2), None)));
        assert_eq!(plan(Some(2), None), Ok((w(2, 1), None)));
        assert_eq!(plan(Some(2), Some(1)), Ok((w(2, 1), None)));
        // Above the cores: warned, with the product named.
        let (workers, warning) = plan(Some(2), Some(2)).unwrap();
        assert_eq!(workers, w(2, 2));
        assert!(warning
            .unwrap()
            .contains("--jobs 2 x --threads 2 = 4 threads on 2 cores"));
        assert!(plan(None, Some(3)).unwrap().1.is_some());
        assert!(plan(Some(3), None).unwrap().1.is_some());
        // Above 4 per core: refused, naming the option.
        assert_eq!(plan(None, Some(8)).unwrap().0, w(1, 8));
        let (msg, hint) = plan(None, Some(1000)).unwrap_err();
        assert!(msg.starts_with("--threads 1000 on 2 cores"), "{msg}");
        assert!(hint.contains("at most 2"), "{hint}");
        assert!(plan(Some(3), Some(3)).is_err());
        assert!(plan(Some(9), None).is_err());
    }
}
