//! The command line: `mesoshock run | check`. Errors go to stderr with context;
//! exit codes are in [`crate::error`].

use crate::config::{Scene, load_scene};
use crate::error::*;
use crate::run::{RunOptions, install_signal_handlers, run};
use crate::setup;
use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};

/// mesoshock — a 2D plane-strain Eulerian shock hydrocode (SALE lineage).
///
/// A scene file (TOML, SI units: m, kg, s, Pa, J/kg, K) describes the grid, the
/// materials and their equations of state, the initial state, boundaries and
/// outputs. `check` validates a scene and prints what a run would do; `run` runs it
/// and writes an HDF5 file (plus an XDMF file for ParaView).
#[derive(Parser, Debug)]
#[command(name = "mesoshock", version, about, long_about, after_help = EXAMPLES)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

const EXAMPLES: &str = "\
Examples:
  mesoshock check configs/verification/sod_x.toml
  mesoshock run configs/verification/sod_x.toml -o sod.h5
  mesoshock run configs/verification/sod_x.toml --set grid.cells=[800,4] --set time.end=0.2
  for v in 300 500 700; do mesoshock run impact.toml --set initial.regions.0.state.velocity=[$v,0] -o v$v.h5; done

Exit codes: 0 success; 1 the run failed part-way (output kept, marked incomplete);
2 invalid input or usage; 130/143 stopped by SIGINT/SIGTERM (output kept).";

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a scene and write its HDF5 output.
    Run(RunArgs),
    /// Validate a scene and print the derived set-up without running it.
    Check(SceneArgs),
}

/// A scene and its overrides.
#[derive(Args, Debug)]
pub struct SceneArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Override a scalar of the scene: `--set key.path=value`, e.g.
    /// `--set time.end=1e-6` or `--set initial.regions.0.state.density=2700`
    /// (array elements by index). Repeatable; applied in order.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output HDF5 file [default: the scene's name with extension .h5, in the
    /// current directory]. Written as OUT.partial and renamed when complete.
    #[arg(short, long, value_name = "OUT.h5")]
    pub output: Option<PathBuf>,
    /// Worker threads [default: all cores, or RAYON_NUM_THREADS]. Results are
    /// bitwise identical for any thread count.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// No progress bar and no summary line.
    #[arg(short, long)]
    pub quiet: bool,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
}

/// Entry point of the binary; returns the exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_INPUT } else { EXIT_OK };
            let _ = e.print();
            return code;
        }
    };
    match cli.command {
        Command::Run(a) => cmd_run(a),
        Command::Check(a) => cmd_check(a),
    }
}

fn load(args: &SceneArgs) -> Result<(Scene, String), i32> {
    load_scene(&args.scene, &args.set).map_err(|e| {
        eprintln!("error: {e}");
        EXIT_INPUT
    })
}

fn cmd_run(a: RunArgs) -> i32 {
    let (scene, text) = match load(&a.scene) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let output = a.output.clone().unwrap_or_else(|| default_output(&a.scene.scene));
    let opts = RunOptions {
        output,
        threads: a.threads.map(usize::from),
        progress: !a.quiet,
        force: a.force,
        command_line: std::env::args().collect::<Vec<_>>().join(" "),
    };
    install_signal_handlers();
    match run(&scene, &a.scene.scene, &text, &opts) {
        Err(e) => {
            eprintln!("error: {e}");
            EXIT_INPUT
        }
        Ok(r) => {
            let s = &r.summary;
            let line = format!(
                "{} cycles, t = {:.6e} s, wall {:.2} s, {:.3e} cell-updates/s on {} threads, mass drift {:.2e}, energy drift {:.2e}",
                s.cycles, s.model_time, s.wall_seconds, s.cell_updates_per_second, s.threads, s.mass_drift, s.energy_drift
            );
            match (&r.failure, r.signal) {
                (None, _) => {
                    if !a.quiet {
                        eprintln!("mesoshock: done: {line} → {}", r.path.display());
                    }
                    EXIT_OK
                }
                (Some(why), sig) => {
                    eprintln!("error: run incomplete: {why}; {line}; output kept, marked incomplete: {}", r.path.display());
                    match sig {
                        Some(2) => EXIT_SIGINT,
                        Some(15) => EXIT_SIGTERM,
                        _ => EXIT_RUN_FAILED,
                    }
                }
            }
        }
    }
}

fn default_output(scene: &Path) -> PathBuf {
    let stem = scene.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
    PathBuf::from(format!("{stem}.h5"))
}

fn cmd_check(a: SceneArgs) -> i32 {
    let (scene, _) = match load(&a) {
        Ok(s) => s,
        Err(code) => return code,
    };
    print!("{}", setup::describe(&scene, &a.scene.display().to_string()));
    EXIT_OK
}

