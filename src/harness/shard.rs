//! A sweep spread over machines: `sweep --shard I/N` runs the I-th of N
//! disjoint parts of the plan (every N-th run from the I-th, so each part
//! mixes coarse and fine runs) and leaves `shard.json` beside its
//! `sweep.csv`; `sweep merge DIR... --out DIR` checks that the shards are
//! of one plan, each given once and none missing, and writes the sweep an
//! unsharded run would have (but for the wall times).

use super::plan::Planned;
use super::sweep::Row;
use super::sweep_report::{plots, read_csv, report, write_csv, About};
use crate::checkpoint::fnv1a;
use crate::error::{Error, InputError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The file a shard leaves beside its `sweep.csv`.
pub const MANIFEST: &str = "shard.json";

/// The I-th (from 1) of N parts of a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` (1 <= I <= N).
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {text}: expected I/N with 1 <= I <= N, e.g. 1/4");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether the run at `position` in the plan belongs to this shard.
    pub fn holds(self, position: usize) -> bool {
        position % self.count == self.index - 1
    }

    /// The runs of the plan in this shard, in plan order.
    pub fn select(self, planned: Vec<Planned>) -> Vec<Planned> {
        planned
            .into_iter()
            .enumerate()
            .filter(|(k, _)| self.holds(*k))
            .map(|(_, p)| p)
            .collect()
    }
}

/// `shard.json`: which part of which plan a folder holds.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Manifest {
    pub shard: usize,
    pub of: usize,
    /// A hash of every run of the plan: its folder name and its scene's
    /// fingerprint, in order (16 hex digits).
    pub plan: String,
    /// Every run of the whole plan, in order.
    pub runs: Vec<String>,
    pub scene: String,
    pub scene_file: String,
}

impl Manifest {
    pub fn new(planned: &[Planned], shard: Shard) -> Manifest {
        let mut text = String::new();
        for p in planned {
            text += &format!("{}\0{:016x}\n", p.name, crate::run::fingerprint(&p.scene));
        }
        let first = planned.first().map(|p| &p.scene);
        Manifest {
            shard: shard.index,
            of: shard.count,
            plan: format!("{:016x}", fnv1a(text.as_bytes())),
            runs: planned.iter().map(|p| p.name.clone()).collect(),
            scene: first.map_or(String::new(), |s| s.name.clone()),
            scene_file: first.map_or(String::new(), |s| s.file.display().to_string()),
        }
    }

    pub fn write(&self, dir: &Path) -> Result<(), Error> {
        std::fs::create_dir_all(dir).map_err(|e| Error::folder(dir, e))?;
        let path = dir.join(MANIFEST);
        let text = serde_json::to_string_pretty(self).map_err(|e| Error::file(&path, e))?;
        std::fs::write(&path, text + "\n").map_err(|e| Error::io(&path, e))
    }

    fn read(dir: &Path) -> Result<Manifest, Error> {
        let path = dir.join(MANIFEST);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            InputError::new(&path, format!("cannot read it: {e}"))
                .hint("give the folders that `sweep --shard I/N` wrote")
        })?;
        Ok(serde_json::from_str(&text)
            .map_err(|e| InputError::new(&path, format!("not a shard manifest: {e}")))?)
    }
}

