//! The `splashdown` command line (interface.md): parse, call the library,
//! map the outcome to an exit status.

use clap::{Parser, Subcommand};
use splashdown::error::{Error, InputError};
use splashdown::run::{self, RunOptions};
use splashdown::scene::{self, params::parse_overrides};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "splashdown",
    version,
    about = "Weakly compressible SPH for free-surface flow"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write its series, summary, plots and snapshots.
    Run {
        /// The scene script (.rhai).
        scene: PathBuf,
        /// Output folder (default: runs/<scene file stem>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a parameter the script declares with param(NAME, DEFAULT).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Worker threads (default: all cores). Results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar and no closing report.
        #[arg(long)]
        quiet: bool,
    },
    /// Draw finished runs of one scene (e.g. NS and LANS) on one set of
    /// comparison plots, and print their errors side by side.
    Plot {
        /// Run folders written by `run`.
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        /// Output folder for the plots.
        #[arg(long, default_value = "runs/plot")]
        out: PathBuf,
    },
    /// Parse and validate a scene, and print what would run.
    Check {
        scene: PathBuf,
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
    },
}

const EXIT_INPUT: u8 = 2;
const EXIT_UNSTABLE: u8 = 3;

fn load(path: &Path, set: &[String]) -> Result<splashdown::Scene, InputError> {
    let overrides = parse_overrides(set).map_err(|msg| InputError::new(path, msg))?;
    scene::load(path, &overrides)
}

fn fail(e: Error) -> ExitCode {
    eprintln!("{e}");
    match e {
        Error::Input(_) => ExitCode::from(EXIT_INPUT),
        _ => ExitCode::FAILURE,
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check { scene, set } => match load(&scene, &set) {
            Ok(s) => {
                print!("{}", run::describe(&s));
                ExitCode::SUCCESS
            }
            Err(e) => fail(e.into()),
        },
        Command::Plot { runs, out } => match splashdown::overlay::plot(&runs, &out) {
            Ok(results) => {
                for (run, errors) in &results {
                    println!("{} ({})", run.label, run.dir.display());
                    for e in errors {
                        println!(
                            "  {} vs {}: {} = {:.4e} {} over {} points",
                            e.quantity, e.reference, e.metric, e.value, e.unit, e.points
                        );
                    }
                }
                println!("plots in {}", out.display());
                ExitCode::SUCCESS
            }
            Err(e) => fail(e),
        },
        Command::Run {
            scene,
            out,
            set,
            threads,
            quiet,
        } => {
            if threads == Some(0) {
                return fail(InputError::new(&scene, "--threads must be at least 1").into());
            }
            let s = match load(&scene, &set) {
                Ok(s) => s,
                Err(e) => return fail(e.into()),
            };
            let out = out.unwrap_or_else(|| PathBuf::from("runs").join(&s.name));
            let opts = RunOptions {
                out: out.clone(),
                progress: !quiet,
            };
            match splashdown::with_threads(threads, || run::run(&s, &opts)) {
                Ok(outcome) => {
                    let sum = &outcome.summary;
                    if !quiet || !outcome.healthy {
                        eprintln!(
                            "{}: {} after {} steps, {:.1} s wall, {:.3e} particle-steps/s; outputs in {}",
                            sum.scene,
                            sum.status,
                            sum.steps,
                            sum.wall_seconds,
                            sum.particle_steps_per_second,
                            out.display()
                        );
                    }
                    if let Some(reason) = &sum.reason {
                        eprintln!("unstable: {reason}");
                    }
                    if !quiet {
                        for e in &sum.errors {
                            eprintln!(
                                "  {} vs {}: {} = {:.4e} {} over {} points",
                                e.quantity, e.reference, e.metric, e.value, e.unit, e.points
                            );
                        }
                    }
                    if outcome.healthy {
                        ExitCode::SUCCESS
                    } else {
                        ExitCode::from(EXIT_UNSTABLE)
                    }
                }
                Err(e) => fail(e),
            }
        }
    }
}