/// Merges the shard folders `dirs` into `out`: each shard's run folders
/// copied, one `sweep.csv` in plan order, the charts and `sweep.md`.
/// Refused (bad input) when the folders are not shards of one plan, a
/// shard is given twice or missing, or a shard lacks one of its runs.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Vec<Row>, Error> {
    let refuse = |dir: &Path, msg: String, hint: &str| -> Error {
        InputError::new(dir, msg).hint(hint.to_string()).into()
    };
    let manifests = dirs
        .iter()
        .map(|d| Manifest::read(d))
        .collect::<Result<Vec<_>, _>>()?;
    let Some(first) = manifests.first() else {
        return Err(InputError::new(out, "sweep merge: no shard folder given").into());
    };
    let mut by_index: Vec<Option<&Path>> = vec![None; first.of + 1];
    for (m, d) in manifests.iter().zip(dirs) {
        if m.plan != first.plan || m.of != first.of {
            return Err(refuse(
                d,
                format!(
                    "a shard of another plan than {} ({}/{} of plan {}, not of {} shards of plan {})",
                    dirs[0].display(),
                    m.shard,
                    m.of,
                    m.plan,
                    first.of,
                    first.plan
                ),
                "merge the shards of one sweep: same scene, --vary and --set, same N",
            ));
        }
        if let Some(other) = by_index[m.shard] {
            return Err(refuse(
                d,
                format!(
                    "shard {}/{} is given twice (also {})",
                    m.shard,
                    m.of,
                    other.display()
                ),
                "give each shard's folder once",
            ));
        }
        by_index[m.shard] = Some(d);
    }
    let missing: Vec<String> = (1..=first.of)
        .filter(|&i| by_index[i].is_none())
        .map(|i| format!("{i}/{}", first.of))
        .collect();
    if !missing.is_empty() {
        return Err(refuse(
            out,
            format!("sweep merge: shard {} missing", missing.join(", ")),
            "run the missing shards (sweep ... --shard I/N) and give every folder",
        ));
    }
    let mut rows: Vec<Option<Row>> = vec![None; first.runs.len()];
    for (m, d) in manifests.iter().zip(dirs) {
        for row in read_csv(d)? {
            let Some(k) = first.runs.iter().position(|r| *r == row.run) else {
                return Err(refuse(
                    d,
                    format!("sweep.csv has a run `{}` the plan does not have", row.run),
                    "merge the folders as `sweep --shard` wrote them",
                ));
            };
            if !(Shard {
                index: m.shard,
                count: m.of,
            })
            .holds(k)
            {
                return Err(refuse(
                    d,
                    format!("run `{}` is not of shard {}/{}", row.run, m.shard, m.of),
                    "merge the folders as `sweep --shard` wrote them",
                ));
            }
            rows[k] = Some(row);
        }
    }
    let unfinished: Vec<&str> = first
        .runs
        .iter()
        .zip(&rows)
        .filter(|(_, r)| r.is_none())
        .map(|(name, _)| name.as_str())
        .collect();
    if !unfinished.is_empty() {
        return Err(refuse(
            out,
            format!(
                "sweep merge: no row for run {} (its shard did not finish)",
                unfinished.join(", ")
            ),
            "finish that shard (sweep ... --shard I/N --resume DIR) and merge again",
        ));
    }
    let rows: Vec<Row> = rows.into_iter().flatten().collect();
    std::fs::create_dir_all(out).map_err(|e| Error::folder(out, e))?;
    for (k, row) in rows.iter().enumerate() {
        let shard = by_index[k % first.of + 1].unwrap_or(out);
        copy_dir(&shard.join(&row.run), &out.join(&row.run))?;
    }
    write_csv(&rows, &out.join("sweep.csv"))?;
    plots(&rows, out)?;
    let about = About {
        scene: first.scene.clone(),
        file: first.scene_file.clone(),
        how: format!("merged from {} shards", first.of),
    };
    super::cases::write_report(out, "sweep.md", report(&rows, &about, out))?;
    Ok(rows)
}

/// Copies the folder `from` into `to`, with everything below it.
fn copy_dir(from: &Path, to: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(to).map_err(|e| Error::folder(to, e))?;
    for entry in std::fs::read_dir(from).map_err(|e| Error::io(from, e))? {
        let entry = entry.map_err(|e| Error::io(from, e))?;
        let (src, dst) = (entry.path(), to.join(entry.file_name()));
        if src.is_dir() {
            copy_dir(&src, &dst)?;
        } else {
            std::fs::copy(&src, &dst).map_err(|e| Error::io(&dst, e))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_the_plan_exactly_once() {
        for count in 1..6 {
            for position in 0..17 {
                let holders = (1..=count)
                    .filter(|&index| Shard { index, count }.holds(position))
                    .count();
                assert_eq!(holders, 1, "run {position} of {count} shards");
            }
        }
        assert_eq!(Shard::parse("2/3"), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
